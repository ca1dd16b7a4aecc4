#pragma once
// The two failures a user must be able to tell apart: bad input (exit 2, before
// any work) and a numerical failure detected during a run (exit 3).

#include <stdexcept>
#include <string>
#include <vector>

namespace millsim {

// One problem with the input, printed as one line:
//   FILE[:LINE]: KEY = VALUE: PROBLEM
//   FILE[:LINE]: KEY is missing: PROBLEM     (no value found)
//   FILE[:LINE]: PROBLEM                     (no key: unreadable file, TOML syntax)
struct InputIssue {
  std::string file;   // scene file, "--set" or "command line"
  int line = 0;       // 1-based, 0 when unknown
  std::string key;    // dotted key path, e.g. "materials.bead.density"
  std::string value;  // the value found as written in TOML, empty when missing
  std::string problem;  // e.g. "expected a number in [0, 0.5)"

  std::string message() const;
};

class InputError : public std::runtime_error {
public:
  explicit InputError(std::vector<InputIssue> issues);
  explicit InputError(InputIssue issue);
  const std::vector<InputIssue>& issues() const { return issues_; }

private:
  std::vector<InputIssue> issues_;
};

// A detected numerical failure: the step and time where it was found, the
// entity (e.g. "particle 17") and the cause (e.g. "non-finite velocity").
class SimulationError : public std::runtime_error {
public:
  SimulationError(long long step, double time, std::string entity, std::string cause);
  long long step() const { return step_; }
  double time() const { return time_; }
  const std::string& entity() const { return entity_; }
  const std::string& cause() const { return cause_; }

private:
  long long step_;
  double time_;
  std::string entity_;
  std::string cause_;
};

}  // namespace millsim
