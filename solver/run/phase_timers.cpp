#include "phase_timers.hpp"

#include "kernels/types.hpp"

#include <cstdio>

namespace millsim::run {

PhaseTimers::Scope::Scope(PhaseTimers& timers, std::string phase)
    : timers_(timers), phase_(std::move(phase)), start_(std::chrono::steady_clock::now())
{
}

PhaseTimers::Scope::~Scope()
{
  Kokkos::fence();
  timers_.add(phase_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
}

void PhaseTimers::add(const std::string& phase, double seconds)
{
  for (auto& [name, total] : phases_)
    if (name == phase) {
      total += seconds;
      return;
    }
  phases_.emplace_back(phase, seconds);
}

void PhaseTimers::print_table(std::ostream& out, double wall_time) const
{
  char line[128];
  out << "phase                 time [s]   share\n";
  for (const auto& [name, seconds] : phases_) {
    std::snprintf(line, sizeof line, "%-18s %11.3f  %5.1f%%\n", name.c_str(), seconds, wall_time > 0 ? 100 * seconds / wall_time : 0.0);
    out << line;
  }
  std::snprintf(line, sizeof line, "%-18s %11.3f\n", "wall time", wall_time);
  out << line;
}

}  // namespace millsim::run
