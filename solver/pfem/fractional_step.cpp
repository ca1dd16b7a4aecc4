#include "fractional_step.hpp"
#include "thread_blocks.hpp"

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

// G_ij = ∂u_i/∂x_j of the P1 velocity on tetrahedron t.
Eigen::Matrix3d velocity_gradient_of(const FluidNodes& nodes, const std::array<int, 4>& t, const P1Tetrahedron& element)
{
  return p1_gradient(element, {nodes.velocity[node(t[0])], nodes.velocity[node(t[1])], nodes.velocity[node(t[2])], nodes.velocity[node(t[3])]});
}

// h_e = (6√2·V)^⅓, the edge of the regular tetrahedron of volume V.
double element_size(double volume) { return std::cbrt(6 * std::sqrt(2.0) * volume); }

}  // namespace

ElementRates element_rates(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid)
{
  ElementRates rates;
  rates.shear_rate.reserve(mesh.tetrahedra.size());
  rates.viscosity.reserve(mesh.tetrahedra.size());
  for (const auto& t : mesh.tetrahedra) {
    const P1Tetrahedron element = p1_tetrahedron({nodes.position[node(t[0])], nodes.position[node(t[1])], nodes.position[node(t[2])], nodes.position[node(t[3])]});
    const double shear_rate = shear_rate_of(velocity_gradient_of(nodes, t, element));
    rates.shear_rate.push_back(shear_rate);
    rates.viscosity.push_back(fluid.viscosity_at(shear_rate));
  }
  return rates;
}

double viscous_dissipation(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid)
{
  double power = 0;
  for (const auto& t : mesh.tetrahedra) {
    const P1Tetrahedron element = p1_tetrahedron({nodes.position[node(t[0])], nodes.position[node(t[1])], nodes.position[node(t[2])], nodes.position[node(t[3])]});
    const double rate = shear_rate_of(velocity_gradient_of(nodes, t, element));
    power += element.volume * fluid.viscosity_at(rate) * rate * rate;
  }
  return power;
}

void FractionalStep::nodal_pressure_forces(const std::vector<std::array<int, 4>>& tetrahedra, const std::vector<double>& p)
{
  // ∫N_a ∇p dV of a nodal field p, lumped per node (N for p in Pa).
  pressure_forces_.assign(p.size(), Eigen::Vector3d::Zero());
  for_each_thread_block(p.size(), [&](const ThreadBlock& block) {
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      const auto& t = tetrahedra[e];
      if (!block.owns_any(t)) continue;
      Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
      for (int b = 0; b < 4; ++b) gradient += p[node(t[b])] * elements_[e].gradient.row(b).transpose();
      for (int a = 0; a < 4; ++a)
        if (block.owns(t[a])) pressure_forces_[node(t[a])] += elements_[e].volume / 4 * gradient;
    }
  });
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
  check_size(nodes.second_slip_normal, n, "second_slip_normal", true);
  check_size(nodes.outflow, n, "outflow", true);
}

void FractionalStep::compute_elements(const FluidNodes& nodes, const geometry::AlphaMesh& mesh)
{
  elements_.resize(mesh.tetrahedra.size());
  for_each_thread_block(elements_.size(), [&](const ThreadBlock& block) {
    for (int e = block.first; e < block.last; ++e) {
      const auto& t = mesh.tetrahedra[static_cast<std::size_t>(e)];
      elements_[static_cast<std::size_t>(e)] = p1_tetrahedron(
          {nodes.position[node(t[0])], nodes.position[node(t[1])], nodes.position[node(t[2])], nodes.position[node(t[3])]});
    }
  });
}

