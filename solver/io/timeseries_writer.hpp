#pragma once
// timeseries.csv: one row per output time, a header naming each column with
// its unit ("kinetic_energy [J]"). The whole file is rewritten atomically at
// each row; rows are short, so this stays cheap for the few thousand outputs
// a run writes.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace millsim::io {

struct Column {
  std::string name;
  std::string unit;  // "-" when dimensionless
};

class TimeseriesWriter {
public:
  TimeseriesWriter(std::filesystem::path file, std::vector<Column> columns);
  void add_row(const std::vector<double>& values);  // one value per column

private:
  std::filesystem::path file_;
  std::size_t columns_;
  std::string text_;
};

}  // namespace millsim::io
