// capsule sweep run locally (issue 12 item 2): each case is a run folder, a rerun runs only
// what is missing, a wider grid adds to the database, and a folder of another scene is
// refused. The Slurm side is tests/sweep_slurm.sh.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

int capsule(const std::string& args) {
  const std::string cmd = std::string(CAPSULE_BINARY) + " " + args + " >/dev/null 2>&1";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

}  // namespace

TEST(Sweep, RerunRunsOnlyMissingCasesAndAWiderGridAddsRows) {
  const fs::path out = fs::temp_directory_path() / ("capsule_sweep_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string base = "sweep --quiet --pore circle --mesh 1 --out " + out.string();
  ASSERT_EQ(capsule(base + " --size-ratios 0.9 --ca 0.05,0.02"), 0);
  const std::vector<std::string> first = lines_of(out / "database.csv");
  ASSERT_EQ(first.size(), 3u);  // header and two cases, sorted by Ca
  EXPECT_EQ(first[1].rfind("0.9,0.02,steady,1,", 0), 0u) << first[1];
  EXPECT_EQ(first[2].rfind("0.9,0.05,steady,1,", 0), 0u) << first[2];
  const auto stamp = fs::last_write_time(out / "cases" / "a0.9_ca0.02" / "summary.json");

  // A wider grid: only the new case runs; the database holds all three.
  ASSERT_EQ(capsule(base + " --size-ratios 0.9 --ca 0.02,0.03"), 0);
  EXPECT_EQ(fs::last_write_time(out / "cases" / "a0.9_ca0.02" / "summary.json"), stamp);
  const std::vector<std::string> wider = lines_of(out / "database.csv");
  ASSERT_EQ(wider.size(), 4u);
  EXPECT_EQ(wider[1], first[1]);
  EXPECT_EQ(wider[2].rfind("0.9,0.03,", 0), 0u);
  EXPECT_EQ(wider[3], first[2]);
  // The same physics is collected again bit for bit.
  ASSERT_EQ(capsule("sweep --collect --quiet --out " + out.string()), 0);
  EXPECT_EQ(lines_of(out / "database.csv"), wider);

  // Another scene in the same folder is refused (exit 2) and changes nothing.
  EXPECT_EQ(capsule(base + " --size-ratios 0.9 --ca 0.02 --membrane tension-field"), 2);
  EXPECT_EQ(lines_of(out / "database.csv"), wider);
  fs::remove_all(out);
}

// A row ends at its first Ca without a steady shape: the axisymmetric capsule of a/ell 1.1
// has Ca_max near 0.065 (data/circle_pore), so Ca 0.1 deforms without end and 0.15 is not
// run (its folder has no run.log); a case folder whose history stood still is flagged.
TEST(Sweep, RowStopsAboveItsFirstCaWithoutSteadyShape) {
  const fs::path out =
      fs::temp_directory_path() / ("capsule_sweep_row_" + std::to_string(::getpid()));
  fs::remove_all(out);
  ASSERT_EQ(capsule("sweep --quiet --pore circle --mesh 2 --jobs 1 --size-ratios 1.1 --ca "
                    "0.05,0.1,0.15 --out " +
                    out.string()),
            0);
  const std::vector<std::string> status = lines_of(out / "status.csv");
  ASSERT_EQ(status.size(), 4u);
  EXPECT_EQ(status[1].rfind("a1.1_ca0.05,1.1,0.05,finished,steady,", 0), 0u) << status[1];
  EXPECT_NE(status[2].find(",finished,continuous_"), std::string::npos) << status[2];
  EXPECT_EQ(status[3].rfind("a1.1_ca0.15,1.1,0.15,above_ca_max,", 0), 0u) << status[3];
  EXPECT_FALSE(fs::exists(out / "cases" / "a1.1_ca0.15" / "run.log"));
  const std::vector<std::string> db = lines_of(out / "database.csv");
  ASSERT_EQ(db.size(), 3u);
  // The header has the drift, the stationary flag and the version (then the profile columns);
  // the steady row is stationary, the deforming one is not.
  EXPECT_NE(db[0].find(",metric_drift,stationary,version,profile_y_0,"), std::string::npos)
      << db[0];
  auto field = [](const std::string& row, std::size_t k) {
    std::size_t from = 0;
    for (std::size_t i = 0; i < k; ++i) from = row.find(',', from) + 1;
    return row.substr(from, row.find(',', from) - from);
  };
  std::size_t column = 0;
  while (field(db[0], column) != "stationary") ++column;
  auto stationary = [&](const std::string& row) { return field(row, column); };
  EXPECT_EQ(stationary(db[1]), "1");
  EXPECT_EQ(stationary(db[2]), "0");

  // A run that met its time limit with L, L_a and v_O still to 1e-4 over its last 10 time
  // units (folds fluttering) is stationary; with a drift of 5e-3 it is not.
  const fs::path steady = out / "cases" / "a1.1_ca0.05";
  std::string summary;
  {
    std::ifstream in(steady / "summary.json");
    summary.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t at = summary.find("\"steady\"", summary.find("\"outcome\""));
  ASSERT_NE(at, std::string::npos);
  std::ofstream(steady / "summary.json") << summary.replace(at, 8, "\"time_limit\"");
  for (const double drift : {1e-4, 5e-3}) {
    {
      std::ofstream h(steady / "history.csv");
      h << "t,length,axial_length,velocity\n";
      for (int k = 0; k <= 30; ++k)
        h << 0.5 * k << ',' << 2.0 * (1 + drift * (k % 2)) << ",1.9," << 1.2 << '\n';
    }
    ASSERT_EQ(capsule("sweep --collect --quiet --out " + out.string()), 0);
    EXPECT_EQ(stationary(lines_of(out / "database.csv")[1]), drift < 3e-3 ? "1" : "0")
        << "drift " << drift;
  }
  fs::remove_all(out);
}

nlohmann::json summary_of(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in, nullptr, false);
}

// A 3D steady row runs in rising Ca, each case from the row's nearest steady shape
// (continuation): the second case names the first as its start and ends at the steady shape
// the model's own first guess (the axisymmetric shape) reaches, to the run's shape tolerance.
TEST(Sweep, RowContinuesFromItsLastSteadyShape) {
  const fs::path out =
      fs::temp_directory_path() / ("capsule_sweep_cont_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string scene =
      " --quiet --model 3d --pore circle --membrane tension-field --mesh 2 --steady --threads 1";
  ASSERT_EQ(
      capsule("sweep" + scene + " --jobs 1 --size-ratios 0.9 --ca 0.05,0.04 --out " + out.string()),
      0);
  ASSERT_EQ(
      capsule("run" + scene + " --size-ratio 0.9 --ca 0.05 --out " + (out / "direct").string()), 0);
  const nlohmann::json first = summary_of(out / "cases" / "a0.9_ca0.04"),
                       second = summary_of(out / "cases" / "a0.9_ca0.05"),
                       direct = summary_of(out / "direct");
  ASSERT_EQ(second.value("outcome", ""), "steady");
  ASSERT_EQ(direct.value("outcome", ""), "steady");
  EXPECT_NE(first["steady_solve"].value("first_guess", "").find("axisymmetric"), std::string::npos);
  EXPECT_NE(second["steady_solve"].value("first_guess", "").find("a0.9_ca0.04 (Ca 0.04, level 2)"),
            std::string::npos)
      << second["steady_solve"].value("first_guess", "");
  for (const char* m : {"length", "velocity", "extra_pressure_drop", "tau1_max"}) {
    const double got = second["metrics"].value(m, 0.0), want = direct["metrics"].value(m, 1.0);
    EXPECT_NEAR(got / want, 1.0, 2e-3) << m;
  }
  // A folder that cannot serve is refused before anything is written (exit 2).
  EXPECT_EQ(capsule("run" + scene + " --size-ratio 1 --ca 0.05 --first-guess " +
                    (out / "direct").string() + " --out " + (out / "refused").string()),
            2);
  EXPECT_EQ(capsule("run --quiet --ca 0.05 --first-guess " + (out / "direct").string() + " --out " +
                    (out / "refused").string()),
            2);
  EXPECT_FALSE(fs::exists(out / "refused"));
  fs::remove_all(out);
}

// A case another process holds (its .lock) is left alone: a second runner neither removes
// its partial/ nor runs it, and says so.
TEST(Sweep, LockedCaseIsLeftToItsRunner) {
  const fs::path out =
      fs::temp_directory_path() / ("capsule_sweep_lock_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const fs::path dir = out / "cases" / "a0.9_ca0.05";
  fs::create_directories(dir / "partial");
  std::ofstream(dir / "partial" / "marker") << "a live run's file\n";
  std::ofstream(dir / "input.toml") << "size_ratio = 0.9\nca = 0.05\nmesh = 1\n";
  const int fd = ::open((dir / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_EQ(capsule("sweep --run-case " + dir.string()), 0);
  EXPECT_TRUE(fs::exists(dir / "partial" / "marker"));
  EXPECT_FALSE(fs::exists(dir / "run.log"));
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  ::close(fd);  // released: now the case runs
  EXPECT_EQ(capsule("sweep --run-case " + dir.string()), 0);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "partial"));
  fs::remove_all(out);
}
