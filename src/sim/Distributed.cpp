// MPI domain decomposition of the engine: slabs along one axis, one per rank, with equal
// particle counts at the start. A rank owns the particles in its slab and holds ghost copies of
// the particles of the neighbouring slabs that lie within one ghost width of its own: the
// largest contact range (2 r_max, or the longest bond) plus the Verlet skin. Between two
// contact-list rebuilds no particle moves more than half the skin, so that layer holds every
// partner an owned particle can meet; at each rebuild the particles that have left the slab
// migrate to the neighbour with their bond rows (incremental state included), contact
// histories and wall histories, and the ghost layer is chosen again. Each step the ghosts get
// their owners' position, velocity and spin. The kernels see the owned particles first and
// the ghosts after them, and compute forces for the owned ones only.
//
// Every sum a particle's force is made of runs in an order fixed by the particle (bond slots
// in the scene's order, contact rows ordered by partner id), so the trajectory does not depend
// on the number of ranks; the structure's load is summed over the ranks in rank order.
#include "Simulation.hpp"

#include "../../kernels/Halo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <numeric>
#include <stdexcept>

namespace icedem {

namespace {
constexpr double kUnbounded = 1e300;
} // namespace

int Simulation::recordLength() const {
  RecordLayout L{bonds_.capacity, contacts_.capacity, std::max(1, nWalls_)};
  return L.length();
}

int Simulation::ownerOf(double c) const {
  const int P = comm_->size();
  for (int r = 0; r < P - 1; ++r)
    if (c < slabBounds_[r + 1])
      return r;
  return P - 1;
}

void Simulation::distributeScene(const Scene &scene, const std::vector<int> &rowCount) {
  const int n = int(scene.particles.size());
  const int P = comm_->size(), me = comm_->rank();
  const int axis = params_.decompositionAxis;
  if (axis < 0 || axis > 2)
    throw std::invalid_argument("Simulation: decomposition axis must be 0, 1 or 2");
  // Slab bounds at the quantiles of the particle coordinates: equal counts per rank.
  std::vector<double> c(n);
  for (int i = 0; i < n; ++i)
    c[i] = axis == 0 ? scene.particles[i].x.x : axis == 1 ? scene.particles[i].x.y : scene.particles[i].x.z;
  std::vector<double> sorted(c);
  std::sort(sorted.begin(), sorted.end());
  slabBounds_.assign(P + 1, 0.0);
  slabBounds_[0] = -kUnbounded;
  slabBounds_[P] = kUnbounded;
  for (int r = 1; r < P; ++r) {
    const size_t k = size_t(r) * size_t(n) / size_t(P);
    slabBounds_[r] = 0.5 * (sorted[k - 1] + sorted[k]);
  }
  slabLo_ = slabBounds_[me];
  slabHi_ = slabBounds_[me + 1];
  double longestBond = 0.0;
  for (const auto &b : scene.bonds)
    longestBond = std::max(longestBond, norm(scene.particles[b.j].x - scene.particles[b.i].x));
  ghostWidth_ = std::max(2.0 * rMax_, longestBond) + params_.skin;
  for (int r = 1; r + 1 < P; ++r)
    if (slabBounds_[r + 1] - slabBounds_[r] < ghostWidth_ + params_.skin)
      throw std::invalid_argument("Simulation: " + std::to_string(P) + " ranks cut the sheet into slabs " +
                                  std::to_string(slabBounds_[r + 1] - slabBounds_[r]) +
                                  " m wide, less than the ghost layer plus skin (" +
                                  std::to_string(ghostWidth_ + params_.skin) + " m): use fewer ranks");

  // Bond rows of every particle in the one-rank order (slot by slot as the bonds come).
  const int cap = std::max(1, *std::max_element(rowCount.begin(), rowCount.end()));
  bonds_.capacity = cap;
  contacts_.capacity = params_.contactCapacity;
  RecordLayout L{cap, contacts_.capacity, std::max(1, nWalls_)};
  const int len = L.length();
  std::vector<int> owned;
  std::vector<int> slotOf(n, -1);
  for (int i = 0; i < n; ++i)
    if (ownerOf(c[i]) == me) {
      slotOf[i] = int(owned.size());
      owned.push_back(i);
    }
  std::vector<double> rec(owned.size() * size_t(len), 0.0);
  for (size_t k = 0; k < owned.size(); ++k) {
    const auto &p = scene.particles[owned[k]];
    double *r = rec.data() + k * len;
    const double m = p.density * 4.0 / 3.0 * M_PI * p.radius * p.radius * p.radius;
    const Vec3 head[6] = {p.x, p.v, p.w, Vec3{}, Vec3{}, p.x};
    for (int q = 0; q < 6; ++q) {
      r[3 * q] = head[q].x;
      r[3 * q + 1] = head[q].y;
      r[3 * q + 2] = head[q].z;
    }
    r[18] = p.radius;
    r[19] = m;
    r[20] = 0.4 * m * p.radius * p.radius;
    r[21] = owned[k];
    r[22] = p.flag;
    for (int s = 0; s < cap; ++s)
      r[L.bond(s)] = -1.0;
    r[L.contactCount()] = 0.0;
    for (int s = 0; s < L.contactCap; ++s)
      r[L.contact(s)] = -1.0;
  }
  forEachBondRow(scene, [&](int a, int s, int o, double length) {
    if (slotOf[a] < 0)
      return;
    double *r = rec.data() + size_t(slotOf[a]) * len;
    r[L.bond(s)] = o;
    r[L.bond(s) + 1] = 1.0;
    r[L.bond(s) + 2] = length;
  });
  indexOfId_ = IntView("icedem::indexOfId", n);
  const char *check = std::getenv("ICEDEM_CHECK_HALO");
  checkHalo_ = check && *check && std::string(check) != "0";
  assemble(std::move(rec), int(owned.size()));
  if (checkHalo_)
    checkHalo(true);
}

std::vector<double> Simulation::ownedRecords() const {
  RecordLayout L{bonds_.capacity, contacts_.capacity, std::max(1, nWalls_)};
  const int nOwned = particles_.nOwned;
  const IntView all = firstIndices(nOwned);
  RecordView rec("icedem::haloRecords", nOwned, L.length());
  packRecords(particles_, bonds_, contacts_, L, all, rec);
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rec);
  return std::vector<double>(h.data(), h.data() + h.size());
}

