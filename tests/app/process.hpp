#pragma once
// Runs the real millsim executable as a user would, capturing its exit
// status, stdout and stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace millsim::testing {

struct ProcessResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& path)
{
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::string shell_quote(const std::string& s)
{
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// `arguments` are passed to millsim as they are, each quoted; `environment`
// is prepended to the command (e.g. "OMP_NUM_THREADS=2").
inline ProcessResult run_millsim(const std::vector<std::string>& arguments, const std::string& environment = "")
{
  static int counter = 0;
  const auto base = std::filesystem::temp_directory_path() / ("millsim_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::string command = environment + " " + shell_quote(MILLSIM_EXECUTABLE);
  for (const auto& a : arguments) command += " " + shell_quote(a);
  command += " >" + shell_quote(base.string() + ".out") + " 2>" + shell_quote(base.string() + ".err") + " </dev/null";
  const int status = std::system(command.c_str());
  ProcessResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = slurp(base.string() + ".out");
  result.err = slurp(base.string() + ".err");
  std::filesystem::remove(base.string() + ".out");
  std::filesystem::remove(base.string() + ".err");
  return result;
}

inline std::filesystem::path scratch_directory(const std::string& name)
{
  const auto dir = std::filesystem::temp_directory_path() / ("millsim_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path write_text(const std::filesystem::path& file, const std::string& text)
{
  std::ofstream(file) << text;
  return file;
}

// The path in results.h5 of a dataset of output `frame`, e.g.
// frame_dataset(3, "particles/position") = "frames/000003/particles/position".
inline std::string frame_dataset(std::size_t frame, const std::string& dataset)
{
  char index[24];
  std::snprintf(index, sizeof index, "%06zu", frame);
  return "frames/" + std::string(index) + "/" + dataset;
}

// Every row's value in one column of a run's timeseries.csv, the column
// named without its unit ("total_energy" for "total_energy [J]").
inline std::vector<double> timeseries_column(const std::filesystem::path& dir, const std::string& name)
{
  std::istringstream table(slurp(dir / "timeseries.csv"));
  std::string header, line, cell;
  std::getline(table, header);
  std::istringstream names(header);
  std::size_t column = 0;
  while (std::getline(names, cell, ',') && cell.rfind(name + " [", 0) != 0) ++column;
  if (cell.rfind(name + " [", 0) != 0) throw std::runtime_error("timeseries.csv has no column " + name);
  std::vector<double> values;
  while (std::getline(table, line)) {
    if (line.empty()) continue;
    std::istringstream row(line);
    for (std::size_t c = 0; c <= column; ++c) std::getline(row, cell, ',');
    values.push_back(std::stod(cell));
  }
  return values;
}

inline std::filesystem::path demo_scene() { return std::filesystem::path(MILLSIM_SOURCE_DIR) / "scenes" / "demo.toml"; }

// 512 beads flying together without contact: fast, and with a closed form.
inline std::filesystem::path ballistic_scene() { return std::filesystem::path(MILLSIM_SOURCE_DIR) / "tests" / "scenes" / "ballistic.toml"; }

}  // namespace millsim::testing
