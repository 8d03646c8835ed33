#pragma once
/// \brief Water on a sphere: buoyancy of the submerged cap and quadratic drag on the submerged
/// part, relative to the current (sea level z = level, gravity along -z).
#include "../Types.hpp"

namespace icedem {

/// \brief Constants of the water.
struct WaterLaw {
  double density = 1025.0; ///< [kg/m^3]
  double level = 0.0;      ///< sea level z [m]
  double gravity = 9.81;   ///< [m/s^2] (buoyancy acts along +z)
  double drag = 0.5;       ///< drag coefficient C_d on the projected area pi r^2
  Vec3 current;            ///< water velocity [m/s]
};

/// \brief Volume of the part of a sphere of radius r, centre at height z, below the level.
KOKKOS_INLINE_FUNCTION double submergedVolume(double r, double zRelative) {
  double d = r - zRelative; // depth of the sphere's bottom below the level = cap height
  d = d < 0.0 ? 0.0 : (d > 2.0 * r ? 2.0 * r : d);
  return mulRn(mulRn(mulRn(M_PI, d), d), mulRn(3.0, r) - d) / 3.0;
}

struct WaterForce {
  Vec3 force, torque;
};

/// \brief Buoyancy rho_w g V_cap (up), drag -1/2 rho_w C_d pi r^2 phi |v_rel| v_rel and spin drag
/// -1/2 rho_w C_d phi r^5 |w| w, phi = V_cap / V the submerged fraction.
KOKKOS_FORCEINLINE_FUNCTION WaterForce waterForce(const WaterLaw &law, const Vec3 &x, const Vec3 &v, const Vec3 &w,
                                                  double r) {
  WaterForce out;
  const double vCap = submergedVolume(r, x.z - law.level);
  if (vCap <= 0.0)
    return out;
  // Each product rounded on its own (mulRn): the closing work that calls it runs in two kernels
  // with the same bits (closeParticle).
  const double phi = vCap / mulRn(mulRn(mulRn(4.0 / 3.0 * M_PI, r), r), r);
  const Vec3 rel = v - law.current;
  const double k = mulRn(mulRn(mulRn(0.5, law.density), law.drag), phi);
  out.force = mulRn(mulRn(mulRn(mulRn(mulRn(-k, M_PI), r), r), sqrtd(dotRn(rel, rel))), rel);
  out.force.z += mulRn(mulRn(law.density, law.gravity), vCap);
  double kr5 = -k;
  for (int n = 0; n < 5; ++n)
    kr5 = mulRn(kr5, r);
  out.torque = mulRn(mulRn(kr5, sqrtd(dotRn(w, w))), w);
  return out;
}

} // namespace icedem
