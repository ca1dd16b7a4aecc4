#include "spectrum_output.hpp"

#include "atomic_file.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace millsim::io {

SpectrumTable spectrum_table(double lowest_energy, double bins_per_decade, const std::vector<long long>& counts, double duration)
{
  SpectrumTable t;
  for (std::size_t b = 0; b < counts.size(); ++b) {
    t.energy_lower.push_back(lowest_energy * std::pow(10.0, b / bins_per_decade));
    t.energy_upper.push_back(b + 1 == counts.size() ? std::numeric_limits<double>::infinity()
                                                    : lowest_energy * std::pow(10.0, (b + 1) / bins_per_decade));
    t.collisions.push_back(static_cast<double>(counts[b]));
    t.collisions_per_second.push_back(duration > 0 ? counts[b] / duration : 0.0);
  }
  return t;
}

void write_spectrum_csv(const std::filesystem::path& file, const SpectrumTable& t)
{
  std::string text = "energy_lower [J],energy_upper [J],collisions [-],collisions_per_second [1/s]\n";
  char line[160];
  for (std::size_t b = 0; b < t.collisions.size(); ++b) {
    std::snprintf(line, sizeof line, "%.10g,%.10g,%.0f,%.10g\n", t.energy_lower[b], t.energy_upper[b], t.collisions[b], t.collisions_per_second[b]);
    text += line;
  }
  write_text_atomically(file, text);
}

std::vector<Field> spectrum_fields(const SpectrumTable& t)
{
  return {{"energy_lower", "J", 1, t.energy_lower, {}, {}},
          {"energy_upper", "J", 1, t.energy_upper, {}, {}},
          {"collisions", "-", 1, t.collisions, {}, {}},
          {"collisions_per_second", "1/s", 1, t.collisions_per_second, {}, {}}};
}

}  // namespace millsim::io
