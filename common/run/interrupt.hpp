#pragma once
// SIGINT and SIGTERM for the long commands. The first signal stops what is running: the child
// processes a command waits for (a sweep's cases) get SIGTERM, a time-stepping run stops at
// its next right-hand side with its checkpoint in place; the command then prints one line and
// exits 128 + the signal (130, 143). Where nothing polls for it (a steady solve), the signal
// ends the process as it would without a handler.

#include <string>

namespace capsule::common {

/// Installs the handlers (once, from the program's main).
void install_interrupt_handlers();

/// The signal received (SIGINT or SIGTERM), or 0.
int interrupt_signal();

/// While one exists, a signal only sets interrupt_signal() (the scope polls it and stops
/// itself); without one, a signal with no child process to stop ends the process at once.
class InterruptPolling {
 public:
  InterruptPolling();
  ~InterruptPolling();
  InterruptPolling(const InterruptPolling&) = delete;
  InterruptPolling& operator=(const InterruptPolling&) = delete;
};

/// Runs `/bin/sh -c command` in a process group of its own and waits for it: a signal to the
/// command sends the group SIGTERM (the shell, prlimit and `capsule run` alike), so none is
/// left computing as an orphan. Returns the wait status, as std::system does; -1 when it
/// could not start or an interrupt came first.
int run_child(const std::string& command);

}  // namespace capsule::common
