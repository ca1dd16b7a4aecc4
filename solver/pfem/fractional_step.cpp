#include "fractional_step.hpp"

#include "p1_tetrahedron.hpp"

#include <stdexcept>
#include <string>

namespace millsim::pfem {

FluidStepReport FractionalStep::advance(FluidNodes& nodes, const geometry::AlphaMesh& mesh, const NewtonianFluid& fluid,
                                        const Eigen::Vector3d& gravity, double dt)
{
  const std::size_t n = nodes.size();
  if (nodes.velocity.size() != n || nodes.wall.size() != n || mesh.in_fluid.size() != n || (!nodes.wall_velocity.empty() && nodes.wall_velocity.size() != n) ||
      (!nodes.volume_force.empty() && nodes.volume_force.size() != n))
    throw std::invalid_argument("FractionalStep: per-node arrays of different sizes (" + std::to_string(n) + " nodes)");
  const double rho = fluid.density, mu = fluid.viscosity;
  std::vector<P1Tetrahedron> elements;
  elements.reserve(mesh.tetrahedra.size());
  for (const auto& t : mesh.tetrahedra)
    elements.push_back(p1_tetrahedron({nodes.position[static_cast<std::size_t>(t[0])], nodes.position[static_cast<std::size_t>(t[1])],
                                       nodes.position[static_cast<std::size_t>(t[2])], nodes.position[static_cast<std::size_t>(t[3])]}));

  // The free surface: boundary nodes that are not on a wall (p = 0 there).
  std::vector<char> free_surface(n, 0);
  for (std::size_t a = 0; a < n; ++a) free_surface[a] = mesh.on_boundary[a] && !nodes.wall[a];

  if (nodes.pressure.size() != n) {
    // No pressure yet: the one in balance with the body forces, from
    // ∫∇N_a·∇p dV = ∫∇N_a·(ρ·g + f) dV (the weak form of ∇p = ρ·g + f, whose
    // wall condition ∂p/∂n = (ρ·g + f)·n is natural) with p = 0 on the free
    // surface: hydrostatic, exactly so in P1 for constant g. Starting from
    // p = 0 instead would be an impulsive start that the splitting answers
    // with O(Δt) motion.
    std::vector<double> rhs(n, 0.0);
    for (std::size_t e = 0; e < elements.size(); ++e) {
      const auto& t = mesh.tetrahedra[e];
      Eigen::Vector3d body = rho * gravity;
      if (!nodes.volume_force.empty())
        for (int b = 0; b < 4; ++b) body += 0.25 * nodes.volume_force[static_cast<std::size_t>(t[b])];
      for (int a = 0; a < 4; ++a) rhs[static_cast<std::size_t>(t[a])] += elements[e].volume * elements[e].gradient.row(a).dot(body);
    }
    poisson_.assemble(nodes.position, mesh.tetrahedra, free_surface);
    nodes.pressure = poisson_.solve(rhs);
  }
  // ∫N_a ∇p dV of a nodal field p, lumped per node (N for p in Pa).
  auto pressure_forces = [&](const std::vector<double>& p) {
    std::vector<Eigen::Vector3d> force(n, Eigen::Vector3d::Zero());
    for (std::size_t e = 0; e < elements.size(); ++e) {
      const auto& t = mesh.tetrahedra[e];
      Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
      for (int b = 0; b < 4; ++b) gradient += p[static_cast<std::size_t>(t[b])] * elements[e].gradient.row(b).transpose();
      for (int a = 0; a < 4; ++a) force[static_cast<std::size_t>(t[a])] += elements[e].volume / 4 * gradient;
    }
    return force;
  };

  // 1. Predictor: lumped mass, the viscous forces −μ·K·uⁿ element by element,
  // and the pressure of the last step.
  std::vector<double> lumped(n, 0.0);  // m³
  std::vector<Eigen::Vector3d> viscous(n, Eigen::Vector3d::Zero());  // N
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const auto& t = mesh.tetrahedra[e];
    const P1Tetrahedron& el = elements[e];
    Eigen::Matrix<double, 4, 3> u;
    for (int b = 0; b < 4; ++b) u.row(b) = nodes.velocity[static_cast<std::size_t>(t[b])].transpose();
    const Eigen::Matrix3d velocity_gradient = u.transpose() * el.gradient;  // ∂u_i/∂x_j
    for (int a = 0; a < 4; ++a) {
      lumped[static_cast<std::size_t>(t[a])] += el.volume / 4;
      viscous[static_cast<std::size_t>(t[a])] -= mu * el.volume * velocity_gradient * el.gradient.row(a).transpose();
    }
  }
  const std::vector<Eigen::Vector3d> old_pressure_force = pressure_forces(nodes.pressure);
  std::vector<Eigen::Vector3d> predicted(n);
  for (std::size_t a = 0; a < n; ++a) {
    if (nodes.wall[a]) {
      predicted[a] = nodes.wall_velocity.empty() ? Eigen::Vector3d::Zero() : nodes.wall_velocity[a];
    } else if (!mesh.in_fluid[a]) {
      predicted[a] = nodes.velocity[a] + dt * gravity;  // a free node: ballistic
    } else {
      const Eigen::Vector3d force = nodes.volume_force.empty() ? Eigen::Vector3d::Zero() : nodes.volume_force[a];
      predicted[a] = nodes.velocity[a] + dt * ((viscous[a] - old_pressure_force[a]) / (rho * lumped[a]) + gravity + force / rho);
    }
  }

  // 2. Pressure increment: K·δp = −(ρ/Δt)·∫N_a ∇·u* dV, with δp = 0 (so
  // p = 0) on the free surface.
  std::vector<double> rhs(n, 0.0);
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const auto& t = mesh.tetrahedra[e];
    double divergence = 0;
    for (int b = 0; b < 4; ++b) divergence += elements[e].gradient.row(b).dot(predicted[static_cast<std::size_t>(t[b])]);
    for (int a = 0; a < 4; ++a) rhs[static_cast<std::size_t>(t[a])] -= rho / dt * elements[e].volume / 4 * divergence;
  }
  poisson_.assemble(nodes.position, mesh.tetrahedra, free_surface);
  const std::vector<double> increment = poisson_.solve(rhs);
  for (std::size_t a = 0; a < n; ++a) nodes.pressure[a] = mesh.in_fluid[a] && !free_surface[a] ? nodes.pressure[a] + increment[a] : 0.0;

  // 3. Correction with the lumped gradient of the increment, 4. motion.
  const std::vector<Eigen::Vector3d> pressure_force = pressure_forces(increment);
  FluidStepReport report;
  for (std::size_t a = 0; a < n; ++a) {
    Eigen::Vector3d u = predicted[a];
    if (!nodes.wall[a] && mesh.in_fluid[a]) u -= dt / rho * pressure_force[a] / lumped[a];
    nodes.velocity[a] = u;
    nodes.position[a] += dt * u;
    report.max_speed = std::max(report.max_speed, u.norm());
  }
  const auto& timings = poisson_.last_timings();
  report.assemble_s = timings.assemble_s;
  report.factorise_s = timings.factorise_s;
  report.solve_s = timings.solve_s;
  return report;
}

}  // namespace millsim::pfem
