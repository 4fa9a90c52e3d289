// A run folder belongs to one run (DESIGN section 9): a live run's folder is never touched,
// a resumable checkpoint never overwritten, another run's files replaced only when asked
// (--overwrite clears them first); a run killed anywhere in its write phase leaves no
// summary.json whose parameters differ from its result.h5; a damaged checkpoint, an
// empty folder name, or a case that cannot fit in memory is refused with exit 2, one line,
// nothing deleted. Axisymmetric runs at level 1-2 keep each case to a second or two.

#include <gtest/gtest.h>
#include <signal.h>

#include <H5Cpp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "common/run/io.hpp"
#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using capsule::testing::capsule_status;
using capsule::testing::faulty_status;
using capsule::testing::slurp;

namespace {

fs::path scratch(const std::string& name) {
  return capsule::testing::scratch_path("capsule_folder", name);
}

struct Result {
  int status;
  std::string err;
};

Result run_capsule(const std::string& args) {
  const fs::path err = scratch("stderr");
  const std::string cmd =
      std::string(CAPSULE_BINARY) + " " + args + " >/dev/null 2>" + err.string();
  const int raw = std::system(cmd.c_str());
  const std::string text = slurp(err);
  fs::remove(err);
  return {WEXITSTATUS(raw), text};
}

// Exit 2 with one line naming `what`.
void expect_refused(const Result& r, const std::string& what) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

double summary_ca(const fs::path& dir) {
  return nlohmann::json::parse(slurp(dir / "summary.json"))["ca"].get<double>();
}

const std::string kQuick = "run --quiet --mesh 1 --t-end 0.5 ";

}  // namespace

TEST(RunFolder, AnotherRunsFilesNeedOverwrite) {
  const fs::path d = scratch("finished");
  ASSERT_EQ(capsule_status(kQuick + "--ca 0.05 --out " + d.string()), 0);
  const std::string before = slurp(d / "summary.json");
  expect_refused(run_capsule(kQuick + "--ca 0.04 --out " + d.string()), "--overwrite");
  EXPECT_EQ(slurp(d / "summary.json"), before) << "a refused run touches nothing";
  ASSERT_EQ(capsule_status(kQuick + "--ca 0.04 --overwrite --out " + d.string()), 0);
  EXPECT_EQ(summary_ca(d), 0.04);
  EXPECT_FALSE(fs::exists(d / "run.lock")) << "a finished run releases its folder";

  // A 3D run replaced by an axisymmetric one leaves none of the 3D files.
  const fs::path e = scratch("models");
  ASSERT_EQ(capsule_status("run --quiet --model 3d --mesh 1 --t-end 0.1 --out " + e.string()), 0);
  ASSERT_TRUE(fs::exists(e / "cross_section.csv"));
  ASSERT_EQ(capsule_status(kQuick + "--overwrite --out " + e.string()), 0);
  EXPECT_FALSE(fs::exists(e / "cross_section.csv"));
  EXPECT_FALSE(fs::exists(e / "result.xmf"));
  fs::remove_all(d), fs::remove_all(e);
}

TEST(RunFolder, LiveRunAndResumableCheckpointAreNeverTouched) {
  const fs::path d = scratch("live");
  // A run long enough to be caught alive (never steady, restarts every 20 steps).
  const std::string cmd = std::string(CAPSULE_BINARY) +
                          " run --quiet --mesh 3 --t-end 1000 --steady-tol 1e-12 "
                          "--restart-steps 20 --out " +
                          d.string() + " >/dev/null 2>&1 &";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (int i = 0; i < 200 && !fs::exists(d / "checkpoint.h5"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(d / "checkpoint.h5"));
  long pid = 0;
  std::ifstream(d / "run.lock") >> pid;
  ASSERT_GT(pid, 0);
  expect_refused(run_capsule(kQuick + "--overwrite --out " + d.string()), "live run");
  expect_refused(run_capsule("run --quiet --resume " + d.string()), "live run");
  ::kill(static_cast<pid_t>(pid), SIGKILL);
  for (int i = 0; i < 100 && ::kill(static_cast<pid_t>(pid), 0) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));

  // Killed: resumable, so even --overwrite leaves it alone and points at --resume.
  const std::string checkpoint = slurp(d / "checkpoint.h5");
  expect_refused(run_capsule(kQuick + "--overwrite --out " + d.string()), "--resume");
  EXPECT_EQ(slurp(d / "checkpoint.h5"), checkpoint);
  EXPECT_TRUE(fs::exists(d / "history.csv"));
  fs::remove_all(d);
}

