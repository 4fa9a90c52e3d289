#pragma once
// The one seam through which tests inject faults into a run (STYLE rule 19). The product
// reports the points where a fault would matter most (a checkpoint just written, a file
// written but not yet renamed into place); by default nothing happens there. A test harness
// installs a hook and decides what to do (for instance end the process as a kill would), so
// the product's own paths carry no hidden flags and raise no signals.

#include <functional>

namespace capsule::common {

enum class FaultPoint {
  CheckpointWritten,  // after checkpoint.h5 and status.json are in place
  WritingResults,     // write_run begins: summary.json and the result files follow
  BeforeRename,       // a file's temporary is written and about to be renamed over it
  Evaluation,         // time stepping: a right-hand side or a Jacobian is about to be evaluated
};

/// Installs `hook` (an empty function removes it); for test harnesses only.
void set_fault_hook(std::function<void(FaultPoint)> hook);

/// Calls the hook, if one is installed.
void reach(FaultPoint point);

}  // namespace capsule::common
