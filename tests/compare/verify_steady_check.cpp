// The record of `capsule study steady-check` (data/steady_check, redrawn by `capsule report`):
// redrawn from the committed runs without running any, it must show what the check is for.
// Every steady verdict of the axisymmetric model is within 1e-3 of its run to t = 30 in L,
// L_a and v and confirmed by the steady solve; the criterion alone is further off somewhere
// (else the check would be cost without use); a run with no verdict says so.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using capsule::testing::capsule_status;
using capsule::testing::CsvTable;

TEST(SteadyCheckStudy, EveryCheckedVerdictIsWhereTheLongRunEnds) {
  const fs::path out = capsule::testing::scratch_path("capsule_steady_check", "study");
  const fs::path cache = capsule::testing::data_dir() / "steady_check";
  ASSERT_EQ(capsule_status("study steady-check --cached --cache " + cache.string() + " --out " +
                           out.string()),
            0);
  const CsvTable t(out / "steady_check.csv");
  ASSERT_EQ(t.rows(), 18u);  // six cases, levels 3-5
  int steady = 0, caught = 0;
  auto error = [&t](const std::string& prefix, std::size_t i) {
    double e = 0.0;
    for (const char* k : {"length", "axial_length", "velocity"})
      e = std::max(e, std::abs(t.number(prefix + k, i)));
    return e;
  };
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const std::string where = "level " + t.text("level", i) + ", a/R " + t.text("size_ratio", i) +
                              ", Ca " + t.text("ca", i);
    ASSERT_NE(t.text("outcome", i), "not run") << where;
    if (t.text("outcome", i) != "steady") {
      EXPECT_EQ(t.text("outcome", i), "time_limit") << where;
      EXPECT_EQ(t.text("confirmed", i), "0") << where;
      continue;
    }
    ++steady;
    EXPECT_EQ(t.text("confirmed", i), "1") << where;
    EXPECT_LT(error("error_", i), 1e-3) << where;
    EXPECT_LT(t.number("change_to_come", i), 1e-3) << where;
    if (error("criterion_error_", i) > 1e-3) ++caught;
  }
  EXPECT_GE(steady, 15);
  EXPECT_GE(caught, 1);  // level 4, a/R 0.6, Ca 0.002 among them
  fs::remove_all(out);
}
