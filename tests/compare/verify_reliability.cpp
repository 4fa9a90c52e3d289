// What a user types never destroys data, hangs or answers wrongly with exit 0 (issue 29):
// output folders of another kind are refused, signals stop a sweep and its cases (no orphan),
// damaged and inconsistent databases are refused with the file and line, a case cut short
// runs again. Each test names the command that failed before.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using capsule::testing::capsule_status;
using capsule::testing::slurp;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = capsule::testing::scratch_path("capsule_reliability", name);
  fs::create_directories(p);
  return p;
}

// stderr of `capsule ARGS` and its exit status.
std::string capsule_stderr(const std::string& args, int& status) {
  const std::string cmd = std::string(CAPSULE_BINARY) + " " + args + " 2>&1 >/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  status = WEXITSTATUS(::pclose(p));
  return out;
}

// `capsule ARGS` started in the background; its pid.
pid_t start(const std::string& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string cmd = "exec " + std::string(CAPSULE_BINARY) + " " + args + " >/dev/null 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

int wait_status(pid_t pid) {
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

// Whether any process has `needle` in its command line.
bool process_with(const std::string& needle) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = slurp(e.path() / "cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(needle) != std::string::npos && name != std::to_string(::getpid())) return true;
  }
  return false;
}

void wait_for(const fs::path& p, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!fs::exists(p) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

const fs::path kCircle = fs::path(CAPSULE_DATA_DIR) / "circle_pore" / "database.csv";
const fs::path kSquare = fs::path(CAPSULE_DATA_DIR) / "square_pore" / "database.csv";

// The circular-pore database with its line `line` (1: the header) edited by `edit`.
fs::path edited_database(const fs::path& dir, const std::string& name, int line,
                         const std::function<std::string(const std::string&)>& edit,
                         bool append = false) {
  std::ifstream in(kCircle);
  std::ofstream out(dir / name);
  std::string l, last;
  for (int n = 1; std::getline(in, l); ++n) {
    out << (n == line && !append ? edit(l) : l) << '\n';
    if (n == line) last = l;
  }
  if (append) out << edit(last) << '\n';
  return dir / name;
}

}  // namespace

// `sweep --out` into a copy of data/circle_pore (no sweep.json) replaced 136 rows by 1.
TEST(OutputFolder, ASweepRefusesADatabaseFolderItDidNotMakeAndAFolderOfAnotherKind) {
  const fs::path dir = scratch("out");
  fs::copy(kCircle.parent_path(), dir / "copy");
  const std::string before = slurp(dir / "copy" / "database.csv");
  int status = 0;
  const std::string err = capsule_stderr(
      "sweep --quiet --mesh 1 --size-ratios 0.9 --ca 0.05 --out " + (dir / "copy").string(),
      status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(err.find("allowed: a new or empty folder, or a sweep folder"), std::string::npos)
      << err;
  EXPECT_EQ(slurp(dir / "copy" / "database.csv"), before);
  EXPECT_FALSE(fs::exists(dir / "copy" / "sweep.json"));
  // A run folder is not a sweep folder, nor a folder of the user's a run folder.
  fs::create_directories(dir / "run");
  std::ofstream(dir / "run" / "case.toml") << "mesh = 1\n";
  EXPECT_EQ(capsule_status("sweep --quiet --mesh 1 --size-ratios 0.9 --ca 0.05 --out " +
                           (dir / "run").string()),
            2);
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "notes.txt") << "mine\n";
  EXPECT_EQ(capsule_status("run --quiet --mesh 1 --t-end 0.1 --out " + (dir / "mine").string()), 2);
  EXPECT_EQ(capsule_status("compare --quiet --out " + (dir / "mine").string()), 2);
  EXPECT_EQ(slurp(dir / "mine" / "notes.txt"), "mine\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "mine"), fs::directory_iterator{}), 1);
  // A dangling symbolic link exited 1 with a raw file-system error.
  fs::create_symlink(dir / "nowhere" / "x", dir / "dangling");
  const std::string link =
      capsule_stderr("compare --quiet --out " + (dir / "dangling").string(), status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(link.find("symbolic link"), std::string::npos) << link;
  fs::remove_all(dir);
}

// SIGTERM to `capsule sweep` left its `capsule run` child computing; SIGINT was ignored.
TEST(Signals, ASweepStopsItsCasesAndExitsOneHundredFortyThreeOrThirty) {
  const fs::path dir = scratch("signals");
  for (const auto& [sig, code] : {std::pair{SIGTERM, 143}, std::pair{SIGINT, 130}}) {
    const fs::path out = dir / std::to_string(sig);
    const pid_t sweep = start(
        "sweep --quiet --mesh 3 --size-ratios 0.9,1 --ca 0.05 --jobs 1 "
        "--out " +
        out.string());
    wait_for(out / "cases" / "a0.9_ca0.05" / "partial" / "history.csv", 30);
    ASSERT_TRUE(fs::exists(out / "cases" / "a0.9_ca0.05" / "partial" / "history.csv"));
    ::kill(sweep, sig);
    EXPECT_EQ(wait_status(sweep), code);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_FALSE(process_with(out.string())) << "an orphan still runs a case of " << out;
    EXPECT_FALSE(fs::exists(out / "cases" / "a1_ca0.05" / "run.log")) << "a new case started";
  }
  fs::remove_all(dir);
}

// SIGINT to `capsule run` between checkpoints: 130, the checkpoint and live files stay, and
// --resume finishes the run.
TEST(Signals, AnInterruptedRunKeepsItsCheckpointAndResumes) {
  const fs::path dir = scratch("run");
  const fs::path out = dir / "r";
  const pid_t run = start("run --quiet --mesh 4 --restart-steps 20 --out " + out.string());
  wait_for(out / "checkpoint.h5", 60);
  ASSERT_TRUE(fs::exists(out / "checkpoint.h5"));
  ::kill(run, SIGINT);
  EXPECT_EQ(wait_status(run), 130);
  EXPECT_TRUE(fs::exists(out / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_NE(slurp(out / "status.json").find("\"interrupted\""), std::string::npos);
  EXPECT_EQ(capsule_status("run --quiet --resume " + out.string()), 0);
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  fs::remove_all(dir);
}

// A text cell gave "stod is not allowed"; duplicate rows gave Boost's "Abscissas must be
// listed..." after fig11_square.csv and fig12.csv were overwritten; truncated rows, NaN and
// negative metrics and mixed scenes were used or dropped without a word.
TEST(Databases, AreRefusedWithTheFileAndLineBeforeAnythingIsWritten) {
  const fs::path dir = scratch("db");
  const auto row2 = [](const std::string& from, const std::string& to) {
    return [from, to](const std::string& l) {
      std::string s = l;
      s.replace(s.find(from), from.size(), to);
      return s;
    };
  };
  struct Bad {
    fs::path file;
    std::string says;
  };
  const Bad bad[] = {
      {edited_database(dir, "text.csv", 2, row2(",1.3371586440116705,", ",abc,")),
       "line 2: column length"},
      {edited_database(dir, "nan.csv", 2, row2(",1.3371586440116705,", ",nan,")),
       "line 2: column length"},
      {edited_database(dir, "negative.csv", 2, row2(",1.3371586440116705,", ",-1.3,")),
       "line 2: column length"},
      {edited_database(dir, "truncated.csv", 2,
                       [](const std::string& l) { return l.substr(0, 40); }),
       "line 2:"},
      {edited_database(
           dir, "duplicate.csv", 2, [](const std::string& l) { return l; }, true),
       "again (first at line 2)"},
      {edited_database(
           dir, "mixed.csv", 2,
           [](const std::string& l) {
             std::string s = l;
             s.replace(0, 3, "0.71");
             s.replace(s.find(",circle,"), 8, ",square,");
             return s;
           },
           true),
       "a database holds one scene"},
      {dir, "is a folder"},
  };
  for (const Bad& b : bad) {
    int status = 0;
    const std::string err = capsule_stderr(
        "infer --database " + b.file.string() + " --length 2.5 --apparent-size 1.05", status);
    EXPECT_EQ(status, 2) << b.file;
    EXPECT_NE(err.find(b.says), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
  // compare --databases refuses before it writes: the figures of an earlier call stay.
  const fs::path out = dir / "figures";
  fs::create_directories(out);
  std::ofstream(out / "databases.json") << "{}\n";
  std::ofstream(out / "fig12.csv") << "earlier\n";
  EXPECT_EQ(capsule_status("compare --quiet --databases " + kSquare.string() + "," +
                           (dir / "duplicate.csv").string() + " --out " + out.string()),
            2);
  EXPECT_EQ(slurp(out / "fig12.csv"), "earlier\n");
  fs::remove_all(dir);
}

// A sweep still short of a/ell 1 charts no slug: the paper's "parachute for all Ca when
// a/ell <= 0.95-0.97" is bounded from below only, and must get no verdict (it said "no", with a
// slug "from a/ell = inf"); the whole database still says where its slugs begin.
TEST(CompareDatabases, AStatementThePartialDatabaseCannotDecideHasNoVerdict) {
  const fs::path dir = scratch("partial");
  std::ifstream in(kSquare);
  std::ofstream part(dir / "database.csv");
  std::string line;
  std::getline(in, line);
  part << line << '\n';
  while (std::getline(in, line))
    if (std::stod(line.substr(0, line.find(','))) <= 0.9) part << line << '\n';
  part.close();
  const auto parachute_line = [&](const fs::path& square) {
    const fs::path out = dir / square.parent_path().filename();
    EXPECT_EQ(capsule_status("compare --quiet --databases " + square.string() + "," +
                             kCircle.string() + " --size-ratio 0.8 --out " + out.string()),
              0);
    const std::string md = slurp(out / "statements.md");
    const std::size_t at = md.find("parachute for all Ca");
    return at == std::string::npos ? std::string() : md.substr(at, md.find('\n', at) - at);
  };
  const std::string partial = parachute_line(dir / "database.csv");
  EXPECT_NE(partial.find("no slug charted"), std::string::npos) << partial;
  EXPECT_EQ(partial.substr(partial.size() - 5), "| - |") << partial;
  const std::string whole = parachute_line(kSquare);
  EXPECT_NE(whole.find("a slug at some Ca from a/ell = 0.95"), std::string::npos) << whole;
  EXPECT_EQ(whole.substr(whole.size() - 6), "| no |") << whole;
  fs::remove_all(dir);
}

// A case folder with a truncated summary.json made `sweep --collect` fail with nlohmann's
// "cannot use value() with null", and the sweep could not resume; a case being run by a
// second sweep was reported failed_or_interrupted.
TEST(Sweep, ACaseCutShortRunsAgainAndACaseBeingRunIsReportedRunning) {
  const fs::path out = scratch("sweep") / "s";
  const std::string base =
      "sweep --quiet --mesh 1 --size-ratios 0.9 --ca 0.05,0.02 --out " + out.string();
  ASSERT_EQ(capsule_status(base), 0);
  const fs::path cut = out / "cases" / "a0.9_ca0.05" / "summary.json";
  const std::string whole = slurp(cut);
  std::ofstream(cut) << whole.substr(0, whole.size() / 2);
  EXPECT_EQ(capsule_status("sweep --collect --quiet --out " + out.string()), 0);
  EXPECT_NE(slurp(out / "status.csv").find("a0.9_ca0.05,0.9,0.05,failed_or_interrupted"),
            std::string::npos)
      << slurp(out / "status.csv");
  ASSERT_EQ(capsule_status(base), 0);
  EXPECT_NO_THROW((void)nlohmann::json::parse(slurp(cut)));
  EXPECT_NE(slurp(out / "status.csv").find("a0.9_ca0.05,0.9,0.05,finished"), std::string::npos);

  // A case whose lock another process holds is being run.
  const fs::path other = out / "cases" / "a0.9_ca0.02";
  fs::remove(other / "summary.json");
  const int fd = ::open((other / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_EQ(capsule_status("sweep --collect --quiet --out " + out.string()), 0);
  EXPECT_NE(slurp(out / "status.csv").find("a0.9_ca0.02,0.9,0.02,queued_or_running"),
            std::string::npos)
      << slurp(out / "status.csv");
  ::close(fd);
  fs::remove_all(out.parent_path());
}

// Issue 30 item 5: the paper's own section-4.4 inputs, typed without error options, were
// refused ("no_solution ... misses them by 6.0 standard errors": no measurement error at
// all). Without them infer assumes a pixel (0.02 ell) for L, half one for a_app and 1 % for
// the velocity, says so, and answers; the small capsule meets the paper's 0.08 N/m.
TEST(Infer, TheSection44InputsWithoutErrorOptionsAnswerAndSayWhatWasAssumed) {
  const capsule::testing::CsvTable t =
      capsule::testing::read_reference_table("section44_capsules.csv");
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const std::string name = t.text("capsule", i);
    const double velocity = t.number("velocity_mm_s", i) * 1e-3;
    const std::string cmd = std::string(CAPSULE_BINARY) + " infer --json --pore square --length " +
                            t.text("length", i) + " --apparent-size " +
                            t.text("apparent_size_ratio", i) + " --velocity " +
                            std::to_string(velocity) + " --viscosity 1 2>/dev/null";
    FILE* p = ::popen(cmd.c_str(), "r");
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    EXPECT_EQ(WEXITSTATUS(::pclose(p)), 0) << name << ": " << out;
    const nlohmann::json j = nlohmann::json::parse(out);
    ASSERT_EQ(j["status"], "ok") << name << ": " << j["message"];
    const nlohmann::json& a = j["assumed_errors"];
    EXPECT_DOUBLE_EQ(a["--length-error"].get<double>(), 0.02) << name;
    EXPECT_DOUBLE_EQ(a["--apparent-size-error"].get<double>(), 0.01) << name;
    EXPECT_NEAR(a["--velocity-error"].get<double>(), 0.01 * velocity, 1e-12) << name;
    EXPECT_FALSE(a.contains("--viscosity-error")) << name;  // mu is the user's, taken as exact
    const double g = j["shear_modulus"]["value"], e = j["shear_modulus"]["error"];
    EXPECT_NEAR(g, t.number("g_s_N_m", i), 2 * e) << name;
    if (name == "small") {
      EXPECT_NEAR(g, t.number("g_s_N_m", i), 0.01);
    }
  }
}
