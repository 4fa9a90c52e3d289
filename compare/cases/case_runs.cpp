#include "compare/cases/case_runs.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>

#include "common/run/interrupt.hpp"
#include "compare/cases/case_file.hpp"
#include "compare/cases/results.hpp"
#include "compare/cases/scene_text.hpp"

namespace capsule::compare {

namespace fs = std::filesystem;

namespace {

enum class Attempt { Finished, Failed, Busy };

// Held while this process runs the folder's case: two sweeps (or a sweep and a Slurm task)
// on one folder never run the same case at once. flock is released when the holder exits,
// killed or not, so an interrupted runner leaves no stale lock.
class CaseLock {
 public:
  explicit CaseLock(const fs::path& dir)
      : fd_(::open((dir / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {}
  ~CaseLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  CaseLock(const CaseLock&) = delete;
  CaseLock& operator=(const CaseLock&) = delete;
  bool acquired() const { return fd_ >= 0 && ::flock(fd_, LOCK_EX | LOCK_NB) == 0; }

 private:
  int fd_;
};

// The folder's run: partial/ of an interrupted attempt is removed first (under the lock, so
// never another live run's), so the run needs no --overwrite.
Attempt run_in(const std::string& program, const fs::path& dir, double cpu_limit = 0,
               const fs::path& first_guess = {}) {
  const CaseLock lock(dir);
  if (!lock.acquired()) return Attempt::Busy;
  if (has_summary(dir)) return Attempt::Finished;  // finished meanwhile
  fs::remove_all(dir / "partial");
  const std::string limit =
      cpu_limit > 0 ? "prlimit --cpu=" + std::to_string(std::lround(cpu_limit)) + " " : "";
  const std::string cmd =
      limit + shell_quoted(program) + " run --quiet --case " +
      shell_quoted((dir / "input.toml").string()) + " --out " +
      shell_quoted((dir / "partial").string()) +
      (first_guess.empty() ? std::string()
                           : " --first-guess " + shell_quoted(first_guess.string())) +
      " > " + shell_quoted((dir / "run.log").string()) + " 2>&1";
  const int status = common::run_child(cmd);
  const bool ok = status == 0 && fs::exists(dir / "partial" / "summary.json");
  if (ok) {
    for (const auto& e : fs::directory_iterator(dir / "partial"))
      fs::rename(e.path(), dir / e.path().filename());
    fs::remove(dir / "partial");
  }
  return ok ? Attempt::Finished : Attempt::Failed;
}

}  // namespace

bool run_case(const std::string& program, const CaseRun& c, bool quiet) {
  fs::create_directories(c.dir);
  common::Scene s = c.scene;
  s.quiet = true, s.out.clear();
  std::ofstream(c.dir / "input.toml") << case_toml(s, "a case of a chart or sweep");
  const Attempt a = run_in(program, c.dir, c.cpu_limit_seconds, c.first_guess);
  // One fprintf per line: stdio locks the stream, so lines from parallel cases stay whole.
  if (!quiet)
    std::fprintf(stderr, "%s: %s\n", c.label.c_str(),
                 a == Attempt::Finished       ? read_summary(c.dir).value("outcome", "?").c_str()
                 : a == Attempt::Busy         ? "left to the process already running it"
                 : common::interrupt_signal() ? "interrupted"
                                              : "failed (see run.log)");
  return a != Attempt::Failed;
}

bool run_case_folder(const std::string& program, const fs::path& dir) {
  RawScene raw;
  std::set<std::string> keys;
  if (!fs::is_regular_file(dir / "input.toml") || read_case_file(dir / "input.toml", raw, keys))
    throw InputError("sweep",
                     "--run-case: " + dir.string() +
                         " is not allowed; allowed: a case folder with a valid input.toml");
  switch (run_in(program, dir)) {
    case Attempt::Finished:
      return true;
    case Attempt::Busy:
      std::printf("%s: left to the process already running it\n", dir.string().c_str());
      return true;
    case Attempt::Failed:
      break;
  }
  return false;
}

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string foreign_case(const CaseRun& c) {
  const std::optional<common::Scene> found = folder_scene(c.dir);
  if (!found) return (c.dir / "case.toml").string() + " is missing or not valid";
  const std::string diff = scene_difference(*found, c.scene);
  return diff.empty() ? "" : c.dir.string() + " ran " + diff;
}

nlohmann::json read_summary(const fs::path& dir) {
  return read_json(dir / "summary.json");
}

bool has_summary(const fs::path& dir) {
  const nlohmann::json s = read_summary(dir);
  return s.is_object() && s.contains("outcome") && s["outcome"].is_string();
}

bool case_running(const fs::path& dir) {
  const int fd = ::open((dir / ".lock").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

}  // namespace capsule::compare
