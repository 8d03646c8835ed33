#pragma once
/// \brief Statistics of an ice-load history in the sense of Ji et al. (2015), Fig. 9:
/// F0 (the peak), Fb (bending failure force: the mean of the breaking peaks), Fc (climbing force:
/// the mean of the troughs between breaking peaks), mean, standard deviation, and the dominant
/// frequency from the spectrum and from counting the breaking peaks.
#include <vector>

namespace icedem {

struct LoadStatistics {
  double F0 = 0.0, Fb = 0.0, Fc = 0.0, mean = 0.0, std = 0.0;
  double frequencySpectrum = 0.0, frequencyPeaks = 0.0;
  int breakingPeaks = 0;
  std::vector<double> breakingTimes;         ///< times of the breaking peaks [s]
  double windowStart = 0.0, windowEnd = 0.0; ///< analysed time span [s]
  int sign = 1;           ///< the direction analysed: +1 along the axis, -1 against it (the mean's sign)
  double smoothing = 0.0; ///< span of the moving average the breaking cycles were found on [s]
};

/// \brief Analyses samples (t, F), t ascending with a constant step, in the direction of the mean
/// load (`sign`; statistics are then of sign x F). The window starts at the first sample where
/// |F| exceeds 1% of max |F| (first contact); F0, mean and std are of the recorded samples.
/// Breaking cycles are found on S, the load averaged over `smoothing` seconds (centred moving
/// average; 0: S = F): a breaking peak is the largest S before S falls below half of it, counted
/// when it exceeds mean(S) + std(S)/2; Fb is the mean over breaking peaks of the largest recorded
/// load of each loading phase, Fc the mean of the least S between two breaking peaks, and the
/// peak-counting frequency the breaking peaks per second. The spectrum is the discrete Fourier
/// transform of F - mean over the window; its strongest bin above two cycles per window is the
/// dominant frequency.
LoadStatistics analyzeLoad(const std::vector<double> &t, const std::vector<double> &F, double smoothing = 0.0);

/// \brief Ice-breaking length: the ice advance between two successive breaking peaks,
/// L_k = v (t_{k+1} - t_k), with v the speed of the ice relative to the structure (the towing
/// speed of the HSVA carriage, the drift of the Bohai sheet). The paper names its statistics as
/// future work; the sizes of the broken pieces in front of the cone follow them.
struct BreakingLengthStatistics {
  std::vector<double> lengths; ///< [m], in time order
  double mean = 0.0, std = 0.0, min = 0.0, median = 0.0, max = 0.0;
};
BreakingLengthStatistics breakingLengths(const LoadStatistics &s, double iceSpeed);

} // namespace icedem
