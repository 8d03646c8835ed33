#pragma once
/// \brief The bonded-particle DEM engine: owns the device state and advances it step by step.
#include "../../kernels/Diagnostics.hpp"
#include "../../kernels/SortByCell.hpp"
#include "../../kernels/ClosingKernel.hpp"
#include "../io/Checkpoint.hpp"
#include "Scene.hpp"

#include <map>
#include <string>
#include <vector>

namespace icedem {

/// \brief Host copy of the particle state, ordered by particle id.
struct HostParticles {
  std::vector<Vec3> x, v, w, f, t;
  std::vector<double> radius, mass;
  std::vector<int> flags;
  std::vector<int> intactBonds;
  std::vector<int> fragment; ///< smallest id of the particle's fragment (filled on request)
};

/// \brief Wall-clock seconds per labelled kernel (device fenced).
class KernelTimers {
public:
  bool enabled = true;
  template <class F> void time(const char *label, F &&f) {
    if (!enabled) {
      f();
      return;
    }
    Kokkos::Timer timer;
    f();
    Kokkos::fence();
    seconds_[label] += timer.seconds();
  }
  const std::map<std::string, double> &seconds() const { return seconds_; }

private:
  std::map<std::string, double> seconds_;
};

class Simulation {
public:
  Simulation(const SimParams &params, const Scene &scene);

  /// Advances one time step.
  void step();
  void advance(long long steps) {
    for (long long k = 0; k < steps; ++k)
      step();
  }

  double time() const { return time_; }
  long long steps() const { return steps_; }
  int particleCount() const { return particles_.n; }
  long long bondCountInitial() const { return bondsInitial_; }
  long long intactBonds() const { return countIntactBondRows(particles_, bonds_) / 2; }
  /// Intact bonds of the particles with id in [idBegin, idEnd) (bonds that leave the range count half).
  long long intactBonds(int idBegin, int idEnd) const {
    return countIntactBondRows(particles_, bonds_, idBegin, idEnd) / 2;
  }
  const SimParams &params() const { return params_; }

  /// Moves wall k from now on as given (offset from its reference point, velocity): a structure
  /// whose motion the host integrates. Other walls move at their constant velocity.
  void setWallMotion(int k, const Vec3 &offset, const Vec3 &velocity);
  /// Force on each wall from the particles at the last step (3 per wall).
  const std::vector<double> &wallForces() const { return wallForce_; }
  Diagnostics diagnostics() const { return computeDiagnostics(particles_); }
  Diagnostics diagnostics(int idBegin, int idEnd) const { return computeDiagnostics(particles_, idBegin, idEnd); }
  double potentialEnergy() const {
    return computePotentialEnergy(particles_, bonds_, contacts_, params_.bond, params_.particleContact);
  }
  /// Rebuilds the contact candidates now, sorting the particles into cell order first if asked.
  void rebuildContacts(bool sort);
  long long contactRebuilds() const { return rebuilds_; }
  long long sorts() const { return sorts_; }

  /// Host copy ordered by id; with `fragments`, also each particle's fragment label.
  HostParticles hostParticles(bool fragments = false) const;
  /// Position, velocity and force (bonds and contacts, without gravity) of the particle with
  /// global id `id`, copied from the device.
  struct ProbeState {
    Vec3 x, v, f;
  };
  ProbeState probe(int id) const;
  /// Contact candidates per particle id, as partner ids (for tests).
  std::vector<std::vector<int>> hostContactCandidates() const;
  /// Tangential history of particle id `a` towards id `b` (zero if not a candidate).
  Vec3 contactHistory(int a, int b) const;

  /// Everything the next step depends on (particle, bond and contact arrays in their current
  /// order, counters, wall motion, the predicted displacement), under `prefix` in `out`.
  void saveState(CheckpointData &out, const std::string &prefix) const;
  /// Replaces the state by a saved one of the same scene; the run then continues bit for bit.
  void loadState(const CheckpointData &in, const std::string &prefix);

  /// Bytes of device memory held by the engine's arrays (particles, bonds, contact lists with
  /// their spare, cell lists).
  long long stateBytes() const;
  /// Mean number of contact candidates per particle (the current Verlet list).
  double meanContactCandidates() const;
  int bondCapacity() const { return bonds_.capacity; }
  /// Bytes in use on the GPU (all allocations of the process and the runtime); -1 without one.
  static long long deviceBytesInUse();

  KernelTimers &timers() { return timers_; }
  const ParticleState &particles() const { return particles_; }
  const BondState &bonds() const { return bonds_; }

private:
  /// Bonds, contacts, then the closing kernel (water, walls, and with `kick` the second half kick).
  void computeForces(double atTime, bool kick);
  /// Calls f(name, view) for every state array a checkpoint holds (one list for save and load).
  template <class F> void visitStateArrays(F &&f) const;

  SimParams params_;
  ParticleState particles_;
  BondState bonds_;
  ContactState contacts_;
  CellList cells_;
  WallView walls_;
  int nWalls_ = 0;
  WallMotion motion_;
  std::vector<bool> externalMotion_;
  std::vector<Vec3> wallVelocity_;
  double rMax_ = 0.0;
  double nextDisplacement2_ = 0.0; ///< squared, since the last build, after the next drift
  double time_ = 0.0;
  long long steps_ = 0, bondsInitial_ = 0, rebuilds_ = 0, sorts_ = 0;
  long long lastSortStep_ = 0;
  std::vector<double> wallForce_;
  KernelTimers timers_;
};

} // namespace icedem
