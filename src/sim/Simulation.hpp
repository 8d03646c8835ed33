#pragma once
/// \brief The bonded-particle DEM engine: owns the device state and advances it step by step.
#include "../../kernels/Diagnostics.hpp"
#include "../../kernels/SortByCell.hpp"
#include "../../kernels/ClosingKernel.hpp"
#include "../../kernels/Halo.hpp"
#include "../io/Checkpoint.hpp"
#include "../parallel/Comm.hpp"
#include "QueueMark.hpp"
#include "Scene.hpp"

#include <map>
#include <stdexcept>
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
  /// Room for n particles (fragments apart), intact-bond counts zero.
  void resize(int n) {
    for (auto *a : {&x, &v, &w, &f, &t})
      a->resize(n);
    radius.resize(n);
    mass.resize(n);
    flags.resize(n);
    intactBonds.assign(n, 0);
  }
};

/// \brief Wall-clock seconds per labelled kernel (device fenced). Off until switched on, so the
/// engine's set-up (its first sort, list build and force evaluation, and the first launch of
/// each kernel) is never counted.
class KernelTimers {
public:
  bool enabled = false;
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

/// \brief A run that has gone unstable inside a step (positions non-finite or spread beyond any
/// cell grid): the run stops as unstable (exit status 3).
struct UnstableRun : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Simulation {
public:
  Simulation(const SimParams &params, const Scene &scene);

  /// Advances one time step. With `driftAhead` (and SimParams::fusedDrift), the closing kernel
  /// also does the next step's first half kick and drift, which that step then skips: one pass
  /// over the particles fewer, the same values bit for bit. Until a step without it, the state
  /// holds the next step's positions and half-step velocities (drifted()), and nothing that reads
  /// positions or velocities may be called: diagnostics, snapshots, checkpoints and freezing
  /// throw. The wall forces, the time and the bonds are those of the step's end either way.
  ///
  /// With `forcesAhead` too (and SimParams::forcesAhead, on one rank, the fused bond and contact
  /// kernel, no kernel timers), the next step's bond and contact kernel is launched behind the
  /// closing kernel, before the host waits for the step's loads: the device works on the next
  /// step while the host reads the loads and moves the structure (setWallMotion), and the next
  /// step launches only the wall and closing kernels. Where the closing kernel finds a rebuild
  /// due, that kernel does nothing, and the next step rebuilds and launches it again. The same
  /// values bit for bit. Until the next step the bonds and contact histories are the next step's
  /// as well, and nothing but wallForces(), time(), steps() and setWallMotion() may be called
  /// (forcesAhead() says so; intactBonds() and rebuildContacts() throw).
  void step(bool driftAhead = false, bool forcesAhead = false);
  /// `steps` steps, all but the last with the next drift fused and the next forces launched ahead.
  void advance(long long steps) {
    for (long long k = 0; k < steps; ++k)
      step(k + 1 < steps, k + 1 < steps);
  }
  /// True between a step taken with driftAhead and the next step: the positions and velocities
  /// are the next step's, after its drift.
  bool drifted() const { return drifted_; }
  /// True between a step taken with forcesAhead that launched the next step's bond and contact
  /// kernel and the next step.
  bool forcesAhead() const { return forcesAhead_; }

  double time() const { return time_; }
  long long steps() const { return steps_; }
  /// Particles of the whole run (all ranks).
  int particleCount() const { return nGlobal_; }
  /// Particles this rank owns (all of them on one rank).
  int ownedCount() const { return particles_.nOwned; }
  /// Ghost copies this rank holds of other ranks' particles.
  int ghostCount() const { return particles_.n - particles_.nOwned; }
  const Comm &comm() const { return *comm_; }
  /// Decomposition checks done (ICEDEM_CHECK_HALO=1): after rebuilds, after ghost updates.
  std::pair<long long, long long> haloChecks() const { return {haloRebuildChecks_, haloUpdateChecks_}; }
  long long bondCountInitial() const { return bondsInitial_; }
  long long intactBonds() const {
    requireNoForcesAhead("intactBonds");
    return comm_->sum(countIntactBondRows(particles_, bonds_)) / 2;
  }
  /// Intact bonds of the particles with id in [idBegin, idEnd) (bonds that leave the range count half).
  long long intactBonds(int idBegin, int idEnd) const {
    requireNoForcesAhead("intactBonds");
    return comm_->sum(countIntactBondRows(particles_, bonds_, idBegin, idEnd)) / 2;
  }
  const SimParams &params() const { return params_; }

