// Second-order time stepping of the evolution equation (15), x' = u
// (Sec. 2.3.2; Sec. 4.1.1: "second-order time stepping ... with time step
// controlled by the capillary-stability criterion dt << mu l_min / sigma").
//
// Heun's method (explicit trapezoid rule):
//
//     v0 = V(x0, t),   x1 = x0 + dt v0,
//     v1 = V(x1, t + dt),   x2 = x0 + dt (v0 + v1) / 2,
//
// with V = u (the source's velocity) or, with normal_velocity, V = n (n . u)
// (n the normal of a cubic fit over the node's two rings, third order,
// two_ring_cubic_normals; the net flux it adds against the parabolic fits'
// normals removed per surface): the surface
// moves the same, since tangential motion only slides nodes along it, and
// node placement is left to the remesher. After each stage the step is
// checked for folds: a triangle whose normal turns by 90 degrees or more
// against the start of the step, a degenerate triangle, or a surface volume
// <= 0 fails with ASM_E_INVALID_MESH ("take a smaller dt"). The mesh is
// changed only when the whole step succeeds. See docs/evolve.md.
#pragma once

#include <vector>

#include "core/surface_mesh.hpp"
#include "evolve/velocity_source.hpp"

namespace asmesh {

struct StepOptions {
  double dt = 0.0;  ///< > 0 and finite
  bool normal_velocity = true;
  double bem_tolerance = 1e-8;
  int bem_max_iterations = 200;
  int max_threads = 0;  ///< OpenMP cap for the call; 0 = the host's setting
};

struct StepResult {
  double dt = 0.0;
  long iterations = 0;     ///< drop-solver operator applications, both stages
  double residual = 0.0;   ///< the larger final residual of the two stages
  double max_speed = 0.0;  ///< max |u| (full velocity) over the nodes and both stages
  double seconds_velocity = 0.0;
};

/// Length of the shortest edge of the mesh (l_min of Sec. 4.1.1).
double shortest_edge(const SurfaceMesh& mesh);

/// dt = factor * l_min, the automatic step (in units of mu a / sigma with
/// lengths in a). Throws Error(ASM_E_INVALID_ARGUMENT) for factor <= 0.
double automatic_time_step(const SurfaceMesh& mesh, double factor);

/// \brief One Heun step of eq. (15) from time `time`: moves the nodes of
///        `mesh` (connectivity unchanged).
/// \param warm  the source's last full velocities (3 per vertex slot), used
///              as the drop solver's initial guess and replaced by the
///              velocities of the second stage; may be null.
/// Strong guarantee: on any Error the mesh and *warm are unchanged. Throws
/// Error: ASM_E_INVALID_ARGUMENT (dt), ASM_E_INVALID_MESH (a fold, naming the
/// triangle or surface and stage), and whatever the source throws.
StepResult heun_step(SurfaceMesh& mesh, const VelocitySource& source, double time,
                     const StepOptions& options, std::vector<double>* warm = nullptr);

/// Velocities of `source` at the current nodes (3 per vertex slot), full
/// velocity, without moving anything (asm_mesh_velocities).
VelocityStats evaluate_velocity(const SurfaceMesh& mesh, const VelocitySource& source, double time,
                                const StepOptions& options, const std::vector<double>* warm,
                                std::vector<double>& u);

}  // namespace asmesh
