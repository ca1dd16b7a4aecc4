#include "timeseries_writer.hpp"

#include "atomic_file.hpp"

#include <cstdio>
#include <stdexcept>

namespace millsim::io {

TimeseriesWriter::TimeseriesWriter(std::filesystem::path file, std::vector<Column> columns)
    : file_(std::move(file)), columns_(columns.size())
{
  for (std::size_t i = 0; i < columns.size(); ++i) text_ += (i ? "," : "") + columns[i].name + " [" + columns[i].unit + "]";
  text_ += "\n";
  write_text_atomically(file_, text_);
}

void TimeseriesWriter::add_row(const std::vector<double>& values)
{
  if (values.size() != columns_) throw std::logic_error("timeseries row has the wrong number of values");
  for (std::size_t i = 0; i < values.size(); ++i) {
    char number[32];
    // 17 significant digits: the CSV carries doubles without loss.
    std::snprintf(number, sizeof number, "%.17g", values[i]);
    text_ += (i ? "," : "") + std::string(number);
  }
  text_ += "\n";
  write_text_atomically(file_, text_);
}

}  // namespace millsim::io
