// Every signal whose default action ends the process (SIGINT, SIGTERM, SIGPIPE, SIGXFSZ, ...):
// remove the registered temporaries and exit (see include/dlap/support/interrupt.h).
#include "dlap/support/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace dlap {
namespace {

constexpr int max_slots = 64;
constexpr std::size_t max_path = 4096;

enum Slot_state : int { free_slot = 0, filling = 1, active = 2 };

struct Slot {
  std::atomic<int> state{free_slot};
  char path[max_path];
};

// Static storage: never freed, so the handler never reads freed memory.
Slot slots[max_slots];
std::atomic<bool> installed{false};

// Sections during which a signal only records itself (Interruption_deferral); the last one to
// end, or the handler when none is open, removes the temporaries and exits. Both orders of a
// section's end and a signal reach the exit: the handler stores the signal before it reads the
// count, the section lowers the count before it reads the signal.
std::atomic<int> open_deferrals{0};
std::atomic<int> deferred_signal{0};

[[noreturn]] void remove_temporaries_and_exit(int signal_number) {
  for (Slot& s : slots)
    if (s.state.load(std::memory_order_acquire) == active) ::unlink(s.path);
  ::_exit(128 + signal_number);
}

extern "C" void on_interrupt(int signal_number) {
  deferred_signal.store(signal_number);
  if (open_deferrals.load() == 0) remove_temporaries_and_exit(signal_number);
}

// The signals whose default action ends the process, other than SIGKILL and SIGSTOP (which no
// handler sees) and the faults (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT: a core is worth more).
constexpr int handled_signals[] = {SIGINT,  SIGTERM, SIGHUP,  SIGQUIT,   SIGUSR1, SIGUSR2,
                                   SIGPIPE, SIGALRM, SIGXCPU, SIGVTALRM, SIGPROF, SIGXFSZ};

}  // namespace

void install_interrupt_handlers() {
  if (installed.exchange(true)) return;
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = &on_interrupt;
  action.sa_flags = SA_RESTART;  // a deferred signal returns: the call it interrupted goes on
  sigemptyset(&action.sa_mask);
  // A second signal while the first is handled waits: the clean-up finishes once.
  for (int s : handled_signals) sigaddset(&action.sa_mask, s);
  for (int s : handled_signals) {
    struct sigaction previous;
    // Keep "ignored" (e.g. a background job started with nohup): do not override it.
    if (::sigaction(s, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN) continue;
    ::sigaction(s, &action, nullptr);
  }
}

Temporary_file_guard::Temporary_file_guard(const std::string& path) {
  if (path.empty() || path.size() >= max_path) return;
  for (int i = 0; i < max_slots; ++i) {
    int expected = free_slot;
    if (slots[i].state.compare_exchange_strong(expected, filling, std::memory_order_acq_rel)) {
      std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
      slots[i].state.store(active, std::memory_order_release);
      slot_ = i;
      return;
    }
  }
}

Temporary_file_guard::~Temporary_file_guard() {
  if (slot_ >= 0) slots[slot_].state.store(free_slot, std::memory_order_release);
}

Interruption_deferral::Interruption_deferral() { open_deferrals.fetch_add(1); }

Interruption_deferral::~Interruption_deferral() {
  if (open_deferrals.fetch_sub(1) == 1) {
    const int signal_number = deferred_signal.load();
    if (signal_number != 0) remove_temporaries_and_exit(signal_number);
  }
}

int registered_temporary_count() {
  int n = 0;
  for (const Slot& s : slots) n += s.state.load(std::memory_order_acquire) == active;
  return n;
}

}  // namespace dlap
