#include "insertion.hpp"

#include "solver/coupling/dem_tables.hpp"
#include "solver/errors.hpp"

#include <cmath>
#include <cstdint>
#include <random>

namespace millsim::dem {

namespace {

using scene::Vector3;

// Uniform numbers from mt19937_64, whose output sequence the C++ standard
// fixes; the conversions below are ours, so a seed gives the same particles
// with any standard library.
class Random {
public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(engine_() % n); }
  double normal()
  {
    // Box–Muller; 1 − u keeps the logarithm finite.
    const double u = 1 - uniform(), v = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
  }

private:
  std::mt19937_64 engine_;
};

double draw_diameter(const scene::SizeComponent& c, Random& random, const scene::ResolvedScene& resolved)
{
  if (c.diameter_max == c.diameter_min) return c.diameter_min;
  if (!c.gaussian) return c.diameter_min + random.uniform() * (c.diameter_max - c.diameter_min);
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const double d = c.mean_diameter + c.std_diameter * random.normal();
    if (d >= c.diameter_min && d <= c.diameter_max) return d;
  }
  // The mean defaults to the midpoint, which always leaves some: then the
  // given one is the standard deviation.
  const std::string component = "particles.sizes." + c.name + ".";
  const std::string key = component + (resolved.has(component + "mean_diameter") ? "mean_diameter" : "std_diameter");
  throw InputError(resolved.issue(key, "expected a mean and standard deviation that leave some probability in [diameter_min, diameter_max]"));
}

// Mean of d³ over a component, by Simpson's rule on its density (200
// intervals: the integrand is smooth, error far below the 1% the counts need).
double mean_diameter_cubed(const scene::SizeComponent& c)
{
  if (c.diameter_max == c.diameter_min) return std::pow(c.diameter_min, 3);
  const int n = 200;
  const double h = (c.diameter_max - c.diameter_min) / n;
  double weight = 0, moment = 0;
  for (int k = 0; k <= n; ++k) {
    const double d = c.diameter_min + k * h;
    const double simpson = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    const double z = c.gaussian ? (d - c.mean_diameter) / c.std_diameter : 0;
    const double density = std::exp(-0.5 * z * z);
    weight += simpson * density;
    moment += simpson * density * d * d * d;
  }
  return moment / weight;
}

bool inside_region(const scene::Region& region, const Vector3& x, double r)
{
  if (!region.cylinder) {
    for (int k = 0; k < 3; ++k)
      if (x[k] - r < region.box.lower[k] || x[k] + r > region.box.upper[k]) return false;
    return true;
  }
  const double dx = x[0] - region.base_center[0], dy = x[1] - region.base_center[1];
  const double rho = std::sqrt(dx * dx + dy * dy);
  return x[2] - r >= region.base_center[2] && x[2] + r <= region.base_center[2] + region.height && rho + r <= region.outer_radius &&
         rho - r >= region.inner_radius;
}

// A site whose sphere would cut a wall is dropped, so insertion never starts
// with a wall overlap.
bool clear_of_walls(const scene::Scene& s, const Vector3& x, double r)
{
  for (const auto& w : s.plane_walls) {
    const double gap = (x[0] - w.point[0]) * w.normal[0] + (x[1] - w.point[1]) * w.normal[1] + (x[2] - w.point[2]) * w.normal[2];
    if (gap < r) return false;
  }
  for (const auto& w : s.cylinder_walls) {
    const Vector3 d{x[0] - w.point[0], x[1] - w.point[1], x[2] - w.point[2]};
    const double along = d[0] * w.axis[0] + d[1] * w.axis[1] + d[2] * w.axis[2];
    const double rho = std::sqrt(std::max(0.0, d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - along * along));
    if ((w.media_inside ? w.radius - rho : rho - w.radius) < r) return false;
  }
  if (s.domain_wall_material && s.domain) {
    for (int k = 0; k < 3; ++k)
      if (x[k] - r < s.domain->lower[k] || x[k] + r > s.domain->upper[k]) return false;
  }
  return true;
}