void Simulation::assemble(std::vector<double> records, int count, bool contactsMustBeHeld) {
  const int left = leftRank(), right = rightRank();
  const int axis = params_.decompositionAxis;
  RecordLayout L{bonds_.capacity, contacts_.capacity, std::max(1, nWalls_)};
  const int len = L.length();
  // Ghosts for the neighbours: owned particles within one ghost width of the slab's faces.
  std::vector<int> toLeft, toRight;
  for (int k = 0; k < count; ++k) {
    const double c = records[size_t(k) * len + axis];
    if (left >= 0 && c < slabLo_ + ghostWidth_)
      toLeft.push_back(k);
    if (right >= 0 && c >= slabHi_ - ghostWidth_)
      toRight.push_back(k);
  }
  auto heads = [&](const std::vector<int> &list) {
    std::vector<double> out;
    out.reserve(list.size() * RecordLayout::kHead);
    for (int k : list)
      out.insert(out.end(), records.begin() + size_t(k) * len, records.begin() + size_t(k) * len + RecordLayout::kHead);
    return out;
  };
  const std::vector<double> fromLeft = comm_->exchange(heads(toRight), right, left);
  const std::vector<double> fromRight = comm_->exchange(heads(toLeft), left, right);
  fromLeft_ = int(fromLeft.size() / RecordLayout::kHead);
  fromRight_ = int(fromRight.size() / RecordLayout::kHead);
  const int n = count + fromLeft_ + fromRight_;
  records.resize(size_t(n) * len, 0.0);
  auto addGhosts = [&](const std::vector<double> &h, int first) {
    for (size_t g = 0; g < h.size() / RecordLayout::kHead; ++g) {
      double *r = records.data() + (size_t(first) + g) * len;
      std::copy(h.begin() + g * RecordLayout::kHead, h.begin() + (g + 1) * RecordLayout::kHead, r);
      for (int s = 0; s < L.bondCap; ++s)
        r[L.bond(s)] = -1.0;
      for (int s = 0; s < L.contactCap; ++s)
        r[L.contact(s)] = -1.0;
    }
  };
  addGhosts(fromLeft, count);
  addGhosts(fromRight, count + fromLeft_);

  particles_.allocate(n, count);
  bonds_.allocate(n, L.bondCap);
  contacts_.allocate(n, L.contactCap, nWalls_);
  RecordView rec("icedem::haloRecords", n, len);
  {
    auto h = Kokkos::create_mirror_view(rec);
    std::copy(records.begin(), records.end(), h.data());
    Kokkos::deep_copy(rec, h);
  }
  unpackRecords(rec, L, particles_, bonds_, contacts_);
  indexParticles(particles_, indexOfId_);
  const long long lost = comm_->sum(remapPartners(particles_, bonds_, contacts_, indexOfId_, contactsMustBeHeld));
  if (lost > 0)
    throw std::runtime_error("Simulation: " + std::to_string(lost) +
                             " intact bonds or contact candidates reach beyond the ghost layer (" +
                             std::to_string(ghostWidth_) + " m) of their rank: run on fewer ranks");
  auto toView = [](const std::vector<int> &list, const char *label) {
    IntView v(std::string(label), list.size());
    auto h = Kokkos::create_mirror_view(v);
    for (size_t k = 0; k < list.size(); ++k)
      h(k) = list[k];
    Kokkos::deep_copy(v, h);
    return v;
  };
  sendLeft_ = toView(toLeft, "icedem::haloSendLeft");
  sendRight_ = toView(toRight, "icedem::haloSendRight");
  auto buffers = [](int count, const char *label) {
    GhostBuffers b;
    b.device = RecordView(std::string(label), count, kGhostState);
    b.host = Kokkos::create_mirror_view(b.device);
    return b;
  };
  toLeft_ = buffers(int(toLeft.size()), "icedem::haloToLeft");
  toRight_ = buffers(int(toRight.size()), "icedem::haloToRight");
  fromLeftBuf_ = buffers(fromLeft_, "icedem::haloFromLeft");
  fromRightBuf_ = buffers(fromRight_, "icedem::haloFromRight");
}

