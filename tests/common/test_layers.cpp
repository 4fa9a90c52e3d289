// The source rules a build cannot show by compiling: the include layers of the folders
// (scripts/check_layers.cmake, also run before every build) and the comment rules
// (scripts/check_comments.cmake). Each check passes on the tree and fails on a copy with one
// violation planted, so that neither can pass whatever the tree holds.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using capsule::testing::slurp;

namespace {

const fs::path kSource = CAPSULE_SOURCE_DIR;

struct Check {
  int status;
  std::string output;
};

Check run_check(const std::string& script, const fs::path& root) {
  const fs::path log = fs::temp_directory_path() / ("capsule_layers_" + std::to_string(::getpid()));
  const std::string cmd = "cmake -DROOT='" + root.string() + "' -P '" +
                          (kSource / "scripts" / script).string() + "' > '" + log.string() +
                          "' 2>&1";
  const int status = WEXITSTATUS(std::system(cmd.c_str()));
  Check c{status, slurp(log)};
  fs::remove(log);
  return c;
}

// A copy of the source folders the checks read, for planting a violation.
fs::path copy_tree(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("capsule_tree_" + name + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* sub : {"common", "axisym", "threed", "compare", "bench", "tests"})
    fs::copy(kSource / sub, dir / sub, fs::copy_options::recursive);
  return dir;
}

void append(const fs::path& file, const std::string& line) {
  std::ofstream(file, std::ios::app) << line << "\n";
}

}  // namespace

TEST(Layers, TheTreeKeepsItsIncludeLayers) {
  const Check c = run_check("check_layers.cmake", kSource);
  EXPECT_EQ(c.status, 0) << c.output;
}

TEST(Layers, EachKindOfCrossingFails) {
  // One planted include per rule of the issue: common including a model, a model including
  // the other, a compare library outside cli including a cli header, CLI11 outside cli.
  const struct {
    const char* file;
    const char* include;
    const char* expected;
  } cases[] = {
      {"common/run/io.cpp", "#include \"axisym/run.hpp\"", "common/run/io.cpp: includes axisym"},
      {"common/physics/scene.cpp", "#include \"compare/cases/results.hpp\"", "common/physics"},
      {"axisym/model.cpp", "#include \"threed/mesh.hpp\"", "axisym/model.cpp: includes threed"},
      {"threed/mesh.cpp", "#include \"axisym/spline.hpp\"", "threed/mesh.cpp: includes axisym"},
      {"compare/camax/camax.cpp", "#include \"compare/cli/cli.hpp\"", "includes compare/cli"},
      {"compare/sweep/sweep.cpp", "#include <CLI/CLI.hpp>", "only compare/cli sees CLI11"},
  };
  for (const auto& k : cases) {
    const fs::path tree = copy_tree("layers");
    append(tree / k.file, k.include);
    const Check c = run_check("check_layers.cmake", tree);
    EXPECT_NE(c.status, 0) << k.file;
    EXPECT_NE(c.output.find(k.expected), std::string::npos) << c.output;
    fs::remove_all(tree);
  }
}

TEST(Comments, NoDateHashOrMachineAndFewTimings) {
  const Check c = run_check("check_comments.cmake", kSource);
  EXPECT_EQ(c.status, 0) << c.output;
}

TEST(Comments, APlantedDateHashOrMachineFails) {
  // The comments are assembled here, the date and the hash in pieces, so that this file holds
  // none of them itself.
  const std::string slashes = "/";
  for (const std::string text : {"measured 2026-"
                                 "12-01 at level 3",
                                 "since commit 1a2b"
                                 "3c4",
                                 "on an AMD EPYC", "level 3 takes 80 s"}) {
    const std::string comment = slashes + slashes + " " + text;
    const fs::path tree = copy_tree("comments");
    for (int i = 0; i < 12; ++i) append(tree / "common/physics/scene.cpp", comment);
    const Check c = run_check("check_comments.cmake", tree);
    EXPECT_NE(c.status, 0) << comment;
    EXPECT_NE(c.output.find("common/physics/scene.cpp"), std::string::npos) << c.output;
    fs::remove_all(tree);
  }
}

// README.md is a user's document (issue 28): at most 400 lines, none over 200 characters, no
// date and no commit hash (history goes to CHANGELOG.md and git). The patterns are checked on
// planted lines too, so that the test cannot pass whatever the file holds.
TEST(Readme, IsShortWithNoLongLineDateOrHash) {
  const std::regex date(R"(\b(19|20)[0-9]{2}-[01][0-9]-[0-3][0-9]\b)");
  const std::regex hash(R"(\b(?=[0-9a-f]*[0-9])(?=[0-9a-f]*[a-f])[0-9a-f]{7,40}\b)");
  const std::string planted_date = std::string("on 2026") + "-12-21",
                    planted_hash = "commit " + std::string("1835") + "710abc";
  EXPECT_TRUE(std::regex_search(planted_date, date));
  EXPECT_TRUE(std::regex_search(planted_hash, hash));
  EXPECT_FALSE(std::regex_search(std::string("level 4 in 1e-4 and 0.9"), hash));
  std::istringstream in(slurp(kSource / "README.md"));
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    EXPECT_LE(line.size(), 200u) << "README.md line " << n;
    EXPECT_FALSE(std::regex_search(line, date)) << "README.md line " << n << ": " << line;
    EXPECT_FALSE(std::regex_search(line, hash)) << "README.md line " << n << ": " << line;
  }
  EXPECT_GT(n, 50);
  EXPECT_LE(n, 400);
}
