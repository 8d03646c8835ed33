#pragma once
/// \brief Particle, bond and contact state as Kokkos Views (structure of arrays, SI, FP64).
#include "Types.hpp"
#include "models/WallGeometry.hpp"

namespace icedem {

/// \brief Motion class of a particle.
enum ParticleFlag : int {
  kFree = 0,   ///< integrated from its forces
  kFixed = 1,  ///< never moves
  kDriven = 2, ///< moves at the prescribed boundary velocity
  kFrozen = 3, ///< a batch case that has finished: no forces, no contacts, never moves again
};

using Vec3View = Kokkos::View<double *[3], MemSpace>;
using ScalarView = Kokkos::View<double *, MemSpace>;
using IntView = Kokkos::View<int *, MemSpace>;

/// \brief Per-particle arrays. Index order changes on sort-by-cell; `id` does not.
struct ParticleState {
  int n = 0;              ///< particles held: owned first, then ghosts (copies of other ranks' particles)
  int nOwned = 0;         ///< particles this rank integrates and computes forces for (n without MPI)
  Vec3View x, v, w, f, t; ///< position, velocity, angular velocity, force, torque
  Vec3View xRef;          ///< position at the last contact-list build
  ScalarView radius, mass, inertia;
  IntView id, flags;

  void allocate(int count, int owned = -1) {
    n = count;
    nOwned = owned < 0 ? count : owned;
    x = Vec3View("icedem::x", n);
    v = Vec3View("icedem::v", n);
    w = Vec3View("icedem::w", n);
    f = Vec3View("icedem::f", n);
    t = Vec3View("icedem::t", n);
    xRef = Vec3View("icedem::xRef", n);
    radius = ScalarView("icedem::radius", n);
    mass = ScalarView("icedem::mass", n);
    inertia = ScalarView("icedem::inertia", n);
    id = IntView("icedem::id", n);
    flags = IntView("icedem::flags", n);
  }
};

/// \brief Bond rows: each bond appears in both particles' rows, its incremental state stored in
/// the canonical frame (acting on the lower-id particle) so that both rows hold the same numbers.
struct BondState {
  int capacity = 0;
  Kokkos::View<int **, MemSpace> partner;          ///< partner index, -1 for an empty slot
  Kokkos::View<unsigned char **, MemSpace> intact; ///< 1 while the bond holds
  Kokkos::View<double **, MemSpace> restLength;
  Kokkos::View<double **[3], MemSpace> shear, bending;
  Kokkos::View<double **, MemSpace> twist;

  void allocate(int n, int cap) {
    capacity = cap;
    partner = Kokkos::View<int **, MemSpace>("icedem::bondPartner", n, cap);
    Kokkos::deep_copy(partner, -1);
    intact = Kokkos::View<unsigned char **, MemSpace>("icedem::bondIntact", n, cap);
    restLength = Kokkos::View<double **, MemSpace>("icedem::bondRestLength", n, cap);
    shear = Kokkos::View<double **[3], MemSpace>("icedem::bondShear", n, cap);
    bending = Kokkos::View<double **[3], MemSpace>("icedem::bondBending", n, cap);
    twist = Kokkos::View<double **, MemSpace>("icedem::bondTwist", n, cap);
  }
};

/// \brief Verlet contact candidates (full list) with tangential history per slot, and the
/// tangential history of every particle against every wall.
struct ContactState {
  int capacity = 0;
  IntView count;                                ///< candidates per particle
  Kokkos::View<int **, MemSpace> partner;       ///< candidate index
  Kokkos::View<int **, MemSpace> partnerId;     ///< candidate global id (history key)
  Kokkos::View<double **[3], MemSpace> history; ///< tangential spring displacement
  Kokkos::View<double **[3], MemSpace> wallHistory;

  /// nWalls < 0: no wall-history array (the caller shares an existing one).
  void allocate(int n, int cap, int nWalls) {
    capacity = cap;
    count = IntView("icedem::contactCount", n);
    partner = Kokkos::View<int **, MemSpace>("icedem::contactPartner", n, cap);
    partnerId = Kokkos::View<int **, MemSpace>("icedem::contactPartnerId", n, cap);
    Kokkos::deep_copy(partnerId, -1);
    history = Kokkos::View<double **[3], MemSpace>("icedem::contactHistory", n, cap);
    if (nWalls >= 0)
      wallHistory = Kokkos::View<double **[3], MemSpace>("icedem::wallHistory", n, nWalls > 0 ? nWalls : 1);
  }
};

using WallView = Kokkos::View<Wall *, MemSpace>;

} // namespace icedem
