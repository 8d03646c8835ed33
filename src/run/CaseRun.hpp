#pragma once
/// \brief One case of a run and what every case of a batch must share.
#include "../../kernels/Types.hpp"
#include "../analysis/ThreePointBending.hpp"
#include "../config/CaseConfig.hpp"
#include "../io/LoadsFile.hpp"
#include "../io/SnapshotsFile.hpp"
#include "../parallel/Comm.hpp"
#include "../sim/Scene.hpp"
#include "../structure/StructureModel.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace icedem {

namespace fs = std::filesystem;

/// The format string of a run's checkpoint.h5.
constexpr const char *kCheckpointFormat = "icedem checkpoint 1";

/// \brief One case of a run: its scene (placed in the shared engine), its structure, its
/// records, snapshots and summary. A run holds one case, or several (a batch) side by side.
struct CaseRun {
  CaseConfig config;
  Scene scene;
  SimParams params;
  TimeStepBound bound;
  fs::path out;
  int firstParticle = 0, nParticles = 0, firstWall = 0;
  double shiftY = 0.0; ///< where the batch put the scene along y
  long long totalSteps = 0, recordEvery = 1, snapshotEvery = 0, stepsDone = 0;
  /// Whether the case records its loads and health after step `step` (every recordEvery, and at its end).
  bool recordsAfter(long long step) const { return step % recordEvery == 0 || step == totalSteps; }
  /// Whether the case writes a snapshot after step `step`.
  bool snapshotsAfter(long long step) const { return snapshotEvery > 0 && step % snapshotEvery == 0; }
  std::vector<int> legWalls; ///< global wall index of each leg of the structure (none: no structure)
  int loader = -1;           ///< global wall index of the bending test's loader
  Vec3 towing;
  std::unique_ptr<StructureModel> structure;
  std::vector<LoadColumn> columns;
  std::ofstream loads;
  std::unique_ptr<LoadsFile> loadsH5;
  std::unique_ptr<ThreePointBending> bendingTest;
  std::vector<double> peakWallForce, peakSphereForce, wallForceSum;
  /// The structure's largest |F_x| and |F_z| of any single step (the records are 1 ms means):
  /// the whole structure's, then each leg's of a jacket.
  std::vector<double> stepMaxForce{0.0, 0.0};
  std::vector<std::vector<double>> legStepMaxForce;
  long long wallForceSteps = 0;
  std::vector<double> seriesT, seriesFx, seriesFz, seriesSx; // structure load history for the analysis
  std::vector<std::vector<double>> legSeriesFx, legSeriesFz; // and each leg's, for a jacket
  std::unique_ptr<SnapshotsFile> snapshots;
  std::string failure;
  bool done = false;
  /// One record into loads.csv and loads.h5 (rank 0 holds them; elsewhere a no-op).
  void writeRow(const std::vector<double> &row) {
    for (size_t q = 0; q < row.size(); ++q)
      loads << (q ? "," : "") << row[q];
    loads << "\n";
    if (loads.is_open() && loads.bad())
      throw std::runtime_error("cannot write " + (out / "loads.csv").string() +
                               " (disk full, or the file larger than allowed?)");
    if (loadsH5)
      loadsH5->append(row);
  }
  std::string casePath; ///< the case file as given (a restart reads the resolved copy)
  fs::path relDir;      ///< its folder relative to the run folder (checkpoint.h5 is there)
  /// A restart: every column of the case's loads.h5 as it was before the run folder is touched.
  std::map<std::string, std::vector<double>> recorded;

  bool hasStructure() const { return !legWalls.empty(); }
  /// A jacket: more than one leg, each with its own records beside the whole structure's.
  bool jacket() const { return legWalls.size() > 1; }
  int nSpheres() const { return int(config.spheres.size()); }
  int nWalls() const { return int(scene.walls.size()); }
  int idEnd() const { return firstParticle + nParticles; }
};

/// \brief Every law and setting that a batch of cases must share, as text.
std::string physicsKey(const SimParams &p);

/// Bytes of device memory a bonded particle takes at the most a step holds on a sheet large
/// enough for memory to matter (its state, bond and contact rows and cell lists, 1311 B, and
/// during a sort one particle field or one slot twice: 1363 B measured by `icedem bench` on its
/// hexagonal sheet of 1e6 particles), with room for contact rows that grow in rubble (four more
/// slots: 128 B), and of host memory while the scene is built (the scene's particle and bond
/// records, the host copies). The fused engine (a GPU's under run.kernel_items = "auto") holds no
/// force and torque rows: 1023 B, 1075 B during a sort (an H200 at 1e6 and 4e6 particles), with
/// the same room 1300 B. The incremental state stored in FP32 (ICEDEM_STATE_FP32) takes 4 bytes
/// less for each of its reals: 7 in each of the 6 bond slots, 3 in each of the 16 contact slots
/// (the room's included) and 3 for the wall, 372 B a particle (699 B held by the fused engine,
/// measured).
constexpr double kStateRealSaving = (8.0 - double(sizeof(StateReal))) * (6 * 7 + 16 * 3 + 3);
constexpr double kDeviceBytesPerParticle = 1600.0 - kStateRealSaving,
                 kFusedDeviceBytesPerParticle = 1300.0 - kStateRealSaving, kHostBytesPerParticle = 400.0;

/// A run too large for the memory is bad input: refused (ConfigError) before anything is built,
/// naming what it needs and what is free (the device's memory on a GPU, the host's on CPUs;
/// under MPI each rank holds its share of the particles, ghosts aside).
void checkMemory(const std::vector<std::unique_ptr<CaseRun>> &cases, const Comm &comm);

} // namespace icedem