void Simulation::migrate() {
  const int me = comm_->rank(), left = leftRank(), right = rightRank();
  const int axis = params_.decompositionAxis;
  const int len = recordLength();
  const int nOwned = particles_.nOwned;
  std::vector<double> rec = ownedRecords();
  std::vector<double> keep, goLeft, goRight;
  keep.reserve(rec.size());
  for (int k = 0; k < nOwned; ++k) {
    const double *r = rec.data() + size_t(k) * len;
    const double c = r[axis];
    std::vector<double> &to = (left >= 0 && c < slabLo_) ? goLeft : (right >= 0 && c >= slabHi_) ? goRight : keep;
    to.insert(to.end(), r, r + len);
  }
  const std::vector<double> fromRight = comm_->exchange(goLeft, left, right);
  const std::vector<double> fromLeft = comm_->exchange(goRight, right, left);
  for (const auto *in : {&fromLeft, &fromRight})
    for (size_t g = 0; g < in->size() / len; ++g) {
      const double c = (*in)[g * len + axis];
      if (ownerOf(c) != me)
        throw std::runtime_error("Simulation: a particle moved past a whole slab between two rebuilds "
                                 "(rank " +
                                 std::to_string(me) + ")");
    }
  keep.insert(keep.end(), fromLeft.begin(), fromLeft.end());
  keep.insert(keep.end(), fromRight.begin(), fromRight.end());
  const int count = int(keep.size() / len);
  assemble(std::move(keep), count, false);
  if (checkHalo_)
    checkHalo(true);
}

