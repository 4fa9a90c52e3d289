#include "common/run/interrupt.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>

namespace capsule::common {

namespace {

volatile sig_atomic_t g_signal = 0;
std::atomic<int> g_polling{0};
// The process groups of the children being waited for (a sweep runs up to 64 at once).
constexpr int kMaxChildren = 64;
std::atomic<pid_t> g_children[kMaxChildren];

void on_signal(int sig) {
  g_signal = sig;
  bool children = false;
  for (auto& c : g_children)
    if (const pid_t p = c.load(); p > 0) ::kill(-p, SIGTERM), children = true;
  if (!children && g_polling.load() == 0) {
    ::signal(sig, SIG_DFL);
    ::raise(sig);
  }
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

int interrupt_signal() {
  return g_signal;
}

InterruptPolling::InterruptPolling() {
  ++g_polling;
}
InterruptPolling::~InterruptPolling() {
  --g_polling;
}

int run_child(const std::string& command) {
  if (g_signal) return -1;
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::setpgid(0, 0);
    // The child takes the default dispositions back: its own handlers are its own business.
    ::signal(SIGINT, SIG_DFL), ::signal(SIGTERM, SIG_DFL);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: the group must exist before a signal may reach it
  int slot = -1;
  for (int i = 0; i < kMaxChildren && slot < 0; ++i) {
    pid_t free = 0;
    if (g_children[i].compare_exchange_strong(free, pid)) slot = i;
  }
  // A signal that came between the check above and the registration.
  if (g_signal) ::kill(-pid, SIGTERM);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (slot >= 0) g_children[slot].store(0);
  return status;
}

}  // namespace capsule::common
