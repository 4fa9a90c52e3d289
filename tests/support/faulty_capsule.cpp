// The capsule program with a fault injected through the run's fault seam
// (common/run/fault_seam.hpp): a test harness, never installed.
//
//   faulty_capsule checkpoints=N ARGS...  ends itself with SIGKILL once N checkpoints are written
//   faulty_capsule renames=N ARGS...      ends itself with SIGKILL in the write phase of the
//                                         results, after N renames, between writing the next
//                                         temporary and renaming it
//   faulty_capsule stall=N ARGS...        from the N-th right-hand side or Jacobian of time
//                                         stepping on, sleeps 2 s before each: a run that
//                                         stalls (the driver's watchdog should end it)
//
// ARGS are those of `capsule` (run ...). The kill is the harness's: the product raises none.

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/run/fault_seam.hpp"
#include "compare/cli/program.hpp"

namespace {

[[noreturn]] void kill_self() {
  ::kill(::getpid(), SIGKILL);
  std::abort();
}

}  // namespace

int main(int argc, char** argv) {
  using capsule::common::FaultPoint;
  const std::string fault = argc > 1 ? argv[1] : "";
  const auto eq = fault.find('=');
  const std::string kind = fault.substr(0, eq);
  const int n = eq == std::string::npos ? -1 : std::atoi(fault.c_str() + eq + 1);
  if ((kind != "checkpoints" && kind != "renames" && kind != "stall") || n < 0) {
    std::fprintf(stderr, "usage: faulty_capsule checkpoints=N|renames=N|stall=N ARGS...\n");
    return 2;
  }
  int checkpoints = 0, renames = 0, evaluations = 0;
  bool writing = false;
  capsule::common::set_fault_hook([&](FaultPoint p) {
    if (kind == "checkpoints" && p == FaultPoint::CheckpointWritten && ++checkpoints >= n)
      kill_self();
    if (kind == "stall" && p == FaultPoint::Evaluation && ++evaluations >= n) ::sleep(2);
    if (kind != "renames") return;
    if (p == FaultPoint::WritingResults) writing = true;
    if (writing && p == FaultPoint::BeforeRename && renames++ == n) kill_self();
  });
  std::vector<char*> args{argv[0]};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  return capsule::compare::run_program(static_cast<int>(args.size()), args.data());
}