void Simulation::updateGhosts() {
  // The buffers and both counts were fixed at the last rebuild: one message each way.
  packGhostState(particles_, sendRight_, toRight_.device);
  packGhostState(particles_, sendLeft_, toLeft_.device);
  Kokkos::deep_copy(toRight_.host, toRight_.device);
  Kokkos::deep_copy(toLeft_.host, toLeft_.device);
  comm_->exchange(toRight_.host.data(), toRight_.host.size(), rightRank(), fromLeftBuf_.host.data(),
                  fromLeftBuf_.host.size(), leftRank());
  comm_->exchange(toLeft_.host.data(), toLeft_.host.size(), leftRank(), fromRightBuf_.host.data(),
                  fromRightBuf_.host.size(), rightRank());
  Kokkos::deep_copy(fromLeftBuf_.device, fromLeftBuf_.host);
  Kokkos::deep_copy(fromRightBuf_.device, fromRightBuf_.host);
  unpackGhostState(fromLeftBuf_.device, fromLeft_, particles_.nOwned, particles_);
  unpackGhostState(fromRightBuf_.device, fromRight_, particles_.nOwned + fromLeft_, particles_);
  if (checkHalo_)
    checkHalo(false);
}

Diagnostics Simulation::diagnostics(int idBegin, int idEnd) const {
  Diagnostics d = computeDiagnostics(particles_, idBegin, idEnd);
  if (!distributed())
    return d;
  const std::vector<double> all = comm_->allGather(
      {d.kineticTranslation, d.kineticRotation, d.momentum.x, d.momentum.y, d.momentum.z, d.angularMomentum.x,
       d.angularMomentum.y, d.angularMomentum.z, d.maxSpeed, double(d.fastestId), d.nonFinite ? 1.0 : 0.0});
  Diagnostics out;
  for (int r = 0; r < comm_->size(); ++r) {
    const double *v = all.data() + 11 * r;
    out.kineticTranslation += v[0];
    out.kineticRotation += v[1];
    out.momentum += Vec3{v[2], v[3], v[4]};
    out.angularMomentum += Vec3{v[5], v[6], v[7]};
    if (v[9] >= 0 && (v[8] > out.maxSpeed || (v[8] == out.maxSpeed && int(v[9]) > out.fastestId))) {
      out.maxSpeed = v[8];
      out.fastestId = int(v[9]);
    }
    out.nonFinite = out.nonFinite || v[10] > 0.0;
  }
  return out;
}

namespace {

/// Records of every rank, at rank 0, in rank order (empty on the other ranks).
std::vector<double> gatherRecords(const Comm &comm, const std::vector<double> &mine) {
  std::vector<double> all;
  for (const auto &part : comm.gather(mine))
    all.insert(all.end(), part.begin(), part.end());
  return all;
}

int findRoot(std::vector<int> &parent, int a) {
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];
    a = parent[a];
  }
  return a;
}

} // namespace