  /// Moves wall k from now on as given (offset from its reference point, velocity): a structure
  /// whose motion the host integrates. Other walls move at their constant velocity.
  void setWallMotion(int k, const Vec3 &offset, const Vec3 &velocity);
  /// Freezes the particles with id in [idBegin, idEnd) for the rest of the run (a batch case
  /// that has finished): no forces, contacts or motion, so the kernels skip them.
  void freeze(int idBegin, int idEnd);
  /// Force on each wall from the particles at the last step (3 per wall).
  const std::vector<double> &wallForces() const { return wallForce_; }
  /// Energies, momenta and the fastest particle of the whole run (reduced over the ranks).
  Diagnostics diagnostics() const { return diagnostics(0, kAllIds); }
  Diagnostics diagnostics(int idBegin, int idEnd) const;
  double potentialEnergy() const {
    requireBondRowsSettled("potentialEnergy");
    double e = 0.0;
    withContactLaw(params_.contactModel, [&](auto law) {
      e = computePotentialEnergy(law, particles_, bonds_, contacts_, params_.bond, params_.particleContact);
    });
    return comm_->sum(e);
  }
  /// Rebuilds the contact candidates now, sorting the particles into cell order first if asked.
  void rebuildContacts(bool sort);
  long long contactRebuilds() const { return rebuilds_; }
  long long sorts() const { return sorts_; }

  /// Host copy ordered by id; with `fragments`, also each particle's fragment label. On several
  /// ranks a collective call: rank 0 gets every particle, the others an empty copy.
  HostParticles hostParticles(bool fragments = false) const;
  /// Position, velocity and force (bonds and contacts, without gravity) of the particle with
  /// global id `id`, copied from the device (from its owner, on every rank).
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
  /// A checkpoint written on any number of ranks loads on any number: with the same number the
  /// particles keep their owners, otherwise each goes to the rank whose slab holds it.
  void loadState(const CheckpointData &in, const std::string &prefix);

  /// Bytes of device memory held by the engine's arrays (particles, bonds, contact lists with
  /// their spare, cell lists, the sort's scratch).
  long long stateBytes() const;
  /// Mean number of contact candidates per particle (the current Verlet list).
  double meanContactCandidates() const;
  /// Mean number of a particle's candidates without an intact bond that touch it now.
  double meanTouchingCandidates() const;
  int bondCapacity() const { return bonds_.capacity; }
  /// The work items the bond and contact kernels take (KernelItems::Auto resolved by backend when
  /// the engine is made; fixed for the engine's life).
  KernelItems kernelItems() const { return items_; }
  /// Whether the fused kernel takes the bond rows in turn at this size (BondTurn; one rank,
  /// SimParams::bondTurnsFrom owned particles or more).
  bool takesBondTurns() const {
    return items_ == KernelItems::Fused && !distributed() && particles_.nOwned >= params_.bondTurnsFrom;
  }
  /// Whether the bond kernel writes the new state of each bond between owned particles into its
  /// lower-id row alone (BondSlotKernel::lowerRows; the bond kernel's items, one rank).
  bool writesLowerBondRows() const { return items_ != KernelItems::Fused && !distributed(); }
  /// Whether a step after which nothing reads the state launches the next step's bonds and
  /// contacts ahead (SimParams::forcesAhead, the fused kernel and drift, one rank; not while the
  /// kernel timers fence each kernel).
  bool launchesForcesAhead() const {
    return params_.forcesAhead && params_.fusedDrift && items_ == KernelItems::Fused && !distributed();
  }
  /// Whether a kernel launched ahead also closes the particles without a wall-list entry
  /// (FoldedMotion; the wall list or no walls, SimParams::foldedCloseFrom owned particles or more,
  /// and room on the device for the folded buffers).
  bool foldsClosing() const {
    const ClosingItems form = resolveClosingItems(closing_);
    return launchesForcesAhead() && (form == ClosingItems::WallList || nWalls_ == 0) &&
           particles_.nOwned >= params_.foldedCloseFrom && !foldUnavailable_;
  }
  /// The closing kernel's passes (ClosingItems::Auto resolved by backend).
  ClosingItems closingItems() const { return closing_; }
  /// Bytes in use on the GPU (all allocations of the process and the runtime); -1 without one.
  static long long deviceBytesInUse();
  /// Memory free for the simulation's arrays: the device's (cudaMemGetInfo) on CUDA, the host's
  /// available memory (MemAvailable of /proc/meminfo) otherwise; -1 where unknown.
  static long long deviceBytesFree();
  /// Host memory available (MemAvailable), -1 where unknown.
  static long long hostBytesFree();
  /// Whether the folded buffers of `particles` (72 B each) fit in `freeBytes` of device memory
  /// beside the room that the steps after may take (kFoldRoomBytesPerParticle and
  /// kFoldRoomFixedBytes); a negative `freeBytes` (unknown) fits.
  static bool foldBuffersFit(long long freeBytes, long long particles);
  /// What a sort and a contact-list rebuild may add to the held state (a sheet of 1e6 particles and
  /// more, its fields of slots sorted one slot at a time: 52 B a particle measured), and contact
  /// rows grown by four slots in rubble (128 B): left free beside the folded buffers, so that a
  /// card filled by a sheet runs its steps in place rather than fail at a later sort. Fields of at
  /// most 16 MiB are sorted whole (kFoldRoomFixedBytes: two of them).
  static constexpr long long kFoldRoomBytesPerParticle = 180, kFoldRoomFixedBytes = 32ll << 20;

