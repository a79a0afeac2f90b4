/// \file
/// Interruption (SIGINT, SIGTERM, SIGHUP, SIGQUIT, and every other signal whose default action
/// ends the process: SIGUSR1/2, SIGPIPE, SIGALRM, SIGXCPU, SIGXFSZ, SIGVTALRM, SIGPROF) without
/// partial output files.
///
/// Output files are written to a temporary next to the target and renamed at the end
/// (write_atomically in dlap/io/mesh_output.h). While a temporary exists it is registered here;
/// the handler installed by install_interrupt_handlers() removes every registered temporary
/// and ends the process with exit status 128 + the signal number (130 for SIGINT, 143 for
/// SIGTERM, 129 for SIGHUP, 131 for SIGQUIT, 141 for SIGPIPE, 153 for SIGXFSZ), as a shell
/// reports a process killed by that signal. So an interrupted run leaves neither the output file
/// nor a temporary. SIGKILL cannot be handled: its temporary (FILE.tmpXXXXXX) stays. The faults
/// (SIGSEGV, SIGABRT, ...) keep their default action and core dump.
///
/// The registry is a fixed table in static storage, written with atomics only, so that the
/// handler (which may run on any thread, at any moment) only reads it and calls unlink() and
/// _exit(), both async-signal-safe.
#ifndef DLAP_INTERRUPT_H
#define DLAP_INTERRUPT_H

#include <string>

namespace dlap {

/// Installs the handlers of the signals above (idempotent; a signal that is ignored when they
/// are installed, e.g. SIGHUP under nohup or SIGPIPE in some shells, stays ignored). The dlap tool calls it first thing.
/// A library user that wants the same behaviour calls it too; without it, signals keep their
/// default action (the process dies and a temporary may be left behind).
void install_interrupt_handlers();

/// Registers `path` as a temporary to delete on interruption while the guard lives.
/// Paths longer than 4095 bytes, or more than 64 temporaries at once, are not registered
/// (they are still removed on errors by write_atomically, only not on a signal).
class Temporary_file_guard {
 public:
  /// Registers `path` (if it fits in the registry).
  explicit Temporary_file_guard(const std::string& path);
  ~Temporary_file_guard();
  Temporary_file_guard(const Temporary_file_guard&) = delete;
  Temporary_file_guard& operator=(const Temporary_file_guard&) = delete;
  /// Whether the path is in the registry.
  bool registered() const { return slot_ >= 0; }

 private:
  int slot_ = -1;
};

/// While one lives, a signal handled by install_interrupt_handlers() does not end the process
/// at once: it takes effect (temporaries removed, exit 128 + signal) when the last one ends.
/// For steps that must not be cut in two, such as creating a temporary and registering it, or
/// renaming several outputs (the handler may run on any thread, so blocking the signals on the
/// calling thread would not do). Keep them short.
class Interruption_deferral {
 public:
  Interruption_deferral();
  ~Interruption_deferral();
  Interruption_deferral(const Interruption_deferral&) = delete;
  Interruption_deferral& operator=(const Interruption_deferral&) = delete;
};

/// Number of temporaries registered now (for tests).
int registered_temporary_count();

}  // namespace dlap

#endif
