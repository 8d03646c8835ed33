#include "LoadAnalysis.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

namespace icedem {

namespace {
/// Mean and (population) standard deviation of [first, last).
template <class It> std::pair<double, double> meanAndStd(It first, It last) {
  const double m = double(last - first);
  double sum = 0.0, sum2 = 0.0;
  for (It k = first; k != last; ++k)
    sum += *k;
  const double mean = sum / m;
  for (It k = first; k != last; ++k)
    sum2 += (*k - mean) * (*k - mean);
  return {mean, std::sqrt(sum2 / m)};
}
} // namespace

LoadStatistics analyzeLoad(const std::vector<double> &t, const std::vector<double> &signedLoad, double smoothing) {
  LoadStatistics s;
  const size_t n = std::min(t.size(), signedLoad.size());
  // The load is analysed in the direction of its mean: along the ice drift for x; for z down on an
  // upward cone (the ice rides up), up on a downward one.
  double total = 0.0;
  for (size_t k = 0; k < n; ++k)
    total += signedLoad[k];
  const double sign = total < 0.0 ? -1.0 : 1.0;
  std::vector<double> F(n);
  for (size_t k = 0; k < n; ++k)
    F[k] = sign * signedLoad[k];
  s.sign = int(sign);
  if (n < 4)
    return s;
  double fmax = 0.0;
  for (size_t k = 0; k < n; ++k)
    fmax = std::max(fmax, std::fabs(F[k]));
  size_t start = 0;
  while (start < n && std::fabs(F[start]) <= 0.01 * fmax)
    ++start;
  if (start + 4 > n)
    return s;
  s.windowStart = t[start];
  s.windowEnd = t[n - 1];
  const size_t m = n - start;
  s.F0 = *std::max_element(F.begin() + start, F.end());
  std::tie(s.mean, s.std) = meanAndStd(F.begin() + start, F.end());

  // The breaking cycles are found on the load averaged over `smoothing` (a centred moving average,
  // shortened at the ends): faster fluctuations are contacts of single particles, not failures of
  // the sheet.
  const double sampleStep = (t[n - 1] - t[start]) / double(m - 1);
  const size_t half = sampleStep > 0.0 ? size_t(std::lround(0.5 * smoothing / sampleStep)) : 0;
  s.smoothing = half > 0 ? double(2 * half + 1) * sampleStep : 0.0;
  std::vector<double> prefix(m + 1, 0.0), S(n, 0.0);
  for (size_t k = 0; k < m; ++k)
    prefix[k + 1] = prefix[k] + F[start + k];
  for (size_t k = 0; k < m; ++k) {
    const size_t lo = k >= half ? k - half : 0, hi = std::min(m, k + half + 1);
    S[start + k] = (prefix[hi] - prefix[lo]) / double(hi - lo);
  }
  const auto [sMean, sStd] = meanAndStd(S.begin() + start, S.end());

  // A breaking peak: the largest smoothed load before it falls below half of it, counted when it
  // exceeds the smoothed mean plus half its standard deviation. Its force (for Fb) is the largest
  // recorded load of that loading phase; the trough (for Fc) the least smoothed load between two
  // breaking peaks.
  const double threshold = sMean + 0.5 * sStd;
  std::vector<double> peakT, peakF, troughs;
  double candidate = -1e300, candidateT = 0.0, trough = 1e300, rawMax = -1e300;
  bool rising = true;
  for (size_t k = start; k < n; ++k) {
    if (rising) {
      rawMax = std::max(rawMax, F[k]);
      if (S[k] > candidate) {
        candidate = S[k];
        candidateT = t[k];
      }
      if (candidate > threshold && S[k] < 0.5 * candidate) {
        if (!peakF.empty())
          troughs.push_back(trough);
        peakF.push_back(rawMax);
        peakT.push_back(candidateT);
        rising = false;
        trough = S[k];
      }
    } else {
      trough = std::min(trough, S[k]);
      if (S[k] > threshold) { // loading again towards the next failure
        rising = true;
        candidate = S[k];
        candidateT = t[k];
        rawMax = F[k];
      }
    }
  }
  s.breakingPeaks = int(peakF.size());
  s.breakingTimes = peakT;
  if (!peakF.empty()) {
    double acc = 0.0;
    for (double f : peakF)
      acc += f;
    s.Fb = acc / double(peakF.size());
  }
  if (!troughs.empty()) {
    double acc = 0.0;
    for (double f : troughs)
      acc += f;
    s.Fc = acc / double(troughs.size());
  }
  if (peakT.size() >= 2)
    s.frequencyPeaks = double(peakT.size() - 1) / (peakT.back() - peakT.front());

  // Spectrum: DFT of the windowed, mean-free signal (decimated to at most 4096 samples).
  const size_t stride = std::max<size_t>(1, m / 4096);
  std::vector<double> x;
  for (size_t k = start; k < n; k += stride)
    x.push_back(F[k] - s.mean);
  const size_t N = x.size();
  const double dtS = (t[n - 1] - t[start]) / double(m - 1) * double(stride);
  double bestAmp = 0.0;
  for (size_t j = 2; j <= N / 2; ++j) {
    double re = 0.0, im = 0.0;
    for (size_t k = 0; k < N; ++k) {
      const double phase = 2.0 * M_PI * double(j) * double(k) / double(N);
      re += x[k] * std::cos(phase);
      im -= x[k] * std::sin(phase);
    }
    const double amp = re * re + im * im;
    if (amp > bestAmp) {
      bestAmp = amp;
      s.frequencySpectrum = double(j) / (double(N) * dtS);
    }
  }
  return s;
}

BreakingLengthStatistics breakingLengths(const LoadStatistics &s, double iceSpeed) {
  BreakingLengthStatistics b;
  const double v = std::fabs(iceSpeed);
  for (size_t k = 1; k < s.breakingTimes.size(); ++k)
    b.lengths.push_back(v * (s.breakingTimes[k] - s.breakingTimes[k - 1]));
  if (b.lengths.empty())
    return b;
  std::vector<double> sorted = b.lengths;
  std::sort(sorted.begin(), sorted.end());
  const size_t m = sorted.size();
  std::tie(b.mean, b.std) = meanAndStd(sorted.begin(), sorted.end());
  b.min = sorted.front();
  b.max = sorted.back();
  b.median = m % 2 ? sorted[m / 2] : 0.5 * (sorted[m / 2 - 1] + sorted[m / 2]);
  return b;
}

} // namespace icedem
