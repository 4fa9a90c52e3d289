// The command-line contract of DESIGN section 9: invalid input exits with status 2 and
// one line on stderr naming the parameter and the allowed range, and writes nothing.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Result {
  int status;
  std::string err;
};

Result capsule(const std::string& args) {
  const fs::path err = fs::temp_directory_path() / ("capsule_cli_" + std::to_string(::getpid()));
  const std::string cmd =
      std::string(CAPSULE_BINARY) + " " + args + " >/dev/null 2>" + err.string();
  const int raw = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(err);
  return {WEXITSTATUS(raw), ss.str()};
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

class BadInput : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(BadInput, ExitsWithTwoOneLineNothingWritten) {
  const auto& [args, parameter] = GetParam();
  const fs::path out =
      fs::temp_directory_path() / ("capsule_cli_out_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const Result r = capsule("run --quiet --out " + out.string() + " " + args);
  EXPECT_EQ(r.status, 2) << args << ": " << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(parameter), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("allowed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << args;
}

INSTANTIATE_TEST_SUITE_P(
    Cli, BadInput,
    ::testing::Values(
        std::pair{"--ca -1", "--ca"}, std::pair{"--ca 0", "--ca"}, std::pair{"--ca nan", "--ca"},
        std::pair{"--ca abc", "--ca"}, std::pair{"--ca inf", "--ca"},
        std::pair{"--size-ratio 0", "--size-ratio"}, std::pair{"--size-ratio -0.5", "--size-ratio"},
        std::pair{"--size-ratio x1", "--size-ratio"}, std::pair{"--model fluid", "--model"},
        std::pair{"--pore square", "--pore"}, std::pair{"--pore hexagon", "--pore"},
        std::pair{"--law hooke", "--law"}, std::pair{"--membrane wrinkly", "--membrane"},
        std::pair{"--scene shear", "--scene"}, std::pair{"--scene bend", "--scene"},
        std::pair{"--mesh 0", "--mesh"}, std::pair{"--mesh 6", "--mesh"},
        std::pair{"--mesh 2.5", "--mesh"}, std::pair{"--dt -1", "--dt"},
        std::pair{"--t-end 0", "--t-end"}, std::pair{"--model 3d --wall-mesh 0.01", "--wall-mesh"},
        std::pair{"--model 3d --mesh 7", "--mesh"},
        std::pair{"--steady --scene entrance", "--scene"}, std::pair{"--steady --dt 0.01", "--dt"},
        std::pair{"--resume /nonexistent_capsule_run", "--resume"}));

TEST(Cli, CompareAndPlotRefuseBadInput) {
  for (const char* args :
       {"compare --quiet --ca -1",
        "compare --quiet --mesh 9",
        "compare --quiet --chart --ca 0.01,x",
        "compare --quiet --chart --jobs 0",
        "plot /nonexistent_capsule_folder",
        "compare --camax --levels 0 --out /proc/x",
        "compare --camax --size-ratios 0.9,2 --out /proc/x",
        "compare --camax --tol 0.7",
        "camax --bracket 0.05 --out /proc/x",
        "camax --bracket 0.06,0.05 --out /proc/x",
        "study stiffness --out /proc/x",
        "study film --out /proc/x",
        "camax --steady --out /proc/x",
        "compare --pores circle --out /proc/x",
        "compare --pores circle,square --chart --out /proc/x",
        "compare --pores circle,square --jobs 2 --out /proc/x",
        "compare --databases /nonexistent_capsule_db --out /proc/x",
        "compare --databases /nonexistent_capsule_a,/nonexistent_capsule_b --out /proc/x",
        "compare --databases a,b --chart --out /proc/x",
        "compare --databases a,b --mesh 2 --out /proc/x"}) {
    const Result r = capsule(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("allowed"), std::string::npos) << r.err;
  }
}

TEST(Cli, UnwritableOutputFolder) {
  const Result r = capsule("run --quiet --out /proc/capsule_cannot_write_here");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

TEST(Cli, ExistingRunIsNotOverwrittenByBadInput) {
  const fs::path out =
      fs::temp_directory_path() / ("capsule_cli_keep_" + std::to_string(::getpid()));
  fs::create_directories(out);
  { std::ofstream(out / "summary.json") << "{\"keep\": true}\n"; }
  EXPECT_EQ(capsule("run --quiet --ca -3 --out " + out.string()).status, 2);
  std::ifstream in(out / "summary.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "{\"keep\": true}\n");
  fs::remove_all(out);
}

TEST(Cli, UnknownOptionAndHelp) {
  EXPECT_EQ(capsule("run --frobnicate 3").status, 2);
  EXPECT_EQ(capsule("--help").status, 0);
  EXPECT_EQ(capsule("run --help").status, 0);
}

TEST(Cli, CamaxRejectsBadTolerance) {
  const Result r = capsule("camax --tol 0 --quiet");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--tol"), std::string::npos);
}

TEST(Cli, SweepRefusesBadInputAndWritesNothing) {
  const fs::path out =
      fs::temp_directory_path() / ("capsule_cli_sweep_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string o = " --out " + out.string();
  for (const std::string& args :
       {std::string("sweep --size-ratios 0.9 --ca 0.05"), "sweep --size-ratios 0.9,2 --ca 0.05" + o,
        "sweep --size-ratios 0.9 --ca 0.05,0.05" + o, "sweep --size-ratios 0.9 --ca 0.05,x" + o,
        "sweep --size-ratios 0.9 --ca 0.05 --jobs 0" + o,
        "sweep --size-ratios 0.9 --ca 0.05 --slurm --jobs 2" + o,
        "sweep --size-ratios 0.9 --ca 0.05 --no-submit" + o, "sweep --ca 0.05" + o,
        "sweep --size-ratios 0.9" + o, "sweep --collect" + o, "sweep --collect --mesh 2" + o,
        "sweep --model axisym --pore square --size-ratios 0.9 --ca 0.05" + o,
        "sweep --run-case " + out.string()}) {
    const Result r = capsule(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("allowed"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

TEST(Cli, InferRefusesBadInput) {
  const std::string m = " --length 1.7 --apparent-size 0.85";
  for (const std::string& args : std::vector<std::string>{
           "infer --length 1.7", "infer --apparent-size 0.85", "infer --pore hexagon" + m,
           "infer --length -1 --apparent-size 0.85", "infer --length 1.7 --apparent-size 2",
           "infer --length 1.7 --apparent-size x", "infer" + m + " --length-error 1.7",
           "infer --apparent-size 0.85 --length-error 0.1", "infer" + m + " --velocity 0.0066",
           "infer" + m + " --viscosity 1",
           "infer" + m +
               " --velocity 0.0066 --viscosity 1 --mean-velocity 0.005 --velocity-ratio 1.3",
           "infer" + m + " --viscosity 1 --mean-velocity 0.005", "infer --pore square --mesh 2" + m,
           "infer --pore circle --mesh 0" + m, "infer --database /nonexistent/database.csv" + m,
           // Issue 29: a derived v_O / V of 1e302 was dropped and answered G_s = 0 with exit 0;
           // a repeated option gave CLI11's "At Most 1 required but received 2"; L_a > L gave
           // ill_posed with the advice to measure L_a.
           "infer --length 2.5 --apparent-size 1.05 --velocity 99 --viscosity 1 "
           "--mean-velocity 1e-300",
           "infer --length 2 --length 3 --apparent-size 1", "infer" + m + " --axial-length 1.8"}) {
    const Result r = capsule(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("allowed"), std::string::npos) << r.err;
  }
}
