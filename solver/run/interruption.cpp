#include "interruption.hpp"

#include <csignal>
#include <signal.h>

namespace millsim::run {

namespace {

volatile std::sig_atomic_t requested_signal = 0;

// Async-signal-safe: it only stores the number.
extern "C" void request_stop(int signal) { requested_signal = signal; }

constexpr int caught[] = {SIGINT, SIGTERM};
struct sigaction previous[2];

}  // namespace

InterruptionGuard::InterruptionGuard()
{
  requested_signal = 0;
  struct sigaction action = {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // the second signal finds the default action again
  for (int k = 0; k < 2; ++k) sigaction(caught[k], &action, &previous[k]);
}

InterruptionGuard::~InterruptionGuard()
{
  for (int k = 0; k < 2; ++k) sigaction(caught[k], &previous[k], nullptr);
}

int InterruptionGuard::requested() { return requested_signal; }

const char* signal_name(int signal) { return signal == SIGINT ? "SIGINT" : "SIGTERM"; }

}  // namespace millsim::run
