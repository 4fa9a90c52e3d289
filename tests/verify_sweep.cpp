// capsule sweep run locally (issue 12 item 2): each case is a run folder, a rerun runs only
// what is missing, a wider grid adds to the database, and a folder of another scene is
// refused. The Slurm side is tests/sweep_slurm.sh.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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
