// `icedem sweep`: the variants of one case run side by side (one batch for each set of variants
// that share their laws), the table of their loads beside the ISO 19906 actions, and the chart.
#include "../geometry/Builders.hpp"
#include "../io/TextFile.hpp"
#include "../physics/CaseLaws.hpp"
#include "../run/RunCases.hpp"
#include "../run/RunInputs.hpp"
#include "../run/Sweep.hpp"
#include "Commands.hpp"
#include "KokkosSession.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>

namespace icedem {

namespace {

/// The variant's folder relative to the sweep folder: NAME, or batchK/NAME where the sweep needs
/// several batches; an empty string where none exists yet.
std::string findVariantFolder(const fs::path &root, const std::string &name) {
  if (fs::exists(root / name / "summary.json") || fs::exists(root / name / "case.resolved.toml"))
    return name;
  if (fs::is_directory(root))
    for (const auto &e : fs::directory_iterator(root))
      if (e.is_directory() && e.path().filename().string().rfind("batch", 0) == 0 && fs::exists(e.path() / name))
        return (e.path().filename() / name).string();
  return "";
}

std::string statusOf(const fs::path &folder) {
  const auto s = readSummaryScalars(folder / "summary.json");
  const auto it = s.find("status");
  return it == s.end() ? "" : it->second;
}

/// The chart script: beside the binary's source tree (build/icedem: ../tools) or in a bundle
/// (the script next to the binary).
fs::path chartScript() {
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (ec)
    return {};
  for (const fs::path &p : {exe.parent_path() / ".." / "tools" / "plot_sweep.py", exe.parent_path() / "plot_sweep.py"})
    if (fs::exists(p))
      return fs::weakly_canonical(p);
  return {};
}

std::string shellQuote(const std::string &s) {
  std::string out = "'";
  for (const char ch : s)
    out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

void printTable(const fs::path &root) {
  std::ifstream in(root / "sweep.csv");
  std::string line;
  std::cout << "sweep table: " << (root / "sweep.csv").string() << "\n";
  while (std::getline(in, line))
    std::cout << "  " << line << "\n";
}

int sweep(const SweepOptions &options, const char *argv0) {
  const auto processStart = Clock::now();
  const Comm &comm = Comm::world();
  if (comm.distributed())
    throw ConfigError("icedem sweep runs in one process (its variants as batches on one device); under mpirun, "
                      "run each variant with icedem run");
  if (!fs::exists(options.casePath))
    throw ConfigError(options.casePath + ": case file not found");
  std::vector<SweepAxis> axes;
  for (const auto &v : options.varies)
    axes.push_back(parseSweepAxis(v));
  const std::vector<SweepVariant> variants = expandSweep(axes);
  for (const auto &set : options.sets)
    for (const auto &a : axes)
      if (set.substr(0, set.find('=')) == a.key)
        throw ConfigError("--set " + set + ": the key is varied by --vary too");
  const fs::path root = options.outDir.empty()
                            ? fs::path("runs") / ("sweep_" + fs::path(options.casePath).stem().string())
                            : fs::path(options.outDir);
  // Every variant's case is read and checked before anything runs.
  CaseList all;
  for (const auto &v : variants) {
    auto c = std::make_unique<CaseRun>();
    std::vector<std::string> sets = options.sets;
    sets.insert(sets.end(), v.sets.begin(), v.sets.end());
    try {
      c->config = loadCase(options.casePath, sets);
    } catch (const ConfigError &e) {
      throw ConfigError("variant " + v.name + ": " + e.what());
    }
    c->casePath = options.casePath;
    c->relDir = v.name;
    all.push_back(std::move(c));
  }
  std::vector<std::string> folders(variants.size());
  if (options.tableOnly) {
    for (size_t k = 0; k < variants.size(); ++k)
      folders[k] = findVariantFolder(root, variants[k].name);
    writeSweepTable(root, axes, variants, folders);
    printTable(root);
    return kExitOk;
  }

  KokkosSession kokkos(options.threads, argv0);
  // The variants that share every law run as one batch (the first variant's batch first).
  std::vector<std::vector<size_t>> groups;
  std::vector<std::string> keys;
  for (size_t k = 0; k < all.size(); ++k) {
    CaseRun &c = *all[k];
    c.scene = buildScene(c.config);
    c.params = buildParams(c.config, c.scene, &c.bound);
    const std::string key = physicsKey(c.params);
    size_t g = 0;
    while (g < keys.size() && keys[g] != key)
      ++g;
    if (g == keys.size()) {
      keys.push_back(key);
      groups.emplace_back();
    }
    groups[g].push_back(k);
  }
  for (size_t g = 0; g < groups.size(); ++g)
    for (const size_t k : groups[g])
      folders[k] = groups.size() == 1 ? variants[k].name : "batch" + std::to_string(g + 1) + "/" + variants[k].name;
  fs::create_directories(root);
  // The folder's own sweep: the same command again goes on with it; another sweep (other
  // settings, other values) would take its finished variants for its own, so it is refused.
  std::string signature = "case " + options.casePath + "\n";
  for (const auto &set : options.sets)
    signature += "set " + set + "\n";
  for (const auto &v : options.varies)
    signature += "vary " + v + "\n";
  const fs::path signatureFile = root / "sweep_command.txt";
  if (fs::exists(signatureFile)) {
    std::ifstream in(signatureFile);
    const std::string before((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (before != signature)
      throw ConfigError(root.string() + " holds another sweep (" + signatureFile.string() +
                        "); give another -o folder, or remove that one");
  } else {
    writeTextAtomically(signatureFile.string(), signature);
  }
  writeSweepTable(root, axes, variants, folders);
  if (!options.quiet)
    std::cerr << "icedem: sweep of " << variants.size() << " variants of " << options.casePath << " as "
              << groups.size() << (groups.size() == 1 ? " batch" : " batches (the variants whose laws differ)")
              << " in " << root.string() << "\n";

  RunOptions run;
  run.wallLimit = options.wallLimit;
  run.threads = options.threads;
  run.quiet = options.quiet;
  const InjectedFault fault = InjectedFault::fromEnvironment();
  int status = kExitOk;
  for (size_t g = 0; g < groups.size(); ++g) {
    const fs::path groupRoot = groups.size() == 1 ? root : root / ("batch" + std::to_string(g + 1));
    // A sweep given again goes on where it stopped: finished batches are kept, an interrupted
    // one continues from its checkpoint.
    bool finished = true, interrupted = false;
    for (const size_t k : groups[g]) {
      const std::string s = statusOf(root / folders[k]);
      finished = finished && s == "\"completed\"";
      interrupted = interrupted || s == "\"interrupted\"";
    }
    if (finished) {
      if (!options.quiet)
        std::cerr << "icedem: " << groupRoot.string() << " finished already: kept\n";
      continue;
    }
    int rc = kExitOk;
    if (interrupted && fs::exists(groupRoot / "checkpoint.h5")) {
      if (!options.quiet)
        std::cerr << "icedem: continuing " << groupRoot.string() << " from its checkpoint\n";
      RunOptions again = run;
      again.restartDir = groupRoot.string();
      CaseList cases;
      CheckpointData checkpoint;
      fs::path restartRoot;
      if ((rc = runStage(comm, [&] { readRunInputs(again, comm, fault, cases, checkpoint, restartRoot); })) == 0)
        rc = runCases(cases, &checkpoint, restartRoot, again, comm, fault, processStart);
    } else {
      CaseList cases;
      for (const size_t k : groups[g])
        cases.push_back(std::move(all[k]));
      rc = runCases(cases, nullptr, groupRoot, run, comm, fault, processStart);
    }
    writeSweepTable(root, axes, variants, folders);
    if (rc == kExitInterrupted) {
      std::cerr << "icedem: the sweep stopped in " << groupRoot.string()
                << "; give the same icedem sweep command again to go on\n";
      return rc;
    }
    if (rc != kExitOk)
      status = status == kExitOk ? rc : status;
  }
  printTable(root);
  const fs::path script = chartScript();
  if (!options.noChart && !script.empty()) {
    // ICEDEM_PYTHON, else the system's python3 (where Debian's matplotlib is), else the first on PATH.
    const char *env = std::getenv("ICEDEM_PYTHON");
    const std::string python = env && *env ? env : fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string cmd = shellQuote(python) + " " + shellQuote(script.string()) + " " +
                            shellQuote((root / "sweep.csv").string()) + " -o " +
                            shellQuote((root / "sweep.png").string());
    if (std::system(cmd.c_str()) == 0)
      std::cout << "sweep chart: " << (root / "sweep.png").string() << "\n";
    else
      std::cerr << "icedem: the chart was not drawn (python3 with matplotlib is needed): " << cmd << "\n";
  } else if (!options.noChart) {
    std::cerr << "icedem: tools/plot_sweep.py not found beside the binary: no chart drawn\n";
  }
  return status;
}

} // namespace

int sweepMain(const SweepOptions &options, const char *argv0) {
  // Bad input (a --vary, a variant's case) is status 2 with its message, as for icedem run.
  int status = kExitOk;
  const int rc = runStage(Comm::world(), [&] { status = sweep(options, argv0); });
  return rc != kExitOk ? rc : status;
}

} // namespace icedem
