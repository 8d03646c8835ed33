// `icedem run` and `icedem info`.
#include "../analysis/LoadAnalysis.hpp"
#include "../analysis/ThreePointBending.hpp"
#include "../config/CaseConfig.hpp"
#include "../geometry/Builders.hpp"
#include "../io/Json.hpp"
#include "../io/LoadsFile.hpp"
#include "../io/SnapshotsFile.hpp"
#include "../structure/StructureModel.hpp"
#include "../physics/IceMaterial.hpp"
#include "../sim/Simulation.hpp"
#include "Commands.hpp"

#include <Kokkos_Core.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace icedem {
namespace fs = std::filesystem;

namespace {

/// Kokkos for the duration of a command, with the requested host thread count.
struct KokkosSession {
  std::vector<std::string> args;
  std::vector<char *> argv;
  KokkosSession(int threads, const char *argv0) {
    args.push_back(argv0);
    if (threads > 0)
      args.push_back("--kokkos-threads=" + std::to_string(threads));
    for (auto &a : args)
      argv.push_back(a.data());
    int argc = int(argv.size());
    Kokkos::initialize(argc, argv.data());
  }
  ~KokkosSession() { Kokkos::finalize(); }
};

std::string backendName() { return ExecSpace::name(); }

int backendThreads() { return ExecSpace::concurrency(); }

std::string formatDuration(double s) {
  char buf[64];
  if (!std::isfinite(s))
    return "?";
  if (s < 120)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200)
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

/// Progress line on stderr: carriage return on a terminal, a new line every interval otherwise.
class Progress {
public:
  Progress(double interval, bool quiet) : interval_(interval), quiet_(quiet), tty_(isatty(2)) {}
  bool due(double wall) const { return !quiet_ && wall - last_ >= interval_; }
  void print(double wall, double t, double tEnd, long long step, long long steps, double pps, long long bonds,
             long long bonds0) {
    last_ = wall;
    const double left = step > 0 ? wall * double(steps - step) / double(step) : NAN;
    std::fprintf(stderr, "%st = %.4g / %.4g s  step %lld / %lld  %.3g particle-steps/s  bonds %lld / %lld  left %s%s",
                 tty_ ? "\r" : "", t, tEnd, step, steps, pps, bonds, bonds0, formatDuration(left).c_str(),
                 tty_ ? "   " : "\n");
    std::fflush(stderr);
    printed_ = true;
  }
  void finish() {
    if (printed_ && tty_)
      std::fprintf(stderr, "\n");
  }

private:
  double interval_, last_ = 0.0;
  bool quiet_, tty_, printed_ = false;
};

/// The load statistics of one direction (suffix "" for x, "_z" for z) into a summary.
void addLoadStatistics(JsonObject &summary, const LoadStatistics &s, const std::string &suffix) {
  summary.add("F0_N" + suffix, s.F0)
      .add("Fb_N" + suffix, s.Fb)
      .add("Fc_N" + suffix, s.Fc)
      .add("mean_N" + suffix, s.mean)
      .add("std_N" + suffix, s.std)
      .add("frequency_Hz" + suffix, s.frequencySpectrum)
      .add("frequency_peaks_Hz" + suffix, s.frequencyPeaks)
      .add("breaking_peaks" + suffix, s.breakingPeaks)
      .add("load_sign" + suffix, s.sign);
}

} // namespace

