// Every field of the state tables (kernels/State.hpp) filled with distinct values and carried
// through the sort permutation, the records of the MPI decomposition (pack, unpack and the
// partner remap, as a rebuild does them; the serial path), the per-step ghost update and a
// checkpoint file: each field comes back. The test iterates the tables themselves, so a new
// field is covered without an edit here.
#include "kernels/Halo.hpp"
#include "kernels/SortByCell.hpp"
#include "src/sim/MemoryWatch.hpp"
#include "src/sim/StateCheckpoint.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <type_traits>
#include <unistd.h>
#include <vector>

using namespace icedem;

namespace {

constexpr int kN = 7, kBondCap = 3, kContactCap = 4, kWalls = 2;

struct States {
  ParticleState p;
  BondState b;
  ContactState c;
};

States allocated() {
  States s;
  s.p.allocate(kN);
  s.b.allocate(kN, kBondCap);
  s.c.allocate(kN, kContactCap, kWalls);
  return s;
}

template <class Fd> auto hostCopy(const States &s) {
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Fd::in(s.p, s.b, s.c));
}

/// Distinct values in every field: element (i, s, c) of field number f is f * 10^6 + its flat
/// index + 1 (f * 10^4 + that + 0.25 for reals, exact in FP32; the flat index + 1 for bytes), an index field a particle
/// index or -1, ids a permutation of 0 .. n-1. Then what a run keeps true: every contact slot live (count at least the
/// capacity), its partner a particle and the partner id that particle's id.
States filled() {
  States s = allocated();
  int number = 0;
  forEachField([&](auto field) {
    using Fd = decltype(field);
    using T = typename Fd::value_type;
    auto h = Kokkos::create_mirror_view(Fd::in(s.p, s.b, s.c));
    const int slots = Fd::slotsOf(h);
    ++number;
    for (int i = 0; i < kN; ++i)
      for (int sl = 0; sl < slots; ++sl)
        for (int c = 0; c < Fd::components; ++c) {
          const long long flat = (long long)(i * slots + sl) * Fd::components + c;
          if constexpr (Fd::has(kIndex))
            Fd::at(h, i, sl, c) = (i + sl) % 4 == 3 ? -1 : T((3 * i + sl + 1 + number) % kN);
          else if constexpr (sizeof(T) == 1)
            Fd::at(h, i, sl, c) = T(flat + 1);
          else if constexpr (std::is_floating_point_v<T>) // exact in FP32 too (below 2^24)
            Fd::at(h, i, sl, c) = T(number * 10000LL + flat + 1) + T(0.25);
          else
            Fd::at(h, i, sl, c) = T(number * 1000000LL + flat + 1);
        }
    Kokkos::deep_copy(Fd::in(s.p, s.b, s.c), h);
  });
  auto id = Kokkos::create_mirror_view(s.p.id);
  for (int i = 0; i < kN; ++i)
    id(i) = (3 * i + 2) % kN;
  Kokkos::deep_copy(s.p.id, id);
  auto count = Kokkos::create_mirror_view(s.c.count);
  auto partner = Kokkos::create_mirror_view(s.c.partner);
  auto partnerId = Kokkos::create_mirror_view(s.c.partnerId);
  for (int i = 0; i < kN; ++i) {
    count(i) = kContactCap + i;
    for (int sl = 0; sl < kContactCap; ++sl) {
      partner(i, sl) = (i + 2 * sl + 1) % kN;
      partnerId(i, sl) = id(partner(i, sl));
    }
  }
  Kokkos::deep_copy(s.c.count, count);
  Kokkos::deep_copy(s.c.partner, partner);
  Kokkos::deep_copy(s.c.partnerId, partnerId);
  return s;
}

IntView toView(const std::vector<int> &v) {
  IntView out("order", v.size());
  auto h = Kokkos::create_mirror_view(out);
  for (size_t k = 0; k < v.size(); ++k)
    h(k) = v[k];
  Kokkos::deep_copy(out, h);
  return out;
}

