#pragma once
// Wall-clock time per phase of a run (setup, dem, diagnostics, output, ...),
// printed as a table at the end and written into summary.json.

#include <chrono>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace millsim::run {

class PhaseTimers {
public:
  class Scope {
  public:
    Scope(PhaseTimers& timers, std::string phase);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

  private:
    PhaseTimers& timers_;
    std::string phase_;
    std::chrono::steady_clock::time_point start_;
  };

  // Device work is asynchronous: a scope fences the execution space on exit
  // so the time lands in the phase that launched the work.
  Scope measure(std::string phase) { return Scope(*this, std::move(phase)); }
  void add(const std::string& phase, double seconds);
  const std::vector<std::pair<std::string, double>>& phases() const { return phases_; }
  void print_table(std::ostream& out, double wall_time) const;

private:
  std::vector<std::pair<std::string, double>> phases_;  // in first-use order
};

}  // namespace millsim::run
