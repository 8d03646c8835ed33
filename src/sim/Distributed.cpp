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
#include "StateCheckpoint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <numeric>
#include <stdexcept>

namespace icedem {

namespace {
constexpr double kUnbounded = 1e300;

/// Where a field sits in a record: element (slot s, component c) at at(s, c).
struct RecordField {
  int offset = -1, components = 1;
  int at(int s = 0, int c = 0) const { return offset + s * components + c; }
};

/// The field of the state tables named `name` (its checkpoint name) in records of layout L.
RecordField recordField(const RecordLayout &L, const char *name) {
  RecordField out;
  L.forEachRecordField([&](auto field, int at) {
    if (std::strcmp(field.name, name) == 0)
      out = {at, decltype(field)::components};
  });
  if (out.offset < 0)
    throw std::logic_error(std::string("Simulation: no field ") + name + " in a particle's record");
  return out;
}

/// A record whose every field holds its empty value (that of an empty slot, or a ghost's rows).
std::vector<double> emptyRecord(const RecordLayout &L) {
  std::vector<double> r(size_t(L.length()), 0.0);
  L.forEachRecordField([&](auto field, int at) {
    const int count = L.slots(decltype(field)::slots) * decltype(field)::components;
    std::fill(r.begin() + at, r.begin() + at + count, double(field.empty));
  });
  return r;
}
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
  // The scene's fields; the others hold their empty values (no force yet, empty rows).
  const std::vector<double> empty = emptyRecord(L);
  const RecordField X = recordField(L, "x"), V = recordField(L, "v"), W = recordField(L, "w"),
                    XRef = recordField(L, "x_ref"), Radius = recordField(L, "radius"), Mass = recordField(L, "mass"),
                    Inertia = recordField(L, "inertia"), Id = recordField(L, "id"), Flags = recordField(L, "flags"),
                    Partner = recordField(L, "bond_partner"), Intact = recordField(L, "bond_intact"),
                    Rest = recordField(L, "bond_rest_length");
  std::vector<double> rec;
  rec.reserve(owned.size() * size_t(len));
  for (size_t k = 0; k < owned.size(); ++k) {
    const auto &p = scene.particles[owned[k]];
    rec.insert(rec.end(), empty.begin(), empty.end());
    double *r = rec.data() + k * len;
    const double m = p.mass();
    auto put = [&](const RecordField &field, const Vec3 &a) {
      r[field.at(0, 0)] = a.x;
      r[field.at(0, 1)] = a.y;
      r[field.at(0, 2)] = a.z;
    };
    put(X, p.x);
    put(V, p.v);
    put(W, p.w);
    put(XRef, p.x);
    r[Radius.at()] = p.radius;
    r[Mass.at()] = m;
    r[Inertia.at()] = p.inertia();
    r[Id.at()] = owned[k];
    r[Flags.at()] = p.flag;
  }
  forEachBondRow(scene, [&](int a, int s, int o, double length) {
    if (slotOf[a] < 0)
      return;
    double *r = rec.data() + size_t(slotOf[a]) * len;
    r[Partner.at(s)] = o; // a record holds the partner's id
    r[Intact.at(s)] = 1.0;
    r[Rest.at(s)] = length;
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
  const int len = L.length(), head = L.haloLength();
  const int coordinate = recordField(L, "x").at(0, axis);
  // Ghosts for the neighbours: owned particles within one ghost width of the slab's faces.
  std::vector<int> toLeft, toRight;
  for (int k = 0; k < count; ++k) {
    const double c = records[size_t(k) * len + coordinate];
    if (left >= 0 && c < slabLo_ + ghostWidth_)
      toLeft.push_back(k);
    if (right >= 0 && c >= slabHi_ - ghostWidth_)
      toRight.push_back(k);
  }
  auto heads = [&](const std::vector<int> &list) {
    std::vector<double> out;
    out.reserve(list.size() * head);
    for (int k : list)
      out.insert(out.end(), records.begin() + size_t(k) * len, records.begin() + size_t(k) * len + head);
    return out;
  };
  const std::vector<double> fromLeft = comm_->exchange(heads(toRight), right, left);
  const std::vector<double> fromRight = comm_->exchange(heads(toLeft), left, right);
  fromLeft_ = int(fromLeft.size() / head);
  fromRight_ = int(fromRight.size() / head);
  const int n = count + fromLeft_ + fromRight_;
  records.resize(size_t(n) * len, 0.0);
  const std::vector<double> empty = emptyRecord(L);
  auto addGhosts = [&](const std::vector<double> &h, int first) {
    for (size_t g = 0; g < h.size() / head; ++g) {
      double *r = records.data() + (size_t(first) + g) * len;
      std::copy(h.begin() + g * head, h.begin() + (g + 1) * head, r);
      std::copy(empty.begin() + head, empty.end(), r + head); // no rows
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
  const int coordinate =
      recordField(RecordLayout{bonds_.capacity, contacts_.capacity, std::max(1, nWalls_)}, "x").at(0, axis);
  const int nOwned = particles_.nOwned;
  std::vector<double> rec = ownedRecords();
  std::vector<double> keep, goLeft, goRight;
  keep.reserve(rec.size());
  for (int k = 0; k < nOwned; ++k) {
    const double *r = rec.data() + size_t(k) * len;
    const double c = r[coordinate];
    std::vector<double> &to = (left >= 0 && c < slabLo_) ? goLeft : (right >= 0 && c >= slabHi_) ? goRight : keep;
    to.insert(to.end(), r, r + len);
  }
  const std::vector<double> fromRight = comm_->exchange(goLeft, left, right);
  const std::vector<double> fromLeft = comm_->exchange(goRight, right, left);
  for (const auto *in : {&fromLeft, &fromRight})
    for (size_t g = 0; g < in->size() / len; ++g) {
      const double c = (*in)[g * len + coordinate];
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
  requireSettled("diagnostics");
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
  const int idAt = recordField(L, "id").at();
  std::vector<int> at(nGlobal_, -1);
  for (int k = 0; k < n; ++k)
    at[int(rec[size_t(k) * len + idAt])] = k;
  // The saved fields in the one-rank layout: index fields (ids in a record) as indices in the
  // gathered order, as on one rank (a broken bond whose partner was not held points at its own
  // particle).
  L.forEachRecordField([&](auto field, int offset) {
    using Fd = decltype(field);
    if constexpr (Fd::has(kSaved)) {
      auto &v = checkpointEntries<typename Fd::value_type>(out)[p + field.name];
      using Entry = typename std::decay_t<decltype(v)>::value_type;
      const int count = L.slots(Fd::slots) * Fd::components;
      v.reserve(size_t(n) * size_t(count));
      for (int k = 0; k < n; ++k)
        for (int e = 0; e < count; ++e) {
          const double value = rec[size_t(k) * len + offset + e];
          if constexpr (Fd::has(kIndex)) {
            const int pid = int(value);
            v.push_back(Entry(pid < 0 ? -1 : (at[pid] >= 0 ? at[pid] : k)));
          } else {
            v.push_back(Entry(value));
          }
        }
    }
  });
  // The derived field, in no record: the contact partners from the ids of the live candidates,
  // as remapPartners finds them (0 past the count).
  static_assert(fieldsWithRole(kDerived) == 1, "a derived field is derived in remapPartners and here");
  const RecordField count = recordField(L, "contact_count"), partnerId = recordField(L, "contact_partner_id");
  auto &cp = out.ints[p + "contact_partner"];
  for (int k = 0; k < n; ++k) {
    const double *r = rec.data() + size_t(k) * len;
    const int live = int(r[count.at()]);
    for (int s = 0; s < L.contactCap; ++s) {
      const int pid = int(r[partnerId.at(s)]);
      cp.push_back(s < live && pid >= 0 ? at[pid] : 0);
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
  const std::vector<double> empty = emptyRecord(L);
  std::vector<double> rec;
  rec.reserve(mine.size() * size_t(len));
  for (size_t m = 0; m < mine.size(); ++m)
    rec.insert(rec.end(), empty.begin(), empty.end());
  // Every saved field of a record from its entry; index fields as ids (the records' convention).
  L.forEachRecordField([&](auto field, int offset) {
    using Fd = decltype(field);
    if constexpr (Fd::has(kSaved)) {
      const std::string name = p + field.name;
      const auto &v = checkpointEntry<typename Fd::value_type>(in, name);
      const size_t perRecord = size_t(L.slots(Fd::slots) * Fd::components);
      if (v.size() != perRecord * size_t(n))
        throw std::runtime_error("checkpoint: " + name + " has " + std::to_string(v.size()) + " values, expected " +
                                 std::to_string(perRecord * size_t(n)) + " (another case?)");
      for (size_t m = 0; m < mine.size(); ++m)
        for (size_t e = 0; e < perRecord; ++e) {
          const auto value = v[size_t(mine[m]) * perRecord + e];
          double &to = rec[m * len + offset + e];
          if constexpr (Fd::has(kIndex))
            to = value < 0 ? -1.0 : double(id[size_t(value)]);
          else
            to = double(value);
        }
    }
  });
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
  const RecordField X = recordField(L, "x"), V = recordField(L, "v"), W = recordField(L, "w"), F = recordField(L, "f"),
                    T = recordField(L, "t"), Radius = recordField(L, "radius"), Mass = recordField(L, "mass"),
                    Id = recordField(L, "id"), Flags = recordField(L, "flags"),
                    Partner = recordField(L, "bond_partner"), Intact = recordField(L, "bond_intact");
  const int n = nGlobal_;
  h.resize(n);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t k = 0; k < rec.size() / len; ++k) {
    const double *r = rec.data() + k * len;
    auto vec = [&](const RecordField &field) { return Vec3{r[field.at(0, 0)], r[field.at(0, 1)], r[field.at(0, 2)]}; };
    const int i = int(r[Id.at()]);
    h.x[i] = vec(X);
    h.v[i] = vec(V);
    h.w[i] = vec(W);
    h.f[i] = vec(F);
    h.t[i] = vec(T);
    h.radius[i] = r[Radius.at()];
    h.mass[i] = r[Mass.at()];
    h.flags[i] = int(r[Flags.at()]);
    for (int s = 0; s < L.bondCap; ++s) {
      const double partner = r[Partner.at(s)];
      if (partner < 0)
        break;
      if (r[Intact.at(s)] != 0.0) {
        ++h.intactBonds[i];
        const int a = findRoot(parent, i), c = findRoot(parent, int(partner));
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