/// Expects every field of `moved` that has one of the roles `carried` to hold at k what
/// `original` holds at order[k] (an index field: the new index of its particle), and every
/// other field its empty value. Returns how many fields were compared.
int expectMoved(const States &original, const States &moved, const std::vector<int> &order, unsigned carried,
                const std::string &path) {
  std::vector<int> inverse(order.size());
  for (size_t k = 0; k < order.size(); ++k)
    inverse[order[k]] = int(k);
  int compared = 0;
  forEachField([&](auto field) {
    using Fd = decltype(field);
    const auto a = hostCopy<Fd>(original), b = hostCopy<Fd>(moved);
    const bool isCarried = (Fd::roles & carried) != 0;
    compared += isCarried ? 1 : 0;
    ASSERT_EQ(a.size(), b.size()) << field.name;
    int wrong = 0;
    std::string first;
    for (int k = 0; k < kN; ++k)
      for (int s = 0; s < Fd::slotsOf(a); ++s)
        for (int c = 0; c < Fd::components; ++c) {
          auto expected = isCarried ? Fd::at(a, order[k], s, c) : field.empty;
          if constexpr (Fd::has(kIndex))
            if (isCarried && expected >= 0)
              expected = inverse[expected];
          const auto got = Fd::at(b, k, s, c);
          if (!(got == expected) && wrong++ == 0)
            first = "(" + std::to_string(k) + ", " + std::to_string(s) + ", " + std::to_string(c) +
                    "): " + std::to_string(double(got)) + ", expected " + std::to_string(double(expected));
        }
    EXPECT_EQ(wrong, 0) << path << ": field " << field.name << (isCarried ? "" : " (not carried)") << " differs at "
                        << wrong << " elements, first " << first;
  });
  return compared;
}

} // namespace

TEST(StateTable, FilledFieldsAreDistinct) {
  // What a mix-up could swap differs: the values of one slot and component over the particles,
  // and those of one particle over its slots and components (an index field's -1 apart).
  const States s = filled();
  int fields = 0;
  forEachField([&](auto field) {
    using Fd = decltype(field);
    const auto h = hostCopy<Fd>(s);
    const int slots = Fd::slotsOf(h);
    auto distinct = [&](auto &&element, int count) {
      std::set<double> seen;
      for (int e = 0; e < count; ++e) {
        const double v = double(element(e));
        if (Fd::has(kIndex) && v == -1.0)
          continue;
        if (!seen.insert(v).second)
          return false;
      }
      return true;
    };
    for (int sl = 0; sl < slots; ++sl)
      for (int c = 0; c < Fd::components; ++c)
        EXPECT_TRUE(distinct([&](int i) { return Fd::at(h, i, sl, c); }, kN)) << field.name << " slot " << sl;
    for (int i = 0; i < kN; ++i)
      EXPECT_TRUE(
          distinct([&](int e) { return Fd::at(h, i, e / Fd::components, e % Fd::components); }, slots * Fd::components))
          << field.name << " particle " << i;
    ++fields;
  });
  EXPECT_EQ(fields, fieldsWithRole(0));
}

TEST(StateTable, SortPermutationCarriesEveryField) {
  // Each field in one piece, and every field of slots one slot at a time (as large fields go).
  for (const long long bySlotAbove : {kSortBySlotAbove, 0LL}) {
    const std::string how = bySlotAbove > 0 ? "by field" : "by slot";
    const States original = filled();
    const std::vector<int> order = {4, 0, 6, 2, 5, 1, 3};
    std::vector<int> back(kN);
    for (int k = 0; k < kN; ++k)
      back[order[k]] = k;
    States s = filled();
    permuteParticles(s.p, s.b, s.c, toView(order), bySlotAbove);
    const int compared = expectMoved(original, s, order, kSorted, "sorted " + how);
    EXPECT_EQ(compared, fieldsWithRole(kSorted));
    permuteParticles(s.p, s.b, s.c, toView(back), bySlotAbove);
    std::vector<int> identity(kN);
    for (int k = 0; k < kN; ++k)
      identity[k] = k;
    expectMoved(original, s, identity, kSorted, "sorted and back " + how);
  }
}

