// icedem command-line front end. Host-only (no Kokkos header): parses the command line with
// CLI11 and hands plain options to the sub-commands.
#include "Commands.hpp"
#include "../config/CaseConfig.hpp"
#include "../io/LoadsFile.hpp"
#include "../parallel/Comm.hpp"

#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>

int main(int argc, char **argv) {
  // A file that reaches the process's size limit fails its write (and the run reports it)
  // instead of the signal ending the process.
  std::signal(SIGXFSZ, SIG_IGN);
  icedem::quietHdf5Errors();
  icedem::MpiSession mpi(argc, argv); // built with MPI: one slab of the sheet per rank
  CLI::App app{"icedem: bonded-particle DEM for dynamic sea-ice loads on offshore structures"};
  app.require_subcommand(1);
  icedem::RunOptions run;
  auto *runCmd = app.add_subcommand("run", "run a case");
  auto *casesOpt = runCmd->add_option("cases", run.casePaths,
                                      "case file (TOML); several: one batch, run side by side on one device");
  auto *restartOpt = runCmd->add_option("--restart", run.restartDir,
                                        "continue the run in this folder from its checkpoint.h5 (--set run.* may "
                                        "change, e.g. run.end_time)");
  casesOpt->excludes(restartOpt);
  runCmd->add_option(
      "--wall-limit", run.wallLimit,
      "seconds of wall time, counted from the start of the command (set-up included), after which the run "
      "writes its checkpoint and stops (exit 4)");
  runCmd->add_option("-o,--output", run.outDir, "output folder (default: runs/<case name>)");
  runCmd->add_option("--set", run.sets, "override a case value: key=value (repeatable)")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  runCmd->add_option("--threads", run.threads, "host threads (OpenMP backend)");
  runCmd->add_flag("-q,--quiet", run.quiet, "no progress line");

  icedem::BenchOptions bench;
  auto *benchCmd = app.add_subcommand("bench", "throughput on a bonded sheet that the HSVA cone is breaking");
  benchCmd->add_option("case", bench.casePath, "case giving the sheet's material and the cone")->capture_default_str();
  benchCmd->add_option("--particles", bench.sizes, "total particles per measurement, comma separated")
      ->capture_default_str();
  benchCmd->add_option("--steps", bench.steps, "timed steps per size")->capture_default_str();
  benchCmd->add_option("--warmup", bench.warmup, "steps before timing")->capture_default_str();
  benchCmd->add_option("--batch", bench.batch, "sheets side by side in one engine")->capture_default_str();
  benchCmd->add_option("--threads", bench.threads, "host threads (OpenMP backend)");
  benchCmd->add_option("-o,--output", bench.outDir, "folder of bench.csv (rows are appended)")->capture_default_str();
  benchCmd
      ->add_option("--items", bench.items,
                   "work items of the bond and contact kernels: auto, particle, slot or fused (results identical)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "particle", "slot", "fused"}));
  benchCmd
      ->add_option("--closing", bench.closing,
                   "passes of the closing kernel: auto, reduce (one reduction), reduce_teams (the one reduction over "
                   "teams, its sums a fixed-size value for 1 or 4 walls) or wall_list (the wall forces on the "
                   "particles near a wall, then water and kick); "
                   "results identical")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "reduce", "reduce_teams", "wall_list"}));
  benchCmd
      ->add_option("--drift", bench.drift,
                   "the drift: fused into the previous step's closing kernel, or separate (its own kernel; results "
                   "identical)")
      ->capture_default_str()
      ->check(CLI::IsMember({"fused", "separate"}));
  benchCmd
      ->add_option("--ahead", bench.ahead,
                   "the next step's bond and contact kernel launched before the host has read a step's loads: auto "
                   "(the engine's choice: on with a GPU, off on a host backend), on or off (results identical)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "on", "off"}));
  benchCmd
      ->add_option("--fold", bench.fold,
                   "the kernel launched ahead also closing (water, kick, drift) the particles away from the walls: "
                   "auto (the engine's choice: from 25 000 particles on a GPU, every size on a host backend), on "
                   "(every size) or off (results identical)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "on", "off"}));
  benchCmd->add_option("--label", bench.label, "text for the CSV's label column (machine, card, date)");
  benchCmd->add_option("--set", bench.sets, "override a case value: key=value (repeatable)")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

  std::string loadsPath;
  auto *analyzeCmd =
      app.add_subcommand("analyze", "load statistics (F0, Fb, Fc, mean, std, frequency) of loads.h5 or loads.csv");
  analyzeCmd->add_option("loads", loadsPath, "loads.h5 (or loads.csv) of a run")->required()->check(CLI::ExistingFile);

  int infoThreads = 0;
  auto *infoCmd = app.add_subcommand("info", "Kokkos version, backend, threads and device");
  infoCmd->add_option("--threads", infoThreads, "host threads (OpenMP backend)");

  icedem::IsoOptions iso;
  auto *isoCmd = app.add_subcommand(
      "iso", "ISO 19906 level-ice actions on the case's cone (Croasdale's and Ralston's methods), with each term");
  isoCmd->add_option("case", iso.casePath, "case file (TOML) with an upward_cone or downward_cone")->required();
  isoCmd->add_option("--set", iso.sets, "override a case value: key=value (repeatable)")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  isoCmd->add_flag("--json", iso.json, "JSON on stdout instead of the table");
  isoCmd->add_option("--flexural-strength", iso.overrides.flexuralStrength,
                     "sigma_f [Pa] (default: the sheet's, from the bond strength and the lattice)");
  isoCmd->add_option("--rubble-height", iso.overrides.rubbleHeight,
                     "Croasdale's rubble (ride-up) height h_r [m] (default: the cone face's height)");
  isoCmd->add_option("--ride-up-thickness", iso.overrides.rideUpThickness,
                     "Ralston's ride-up thickness h_r [m] (default: the ice thickness)");
  isoCmd->add_option("--porosity", iso.overrides.porosity, "rubble porosity e (default 0.3)");
  isoCmd->add_option("--rubble-angle", iso.overrides.rubbleAngleDeg, "rubble slope theta [deg] (default 40)");
  isoCmd->add_option("--rubble-friction-angle", iso.overrides.rubbleFrictionDeg,
                     "rubble friction angle phi [deg] (default 45)");
  isoCmd->add_option("--cohesion", iso.overrides.cohesion, "rubble cohesion c [Pa] (default 0)");

  icedem::SweepOptions sweep;
  auto *sweepCmd = app.add_subcommand(
      "sweep", "run every combination of varied case values side by side; a table and chart of their loads");
  sweepCmd->add_option("case", sweep.casePath, "case file (TOML) whose variants are run")->required();
  sweepCmd
      ->add_option("--vary", sweep.varies,
                   "key=value1,value2,... (repeatable; every combination is a variant; an array value "
                   "in brackets stays whole)")
      ->required()
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sweepCmd->add_option("--set", sweep.sets, "override a value of every variant: key=value (repeatable)")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sweepCmd->add_option("-o,--output", sweep.outDir, "sweep folder (default: runs/sweep_<case name>)");
  sweepCmd->add_option("--wall-limit", sweep.wallLimit,
                       "seconds of wall time after which the running batch writes its checkpoint and the sweep "
                       "stops (exit 4); the same command again goes on");
  sweepCmd->add_option("--threads", sweep.threads, "host threads (OpenMP backend)");
  sweepCmd->add_flag("-q,--quiet", sweep.quiet, "no progress line");
  sweepCmd->add_flag("--table-only", sweep.tableOnly, "only write sweep.csv from the variants' summaries");
  sweepCmd->add_flag("--no-chart", sweep.noChart, "no sweep.png");

  auto *referenceCmd = app.add_subcommand(
      "reference",
      "the case-file reference: every table and key, its type, default, allowed values and meaning (Markdown)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : icedem::kExitBadInput;
  }
  // An error that escapes a command (a file that cannot be written, memory, a fault found on one
  // rank mid-run) ends the process with its message and status 1; under mpirun it ends every
  // rank at once (MPI_Abort), since the others may be waiting in a collective for this one.
  const icedem::Comm &comm = icedem::Comm::world();
  auto fatal = [&](const std::string &what) -> int {
    std::cerr << "icedem: error: ";
    if (comm.distributed())
      std::cerr << "(rank " << comm.rank() << ") ";
    std::cerr << what << "\n" << std::flush;
    if (comm.distributed())
      comm.abort(icedem::kExitError);
    // No exit handlers: HDF5's would close, again, a file whose write has just failed (and
    // crash doing so); every file that matters (the checkpoint) is closed and renamed already.
    std::_Exit(icedem::kExitError);
  };
  try {
    if (*runCmd) {
      if (run.casePaths.empty() && run.restartDir.empty()) {
        std::cerr << "icedem run: give a case file (or several), or --restart RUN_DIR\n";
        return icedem::kExitBadInput;
      }
      return icedem::runMain(run, argv[0]);
    }
    if (*benchCmd)
      return icedem::benchMain(bench, argv[0]);
    if (*analyzeCmd)
      return icedem::analyzeMain(loadsPath);
    if (*isoCmd)
      return icedem::isoMain(iso);
    if (*sweepCmd)
      return icedem::sweepMain(sweep, argv[0]);
    if (*infoCmd)
      return icedem::infoMain(infoThreads, argv[0]);
    if (*referenceCmd) {
      std::cout << icedem::caseFileReference();
      return icedem::kExitOk;
    }
  } catch (const std::bad_alloc &) {
    return fatal("out of memory");
  } catch (const std::exception &e) {
    return fatal(e.what());
  }
  return icedem::kExitBadInput;
}
