// The input contract of `capsule plot DIR` (DESIGN section 9, issue 9): a damaged run or
// compare folder is refused with exit status 2 and one line on stderr naming DIR and the
// file, nothing on stdout, and no file of the folder changed; a gnuplot failure after the
// checks is exit status 1 and keeps the old figures.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using capsule::testing::slurp;

namespace {

struct Output {
  int status;
  std::string out, err;
};

// `env capsule plot dir`, its stdout and stderr kept apart.
Output plot(const fs::path& dir, const std::string& env = "") {
  const fs::path base =
      fs::temp_directory_path() / ("capsule_plot_io_" + std::to_string(::getpid()));
  const std::string cmd = env + " " + CAPSULE_BINARY + " plot '" + dir.string() + "' >" +
                          base.string() + ".out 2>" + base.string() + ".err";
  const int raw = std::system(cmd.c_str());
  Output o{WEXITSTATUS(raw), slurp(base.string() + ".out"), slurp(base.string() + ".err")};
  fs::remove(base.string() + ".out"), fs::remove(base.string() + ".err");
  return o;
}

// Every file under dir with its bytes and modification time: "nothing changed" compared
// whole, so that a rewritten figures.gp or a stray .part file shows as well as a figure.
using Snapshot = std::map<std::string, std::pair<std::string, fs::file_time_type>>;
Snapshot snapshot(const fs::path& dir) {
  Snapshot s;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      s[fs::relative(e.path(), dir).string()] = {slurp(e.path()), e.last_write_time()};
  return s;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

nlohmann::json read(const fs::path& p) {
  return nlohmann::json::parse(slurp(p));
}

// One damage: what it does to a copy of a good folder, and the file the refusal must name.
struct Damage {
  std::string name;
  std::function<void(const fs::path&)> apply;
  std::string file;
};

class PlotContract : public ::testing::Test {
 protected:
  // One cheap axisymmetric run, plotted once; a compare folder made of it (the 3D half a
  // relabelled copy with a circular cross-section: plot reads files, it runs nothing). What
  // goes wrong here fails every test of the suite (SetUp): gnuplot is a declared dependency,
  // and a broken program must not pass for a contract kept.
  static void SetUpTestSuite() {
    setup_problem_.clear();
    if (std::system("gnuplot --version > /dev/null 2>&1") != 0) {
      setup_problem_ = "gnuplot is not installed (scripts/deps.sh installs it)";
      return;
    }
    root_ = fs::temp_directory_path() / ("capsule_plot_contract_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    const std::string run = std::string(CAPSULE_BINARY) +
                            " run --model axisym --quiet --mesh 1 --t-end 0.3 --out " +
                            (root_ / "run").string() + " > /dev/null 2>&1";
    if (std::system(run.c_str()) != 0 || !fs::exists(root_ / "run" / "summary.json")) {
      setup_problem_ = "the run the contract is checked on failed: " + run;
      return;
    }
    first_plot_ = plot(root_ / "run");
    if (first_plot_.status != 0 || !fs::exists(root_ / "run" / "fig5a.png")) {
      setup_problem_ = "capsule plot of a good run folder failed (status " +
                       std::to_string(first_plot_.status) + "): " + first_plot_.err;
      return;
    }

    const fs::path cmp = root_ / "compare";
    fs::create_directories(cmp);
    fs::copy(root_ / "run", cmp / "axisym", fs::copy_options::recursive);
    fs::copy(root_ / "run", cmp / "threed", fs::copy_options::recursive);
    nlohmann::json s = read(cmp / "threed" / "summary.json");
    s["model"] = "3d";
    write(cmp / "threed" / "summary.json", s.dump(2));
    std::string circle = "x,y\n";
    for (int k = 0; k < 64; ++k) {
      const double t = 2 * std::numbers::pi * k / 64;
      circle += std::to_string(0.9 * std::cos(t)) + "," + std::to_string(0.9 * std::sin(t)) + "\n";
    }
    write(cmp / "threed" / "cross_section.csv", circle);
    write(cmp / "comparison.json", R"({"size_ratio": 1.1, "ca": 0.05})");
    first_compare_plot_ = plot(cmp);
  }
  static void TearDownTestSuite() {
    if (!root_.empty()) fs::remove_all(root_);
  }
  void SetUp() override { ASSERT_TRUE(setup_problem_.empty()) << setup_problem_; }

  // A copy of the good folder `from` with the damage done, refused as the contract says.
  static void expect_refused(const std::string& from, const Damage& d) {
    SCOPED_TRACE(d.name);
    const fs::path dir = root_ / (from + "_" + d.name);
    fs::remove_all(dir);
    fs::copy(root_ / from, dir, fs::copy_options::recursive);
    d.apply(dir);
    const Snapshot before = snapshot(dir);
    const Output o = plot(dir);
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_EQ(o.out, "");
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_EQ(o.err.rfind("capsule plot: DIR: " + dir.string() + " is not allowed; allowed:", 0),
              0u)
        << o.err;
    EXPECT_NE(o.err.find("(" + d.file + ": "), std::string::npos) << o.err;
    EXPECT_TRUE(snapshot(dir) == before) << "a file in " << dir << " changed";
    EXPECT_EQ(slurp(dir / "fig5a.png"), slurp(root_ / from / "fig5a.png"));
  }

  static inline fs::path root_;
  static inline std::string setup_problem_;
  static inline Output first_plot_, first_compare_plot_;
};

// Cuts a file to its first `keep` bytes.
void truncate_to(const fs::path& p, std::size_t keep) {
  write(p, slurp(p).substr(0, keep));
}

// Replaces line `n` (1 = the header) of a text file.
void replace_line(const fs::path& p, int n, const std::string& line) {
  std::istringstream in(slurp(p));
  std::string out, l;
  for (int k = 1; std::getline(in, l); ++k) out += (k == n ? line : l) + "\n";
  write(p, out);
}

void edit_json(const fs::path& p, const std::function<void(nlohmann::json&)>& f) {
  nlohmann::json j = read(p);
  f(j);
  write(p, j.dump(2));
}

}  // namespace

TEST_F(PlotContract, AGoodFolderIsDrawn) {
  EXPECT_EQ(first_plot_.status, 0) << first_plot_.err;
  EXPECT_EQ(first_plot_.err, "");
  EXPECT_EQ(first_plot_.out.rfind("figures:", 0), 0u) << first_plot_.out;
  for (const char* f : {"fig5a.png", "fig5a.pdf", "fig6.png", "fig6.pdf"})
    EXPECT_GT(fs::file_size(root_ / "run" / f), 0u) << f;
  EXPECT_FALSE(fs::exists(root_ / "run" / "fig5b.png")) << "fig5b needs a 3D cross-section";

  EXPECT_EQ(first_compare_plot_.status, 0) << first_compare_plot_.err;
  EXPECT_EQ(first_compare_plot_.err, "");
  for (const char* f : {"fig5a.png", "fig5b.png", "fig6.png"})
    EXPECT_GT(fs::file_size(root_ / "compare" / f), 0u) << f;
}

TEST_F(PlotContract, ADamagedRunFolderIsRefusedAndKept) {
  const std::string header = "theta_over_pi,y,z,tau1,tau2";
  const std::vector<Damage> damages{
      {"no_profile", [](const fs::path& d) { fs::remove(d / "profile.csv"); }, "profile.csv"},
      {"profile_one_row",
       [&](const fs::path& d) {
         truncate_to(d / "profile.csv", slurp(d / "profile.csv").find('\n', header.size() + 1) + 1);
       },
       "profile.csv"},
      // Cut in the middle of a row: that row has too few cells (or a number cut short,
      // which is still a number, so the cut is placed after a comma).
      {"profile_cut",
       [](const fs::path& d) {
         const std::string t = slurp(d / "profile.csv");
         truncate_to(d / "profile.csv", t.find(',', t.size() / 2) + 1);
       },
       "profile.csv"},
      {"profile_empty", [](const fs::path& d) { write(d / "profile.csv", ""); }, "profile.csv"},
      {"profile_header", [](const fs::path& d) { replace_line(d / "profile.csv", 1, "a,b,c,d,e"); },
       "profile.csv"},
      {"profile_nan",
       [](const fs::path& d) { replace_line(d / "profile.csv", 3, "0.1,nan,0.2,0.3,0.4"); },
       "profile.csv"},
      {"profile_garbage",
       [](const fs::path& d) { replace_line(d / "profile.csv", 4, "0.1,0.2,x,0.3,0.4"); },
       "profile.csv"},
      {"profile_short_row",
       [](const fs::path& d) { replace_line(d / "profile.csv", 2, "0.1,0.2,0.3"); }, "profile.csv"},
      {"summary_cut",
       [](const fs::path& d) {
         truncate_to(d / "summary.json", slurp(d / "summary.json").size() / 2);
       },
       "summary.json"},
      {"summary_array", [](const fs::path& d) { write(d / "summary.json", "[1, 2]"); },
       "summary.json"},
      {"summary_no_metrics",
       [](const fs::path& d) {
         edit_json(d / "summary.json", [](nlohmann::json& j) { j.erase("metrics"); });
       },
       "summary.json"},
      {"summary_zones",
       [](const fs::path& d) {
         edit_json(d / "summary.json",
                   [](nlohmann::json& j) { j["metrics"]["compression_z"] = 3; });
       },
       "summary.json"},
      {"summary_level",
       [](const fs::path& d) {
         edit_json(d / "summary.json", [](nlohmann::json& j) { j["mesh_level"] = "one"; });
       },
       "summary.json"},
      {"summary_scene",
       [](const fs::path& d) {
         edit_json(d / "summary.json", [](nlohmann::json& j) { j["scene"] = 3; });
       },
       "summary.json"},
      {"summary_model",
       [](const fs::path& d) {
         edit_json(d / "summary.json", [](nlohmann::json& j) { j["model"] = "fluid"; });
       },
       "summary.json"},
  };
  for (const Damage& d : damages) expect_refused("run", d);
}

TEST_F(PlotContract, ADamagedCompareFolderIsRefusedAndKept) {
  const std::vector<Damage> damages{
      {"comparison_cut", [](const fs::path& d) { truncate_to(d / "comparison.json", 10); },
       "comparison.json"},
      {"no_threed", [](const fs::path& d) { fs::remove_all(d / "threed"); }, "threed/"},
      {"no_axisym_summary", [](const fs::path& d) { fs::remove(d / "axisym" / "summary.json"); },
       "axisym/summary.json"},
      {"threed_is_axisym",
       [](const fs::path& d) {
         edit_json(d / "threed" / "summary.json", [](nlohmann::json& j) { j["model"] = "axisym"; });
       },
       "threed/summary.json"},
      {"threed_profile_nan",
       [](const fs::path& d) {
         replace_line(d / "threed" / "profile.csv", 5, "nan,nan,nan,nan,nan");
       },
       "threed/profile.csv"},
      {"cross_section_garbage",
       [](const fs::path& d) { replace_line(d / "threed" / "cross_section.csv", 2, "0.5;0.5"); },
       "threed/cross_section.csv"},
  };
  for (const Damage& d : damages) expect_refused("compare", d);
}

// Past the checks a failure is gnuplot's: exit 1 with its message on stderr, and the
// figures drawn before are kept (each rendering replaces its figure only when complete).
TEST_F(PlotContract, AGnuplotFailureIsAnInternalErrorAndKeepsTheFigures) {
  const fs::path templates = root_ / "templates";
  fs::remove_all(templates);
  fs::create_directories(templates);
  fs::copy(capsule::testing::data_dir() / "gnuplot", templates / "gnuplot",
           fs::copy_options::recursive);
  write(templates / "gnuplot" / "fig5a.gp", "plot no_such_function(x)\n");
  const fs::path dir = root_ / "run_gnuplot_fails";
  fs::remove_all(dir);
  fs::copy(root_ / "run", dir, fs::copy_options::recursive);
  const Output o = plot(dir, "CAPSULE_DATA_DIR='" + templates.string() + "'");
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_EQ(o.out, "");
  EXPECT_NE(o.err.find("no_such_function"), std::string::npos) << o.err;
  for (const char* f : {"fig5a.png", "fig5a.pdf", "fig6.png"})
    EXPECT_EQ(slurp(dir / f), slurp(root_ / "run" / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "fig5a.png.part"));
}

// capsule infer --plot: the answer's files and figures in a folder of its own; a folder of
// another kind is refused (exit 2) and left as it was.
TEST(InferPlot, WritesTheRegionAndRefusesAForeignFolder) {
  if (std::system("gnuplot --version > /dev/null 2>&1") != 0) GTEST_FAIL() << "gnuplot missing";
  const fs::path dir =
      fs::temp_directory_path() / ("capsule_infer_plot_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string infer = std::string(CAPSULE_BINARY) +
                            " infer --pore square --length 1.7 --apparent-size 0.85 --velocity "
                            "6.6e-3 --viscosity 1 > /dev/null 2>&1 --plot ";
  ASSERT_EQ(WEXITSTATUS(std::system((infer + "'" + dir.string() + "'").c_str())), 0);
  for (const char* f : {"infer.json", "posterior.csv", "chart.csv", "answer.csv",
                        "infer_region.png", "infer_region.pdf"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const auto j = nlohmann::json::parse(slurp(dir / "infer.json"));
  EXPECT_EQ(j.value("status", ""), "ok");
  // The region's grid holds its own minimum (delta chi^2 = 0) and reaches past 6.18.
  std::ifstream post(dir / "posterior.csv");
  std::string line;
  std::getline(post, line);
  double lo = INFINITY, hi = 0;
  while (std::getline(post, line)) {
    const double d = std::stod(line.substr(line.rfind(',') + 1));
    lo = std::min(lo, d), hi = std::max(hi, d);
  }
  EXPECT_EQ(lo, 0.0);
  EXPECT_GT(hi, 6.18);
  const fs::path foreign = dir / "foreign";
  fs::create_directories(foreign);
  write(foreign / "notes.txt", "mine");
  EXPECT_EQ(WEXITSTATUS(std::system((infer + "'" + foreign.string() + "'").c_str())), 2);
  EXPECT_EQ(std::distance(fs::directory_iterator(foreign), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}
