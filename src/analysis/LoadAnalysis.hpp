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
  double windowStart = 0.0, windowEnd = 0.0; ///< analysed time span [s]
  int sign = 1; ///< the direction analysed: +1 along the axis, -1 against it (the mean's sign)
};

/// \brief Analyses samples (t, F), t ascending with a constant step, in the direction of the mean
/// load (`sign`; statistics are then of sign x F). The window starts at the first
/// sample where |F| exceeds 1% of max |F| (first contact). A breaking peak is the largest load
/// before the load falls below half of it, counted when it exceeds the window's mean plus half a
/// standard deviation; the trough is the least load between two breaking peaks. The spectrum is
/// the discrete Fourier transform of F - mean over the window; its strongest bin above two cycles
/// per window is the dominant frequency.
LoadStatistics analyzeLoad(const std::vector<double> &t, const std::vector<double> &F);

} // namespace icedem
