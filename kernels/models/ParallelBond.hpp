#pragma once
/// \brief Parallel bond of Potyondy & Cundall (2004) as used by Ji et al. (2015), Eqs. 1-4.
#include "../Types.hpp"

namespace icedem {

/// \brief The stiffnesses, damping coefficients and stress factors of one bond (from its two
/// particles' radii, masses and inertias and the law).
struct BondConstants {
  double kN, kS, kB, kT; ///< normal, shear, bending and twisting stiffness
  double cN, cS, cB, cT; ///< their viscous coefficients (0 without damping)
  double invA, rOverI;   ///< 1 / A and R / I of the section
};

/// \brief Constants of the parallel-bond law.
struct BondLaw {
  double kn = 0.0;      ///< particle normal stiffness [N/m]: kn_bar = kn / A (used when modulus == 0)
  double modulus = 0.0; ///< Young's modulus [Pa]: kn_bar = E / (ri + rj) when > 0
  double ksRatio = 0.5; ///< ks_bar / kn_bar
  double lambda = 1.0;  ///< bond radius R = lambda min(ri, rj)
  double sigmaB = 0.0;  ///< tensile (normal) strength [Pa]
  double tauB = 0.0;    ///< shear strength [Pa]
  double zeta = 0.0;    ///< viscous damping ratio of every bond mode
  /// Break test on the elastic force and moments only (true) or on those transmitted, the
  /// viscous part included (false).
  bool elasticBreak = false;
  /// Eq. 3 as printed, |F_n| / A (true: compression fails a bond as tension does), or the signed
  /// F_n / A of Potyondy & Cundall, tension positive (false).
  bool absoluteNormal = false;
  /// A particle like the sheet's (radius, mass, inertia; the engine takes its first bonded
  /// particle's) and the constants of a bond between two of them, worked out once with the
  /// expressions bondConstants uses, so a bond between two such particles takes them as they are.
  bool hasCommon = false;
  double commonRadius = 0.0, commonMass = 0.0, commonInertia = 0.0;
  BondConstants common{};
};

/// \brief Cross-section of one bond.
struct BondSection {
  double R, A, I, J, knBar, ksBar;
};

KOKKOS_INLINE_FUNCTION BondSection bondSection(const BondLaw &law, double ri, double rj) {
  BondSection s;
  const double rmin = ri < rj ? ri : rj;
  s.R = law.lambda * rmin;
  s.A = M_PI * s.R * s.R;
  s.I = 0.25 * M_PI * s.R * s.R * s.R * s.R;
  s.J = 2.0 * s.I;
  s.knBar = law.modulus > 0.0 ? law.modulus / (ri + rj) : law.kn / s.A;
  s.ksBar = law.ksRatio * s.knBar;
  return s;
}

/// \brief The constants of a bond between particles a and b.
KOKKOS_INLINE_FUNCTION BondConstants bondConstants(const BondLaw &law, double ra, double rb, double ma, double mb,
                                                   double Ia, double Ib) {
  const BondSection s = bondSection(law, ra, rb);
  BondConstants c;
  c.kN = s.knBar * s.A;
  c.kS = law.ksRatio * c.kN;
  c.kB = s.knBar * s.I;
  c.kT = 2.0 * law.ksRatio * c.kB; // J = 2 I
  c.cN = c.cS = c.cB = c.cT = 0.0;
  if (law.zeta > 0.0) {
    // Viscous damping of every mode: c = 2 zeta sqrt(m_eff k), C_s / C_n = sqrt(K_s / K_n).
    const double rootRatio = sqrtd(law.ksRatio);
    c.cN = 2.0 * law.zeta * sqrtd(ma * mb / (ma + mb) * c.kN);
    c.cB = 2.0 * law.zeta * sqrtd(Ia * Ib / (Ia + Ib) * c.kB);
    c.cS = c.cN * rootRatio;
    c.cT = c.cB * 1.4142135623730951 * rootRatio;
  }
  // sigma = F_n / A + |M_s| R / I, tau = |F_s| / A + |M_n| R / J, with R / I = 4 / (A R).
  c.invA = 1.0 / s.A;
  c.rOverI = 4.0 * c.invA / s.R;
  return c;
}

/// \brief The law with the constants of a bond between two particles of radius r, mass m and
/// inertia I worked out once (host code).
inline BondLaw withCommonParticle(BondLaw law, double r, double m, double I) {
  law.hasCommon = true;
  law.commonRadius = r;
  law.commonMass = m;
  law.commonInertia = I;
  law.common = bondConstants(law, r, r, m, m, I, I);
  return law;
}

/// \brief Incremental bond state, stored in the canonical frame (as acting on operand a).
struct BondIncrement {
  Vec3 shear;   ///< elastic shear force on a [N]
  Vec3 bending; ///< elastic bending moment on a [N m]
  double twist; ///< elastic twisting moment on a, along n [N m]
};

/// \brief Result of one bond evaluation seen from the first operand `a`.
struct BondForce {
  Vec3 forceOnA, torqueOnA, torqueOnB;
  BondIncrement state;
  double sigma; ///< sigma_max = F_n/A + |M_s| R / I (tension positive)
  double tau;   ///< tau_max = |F_s|/A + |M_n| R / J
  bool broken;
};

/// \brief Kinematics of a bonded pair, operands in canonical order.
struct BondPair {
  Vec3 xa, xb, va, vb, wa, wb;
  double ra, rb, ma, mb, Ia, Ib;
};

/// \brief Evaluates force and moments of an intact bond of rest length L0 and tests it. Always
/// inlined: as a call, a CPU passes the pair and the result through memory.
KOKKOS_FORCEINLINE_FUNCTION BondForce evaluateBond(const BondLaw &law, const BondPair &p, double L0,
                                                   const BondIncrement &old, double dt) {
  BondForce out;
  const bool common = law.hasCommon && p.ra == law.commonRadius && p.rb == law.commonRadius && p.ma == law.commonMass &&
                      p.mb == law.commonMass && p.Ia == law.commonInertia && p.Ib == law.commonInertia;
  const BondConstants c = common ? law.common : bondConstants(law, p.ra, p.rb, p.ma, p.mb, p.Ia, p.Ib);
  const Vec3 d = p.xb - p.xa;
  const double L = norm(d);
  const Vec3 n = (1.0 / L) * d;
  const double da = L * p.ra / (p.ra + p.rb);
  const double db = L - da;
  // Velocity of b's bond point relative to a's.
  const Vec3 vRel = (p.vb + cross(p.wb, -db * n)) - (p.va + cross(p.wa, da * n));
  const double vn = dot(vRel, n);
  const Vec3 vt = vRel - vn * n;
  const Vec3 wRel = p.wb - p.wa;
  const double wn = dot(wRel, n);
  const Vec3 ws = wRel - wn * n;

  // Old increments follow the bond: tilt with its normal, turn with the pair's mean spin about it.
  const double spin = 0.5 * dot(p.wa + p.wb, n) * dt;
  BondIncrement st;
  st.shear = followPair(old.shear, n, spin) + (c.kS * dt) * vt;
  st.bending = followPair(old.bending, n, spin) + (c.kB * dt) * ws;
  st.twist = old.twist + c.kT * dt * wn;

  double fn = c.kN * (L - L0); // tension positive
  Vec3 fs = st.shear, mb = st.bending;
  double mt = st.twist;
  const double fnElastic = fn, mtElastic = mt;
  const Vec3 fsElastic = fs, mbElastic = mb;
  if (law.zeta > 0.0) { // the viscous part of every mode
    fn += c.cN * vn;
    fs += c.cS * vt;
    mt += c.cT * wn;
    mb += c.cB * ws;
  }

  const double invA = c.invA, rOverI = c.rOverI;
  const double fnTest = law.elasticBreak ? fnElastic : fn, mtTest = law.elasticBreak ? mtElastic : mt;
  const Vec3 fsTest = law.elasticBreak ? fsElastic : fs, mbTest = law.elasticBreak ? mbElastic : mb;
  out.sigma = (law.absoluteNormal ? fabsd(fnTest) : fnTest) * invA + norm(mbTest) * rOverI;
  out.tau = norm(fsTest) * invA + fabsd(mtTest) * 0.5 * rOverI;
  out.broken = out.sigma >= law.sigmaB || out.tau >= law.tauB;

  const Vec3 moment = mt * n + mb;
  out.forceOnA = fn * n + fs;
  out.torqueOnA = cross(da * n, fs) + moment;
  out.torqueOnB = cross(db * n, fs) - moment;
  out.state = st;
  return out;
}

/// \brief Elastic energy stored in a bond (for energy balances).
KOKKOS_INLINE_FUNCTION double bondEnergy(const BondLaw &law, double ra, double rb, double stretch,
                                         const BondIncrement &st) {
  const BondSection s = bondSection(law, ra, rb);
  const double kN = s.knBar * s.A, kS = s.ksBar * s.A;
  const double kT = s.ksBar * s.J, kB = s.knBar * s.I;
  return 0.5 * kN * stretch * stretch + 0.5 * dot(st.shear, st.shear) / kS + 0.5 * st.twist * st.twist / kT +
         0.5 * dot(st.bending, st.bending) / kB;
}

} // namespace icedem
