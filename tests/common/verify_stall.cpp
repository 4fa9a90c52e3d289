// The stall watchdog of the run driver (common/run/driver.cpp): a run that stops making
// progress in model time ends `stalled` with the reason, keeps its checkpoint and can be
// resumed; before the watchdog these runs hung with status.json frozen.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using capsule::testing::capsule_status;
using capsule::testing::faulty_status;
using capsule::testing::slurp;

namespace {

fs::path scratch(const std::string& name) {
  return capsule::testing::scratch_path("capsule_stall", name);
}

nlohmann::json summary(const fs::path& dir) {
  return nlohmann::json::parse(slurp(dir / "summary.json"));
}

}  // namespace

// The test seam makes every evaluation from the 150th on take 2 s: no progress in model
// time, so the watchdog (span 1 s) ends the run at its first look after the span.
TEST(Stall, ADeliberatelyStalledRunEndsStalledWithinItsSpan) {
  const fs::path out = scratch("seam");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(faulty_status("stall=150",
                          "run --quiet --mesh 1 --t-end 30 --restart-steps 20 "
                          "--stall-seconds 1 --out " +
                              out.string()),
            0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::json s = summary(out);
  EXPECT_EQ(s["outcome"], "stalled");
  EXPECT_NE(s["note"].get<std::string>().find("stall watchdog's span"), std::string::npos)
      << s["note"];
  EXPECT_LT(s["time"].get<double>(), 30.0);
  // The stall began a second or so into the run; the watchdog's look comes after one slow
  // evaluation (2 s) past its span, the results take a second.
  EXPECT_LT(seconds, 20.0);
  // The last state before the stall stays resumable, and resumed (without the seam) the run
  // goes on to its outcome.
  ASSERT_TRUE(fs::exists(out / "checkpoint.h5"));
  ASSERT_EQ(capsule_status("run --quiet --resume " + out.string()), 0);
  EXPECT_EQ(summary(out)["outcome"], "steady");
  fs::remove_all(out);
}

// Far above Ca_max the axisymmetric film thins until a node meets the wall; every larger step
// then leaves the fluid and the steps fell to round-off (this run froze at t = 10.1).
TEST(Stall, AnAxisymmetricNodeOnTheWallEndsTheRunStalledWithTheGap) {
  const fs::path out = scratch("axisym");
  ASSERT_EQ(capsule_status("run --quiet --mesh 3 --size-ratio 1.15 --ca 0.1 --t-end 40 --out " +
                           out.string()),
            0);
  const nlohmann::json s = summary(out);
  EXPECT_EQ(s["outcome"], "stalled");
  const std::string note = s["note"];
  EXPECT_NE(note.find("fell to round-off"), std::string::npos) << note;
  EXPECT_NE(note.find("nearest the wall"), std::string::npos) << note;
  EXPECT_GT(s["time"].get<double>(), 5.0);
  fs::remove_all(out);
}

// 3D level 1 with a wall of 0.35 ell (the level's default before): the plain membrane's rear
// fold reaches the wall at t = 3.2, the run ends stalled and says so.
TEST(Stall, AThreeDNodeOnACoarseWallEndsTheRunStalledWithTheGap) {
  const fs::path out = scratch("threed");
  ASSERT_EQ(capsule_status("run --quiet --model 3d --mesh 1 --size-ratio 1.1 --ca 0.05 "
                           "--t-end 5 --wall-mesh 0.35 --out " +
                           out.string()),
            0);
  const nlohmann::json s = summary(out);
  EXPECT_EQ(s["outcome"], "stalled");
  const std::string note = s["note"];
  EXPECT_NE(note.find("nearest the wall"), std::string::npos) << note;
  EXPECT_NE(note.find("--wall-mesh"), std::string::npos) << note;
  fs::remove_all(out);
}

// The 3D level-1 reference case, on the level's default wall (0.2 ell), to t = 5: the fold
// stays off the wall, the run keeps its volume.
TEST(Stall, TheThreeDLevelOneReferenceCaseReachesTEqualsFive) {
  const fs::path out = scratch("level1");
  ASSERT_EQ(capsule_status("run --quiet --model 3d --mesh 1 --size-ratio 1.1 --ca 0.05 "
                           "--t-end 5 --out " +
                           out.string()),
            0);
  const nlohmann::json s = summary(out);
  EXPECT_EQ(s["outcome"], "time_limit");
  EXPECT_NEAR(s["time"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(s["metrics"]["volume"].get<double>(), 1.0, 1e-3);
  EXPECT_DOUBLE_EQ(s["mesh"]["wall_element_size"].get<double>(), 0.2);
  fs::remove_all(out);
}
