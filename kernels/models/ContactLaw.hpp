#pragma once
/// \brief Spring-dashpot contact with Coulomb friction (Ji et al. 2015, Section 2).
#include "../Types.hpp"

namespace icedem {

/// \brief Dimensionless normal damping ratio for a coefficient of restitution e (0 < e <= 1):
/// zeta = -ln e / sqrt(pi^2 + ln^2 e), so that a linear spring-dashpot restitutes exactly e.
KOKKOS_INLINE_FUNCTION double dampingRatioFromRestitution(double e) {
  const double le = ::log(e);
  return -le / sqrtd(M_PI * M_PI + le * le);
}

/// \brief Constants of one contact pair type (particle-particle or wall-particle).
struct ContactLaw {
  double kn = 0.0;      ///< normal stiffness [N/m] (used when modulus == 0)
  double modulus = 0.0; ///< Young's modulus [Pa]: kn = E pi rmin^2 / (ri + rj) when > 0
  double ksRatio = 0.5; ///< K_s / K_n (and C_s / C_n)
  double zeta = 0.0;    ///< normal damping ratio, from the restitution coefficient
  double mu = 0.0;      ///< Coulomb friction coefficient

  /// Normal stiffness of a pair of radii ri, rj (rj <= 0: a wall).
  KOKKOS_INLINE_FUNCTION double normalStiffness(double ri, double rj) const {
    if (modulus <= 0.0)
      return kn;
    if (rj <= 0.0)
      return modulus * M_PI * ri * ri / (2.0 * ri);
    const double rmin = ri < rj ? ri : rj;
    return modulus * M_PI * rmin * rmin / (ri + rj);
  }
};

/// \brief Result of one contact evaluation, seen from the first operand `a`.
struct ContactForce {
  Vec3 forceOnA;  ///< total contact force on a (on b: the negative)
  Vec3 torqueOnA; ///< torque on a about its centre
  Vec3 torqueOnB; ///< torque on b about its centre
  Vec3 history;   ///< new tangential spring displacement (b relative to a)
};

/// \brief Evaluates the contact law for overlap > 0.
/// \param n unit normal from a to b; \param overlap ri + rj - distance (> 0);
/// \param vRel velocity of b's surface point relative to a's at the contact;
/// \param history tangential spring displacement from the last step;
/// \param leverA, leverB distances from the centres to the contact point;
/// \param spinAboutNormal the pair's mean angular velocity along n (turns the history with it).
KOKKOS_INLINE_FUNCTION ContactForce evaluateContact(const ContactLaw &law, double kn, double meff, const Vec3 &n,
                                                    double overlap, const Vec3 &vRel, const Vec3 &history, double dt,
                                                    double leverA, double leverB, double spinAboutNormal = 0.0) {
  ContactForce out;
  const double cn = 2.0 * law.zeta * sqrtd(meff * kn);
  const double ks = law.ksRatio * kn;
  const double cs = law.ksRatio * cn;
  const double vn = dot(vRel, n); // > 0: separating
  const double fn = kn * overlap - cn * vn;
  const Vec3 vt = vRel - vn * n;
  Vec3 xs = followPair(history, n, spinAboutNormal * dt) + dt * vt;
  Vec3 ft = ks * xs + cs * vt; // force on a: b drags a along
  const double ftMag = norm(ft);
  const double cap = law.mu * fabsd(fn);
  if (ftMag > cap) {
    ft = (ftMag > 0.0 ? cap / ftMag : 0.0) * ft;
    xs = (1.0 / ks) * (ft - cs * vt);
  }
  out.forceOnA = ft - fn * n;
  out.torqueOnA = cross(leverA * n, ft);
  out.torqueOnB = cross(leverB * n, ft);
  out.history = xs;
  return out;
}

} // namespace icedem
