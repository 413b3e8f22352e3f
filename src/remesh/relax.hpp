// Mesh relaxation: the spring dynamics of eq. (9), integrated to second
// order (Heun) with step relax_step and stopped by eq. (11) (A.1.1).
//
// Normalisation (docs/remesher.md): tensions are divided by the target,
//     xdot_i = P_i . sum_j e_ij (l_ij - l0_ij) / l0_ij          (dimensionless)
// and node i moves by dt * l0'(i) * xdot_i per step, so dt = 0.25 and the
// equilibration parameter eps = 0.05 of eq. (11) are dimensionless, as in
// the paper's unit-radius drops, at any scale and resolution.
//
// Compression cap (docs/remesher.md): a spring network compressed below
// about half its rest length is unstable against folding (its transverse
// stiffness gamma / l turns the node stiffness negative), which happens when
// a mesh much finer than the target is relaxed before the subtractions have
// coarsened it. So each edge of node i pulls toward
//     l0_eff = min(l0, kCompressionCap * lbar_i),
// lbar_i the mean length of i's edges, and i's step length scale is
// min(l0'(i), kCompressionCap * lbar_i). Where the mesh is near its target
// (l ~ l0) nothing changes; over-resolved regions relax toward the right
// relative node distribution while eq. (12) removes their surplus.
//
// Fold guard: a node whose step folds its star (a triangle turning more than
// 78 degrees from the node's normal, and worse than before the step) goes
// back to where the step began; steps that unfold a star are allowed. Such
// a held node is left out of the test of eq. (11) in the next step: it
// cannot move without folding the mesh (docs/remesher.md). Since
// reconnection runs inside the relaxation (restructure.cpp) no node is held
// at the end of any measured case; the guard (and the cap) still act while
// strongly over-resolved regions are coarsened, and removing either folds
// those meshes (measured, docs/remesher.md).
//
// Step limit: no node moves by more than kMaxMove times its shortest edge in
// one step, so that a node next to a very short edge (just after a
// subtraction or addition) cannot jump over its neighbours and fold the mesh.
// Near equilibrium (|xdot| < 0.5) steps are far below the limit.
//
// Every step is Jacobi-style (all velocities from the same positions), so
// results do not depend on the number of threads.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/surface_mesh.hpp"
#include "remesh/frozen_surface.hpp"
#include "remesh/node_state.hpp"
#include "remesh/targets.hpp"

