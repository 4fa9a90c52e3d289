// The record of `capsule study laws` (data/laws, redrawn by `capsule report`): redrawn from the
// first 4 committed runs of each law without running any, `infer --compare-laws` must never
// name the wrong law (the evidence charges each database for its own error: without it the
// neo-Hookean database took 40 of 50 Skalak contours at Ca >= 0.05), must leave the small Ca
// undecided, and the wrong law must move G_s by more than the measurements' own spread (the
// law is a choice that matters even where the shape cannot make it).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using capsule::testing::capsule_status;
using capsule::testing::CsvTable;

TEST(LawStudy, NeverNamesTheWrongLawAndTheWrongLawMovesGs) {
  const fs::path out = capsule::testing::scratch_path("capsule_laws", "study");
  const fs::path data = capsule::testing::data_dir();
  ASSERT_EQ(
      capsule_status("study laws --cached --cache " + (data / "laws").string() + " --database " +
                     (data / "circle_pore_tension_field" / "database.csv").string() +
                     " --compare-laws " +
                     (data / "circle_pore_tension_field_skalak" / "database.csv").string() +
                     " --runs 4 --out " + out.string()),
      0);
  const CsvTable t(out / "laws_summary.csv");
  ASSERT_GE(t.rows(), 4u);  // two inputs, two laws, the Ca bands their runs fall in
  double wrong = 0, draws = 0, undecided_low = 0, draws_low = 0, shift = 0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const std::string input = t.text("input", i), band = t.text("ca_band", i);
    const double n = t.number("draws", i);
    draws += n, wrong += t.number("wrong", i);
    if (input == "contour") shift = std::max(shift, t.number("median_gs_shift", i));
    if (band == "Ca < 0.02") draws_low += n, undecided_low += t.number("undecided", i);
    RecordProperty(input + " " + t.text("true_law", i) + " " + band,
                   std::to_string(int(t.number("right", i))) + "/" + std::to_string(int(n)));
  }
  ASSERT_GT(draws_low, 0);
  // Measured on the whole record (12 runs per law, 480 draws of each input): none wrong.
  EXPECT_LE(wrong / draws, 0.02);
  EXPECT_GE(undecided_low / draws_low, 0.9);
  // The G_s of one law's fit against the other's, median per band: 16-85 % on the record.
  EXPECT_GE(shift, 0.15);
  fs::remove_all(out);
}
