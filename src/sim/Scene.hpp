#pragma once
/// \brief Host-side description of what is simulated (built once, then handed to Simulation).
#include "../../kernels/State.hpp"
#include "../../kernels/models/ContactLaw.hpp"
#include "../../kernels/models/ParallelBond.hpp"
#include "../../kernels/models/WaterLaw.hpp"
#include <array>
#include <limits>
#include <string>
#include <vector>

namespace icedem {

/// \brief A case file's three numbers (x, y, z) as a vector.
inline Vec3 toVec3(const std::array<double, 3> &a) { return {a[0], a[1], a[2]}; }

struct SceneParticle {
  Vec3 x, v, w;
  double radius = 0.0, density = 0.0;
  int flag = kFree;
  /// A solid sphere's mass and moment of inertia, as the engine stores them.
  double mass() const { return density * 4.0 / 3.0 * M_PI * radius * radius * radius; }
  double inertia() const { return 0.4 * mass() * radius * radius; }
};

/// \brief A bond between particles i and j (scene indices); rest length = initial distance.
struct SceneBond {
  int i, j;
};

/// \brief What a wall is to the run: a plain boundary, the structure whose load is recorded and
/// which moves on its spring model, or the loader of a bending test.
enum class WallRole : int { Boundary = 0, Structure = 1, Loader = 2 };

struct Scene {
  std::vector<SceneParticle> particles;
  std::vector<SceneBond> bonds;
  std::vector<Wall> walls;
  std::vector<std::string> wallNames;
  std::vector<WallRole> wallRoles; ///< one per wall; missing ones are boundaries
  Vec3 beamExtents;                ///< modelled extents of a [beam] sample (zero without one)

  /// Adds a wall with its name (its columns in the records) and its role.
  void addWall(const Wall &w, const std::string &name, WallRole role = WallRole::Boundary) {
    wallRoles.resize(walls.size(), WallRole::Boundary);
    walls.push_back(w);
    wallNames.push_back(name);
    wallRoles.push_back(role);
  }
  WallRole role(size_t k) const { return k < wallRoles.size() ? wallRoles[k] : WallRole::Boundary; }
};

/// \brief Every bond row of a scene in the engine's slot order: f(particle, slot, partner, rest
/// length) for each bond, first in the row of i, then in the row of j.
template <class F> void forEachBondRow(const Scene &scene, F &&f) {
  std::vector<int> filled(scene.particles.size(), 0);
  for (const auto &b : scene.bonds) {
    const double length = norm(scene.particles[b.j].x - scene.particles[b.i].x);
    f(b.i, filled[b.i]++, b.j, length);
    f(b.j, filled[b.j]++, b.i, length);
  }
}

/// \brief Laws and numerical settings of a run.
struct SimParams {
  ContactLaw particleContact, wallContact;
  ContactModel contactModel = ContactModel::Linear; ///< the law of both contact pair types
  BondLaw bond;
  Vec3 gravity{0.0, 0.0, -9.81};
  bool water = false; ///< buoyancy and drag below the sea level
  WaterLaw waterLaw;
  Vec3 driveVelocity{};
  double dt = 0.0;                                ///< time step [s]
  double skin = 0.0;                              ///< Verlet skin [m]
  int sortInterval = 100;                         ///< steps between sort-by-cell; 0 = never
  int contactCapacity = 12;                       ///< first size of the candidate rows (grows on overflow)
  int decompositionAxis = 1;                      ///< MPI runs: the axis cut into one slab per rank (0 x, 1 y)
  KernelItems kernelItems = KernelItems::Auto;    ///< work items of the bond and contact kernels (no effect on results)
  ClosingItems closingItems = ClosingItems::Auto; ///< passes of the closing kernel (no effect on results)
  bool fusedDrift = true; ///< steps that allow it do the next drift in the closing kernel (no effect on results)
  /// Steps that allow it launch the next step's bond and contact kernel before the host has read
  /// their loads (no effect on results). On by default on a GPU, where it gains (measured); off on
  /// a host backend, where it gains nothing (measured; docs/performance.md).
  bool forcesAhead = kDeviceMemory;
  /// With forcesAhead, a step whose bonds and contacts were launched ahead evaluates the listed
  /// wall contacts in its closing kernel below this many owned particles (one kernel fewer on the
  /// step's critical path) and in a kernel of their own from it on (a leaner closing kernel). The
  /// crossover measured on a GPU lies between 1e5 and 2e5 particles (docs/performance.md). No
  /// effect on results.
  int wallsInClosingBelow = 150000;
  /// The fused kernel takes the bond rows in turn (BondTurn: each bond's state read once and
  /// written once a step) from this many owned particles on, and keeps each end on its own row
  /// below. On a GPU the crossover measured lies between 1e4 and 1e5 particles (the turn's loads
  /// lengthen a small sheet's chains; docs/performance.md); a host backend, whose default is the
  /// bond kernel, takes turns at every size. No effect on results.
  int bondTurnsFrom = kDeviceMemory ? 50000 : 0;
  /// A bond and contact kernel launched ahead also closes (water, kick, drift) the particles
  /// without a wall-list entry, and the next closing kernel only the listed ones (FoldedMotion),
  /// from this many owned particles on (run.folded_close). On a GPU the crossover measured lies
  /// between 20 060 particles (a loss: the closing kernel's length is set by its listed particles'
  /// wall contacts) and 30 144 (docs/performance.md); a host backend folds at every size, so the
  /// CPU tests run it. No effect on results: the closing arithmetic is rounded product by product
  /// (mulRn), so the kernels give the same bits on a GPU too.
  int foldedCloseFrom = kDeviceMemory ? 25000 : 0;
};

/// \brief SimParams::foldedCloseFrom by the name run.folded_close and `icedem bench --fold` give:
/// "auto" (the engine's threshold), "on" (every size) or "off" (never).
inline int foldedCloseFromNamed(const std::string &name) {
  if (name == "on")
    return 0;
  if (name == "off")
    return std::numeric_limits<int>::max();
  return SimParams{}.foldedCloseFrom;
}

/// \brief Stable time-step bound of the stiffest spring on the lightest particle:
/// omega_max^2 <= 2 z k_eff / m_min (Gershgorin, z = 12 springs per particle, k_eff the larger of
/// K_n and 2.5 K_s, the latter for the rolling mode of a sphere pair), dt_bound = 2 / omega_max.
struct TimeStepBound {
  double bound = 0.0, stiffness = 0.0, mass = 0.0;
};
TimeStepBound stableTimeStep(const SimParams &params, const Scene &scene);

} // namespace icedem
