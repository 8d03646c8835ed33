#pragma once
/// \brief Particle, bond and contact state as Kokkos Views (structure of arrays, SI, FP64; the
/// incremental bond and contact state in StateReal, FP32 in a build with ICEDEM_STATE_FP32).
///
/// Each state is declared by one field table (ICEDEM_PARTICLE_FIELDS, ICEDEM_BOND_FIELDS,
/// ICEDEM_CONTACT_FIELDS): a line per View with its member name, its checkpoint dataset name,
/// its Kokkos data type, what its second index runs over, the value of an empty slot and its
/// roles. The declarations, the allocation, the sort permutation (SortByCell.hpp), the MPI
/// records and ghost updates (Halo.hpp, src/sim/Distributed.cpp) and the checkpoint
/// (src/sim/StateCheckpoint.hpp) iterate over the tables with forEachField, so a new field is
/// one line of its table.
#include "Types.hpp"
#include "models/WallGeometry.hpp"

#include <string>
#include <type_traits>
#include <utility>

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

/// \brief What a field of the state takes part in (a field's roles are a set of these).
enum FieldRole : unsigned {
  kSorted = 1u << 0,   ///< gathered into the new order by the sort permutation
  kMigrated = 1u << 1, ///< in a particle's record: moves with it between ranks, gathered for a checkpoint
  kHalo = 1u << 2,     ///< in a ghost's record at every rebuild (the leading part of a record)
  kHaloStep = 1u << 3, ///< sent to the ghosts at every step between two rebuilds
  kSaved = 1u << 4,    ///< a checkpoint dataset under the field's name
  kIndex = 1u << 5,    ///< a particle index (-1: none): the sort maps it into the new order, a record
                       ///< holds the particle's id instead (remapPartners turns it back)
  kDerived = 1u << 6,  ///< recomputed from other fields where records are unpacked (remapPartners): in no record
};
/// \brief The roles of a particle's own state, and of a bond or contact row (ghosts have no rows).
constexpr unsigned kParticleState = kSorted | kMigrated | kHalo | kSaved;
constexpr unsigned kRowState = kSorted | kMigrated | kSaved;
/// \brief The roles of a field written every step before it is read: in no sort, record or file.
constexpr unsigned kScratch = 0u;

/// \brief What a field's second index runs over: nothing (one entry per particle), the bond
/// slots, the contact slots or the walls.
enum class Slots { None, Bond, Contact, Wall };

// The field tables: F(member, dataset name, Kokkos data type, Slots, empty value, roles). The
// trailing [3] of a data type is the field's three components. Forces and torques are state:
// the first half kick of the next step reads them.
#define ICEDEM_PARTICLE_FIELDS(F)                                                                                      \
  F(x, "x", double *[3], None, 0, kParticleState | kHaloStep) /* position */                                           \
  F(v, "v", double *[3], None, 0, kParticleState | kHaloStep) /* velocity */                                           \
  F(w, "w", double *[3], None, 0, kParticleState | kHaloStep) /* angular velocity */                                   \
  F(f, "f", double *[3], None, 0, kParticleState)             /* force of the last evaluation */                       \
  F(t, "t", double *[3], None, 0, kParticleState)             /* torque of the last evaluation */                      \
  F(xRef, "x_ref", double *[3], None, 0, kParticleState)      /* position at the last contact-list build */            \
  F(radius, "radius", double *, None, 0, kParticleState)                                                               \
  F(mass, "mass", double *, None, 0, kParticleState)                                                                   \
  F(inertia, "inertia", double *, None, 0, kParticleState)                                                             \
  F(id, "id", int *, None, 0, kParticleState)       /* global id: the sort does not change it */                       \
  F(flags, "flags", int *, None, 0, kParticleState) /* ParticleFlag */

#define ICEDEM_BOND_FIELDS(F)                                                                                          \
  F(partner, "bond_partner", int **, Bond, -1, kRowState | kIndex) /* partner index, -1 for an empty slot */           \
  F(intact, "bond_intact", unsigned char **, Bond, 0, kRowState)   /* 1 while the bond holds */                        \
  F(mirror, "bond_mirror", unsigned char **, Bond, 255, kSorted) /* the bond's slot in its partner's row (BondTurn) */ \
  F(restLength, "bond_rest_length", double **, Bond, 0, kRowState)                                                     \
  F(shear, "bond_shear", StateReal **[3], Bond, 0, kRowState)                                                          \
  F(bending, "bond_bending", StateReal **[3], Bond, 0, kRowState)                                                      \
  F(twist, "bond_twist", StateReal **, Bond, 0, kRowState)                                                             \
  F(force, "bond_force", double **[3], Bond, 0, kScratch)   /* this step's force of the bond on the row's particle */  \
  F(torque, "bond_torque", double **[3], Bond, 0, kScratch) /* and its torque on it */