// Through a kept scratch (SortScratch, as the engine sorts): every field carried as without it,
// the scratch fields refilled with their empty value, whole fields and fields by slot; the second
// sort allocates nothing and leaves every field where it was.
TEST(StateTable, SortThroughItsScratchCarriesEveryFieldAndAllocatesNothingAgain) {
  for (const long long bySlotAbove : {kSortBySlotAbove, 0LL}) {
    const std::string how = bySlotAbove > 0 ? "by field" : "by slot";
    const States original = filled();
    const std::vector<int> order = {4, 0, 6, 2, 5, 1, 3};
    std::vector<int> back(kN), identity(kN);
    for (int k = 0; k < kN; ++k) {
      back[order[k]] = k;
      identity[k] = k;
    }
    States s = filled();
    SortScratch scratch;
    permuteParticles(s.p, s.b, s.c, toView(order), bySlotAbove, &scratch);
    EXPECT_EQ(expectMoved(original, s, order, kSorted, "through the scratch " + how), fieldsWithRole(kSorted));
    EXPECT_GT(scratch.bytes(), 0);
    std::vector<const void *> where;
    forEachField([&](auto field) { where.push_back(decltype(field)::in(s.p, s.b, s.c).data()); });
    const IntView backView = toView(back);
    {
      MemoryWatch watch;
      permuteParticles(s.p, s.b, s.c, backView, bySlotAbove, &scratch);
      Kokkos::fence();
      EXPECT_EQ(watch.peak(), 0) << how;
      EXPECT_EQ(watch.inUse(), 0) << how;
    }
    size_t k = 0;
    forEachField([&](auto field) {
      EXPECT_EQ(decltype(field)::in(s.p, s.b, s.c).data(), where[k++]) << field.name << " " << how;
    });
    expectMoved(original, s, identity, kSorted, "through the scratch and back " + how);
  }
}

TEST(StateTable, SortHoldsOneFieldTwiceAtMost) {
  States s = filled();
  long long state = 0, largest = 0, largestColumn = 0;
  forEachField([&](auto field) {
    using Fd = decltype(field);
    const auto &v = Fd::in(s.p, s.b, s.c);
    const long long bytes = (long long)(v.span() * sizeof(typename Fd::value_type));
    state += bytes;
    largest = std::max(largest, bytes);
    // One particle field, or one slot of a field of slots: what a sort by slot holds twice.
    largestColumn = std::max(largestColumn, Fd::slots == Slots::None ? bytes : bytes / Fd::slotsOf(v));
  });
  ASSERT_GT(state, 4 * largest); // a sort that copied the whole state at once would fail below
  ASSERT_GT(largest, 2 * largestColumn);
  auto rounded = [](long long bytes) { return (bytes + 7) / 8 * 8; };
  const long long inverse = rounded(kN * (long long)sizeof(int));
  const IntView order = toView({4, 0, 6, 2, 5, 1, 3});
  {
    MemoryWatch watch;
    permuteParticles(s.p, s.b, s.c, order);
    // Beyond the state before the sort: the inverse permutation (an int a particle) and one
    // field in both orders, each allocation rounded up to 8 bytes; afterwards, the same state
    // (fields of the same sizes) and nothing else.
    EXPECT_LE(watch.peak(), rounded(largest) + inverse);
    EXPECT_GT(watch.peak(), 0);
    EXPECT_EQ(watch.inUse(), 0);
  }
  {
    MemoryWatch watch;
    permuteParticles(s.p, s.b, s.c, order, 0);
    // Every field of slots one slot at a time: one slot's column beside the state.
    EXPECT_LE(watch.peak(), rounded(largestColumn) + inverse);
    EXPECT_EQ(watch.inUse(), 0);
  }
}

