// Load statistics on a synthetic ice-load history of known F0, Fb, Fc and period.
#include "src/analysis/LoadAnalysis.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace icedem;

// Ten breaking cycles of T = 0.5 s: the load climbs linearly from Fc = 20 N to the breaking peak
// (300 N, except 400 N in the fifth cycle), then drops back to Fc at once (a peak counts once the load has fallen after
// it). So F0 = 400 N, Fb = (9 x 300 + 400) / 10 = 310 N, Fc = 20 N, frequency 2 Hz both ways.
TEST(LoadAnalysis, SawtoothIceLoadFunction) {
  const double T = 0.5, dt = 1e-3;
  std::vector<double> t, F;
  for (int k = 0; k < 5000; ++k) {
    const double time = k * dt;
    const int cycle = int(time / T);
    const double phase = (time - cycle * T) / T;
    const double peak = cycle == 4 ? 400.0 : 300.0;
    t.push_back(time);
    F.push_back(20.0 + (peak - 20.0) * phase);
  }
  for (int k = 5000; k < 5050; ++k) { // the last failure: the load drops back to Fc
    t.push_back(k * dt);
    F.push_back(20.0);
  }
  const LoadStatistics s = analyzeLoad(t, F);
  EXPECT_NEAR(s.F0, 400.0, 1.0);
  EXPECT_EQ(s.breakingPeaks, 10);
  EXPECT_NEAR(s.Fb, 310.0, 1.0);
  EXPECT_NEAR(s.Fc, 20.0, 1.0);
  EXPECT_NEAR(s.frequencyPeaks, 2.0, 0.01);
  EXPECT_NEAR(s.frequencySpectrum, 2.0, 0.05);
  // The same history with the opposite sign (a vertical load pushing down) gives the same numbers.
  for (double &f : F)
    f = -f;
  const LoadStatistics m = analyzeLoad(t, F);
  EXPECT_EQ(m.sign, -1);
  EXPECT_NEAR(m.Fb, 310.0, 1.0);
}

// Breaking lengths: breaking cycles of alternating period 0.4 s and 0.6 s, ice at 0.25 m/s,
// so the ice advances 0.1 m or 0.15 m between failures (up
// to the 1 ms sampling of the peak times: 0.25 mm). Peak k ends cycle k, so L_k = v T_k with T_k
// the period of cycle k (k = 1..9): 0.15 m for odd k, 0.1 m for even.
TEST(LoadAnalysis, BreakingLengthIsIceAdvanceBetweenFailures) {
  const double dt = 1e-3, v = 0.25;
  std::vector<double> t, F;
  double start = 0.0;
  for (int cycle = 0; cycle < 10; ++cycle) {
    const double T = cycle % 2 ? 0.6 : 0.4;
    const int samples = int(std::lround(T / dt));
    for (int k = 0; k < samples; ++k) {
      t.push_back(start + k * dt);
      F.push_back(20.0 + 280.0 * double(k) / double(samples - 1));
    }
    start += samples * dt;
  }
  for (int k = 0; k < 50; ++k) {
    t.push_back(start + k * dt);
    F.push_back(20.0);
  }
  const LoadStatistics s = analyzeLoad(t, F);
  ASSERT_EQ(s.breakingPeaks, 10);
  const BreakingLengthStatistics b = breakingLengths(s, -v); // the sign of the speed does not matter
  ASSERT_EQ(b.lengths.size(), 9u);
  for (size_t k = 0; k < b.lengths.size(); ++k)
    EXPECT_NEAR(b.lengths[k], k % 2 ? 0.1 : 0.15, 0.25e-3) << k; // peak k+1 ends cycle k+1
  EXPECT_NEAR(b.mean, (5 * 0.15 + 4 * 0.1) / 9.0, 0.25e-3);
  EXPECT_NEAR(b.min, 0.1, 0.25e-3);
  EXPECT_NEAR(b.max, 0.15, 0.25e-3);
  EXPECT_NEAR(b.median, 0.15, 0.25e-3);
  const double mean = (5 * 0.15 + 4 * 0.1) / 9.0;
  EXPECT_NEAR(b.std, std::sqrt((5 * std::pow(0.15 - mean, 2) + 4 * std::pow(0.1 - mean, 2)) / 9.0), 0.25e-3);
  EXPECT_TRUE(breakingLengths(LoadStatistics{}, v).lengths.empty());
}

// The sawtooth of the first test (2 Hz, F0 400 N, Fb 310 N) with particle-scale chatter on it: the
// load drops to 10% for 4 ms out of every 20 ms (a 50 Hz contact flicker). Counted on the recorded
// samples, every flicker is a "breaking peak"; averaged over 40 ms (two flicker periods, far below
// the 500 ms breaking period) the ten breaking cycles come back: 2 Hz from counting, Fb the
// recorded peak of each cycle (the flicker-free sample before the drop: 310 N to within the
// sawtooth's rise over one flicker period, 11 N), and F0 still the recorded maximum.
TEST(LoadAnalysis, BreakingCyclesAreCountedOnTheAveragedLoad) {
  const double T = 0.5, dt = 1e-3;
  std::vector<double> t, F;
  for (int k = 0; k < 5000; ++k) {
    const double time = k * dt;
    const int cycle = int(time / T);
    const double phase = (time - cycle * T) / T;
    const double peak = cycle == 4 ? 400.0 : 300.0;
    const bool flicker = k % 20 >= 8 && k % 20 < 12;
    t.push_back(time);
    F.push_back((20.0 + (peak - 20.0) * phase) * (flicker ? 0.1 : 1.0));
  }
  for (int k = 5000; k < 5050; ++k) {
    t.push_back(k * dt);
    F.push_back(20.0);
  }
  const LoadStatistics raw = analyzeLoad(t, F);
  EXPECT_GT(raw.breakingPeaks, 100); // the flicker counted as failures
  const LoadStatistics s = analyzeLoad(t, F, 0.04);
  EXPECT_NEAR(s.smoothing, 0.041, 1e-9); // 41 samples
  EXPECT_EQ(s.breakingPeaks, 10);
  EXPECT_NEAR(s.frequencyPeaks, 2.0, 0.02);
  EXPECT_NEAR(s.F0, 400.0, 1.0);
  EXPECT_NEAR(s.Fb, 310.0, 11.0);
  EXPECT_NEAR(s.frequencySpectrum, 2.0, 0.05);
  const BreakingLengthStatistics b = breakingLengths(s, 0.2);
  EXPECT_NEAR(b.mean, 0.2 * T, 0.2 * 0.02); // the ice advance in one period, to one flicker period
}
