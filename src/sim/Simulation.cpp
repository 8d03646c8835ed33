#include "Simulation.hpp"

#include "../../kernels/BondForces.hpp"
#include "../../kernels/ContactForces.hpp"
#include "../../kernels/Fragments.hpp"
#include "../../kernels/Integrate.hpp"
#include "../../kernels/NeighborList.hpp"
#include "StateCheckpoint.hpp"

#if defined(KOKKOS_ENABLE_CUDA)
#include <cuda_runtime.h>
#endif

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

namespace icedem {

TimeStepBound stableTimeStep(const SimParams &params, const Scene &scene) {
  TimeStepBound out;
  if (scene.particles.empty())
    return out;
  double rMin = 1e300, rMax = 0.0, mMin = 1e300;
  for (const auto &p : scene.particles) {
    rMin = std::min(rMin, p.radius);
    rMax = std::max(rMax, p.radius);
    mMin = std::min(mMin, p.mass());
  }
  auto effective = [](double kn, double ks) { return std::max(kn, 2.5 * ks); };
  double k = 0.0;
  const double radii[2] = {rMin, rMax};
  // Contacts: the tangent stiffness at an overlap of a tenth of the smaller radius (the linear
  // law's is the same at every overlap; Hertz's grows as the square root of the overlap).
  withContactLaw(params.contactModel, [&](auto law) {
    using Law = decltype(law);
    for (double a : radii) {
      for (double b : radii) {
        const double kc = Law::stiffness(params.particleContact, a, b, 0.1 * std::min(a, b));
        k = std::max(k, effective(kc, params.particleContact.ksRatio * kc));
      }
      const double kw = Law::stiffness(params.wallContact, a, 0.0, 0.1 * a);
      k = std::max(k, effective(kw, params.wallContact.ksRatio * kw));
    }
  });
  for (const auto &b : scene.bonds) {
    const BondSection s = bondSection(params.bond, scene.particles[b.i].radius, scene.particles[b.j].radius);
    k = std::max(k, effective(s.knBar * s.A, s.ksBar * s.A));
  }
  const double z = 12.0;
  out.stiffness = k;
  out.mass = mMin;
  out.bound = 2.0 / std::sqrt(2.0 * z * k / mMin);
  return out;
}

Simulation::Simulation(const SimParams &params, const Scene &scene) : params_(params) {
  const int n = int(scene.particles.size());
  if (n == 0)
    throw std::invalid_argument("Simulation: the scene has no particles");
  nGlobal_ = n;
  for (const auto &p : scene.particles)
    rMax_ = std::max(rMax_, p.radius);
  // Bond rows: each bond in both particles' rows.
  std::vector<int> rowCount(n, 0);
  for (const auto &b : scene.bonds) {
    if (b.i < 0 || b.j < 0 || b.i >= n || b.j >= n || b.i == b.j)
      throw std::invalid_argument("Simulation: bond with invalid particle indices");
    ++rowCount[b.i];
    ++rowCount[b.j];
  }
  bondsInitial_ = (long long)scene.bonds.size();
  // A sheet's particles are alike: the constants of a bond between two like its first bonded
  // particle are worked out once (the same bits as per bond).
  if (!scene.bonds.empty()) {
    const SceneParticle &p = scene.particles[size_t(scene.bonds[0].i)];
    params_.bond = withCommonParticle(params_.bond, p.radius, p.mass(), p.inertia());
  }
  nWalls_ = int(scene.walls.size());
  if (nWalls_ > kMaxWalls)
    throw std::invalid_argument("Simulation: at most " + std::to_string(kMaxWalls) + " walls");
  externalMotion_.assign(nWalls_, false);
  walls_ = WallView("icedem::walls", std::max(1, nWalls_));
  auto wh = Kokkos::create_mirror_view(walls_);
  for (int k = 0; k < nWalls_; ++k) {
    Wall wall = scene.walls[k];
    wall.axis = (1.0 / norm(wall.axis)) * wall.axis;
    setRevolutionBounds(wall);
    wh(k) = wall;
    wallVelocity_.push_back(wall.velocity);
  }
  Kokkos::deep_copy(walls_, wh);
  wallForce_.assign(3 * nWalls_, 0.0);
  closingSums_ = Kokkos::View<long long *, SumsSpace>("icedem::closing_sums", 3 * nWalls_ + 1);
  displacementCopy_ = Kokkos::View<long long *, MemSpace>("icedem::displacement_copy", 2);
  foldFlags_ = Kokkos::View<long long *, MemSpace>("icedem::fold_flags", 2);
  // Rows for the closing kernel's teams to leave their sums in (one wall or four; TeamSums): at
  // most n + 1 items (a folded step's closing kernel takes the listed particles and the flag).
  closingTeamRows_ = Kokkos::View<long long *, SumsSpace>(
      "icedem::closing_team_sums", size_t(closingTeamsFor(std::max(1, n) + 1, kDeviceMemory).league) * (3 * 4 + 1));

  // The kernels' work items, fixed for the engine: the fused kernel writes no force rows, so
  // they are allocated without slots.
  items_ = resolveKernelItems(params_.kernelItems);
  closing_ = params_.closingItems; // Auto is resolved at each step, by the particles then owned
  bonds_.forceRows = items_ != KernelItems::Fused;
  if (distributed()) {
    distributeScene(scene, rowCount);
  } else {
    particles_.allocate(n);
    auto x = Kokkos::create_mirror_view(particles_.x);
    auto v = Kokkos::create_mirror_view(particles_.v);
    auto w = Kokkos::create_mirror_view(particles_.w);
    auto radius = Kokkos::create_mirror_view(particles_.radius);
    auto mass = Kokkos::create_mirror_view(particles_.mass);
    auto inertia = Kokkos::create_mirror_view(particles_.inertia);
    auto id = Kokkos::create_mirror_view(particles_.id);
    auto flags = Kokkos::create_mirror_view(particles_.flags);
    for (int i = 0; i < n; ++i) {
      const auto &p = scene.particles[i];
      store3(x, i, p.x);
      store3(v, i, p.v);
      store3(w, i, p.w);
      radius(i) = p.radius;
      mass(i) = p.mass();
      inertia(i) = p.inertia();
      id(i) = i;
      flags(i) = p.flag;
    }
    Kokkos::deep_copy(particles_.x, x);
    Kokkos::deep_copy(particles_.v, v);
    Kokkos::deep_copy(particles_.w, w);
    Kokkos::deep_copy(particles_.radius, radius);
    Kokkos::deep_copy(particles_.mass, mass);
    Kokkos::deep_copy(particles_.inertia, inertia);
    Kokkos::deep_copy(particles_.id, id);
    Kokkos::deep_copy(particles_.flags, flags);

    const int cap = std::max(1, *std::max_element(rowCount.begin(), rowCount.end()));
    bonds_.allocate(n, cap);
    auto partner = Kokkos::create_mirror_view(bonds_.partner);
    auto intact = Kokkos::create_mirror_view(bonds_.intact);
    auto rest = Kokkos::create_mirror_view(bonds_.restLength);
    Kokkos::deep_copy(partner, -1);
    forEachBondRow(scene, [&](int a, int s, int c, double length) {
      partner(a, s) = c;
      intact(a, s) = 1;
      rest(a, s) = length;
    });
    Kokkos::deep_copy(bonds_.partner, partner);
    Kokkos::deep_copy(bonds_.intact, intact);
    Kokkos::deep_copy(bonds_.restLength, rest);
    computeBondMirrors(particles_, bonds_);
    contacts_.allocate(n, params_.contactCapacity, nWalls_);
  }
  rebuildContacts(params_.sortInterval > 0);
  computeForces(0.0, false);
}

void Simulation::rebuildContacts(bool sort) {
  requireNoForcesAhead("rebuildContacts");
  const int n = particles_.n;
  // Bounding box of the particles.
  double lo[3], hi[3];
  timers_.time("icedem::bounds", [&] { particleBounds(particles_, lo, hi); });
  CellGrid grid;
  double size = 2.0 * rMax_ + params_.skin;
  for (int d = 0; d < 3; ++d)
    if (n > 0 && !(std::isfinite(lo[d]) && std::isfinite(hi[d]) && hi[d] - lo[d] < 1e12))
      throw UnstableRun("step " + std::to_string(steps_) + ": particles spread over " + std::to_string(hi[d] - lo[d]) +
                        " m along axis " + std::to_string(d) + " (non-finite or runaway positions)");
  long long cells = 0;
  const long long cellLimit = std::max<long long>(8LL * n, 4096);
  for (;;) {
    long long dims[3];
    double product = 1.0;
    for (int d = 0; d < 3; ++d) {
      const double cellsAlong = std::floor((hi[d] - lo[d]) / size) + 1.0;
      product *= cellsAlong;
      dims[d] = cellsAlong < 1e9 ? (long long)cellsAlong : (long long)1e9;
    }
    cells = product <= double(cellLimit) ? dims[0] * dims[1] * dims[2] : cellLimit + 1;
    if (cells <= cellLimit) {
      grid.nx = int(dims[0]);
      grid.ny = int(dims[1]);
      grid.nz = int(dims[2]);
      break;
    }
    size *= 1.5; // a sparse, spread-out system: coarser cells
  }
  grid.ox = lo[0];
  grid.oy = lo[1];
  grid.oz = lo[2];
  grid.invSize = 1.0 / size;

  timers_.time("icedem::sort_by_cell", [&] {
    timers_.time("icedem::cell_list", [&] { buildCellList(particles_, grid, cells_); });
    // On several ranks the owned particles must stay ahead of the ghosts: no sort (the order of
    // the particles changes no result, only the memory locality).
    if (sort && !distributed()) {
      timers_.time("icedem::sort_permute", [&] {
        permuteParticles(particles_, bonds_, contacts_, cells_.order, kSortBySlotAbove, &sortScratch_);
      });
      timers_.time("icedem::cell_list", [&] { cellListInItsOrder(cells_, n); });
      ++sorts_;
      lastSortStep_ = steps_;
    }
  });
  timers_.time("icedem::contact_candidates", [&] {
    // Rows of up to kInPlaceContactSlots are rebuilt in place, each from its own old row (no
    // second list: the most a rebuild holds is the state). Longer rows, and rows that outgrow
    // their capacity, are built beside the old list, which lends them the tangential history,
    // and then replace it. Both builds give the same list, slot for slot.
    const ContactState previous = contacts_;
    ContactState fresh;
    // The largest row of all ranks: every rank keeps the same capacity (the records that
    // migrate hold that many contact slots).
    int maxCount = 0;
    if (previous.capacity <= kInPlaceContactSlots && int(previous.count.extent(0)) == n) {
      fresh = previous;
      maxCount = int(comm_->max((long long)rebuildContactCandidatesInPlace(particles_, cells_, params_.skin, fresh)));
    } else {
      fresh.allocate(n, previous.capacity, -1);
      fresh.wallHistory = previous.wallHistory;
      maxCount = int(comm_->max((long long)buildContactCandidates(particles_, cells_, params_.skin, fresh, previous)));
    }
    if (maxCount > fresh.capacity) {
      fresh = ContactState{};
      fresh.allocate(n, maxCount + maxCount / 4 + 1, -1);
      fresh.wallHistory = previous.wallHistory;
      buildContactCandidates(particles_, cells_, params_.skin, fresh, previous);
    }
    contacts_ = fresh;
    setReferencePositions(particles_);
    wallListStale_ = true;
  });
  ++rebuilds_;
}

void Simulation::computeForces(double atTime, bool kick, bool driftAhead, bool forcesAhead) {
  const double dt = params_.dt;
  // The displacement words of this step's closing kernel and the next one's (by the steps'
  // parity): each step's fused kernel zeroes its own step's word, into which that step's closing
  // kernel then writes, and the kernel launched ahead tests the word of the closing kernel before.
  const long long stepNumber = steps_ + 1;
  long long *const word = displacementCopy_.data() + (stepNumber & 1);
  long long *const nextWord = displacementCopy_.data() + ((stepNumber + 1) & 1);
  // The flag words of the folded kernels (FoldedMotion): each fused kernel zeroes the word that the
  // one after it will gather into, which no other kernel between them reads or writes.
  long long *const nextFlag = foldsClosing() ? foldFlags_.data() + ((stepNumber + 1) & 1) : nullptr;
  const KernelItems items = kernelItems();
  for (int k = 0; k < nWalls_; ++k)
    if (!externalMotion_[k]) {
      motion_.offset[k] = atTime * wallVelocity_[k];
      motion_.velocity[k] = wallVelocity_[k];
    }
  ClosingSettings s;
  s.wallLaw = params_.wallContact;
  s.motion = motion_;
  s.water = params_.water;
  s.waterLaw = params_.waterLaw;
  s.gravity = params_.gravity;
  s.driveVelocity = params_.driveVelocity;
  s.dt = dt;
  s.nWalls = nWalls_;
  s.kick = kick;
  s.drift = kick && driftAhead;
  const ClosingItems form = resolveClosingItems(closing_);
  const bool listed = form == ClosingItems::WallList && nWalls_ > 0;
  bool listBuilt = false;
  if (listed) {
    // The list is built again after a reordering and when a wall has moved by half a skin since.
    const double half2 = 0.25 * params_.skin * params_.skin;
    bool moved = false;
    for (int k = 0; k < nWalls_; ++k) {
      const Vec3 d = motion_.offset[k] - wallListOffset_[k];
      moved = moved || dot(d, d) > half2;
    }
    if (wallListStale_ || moved)
      timers_.time("icedem::wall_list", [&] {
        buildWallList(particles_, contacts_, walls_, motion_, nWalls_, 1.5 * params_.skin, wallList_);
        for (int k = 0; k < nWalls_; ++k)
          wallListOffset_[k] = motion_.offset[k];
        wallListStale_ = false;
        listBuilt = true;
      });
  }
  const bool wallsInClosing = forcesAhead_ && listed && particles_.nOwned < params_.wallsInClosingBelow;
  // Launching the next step's bonds and contacts behind the closing kernel, its sums go to
  // host-readable memory in place, and the host waits for them after that launch.
  const bool launchAhead = forcesAhead && s.drift && launchesForcesAhead() && !timers_.enabled;
  // The wall list (or no walls) lets the kernel launched ahead close the particles without an
  // entry; this step then closes the listed ones, unless the list has been built again since.
  const bool foldable = foldsClosing();
  const bool closeFolded = forcesAhead_ && aheadFolded_ && launchAhead && foldable && !listBuilt;
  withContactLaw(params_.contactModel, [&](auto law) {
    using Law = decltype(law);
    if (forcesAhead_) {
      // The bonds and contacts were launched with the last step's closing kernel: the walls alone,
      // now that the structure has moved (the same functor as the fused kernel's wall items), or,
      // below SimParams::wallsInClosingBelow, in the closing kernel.
      if (listed && !wallsInClosing && !closeFolded)
        timers_.time("icedem::walls",
                     [&] { computeListedWallForces(law, particles_, contacts_, walls_, s, wallList_); });
    } else if (items == KernelItems::Fused) {
      // The wall list's entries ride along as extra items of the fused kernel.
      const ListedWallForces<Law> wallItems =
          listed ? ListedWallForces<Law>{particles_, contacts_, walls_, s, wallList_} : ListedWallForces<Law>{};
      timers_.time("icedem::bonds_contacts", [&] {
        computeBondAndContactForces(law, particles_, bonds_, contacts_, params_.bond, params_.particleContact, dt,
                                    wallItems, RebuildGuard{nullptr, 0.0, word, nextFlag}, takeBondTurn());
      });
    } else {
      // On one rank the bond kernel writes each bond's new state into its lower-id row alone,
      // which then holds the current state; otherwise it reads and writes both rows.
      const bool lowerRows = writesLowerBondRows();
      if (!lowerRows || bondRows_ == BondRowsCurrent::Higher)
        settleBonds();
      timers_.time("icedem::bonds", [&] { computeBondForces(particles_, bonds_, params_.bond, dt, items, lowerRows); });
      if (lowerRows)
        bondRows_ = BondRowsCurrent::Lower;
      timers_.time("icedem::contacts",
                   [&] { computeContactForces(law, particles_, bonds_, contacts_, params_.particleContact, dt); });
      if (listed)
        timers_.time("icedem::walls",
                     [&] { computeListedWallForces(law, particles_, contacts_, walls_, s, wallList_); });
    }
  });
  forcesAhead_ = false;
  long long packed[3 * kMaxWalls + 1];
  long long *const sums = launchAhead ? closingSums_.data() : packed;
  const SumsDelivery delivery = launchAhead ? SumsDelivery::InPlace : SumsDelivery::Copied;
  // The kernel launched ahead tests a copy of the displacement in the device's memory: every one
  // of its threads reading the host-readable sums across the bus made it several times slower.
  // With one wall or four its teams leave their sums in rows that the host adds up, and gather the
  // displacement into the word as a maximum: no block waits for the others at its end.
  TeamSums teamSums;
  if (launchAhead) {
    s.displacementCopy = word;
    s.storeForces = false; // the kernel launched ahead writes f and t before anything reads them
    if (nWalls_ == 1 || nWalls_ == 4)
      teamSums = TeamSums{closingTeamRows_.data(), word};
  }
  int league = 0;
  if (closeFolded) {
    // The kernel launched ahead has closed the particles without an entry into the folded
    // buffers: the listed ones join them there, and the buffers become the state.
    const FoldedMotion out{foldX_, foldV_, foldW_, IntView{}, nullptr, 0};
    timers_.time("icedem::listed_close", [&] {
      withContactLaw(params_.contactModel, [&](auto law) {
        league = closeStepFolded(law, particles_, contacts_, walls_, s, listed ? wallList_ : WallList{}, out,
                                 foldFlags_.data() + (stepNumber & 1), sums, delivery, teamSums);
      });
    });
    std::swap(particles_.x, foldX_);
    std::swap(particles_.v, foldV_);
    std::swap(particles_.w, foldW_);
  } else if (wallsInClosing)
    timers_.time("icedem::listed_walls_water_kick", [&] {
      withContactLaw(params_.contactModel, [&](auto law) {
        league = closeStepListedWalls(law, particles_, contacts_, walls_, s, wallList_, sums, delivery, teamSums);
      });
    });
  else if (form == ClosingItems::WallList)
    timers_.time("icedem::water_kick",
                 [&] { league = closeStepListed(particles_, s, wallList_, sums, delivery, teamSums); });
  else
    timers_.time("icedem::walls_water_kick", [&] {
      withContactLaw(params_.contactModel, [&](auto law) {
        league = closeStep(law, particles_, contacts_, walls_, s, form, sums, delivery, teamSums);
      });
    });
  // The next step's bonds and contacts on the positions the closing kernel's drift gives; they do
  // nothing where its sums find a rebuild due (the test of step()). The walls wait for the
  // structure's motion.
  if (launchAhead) {
    closed_.record();
    const double half = 0.5 * params_.skin;
    const RebuildGuard guard{word, half * half, nextWord,
                             foldable ? foldFlags_.data() + ((stepNumber + 2) & 1) : nullptr};
    bondRowsBeforeAhead_ = bondRows_;
    const BondTurn turn = takeBondTurn();
    // With the wall list (or no walls) the kernel launched ahead also closes the particles without
    // an entry (water, kick and drift into the folded buffers), the next closing kernel the rest.
    FoldedMotion fold;
    const bool folds = foldable && foldBuffersReady();
    if (folds)
      fold = FoldedMotion{foldX_,
                          foldV_,
                          foldW_,
                          listed ? wallList_.slot : IntView{},
                          foldFlags_.data() + ((stepNumber + 1) & 1),
                          doubleBits(half * half)};
    withContactLaw(params_.contactModel, [&](auto law) {
      ListedWallForces<decltype(law)> noWallItems; // no entries: the fold's settings alone
      if (folds)
        noWallItems.s = s; // this step's water, gravity and time step: the next one's
      computeBondAndContactForces(law, particles_, bonds_, contacts_, params_.bond, params_.particleContact, params_.dt,
                                  noWallItems, guard, turn, fold);
    });
    aheadFolded_ = folds;
    forcesAhead_ = true;
    closed_.wait();
    if (league > 0)
      joinTeamSums(closingTeamRows_.data(), league, 3 * nWalls_ + 1, packed);
    else
      for (int c = 0; c <= 3 * nWalls_; ++c)
        packed[c] = sums[c];
  }
  // The load on every wall and the rebuild test, over all ranks (integer sums: exact).
  comm_->sumAndMax(packed, 3 * nWalls_, 1);
  for (int c = 0; c < 3 * nWalls_; ++c)
    wallForce_[c] = double(packed[c]) * kForceQuantum;
  nextDisplacement2_ = bitsDouble(packed[3 * nWalls_]);
  // The state is read after this step: both rows of every bond hold it again.
  if (!forcesAhead)
    settleBonds();
}

bool Simulation::foldBuffersFit(long long freeBytes, long long particles) {
  return freeBytes < 0 ||
         freeBytes >= particles * (3 * (long long)sizeof(double[3]) + kFoldRoomBytesPerParticle) + kFoldRoomFixedBytes;
}

bool Simulation::foldBuffersReady() {
  const size_t n = particles_.x.extent(0);
  if (foldX_.extent(0) == n)
    return true;
  // 72 bytes a particle: where the device has no room for them, the steps close in place.
  if (!foldBuffersFit(deviceBytesFree(), (long long)n)) {
    foldUnavailable_ = true;
    return false;
  }
  try {
    foldX_ = Vec3View("icedem::x_folded", n);
    foldV_ = Vec3View("icedem::v_folded", n);
    foldW_ = Vec3View("icedem::w_folded", n);
    return true;
  } catch (const std::exception &) {
    foldX_ = foldV_ = foldW_ = Vec3View();
    foldUnavailable_ = true;
    return false;
  }
}

BondTurn Simulation::takeBondTurn() {
  // On several ranks a bond's ends may change ranks; a small sheet's step is quicker with each
  // end on its own row (SimParams::bondTurnsFrom). Rows left in a turn are settled first.
  if (!takesBondTurns()) {
    settleBonds();
    return BondTurn::Own;
  }
  const BondTurn t = bondRows_ == BondRowsCurrent::Higher ? BondTurn::HigherToLower : BondTurn::LowerToHigher;
  bondRows_ = t == BondTurn::LowerToHigher ? BondRowsCurrent::Higher : BondRowsCurrent::Lower;
  return t;
}

void Simulation::settleBonds() {
  if (bondRows_ == BondRowsCurrent::Both)
    return;
  timers_.time("icedem::bond_rows", [&] { settleBondRows(particles_, bonds_, bondRows_); });
  bondRows_ = BondRowsCurrent::Both;
}

void Simulation::freeze(int idBegin, int idEnd) {
  requireSettled("freeze");
  if (!forcesAhead_)
    settleBonds(); // a frozen particle's rows are no longer written: both hold its bonds' state
  freezeParticles(particles_, idBegin, idEnd);
}

void Simulation::setWallMotion(int k, const Vec3 &offset, const Vec3 &velocity) {
  externalMotion_.at(k) = true;
  motion_.offset[k] = offset;
  motion_.velocity[k] = velocity;
}

void Simulation::requireNoForcesAhead(const char *what) const {
  if (forcesAhead_)
    throw std::logic_error(std::string(what) +
                           ": the next step's bonds and contacts have been launched (a step taken with forcesAhead); "
                           "take a step without it first");
}

void Simulation::requireBondRowsSettled(const char *what) const {
  if (bondRows_ != BondRowsCurrent::Both)
    throw std::logic_error(std::string(what) +
                           ": one row of each bond holds its state (a step taken with forcesAhead); take a step "
                           "without it first");
}

void Simulation::requireSettled(const char *what) const {
  if (drifted_)
    throw std::logic_error(std::string(what) +
                           ": the state holds the next step's drift (a step taken with driftAhead); take a step "
                           "without it first");
}

void Simulation::step(bool driftAhead, bool forcesAhead) {
  const double dt = params_.dt;
  if (!drifted_)
    timers_.time("icedem::integrate_drift",
                 [&] { integrateDrift(particles_, dt, params_.gravity, params_.driveVelocity); });
  drifted_ = false;
  // The closing kernel of the previous step has predicted this drift's largest displacement.
  const bool sortDue = params_.sortInterval > 0 && steps_ + 1 - lastSortStep_ >= params_.sortInterval;
  const double half = 0.5 * params_.skin;
  if (nextDisplacement2_ > half * half) {
    if (forcesAhead_)
      bondRows_ = bondRowsBeforeAhead_; // the kernel launched ahead found the rebuild due and did nothing
    forcesAhead_ = false;
    if (distributed())
      timers_.time("icedem::halo_migrate", [&] { migrate(); });
    rebuildContacts(sortDue);
  } else if (distributed()) {
    timers_.time("icedem::halo_ghosts", [&] { updateGhosts(); });
  }
  const bool ahead = driftAhead && params_.fusedDrift;
  computeForces(time_ + dt, true, ahead, forcesAhead);
  drifted_ = ahead;
  time_ += dt;
  ++steps_;
}

void Simulation::saveState(CheckpointData &out, const std::string &prefix) const {
  requireSettled("saveState");
  requireBondRowsSettled("saveState");
  const std::string p = prefix + "/";
  out.ints[p + "sizes"] = {nGlobal_, bonds_.capacity, contacts_.capacity, nWalls_};
  if (distributed()) // gathered at rank 0 into the one-rank layout, with each particle's owner
    saveDistributed(out, p);
  else
    saveStateFields(out, p, particles_, bonds_, contacts_);
  out.doubles[p + "scalars"] = {time_, nextDisplacement2_};
  out.ints[p + "counters"] = {steps_, bondsInitial_, rebuilds_, sorts_, lastSortStep_};
  out.doubles[p + "wall_force"] = wallForce_;
  std::vector<double> motion;
  std::vector<long long> external;
  for (int k = 0; k < nWalls_; ++k) {
    motion.insert(motion.end(), {motion_.offset[k].x, motion_.offset[k].y, motion_.offset[k].z, motion_.velocity[k].x,
                                 motion_.velocity[k].y, motion_.velocity[k].z});
    external.push_back(externalMotion_[k] ? 1 : 0);
  }
  out.doubles[p + "wall_motion"] = motion;
  out.ints[p + "wall_external_motion"] = external;
}

namespace {
/// A checkpoint's arrays as the engine will index them: every index and count within its range,
/// every id once, every flag a known one, positions, velocities and sizes finite and sizes
/// positive. A damaged or foreign file is refused here (std::runtime_error naming the entry)
/// instead of sending a kernel out of its arrays.
void checkStateEntries(const CheckpointData &in, const std::string &p, long long n, long long bondCap,
                       long long contactCap) {
  auto fail = [&](const std::string &name, const std::string &what) {
    throw std::runtime_error("checkpoint entry " + p + name + ": " + what + " (a damaged file, or another case?)");
  };
  auto ints = [&](const char *name, long long lo, long long hi, size_t count) {
    const auto &v = in.i(p + name);
    if (v.size() != count)
      fail(name, std::to_string(v.size()) + " values, expected " + std::to_string(count));
    for (long long x : v)
      if (x < lo || x >= hi)
        fail(name, "value " + std::to_string(x) + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + ")");
  };
  auto finite = [&](const char *name, size_t count, bool positive) {
    const auto &v = in.d(p + name);
    if (v.size() != count)
      fail(name, std::to_string(v.size()) + " values, expected " + std::to_string(count));
    for (double x : v)
      if (!std::isfinite(x) || (positive && !(x > 0.0)))
        fail(name, positive ? "a value not finite and positive" : "a value not finite");
  };
  const size_t un = size_t(n);
  ints("id", 0, n, un);
  std::vector<char> seen(un, 0);
  for (long long id : in.i(p + "id")) {
    if (seen[size_t(id)])
      fail("id", "id " + std::to_string(id) + " twice");
    seen[size_t(id)] = 1;
  }
  ints("flags", 0, 4, un);
  ints("bond_partner", -1, n, un * size_t(bondCap));
  ints("contact_count", 0, contactCap + 1, un);
  ints("contact_partner", -1, n, un * size_t(contactCap));
  ints("contact_partner_id", -1, n, un * size_t(contactCap));
  for (const char *name : {"x", "v", "w", "x_ref"})
    finite(name, 3 * un, false);
  for (const char *name : {"radius", "mass", "inertia"})
    finite(name, un, true);
}
} // namespace

void Simulation::loadState(const CheckpointData &in, const std::string &prefix) {
  drifted_ = false; // a checkpoint is taken between whole steps
  forcesAhead_ = false;
  const std::string p = prefix + "/";
  const auto &sizes = in.i(p + "sizes");
  if (sizes.size() != 4 || sizes[0] != nGlobal_ || sizes[3] != nWalls_)
    throw std::runtime_error("checkpoint: it holds " + std::to_string(sizes.size() > 0 ? sizes[0] : -1) +
                             " particles and " + std::to_string(sizes.size() > 3 ? sizes[3] : -1) +
                             " walls; this case has " + std::to_string(nGlobal_) + " and " + std::to_string(nWalls_));
  if (sizes[1] < 1 || sizes[1] > 1024 || sizes[2] < 1 || sizes[2] > 65536)
    throw std::runtime_error("checkpoint: bond and contact row capacities " + std::to_string(sizes[1]) + " and " +
                             std::to_string(sizes[2]) + " out of range");
  checkStateEntries(in, p, nGlobal_, sizes[1], sizes[2]);
  if (in.d(p + "scalars").size() < 2 || in.i(p + "counters").size() < 5 ||
      in.d(p + "wall_force").size() != size_t(3 * nWalls_) || in.d(p + "wall_motion").size() != size_t(6 * nWalls_) ||
      in.i(p + "wall_external_motion").size() != size_t(nWalls_))
    throw std::runtime_error("checkpoint: engine scalars, counters or wall entries of the wrong size");
  if (distributed()) {
    loadDistributed(in, p, int(sizes[1]), int(sizes[2]));
  } else {
    const int n = particles_.n;
    if (int(sizes[1]) != bonds_.capacity)
      bonds_.allocate(n, int(sizes[1]));
    if (int(sizes[2]) != contacts_.capacity)
      contacts_.allocate(n, int(sizes[2]), nWalls_);
    loadStateFields(in, p, particles_, bonds_, contacts_);
    computeBondMirrors(particles_, bonds_);
  }
  bondRows_ = BondRowsCurrent::Both;
  const auto &scalars = in.d(p + "scalars");
  time_ = scalars.at(0);
  nextDisplacement2_ = scalars.at(1);
  const auto &counters = in.i(p + "counters");
  steps_ = counters.at(0);
  bondsInitial_ = counters.at(1);
  rebuilds_ = counters.at(2);
  sorts_ = counters.at(3);
  lastSortStep_ = counters.at(4);
  wallForce_ = in.d(p + "wall_force");
  wallListStale_ = true;
  const auto &motion = in.d(p + "wall_motion");
  const auto &external = in.i(p + "wall_external_motion");
  for (int k = 0; k < nWalls_; ++k) {
    motion_.offset[k] = {motion.at(6 * k), motion.at(6 * k + 1), motion.at(6 * k + 2)};
    motion_.velocity[k] = {motion.at(6 * k + 3), motion.at(6 * k + 4), motion.at(6 * k + 5)};
    externalMotion_[k] = external.at(k) != 0;
  }
}

long long Simulation::stateBytes() const {
  long long total = 0;
  auto add = [&](const auto &view) {
    total += (long long)(view.span() * sizeof(typename std::decay_t<decltype(view)>::value_type));
  };
  forEachField([&](auto field) { add(decltype(field)::in(particles_, bonds_, contacts_)); });
  add(cells_.keys);
  for (const auto *v : {&cells_.cell, &cells_.order, &cells_.cellStart, &cells_.cellEnd})
    add(*v);
  for (const auto *v : {&wallList_.slot, &wallList_.index})
    add(*v);
  add(wallList_.mask);
  add(wallList_.force);
  add(wallList_.torque);
  add(wallList_.reaction);
  for (const auto *v : {&foldX_, &foldV_, &foldW_})
    add(*v);
  total += sortScratch_.bytes();
  return total;
}

double Simulation::meanContactCandidates() const {
  long long total = 0;
  const IntView count = contacts_.count;
  const int cap = contacts_.capacity;
  Kokkos::parallel_reduce(
      "icedem::count_candidates", RangePolicy(0, particles_.n),
      KOKKOS_LAMBDA(const int i, long long &sum) { sum += count(i) < cap ? count(i) : cap; }, total);
  return double(total) / double(particles_.n);
}

double Simulation::meanTouchingCandidates() const {
  const long long total = countTouchingCandidates(particles_, bonds_, contacts_);
  return particles_.nOwned > 0 ? double(total) / double(particles_.nOwned) : 0.0;
}

long long Simulation::hostBytesFree() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  long long kb = -1;
  std::string unit;
  while (in >> key) {
    if (key == "MemAvailable:") {
      in >> kb;
      return kb * 1024;
    }
    std::getline(in, unit);
  }
  return -1;
}

