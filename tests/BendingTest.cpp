// Three-point bending of the CI-sized beam (cases/bending/beam.toml: D = 20 mm, regular packing,
// S = 6 ppt, T = -10 C) through the icedem binary: its elastic slope against beam theory and its
// flexural strength against the bond strength.
#include "CliRun.hpp"
#include "src/physics/IceMaterial.hpp"

#include <cstdio>

namespace fs = std::filesystem;
using namespace icedem::test;

// Lattice of n x n x m spheres of diameter D, face neighbours bonded (bond radius R = D/2):
// each chain of bonds along x has axial stiffness K_N D with K_N = kn_bar A = E pi D / 4, so
//   EI = K_N D (n sum_k z_k^2) + n^2 kn_bar I_b D,  z_k = (k - (n-1)/2) D,  I_b = pi R^4 / 4,
// (= E_eff b h^3 / 12 (n^2 - 1) / n^2 plus the bonds' own bending, E_eff = pi E / 4), and the
// mid-span stiffness of a simply supported beam is 48 EI / L0^3. Contact compliance at the three
// rollers (~2%), shear (~5% for h / L0 = 0.16) and inertia at 0.1 m/s make the measured slope
// somewhat softer: within 10%.
// Failure: the outer bond row breaks when sigma = F_n/A + M_s R / I = E kappa (z_out + R)
// = E kappa h / 2 reaches sigma_b, while the beam formula reports sigma_f = M (h/2) / (b h^3 / 12)
// = (EI / (b h^3 / 12)) kappa h / 2, so sigma_f = sigma_b EI / (E b h^3 / 12) (= 0.77 sigma_b for
// n = 4). The peak load may exceed first-bond failure by redistribution or fall short by the
// beam's self weight (~5% of the load) and dynamics: the band is +-10% around that value.
TEST(Bending, ElasticSlopeAndStrengthOfTheCiBeam) {
  const fs::path out = fs::temp_directory_path() / ("icedem_bending_" + std::to_string(::getpid()));
  fs::remove_all(out);
  ASSERT_TRUE(runQuiet(sourceDir() + "/cases/bending/beam.toml", out));
  const std::string s = readFile(out / "summary.json");
  ASSERT_NE(s.find("\"beam_failed\": true"), std::string::npos) << s;

  const double E = 10e6, D = 0.02, L0 = 0.5, sigmaBMax = 1.5e6;
  const int n = 4; // round(70 mm / 20 mm)
  const double r = D / 2, KN = E * M_PI * D / 4, knBar = E / D, Ib = M_PI * r * r * r * r / 4;
  double sumZ2 = 0;
  for (int k = 0; k < n; ++k)
    sumZ2 += std::pow((k - 0.5 * (n - 1)) * D, 2);
  const double EI = KN * D * n * sumZ2 + n * n * knBar * Ib * D;
  const double slopeTheory = 48 * EI / (L0 * L0 * L0);
  const double slope = jsonNumber(s, "elastic_slope_N_per_m");
  const double b = n * D, h = n * D;
  const double sigmaB = icedem::brineStrengthReduction(icedem::brineVolumeFraction(6.0, -10.0)) * sigmaBMax;
  const double strengthTheory = sigmaB * EI / (E * b * h * h * h / 12);
  const double strength = jsonNumber(s, "flexural_strength_Pa");
  std::printf("bending: slope %.0f N/m, beam theory %.0f N/m (%+.1f%%); sigma_f %.4g Pa, first-bond failure %.4g Pa "
              "(%+.1f%%), sigma_b %.4g Pa\n",
              slope, slopeTheory, 100 * (slope / slopeTheory - 1), strength, strengthTheory,
              100 * (strength / strengthTheory - 1), sigmaB);
  EXPECT_NEAR(jsonNumber(s, "bond_sigma_b_Pa"), sigmaB, 1e-6 * sigmaB);
  EXPECT_NEAR(slope, slopeTheory, 0.10 * slopeTheory);
  EXPECT_NEAR(strength, strengthTheory, 0.10 * strengthTheory);
  fs::remove_all(out);
}
