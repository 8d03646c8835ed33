// The laws and numerical settings of a case.
#include "CaseLaws.hpp"
#include "IceMaterial.hpp"

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace icedem {

SimParams buildParams(const CaseConfig &c, const Scene &scene, TimeStepBound *boundOut) {
  SimParams p;
  const IceConfig &ice = c.ice;
  for (ContactLaw *law : {&p.particleContact, &p.wallContact}) {
    law->kn = ice.kn;
    law->modulus = ice.youngsModulus;
    law->ksRatio = ice.ksRatio;
  }
  p.particleContact.mu = c.contact.muPP;
  p.particleContact.zeta = dampingRatioFromRestitution(c.contact.ePP);
  p.wallContact.mu = c.contact.muWP;
  p.wallContact.zeta = dampingRatioFromRestitution(c.contact.eWP);
  if (c.contact.model == "hertz") {
    // Hertz takes the ice's Young's modulus: the one given, or that of the bonds' K_n on the
    // nominal sphere (kn_bar A = K_n with kn_bar = E / D, A = pi D^2 / 4: E = 4 K_n / (pi D)).
    p.contactModel = ContactModel::Hertz;
    const double e = ice.youngsModulus > 0 ? ice.youngsModulus : 4.0 * ice.kn / (M_PI * ice.diameter);
    for (ContactLaw *law : {&p.particleContact, &p.wallContact}) {
      law->modulus = e;
      law->poisson = c.contact.poissonRatio;
    }
    p.wallContact.rigidWall = true;
  }

  p.bond.kn = ice.kn;
  p.bond.modulus = ice.youngsModulus;
  p.bond.ksRatio = ice.ksRatio;
  p.bond.lambda = c.bond.radiusRatio;
  double beta = 1.0;
  if (c.bond.salinity >= 0)
    beta = brineStrengthReduction(brineVolumeFraction(c.bond.salinity, c.bond.temperature));
  p.bond.sigmaB = beta * c.bond.sigmaBMax;
  p.bond.tauB = c.bond.tauRatio * p.bond.sigmaB;
  p.bond.zeta = c.bond.dampingRatio < 0 ? p.particleContact.zeta : c.bond.dampingRatio;
  p.bond.elasticBreak = c.bond.failureForce == "elastic";
  p.bond.absoluteNormal = c.bond.normalStress == "absolute";

  p.gravity = toVec3(c.run.gravity);
  p.driveVelocity = toVec3(c.plate.driveVelocity);
  p.water = c.water.present;
  p.waterLaw.density = c.water.density;
  p.waterLaw.level = c.water.level;
  p.waterLaw.drag = c.water.drag;
  p.waterLaw.current = toVec3(c.water.current);
  p.waterLaw.gravity = -c.run.gravity[2];
  double dMax = 0.0;
  for (const auto &q : scene.particles)
    dMax = std::max(dMax, 2.0 * q.radius);
  p.skin = c.run.skinRatio * dMax;
  p.sortInterval = c.run.sortInterval;
  p.kernelItems = kernelItemsNamed(c.run.kernelItems);
  p.closingItems = closingItemsNamed(c.run.closingKernel);
  p.fusedDrift = c.run.driftKernel == "fused";
  p.forcesAhead = forcesAheadNamed(c.run.forcesAhead);
  p.foldedCloseFrom = foldedCloseFromNamed(c.run.foldedClose);

  const TimeStepBound b = stableTimeStep(p, scene);
  if (boundOut)
    *boundOut = b;
  if (c.run.dt > 0.0) {
    if (c.run.dt > b.bound) {
      std::ostringstream s;
      s << c.path << ": run.dt = " << c.run.dt << " s exceeds the stable bound " << b.bound << " s (stiffest spring "
        << b.stiffness << " N/m on the lightest particle " << b.mass << " kg); allowed: 0 < dt <= " << b.bound
        << ", or dt = 0 for dt_safety x bound";
      throw ConfigError(s.str());
    }
    p.dt = c.run.dt;
  } else {
    p.dt = c.run.dtSafety * b.bound;
  }
  return p;
}

} // namespace icedem
