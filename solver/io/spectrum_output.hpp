#pragma once
// The collision energy spectrum as spectrum.csv and as the /spectrum group of
// results.h5: per log-spaced bin its energy range, the collisions counted and
// the collisions per second of simulated time.

#include "results_frame.hpp"

#include <filesystem>
#include <vector>

namespace millsim::io {

struct SpectrumTable {
  std::vector<double> energy_lower;  // J
  std::vector<double> energy_upper;  // J (the last bin is open: +inf)
  std::vector<double> collisions;
  std::vector<double> collisions_per_second;  // 1/s
};

SpectrumTable spectrum_table(double lowest_energy, double bins_per_decade, const std::vector<long long>& counts, double duration);
void write_spectrum_csv(const std::filesystem::path& file, const SpectrumTable& table);
std::vector<Field> spectrum_fields(const SpectrumTable& table);

}  // namespace millsim::io
