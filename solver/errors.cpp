#include "errors.hpp"

#include <sstream>

namespace millsim {

std::string InputIssue::message() const
{
  std::string text = file;
  if (line > 0) text += ":" + std::to_string(line);
  if (key.empty()) return text + ": " + problem;
  text += ": " + key;
  text += value.empty() ? " is missing" : " = " + value;
  return text + ": " + problem;
}

namespace {
std::string join_messages(const std::vector<InputIssue>& issues)
{
  std::string text;
  for (const auto& issue : issues) text += (text.empty() ? "" : "\n") + issue.message();
  return text;
}
}  // namespace

InputError::InputError(std::vector<InputIssue> issues) : std::runtime_error(join_messages(issues)), issues_(std::move(issues)) {}

InputError::InputError(InputIssue issue) : InputError(std::vector<InputIssue>{std::move(issue)}) {}

namespace {
std::string simulation_message(long long step, double time, const std::string& entity, const std::string& cause)
{
  std::ostringstream text;
  text.precision(9);
  text << "numerical failure at step " << step << ", t = " << time << " s, " << entity << ": " << cause;
  return text.str();
}
}  // namespace

SimulationError::SimulationError(long long step, double time, std::string entity, std::string cause)
    : std::runtime_error(simulation_message(step, time, entity, cause)),
      step_(step),
      time_(time),
      entity_(std::move(entity)),
      cause_(std::move(cause))
{
}

}  // namespace millsim