  KernelTimers &timers() { return timers_; }
  const KernelTimers &timers() const { return timers_; }
  const ParticleState &particles() const { return particles_; }
  const BondState &bonds() const { return bonds_; }

private:
  /// Bonds, contacts, then the closing kernel (water, walls, and with `kick` the second half kick);
  /// with `forcesAhead` (see step()) the next step's bonds and contacts behind it.
  void computeForces(double atTime, bool kick, bool driftAhead = false, bool forcesAhead = false);
  /// The turn of the next fused bond evaluation (BondTurn), and the rows that hold the bonds'
  /// current state after it.
  BondTurn takeBondTurn();
  /// The folded buffers (foldX_, foldV_, foldW_) sized to the particles, allocated where they are
  /// not; false, and no folding from then on, where the device has no room for them.
  bool foldBuffersReady();
  /// Both rows of every bond made to hold its current state (settleBondRows).
  void settleBonds();
  /// Throws std::logic_error naming `what` when the state is drifted().
  void requireSettled(const char *what) const;
  /// Throws where the bonds' rows are in a turn (bondRows_): the state is read after a step taken
  /// with forcesAhead.
  void requireBondRowsSettled(const char *what) const;
  /// Throws std::logic_error naming `what` when the next step's bonds have been launched.
  void requireNoForcesAhead(const char *what) const;

  // MPI domain decomposition (src/sim/Distributed.cpp): slabs along one axis, a ghost layer
  // one contact range plus skin deep, migration at every contact-list rebuild.
  bool distributed() const { return comm_->distributed(); }
  /// The slabs from the scene's particles (equal counts per rank), and this rank's share of them.
  void distributeScene(const Scene &scene, const std::vector<int> &rowCount);
  /// Records of the owned particles (host, flat, RecordLayout order).
  std::vector<double> ownedRecords() const;
  /// Takes `records` (count of them) as this rank's owned particles: fetches the ghosts from
  /// the neighbouring ranks and rebuilds every device array. `contactsMustBeHeld`: the contact
  /// rows are the live list (a restart), not one about to be rebuilt.
  void assemble(std::vector<double> records, int count, bool contactsMustBeHeld = true);
  /// Sends the particles that have left this rank's slab to the neighbour, then assembles.
  void migrate();
  /// Position, velocity and spin of every ghost from its owner (each step without a rebuild).
  void updateGhosts();
  int ownerOf(double coordinate) const;
  int leftRank() const { return comm_->rank() > 0 ? comm_->rank() - 1 : -1; }
  int rightRank() const { return comm_->rank() + 1 < comm_->size() ? comm_->rank() + 1 : -1; }
  /// ICEDEM_CHECK_HALO=1: checks the decomposition against a brute-force gather of every particle
  /// (each owned once; ghosts exact copies of their owners; after a rebuild, every particle in
  /// reach of an owned one held). Throws std::logic_error on a mismatch.
  void checkHalo(bool afterRebuild);
  void saveDistributed(CheckpointData &out, const std::string &prefix) const;
  void loadDistributed(const CheckpointData &in, const std::string &prefix, int bondCap, int contactCap);
  HostParticles hostParticlesDistributed(bool fragments) const;
  int recordLength() const;