#define ICEDEM_CONTACT_FIELDS(F)                                                                                       \
  F(count, "contact_count", int *, None, 0, kRowState) /* candidates per particle */                                   \
  F(partner, "contact_partner", int **, Contact, 0, kSorted | kSaved | kIndex | kDerived) /* from partnerId */         \
  F(partnerId, "contact_partner_id", int **, Contact, -1, kRowState)    /* candidate global id (history key) */        \
  F(history, "contact_history", StateReal **[3], Contact, 0, kRowState) /* tangential spring displacement */           \
  F(wallHistory, "wall_history", StateReal **[3], Wall, 0, kRowState)   /* tangential history against each wall */

#define ICEDEM_DECLARE_FIELD(member, name, type, slots, empty, roles) Kokkos::View<type, MemSpace> member;

/// \brief Per-particle arrays. Index order changes on sort-by-cell; `id` does not.
struct ParticleState {
  int n = 0;      ///< particles held: owned first, then ghosts (copies of other ranks' particles)
  int nOwned = 0; ///< particles this rank integrates and computes forces for (n without MPI)
  ICEDEM_PARTICLE_FIELDS(ICEDEM_DECLARE_FIELD)

  void allocate(int count, int owned = -1);
};

/// \brief Bond rows: each bond appears in both particles' rows, its incremental state stored in
/// the canonical frame (acting on the lower-id particle) so that both rows hold the same numbers.
struct BondState {
  int capacity = 0;
  /// false: the force and torque rows (the scratch fields) get no slots, for an engine whose
  /// kernels never write them (KernelItems::Fused); allocate and the sort keep it so.
  bool forceRows = true;
  ICEDEM_BOND_FIELDS(ICEDEM_DECLARE_FIELD)

  void allocate(int n, int cap);
};

/// \brief Verlet contact candidates (full list) with tangential history per slot, and the
/// tangential history of every particle against every wall.
struct ContactState {
  int capacity = 0;
  ICEDEM_CONTACT_FIELDS(ICEDEM_DECLARE_FIELD)

  /// nWalls < 0: no wall-history array (the caller shares an existing one).
  void allocate(int n, int cap, int nWalls);
};

#undef ICEDEM_DECLARE_FIELD

// A visitor in host and device code calls the host lambdas of host code: nvcc is told that
// each instantiation runs where its caller does.
#if defined(__CUDACC__)
#define ICEDEM_FIELD_VISITOR _Pragma("nv_exec_check_disable")
#else
#define ICEDEM_FIELD_VISITOR
#endif

/// \brief One field of a state table, as a type: its roles, slots and components are constants
/// (a kernel tests them with `if constexpr`); the object holds its name and empty value.
template <class State, auto Member, Slots S, unsigned Roles> struct Field {
  using state_type = State;
  using view_type = std::remove_reference_t<decltype(std::declval<State &>().*Member)>;
  using value_type = typename view_type::non_const_value_type;
  static constexpr Slots slots = S;
  static constexpr unsigned roles = Roles;
  static constexpr int components = std::extent<typename view_type::data_type>::value > 0
                                        ? int(std::extent<typename view_type::data_type>::value)
                                        : 1;
  static_assert(int(view_type::rank) == (S == Slots::None ? 1 : 2) + (components > 1 ? 1 : 0),
                "a field's rank is its particle index, its slot index if any and its components if more than one");
  static_assert(!(Roles & kHalo) || (Roles & kMigrated), "a ghost's record is the leading part of a record");
  static_assert(!(Roles & kHaloStep) || S == Slots::None, "the ghost update sends particle fields only");
  static_assert(!(Roles & kDerived) || !(Roles & kMigrated), "a derived field is in no record");

  const char *name; ///< checkpoint dataset; "icedem::" + name is the View's label
  value_type empty; ///< value of a fresh allocation, an empty slot, and a ghost's rows

  KOKKOS_INLINE_FUNCTION static constexpr bool has(unsigned role) { return (Roles & role) == role; }
  KOKKOS_INLINE_FUNCTION static const view_type &of(const State &s) { return s.*Member; }
  static view_type &of(State &s) { return s.*Member; }
  /// The field in whichever of the three states it belongs to.
  template <class P, class B, class C>
  KOKKOS_INLINE_FUNCTION static const view_type &in(const P &p, const B &b, const C &c) {
    if constexpr (std::is_same_v<State, P>)
      return of(p);
    else if constexpr (std::is_same_v<State, B>)
      return of(b);
    else
      return of(c);
  }
  /// Slots of particle rows in `v` (1 without slots).
  template <class V> KOKKOS_INLINE_FUNCTION static int slotsOf(const V &v) {
    return S == Slots::None ? 1 : int(v.extent(1));
  }
  /// Element (particle i, slot s, component c) of `v`, this field's View or a mirror of it.
  template <class V> KOKKOS_INLINE_FUNCTION static decltype(auto) at(const V &v, int i, int s, int c) {
    (void)s;
    (void)c;
    if constexpr (S == Slots::None && components == 1)
      return v(i);
    else if constexpr (S == Slots::None)
      return v(i, c);
    else if constexpr (components == 1)
      return v(i, s);
    else
      return v(i, s, c);
  }
};

