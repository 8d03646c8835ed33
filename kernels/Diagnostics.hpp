#pragma once
/// \brief Whole-system reductions: energies, momenta, fastest particle, non-finite values
/// (kernels "icedem::diagnostics", "icedem::bond_energy", "icedem::count_touching").
#include "BondForces.hpp"
#include "ContactForces.hpp"
#include "Reduce.hpp"

namespace icedem {

/// \brief The overlap of particle i with the candidate in its slot s (device code); 0 for a pair
/// joined by an intact bond, which has no contact.
KOKKOS_INLINE_FUNCTION double unbondedOverlap(const ParticleState &ps, const BondState &bs, const ContactState &cs,
                                              int i, int s) {
  const int j = cs.partner(i, s);
  if (intactBondBetween(bs, i, j))
    return 0.0;
  return ps.radius(i) + ps.radius(j) - norm(load3(ps.x, j) - load3(ps.x, i));
}

/// \brief Reduced quantities of the particle system.
struct Diagnostics {
  double kineticTranslation = 0, kineticRotation = 0;
  Vec3 momentum, angularMomentum; ///< angular momentum about the origin
  double maxSpeed = 0;
  int fastestId = -1;
  bool nonFinite = false;
};

struct DiagnosticsKernel {
  using value_type = double[];
  unsigned value_count = 11;
  ParticleState ps;
  int idBegin, idEnd; ///< the particles reduced: id in [idBegin, idEnd)
  KOKKOS_INLINE_FUNCTION void init(value_type v) const {
    for (unsigned k = 0; k < value_count; ++k)
      v[k] = 0.0;
    v[9] = -1.0;
  }
  KOKKOS_INLINE_FUNCTION void join(ICEDEM_JOIN_QUALIFIER value_type dst,
                                   const ICEDEM_JOIN_QUALIFIER value_type src) const {
    for (unsigned k = 0; k < 8; ++k)
      dst[k] += src[k];
    if (src[8] > dst[8] || (src[8] == dst[8] && src[9] > dst[9])) {
      dst[8] = src[8];
      dst[9] = src[9];
    }
    dst[10] = dst[10] > src[10] ? dst[10] : src[10];
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int i, value_type v) const {
    if (ps.id(i) < idBegin || ps.id(i) >= idEnd)
      return;
    const Vec3 x = load3(ps.x, i), vel = load3(ps.v, i), w = load3(ps.w, i);
    const double m = ps.mass(i), I = ps.inertia(i);
    const double v2 = dot(vel, vel);
    v[0] += 0.5 * m * v2;
    v[1] += 0.5 * I * dot(w, w);
    v[2] += m * vel.x;
    v[3] += m * vel.y;
    v[4] += m * vel.z;
    const Vec3 L = cross(x, m * vel) + I * w;
    v[5] += L.x;
    v[6] += L.y;
    v[7] += L.z;
    if (v2 > v[8] || (v2 == v[8] && ps.id(i) > v[9])) {
      v[8] = v2;
      v[9] = ps.id(i);
    }
    const double s = dot(x, x) + v2 + dot(w, w);
    if (!(s == s) || s > 1e300)
      v[10] = 1.0; // NaN or overflow
  }
};

/// \brief Diagnostics of the particles with id in [idBegin, idEnd) (all by default).
inline Diagnostics computeDiagnostics(const ParticleState &ps, int idBegin = 0, int idEnd = kAllIds) {
  double r[11];
  Kokkos::parallel_reduce("icedem::diagnostics", RangePolicy(0, ps.nOwned), DiagnosticsKernel{11, ps, idBegin, idEnd},
                          r);
  Diagnostics d;
  d.kineticTranslation = r[0];
  d.kineticRotation = r[1];
  d.momentum = {r[2], r[3], r[4]};
  d.angularMomentum = {r[5], r[6], r[7]};
  d.maxSpeed = sqrtd(r[8] > 0 ? r[8] : 0.0);
  d.fastestId = (int)r[9];
  d.nonFinite = r[10] > 0.0;
  return d;
}

/// \brief Elastic energy of intact bonds and touching contacts (each pair counted once).
template <class Law>
double computePotentialEnergy(Law, const ParticleState &ps, const BondState &bs, const ContactState &cs,
                              const BondLaw &bondLaw, const ContactLaw &contactLaw) {
  double e = 0.0;
  const int bcap = bs.capacity, ccap = cs.capacity;
  Kokkos::parallel_reduce(
      "icedem::bond_energy", RangePolicy(0, ps.nOwned),
      KOKKOS_LAMBDA(const int i, double &sum) {
        for (int s = 0; s < bcap; ++s) {
          const int j = bs.partner(i, s);
          if (j < 0)
            break;
          if (!bs.intact(i, s))
            continue;
          const double L = norm(load3(ps.x, j) - load3(ps.x, i));
          sum +=
              0.5 * bondEnergy(bondLaw, ps.radius(i), ps.radius(j), L - bs.restLength(i, s), loadSlotState(bs, i, s));
        }
        const int count = cs.count(i) < ccap ? cs.count(i) : ccap;
        for (int s = 0; s < count; ++s) {
          const double overlap = unbondedOverlap(ps, bs, cs, i, s);
          if (overlap <= 0.0)
            continue;
          const int j = cs.partner(i, s);
          const Vec3 h = load3(cs.history, i, s);
          sum += 0.5 * Law::energy(contactLaw, ps.radius(i), ps.radius(j), overlap, dot(h, h));
        }
      },
      e);
  return e;
}

/// \brief Candidates without an intact bond that touch their particle now, over the owned
/// particles (each pair counted from both sides).
inline long long countTouchingCandidates(const ParticleState &ps, const BondState &bs, const ContactState &cs) {
  long long total = 0;
  Kokkos::parallel_reduce(
      "icedem::count_touching", RangePolicy(0, ps.nOwned),
      KOKKOS_LAMBDA(const int i, long long &sum) {
        const int count = cs.count(i) < cs.capacity ? cs.count(i) : cs.capacity;
        for (int s = 0; s < count; ++s)
          sum += unbondedOverlap(ps, bs, cs, i, s) > 0.0 ? 1 : 0;
      },
      total);
  return total;
}

} // namespace icedem