  const Comm *comm_ = &Comm::world();
  int nGlobal_ = 0;
  double slabLo_ = -1e300, slabHi_ = 1e300, ghostWidth_ = 0.0;
  std::vector<double> slabBounds_; ///< size() + 1 bounds of the ranks' slabs
  IntView sendLeft_, sendRight_, indexOfId_;
  /// Per-step ghost state (x, v, w) to and from each neighbour, sized at every rebuild; the host
  /// copies are the MPI buffers.
  struct GhostBuffers {
    RecordView device;
    RecordView::HostMirror host;
  };
  GhostBuffers toLeft_, toRight_, fromLeftBuf_, fromRightBuf_;
  int fromLeft_ = 0, fromRight_ = 0;
  bool checkHalo_ = false;
  long long haloRebuildChecks_ = 0, haloUpdateChecks_ = 0;

  SimParams params_;
  KernelItems items_ = KernelItems::Particle;
  ClosingItems closing_ = ClosingItems::Reduce;
  bool drifted_ = false;     ///< the closing kernel of the last step has done this step's drift
  bool forcesAhead_ = false; ///< this step's bond and contact kernel was launched by the last step
  /// The closing kernel's sums (3 a wall + 1), written by the device into host-readable memory.
  Kokkos::View<long long *, SumsSpace> closingSums_;
  /// The largest squared displacement's bits of the closing kernels that launched the next step's
  /// bonds and contacts ahead, in device memory, for their RebuildGuard: one word for the steps of
  /// each parity.
  Kokkos::View<long long *, MemSpace> displacementCopy_;
  /// The closing kernel's rows of sums by team (TeamSums), host-readable.
  Kokkos::View<long long *, SumsSpace> closingTeamRows_;
  /// The folded buffers (FoldedMotion): a folded step's new x, v and w, swapped with the state's
  /// after its closing kernel; allocated with the first kernel launched ahead.
  Vec3View foldX_, foldV_, foldW_;
  /// The folded bond and contact kernels' flags (FoldedMotion::flag), one word for the steps of each
  /// parity, in device memory.
  Kokkos::View<long long *, MemSpace> foldFlags_;
  bool aheadFolded_ = false;     ///< this step's bond and contact kernel, launched ahead, closed the unlisted particles
  bool foldUnavailable_ = false; ///< the folded buffers did not fit in the device's memory
  QueueMark closed_;             ///< the queue after the last closing kernel
  WallList wallList_;            ///< ClosingItems::WallList: the particles within reach of a wall
  bool wallListStale_ = true;    ///< built before the next wall forces (the particles were reordered)
  Vec3 wallListOffset_[kMaxWalls]; ///< the walls' offsets when the list was built
  ParticleState particles_;
  BondState bonds_;
  /// Which bond rows hold the current incremental state: after a fused step in a turn, one of
  /// each bond's two rows (BondTurn); both again once a step after which the state is read ends.
  BondRowsCurrent bondRows_ = BondRowsCurrent::Both;
  BondRowsCurrent bondRowsBeforeAhead_ = BondRowsCurrent::Both; ///< before the turn of a kernel launched ahead
  ContactState contacts_;
  CellList cells_;
  SortScratch sortScratch_; ///< a small system's sorts gather through it and allocate nothing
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
