#include "fractional_step.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace millsim::pfem {

FluidDivergence::FluidDivergence(std::size_t node, const std::string& cause)
  : std::runtime_error("fluid node " + std::to_string(node) + ": " + cause), node_(node)
{
}

namespace {

template <class T>
void check_size(const std::vector<T>& field, std::size_t n, const char* name, bool optional)
{
  if (field.size() == n || (optional && field.empty())) return;
  throw std::invalid_argument(std::string("FractionalStep: ") + name + " has " + std::to_string(field.size()) + " entries for " +
                              std::to_string(n) + " nodes");
}

template <class T>
const T& at_or(const std::vector<T>& field, std::size_t a, const T& otherwise)
{
  return field.empty() ? otherwise : field[a];
}

std::size_t node(int index) { return static_cast<std::size_t>(index); }

}  // namespace

void FractionalStep::nodal_pressure_forces(const std::vector<std::array<int, 4>>& tetrahedra, const std::vector<double>& p)
{
  // ∫N_a ∇p dV of a nodal field p, lumped per node (N for p in Pa).
  pressure_forces_.assign(p.size(), Eigen::Vector3d::Zero());
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const auto& t = tetrahedra[e];
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    for (int b = 0; b < 4; ++b) gradient += p[node(t[b])] * elements_[e].gradient.row(b).transpose();
    for (int a = 0; a < 4; ++a) pressure_forces_[node(t[a])] += elements_[e].volume / 4 * gradient;
  }
}

void FractionalStep::check_sizes(const FluidNodes& nodes, const geometry::AlphaMesh& mesh) const
{
  const std::size_t n = nodes.size();
  check_size(nodes.velocity, n, "velocity", false);
  check_size(nodes.wall, n, "wall", false);
  check_size(mesh.in_fluid, n, "the mesh's node flags", false);
  check_size(nodes.wall_velocity, n, "wall_velocity", true);
  check_size(nodes.volume_force, n, "volume_force", true);
  check_size(nodes.fixed, n, "fixed", true);
  check_size(nodes.slip_normal, n, "slip_normal", true);
  check_size(nodes.outflow, n, "outflow", true);
}

void FractionalStep::compute_elements(const FluidNodes& nodes, const geometry::AlphaMesh& mesh)
{
  elements_.resize(mesh.tetrahedra.size());
  for (std::size_t e = 0; e < mesh.tetrahedra.size(); ++e) {
    const auto& t = mesh.tetrahedra[e];
    elements_[e] = p1_tetrahedron({nodes.position[node(t[0])], nodes.position[node(t[1])], nodes.position[node(t[2])], nodes.position[node(t[3])]});
  }
}

void FractionalStep::explicit_terms(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid, FluidStepReport& report)
{
  // Per tetrahedron: the shear rate and viscosity of uⁿ, the viscous forces
  // −∫∇N_a·σ' dV, the convective forces, the do-nothing boundary term on
  // outflow faces, the lumped mass and the stability bounds.
  const std::size_t n = nodes.size();
  const double rho = fluid.density;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const char no = 0;
  report.min_viscosity = std::numeric_limits<double>::infinity();
  report.convective_limit_s = std::numeric_limits<double>::infinity();
  lumped_.assign(n, 0.0);      // m³
  gershgorin_.assign(n, 0.0);  // Pa·s·m
  forces_.assign(n, zero);     // N
  viscosity_.resize(elements_.size());
  convective_speed_.resize(elements_.size());
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const auto& t = mesh.tetrahedra[e];
    const P1Tetrahedron& el = elements_[e];
    Eigen::Matrix<double, 4, 3> u;
    for (int b = 0; b < 4; ++b) u.row(b) = nodes.velocity[node(t[b])].transpose();
    const Eigen::Matrix3d velocity_gradient = u.transpose() * el.gradient;  // G_ij = ∂u_i/∂x_j
    const Eigen::Matrix3d strain_rate2 = velocity_gradient + velocity_gradient.transpose();  // 2·D
    const double shear_rate = std::sqrt(0.5 * strain_rate2.squaredNorm());  // √(2·D:D)
    const double mu = fluid.viscosity_at(shear_rate);
    report.max_shear_rate = std::max(report.max_shear_rate, shear_rate);
    report.min_viscosity = std::min(report.min_viscosity, mu);
    report.max_viscosity = std::max(report.max_viscosity, mu);

    // Convective velocity c = u − u_mesh: u at fixed nodes, 0 at moving ones.
    Eigen::Vector3d convective_sum = zero;
    std::array<Eigen::Vector3d, 4> convective;
    double fastest = 0, fastest_convective = 0;
    for (int b = 0; b < 4; ++b) {
      convective[b] = at_or(nodes.fixed, node(t[b]), no) ? nodes.velocity[node(t[b])] : zero;
      convective_sum += convective[b];
      fastest = std::max(fastest, nodes.velocity[node(t[b])].norm());
      fastest_convective = std::max(fastest_convective, convective[b].norm());
    }
    viscosity_[e] = mu;
    convective_speed_[e] = convective_sum.norm() / 4;
    double largest_gradient = 0;
    for (int a = 0; a < 4; ++a) largest_gradient = std::max(largest_gradient, el.gradient.row(a).norm());
    if (fastest > 0) report.convective_limit_s = std::min(report.convective_limit_s, 1 / (largest_gradient * fastest));
    if (fastest_convective > 0)
      report.convective_limit_s = std::min(report.convective_limit_s, 2 * mu / rho / (fastest_convective * fastest_convective));

    for (int a = 0; a < 4; ++a) {
      const std::size_t i = node(t[a]);
      lumped_[i] += el.volume / 4;
      forces_[i] -= mu * el.volume * strain_rate2 * el.gradient.row(a).transpose();
      if (fastest_convective > 0) forces_[i] -= rho * el.volume / 20 * velocity_gradient * (convective_sum + convective[a]);
      double coupling = 0;
      for (int b = 0; b < 4; ++b) coupling += std::abs(el.gradient.row(a).dot(el.gradient.row(b)));
      gershgorin_[i] += mu * el.volume * coupling;
    }
    if (!nodes.outflow.empty())
      for (int k = 0; k < 4; ++k) {
        // The face opposite node k, when all of its nodes are outflow nodes:
        // outward area vector A·n = −3·V·∇N_k, so ∫N_a μ·(∇u)ᵀ·n dA =
        // −V·μ·Gᵀ·∇N_k for each of its three nodes.
        bool outflow_face = true;
        for (int a = 0; a < 4; ++a) outflow_face = outflow_face && (a == k || nodes.outflow[node(t[a])]);
        if (!outflow_face) continue;
        const Eigen::Vector3d traction = -el.volume * mu * velocity_gradient.transpose() * el.gradient.row(k).transpose();
        for (int a = 0; a < 4; ++a)
          if (a != k) forces_[node(t[a])] += traction;
      }
  }
  if (elements_.empty()) report.min_viscosity = 0;
  double largest_rate = 0;  // 1/s
  for (std::size_t a = 0; a < n; ++a)
    if (!nodes.wall[a] && mesh.in_fluid[a]) largest_rate = std::max(largest_rate, gershgorin_[a] / (rho * lumped_[a]));
  report.viscous_limit_s = largest_rate > 0 ? 1 / largest_rate : std::numeric_limits<double>::infinity();
}

