#pragma once
// Ctrl-C (SIGINT) or SIGTERM during the time loop: the first one asks the
// loop to stop after the step it is in, with a last output of that step, so
// the run directory ends with the state the user stopped at and says so
// (summary.json "status": "interrupted"). The handlers are reset as they
// fire: a second signal ends the process at once, as it would have without
// them (the outputs are whole either way: every file is replaced atomically).

namespace millsim::run {

class InterruptionGuard {
public:
  InterruptionGuard();   // installs the handlers and clears any earlier request
  ~InterruptionGuard();  // puts the previous handlers back
  InterruptionGuard(const InterruptionGuard&) = delete;
  InterruptionGuard& operator=(const InterruptionGuard&) = delete;

  // The signal that asked the run to stop (SIGINT or SIGTERM), or 0.
  static int requested();
};

// "SIGINT" or "SIGTERM", the signals the guard catches.
const char* signal_name(int signal);

}  // namespace millsim::run
