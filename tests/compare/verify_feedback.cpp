// Every charted row of the shipped databases fed back to infer as its own measurements
// (issue 30): an "ok" answer lies within three of its standard uncertainties of the row's own
// (a/ell, Ca), or the row's (a/ell, Ca) is among the other solutions it lists. Fed with
// errors (a pixel on L, half one on a_app, 1 % on v_O / V) and without (the database's own
// interpolation error only), where the inversion meets the same metrics at two places.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "compare/inverse/infer.hpp"
#include "tests/support/support.hpp"

using namespace capsule::compare;
using capsule::testing::CsvTable;
using capsule::testing::data_dir;

namespace {

bool near(double a, double ca, double ga, double gca) {
  return std::abs(ga - a) < 0.01 && std::abs(gca / ca - 1.0) < 0.1;
}

void feed_back(const std::string& name) {
  const auto file = data_dir() / name / "database.csv";
  DatabaseModel db(file);
  const CsvTable t(file);
  for (const bool with_errors : {false, true}) {
    int ok = 0, far = 0, listed = 0, rows = 0;
    for (std::size_t i = 0; i < t.rows(); ++i) {
      if (t.text("stationary", i) != "1") continue;
      ++rows;
      const double a = t.number("size_ratio", i), ca = t.number("ca", i);
      const double v = t.number("velocity", i);
      InferInput in;
      in.metric[kLength] = {t.number("length", i), with_errors ? 0.02 : 0.0};
      in.metric[kApparentSize] = {t.number("apparent_size_ratio", i), with_errors ? 0.01 : 0.0};
      in.metric[kVelocityRatio] = {v, with_errors ? 0.01 * v : 0.0};
      const InferResult r = infer(db, in);
      if (r.status != "ok") continue;
      ++ok;
      if (std::abs(r.a - a) <= 3 * r.a_error && std::abs(r.ca - ca) <= 3 * r.ca_error) continue;
      bool among = false;
      for (const auto& o : r.other_solutions) among = among || near(a, ca, o[0], o[1]);
      ++(among ? listed : far);
      EXPECT_TRUE(among) << name << (with_errors ? " with" : " without") << " errors: a/ell " << a
                         << ", Ca " << ca << " came back as " << r.a << " +- " << r.a_error << ", "
                         << r.ca << " +- " << r.ca_error;
    }
    std::printf(
        "%s %s errors: %d charted rows, %d ok, %d beyond 3 sigma with their own listed, "
        "%d beyond without\n",
        name.c_str(), with_errors ? "with" : "without", rows, ok, listed, far);
    // Most rows give an answer: without errors every one but those on a fold of the chart.
    EXPECT_GE(ok, with_errors ? rows / 2 : rows * 9 / 10) << name;
  }
}

}  // namespace

TEST(DatabaseFeedback, SquarePoreRowsComeBackAsThemselves) {
  feed_back("square_pore");
}

TEST(DatabaseFeedback, CirclePoreRowsComeBackAsThemselves) {
  feed_back("circle_pore");
}