TEST(RunFolder, KilledWritePhaseNeverMixesTwoRuns) {
  // Into a folder holding a complete run at Ca = 0.05, a run at Ca = 0.04 killed after each
  // number of renames of its write phase: either no summary.json, or the new run's whole.
  for (int renames = 0; renames <= 6; ++renames) {
    const fs::path d = scratch("writes" + std::to_string(renames));
    ASSERT_EQ(capsule_status(kQuick + "--ca 0.05 --out " + d.string()), 0);
    const int status = faulty_status("renames=" + std::to_string(renames),
                                     kQuick + "--ca 0.04 --overwrite --out " + d.string());
    EXPECT_TRUE(status == 137 || status == 0) << status;
    if (fs::exists(d / "summary.json")) {
      const auto h5 = capsule::common::read_h5(d / "result.h5", {});
      EXPECT_EQ(std::get<double>(h5.attrs.at("ca")), summary_ca(d)) << renames;
      EXPECT_EQ(summary_ca(d), 0.04) << renames;
    }
    // The next run starts clean: no temporary of the killed writer survives it.
    ASSERT_EQ(capsule_status(kQuick + "--ca 0.04 --overwrite --out " + d.string()), 0);
    for (const auto& e : fs::directory_iterator(d))
      EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
    fs::remove_all(d);
  }
}

TEST(RunFolder, DamagedCheckpointIsRefusedAndKept) {
  const std::string args = "run --quiet --mesh 2 --t-end 1.5 --restart-steps 12 ";
  const fs::path d = scratch("damaged");
  ASSERT_EQ(faulty_status("checkpoints=2", args + "--out " + d.string()), 137);
  const fs::path cp = d / "checkpoint.h5", good = scratch("good.h5");
  fs::copy_file(cp, good);
  auto restore = [&] { fs::copy_file(good, cp, fs::copy_options::overwrite_existing); };

  {  // a NaN in the state
    H5::H5File f(cp.string(), H5F_ACC_RDWR);
    H5::DataSet y = f.openDataSet("y");
    std::vector<double> v(y.getSpace().getSimpleExtentNpoints());
    y.read(v.data(), H5::PredType::NATIVE_DOUBLE);
    v[3] = std::numeric_limits<double>::quiet_NaN();
    y.write(v.data(), H5::PredType::NATIVE_DOUBLE);
  }
  expect_refused(run_capsule("run --quiet --resume " + d.string()), "not finite");
  EXPECT_TRUE(fs::exists(cp));

  restore();
  {  // the scene edited to another model: the state no longer fits it
    H5::H5File f(cp.string(), H5F_ACC_RDWR);
    H5::Attribute a = f.openAttribute("scene");
    std::string scene;
    a.read(a.getStrType(), scene);
    scene.replace(scene.find("\"axisym\""), 8, "\"3d\"");
    f.removeAttr("scene");
    H5::StrType type(H5::PredType::C_S1, scene.size());
    f.createAttribute("scene", type, H5::DataSpace()).write(type, scene);
  }
  expect_refused(run_capsule("run --quiet --resume " + d.string()), "level 2 has");

  restore();
  fs::resize_file(cp, fs::file_size(cp) / 2);
  expect_refused(run_capsule("run --quiet --resume " + d.string()), "--resume");
  EXPECT_TRUE(fs::exists(cp));

  restore();
  ASSERT_EQ(capsule_status("run --quiet --resume " + d.string()), 0);
  fs::remove_all(d), fs::remove(good);
}

TEST(RunFolder, CasesThatCannotRunAreRefusedUpFront) {
  const fs::path d = scratch("refused");
  expect_refused(run_capsule("run --quiet --model 3d --mesh 5 --out " + d.string()), "--mesh");
  // --steady needs only single-precision J_p and its LU (level 5: about 121 GB).
  expect_refused(run_capsule("run --quiet --model 3d --mesh 5 --steady --out " + d.string()),
                 "--mesh");
  expect_refused(run_capsule("run --quiet --dt 1e-7 --out " + d.string()), "--dt");
  expect_refused(run_capsule("run --quiet --out ''"), "--out");
  expect_refused(run_capsule("run --quiet --resume ''"), "--resume");
  EXPECT_FALSE(fs::exists(d));
}