namespace {

/// Where a checkpoint array sits in a record: the same names and element order as the one-rank
/// checkpoint (Simulation::visitStateArrays), so that both layouts are one file format.
struct CheckpointField {
  const char *name;
  char type; ///< 'd' double, 'i' integer, 'b' byte
  enum Block { kHeadBlock, kBond, kCount, kContact, kWall } block;
  int offset, components; ///< within the block entry
};
constexpr CheckpointField kCheckpointFields[] = {
    {"x", 'd', CheckpointField::kHeadBlock, 0, 3},
    {"v", 'd', CheckpointField::kHeadBlock, 3, 3},
    {"w", 'd', CheckpointField::kHeadBlock, 6, 3},
    {"f", 'd', CheckpointField::kHeadBlock, 9, 3},
    {"t", 'd', CheckpointField::kHeadBlock, 12, 3},
    {"x_ref", 'd', CheckpointField::kHeadBlock, 15, 3},
    {"radius", 'd', CheckpointField::kHeadBlock, 18, 1},
    {"mass", 'd', CheckpointField::kHeadBlock, 19, 1},
    {"inertia", 'd', CheckpointField::kHeadBlock, 20, 1},
    {"id", 'i', CheckpointField::kHeadBlock, 21, 1},
    {"flags", 'i', CheckpointField::kHeadBlock, 22, 1},
    {"bond_intact", 'b', CheckpointField::kBond, 1, 1},
    {"bond_rest_length", 'd', CheckpointField::kBond, 2, 1},
    {"bond_shear", 'd', CheckpointField::kBond, 3, 3},
    {"bond_bending", 'd', CheckpointField::kBond, 6, 3},
    {"bond_twist", 'd', CheckpointField::kBond, 9, 1},
    {"contact_count", 'i', CheckpointField::kCount, 0, 1},
    {"contact_partner_id", 'i', CheckpointField::kContact, 0, 1},
    {"contact_history", 'd', CheckpointField::kContact, 1, 3},
    {"wall_history", 'd', CheckpointField::kWall, 0, 3},
};

/// Calls f(record offset) for every element of `field` in one record, in the array's order.
template <class F> void forEachElement(const CheckpointField &field, const RecordLayout &L, F &&f) {
  const int slots = field.block == CheckpointField::kBond      ? L.bondCap
                    : field.block == CheckpointField::kContact ? L.contactCap
                    : field.block == CheckpointField::kWall    ? L.wallSlots
                                                               : 1;
  for (int s = 0; s < slots; ++s) {
    const int base = field.block == CheckpointField::kBond      ? L.bond(s)
                     : field.block == CheckpointField::kContact ? L.contact(s)
                     : field.block == CheckpointField::kWall    ? L.wall(s)
                     : field.block == CheckpointField::kCount   ? L.contactCount()
                                                                : 0;
    for (int c = 0; c < field.components; ++c)
      f(base + field.offset + c);
  }
}

} // namespace

void Simulation::saveDistributed(CheckpointData &out, const std::string &p) const {
  RecordLayout L{bonds_.capacity, contacts_.capacity, std::max(1, nWalls_)};
  const int len = L.length();
  // The owner of each record travels with it (a restart on as many ranks keeps the owners).
  const std::vector<double> rec = gatherRecords(*comm_, ownedRecords());
  const std::vector<double> owners =
      gatherRecords(*comm_, std::vector<double>(size_t(particles_.nOwned), double(comm_->rank())));
  if (!comm_->root())
    return;
  const int n = int(rec.size() / len);
  for (const CheckpointField &field : kCheckpointFields) {
    const std::string name = p + field.name;
    std::vector<double> *dv = field.type == 'd' ? &out.doubles[name] : nullptr;
    std::vector<unsigned char> *bv = field.type == 'b' ? &out.bytes[name] : nullptr;
    std::vector<long long> *iv = field.type == 'i' ? &out.ints[name] : nullptr;
    for (int k = 0; k < n; ++k)
      forEachElement(field, L, [&](int at) {
        const double v = rec[size_t(k) * len + at];
        if (dv)
          dv->push_back(v);
        else if (bv)
          bv->push_back((unsigned char)v);
        else
          iv->push_back((long long)v);
      });
  }
  // Partners as indices in the gathered order, as on one rank (a broken bond whose partner was
  // not held points at its own particle).
  std::vector<int> at(nGlobal_, -1);
  for (int k = 0; k < n; ++k)
    at[int(rec[size_t(k) * len + 21])] = k;
  auto &bp = out.ints[p + "bond_partner"];
  auto &cp = out.ints[p + "contact_partner"];
  for (int k = 0; k < n; ++k) {
    const double *r = rec.data() + size_t(k) * len;
    for (int s = 0; s < L.bondCap; ++s) {
      const int pid = int(r[L.bond(s)]);
      bp.push_back(pid < 0 ? -1 : (at[pid] >= 0 ? at[pid] : k));
    }
    const int count = int(r[L.contactCount()]);
    for (int s = 0; s < L.contactCap; ++s) {
      const int pid = int(r[L.contact(s)]);
      cp.push_back(s < count && pid >= 0 ? at[pid] : 0);
    }
  }
  out.ints[p + "owner_rank"].assign(owners.begin(), owners.end());
  out.ints[p + "ranks"] = {comm_->size()};
}

