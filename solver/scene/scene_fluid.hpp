#pragma once
// The [fluid] section of a scene: its typed settings, the checks that
// involve other sections (the domain, what the fluid cannot meet yet), and
// the time step of a fluid-only run.

#include "scene.hpp"
#include "scene_issues.hpp"

#include <optional>

namespace millsim::scene {

// The settings of [fluid]: a box of fluid in the domain, or with a mill
// the fluid that fills its chamber; problems go to `issues`.
FluidSettings fluid_settings(const ResolvedScene& r, const std::optional<Box>& domain, const std::optional<MillSettings>& mill,
                             const Vector3& gravity, SceneIssues& issues);

// The fluid's step (paper Sec. 3.2: Lagrangian nodes must not cross an
// element in one step): simulation.time_step when `given`, or courant·h/U
// with U the speed estimate of fluid_settings. A given step above h/U
// (Courant number 1 on that estimate) is refused unless forced; the run
// checks the real limit. Empty, with the problem in `issues`, when there is
// none.
std::optional<double> fluid_time_step(const ResolvedScene& r, const FluidSettings& f, bool given, SceneIssues& issues);

}  // namespace millsim::scene
