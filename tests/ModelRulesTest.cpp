// One set of model rules for every reference case (docs/model.md, "Model choices"): the rules the
// experiments chose are the ones the case files run, and the cases of one paper section share
// every law.
#include "CliRun.hpp"
#include "src/config/CaseConfig.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

using namespace icedem;
using icedem::test::sourceDir;

namespace {
CaseConfig reference(const std::string &name) { return loadCase(sourceDir() + "/cases/" + name, {}); }

const std::vector<std::string> kSheetCases = {
    "hsva/cone_v040.toml",         "hsva/cone_v100.toml",         "hsva/cone_v200.toml",
    "hsva/cone_v380.toml",         "hsva/cone_short.toml",        "bohai/upward.toml",
    "bohai/downward.toml",         "bohai/wide_sheet.toml",       "bohai/upward_wide.toml",
    "bohai/jacket4_2D_0deg.toml",  "bohai/jacket4_2D_45deg.toml", "bohai/jacket4_4D_0deg.toml",
    "bohai/jacket4_4D_45deg.toml", "bohai/jacket4_8D_0deg.toml",  "bohai/jacket4_8D_45deg.toml"};
} // namespace

TEST(ModelRules, EverySheetCaseRunsTheChosenRules) {
  for (const auto &name : kSheetCases) {
    SCOPED_TRACE(name);
    const CaseConfig c = reference(name);
    EXPECT_EQ(c.contact.model, "hertz");           // E7
    EXPECT_EQ(c.plate.packing, "cubic");           // E2
    EXPECT_EQ(c.plate.layers, 1);                  // D = h
    EXPECT_DOUBLE_EQ(c.run.recordInterval, 1e-3);  // E1: one load measure
    EXPECT_EQ(c.bond.failureForce, "transmitted"); // break test
    EXPECT_EQ(c.bond.normalStress, "signed");      // Potyondy & Cundall's sign
    EXPECT_DOUBLE_EQ(c.bond.sigmaBMax, 0.5e6);     // E5: Table II's strength
    EXPECT_LT(c.bond.dampingRatio, 0.0);           // the bond damps as its contacts (e_pp)
    // The water drifts with the far-field ice: HSVA both at rest, Bohai both at the drift.
    EXPECT_DOUBLE_EQ(c.water.current[0], c.plate.drivenEdges.empty() ? 0.0 : c.plate.driveVelocity[0]);
  }
  EXPECT_EQ(reference("bending/beam.toml").contact.model, "hertz");
  EXPECT_EQ(reference("plate_impact.toml").contact.model, "hertz");
}

TEST(ModelRules, EverySheetCaseFileIsChecked) {
  // A case file added under cases/hsva or cases/bohai is checked against the rules above, so none
  // can run other rules unnoticed.
  int seen = 0;
  for (const char *section : {"hsva", "bohai"})
    for (const auto &entry : std::filesystem::directory_iterator(sourceDir() + "/cases/" + section)) {
      if (entry.path().extension() != ".toml")
        continue;
      const std::string name = std::string(section) + "/" + entry.path().filename().string();
      EXPECT_NE(std::find(kSheetCases.begin(), kSheetCases.end(), name), kSheetCases.end()) << name;
      ++seen;
    }
  EXPECT_EQ(seen, int(kSheetCases.size()));
}

TEST(ModelRules, CasesOfOneSectionShareEveryLaw) {
  auto same = [](const CaseConfig &a, const CaseConfig &b) {
    EXPECT_DOUBLE_EQ(a.ice.kn, b.ice.kn);
    EXPECT_DOUBLE_EQ(a.ice.diameter, b.ice.diameter);
    EXPECT_DOUBLE_EQ(a.contact.muPP, b.contact.muPP);
    EXPECT_DOUBLE_EQ(a.contact.ePP, b.contact.ePP);
    EXPECT_DOUBLE_EQ(a.contact.muWP, b.contact.muWP);
    EXPECT_DOUBLE_EQ(a.contact.eWP, b.contact.eWP);
    EXPECT_DOUBLE_EQ(a.contact.poissonRatio, b.contact.poissonRatio);
    EXPECT_DOUBLE_EQ(a.bond.salinity, b.bond.salinity);
    EXPECT_DOUBLE_EQ(a.bond.temperature, b.bond.temperature);
  };
  const CaseConfig hsva = reference("hsva/cone_v380.toml"), bohai = reference("bohai/upward.toml");
  for (const char *n : {"hsva/cone_v040.toml", "hsva/cone_v100.toml", "hsva/cone_v200.toml", "hsva/cone_short.toml"}) {
    SCOPED_TRACE(n);
    same(hsva, reference(n));
  }
  for (const auto &n : kSheetCases) {
    if (n.rfind("bohai/", 0) != 0)
      continue;
    SCOPED_TRACE(n);
    same(bohai, reference(n));
  }
  // Table II's friction and restitution hold for both sections (Section 5: "Tables II and III").
  EXPECT_DOUBLE_EQ(hsva.contact.muPP, bohai.contact.muPP);
  EXPECT_DOUBLE_EQ(hsva.contact.eWP, bohai.contact.eWP);
}

TEST(CaseFileReference, CheckedInCopyIsCurrent) {
  // docs/case-file.md is `icedem reference` of this build: a key added, removed or re-described
  // in the schema must be regenerated (build/icedem reference > docs/case-file.md).
  const std::string path = sourceDir() + "/docs/case-file.md";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << "no docs/ beside the cases (a GPU bundle)";
  EXPECT_EQ(icedem::test::readFile(path), caseFileReference())
      << "docs/case-file.md is out of date: run build/icedem reference > docs/case-file.md";
  const std::string text = caseFileReference();
  for (const char *key : {"`model`", "`poisson_ratio`", "`packing`", "`record_interval`", "`sigma_b_max`"})
    EXPECT_NE(text.find(key), std::string::npos) << key;
}