long long Simulation::deviceBytesFree() {
#if defined(KOKKOS_ENABLE_CUDA)
  size_t freeBytes = 0, totalBytes = 0;
  if (cudaMemGetInfo(&freeBytes, &totalBytes) != cudaSuccess)
    return -1;
  return (long long)freeBytes;
#else
  return hostBytesFree();
#endif
}

long long Simulation::deviceBytesInUse() {
#if defined(KOKKOS_ENABLE_CUDA)
  size_t freeBytes = 0, totalBytes = 0;
  if (cudaMemGetInfo(&freeBytes, &totalBytes) != cudaSuccess)
    return -1;
  return (long long)(totalBytes - freeBytes);
#else
  return -1;
#endif
}

HostParticles Simulation::hostParticles(bool fragments) const {
  requireSettled("hostParticles");
  if (distributed())
    return hostParticlesDistributed(fragments);
  const int n = particles_.n;
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.x);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.v);
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.w);
  auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.f);
  auto t = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.t);
  auto radius = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.radius);
  auto mass = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.mass);
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.id);
  auto flags = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.flags);
  auto partner = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds_.partner);
  auto intact = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bonds_.intact);
  HostParticles h;
  if (fragments) {
    IntView label("icedem::fragment", n);
    labelFragments(particles_, bonds_, label);
    auto lh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), label);
    h.fragment.resize(n);
    for (int i = 0; i < n; ++i)
      h.fragment[id(i)] = lh(i);
  }
  h.resize(n);
  for (int i = 0; i < n; ++i) {
    const int k = id(i);
    h.x[k] = load3(x, i);
    h.v[k] = load3(v, i);
    h.w[k] = load3(w, i);
    h.f[k] = load3(f, i);
    h.t[k] = load3(t, i);
    h.radius[k] = radius(i);
    h.mass[k] = mass(i);
    h.flags[k] = flags(i);
    for (int s = 0; s < bonds_.capacity && partner(i, s) >= 0; ++s)
      h.intactBonds[k] += intact(i, s);
  }
  return h;
}