int runMain(const RunOptions &options, const char *argv0) {
  // Everything about the input is checked before anything is written.
  CaseConfig config;
  try {
    if (!fs::exists(options.casePath))
      throw ConfigError(options.casePath + ": case file not found");
    config = loadCase(options.casePath, options.sets);
  } catch (const ConfigError &e) {
    std::cerr << "icedem: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  KokkosSession kokkos(options.threads, argv0);
  int status = kExitOk;
  {
    Scene scene;
    SimParams params;
    TimeStepBound bound;
    try {
      scene = buildScene(config);
      params = buildParams(config, scene, &bound);
    } catch (const ConfigError &e) {
      std::cerr << "icedem: error: " << e.what() << "\n";
      return kExitBadInput;
    }
    const fs::path out =
        options.outDir.empty() ? fs::path("runs") / fs::path(config.path).stem() : fs::path(options.outDir);
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) {
      std::cerr << "icedem: error: cannot create output folder " << out << ": " << ec.message() << "\n";
      return kExitError;
    }
    const long long totalSteps = (long long)std::ceil(config.run.endTime / params.dt - 1e-9);
    const long long recordEvery = std::max(1LL, (long long)std::llround(config.run.recordInterval / params.dt));

    {
      std::ofstream resolved(out / "case.resolved.toml");
      resolved << resolvedCaseToml(config, {{"dt", params.dt},
                                            {"dt_stable_bound", bound.bound},
                                            {"dt_bound_stiffness_N_per_m", bound.stiffness},
                                            {"dt_bound_mass_kg", bound.mass},
                                            {"skin_m", params.skin},
                                            {"steps", double(totalSteps)},
                                            {"record_every_steps", double(recordEvery)},
                                            {"particles", double(scene.particles.size())},
                                            {"bonds", double(scene.bonds.size())},
                                            {"bond_sigma_b_Pa", params.bond.sigmaB},
                                            {"bond_tau_b_Pa", params.bond.tauB},
                                            {"bond_damping_ratio", params.bond.zeta},
                                            {"contact_zeta_pp", params.particleContact.zeta},
                                            {"contact_zeta_wp", params.wallContact.zeta}});
    }

    Simulation sim(params, scene);
    sim.timers().enabled = config.run.kernelTimers;

    // Structure on its spring-damper, towed or on fixed ground.
    int structureWall = -1, loader = -1;
    for (size_t k = 0; k < scene.wallNames.size(); ++k) {
      if (scene.wallNames[k] == "structure")
        structureWall = int(k);
      if (scene.wallNames[k] == "loader")
        loader = int(k);
    }
    const StructureConfig &sc = config.structure;
    const Vec3 towing = sc.motion == "towed" ? Vec3{sc.velocity[0], sc.velocity[1], sc.velocity[2]} : Vec3{};
    StructureModel structure = StructureModel::singleMass(sc.mass, sc.dampingRatio, sc.stiffness, params.dt);
    auto moveStructure = [&] {
      const Eigen::Vector3d u = structure.displacement(), du = structure.velocity();
      sim.setWallMotion(structureWall, sim.time() * towing + Vec3{u[0], u[1], u[2]},
                        towing + Vec3{du[0], du[1], du[2]});
    };
    if (structureWall >= 0)
      moveStructure();

    // Columns of every record, shared by loads.csv and loads.h5.
    std::vector<LoadColumn> columns = {
        {"time_s", "s"}, {"step", "1"}, {"kinetic_energy_J", "J"}, {"max_speed_m_per_s", "m/s"}, {"bonds_intact", "1"}};
    for (const auto &name : scene.wallNames)
      for (const char *c : {"_Fx_N", "_Fy_N", "_Fz_N"})
        columns.push_back({name + c, "N"});
    if (structureWall >= 0)
      for (const char *q : {"ux", "uy", "vx", "vy", "ax", "ay"})
        columns.push_back({std::string("structure_") + q +
                               (q[0] == 'u'   ? "_m"
                                : q[0] == 'v' ? "_m_per_s"
                                              : "_m_per_s2"),
                           q[0] == 'u'   ? "m"
                           : q[0] == 'v' ? "m/s"
                                         : "m/s^2"});
    // Every [[sphere]] is probed: they are the last particles of the scene.
    const int nSpheres = int(config.spheres.size());
    const int firstSphere = int(scene.particles.size()) - nSpheres;
    for (int k = 0; k < nSpheres; ++k)
      for (const char *q : {"x_m", "y_m", "z_m", "vx_m_per_s", "vy_m_per_s", "vz_m_per_s", "Fx_N", "Fy_N", "Fz_N"})
        columns.push_back({"sphere" + std::to_string(k) + "_" + q, q[0] == 'F' ? "N" : q[0] == 'v' ? "m/s" : "m"});
    const bool bending = config.bending.present;
    if (bending)
      columns.push_back({"loader_displacement_m", "m"});

    std::ofstream loads(out / "loads.csv");
    for (size_t c = 0; c < columns.size(); ++c)
      loads << (c ? "," : "") << columns[c].name;
    loads << "\n";
    loads.precision(10);
    LoadsFile loadsH5((out / "loads.h5").string(), columns);

    ThreePointBending bendingTest(config.bending.span, scene.beamExtents.y, scene.beamExtents.z,
                                  config.bending.stopDrop);
    std::vector<double> peakWallForce(scene.walls.size(), 0.0), peakSphereForce(nSpheres, 0.0);
    std::vector<double> seriesT, seriesFx, seriesFz; // structure load history for the analysis
    auto record = [&](const Diagnostics &d) {
      std::vector<double> row = {sim.time(), double(sim.steps()), d.kineticTranslation + d.kineticRotation, d.maxSpeed,
                                 double(sim.intactBonds())};
      const auto &wf = sim.wallForces();
      for (size_t k = 0; k < scene.walls.size(); ++k) {
        row.insert(row.end(), {wf[3 * k], wf[3 * k + 1], wf[3 * k + 2]});
        peakWallForce[k] = std::max(peakWallForce[k], std::sqrt(wf[3 * k] * wf[3 * k] + wf[3 * k + 1] * wf[3 * k + 1] +
                                                                wf[3 * k + 2] * wf[3 * k + 2]));
      }
      if (structureWall >= 0) {
        const Eigen::Vector3d u = structure.displacement(), v = structure.velocity(), a = structure.acceleration();
        row.insert(row.end(), {u[0], u[1], v[0], v[1], a[0], a[1]});
        seriesT.push_back(sim.time());
        seriesFx.push_back(wf[3 * structureWall]);
        seriesFz.push_back(wf[3 * structureWall + 2]);
      }
      for (int k = 0; k < nSpheres; ++k) {
        const Simulation::ProbeState ps = sim.probe(firstSphere + k);
        row.insert(row.end(), {ps.x.x, ps.x.y, ps.x.z, ps.v.x, ps.v.y, ps.v.z, ps.f.x, ps.f.y, ps.f.z});
        peakSphereForce[k] = std::max(peakSphereForce[k], norm(ps.f));
      }
      if (bending) {
        const double displacement = config.bending.speed * sim.time();
        row.push_back(displacement);
        bendingTest.add(displacement, wf[3 * loader + 2], sim.bondCountInitial() - sim.intactBonds());
      }
      for (size_t c = 0; c < row.size(); ++c)
        loads << (c ? "," : "") << row[c];
      loads << "\n";
      loadsH5.append(row);
    };

    // Snapshots for ParaView: positions, velocities, radii, intact bonds, fragments.
    std::unique_ptr<SnapshotsFile> snapshots;
    const long long snapshotEvery =
        config.run.snapshotInterval > 0
            ? std::max(1LL, (long long)std::llround(config.run.snapshotInterval / params.dt))
            : 0;
    auto snapshot = [&] {
      if (!snapshots)
        snapshots = std::make_unique<SnapshotsFile>((out / "snapshots.h5").string(), (out / "snapshots.xdmf").string());
      const HostParticles h = sim.hostParticles(true);
      SnapshotData d;
      d.time = sim.time();
      for (size_t i = 0; i < h.x.size(); ++i) {
        d.position.insert(d.position.end(), {h.x[i].x, h.x[i].y, h.x[i].z});
        d.velocity.insert(d.velocity.end(), {h.v[i].x, h.v[i].y, h.v[i].z});
        d.radius.push_back(h.radius[i]);
        d.intactBonds.push_back(h.intactBonds[i]);
        d.fragment.push_back(h.fragment[i]);
      }
      snapshots->write(d);
    };
    if (snapshotEvery > 0)
      snapshot();

    std::string failure;
    Progress progress(config.run.progressInterval, options.quiet);
    const auto start = std::chrono::steady_clock::now();
    auto wallSeconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    record(sim.diagnostics());
    while (sim.steps() < totalSteps) {
      sim.step();
      if (structureWall >= 0) {
        const auto &wf = sim.wallForces();
        structure.step(Eigen::Vector3d(wf[3 * structureWall], wf[3 * structureWall + 1], wf[3 * structureWall + 2]));
        moveStructure();
      }
      if (sim.steps() % recordEvery == 0 || sim.steps() == totalSteps) {
        const Diagnostics d = sim.diagnostics();
        if (d.nonFinite) {
          std::ostringstream s;
          s << "step " << sim.steps() << " (t = " << sim.time() << " s): non-finite position or velocity (NaN/Inf); "
            << "the time step " << params.dt << " s is likely too large for the stiffness, or the input is degenerate";
          failure = s.str();
        } else if (d.maxSpeed > config.run.maxSpeed) {
          std::ostringstream s;
          s << "step " << sim.steps() << " (t = " << sim.time() << " s): particle " << d.fastestId << " moves at "
            << d.maxSpeed << " m/s, above run.max_speed = " << config.run.maxSpeed
            << " m/s: runaway kinetic energy (unstable integration or overlapping input)";
          failure = s.str();
        }
        record(d);
        if (!failure.empty())
          break;
        if (bending && bendingTest.failed())
          break; // the beam has failed: the curve is complete
      }
      if (snapshotEvery > 0 && sim.steps() % snapshotEvery == 0)
        snapshot();
      const double wall = wallSeconds();
      if (progress.due(wall))
        progress.print(wall, sim.time(), config.run.endTime, sim.steps(), totalSteps,
                       double(sim.particleCount()) * double(sim.steps()) / std::max(wall, 1e-9), sim.intactBonds(),
                       sim.bondCountInitial());
    }
    Kokkos::fence();
    const double wall = wallSeconds();
    progress.finish();
    loads.close();
    loadsH5.flush();

    JsonObject kernels;
    for (const auto &[label, seconds] : sim.timers().seconds())
      kernels.add(label, seconds);
    JsonObject walls;
    for (size_t k = 0; k < scene.walls.size(); ++k)
      walls.add(scene.wallNames[k] + "_peak_force_N", peakWallForce[k]);
    JsonObject spheres;
    for (int k = 0; k < nSpheres; ++k)
      spheres.add("sphere" + std::to_string(k) + "_peak_contact_force_N", peakSphereForce[k]);
    JsonObject summary;
    summary.add("status", failure.empty() ? "completed" : "unstable")
        .add("message", failure)
        .add("case", config.path)
        .add("title", config.title)
        .add("backend", backendName())
        .add("threads", backendThreads())
        .add("particles", sim.particleCount())
        .add("bonds_initial", sim.bondCountInitial())
        .add("bonds_intact", sim.intactBonds())
        .add("steps", sim.steps())
        .add("dt_s", params.dt)
        .add("simulated_time_s", sim.time())
        .add("wall_time_s", wall)
        .add("particle_steps_per_s", double(sim.particleCount()) * double(sim.steps()) / std::max(wall, 1e-12))
        .add("contact_rebuilds", sim.contactRebuilds())
        .add("sorts", sim.sorts())
        .add("walls", walls)
        .add("spheres", spheres)
        .add("kernel_seconds", kernels);
    if (structureWall >= 0) {
      addLoadStatistics(summary, analyzeLoad(seriesT, seriesFx), "");
      addLoadStatistics(summary, analyzeLoad(seriesT, seriesFz), "_z");
    }
    if (bending) {
      const BendingResult br = bendingTest.result();
      summary.add("beam_failed", br.failed)
          .add("peak_force_N", br.peakForce)
          .add("displacement_at_peak_m", br.displacementAtPeak)
          .add("flexural_strength_Pa", br.strength)
          .add("elastic_slope_N_per_m", br.slope)
          .add("section_width_m", scene.beamExtents.y)
          .add("section_height_m", scene.beamExtents.z)
          .add("span_m", config.bending.span)
          .add("bond_sigma_b_Pa", params.bond.sigmaB)
          .add("diameter_m", config.ice.diameter)
          .add("packing", config.beam.packing);
      if (config.bond.salinity >= 0)
        summary.add("salinity_ppt", config.bond.salinity)
            .add("temperature_C", config.bond.temperature)
            .add("brine_volume", brineVolumeFraction(config.bond.salinity, config.bond.temperature));
    }
    std::ofstream(out / "summary.json") << summary.str() << "\n";
    if (!failure.empty()) {
      std::cerr << "icedem: run stopped: " << failure << "\n"
                << "icedem: what was written so far is in " << out << "\n";
      status = kExitUnstable;
    } else if (!options.quiet) {
      std::fprintf(stderr, "icedem: %lld steps of %d particles in %.2f s (%.3g particle-steps/s, %s, %d threads); %s\n",
                   sim.steps(), sim.particleCount(), wall,
                   double(sim.particleCount()) * double(sim.steps()) / std::max(wall, 1e-12), backendName().c_str(),
                   backendThreads(), (out / "summary.json").c_str());
    }
  }
  return status;
}

int analyzeMain(const std::string &path) {
  try {
    const auto t = readLoadColumn(path, "time_s");
    JsonObject out;
    out.add("file", path);
    for (const auto &[column, suffix] :
         {std::pair<std::string, std::string>{"structure_Fx_N", ""}, {"structure_Fz_N", "_z"}})
      addLoadStatistics(out, analyzeLoad(t, readLoadColumn(path, column)), suffix);
    std::cout << out.str() << "\n";
  } catch (const std::exception &e) {
    std::cerr << "icedem: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

int infoMain(int threads, const char *argv0) {
  KokkosSession kokkos(threads, argv0);
  std::cout << "icedem "
            << "0.1.0"
            << "\n"
            << "Kokkos version: " << KOKKOS_VERSION / 10000 << "." << (KOKKOS_VERSION / 100) % 100 << "."
            << KOKKOS_VERSION % 100 << "\n"
            << "default execution space: " << backendName() << "\n"
            << "concurrency: " << backendThreads() << "\n";
  std::ostringstream cfg;
  Kokkos::print_configuration(cfg, true);
  std::cout << cfg.str();
  return kExitOk;
}

} // namespace icedem