void FractionalStep::explicit_terms(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid, double dt,
                                    FluidStepReport& report)
{
  // Per tetrahedron: the shear rate and viscosity of uⁿ, the explicit half
  // of the viscous forces −∫μ·(∇u)ᵀ·∇N_a dV, the convective forces, the
  // do-nothing boundary term on outflow faces, the lumped mass and the
  // stability bound.
  const std::size_t n = nodes.size();
  const double rho = fluid.density;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const char no = 0;
  report.min_viscosity = std::numeric_limits<double>::infinity();
  lumped_.assign(n, 0.0);      // m³
  forces_.assign(n, zero);     // N
  convection_.assign(n, zero);  // N
  viscosity_.resize(elements_.size());
  convective_speed_.resize(elements_.size());
  // c̄ and (c̄·∇)u only where something convects: only fixed nodes do.
  const std::size_t convecting = nodes.fixed.empty() ? 0 : elements_.size();
  convective_rate_.assign(convecting, zero);
  convective_mean_.assign(convecting, zero);
  // Each thread sums into the nodes of its block (thread_blocks.hpp); the
  // tetrahedron's own values and the extremes come from the thread that
  // owns its first node.
  struct Extremes {
    double max_shear_rate = 0, min_viscosity = std::numeric_limits<double>::infinity(), max_viscosity = 0;
    bool any_convects = false;
  };
  std::vector<Extremes> extremes(static_cast<std::size_t>(host_threads()));
  for_each_thread_block(n, [&](const ThreadBlock& block) {
    Extremes& mine = extremes[static_cast<std::size_t>(block.thread)];
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      const auto& t = mesh.tetrahedra[e];
      if (!block.owns_any(t)) continue;
      const P1Tetrahedron& el = elements_[e];
      const Eigen::Matrix3d velocity_gradient = velocity_gradient_of(nodes, t, el);
      const double shear_rate = shear_rate_of(velocity_gradient);
      const double mu = fluid.viscosity_at(shear_rate);

      // Convective velocity c = u − u_mesh: u at fixed nodes, 0 at moving ones.
      Eigen::Vector3d convective_sum = zero;
      std::array<Eigen::Vector3d, 4> convective;
      bool convects = false;
      for (int b = 0; b < 4; ++b) {
        convective[b] = at_or(nodes.fixed, node(t[b]), no) ? nodes.velocity[node(t[b])] : zero;
        convective_sum += convective[b];
        convects = convects || convective[b].squaredNorm() > 0;
      }
      if (block.owns(t[0])) {
        mine.max_shear_rate = std::max(mine.max_shear_rate, shear_rate);
        mine.min_viscosity = std::min(mine.min_viscosity, mu);
        mine.max_viscosity = std::max(mine.max_viscosity, mu);
        mine.any_convects = mine.any_convects || convects;
        viscosity_[e] = mu;
        convective_speed_[e] = convective_sum.norm() / 4;
        if (convects) {
          convective_mean_[e] = convective_sum / 4;
          convective_rate_[e] = velocity_gradient * convective_mean_[e];  // (c̄·∇)u on the element
        }
      }

      for (int a = 0; a < 4; ++a) {
        if (!block.owns(t[a])) continue;
        const std::size_t i = node(t[a]);
        lumped_[i] += el.volume / 4;
        // The transposed half of the viscous stress, explicit (the other half,
        // μ·∇u, is implicit in the predictor).
        forces_[i] -= mu * el.volume * velocity_gradient.transpose() * el.gradient.row(a).transpose();
        if (convects) convection_[i] -= rho * el.volume / 20 * velocity_gradient * (convective_sum + convective[a]);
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
            if (a != k && block.owns(t[a])) forces_[node(t[a])] += traction;
        }
    }
  });
  bool any_convects = false;
  for (const Extremes& x : extremes) {
    report.max_shear_rate = std::max(report.max_shear_rate, x.max_shear_rate);
    report.min_viscosity = std::min(report.min_viscosity, x.min_viscosity);
    report.max_viscosity = std::max(report.max_viscosity, x.max_viscosity);
    any_convects = any_convects || x.any_convects;
  }
  if (elements_.empty()) report.min_viscosity = 0;
  if (any_convects) stabilise_convection(mesh, rho, dt);
}

