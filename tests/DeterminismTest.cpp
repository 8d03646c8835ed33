// The same case twice gives a bit-identical state; so do re-sorting and another thread count:
// every force of a particle is summed in an order fixed by the particle, wall forces in fixed point.
#include "CliRun.hpp"
#include "TestScenes.hpp"
#include "src/config/CaseConfig.hpp"
#include "src/geometry/Builders.hpp"
#include "src/physics/CaseLaws.hpp"
#include "src/io/Checkpoint.hpp"
#include "kernels/ClosingKernel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <unistd.h>

using namespace icedem;

namespace {

Simulation defaultCase(int sortInterval, KernelItems items = KernelItems::Auto, bool forcesAhead = false,
                       double skinScale = 1.0) {
  const CaseConfig c = loadCase(test::sourceDir() + "/cases/plate_impact.toml",
                                {"plate.length=0.5", "plate.width=0.5", "sphere.0.position=[0.25, 0.25, 0.075]"});
  const Scene s = buildScene(c);
  SimParams p = buildParams(c, s);
  p.sortInterval = sortInterval;
  p.kernelItems = items;
  p.forcesAhead = forcesAhead;
  p.skin *= skinScale;
  p.bondTurnsFrom = 0;   // the fused engine's bond rows in turn at this size on every backend
  p.foldedCloseFrom = 0; // and the unlisted particles closed by the kernel launched ahead
  return Simulation(p, s);
}

/// The command line of 0.06 s of the HSVA cone breaking a small sheet (bonds break, the cone
/// carries load from the first steps). Wherever a step launches the next forces ahead, that kernel
/// also closes the particles away from the walls, on every backend (run.folded_close).
std::string shrunkHsva() {
  return test::sourceDir() + "/cases/hsva/cone_v380.toml --set plate.length=0.6 --set plate.width=0.8 --set "
                             "structure.position=[0.906,0.4,0.0] --set run.end_time=0.06 --set run.snapshot_interval=0 "
                             "--set run.folded_close=on";
}

template <class T> bool bitEqual(const std::vector<T> &a, const std::vector<T> &b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

/// Expects the runs written to folders `a` and `b` to end the same bit for bit: the engine's state,
/// the structure of the first case and the load records.
void expectSameEnd(const std::filesystem::path &a, const std::filesystem::path &b, const std::string &what) {
  const auto ca = readCheckpoint((a / "checkpoint.h5").string());
  const auto cb = readCheckpoint((b / "checkpoint.h5").string());
  for (const char *name :
       {"engine/x", "engine/v", "engine/w", "engine/f", "engine/t", "engine/wall_history", "engine/wall_force"})
    EXPECT_TRUE(bitEqual(ca.d(name), cb.d(name))) << what << ": " << name;
  EXPECT_EQ(ca.d("case0/structure_q"), cb.d("case0/structure_q")) << what;
  EXPECT_EQ(test::readFile(a / "loads.csv"), test::readFile(b / "loads.csv")) << what;
}

} // namespace

TEST(Determinism, SameCaseTwiceIsBitIdentical) {
  Simulation a = defaultCase(20), b = defaultCase(20);
  a.advance(3000);
  b.advance(3000);
  ASSERT_GT(a.sorts(), 1);
  const HostParticles ha = a.hostParticles(), hb = b.hostParticles();
  EXPECT_TRUE(bitEqual(ha.x, hb.x));
  EXPECT_TRUE(bitEqual(ha.v, hb.v));
  EXPECT_TRUE(bitEqual(ha.w, hb.w));
  EXPECT_TRUE(bitEqual(ha.intactBonds, hb.intactBonds));
}

// Sorting changes only the order in which each particle sums its forces, so the two runs differ
// by round-off, which the impact amplifies only slowly over 3000 steps (~13 ms): positions agree
// to 1e-9 m (the particles are 32 mm) and the same bonds are intact.
TEST(Determinism, ResortingChangesNothing) {
  Simulation sorted = defaultCase(20), unsorted = defaultCase(0);
  sorted.advance(3000);
  unsorted.advance(3000);
  EXPECT_GT(sorted.sorts(), 1);
  EXPECT_EQ(unsorted.sorts(), 0);
  const HostParticles hs = sorted.hostParticles(), hu = unsorted.hostParticles();
  // Bit for bit: the particle order changes no sum.
  EXPECT_TRUE(bitEqual(hs.x, hu.x));
  EXPECT_TRUE(bitEqual(hs.v, hu.v));
  EXPECT_TRUE(bitEqual(hs.w, hu.w));
  EXPECT_EQ(hs.intactBonds, hu.intactBonds);
  // The striker has hit the plate by then: the comparison covers contact physics too.
  const Vec3 strikerV = hs.v.back();
  EXPECT_GT(strikerV.z, -6.0 + 0.01);
}

// The bond kernel spread over particles or over bond slots (the GPUs' small-sheet choice)
// evaluates every bond once with the same arithmetic, and the fused kernel evaluates each bond
// from both of its ends with that arithmetic again: the impact, which breaks bonds and makes new
// contacts, ends bit for bit the same all three ways.
TEST(Determinism, KernelItemsChangeNothing) {
  Simulation byParticle = defaultCase(20, KernelItems::Particle), bySlot = defaultCase(20, KernelItems::Slot),
             fused = defaultCase(20, KernelItems::Fused);
  const long long bondsBefore = byParticle.intactBonds();
  byParticle.advance(3000);
  bySlot.advance(3000);
  fused.advance(3000);
  const HostParticles hp = byParticle.hostParticles(), hs = bySlot.hostParticles(), hf = fused.hostParticles();
  EXPECT_TRUE(bitEqual(hp.x, hs.x));
  EXPECT_TRUE(bitEqual(hp.v, hs.v));
  EXPECT_TRUE(bitEqual(hp.w, hs.w));
  EXPECT_TRUE(bitEqual(hp.intactBonds, hs.intactBonds));
  EXPECT_TRUE(bitEqual(hp.x, hf.x));
  EXPECT_TRUE(bitEqual(hp.v, hf.v));
  EXPECT_TRUE(bitEqual(hp.w, hf.w));
  EXPECT_TRUE(bitEqual(hp.intactBonds, hf.intactBonds));
  // Both rows of every bond still hold the same state: the checkpoints agree in every bond array.
  CheckpointData cp, cf;
  byParticle.saveState(cp, "engine");
  fused.saveState(cf, "engine");
  for (const char *name : {"engine/bond_shear", "engine/bond_bending", "engine/bond_twist"})
    EXPECT_TRUE(bitEqual(cp.d(name), cf.d(name))) << name;
  EXPECT_TRUE(bitEqual(cp.b("engine/bond_intact"), cf.b("engine/bond_intact")));
  // The comparison covers broken bonds and the striker's contacts.
  EXPECT_LT(byParticle.intactBonds(), bondsBefore);
  EXPECT_GT(hp.v.back().z, -6.0 + 0.01);
  // The fused engine holds no force and torque rows: 48 bytes a bond slot less, sorts included.
  EXPECT_GT(fused.sorts(), 1);
  EXPECT_EQ(byParticle.stateBytes() - fused.stateBytes(),
            (long long)byParticle.particleCount() * byParticle.bondCapacity() * 48);
}

TEST(Determinism, BondRowsInTurnSettleEitherWay) {
  // The fused engine's bond rows in turn (BondTurn): after an odd and an even number of steps the
  // current state lies in the higher-id rows and in the lower-id rows; either way the step that
  // ends the run copies it into the other rows, so that every bond array equals the bond kernel's
  // (both rows written by each evaluation) bit for bit. Bonds break within these steps, and the
  // run is refused a checkpoint while one row of each bond holds the state.
  for (const int steps : {1101, 1100}) {
    Simulation byParticle = defaultCase(20, KernelItems::Particle), fused = defaultCase(20, KernelItems::Fused);
    const long long bondsBefore = byParticle.intactBonds();
    byParticle.advance(steps);
    fused.advance(steps);
    EXPECT_LT(fused.intactBonds(), bondsBefore) << steps;
    CheckpointData cp, cf;
    byParticle.saveState(cp, "engine");
    fused.saveState(cf, "engine");
    for (const char *name :
         {"engine/x", "engine/v", "engine/w", "engine/bond_shear", "engine/bond_bending", "engine/bond_twist"})
      EXPECT_TRUE(bitEqual(cp.d(name), cf.d(name))) << name << " after " << steps << " steps";
    EXPECT_TRUE(bitEqual(cp.b("engine/bond_intact"), cf.b("engine/bond_intact"))) << steps;
    fused.step(false, true); // nothing is launched ahead on a host backend, but the rows are in a turn
    CheckpointData again;
    EXPECT_THROW(fused.saveState(again, "engine"), std::logic_error);
    EXPECT_THROW(fused.potentialEnergy(), std::logic_error);
    fused.step(false, false);
    EXPECT_NO_THROW(fused.saveState(again, "engine"));
  }
}

TEST(Determinism, ThreadCountChangesNothing) {
  // 0.06 s of the HSVA cone breaking a small sheet on 1 and on 2 host threads (and another sort
  // interval): the final checkpoints hold the same particle state bit for bit.
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("icedem_threads_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva = shrunkHsva();
  ASSERT_TRUE(test::runQuiet(hsva + " --threads 1", out / "one"));
  ASSERT_TRUE(test::runQuiet(hsva + " --threads 2 --set run.sort_interval=37", out / "two"));
  const auto a = readCheckpoint((out / "one" / "checkpoint.h5").string());
  const auto b = readCheckpoint((out / "two" / "checkpoint.h5").string());
  // Index order differs (other sorts): compare by particle id.
  const auto &ida = a.i("engine/id"), &idb = b.i("engine/id");
  std::vector<size_t> atB(idb.size());
  for (size_t k = 0; k < idb.size(); ++k)
    atB[size_t(idb[k])] = k;
  int differing = 0;
  for (const char *name : {"engine/x", "engine/v", "engine/w"})
    for (size_t k = 0; k < ida.size(); ++k)
      for (int d = 0; d < 3; ++d)
        differing += a.d(name)[3 * k + d] != b.d(name)[3 * atB[size_t(ida[k])] + d];
  EXPECT_EQ(differing, 0);
  EXPECT_EQ(a.d("case0/structure_q"), b.d("case0/structure_q"));
  EXPECT_LT(test::jsonNumber(test::readFile(out / "one" / "summary.json"), "bonds_intact"),
            test::jsonNumber(test::readFile(out / "one" / "summary.json"), "bonds_initial"));
  fs::remove_all(out);
}

TEST(Determinism, FusedDriftChangesNothing) {
  // The drift done by the previous step's closing kernel against its own kernel every step: the
  // same state, records and loads bit for bit. Snapshots every 10 ms and records every 1 ms make
  // many steps unfused (each must leave the state whole: reading a drifted state throws).
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("icedem_drift_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva = shrunkHsva() + " --set run.snapshot_interval=0.01";
  ASSERT_TRUE(test::runQuiet(hsva + " --set run.drift_kernel=separate", out / "separate"));
  ASSERT_TRUE(test::runQuiet(hsva + " --set run.drift_kernel=fused", out / "fused"));
  const auto a = readCheckpoint((out / "separate" / "checkpoint.h5").string());
  const auto b = readCheckpoint((out / "fused" / "checkpoint.h5").string());
  for (const char *name : {"engine/x", "engine/v", "engine/w", "engine/f", "engine/wall_history", "engine/wall_force"})
    EXPECT_TRUE(bitEqual(a.d(name), b.d(name))) << name;
  EXPECT_EQ(a.d("case0/structure_q"), b.d("case0/structure_q"));
  EXPECT_EQ(test::readFile(out / "separate" / "loads.csv"), test::readFile(out / "fused" / "loads.csv"));
  EXPECT_GT(test::jsonNumber(test::readFile(out / "fused" / "summary.json"), "Fx_step_max_N"), 1.0);
  fs::remove_all(out);
}

TEST(Determinism, DriftedStateIsNotRead) {
  // Between a step that fused the next drift and the next step, the positions are the next
  // step's: a read of them throws; a step without the fusion makes them whole again, the same
  // bits as stepping without it throughout.
  Simulation a = defaultCase(10), b = defaultCase(10);
  for (int k = 0; k < 200; ++k) {
    a.step(true);
    b.step(false);
  }
  EXPECT_TRUE(a.drifted());
  EXPECT_FALSE(b.drifted());
  EXPECT_THROW(a.diagnostics(0, a.particleCount()), std::logic_error);
  EXPECT_THROW(a.hostParticles(), std::logic_error);
  CheckpointData data;
  EXPECT_THROW(a.saveState(data, "engine"), std::logic_error);
  a.step(false);
  b.step(false);
  EXPECT_FALSE(a.drifted());
  const HostParticles ha = a.hostParticles(), hb = b.hostParticles();
  EXPECT_TRUE(bitEqual(ha.x, hb.x));
  EXPECT_TRUE(bitEqual(ha.v, hb.v));
  EXPECT_EQ(a.diagnostics(0, a.particleCount()).kineticTranslation,
            b.diagnostics(0, b.particleCount()).kineticTranslation);
}

// The next step's bonds and contacts launched behind the closing kernel, before the host has read
// the step's sums: the impact, with a tenth of the usual skin (a contact-list rebuild whenever a
// particle has moved half of it, a sort with every tenth), ends as stepping without it does, bit
// for bit.
// Every rebuild but the first comes after a kernel launched ahead that had to do nothing (its
// guard read the rebuild due from the closing sums): had it done its work, the bond and contact
// histories would have been advanced twice.
TEST(Determinism, ForcesAheadChangeNothing) {
  Simulation a = defaultCase(10, KernelItems::Fused, true, 0.1), b = defaultCase(10, KernelItems::Fused, false, 0.1);
  const long long rebuildsBefore = a.contactRebuilds();
  for (int k = 0; k < 1500; ++k) {
    a.step(true, true);
    b.step(true, true);
  }
  EXPECT_TRUE(a.forcesAhead());
  EXPECT_FALSE(b.forcesAhead()) << "SimParams::forcesAhead off: nothing is launched ahead";
  EXPECT_GT(a.contactRebuilds() - rebuildsBefore, 20);
  // Until the next step the bonds are the next step's: reading or rebuilding them throws.
  EXPECT_THROW(a.intactBonds(), std::logic_error);
  EXPECT_THROW(a.rebuildContacts(false), std::logic_error);
  a.step(false);
  b.step(false);
  EXPECT_FALSE(a.forcesAhead());
  EXPECT_EQ(a.contactRebuilds(), b.contactRebuilds());
  EXPECT_EQ(a.intactBonds(), b.intactBonds());
  EXPECT_LT(a.intactBonds(), a.bondCountInitial()) << "the striker has broken bonds";
  const HostParticles ha = a.hostParticles(), hb = b.hostParticles();
  EXPECT_TRUE(bitEqual(ha.x, hb.x));
  EXPECT_TRUE(bitEqual(ha.v, hb.v));
  EXPECT_TRUE(bitEqual(ha.w, hb.w));
  EXPECT_TRUE(bitEqual(ha.f, hb.f));
  EXPECT_TRUE(bitEqual(ha.t, hb.t));
  EXPECT_TRUE(bitEqual(ha.intactBonds, hb.intactBonds));
}

// The cone towed into a small sheet at constant velocity, stepped with the next step's bonds and
// contacts launched ahead: the listed wall contacts evaluated in the closing kernel (below
// SimParams::wallsInClosingBelow) or in a kernel of their own (the threshold at 0) give the state
// and wall forces of stepping without launching ahead, bit for bit, with a fifth of the skin
// (contact-list rebuilds after kernels launched ahead that had to do nothing).
TEST(Determinism, ListedWallsInTheClosingKernelChangeNothing) {
  // The cone just clear of the sheet: it meets the ice within the first steps.
  const CaseConfig c =
      loadCase(test::sourceDir() + "/cases/hsva/cone_v380.toml",
               {"plate.length=0.6", "plate.width=0.8", "structure.position=[0.9,0.4,0.0]", "run.kernel_items=fused"});
  const Scene scene = buildScene(c);
  const auto engine = [&](bool ahead, int wallsInClosingBelow) {
    SimParams p = buildParams(c, scene);
    p.forcesAhead = ahead;
    p.wallsInClosingBelow = wallsInClosingBelow;
    p.foldedCloseFrom = 0; // the particles away from the walls closed by the kernel launched ahead
    p.skin *= 0.2;
    return Simulation(p, scene);
  };
  Simulation inClosing = engine(true, 150000), apart = engine(true, 0), plain = engine(false, 0);
  ASSERT_LT(inClosing.ownedCount(), 150000);
  ASSERT_EQ(resolveClosingItems(inClosing.closingItems()), ClosingItems::WallList);
  int cone = -1;
  for (size_t k = 0; k < scene.walls.size(); ++k)
    if (scene.role(k) == WallRole::Structure)
      cone = int(k);
  ASSERT_GE(cone, 0);
  const Vec3 towing{-0.38, 0.0, 0.0};
  const long long rebuildsBefore = plain.contactRebuilds();
  double peak = 0.0;
  for (int k = 0; k < 3000; ++k) {
    for (Simulation *sim : {&inClosing, &apart, &plain}) {
      sim->step(true, true);
      sim->setWallMotion(cone, sim->time() * towing, towing); // a rigid structure, towed
    }
    ASSERT_TRUE(bitEqual(inClosing.wallForces(), plain.wallForces())) << "step " << k;
    ASSERT_TRUE(bitEqual(apart.wallForces(), plain.wallForces())) << "step " << k;
    peak = std::max(peak, std::abs(plain.wallForces()[3 * cone]));
  }
  EXPECT_TRUE(inClosing.forcesAhead());
  EXPECT_TRUE(apart.forcesAhead());
  EXPECT_GT(peak, 1.0) << "the cone loads the ice";
  EXPECT_GT(plain.contactRebuilds() - rebuildsBefore, 3);
  for (Simulation *sim : {&inClosing, &apart, &plain})
    sim->step(false);
  const HostParticles h = plain.hostParticles();
  for (Simulation *sim : {&inClosing, &apart}) {
    EXPECT_EQ(sim->contactRebuilds(), plain.contactRebuilds());
    EXPECT_EQ(sim->intactBonds(), plain.intactBonds());
    const HostParticles o = sim->hostParticles();
    EXPECT_TRUE(bitEqual(o.x, h.x));
    EXPECT_TRUE(bitEqual(o.v, h.v));
    EXPECT_TRUE(bitEqual(o.w, h.w));
    EXPECT_TRUE(bitEqual(o.f, h.f));
    EXPECT_TRUE(bitEqual(o.t, h.t));
  }
}

// A run with the structure on its spring: the cone's wall forces evaluated after the structure
// has moved through the wall list, or inside the closing kernel (the one reduction, as an array or
// over teams: both copy the displacement for the guard at their end), with the next step's bonds
// and contacts launched ahead; the load records every 1 ms leave steps without it. The same state
// and loads as without it, bit for bit.
TEST(Determinism, ForcesAheadWithAStructureChangeNothing) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("icedem_ahead_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva = shrunkHsva() + " --set run.kernel_items=fused";
  ASSERT_TRUE(test::runQuiet(hsva + " --set run.forces_ahead=off", out / "off"));
  ASSERT_TRUE(test::runQuiet(hsva + " --set run.forces_ahead=on", out / "on"));
  ASSERT_TRUE(test::runQuiet(hsva + " --set run.forces_ahead=on --set run.folded_close=off", out / "unfolded"));
  ASSERT_TRUE(test::runQuiet(hsva + " --set run.forces_ahead=on --set run.closing_kernel=reduce", out / "reduce"));
  ASSERT_TRUE(
      test::runQuiet(hsva + " --set run.forces_ahead=on --set run.closing_kernel=reduce_teams", out / "reduce_teams"));
  for (const char *form : {"on", "unfolded", "reduce", "reduce_teams"})
    expectSameEnd(out / "off", out / form, form);
  EXPECT_GT(test::jsonNumber(test::readFile(out / "on" / "summary.json"), "Fx_step_max_N"), 1.0);
  // Each summary names the forms its run took, so that timings of the same case can be told apart.
  const std::string off = test::readFile(out / "off" / "summary.json");
  const std::string on = test::readFile(out / "on" / "summary.json");
  for (const char *entry : {"\"items\": \"fused\"", "\"closing\": \"wall_list\"", "\"drift\": \"fused\""}) {
    EXPECT_NE(off.find(entry), std::string::npos) << entry;
    EXPECT_NE(on.find(entry), std::string::npos) << entry;
  }
  EXPECT_NE(off.find("\"forces_ahead\": false"), std::string::npos);
  EXPECT_NE(on.find("\"forces_ahead\": true"), std::string::npos);
  // The closing of the particles away from the walls folded into the kernel launched ahead
  // (run.folded_close = "on"), or not.
  EXPECT_NE(off.find("\"folded_close\": false"), std::string::npos);
  EXPECT_NE(on.find("\"folded_close\": true"), std::string::npos);
  EXPECT_NE(test::readFile(out / "unfolded" / "summary.json").find("\"folded_close\": false"), std::string::npos);
  EXPECT_NE(test::readFile(out / "reduce" / "summary.json").find("\"closing\": \"reduce\""), std::string::npos);
  fs::remove_all(out);
}

// The closing kernel's forms: the wall forces are integer sums and the displacement test a
// maximum, so the HSVA cone breaking a small sheet (bonds breaking, the cone's load at every step)
// ends the same bit for bit, its load records and its state.
TEST(Determinism, ClosingPassesChangeNothing) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("icedem_closing_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string hsva = shrunkHsva();
  ASSERT_TRUE(test::runQuiet(hsva + " --set run.closing_kernel=reduce", out / "reduce"));
  ASSERT_TRUE(test::runQuiet(hsva + " --set run.closing_kernel=reduce_teams", out / "reduce_teams"));
  ASSERT_TRUE(test::runQuiet(hsva + " --set run.closing_kernel=wall_list", out / "wall_list"));
  // The wall list's entries as extra items of the fused bond and contact kernel.
  ASSERT_TRUE(test::runQuiet(hsva + " --set run.closing_kernel=wall_list --set run.kernel_items=fused",
                             out / "wall_list_fused"));
  for (const char *form : {"reduce_teams", "wall_list", "wall_list_fused"})
    expectSameEnd(out / "reduce", out / form, form);
  // The comparison covers the cone's contacts and broken bonds.
  EXPECT_GT(test::jsonNumber(test::readFile(out / "reduce" / "summary.json"), "Fx_step_max_N"), 1.0);
  EXPECT_LT(test::jsonNumber(test::readFile(out / "reduce" / "summary.json"), "bonds_intact"),
            test::jsonNumber(test::readFile(out / "reduce" / "summary.json"), "bonds_initial"));
  fs::remove_all(out);
}

// Four walls (the shrunk HSVA sheet four times as one batch, a cone each): the closing sums as a
// fixed-size value of 13 integers reduced over teams give the runtime-sized array's bits, every
// case's loads too; so do the 13 integers left by team and added up on the host (the steps that
// launch the next forces ahead, TeamSumsKernel).
TEST(Determinism, TeamClosingSumsOfFourWallsChangeNothing) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("icedem_closing4_" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string source = test::sourceDir() + "/cases/hsva/cone_v380.toml";
  std::string cases;
  for (int k = 1; k <= 4; ++k) {
    const fs::path copy = out / ("sheet" + std::to_string(k) + ".toml");
    fs::copy_file(source, copy);
    cases += copy.string() + " ";
  }
  const std::string args = cases + "--set plate.length=0.6 --set plate.width=0.8 --set "
                                   "structure.position=[0.906,0.4,0.0] --set run.end_time=0.03 --set "
                                   "run.snapshot_interval=0 --set run.folded_close=on";
  ASSERT_TRUE(test::runQuiet(args + " --set run.closing_kernel=reduce", out / "reduce"));
  ASSERT_TRUE(test::runQuiet(args + " --set run.closing_kernel=reduce_teams", out / "reduce_teams"));
  ASSERT_TRUE(
      test::runQuiet(args + " --set run.closing_kernel=wall_list --set run.kernel_items=fused", out / "wall_list"));
  ASSERT_TRUE(test::runQuiet(args + " --set run.closing_kernel=wall_list --set run.kernel_items=fused --set "
                                    "run.forces_ahead=on",
                             out / "team_sums"));
  const auto a = readCheckpoint((out / "reduce" / "checkpoint.h5").string());
  for (const char *form : {"reduce_teams", "wall_list", "team_sums"}) {
    const auto b = readCheckpoint((out / form / "checkpoint.h5").string());
    for (const char *name :
         {"engine/x", "engine/v", "engine/w", "engine/f", "engine/wall_history", "engine/wall_force"})
      EXPECT_TRUE(bitEqual(a.d(name), b.d(name))) << form << ": " << name;
  }
  EXPECT_EQ(a.d("engine/wall_force").size(), 12u) << "four walls";
  for (int k = 1; k <= 4; ++k) {
    const std::string sheet = "sheet" + std::to_string(k);
    const std::string loads = test::readFile(out / "reduce" / sheet / "loads.csv");
    EXPECT_FALSE(loads.empty()) << sheet;
    EXPECT_EQ(loads, test::readFile(out / "reduce_teams" / sheet / "loads.csv")) << sheet;
    EXPECT_EQ(loads, test::readFile(out / "wall_list" / sheet / "loads.csv")) << sheet;
    EXPECT_EQ(loads, test::readFile(out / "team_sums" / sheet / "loads.csv")) << sheet;
    EXPECT_GT(test::jsonNumber(test::readFile(out / "reduce" / sheet / "summary.json"), "Fx_step_max_N"), 1.0)
        << sheet << ": the cone is in the ice";
  }
  fs::remove_all(out);
}

// The wall list under a moving wall: the loading roller of the three-point bending test travels
// 6 mm in 0.06 s, three half skins of its 20 mm spheres (the skin is 4 mm: the list is built
// again each time the roller has moved 2 mm) and presses into the beam (61 N at the end); the run
// with the walls' forces evaluated on the listed particles alone ends as the one reduction does,
// bit for bit, its loads too.
TEST(Determinism, WallListFollowsMovingWalls) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("icedem_wall_list_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string beam = test::sourceDir() + "/cases/bending/beam.toml --set run.end_time=0.06 --set "
                                               "run.snapshot_interval=0 --set run.folded_close=on";
  ASSERT_TRUE(test::runQuiet(beam + " --set run.closing_kernel=reduce", out / "reduce"));
  ASSERT_TRUE(test::runQuiet(beam + " --set run.closing_kernel=wall_list", out / "wall_list"));
  ASSERT_TRUE(test::runQuiet(beam + " --set run.closing_kernel=wall_list --set run.kernel_items=fused",
                             out / "wall_list_fused"));
  const auto a = readCheckpoint((out / "reduce" / "checkpoint.h5").string());
  for (const char *form : {"wall_list", "wall_list_fused"}) {
    const auto b = readCheckpoint((out / form / "checkpoint.h5").string());
    for (const char *name :
         {"engine/x", "engine/v", "engine/w", "engine/f", "engine/wall_history", "engine/wall_force"})
      EXPECT_TRUE(bitEqual(a.d(name), b.d(name))) << form << ": " << name;
    EXPECT_EQ(test::readFile(out / "reduce" / "loads.csv"), test::readFile(out / form / "loads.csv")) << form;
  }
  fs::remove_all(out);
}
