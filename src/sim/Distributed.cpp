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
constexpr int kGhostState = 9; // x, v, w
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
  std::vector<int> filled(n, 0);
  for (const auto &b : scene.bonds) {
    const double length = norm(scene.particles[b.j].x - scene.particles[b.i].x);
    for (auto [a, o] : {std::pair<int, int>{b.i, b.j}, {b.j, b.i}}) {
      const int s = filled[a]++;
      if (slotOf[a] < 0)
        continue;
      double *r = rec.data() + size_t(slotOf[a]) * len;
      r[L.bond(s)] = o;
      r[L.bond(s) + 1] = 1.0;
      r[L.bond(s) + 2] = length;
    }
  }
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
  const int P = comm_->size(), me = comm_->rank();
  const int left = me > 0 ? me - 1 : -1, right = me + 1 < P ? me + 1 : -1;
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
}

void Simulation::migrate() {
  const int P = comm_->size(), me = comm_->rank();
  const int left = me > 0 ? me - 1 : -1, right = me + 1 < P ? me + 1 : -1;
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
  const int P = comm_->size(), me = comm_->rank();
  const int left = me > 0 ? me - 1 : -1, right = me + 1 < P ? me + 1 : -1;
  auto pack = [&](const IntView &list) {
    RecordView buf("icedem::haloGhostSend", list.extent(0), kGhostState);
    packGhostState(particles_, list, buf);
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), buf);
    return std::vector<double>(h.data(), h.data() + h.size());
  };
  auto unpack = [&](const std::vector<double> &in, int first) {
    const int count = int(in.size() / kGhostState);
    RecordView buf("icedem::haloGhostRecv", count, kGhostState);
    auto h = Kokkos::create_mirror_view(buf);
    std::copy(in.begin(), in.end(), h.data());
    Kokkos::deep_copy(buf, h);
    unpackGhostState(buf, count, first, particles_);
  };
  const std::vector<double> fromLeft = comm_->exchange(pack(sendRight_), right, left);
  const std::vector<double> fromRight = comm_->exchange(pack(sendLeft_), left, right);
  if (int(fromLeft.size()) != fromLeft_ * kGhostState || int(fromRight.size()) != fromRight_ * kGhostState)
    throw std::logic_error("Simulation: ghost update does not match the ghost layer");
  unpack(fromLeft, particles_.nOwned);
  unpack(fromRight, particles_.nOwned + fromLeft_);
  if (checkHalo_)
    checkHalo(false);
}

} // namespace icedem

namespace icedem {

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

} // namespace icedem