TEST(StateTable, RecordsCarryEveryMigratedFieldAndTheRemapDerivesTheRest) {
  const States original = filled();
  const std::vector<int> order = {2, 6, 1, 5, 0, 4, 3};
  const RecordLayout L{kBondCap, kContactCap, kWalls};
  int doubles = 0, halo = 0;
  forEachField([&](auto field) {
    using Fd = decltype(field);
    const int size = L.slots(Fd::slots) * Fd::components;
    doubles += Fd::has(kMigrated) ? size : 0;
    halo += Fd::has(kHalo) ? size : 0;
  });
  EXPECT_EQ(L.length(), doubles);
  EXPECT_EQ(L.haloLength(), halo);

  // Records of the particles in `order`, unpacked into a new state, partners remapped.
  RecordView records("records", kN, L.length());
  packRecords(original.p, original.b, original.c, L, toView(order), records);
  States s = allocated();
  unpackRecords(records, L, s.p, s.b, s.c);
  IntView indexOfId("indexOfId", kN);
  indexParticles(s.p, indexOfId);
  EXPECT_EQ(remapPartners(s.p, s.b, s.c, indexOfId, true), 0);
  const int compared = expectMoved(original, s, order, kMigrated | kDerived, "records");
  EXPECT_EQ(compared, fieldsWithRole(kMigrated) + fieldsWithRole(kDerived));

  // The per-step ghost update: the kHaloStep fields only.
  RecordView ghostState("ghostState", kN, kGhostState);
  packGhostState(original.p, toView(order), ghostState);
  States g = allocated();
  unpackGhostState(ghostState, kN, 0, g.p);
  States expected = allocated();
  FieldTable<ParticleState>::visit([&](auto field) {
    using Fd = decltype(field);
    if constexpr (Fd::has(kHaloStep))
      Kokkos::deep_copy(Fd::of(expected.p), Fd::of(original.p));
  });
  // Compared particle fields only: the rows of both are empty.
  int perStep = 0;
  FieldTable<ParticleState>::visit([&](auto field) {
    using Fd = decltype(field);
    const auto a = hostCopy<Fd>(expected), b = hostCopy<Fd>(g);
    int wrong = 0;
    for (int k = 0; k < kN; ++k)
      for (int c = 0; c < Fd::components; ++c)
        wrong += Fd::at(b, k, 0, c) == (Fd::has(kHaloStep) ? Fd::at(a, order[k], 0, c) : field.empty) ? 0 : 1;
    perStep += Fd::has(kHaloStep) ? Fd::components : 0;
    EXPECT_EQ(wrong, 0) << "ghost update: field " << field.name;
  });
  EXPECT_EQ(perStep, kGhostState);
}

TEST(StateTable, CheckpointFileCarriesEverySavedField) {
  const States original = filled();
  CheckpointData data;
  saveStateFields(data, "engine/", original.p, original.b, original.c);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("icedem_fields_" + std::to_string(::getpid()) + ".h5")).string();
  writeCheckpoint(path, data);
  const CheckpointData read = readCheckpoint(path);
  std::filesystem::remove(path);
  // The datasets of the file format so far keep their names.
  for (const char *name : {"x",
                           "v",
                           "w",
                           "f",
                           "t",
                           "x_ref",
                           "radius",
                           "mass",
                           "inertia",
                           "id",
                           "flags",
                           "bond_partner",
                           "bond_intact",
                           "bond_rest_length",
                           "bond_shear",
                           "bond_bending",
                           "bond_twist",
                           "contact_count",
                           "contact_partner",
                           "contact_partner_id",
                           "contact_history",
                           "wall_history"}) {
    const std::string key = std::string("engine/") + name;
    EXPECT_TRUE(read.doubles.count(key) + read.ints.count(key) + read.bytes.count(key) == 1) << key;
  }
  States s = allocated();
  loadStateFields(read, "engine/", s.p, s.b, s.c);
  std::vector<int> identity(kN);
  for (int k = 0; k < kN; ++k)
    identity[k] = k;
  const int compared = expectMoved(original, s, identity, kSaved, "checkpoint");
  EXPECT_EQ(compared, fieldsWithRole(kSaved));
  EXPECT_EQ(int(read.doubles.size() + read.ints.size() + read.bytes.size()), fieldsWithRole(kSaved));
}
