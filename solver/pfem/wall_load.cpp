#include "wall_load.hpp"

#include "p1_tetrahedron.hpp"

#include <stdexcept>
#include <string>

namespace millsim::pfem {

WallLoad wall_load(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid, const Eigen::Vector3d& gravity,
                   const std::vector<char>& part, const Eigen::Vector3d& reference, const std::vector<Eigen::Vector3d>& momentum)
{
  if (part.size() != nodes.size() || (!momentum.empty() && momentum.size() != nodes.size()))
    throw std::invalid_argument("wall_load: " + std::to_string(part.size()) + " part flags and " + std::to_string(momentum.size()) +
                                " momentum terms for " + std::to_string(nodes.size()) + " nodes");
  WallLoad load;
  if (!momentum.empty())
    for (std::size_t a = 0; a < nodes.size(); ++a) {
      if (!part[a]) continue;
      load.force += momentum[a];
      load.torque += (nodes.position[a] - reference).cross(momentum[a]);
    }
  for (std::size_t e = 0; e < mesh.tetrahedra.size(); ++e) {
    const auto& t = mesh.tetrahedra[e];
    bool touches = false;
    for (int a : t) touches = touches || part[static_cast<std::size_t>(a)];
    if (!touches) continue;
    std::array<Eigen::Vector3d, 4> x, u;
    double mean_pressure = 0;
    for (std::size_t b = 0; b < 4; ++b) {
      const auto n = static_cast<std::size_t>(t[b]);
      x[b] = nodes.position[n];
      u[b] = nodes.velocity[n];
      mean_pressure += nodes.pressure.empty() ? 0.0 : nodes.pressure[n] / 4;
    }
    const P1Tetrahedron element = p1_tetrahedron(x);
    const Eigen::Matrix3d g = p1_gradient(element, u);
    const Eigen::Matrix3d stress =
        -mean_pressure * Eigen::Matrix3d::Identity() + fluid.viscosity_at(shear_rate_of(g)) * (g + g.transpose());
    for (std::size_t a = 0; a < 4; ++a) {
      const auto n = static_cast<std::size_t>(t[a]);
      if (!part[n]) continue;
      const Eigen::Vector3d body =
          fluid.density * gravity + (nodes.volume_force.empty() ? Eigen::Vector3d::Zero() : nodes.volume_force[n]);
      const Eigen::Vector3d f =
          -element.volume * stress * element.gradient.row(static_cast<Eigen::Index>(a)).transpose() + element.volume / 4 * body;
      load.force += f;
      load.torque += (x[a] - reference).cross(f);
    }
  }
  return load;
}

}  // namespace millsim::pfem