void FractionalStep::stabilise_convection(const geometry::AlphaMesh& mesh, double rho, double dt)
{
  // Orthogonal sub-scales for the convective term (Codina 2000), as for the
  // pressure: −Σ_e τ_e·ρ²·V_e·(c̄_e·∇N_a)·[(c̄·∇)u − Π̄_c]_e, with
  // Π_c = M_L⁻¹·∫N (c̄·∇)u dV the nodal projection of the convective term and
  // Π̄_c its element mean, so that only the part of (c·∇)u the P1 space
  // cannot hold is damped; τ_e as in the pressure step. It keeps the
  // explicit Galerkin convection stable up to about the CFL limit h/|c|
  // (convective_limit) instead of 2ν/|c|².
  const std::size_t n = lumped_.size();
  convective_projection_.assign(n, Eigen::Vector3d::Zero());
  for_each_thread_block(n, [&](const ThreadBlock& block) {
    for (std::size_t e = 0; e < elements_.size(); ++e)
      for (int a : mesh.tetrahedra[e])
        if (block.owns(a)) convective_projection_[node(a)] += elements_[e].volume / 4 * convective_rate_[e];
    for (int a = block.first; a < block.last; ++a)
      if (lumped_[node(a)] > 0) convective_projection_[node(a)] /= lumped_[node(a)];
  });
  for_each_thread_block(n, [&](const ThreadBlock& block) {
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      const auto& t = mesh.tetrahedra[e];
      if (convective_speed_[e] == 0 || !block.owns_any(t)) continue;
      const P1Tetrahedron& el = elements_[e];
      Eigen::Vector3d residual = convective_rate_[e];
      for (int a : t) residual -= convective_projection_[node(a)] / 4;
      const double size = element_size(el.volume);
      const double tau = 1 / (4 * viscosity_[e] / (size * size) + 2 * rho * convective_speed_[e] / size + rho / dt);
      for (int a = 0; a < 4; ++a)
        if (block.owns(t[a]))
          convection_[node(t[a])] -= tau * rho * rho * el.volume * el.gradient.row(a).dot(convective_mean_[e]) * residual;
    }
  });
}

namespace {

// Δt ≤ l_e/max|u| per tetrahedron, and 2·ν_e/|c|² on Eulerian ones, with
// ν_e from viscosity(e) (Pa·s), asked only for those.
template <class Viscosity>
double convective_limit_of(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, double density, Viscosity viscosity)
{
  const char no = 0;
  std::vector<double> limits(static_cast<std::size_t>(host_threads()), std::numeric_limits<double>::infinity());
  for_each_thread_block(mesh.tetrahedra.size(), [&](const ThreadBlock& block) {
    double& limit = limits[static_cast<std::size_t>(block.thread)];
    for (int e = block.first; e < block.last; ++e) {
      const auto& t = mesh.tetrahedra[static_cast<std::size_t>(e)];
      double fastest = 0, fastest_convective = 0, shortest_edge2 = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 4; ++a) {
        const double speed = nodes.velocity[node(t[a])].norm();
        fastest = std::max(fastest, speed);
        if (at_or(nodes.fixed, node(t[a]), no)) fastest_convective = std::max(fastest_convective, speed);
        for (int b = a + 1; b < 4; ++b)
          shortest_edge2 = std::min(shortest_edge2, (nodes.position[node(t[a])] - nodes.position[node(t[b])]).squaredNorm());
      }
      if (fastest > 0) limit = std::min(limit, std::sqrt(shortest_edge2) / fastest);
      if (fastest_convective > 0) {
        // Forward Euler on the convective term is stable for Δt ≤ 2·ν_e/|c|²
        // with ν_e the viscosity plus the sub-scales' diffusion ρ·τ·|c|²
        // (stabilise_convection; τ here without its 1/Δt term): about h/|c|
        // once convection dominates.
        const auto x = [&](int k) -> const Eigen::Vector3d& { return nodes.position[node(t[static_cast<std::size_t>(k)])]; };
        const double size = element_size((x(1) - x(0)).cross(x(2) - x(0)).dot(x(3) - x(0)) / 6);
        const double mu = viscosity(static_cast<std::size_t>(e)), c = fastest_convective;
        const double tau = 1 / (4 * mu / (size * size) + 2 * density * c / size);
        limit = std::min(limit, 2 * mu / density / (c * c) + 2 * density * tau);
      }
    }
  });
  return *std::min_element(limits.begin(), limits.end());
}

}  // namespace