/// \brief The field table of one state: visit(f) calls f(field) for every field, in table order.
template <class State> struct FieldTable;

#define ICEDEM_VISIT_FIELD(member, name, type, slots, empty, roles)                                                    \
  f(Field<State, &State::member, Slots::slots, (roles)>{name, empty});

template <> struct FieldTable<ParticleState> {
  using State = ParticleState;
  ICEDEM_FIELD_VISITOR
  template <class F> KOKKOS_INLINE_FUNCTION static void visit(F &&f) { ICEDEM_PARTICLE_FIELDS(ICEDEM_VISIT_FIELD) }
};
template <> struct FieldTable<BondState> {
  using State = BondState;
  ICEDEM_FIELD_VISITOR
  template <class F> KOKKOS_INLINE_FUNCTION static void visit(F &&f) { ICEDEM_BOND_FIELDS(ICEDEM_VISIT_FIELD) }
};
template <> struct FieldTable<ContactState> {
  using State = ContactState;
  ICEDEM_FIELD_VISITOR
  template <class F> KOKKOS_INLINE_FUNCTION static void visit(F &&f) { ICEDEM_CONTACT_FIELDS(ICEDEM_VISIT_FIELD) }
};

#undef ICEDEM_VISIT_FIELD

/// \brief f(field) for every field of the particle, bond and contact tables, in that order.
ICEDEM_FIELD_VISITOR
template <class F> KOKKOS_INLINE_FUNCTION void forEachField(F &&f) {
  FieldTable<ParticleState>::visit(f);
  FieldTable<BondState>::visit(f);
  FieldTable<ContactState>::visit(f);
}

/// \brief Numbers of fields or of particle-field components with a role, at compile time.
#define ICEDEM_COUNT_FIELD(member, name, type, slots, empty, roles) +(((roles)&role) == role ? 1 : 0)
#define ICEDEM_COUNT_COMPONENTS(member, name, type, slots, empty, roles)                                               \
  +(((roles)&role) == role ? (std::extent<type>::value > 0 ? int(std::extent<type>::value) : 1) : 0)
constexpr int fieldsWithRole(unsigned role) {
  return 0 ICEDEM_PARTICLE_FIELDS(ICEDEM_COUNT_FIELD) ICEDEM_BOND_FIELDS(ICEDEM_COUNT_FIELD)
      ICEDEM_CONTACT_FIELDS(ICEDEM_COUNT_FIELD);
}
constexpr int particleComponentsWithRole(unsigned role) { return 0 ICEDEM_PARTICLE_FIELDS(ICEDEM_COUNT_COMPONENTS); }
#undef ICEDEM_COUNT_FIELD
#undef ICEDEM_COUNT_COMPONENTS

/// \brief Allocates every field of `st` for n particles (Views zeroed, then set to the field's
/// empty value where that is not zero) with `slots(s, roles)` entries per row of a field of slots
/// s and those roles; a field whose slot count is negative is left as it is.
template <class State, class SlotCount> void allocateFields(State &st, int n, const SlotCount &slots) {
  FieldTable<State>::visit([&](auto field) {
    using Fd = decltype(field);
    using View = typename Fd::view_type;
    const int count = slots(Fd::slots, Fd::roles);
    if (count < 0)
      return;
    const std::string label = std::string("icedem::") + field.name;
    if constexpr (Fd::slots == Slots::None)
      Fd::of(st) = View(label, n);
    else
      Fd::of(st) = View(label, n, count);
    if (field.empty != typename Fd::value_type(0))
      Kokkos::deep_copy(Fd::of(st), field.empty);
  });
}

inline void ParticleState::allocate(int count, int owned) {
  n = count;
  nOwned = owned < 0 ? count : owned;
  allocateFields(*this, n, [](Slots, unsigned) { return 1; });
}

inline void BondState::allocate(int n, int cap) {
  capacity = cap;
  allocateFields(*this, n, [&](Slots, unsigned roles) { return roles == kScratch && !forceRows ? 0 : cap; });
}

inline void ContactState::allocate(int n, int cap, int nWalls) {
  capacity = cap;
  allocateFields(*this, n, [&](Slots s, unsigned) {
    return s == Slots::Wall ? (nWalls < 0 ? -1 : nWalls > 0 ? nWalls : 1) : cap;
  });
}

using WallView = Kokkos::View<Wall *, MemSpace>;

} // namespace icedem
