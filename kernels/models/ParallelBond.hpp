#pragma once
/// \brief Parallel bond of Potyondy & Cundall (2004) as used by Ji et al. (2015), Eqs. 1-4.
#include "../Types.hpp"

namespace icedem {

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

/// \brief Evaluates force and moments of an intact bond of rest length L0 and tests it.
KOKKOS_INLINE_FUNCTION BondForce evaluateBond(const BondLaw &law, const BondPair &p, double L0,
                                              const BondIncrement &old, double dt) {
  BondForce out;
  const BondSection s = bondSection(law, p.ra, p.rb);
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

  const double kN = s.knBar * s.A, kS = law.ksRatio * kN;
  const double kB = s.knBar * s.I, kT = 2.0 * law.ksRatio * kB; // J = 2 I

  // Old increments follow the bond: tilt with its normal, turn with the pair's mean spin about it.
  const double spin = 0.5 * dot(p.wa + p.wb, n) * dt;
  BondIncrement st;
  st.shear = followPair(old.shear, n, spin) + (kS * dt) * vt;
  st.bending = followPair(old.bending, n, spin) + (kB * dt) * ws;
  st.twist = old.twist + kT * dt * wn;

  double fn = kN * (L - L0); // tension positive
  Vec3 fs = st.shear, mb = st.bending;
  double mt = st.twist;
  const double fnElastic = fn, mtElastic = mt;
  const Vec3 fsElastic = fs, mbElastic = mb;
  if (law.zeta > 0.0) {
    // Viscous damping of every mode: c = 2 zeta sqrt(m_eff k), C_s / C_n = sqrt(K_s / K_n).
    const double cN = 2.0 * law.zeta * sqrtd(p.ma * p.mb / (p.ma + p.mb) * kN);
    const double cB = 2.0 * law.zeta * sqrtd(p.Ia * p.Ib / (p.Ia + p.Ib) * kB);
    const double rootRatio = sqrtd(law.ksRatio);
    fn += cN * vn;
    fs += (cN * rootRatio) * vt;
    mt += cB * 1.4142135623730951 * rootRatio * wn;
    mb += cB * ws;
  }

  // sigma = F_n / A + |M_s| R / I, tau = |F_s| / A + |M_n| R / J, with R / I = 4 / (A R).
  const double invA = 1.0 / s.A;
  const double rOverI = 4.0 * invA / s.R;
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