double FractionalStep::convective_limit(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, double density) const
{
  return convective_limit_of(nodes, mesh, density, [&](std::size_t e) { return viscosity_[e]; });
}

double convective_limit(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid)
{
  return convective_limit_of(nodes, mesh, fluid.density, [&](std::size_t e) {
    const auto& t = mesh.tetrahedra[e];
    const P1Tetrahedron element = p1_tetrahedron({nodes.position[node(t[0])], nodes.position[node(t[1])], nodes.position[node(t[2])], nodes.position[node(t[3])]});
    return fluid.viscosity_at(shear_rate_of(velocity_gradient_of(nodes, t, element)));
  });
}

FluidStepReport FractionalStep::limits(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const Fluid& fluid)
{
  check_sizes(nodes, mesh);
  compute_elements(nodes, mesh);
  FluidStepReport report;
  explicit_terms(nodes, mesh, fluid, std::numeric_limits<double>::infinity(), report);
  report.convective_limit_s = convective_limit(nodes, mesh, fluid.density);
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
  auto second_slip = [&](std::size_t a) { return !nodes.second_slip_normal.empty() && nodes.second_slip_normal[a].squaredNorm() > 0; };
  auto project_slip = [&](std::size_t a, Eigen::Vector3d& u) {
    if (!slips(a)) return;
    if (second_slip(a)) {  // on the line where two slip planes meet: along it
      const Eigen::Vector3d along = nodes.slip_normal[a].cross(nodes.second_slip_normal[a]).normalized();
      u = u.dot(along) * along;
    } else {
      u -= u.dot(nodes.slip_normal[a]) * nodes.slip_normal[a];
    }
  };
  // Whether the face normal lies along one of the node's slip normals.
  auto in_slip_plane = [&](std::size_t a, const Eigen::Vector3d& normal) {
    const double within = 0.99 * normal.norm();  // 8°
    return (slips(a) && std::abs(normal.dot(nodes.slip_normal[a])) > within) ||
           (second_slip(a) && std::abs(normal.dot(nodes.second_slip_normal[a])) > within);
  };

  // p = 0 held at outflow nodes and on the free surface: the nodes not on
  // a wall of the boundary faces that lie on no wall (a face of three wall
  // nodes) and on no slip plane (three slip nodes, the face in their plane).
  // surface_weight_: per node, ∫N_a n dA over its free-surface faces (the
  // P1 flux of its velocity through them, A·n/3 per face).
  const bool weak_surface = free_surface_distance_ > 0;
  held_.assign(n, 0);
  surface_.assign(n, 0);
  surface_weight_.assign(n, zero);
  surface_robin_.assign(n, 0.0);
  for (std::size_t a = 0; a < n; ++a) held_[a] = at_or(nodes.outflow, a, no);
  for (const auto& f : mesh.boundary_faces) {
    const std::size_t f0 = node(f[0]), f1 = node(f[1]), f2 = node(f[2]);
    if (nodes.wall[f0] && nodes.wall[f1] && nodes.wall[f2]) continue;
    const Eigen::Vector3d normal = (nodes.position[f1] - nodes.position[f0]).cross(nodes.position[f2] - nodes.position[f0]);
    if (in_slip_plane(f0, normal) && in_slip_plane(f1, normal) && in_slip_plane(f2, normal)) continue;
    // The Robin term (A/3)/d per node of the face, d = free_surface_distance
    // times the face's mean edge (weighted in step 2).
    const double size = ((nodes.position[f1] - nodes.position[f0]).norm() + (nodes.position[f2] - nodes.position[f1]).norm() +
                         (nodes.position[f0] - nodes.position[f2]).norm()) / 3;
    for (const std::size_t a : {f0, f1, f2})
      if (!nodes.wall[a]) {
        surface_[a] = 1;
        surface_weight_[a] += normal / 6;
        if (weak_surface)
          surface_robin_[a] += normal.norm() / 6 / (free_surface_distance_ * size);
        else
          held_[a] = 1;
      }
  }
  // A piece of fluid with no free surface and no outflow (a full, closed
  // container; a sliver cut off in a corner) fixes p only up to a constant:
  // one of its nodes is held as the gauge. held_or_surface_: where p = 0
  // holds strongly or weakly (and the first pressure holds it strongly).
  held_or_surface_.resize(n);
  for (std::size_t a = 0; a < n; ++a) held_or_surface_[a] = held_[a] || surface_[a];
  if (held_or_surface_ != gauge_flags_ || tetrahedra != gauge_tetrahedra_) {
    gauge_nodes_ = pieces_without_held_node(n, tetrahedra, held_or_surface_);
    gauge_flags_ = held_or_surface_;
    gauge_tetrahedra_ = tetrahedra;
  }
  for (const int a : gauge_nodes_) held_[node(a)] = held_or_surface_[node(a)] = 1;

  if (nodes.pressure.size() == n) {
    // Where p is held, pⁿ is 0 too: a node the remesh has just put on the
    // free surface would otherwise keep its old pressure in the predictor's
    // ∇pⁿ while δp = 0 there, and the step would apply a pressure the
    // boundary condition denies.
    for (std::size_t a = 0; a < n; ++a)
      if (held_or_surface_[a]) nodes.pressure[a] = 0;
  } else {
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
    poisson_.assemble(nodes.position, tetrahedra, held_or_surface_);
    nodes.pressure = poisson_.solve(rhs_);
  }

  // 1. Predictor.
  FluidStepReport report;
  explicit_terms(nodes, mesh, fluid, dt, report);
  rhs_.resize(n);
  held_values_.resize(n);
  guess_.resize(n);
  nodal_pressure_forces(tetrahedra, nodes.pressure);
  // (ρ/Δt)·M_L·u* + K_μ·u* = (ρ/Δt)·M_L·uⁿ + F − ∫N_a ∇pⁿ dV + M_L·(ρ·g + f),
  // K_μ = Σ_e μ_e·V_e·∇N_a·∇N_b the implicit half of the viscous stress (so
  // no viscous step limit: Delaunay's slivers would make an explicit one
  // arbitrarily small), F the explicit forces; one matrix, a solve per
  // component, walls held at their velocity: conjugate gradients started
  // from uⁿ, since ρ·M_L/Δt dominates the diagonal.
  viscous_.assemble(nodes.position, tetrahedra, nodes.wall, viscosity_, rho / dt, {}, elements_);
  predicted_.resize(n);
  for (int c = 0; c < 3; ++c) {
    for (std::size_t a = 0; a < n; ++a) {
      rhs_[a] = lumped_[a] * (rho / dt * nodes.velocity[a][c] + rho * gravity[c] + at_or(nodes.volume_force, a, zero)[c]) + forces_[a][c] +
                convection_[a][c] - pressure_forces_[a][c];
      held_values_[a] = at_or(nodes.wall_velocity, a, zero)[c];
      guess_[a] = nodes.velocity[a][c];
    }
    const std::vector<double> component = viscous_.solve(rhs_, held_values_, guess_);
    for (std::size_t a = 0; a < n; ++a) predicted_[a][c] = component[a];
  }
  for (std::size_t a = 0; a < n; ++a) {
    if (nodes.wall[a]) continue;
    if (!mesh.in_fluid[a]) predicted_[a] = nodes.velocity[a] + dt * gravity;  // a free node: ballistic,
    project_slip(a, predicted_[a]);                                          // but still on its slip planes
  }

  // 2. Pressure increment, stabilised by orthogonal sub-scales (Codina
  // 2000, Codina and Blasco 1997): the continuity equation gains
  // Σ_e τ_e·∫∇N_a·(∇pⁿ⁺¹ − Πⁿ) dV, with Πⁿ = M_L⁻¹·∫N ∇pⁿ the nodal
  // projection of the last pressure gradient, so that only the part of ∇p
  // the P1 space cannot represent (the checkerboard modes equal-order P1
  // would otherwise admit at steady state) is penalised; a linear pressure
  // (hydrostatic, Poiseuille) is not touched. With δp = pⁿ⁺¹ − pⁿ:
  //   Σ_e (1 + ρ·τ_e/Δt)·K_e·δp = −(ρ/Δt)·[∫N_a ∇·u* dV + Σ_e τ_e·V_e·∇N_a·(∇pⁿ_e − Π̄ⁿ_e)]
  // with δp = 0 (p stays 0) where held, and τ_e = (4·μ_e/h_e² + 2·ρ·|c̄_e|/h_e
  // + ρ/Δt)⁻¹ (the constants of Codina 2002 for linear elements, and the
  // time-step term of the dynamic sub-scales of Codina et al. 2007, which
  // bounds τ by Δt/ρ: without it a Lagrangian water node, c = 0, gets
  // τ = h²/(4μ), thousands of steps, and the penalty swamps the
  // divergence-free condition; h_e = (6√2·V_e)^⅓, the edge of the regular
  // tetrahedron of that volume).
  projection_.resize(n);
  for (std::size_t a = 0; a < n; ++a) projection_[a] = lumped_[a] > 0 ? Eigen::Vector3d(pressure_forces_[a] / lumped_[a]) : zero;
  std::fill(rhs_.begin(), rhs_.end(), 0.0);
  weights_.resize(elements_.size());
  // The Robin term of the weak surface carries the weight 1 + ρτ/Δt of the
  // Laplacian it closes: the mean of the node's tetrahedra.
  node_weight_.assign(weak_surface ? n : 0, 0.0);
  node_tetrahedra_.assign(weak_surface ? n : 0, 0);
  for_each_thread_block(n, [&](const ThreadBlock& block) {
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      const auto& t = tetrahedra[e];
      if (!block.owns_any(t)) continue;
      const P1Tetrahedron& el = elements_[e];
      const double size = element_size(el.volume);
      const double tau = 1 / (4 * viscosity_[e] / (size * size) + 2 * rho * convective_speed_[e] / size + rho / dt);
      const double weight = 1 + rho * tau / dt;
      if (block.owns(t[0])) weights_[e] = weight;
      double divergence = 0;
      Eigen::Vector3d fluctuation = zero;  // ∇pⁿ − Π̄ⁿ on the tetrahedron
      for (int b = 0; b < 4; ++b) {
        const std::size_t i = node(t[b]);
        divergence += el.gradient.row(b).dot(predicted_[i]);
        fluctuation += nodes.pressure[i] * el.gradient.row(b).transpose() - projection_[i] / 4;
      }
      for (int a = 0; a < 4; ++a) {
        if (!block.owns(t[a])) continue;
        rhs_[node(t[a])] -= rho / dt * el.volume * (divergence / 4 + tau * el.gradient.row(a).dot(fluctuation));
        if (weak_surface) {
          node_weight_[node(t[a])] += weight;
          ++node_tetrahedra_[node(t[a])];
        }
      }
    }
    if (weak_surface)
      for (int a = block.first; a < block.last; ++a)
        if (node_tetrahedra_[node(a)] > 0) surface_robin_[node(a)] *= node_weight_[node(a)] / node_tetrahedra_[node(a)];
  });
  if (weak_surface) {
    poisson_.assemble(nodes.position, tetrahedra, held_, weights_, 0, surface_robin_, elements_);
  } else {
    poisson_.assemble(nodes.position, tetrahedra, held_, weights_, 0, {}, elements_);
  }
  const std::vector<double> increment = poisson_.solve(rhs_);
  for (std::size_t a = 0; a < n; ++a) {
    nodes.pressure[a] = mesh.in_fluid[a] && !held_[a] ? nodes.pressure[a] + increment[a] : 0.0;
    if (!std::isfinite(nodes.pressure[a])) throw FluidDivergence(a, "non-finite pressure");
  }

  // 3. Correction with the lumped gradient of the increment.
  nodal_pressure_forces(tetrahedra, increment);
  wall_momentum_.assign(n, zero);
  for (std::size_t a = 0; a < n; ++a) {
    Eigen::Vector3d u = predicted_[a];
    if (!nodes.wall[a] && mesh.in_fluid[a]) {
      u -= dt / rho * pressure_forces_[a] / lumped_[a];
      project_slip(a, u);
    }
    if (nodes.wall[a]) wall_momentum_[a] = convection_[a] - rho * lumped_[a] / dt * (u - nodes.velocity[a]);
    if (!u.allFinite()) throw FluidDivergence(a, "non-finite velocity");
    nodes.velocity[a] = u;
  }
  if (volume_rate_target_) report.volume_correction_rate = correct_volume_rate(nodes, mesh, *volume_rate_target_);

  // 4. Motion.
  for (std::size_t a = 0; a < n; ++a) {
    if (!at_or(nodes.fixed, a, no)) nodes.position[a] += dt * nodes.velocity[a];
    report.max_speed = std::max(report.max_speed, nodes.velocity[a].norm());
  }
  report.convective_limit_s = convective_limit(nodes, mesh, rho);  // of the new state, for the next step
  const auto& timings = poisson_.last_timings();
  report.assemble_s = timings.assemble_s;
  report.factorise_s = timings.factorise_s;
  report.solve_s = timings.solve_s;
  return report;
}

