// The record of `capsule study coverage` (data/coverage, redrawn by `capsule report`): redrawn
// from the committed runs without running any, infer's intervals must hold the truth of the
// off-grid runs as often as they claim (issue 30: 0.60-0.76 at 68 %, 0.90-0.98 at 95 %, for
// a/ell, Ca and G_s), and linear propagation, which infer no longer uses over a database, must
// not (else the posterior would be cost without use).

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using capsule::testing::capsule_status;
using capsule::testing::CsvTable;

TEST(CoverageStudy, PosteriorIntervalsHoldTheTruthAsOftenAsTheyClaim) {
  const fs::path out = capsule::testing::scratch_path("capsule_coverage", "study");
  const fs::path cache = capsule::testing::data_dir() / "coverage";
  ASSERT_EQ(capsule_status("study coverage --cached --cache " + cache.string() + " --out " +
                           out.string()),
            0);
  const CsvTable t(out / "coverage_summary.csv");
  ASSERT_EQ(t.rows(), 6u);  // two methods, three quantities
  double linear_ca = 1.0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const std::string what = t.text("method", i) + ", " + t.text("quantity", i);
    // At least 30 runs of 20 draws, most of them answered.
    EXPECT_GE(t.number("draws", i), 560) << what;
    EXPECT_GE(t.number("answered", i), 0.5 * t.number("draws", i)) << what;
    if (t.text("method", i) == "posterior") {
      EXPECT_GE(t.number("within_1_sigma", i), 0.60) << what;
      EXPECT_LE(t.number("within_1_sigma", i), 0.76) << what;
      EXPECT_GE(t.number("within_2_sigma", i), 0.90) << what;
      EXPECT_LE(t.number("within_2_sigma", i), 0.98) << what;
    } else if (t.text("quantity", i) == "ca") {
      linear_ca = t.number("within_1_sigma", i);
    }
  }
  EXPECT_LT(linear_ca, 0.55);
}

TEST(CoverageStudy, ContourIntervalsHoldTheTruthOfRealRuns) {
  // The circular-pore tension-field runs (data/coverage_circle_tension_field), their first 10
  // of 30 (200 draws, about 100 s): the contour's intervals must hold the truth about as often
  // as they claim. Before its likelihood kept its normalisation, noisy contours were drawn to
  // the database's worst-known edge and held it 84 % (a/ell) and 76 % (Ca, G_s) of the time at
  // 95 % over all 30 runs.
  const fs::path out = capsule::testing::scratch_path("capsule_coverage_contour", "study");
  const fs::path data = capsule::testing::data_dir();
  ASSERT_EQ(
      capsule_status("study coverage --cached --runs 10 --database " +
                     (data / "circle_pore_tension_field" / "database.csv").string() + " --cache " +
                     (data / "coverage_circle_tension_field").string() + " --out " + out.string()),
      0);
  const CsvTable t(out / "coverage_summary.csv");
  int contour_rows = 0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.text("method", i) != "contour") continue;
    ++contour_rows;
    const std::string what = t.text("quantity", i);
    EXPECT_GE(t.number("answered", i), 0.9 * t.number("draws", i)) << what;
    EXPECT_GE(t.number("within_1_sigma", i), 0.56) << what;
    EXPECT_LE(t.number("within_1_sigma", i), 0.80) << what;
    EXPECT_GE(t.number("within_2_sigma", i), 0.86) << what;
    EXPECT_LE(t.number("within_2_sigma", i), 0.99) << what;
  }
  EXPECT_EQ(contour_rows, 3);
}
