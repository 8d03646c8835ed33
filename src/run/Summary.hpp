#pragma once
/// \brief A case's summary.json: its status, the run's figures, and the load on its structure or
/// the bending curve of its beam.
#include "../analysis/LoadAnalysis.hpp"
#include "../config/CaseConfig.hpp"
#include "../io/Json.hpp"
#include "Driver.hpp"
#include "RunCheckpoint.hpp"

#include <string>

namespace icedem {

/// The speed of the ice relative to the structure along the drift x: the driven edges' velocity
/// less the towing velocity (0 on fixed ground).
double relativeIceSpeed(const CaseConfig &c);

/// The span over which the load is averaged before its breaking cycles are counted: the time the
/// ice takes to advance one particle diameter (faster load changes are contacts of single
/// particles); 0 (no averaging) without a relative speed.
double breakingSmoothing(const CaseConfig &c);

/// The load statistics of one direction (suffix "" for x, "_z" for z, "_support" for the
/// structure's spring and damper) into a summary, with the breaking lengths at the ice speed.
void addLoadStatistics(JsonObject &summary, const LoadStatistics &s, const std::string &suffix, double iceSpeed);

/// Writes every case's summary.json (rank 0) after the step loop, prints why a case stopped, and
/// returns the run's exit status: unstable if a case is, interrupted if the loop was, else ok.
/// `wallBefore` is the wall time of the run's earlier parts (before a restart), `segments` every
/// part of the run, this one last.
int writeSummaries(CaseList &cases, const Simulation &sim, const StepLoopOutcome &loop, double wallBefore,
                   const std::vector<RunSegment> &segments, const fs::path &root, const Comm &comm);

} // namespace icedem