namespace icedem {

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
  std::vector<double> mine = ownedRecords();
  // The owner of each record travels with it (a restart on as many ranks keeps the owners).
  const int nOwned = particles_.nOwned;
  std::vector<double> owners(size_t(nOwned), double(comm_->rank()));
  const std::vector<double> rec = gatherRecords(*comm_, mine);
  std::vector<double> ownerAll;
  for (const auto &part : comm_->gather(owners))
    ownerAll.insert(ownerAll.end(), part.begin(), part.end());
  if (!comm_->root())
    return;
  const int n = int(rec.size() / len);
  // Index of each id in the gathered order: partners are stored as indices, as on one rank.
  std::vector<int> at(nGlobal_, -1);
  for (int k = 0; k < n; ++k)
    at[int(rec[size_t(k) * len + 21])] = k;
  auto &D = out.doubles;
  auto &I = out.ints;
  auto &B = out.bytes;
  const char *vec3[6] = {"x", "v", "w", "f", "t", "x_ref"};
  for (int q = 0; q < 6; ++q) {
    auto &e = D[p + vec3[q]];
    for (int k = 0; k < n; ++k)
      for (int d = 0; d < 3; ++d)
        e.push_back(rec[size_t(k) * len + 3 * q + d]);
  }
  for (auto [name, field] : {std::pair<const char *, int>{"radius", 18}, {"mass", 19}, {"inertia", 20}}) {
    auto &e = D[p + name];
    for (int k = 0; k < n; ++k)
      e.push_back(rec[size_t(k) * len + field]);
  }
  for (auto [name, field] : {std::pair<const char *, int>{"id", 21}, {"flags", 22}}) {
    auto &e = I[p + name];
    for (int k = 0; k < n; ++k)
      e.push_back((long long)rec[size_t(k) * len + field]);
  }
  auto &bp = I[p + "bond_partner"];
  auto &bi = B[p + "bond_intact"];
  auto &br = D[p + "bond_rest_length"];
  auto &bsh = D[p + "bond_shear"];
  auto &bbe = D[p + "bond_bending"];
  auto &btw = D[p + "bond_twist"];
  for (int k = 0; k < n; ++k) {
    const double *r = rec.data() + size_t(k) * len;
    for (int s = 0; s < L.bondCap; ++s) {
      const double *b = r + L.bond(s);
      const int pid = int(b[0]);
      bp.push_back(pid < 0 ? -1 : (at[pid] >= 0 ? at[pid] : k));
      bi.push_back((unsigned char)b[1]);
      br.push_back(b[2]);
      for (int d = 0; d < 3; ++d) {
        bsh.push_back(b[3 + d]);
        bbe.push_back(b[6 + d]);
      }
      btw.push_back(b[9]);
    }
  }
  auto &cc = I[p + "contact_count"];
  auto &cp = I[p + "contact_partner"];
  auto &cpi = I[p + "contact_partner_id"];
  auto &ch = D[p + "contact_history"];
  auto &wh = D[p + "wall_history"];
  for (int k = 0; k < n; ++k) {
    const double *r = rec.data() + size_t(k) * len;
    const int count = int(r[L.contactCount()]);
    cc.push_back(count);
    for (int s = 0; s < L.contactCap; ++s) {
      const int pid = int(r[L.contact(s)]);
      cpi.push_back(pid);
      cp.push_back(s < count && pid >= 0 ? at[pid] : 0);
      for (int d = 0; d < 3; ++d)
        ch.push_back(r[L.contact(s) + 1 + d]);
    }
    for (int w = 0; w < L.wallSlots; ++w)
      for (int d = 0; d < 3; ++d)
        wh.push_back(r[L.wall(w) + d]);
  }
  auto &owner = I[p + "owner_rank"];
  for (double o : ownerAll)
    owner.push_back((long long)o);
  I[p + "ranks"] = {comm_->size()};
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
  const char *vec3[6] = {"x", "v", "w", "f", "t", "x_ref"};
  std::vector<const std::vector<double> *> v3;
  for (const char *name : vec3)
    v3.push_back(&in.d(p + name));
  const auto &radius = in.d(p + "radius"), &mass = in.d(p + "mass"), &inertia = in.d(p + "inertia");
  const auto &flags = in.i(p + "flags");
  const auto &bp = in.i(p + "bond_partner");
  const auto &bi = in.b(p + "bond_intact");
  const auto &br = in.d(p + "bond_rest_length");
  const auto &bsh = in.d(p + "bond_shear");
  const auto &bbe = in.d(p + "bond_bending");
  const auto &btw = in.d(p + "bond_twist");
  const auto &cc = in.i(p + "contact_count");
  const auto &cpi = in.i(p + "contact_partner_id");
  const auto &ch = in.d(p + "contact_history");
  const auto &wh = in.d(p + "wall_history");
  if (wh.size() != size_t(n) * 3 * L.wallSlots)
    throw std::runtime_error("checkpoint: wall histories do not match this case's walls");
  std::vector<double> rec(mine.size() * size_t(len), 0.0);
  for (size_t m = 0; m < mine.size(); ++m) {
    const size_t k = size_t(mine[m]);
    double *r = rec.data() + m * len;
    for (int q = 0; q < 6; ++q)
      for (int d = 0; d < 3; ++d)
        r[3 * q + d] = (*v3[q])[3 * k + d];
    r[18] = radius[k];
    r[19] = mass[k];
    r[20] = inertia[k];
    r[21] = double(id[k]);
    r[22] = double(flags[k]);
    for (int s = 0; s < bondCap; ++s) {
      const size_t e = k * bondCap + s;
      double *b = r + L.bond(s);
      b[0] = bp[e] < 0 ? -1.0 : double(id[size_t(bp[e])]);
      b[1] = bi[e];
      b[2] = br[e];
      for (int d = 0; d < 3; ++d) {
        b[3 + d] = bsh[3 * e + d];
        b[6 + d] = bbe[3 * e + d];
      }
      b[9] = btw[e];
    }
    r[L.contactCount()] = double(cc[k]);
    for (int s = 0; s < contactCap; ++s) {
      const size_t e = k * contactCap + s;
      r[L.contact(s)] = double(cpi[e]);
      for (int d = 0; d < 3; ++d)
        r[L.contact(s) + 1 + d] = ch[3 * e + d];
    }
    for (int w = 0; w < L.wallSlots; ++w)
      for (int d = 0; d < 3; ++d)
        r[L.wall(w) + d] = wh[(k * L.wallSlots + w) * 3 + d];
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

} // namespace icedem

namespace icedem {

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