void Simulation::loadDistributed(const CheckpointData &in, const std::string &p, int bondCap, int contactCap) {
  bonds_.capacity = bondCap;
  contacts_.capacity = contactCap;
  RecordLayout L{bondCap, contactCap, std::max(1, nWalls_)};
  const int len = L.length();
  const auto &x = in.d(p + "x");
  const int n = int(x.size() / 3);
  const auto &id = in.i(p + "id");
  const bool sameRanks =
      in.ints.count(p + "owner_rank") && in.ints.count(p + "ranks") && in.i(p + "ranks").at(0) == comm_->size();
  const int axis = params_.decompositionAxis;
  std::vector<int> mine;
  for (int k = 0; k < n; ++k) {
    const int owner = sameRanks ? int(in.i(p + "owner_rank")[k]) : ownerOf(x[3 * size_t(k) + axis]);
    if (owner == comm_->rank())
      mine.push_back(k);
  }
  std::vector<double> rec(mine.size() * size_t(len), 0.0);
  for (const CheckpointField &field : kCheckpointFields) {
    const std::string name = p + field.name;
    const std::vector<double> *dv = field.type == 'd' ? &in.d(name) : nullptr;
    const std::vector<unsigned char> *bv = field.type == 'b' ? &in.b(name) : nullptr;
    const std::vector<long long> *iv = field.type == 'i' ? &in.i(name) : nullptr;
    auto value = [&](size_t e) { return dv ? (*dv)[e] : bv ? double((*bv)[e]) : double((*iv)[e]); };
    size_t perRecord = 0;
    forEachElement(field, L, [&](int) { ++perRecord; });
    const size_t total = dv ? dv->size() : bv ? bv->size() : iv->size();
    if (total != perRecord * size_t(n))
      throw std::runtime_error("checkpoint: " + name + " has " + std::to_string(total) + " values, expected " +
                               std::to_string(perRecord * size_t(n)) + " (another case?)");
    for (size_t m = 0; m < mine.size(); ++m) {
      size_t e = size_t(mine[m]) * perRecord;
      forEachElement(field, L, [&](int at) { rec[m * len + at] = value(e++); });
    }
  }
  // Bond partners as ids (the records' convention); contact partners are found by id.
  const auto &bp = in.i(p + "bond_partner");
  for (size_t m = 0; m < mine.size(); ++m)
    for (int s = 0; s < bondCap; ++s) {
      const long long j = bp[size_t(mine[m]) * bondCap + s];
      rec[m * len + L.bond(s)] = j < 0 ? -1.0 : double(id[size_t(j)]);
    }
  // The live contact list is within reach + skin of where the particles were at its build;
  // they have moved up to half a skin each since: a ghost layer thicker by 1.5 skins holds it.
  const double width = ghostWidth_;
  ghostWidth_ = width + 1.5 * params_.skin;
  assemble(std::move(rec), int(mine.size()), true);
  ghostWidth_ = width;
}