std::vector<Vector3> lattice_sites(const scene::Scene& s, double site_radius, const MeshClearance* meshes)
{
  const scene::Region& region = s.particles->region;
  const scene::Box bounds = region.bounding_box();
  const Vector3& lo = bounds.lower;
  const Vector3& hi = bounds.upper;
  // FCC: nearest neighbours at a/√2 = one largest diameter plus 0.1% clearance.
  const double a = std::sqrt(2.0) * 2 * site_radius * 1.001;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::vector<Vector3> sites;
  long long cells[3];
  for (int k = 0; k < 3; ++k) cells[k] = static_cast<long long>(std::ceil((hi[k] - lo[k]) / a)) + 1;
  for (long long iz = 0; iz < cells[2]; ++iz)
    for (long long iy = 0; iy < cells[1]; ++iy)
      for (long long ix = 0; ix < cells[0]; ++ix)
        for (const auto& b : basis) {
          const Vector3 x{lo[0] + site_radius + (ix + b[0]) * a, lo[1] + site_radius + (iy + b[1]) * a, lo[2] + site_radius + (iz + b[2]) * a};
          if (inside_region(region, x, site_radius) && clear_of_walls(s, x, site_radius) && (!meshes || meshes->clear(x, site_radius)))
            sites.push_back(x);
        }
  return sites;
}

}  // namespace

Insertion insert_particles(const scene::Scene& s, const MeshClearance* meshes)
{
  const scene::ParticleBlock& block = *s.particles;
  const scene::Material& material = s.materials[block.material];
  const double density = material.density;
  Random random(static_cast<std::uint64_t>(s.seed));
  const auto sphere_mass = [&](double d) { return density * M_PI / 6 * d * d * d; };

  std::vector<double> diameters;
  if (block.count) {
    // Counts per component in proportion to mass fraction / mean bead mass.
    std::vector<double> weight;
    double total_weight = 0;
    for (const auto& c : block.sizes) {
      weight.push_back(c.mass_fraction / mean_diameter_cubed(c));
      total_weight += weight.back();
    }
    long long assigned = 0;
    for (std::size_t k = 0; k < block.sizes.size(); ++k) {
      const long long n = k + 1 == block.sizes.size() ? *block.count - assigned
                                                      : std::llround(static_cast<double>(*block.count) * weight[k] / total_weight);
      for (long long i = 0; i < n; ++i) diameters.push_back(draw_diameter(block.sizes[k], random, s.resolved));
      assigned += n;
    }
  } else {
    // Each component up to its share of the mass, to within half a bead.
    for (const auto& c : block.sizes) {
      const double target = c.mass_fraction * *block.mass;
      double mass = 0;
      for (;;) {
        const double d = draw_diameter(c, random, s.resolved);
        if (mass + 0.5 * sphere_mass(d) > target) break;
        diameters.push_back(d);
        mass += sphere_mass(d);
      }
    }
  }

  const double shrink = block.initial_size_ratio;  // the spheres grow to full size after insertion
  const double site_radius = 0.5 * block.largest_diameter() * shrink;
  std::vector<Vector3> sites = lattice_sites(s, site_radius, meshes);
  if (diameters.size() > sites.size()) {
    const std::string key = block.count ? "particles.count" : "particles.mass";
    throw InputError(s.resolved.issue(key, "expected at most " + std::to_string(sites.size()) + " spheres (" + std::to_string(diameters.size()) +
                                    " asked for): that many lattice sites of diameter " + scene::format_value(2 * site_radius) +
                                    " m fit in particles.region clear of the walls"));
  }
  // Fisher–Yates over the sites with our own index draw (reproducible).
  for (std::size_t i = sites.size(); i > 1; --i) std::swap(sites[i - 1], sites[random.below(i)]);

  Insertion result;
  auto& p = result.particles;
  p.solids = coupling::solid_materials(s);
  for (std::size_t i = 0; i < diameters.size(); ++i) {
    const double r = 0.5 * diameters[i] * shrink;
    p.position.push_back(sites[i]);
    Vector3 v = block.initial_velocity;
    if (block.velocity_spread > 0)
      for (double& c : v) c += block.velocity_spread * (2 * random.uniform() - 1);
    p.velocity.push_back(v);
    p.radius.push_back(r);
    p.material.push_back(block.material);
    result.report.mass += sphere_mass(diameters[i]);
    result.report.solid_volume += M_PI / 6 * diameters[i] * diameters[i] * diameters[i];
  }
  result.report.count = diameters.size();
  result.report.region_volume = block.region.volume();
  result.report.packing_fraction = result.report.solid_volume / result.report.region_volume;
  result.report.lattice_sites = sites.size();
  return result;
}

}  // namespace millsim::dem