FluidStepReport FractionalStep::limits(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid)
{
  check_sizes(nodes, mesh);
  compute_elements(nodes, mesh);
  FluidStepReport report;
  explicit_terms(nodes, mesh, fluid, report);
  return report;
}

FluidStepReport FractionalStep::advance(FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid, const Eigen::Vector3d& gravity,
                                        double dt)
{
  check_sizes(nodes, mesh);
  const std::size_t n = nodes.size();
  const double rho = fluid.density;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const char no = 0;
  const auto& tetrahedra = mesh.tetrahedra;
  compute_elements(nodes, mesh);
  auto slips = [&](std::size_t a) { return !nodes.slip_normal.empty() && nodes.slip_normal[a].squaredNorm() > 0; };
  auto project_slip = [&](std::size_t a, Eigen::Vector3d& u) {
    if (slips(a)) u -= u.dot(nodes.slip_normal[a]) * nodes.slip_normal[a];
  };

  // p = 0 held at outflow nodes and on the free surface (boundary nodes on
  // no wall).
  held_.assign(n, 0);
  for (std::size_t a = 0; a < n; ++a) held_[a] = at_or(nodes.outflow, a, no) || (mesh.on_boundary[a] && !nodes.wall[a] && !slips(a));

  if (nodes.pressure.size() != n) {
    // No pressure yet: the one in balance with the body forces, from
    // ∫∇N_a·∇p dV = ∫∇N_a·(ρ·g + f) dV (the weak form of ∇p = ρ·g + f, whose
    // wall condition ∂p/∂n = (ρ·g + f)·n is natural) with p = 0 where held:
    // hydrostatic, exactly so in P1 for constant g. Starting from p = 0
    // instead would be an impulsive start that the splitting answers with
    // O(Δt) motion.
    rhs_.assign(n, 0.0);
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      const auto& t = tetrahedra[e];
      Eigen::Vector3d body = rho * gravity;
      for (int b = 0; b < 4; ++b) body += 0.25 * at_or(nodes.volume_force, node(t[b]), zero);
      for (int a = 0; a < 4; ++a) rhs_[node(t[a])] += elements_[e].volume * elements_[e].gradient.row(a).dot(body);
    }
    poisson_.assemble(nodes.position, tetrahedra, held_);
    nodes.pressure = poisson_.solve(rhs_);
  }

  // 1. Predictor.
  FluidStepReport report;
  explicit_terms(nodes, mesh, fluid, report);
  nodal_pressure_forces(tetrahedra, nodes.pressure);
  predicted_.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    if (nodes.wall[a]) {
      predicted_[a] = at_or(nodes.wall_velocity, a, zero);
    } else if (!mesh.in_fluid[a]) {
      predicted_[a] = nodes.velocity[a] + dt * gravity;  // a free node: ballistic
    } else {
      predicted_[a] = nodes.velocity[a] + dt * ((forces_[a] - pressure_forces_[a]) / (rho * lumped_[a]) + gravity + at_or(nodes.volume_force, a, zero) / rho);
      project_slip(a, predicted_[a]);
    }
  }

  // 2. Pressure increment, stabilised by orthogonal sub-scales (Codina
  // 2000, Codina and Blasco 1997): the continuity equation gains
  // Σ_e τ_e·∫∇N_a·(∇pⁿ⁺¹ − Πⁿ) dV, with Πⁿ = M_L⁻¹·∫N ∇pⁿ the nodal
  // projection of the last pressure gradient, so that only the part of ∇p
  // the P1 space cannot represent (the checkerboard modes equal-order P1
  // would otherwise admit at steady state) is penalised; a linear pressure
  // (hydrostatic, Poiseuille) is not touched. With δp = pⁿ⁺¹ − pⁿ:
  //   Σ_e (1 + ρ·τ_e/Δt)·K_e·δp = −(ρ/Δt)·[∫N_a ∇·u* dV + Σ_e τ_e·V_e·∇N_a·(∇pⁿ_e − Π̄ⁿ_e)]
  // with δp = 0 (p stays 0) where held, and τ_e = (4·μ_e/h_e² + 2·ρ·|c̄_e|/h_e)⁻¹
  // (the constants of Codina 2002 for linear elements; h_e = (6√2·V_e)^⅓,
  // the edge of the regular tetrahedron of that volume).
  projection_.resize(n);
  for (std::size_t a = 0; a < n; ++a) projection_[a] = lumped_[a] > 0 ? Eigen::Vector3d(pressure_forces_[a] / lumped_[a]) : zero;
  rhs_.assign(n, 0.0);
  weights_.resize(elements_.size());
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const auto& t = tetrahedra[e];
    const P1Tetrahedron& el = elements_[e];
    const double size = std::cbrt(6 * std::sqrt(2.0) * el.volume);
    const double tau = 1 / (4 * viscosity_[e] / (size * size) + 2 * rho * convective_speed_[e] / size);
    weights_[e] = 1 + rho * tau / dt;
    double divergence = 0;
    Eigen::Vector3d fluctuation = zero;  // ∇pⁿ − Π̄ⁿ on the tetrahedron
    for (int b = 0; b < 4; ++b) {
      const std::size_t i = node(t[b]);
      divergence += el.gradient.row(b).dot(predicted_[i]);
      fluctuation += nodes.pressure[i] * el.gradient.row(b).transpose() - projection_[i] / 4;
    }
    for (int a = 0; a < 4; ++a)
      rhs_[node(t[a])] -= rho / dt * el.volume * (divergence / 4 + tau * el.gradient.row(a).dot(fluctuation));
  }
  poisson_.assemble(nodes.position, tetrahedra, held_, weights_);
  const std::vector<double> increment = poisson_.solve(rhs_);
  for (std::size_t a = 0; a < n; ++a) {
    nodes.pressure[a] = mesh.in_fluid[a] && !held_[a] ? nodes.pressure[a] + increment[a] : 0.0;
    if (!std::isfinite(nodes.pressure[a])) throw FluidDivergence(a, "non-finite pressure");
  }

  // 3. Correction with the lumped gradient of the increment, 4. motion.
  nodal_pressure_forces(tetrahedra, increment);
  for (std::size_t a = 0; a < n; ++a) {
    Eigen::Vector3d u = predicted_[a];
    if (!nodes.wall[a] && mesh.in_fluid[a]) {
      u -= dt / rho * pressure_forces_[a] / lumped_[a];
      project_slip(a, u);
    }
    if (!u.allFinite()) throw FluidDivergence(a, "non-finite velocity");
    nodes.velocity[a] = u;
    if (!at_or(nodes.fixed, a, no)) nodes.position[a] += dt * u;
    report.max_speed = std::max(report.max_speed, u.norm());
  }
  const auto& timings = poisson_.last_timings();
  report.assemble_s = timings.assemble_s;
  report.factorise_s = timings.factorise_s;
  report.solve_s = timings.solve_s;
  return report;
}

double boundary_flow_rate(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const std::vector<char>& flagged)
{
  if (flagged.size() != nodes.size())
    throw std::invalid_argument("boundary_flow_rate: " + std::to_string(flagged.size()) + " flags for " + std::to_string(nodes.size()) + " nodes");
  double rate = 0;
  for (const auto& f : mesh.boundary_faces) {
    if (!flagged[node(f[0])] || !flagged[node(f[1])] || !flagged[node(f[2])]) continue;
    const Eigen::Vector3d& x0 = nodes.position[node(f[0])];
    const Eigen::Vector3d area = 0.5 * (nodes.position[node(f[1])] - x0).cross(nodes.position[node(f[2])] - x0);  // outward (AlphaMesh)
    const Eigen::Vector3d mean_velocity = (nodes.velocity[node(f[0])] + nodes.velocity[node(f[1])] + nodes.velocity[node(f[2])]) / 3;
    rate += mean_velocity.dot(area);
  }
  return rate;
}

}  // namespace millsim::pfem