double FractionalStep::correct_volume_rate(FluidNodes& nodes, const geometry::AlphaMesh& mesh, double target)
{
  // dV/dt of the P1 motion is the flux through the boundary faces,
  // Σ_f (A·n/3)·(u_0 + u_1 + u_2); the free-surface nodes (not outflow)
  // get λ along their surface normal (in their slip planes), one λ for all,
  // so that it becomes `target`.
  double rate = 0;
  for (const auto& f : mesh.boundary_faces) {
    const std::size_t f0 = node(f[0]), f1 = node(f[1]), f2 = node(f[2]);
    const Eigen::Vector3d normal = (nodes.position[f1] - nodes.position[f0]).cross(nodes.position[f2] - nodes.position[f0]);
    rate += normal.dot(nodes.velocity[f0] + nodes.velocity[f1] + nodes.velocity[f2]) / 6;
  }
  const char no = 0;
  std::vector<Eigen::Vector3d> direction(nodes.size(), Eigen::Vector3d::Zero());
  double response = 0;  // d(rate)/dλ
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    const bool takes = surface_[a] && !at_or(nodes.outflow, a, no);
    if (!takes || !mesh.in_fluid[a] || surface_weight_[a].squaredNorm() == 0) continue;
    Eigen::Vector3d d = surface_weight_[a].normalized();
    if (!nodes.slip_normal.empty() && nodes.slip_normal[a].squaredNorm() > 0) {
      d -= d.dot(nodes.slip_normal[a]) * nodes.slip_normal[a];
      if (!nodes.second_slip_normal.empty() && nodes.second_slip_normal[a].squaredNorm() > 0) {
        const Eigen::Vector3d along = nodes.slip_normal[a].cross(nodes.second_slip_normal[a]).normalized();
        d = d.dot(along) * along;
      }
    }
    direction[a] = d;
    response += d.dot(surface_weight_[a]);
  }
  if (!(response > 0)) return 0;
  const double lambda = (target - rate) / response;
  for (std::size_t a = 0; a < nodes.size(); ++a) nodes.velocity[a] += lambda * direction[a];
  return lambda * response;
}

double boundary_flow_rate(const FluidNodes& nodes, const geometry::AlphaMesh& mesh, const std::vector<char>& flagged)
{
  if (flagged.size() != nodes.size())
    throw std::invalid_argument("boundary_flow_rate: " + std::to_string(flagged.size()) + " flags for " + std::to_string(nodes.size()) + " nodes");
  double rate = 0;
  for (const auto& f : mesh.boundary_faces) {
    // Every face with a flagged node: at a patch's rim the faces that
    // reach beyond it carry flux too (their other nodes are walls).
    if (!flagged[node(f[0])] && !flagged[node(f[1])] && !flagged[node(f[2])]) continue;
    const Eigen::Vector3d& x0 = nodes.position[node(f[0])];
    const Eigen::Vector3d area = 0.5 * (nodes.position[node(f[1])] - x0).cross(nodes.position[node(f[2])] - x0);  // outward (AlphaMesh)
    const Eigen::Vector3d mean_velocity = (nodes.velocity[node(f[0])] + nodes.velocity[node(f[1])] + nodes.velocity[node(f[2])]) / 3;
    rate += mean_velocity.dot(area);
  }
  return rate;
}

}  // namespace millsim::pfem
