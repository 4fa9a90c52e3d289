// The run-folder contract of the common driver (DESIGN sections 9 and 12), for the
// axisymmetric model: a run killed with SIGKILL leaves history.csv, status.json and its
// checkpoint; resumed, it ends bit for bit where the uninterrupted run ends; a run folder's
// case.toml reproduces it.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using capsule::testing::capsule_status;
using capsule::testing::faulty_status;
using capsule::testing::slurp;

namespace {

nlohmann::json summary(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(slurp(dir / "summary.json"));
  j.erase("wall_seconds");  // the one thing allowed to differ
  return j;
}

fs::path scratch(const std::string& name) {
  return capsule::testing::scratch_path("capsule_driver", name);
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

TEST(AxisymResume, KilledAndResumedRunEqualsUninterruptedRun) {
  // Level 2 from the pre-deformed spheroid to t = 1.5: about 100 BDF steps, so a restart
  // every 12 steps writes several checkpoints and the kill lands mid-run.
  const std::string args = "run --quiet --mesh 2 --t-end 1.5 --restart-steps 12 --out ";
  const fs::path a = scratch("a"), b = scratch("b");
  ASSERT_EQ(capsule_status(args + a.string()), 0);
  EXPECT_FALSE(fs::exists(a / "checkpoint.h5")) << "a finished run keeps no checkpoint";

  EXPECT_EQ(faulty_status("checkpoints=3", args + b.string()), 137);
  ASSERT_TRUE(fs::exists(b / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(b / "summary.json"));
  // The killed run's live files: every sample up to the kill, and where it stood.
  const std::string history = slurp(b / "history.csv");
  EXPECT_EQ(
      history.rfind(
          "t,area,volume,length,axial_length,velocity,extra_pressure_drop,normal_velocity\n", 0),
      0u);
  EXPECT_GE(lines(history), 4);
  const nlohmann::json status = nlohmann::json::parse(slurp(b / "status.json"));
  EXPECT_EQ(status["state"], "running");
  EXPECT_EQ(status["checkpoints"], 3);
  EXPECT_GT(status["time"].get<double>(), 0.0);
  EXPECT_LT(status["time"].get<double>(), 1.5);

  ASSERT_EQ(capsule_status("run --quiet --resume " + b.string()), 0);
  const nlohmann::json ja = summary(a), jb = summary(b);
  EXPECT_EQ(ja, jb) << ja.dump(1) << "\n" << jb.dump(1);
  EXPECT_GT(ja["steps"].get<long>(), 36);  // the kill really came before the end
  EXPECT_EQ(slurp(a / "profile.csv"), slurp(b / "profile.csv"));
  EXPECT_EQ(slurp(a / "history.csv"), slurp(b / "history.csv"));
  EXPECT_EQ(nlohmann::json::parse(slurp(b / "status.json"))["state"], ja["outcome"]);
  fs::remove_all(a), fs::remove_all(b);
}

TEST(CaseFile, RunFolderCaseReproducesTheRun) {
  const fs::path a = scratch("case_a"), b = scratch("case_b"), c = scratch("case_c");
  ASSERT_EQ(capsule_status("run --quiet --mesh 2 --size-ratio 0.9 --ca 0.04 --t-end 1.2 "
                           "--steady-tol 1e-05 --out " +
                           a.string()),
            0);
  ASSERT_TRUE(fs::exists(a / "case.toml"));
  ASSERT_EQ(
      capsule_status("run --quiet --case " + (a / "case.toml").string() + " --out " + b.string()),
      0);
  nlohmann::json ja = summary(a), jb = summary(b);
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(ja["size_ratio"], 0.9);
  EXPECT_EQ(ja["ca"], 0.04);
  // An option on the command line overrides the file.
  ASSERT_EQ(capsule_status("run --quiet --case " + (a / "case.toml").string() +
                           " --ca 0.03 --out " + c.string()),
            0);
  const nlohmann::json jc = summary(c);
  EXPECT_EQ(jc["ca"], 0.03);
  EXPECT_EQ(jc["size_ratio"], 0.9);
  EXPECT_NE(jc["metrics"]["length"], ja["metrics"]["length"]);
  fs::remove_all(a), fs::remove_all(b), fs::remove_all(c);
}

// What a summary says agrees with the history it closes: L and L_a of the last sample are
// the summary's (both from the yz profile, DESIGN section 7), and a scene without a pore
// has no extra pressure drop (null, not 0).
TEST(RunSummary, AgreesWithTheLastHistorySample) {
  const fs::path d = scratch("agree"), e = scratch("ext3d"), f = scratch("extax");
  ASSERT_EQ(capsule_status("run --quiet --model 3d --mesh 1 --t-end 0.3 --out " + d.string()), 0);
  const nlohmann::json j = summary(d);
  std::stringstream history(slurp(d / "history.csv"));
  std::string line, last;
  while (std::getline(history, line))
    if (!line.empty()) last = line;
  double t, area, volume, length, axial;
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%lf,%lf,%lf,%lf", &t, &area, &volume, &length, &axial),
            5);
  EXPECT_NEAR(length, j["metrics"]["length"].get<double>(), 1e-8);
  EXPECT_NEAR(axial, j["metrics"]["axial_length"].get<double>(), 1e-8);
  EXPECT_FALSE(j["metrics"]["extra_pressure_drop"].is_null());

  ASSERT_EQ(capsule_status("run --quiet --model 3d --mesh 1 --scene extension --ca 0.01 "
                           "--t-end 0.2 --out " +
                           e.string()),
            0);
  EXPECT_TRUE(summary(e)["metrics"]["extra_pressure_drop"].is_null());
  ASSERT_EQ(capsule_status("run --quiet --mesh 2 --scene extension --ca 0.01 --t-end 0.2 --out " +
                           f.string()),
            0);
  EXPECT_TRUE(summary(f)["metrics"]["extra_pressure_drop"].is_null());
  fs::remove_all(d), fs::remove_all(e), fs::remove_all(f);
}