HostParticles Simulation::hostParticlesDistributed(bool fragments) const {
  RecordLayout L{bonds_.capacity, contacts_.capacity, std::max(1, nWalls_)};
  const int len = L.length();
  const std::vector<double> rec = gatherRecords(*comm_, ownedRecords());
  HostParticles h;
  if (!comm_->root())
    return h;
  const int n = nGlobal_;
  h.resize(n);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t k = 0; k < rec.size() / len; ++k) {
    const double *r = rec.data() + k * len;
    const int i = int(r[21]);
    h.x[i] = {r[0], r[1], r[2]};
    h.v[i] = {r[3], r[4], r[5]};
    h.w[i] = {r[6], r[7], r[8]};
    h.f[i] = {r[9], r[10], r[11]};
    h.t[i] = {r[12], r[13], r[14]};
    h.radius[i] = r[18];
    h.mass[i] = r[19];
    h.flags[i] = int(r[22]);
    for (int s = 0; s < L.bondCap; ++s) {
      const double *b = r + L.bond(s);
      if (b[0] < 0)
        break;
      if (b[1] != 0.0) {
        ++h.intactBonds[i];
        const int a = findRoot(parent, i), c = findRoot(parent, int(b[0]));
        if (a != c) // the smaller id is the fragment's label, as on one rank
          parent[std::max(a, c)] = std::min(a, c);
      }
    }
  }
  if (fragments) {
    h.fragment.resize(n);
    for (int i = 0; i < n; ++i)
      h.fragment[i] = findRoot(parent, i);
  }
  return h;
}

void Simulation::checkHalo(bool afterRebuild) {
  // Brute force over every particle of the run: the owned ones of all ranks, gathered.
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.x);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.v);
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.w);
  auto r = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.radius);
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.id);
  const int nOwned = particles_.nOwned, n = particles_.n;
  constexpr int kStride = 12; // id, x, v, w, radius, owner
  std::vector<double> mine;
  for (int i = 0; i < nOwned; ++i)
    mine.insert(mine.end(), {double(id(i)), x(i, 0), x(i, 1), x(i, 2), v(i, 0), v(i, 1), v(i, 2), w(i, 0), w(i, 1),
                             w(i, 2), r(i), double(comm_->rank())});
  const std::vector<double> all = comm_->allGather(mine);
  const int total = int(all.size() / kStride);
  auto fail = [&](const std::string &what) {
    throw std::logic_error("halo check (rank " + std::to_string(comm_->rank()) + ", step " + std::to_string(steps_) +
                           "): " + what);
  };
  if (total != nGlobal_)
    fail(std::to_string(total) + " particles owned in all, expected " + std::to_string(nGlobal_));
  std::vector<int> at(nGlobal_, -1);
  for (int k = 0; k < total; ++k) {
    const int pid = int(all[size_t(k) * kStride]);
    if (at[pid] >= 0)
      fail("particle " + std::to_string(pid) + " owned twice");
    at[pid] = k;
  }
  // Every ghost is an exact copy of its owner's particle, owned by a neighbour.
  std::vector<char> held(nGlobal_, 0);
  for (int i = 0; i < n; ++i) {
    const double *o = all.data() + size_t(at[id(i)]) * kStride;
    held[id(i)] = 1;
    if (i < nOwned)
      continue;
    const int owner = int(o[11]);
    if (owner == comm_->rank() || std::abs(owner - comm_->rank()) != 1)
      fail("ghost " + std::to_string(id(i)) + " owned by rank " + std::to_string(owner));
    for (int d = 0; d < 3; ++d)
      if (x(i, d) != o[1 + d] || v(i, d) != o[4 + d] || w(i, d) != o[7 + d])
        fail("ghost " + std::to_string(id(i)) + " differs from its owner's particle");
  }
  // After a rebuild: every particle of the run within the contact range plus skin of an owned
  // particle is held here (the ghost layer is thick enough for every pair the kernels meet).
  if (afterRebuild)
    for (int i = 0; i < nOwned; ++i)
      for (int k = 0; k < total; ++k) {
        const double *o = all.data() + size_t(k) * kStride;
        const double dx = o[1] - x(i, 0), dy = o[2] - x(i, 1), dz = o[3] - x(i, 2);
        const double cut = r(i) + o[10] + params_.skin;
        if (dx * dx + dy * dy + dz * dz < cut * cut && !held[int(o[0])])
          fail("particle " + std::to_string(int(o[0])) + " is within reach of owned particle " + std::to_string(id(i)) +
               " but not held");
      }
  ++(afterRebuild ? haloRebuildChecks_ : haloUpdateChecks_);
}

} // namespace icedem
