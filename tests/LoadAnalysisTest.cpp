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