Simulation::ProbeState Simulation::probe(int wanted) const {
  requireSettled("probe");
  // One kernel gathers the 9 numbers of that particle (found by id) into a small device array.
  Kokkos::View<double[9], MemSpace> packed("icedem::probe");
  const ParticleState ps = particles_;
  Kokkos::parallel_for(
      "icedem::probe", RangePolicy(0, ps.nOwned), KOKKOS_LAMBDA(const int i) {
        if (ps.id(i) != wanted)
          return;
        for (int d = 0; d < 3; ++d) {
          packed(d) = ps.x(i, d);
          packed(3 + d) = ps.v(i, d);
          packed(6 + d) = ps.f(i, d);
        }
      });
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), packed);
  comm_->sumAndMax(host.data(), 9, 0); // the owner's numbers (the other ranks add zeros)
  ProbeState out;
  out.x = {host(0), host(1), host(2)};
  out.v = {host(3), host(4), host(5)};
  out.f = {host(6), host(7), host(8)};
  return out;
}

std::vector<std::vector<int>> Simulation::hostContactCandidates() const {
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.id);
  auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), contacts_.count);
  auto pid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), contacts_.partnerId);
  std::vector<std::vector<int>> out(particles_.n);
  for (int i = 0; i < particles_.n; ++i)
    for (int s = 0; s < std::min(count(i), contacts_.capacity); ++s)
      out[id(i)].push_back(pid(i, s));
  return out;
}

Vec3 Simulation::contactHistory(int a, int b) const {
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.id);
  auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), contacts_.count);
  auto pid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), contacts_.partnerId);
  auto hist = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), contacts_.history);
  for (int i = 0; i < particles_.n; ++i) {
    if (id(i) != a)
      continue;
    for (int s = 0; s < std::min(count(i), contacts_.capacity); ++s)
      if (pid(i, s) == b)
        return load3(hist, i, s);
  }
  return Vec3{};
}

} // namespace icedem