namespace asmesh {

struct RelaxOptions {
  double step = 0.25;     ///< dt (A.1.1)
  double epsilon = 0.05;  ///< eq. (11)
  int max_iterations = 50;
};

struct RelaxResult {
  int iterations = 0;      ///< Heun steps taken
  double max_speed = 0;    ///< max |xdot| at the last evaluation (before the last step)
  bool converged = false;  ///< eq. (11) holds (over the nodes not held by the fold guard)
  long held = 0;           ///< nodes the fold guard held back in the last step (global only)
};

/// The compression cap above: springs pull toward at most this times the
/// node's mean edge length.
constexpr double kCompressionCap = 1.3;
/// The step limit above.
constexpr double kMaxMove = 0.3;
/// StepScale::move(): the largest dt * length * stiffness stepped in full.
constexpr double kStableStep = 1.8;
/// relax_active(): a node that took the last step keeps stepping while its
/// speed is at least kSettle * epsilon (hysteresis: it settles below eq. 11's
/// bound instead of stopping right at it).
constexpr double kSettle = 0.5;

/// What a node needs for its step besides its velocity.
struct StepScale {
  double length = 0;     ///< l0'(v), capped: the step is dt * length * xdot
  double max_move = 0;   ///< kMaxMove * shortest edge
  double stiffness = 0;  ///< estimate of d|xdot| / d|x| at the node (see move())
  /// The displacement for velocity u over step dt, limited to max_move; none
  /// where it is not finite (a velocity of a diverged or collapsed star).
  /// Heun's step is stable for dt * length * stiffness up to 2; a node
  /// next to kept nodes (remesh/features.hpp) whose star is stiffer (many
  /// stretched springs: a node of Nc 13 left among kept nodes, which
  /// oscillated at |xdot| 1.2-3 for 90 passes) steps by kStableStep /
  /// (dt * length * stiffness) of its step. Elsewhere stiffness is 0 (no
  /// limit): ordinary stars stay below it (Nc 6 at rest: 0.75), and the few
  /// stretched ones of bulk refinement converge without it.
  Vec3 move(double dt, const Vec3& u) const {
    Vec3 d = dt * length * u;
    const double z = dt * length * stiffness;
    if (z > kStableStep) d *= kStableStep / z;
    const double n = d.norm();
    if (n <= max_move) return d;
    return std::isfinite(n) && max_move > 0 ? Vec3(d * (max_move / n)) : Vec3::Zero();
  }
};

/// Dimensionless velocity of node v, eq. (9) with normalised tensions; sets
/// *scale for its step.
Vec3 node_velocity(const SurfaceMesh& mesh, const NodeState& state, const Targets& t, index_t v,
                   StepScale* scale = nullptr);

/// Relaxes every node (OpenMP). Targets are recomputed at each step from
/// rho0 sampled at the nodes.
RelaxResult relax_global(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state,
                         Targets& targets, const RelaxOptions& options);

/// State of relax_active() kept between its calls.
struct ActiveRelaxScratch {
  std::vector<double> speed;       ///< |xdot| of each node at its last evaluation
  std::vector<std::uint8_t> held;  ///< held by the fold guard in its last step
  std::vector<index_t> eval, fast, moving, refresh;
  std::vector<Vec3> x0, v1;
  std::vector<StepScale> len;
  std::vector<Vec3> n0;  ///< normals at the step start (the fold guard's "before")
  std::vector<std::uint8_t> revert;
  std::vector<std::uint32_t> eval_stamp;  ///< round of a node's last evaluation
  std::vector<std::uint8_t> stepped;      ///< took the last step (see kSettle)
  std::vector<index_t> prev_moving;
  std::uint32_t round = 0;
  Marks marks;
};

/// eq. (9)-(11) on the nodes that can move: the work-list form of
/// relax_global() (docs/remesher.md, "O(N): work lists"). The velocities of
/// the nodes in activity.relax (taken) are evaluated; those at or above
/// epsilon (not held by the fold guard) and their neighbours take a Heun
/// step (Jacobi, as relax_global); the nodes whose velocity that changes
/// (their neighbours and, through the refreshed targets, four rings) are
/// evaluated next; until no node is at or above epsilon (eq. 11: every
/// other node's last evaluation is still valid, nothing around it changed)
/// or max_iterations. Moved nodes are touched (retarget, flip, scan). Nodes
/// still fast at the iteration cap are left in activity.relax.
/// RelaxResult::held counts nodes held in the last step; iterations the
/// steps taken; `node_steps` (if given) gets the node updates summed over them.
RelaxResult relax_active(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state,
                         Targets& targets, Activity& activity, const RelaxOptions& options,
                         ActiveRelaxScratch& scratch, long* node_steps = nullptr);

/// Scratch of relax_local, reused between calls.
struct LocalRelaxScratch {
  std::vector<Vec3> x0, v1, x1;
  std::vector<StepScale> len;
  std::vector<double> fold0;
  std::vector<index_t> refresh;
  Marks marks;
};

/// Relaxes only `nodes` (a region S_loc after a topological change, A.1.1);
/// the rest of the mesh holds still. Targets around them are refreshed.
RelaxResult relax_local(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state,
                        Targets& targets, const std::vector<index_t>& nodes,
                        const RelaxOptions& options, LocalRelaxScratch& scratch);

/// Mesh energy E = 1/2 sum over edges of (l - l0)^2, eq. (1)-(2), and the
/// largest |l / l0 - 1|.
struct EnergyStats {
  double energy = 0;
  double max_rel = 0;
};
EnergyStats mesh_energy(const SurfaceMesh& mesh, const Targets& t);

}  // namespace asmesh
