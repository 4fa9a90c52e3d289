// The input contract of DESIGN section 9 for compare, camax and study: every option is
// checked before anything runs (exit 2, one line "capsule <cmd>: <parameter>: <value> is
// not allowed; allowed: <what>", nothing written), options a mode does not use are
// refused, and a sweep reuses a case folder only if it was made for the same parameters.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using capsule::testing::slurp;

namespace {

struct Result {
  int status;
  std::string out, err;
};

// A scratch folder of this process, empty.
fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("capsule_contract_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// `capsule ARGS` run from `cwd` (so that a default runs/ folder would show there).
Result run_capsule(const std::string& args, const fs::path& cwd) {
  const fs::path log =
      fs::temp_directory_path() / ("capsule_contract_" + std::to_string(::getpid()));
  const std::string cmd = "cd '" + cwd.string() + "' && " + std::string(CAPSULE_BINARY) + " " +
                          args + " >" + log.string() + ".out 2>" + log.string() + ".err";
  const int raw = std::system(cmd.c_str());
  Result r{WEXITSTATUS(raw), slurp(log.string() + ".out"), slurp(log.string() + ".err")};
  fs::remove(log.string() + ".out"), fs::remove(log.string() + ".err");
  return r;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

struct Refusal {
  std::string args;      // without --out
  std::string prefix;    // "capsule compare: --jobs"
  std::string mentions;  // also in the line (a value, an allowed item)
};

}  // namespace

class CliRefusal : public ::testing::TestWithParam<Refusal> {};

TEST_P(CliRefusal, ExitsTwoWithOneLineAndWritesNothing) {
  const Refusal& c = GetParam();
  const fs::path cwd = scratch("cwd");
  const bool own_out = c.args.find("--out") == std::string::npos;
  const Result r = run_capsule(c.args + (own_out ? " --out out" : ""), cwd);
  EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
  EXPECT_EQ(lines(r.err), 1) << c.args << ": " << r.err;
  EXPECT_EQ(r.err.rfind(c.prefix, 0), 0u) << c.args << ": " << r.err;
  EXPECT_NE(r.err.find(" is not allowed; allowed: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(c.mentions), std::string::npos) << c.args << ": " << r.err;
  // Neither the --out folder nor a default runs/ folder.
  EXPECT_TRUE(fs::is_empty(cwd)) << c.args;
  fs::remove_all(cwd);
}

INSTANTIATE_TEST_SUITE_P(
    Cli, CliRefusal,
    ::testing::Values(
        // An empty folder name is not the default folder.
        Refusal{"compare --quiet --out ''", "capsule compare: --out", "folder"},
        Refusal{"compare --chart --quiet --out ''", "capsule compare: --out", "folder"},
        Refusal{"compare --camax --quiet --out ''", "capsule compare: --out", "folder"},
        Refusal{"camax --quiet --out ''", "capsule camax: --out", "folder"},
        Refusal{"study film --out ''", "capsule study: --out", "folder"},
        Refusal{"camax --quiet --bracket ''", "capsule camax: --bracket", "LO,HI"},
        Refusal{"camax --quiet --bracket 0.05,0.06,", "capsule camax: --bracket", "0.05,0.06,"},
        // Options of another mode.
        Refusal{"compare --quiet --jobs abc", "capsule compare: --jobs", "plain compare"},
        Refusal{"compare --quiet --size-ratios garbage", "capsule compare: --size-ratios",
                "garbage"},
        Refusal{"compare --quiet --levels 9", "capsule compare: --levels", "plain compare"},
        Refusal{"compare --quiet --tol 5", "capsule compare: --tol", "plain compare"},
        Refusal{"compare --camax --quiet --mesh 5", "capsule compare: --mesh", "--levels"},
        Refusal{"compare --camax --quiet --threads 256", "capsule compare: --threads", "--camax"},
        Refusal{"compare --camax --chart --quiet", "capsule compare: --chart", "--camax"},
        Refusal{"compare --chart --quiet --threads 4", "capsule compare: --threads", "--jobs"},
        Refusal{"compare --chart --quiet --levels 1", "capsule compare: --levels", "--chart"},
        Refusal{"camax --quiet --threads 2", "capsule camax: --threads", "--tol"},
        // Lists: empty, with an empty item, with a repeated item.
        Refusal{"compare --camax --quiet --levels ''", "capsule compare: --levels", "1..5"},
        Refusal{"compare --camax --quiet --levels 1,1", "capsule compare: --levels", "distinct"},
        Refusal{"compare --camax --quiet --size-ratios 0.8,0.9,", "capsule compare: --size-ratios",
                "0.8,0.9,"},
        Refusal{"compare --chart --quiet --ca 0.01,0.02,", "capsule compare: --ca", "0.01,0.02,"},
        Refusal{"compare --chart --quiet --ca ,0.01", "capsule compare: --ca", ",0.01"},
        Refusal{"compare --chart --quiet --ca 0.01,0.010", "capsule compare: --ca", "distinct"},
        // Parser messages in the same shape.
        Refusal{"compare --bogus", "capsule compare: option: --bogus", "--size-ratios"},
        Refusal{"bogus", "capsule: subcommand: bogus", "compare"},
        Refusal{"run --quiet --restart-steps abc", "capsule run: --restart-steps", "abc"},
        // Issue 29: a folder as --case ran the default case; --steady with a t_end shorter
        // than its verification run reported "steady at t = 1.1".
        Refusal{"run --quiet --case /tmp", "capsule run: --case /tmp", "TOML file"},
        Refusal{"run --quiet --steady --t-end 0.01", "capsule run: --t-end", "[1.3, 10000]"},
        Refusal{"run --quiet --stall-seconds -1", "capsule run: --stall-seconds", ">= 0"},
        // A value holding a newline still gives one line.
        Refusal{"compare --chart --quiet --ca \"$(printf '0.01\\nx')\"", "capsule compare: --ca",
                "\\n"},
        Refusal{"compare --bogus \"$(printf 'a\\nb')\"", "capsule compare: option: --bogus",
                "--chart"}));

TEST(CliHelp, NumbersShowTheirTypeAndRange) {
  const fs::path cwd = scratch("help");
  for (const char* cmd : {"compare", "camax"}) {
    const Result r = run_capsule(std::string(cmd) + " --help", cwd);
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.out.find("TEXT"), std::string::npos) << r.out;
    for (const char* word : {"NUMBER", "INTEGER", "NAME", "(0, 1.5]", "1..5"})
      EXPECT_NE(r.out.find(word), std::string::npos) << cmd << " --help lacks " << word;
  }
  fs::remove_all(cwd);
}

// A chart into a folder made for another a/ell must not present those cases under the new
// title; the same chart again reuses them (the summary is not rewritten).
TEST(CliChart, FolderOfAnotherSizeRatioIsRefusedSameOneReused) {
  const fs::path cwd = scratch("chart");
  const std::string chart =
      "compare --chart --quiet --ca 0.05 --mesh 1 --t-end 0.3 --jobs 2 "
      "--out chart --size-ratio ";
  ASSERT_EQ(run_capsule(chart + "0.9", cwd).status, 0);
  const fs::path summary = cwd / "chart" / "ca_0.05" / "threed" / "summary.json";
  ASSERT_TRUE(fs::exists(summary));
  const std::string before = slurp(summary);
  const Result other = run_capsule(chart + "0.8", cwd);
  EXPECT_EQ(other.status, 2) << other.err;
  EXPECT_EQ(lines(other.err), 1) << other.err;
  EXPECT_NE(other.err.find("--size-ratio 0.9, not 0.8"), std::string::npos) << other.err;
  EXPECT_EQ(slurp(summary), before);
  const Result same = run_capsule(chart + "0.9", cwd);
  EXPECT_EQ(same.status, 0) << same.err;
  EXPECT_EQ(slurp(summary), before);
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(before)["size_ratio"].get<double>(), 0.9);
  fs::remove_all(cwd);
}

// Camax probes count only for the same case: a search with another t_end reruns them all.
TEST(CliCamax, ProbesOfAnotherEndTimeAreNotReused) {
  const fs::path cwd = scratch("camax");
  const std::string search =
      "camax --quiet --size-ratio 1.1 --mesh 1 --bracket 0.05,0.1 --tol 0.4 --out probes ";
  auto cached = [&] {
    const auto j = nlohmann::json::parse(slurp(cwd / "probes" / "camax.json"));
    int n = 0;
    for (const auto& run : j["runs"]) n += run.value("cached", false);
    return std::pair{n, int(j["runs"].size())};
  };
  ASSERT_EQ(run_capsule(search + "--t-end 10", cwd).status, 0);
  const auto first = cached();
  EXPECT_EQ(first.first, 0);
  ASSERT_GT(first.second, 0);
  ASSERT_EQ(run_capsule(search + "--t-end 10", cwd).status, 0);
  EXPECT_EQ(cached().first, first.second);  // the same search: every probe reused
  ASSERT_EQ(run_capsule(search + "--t-end 10.5", cwd).status, 0);
  EXPECT_EQ(cached().first, 0);  // another end time: none
  fs::remove_all(cwd);
}
