// Node velocities of drop interfaces from the boundary-integral equation
// (17) with the traction jump (18) (Sec. 4.1), for one or more drops of
// viscosity ratio lambda in an imposed linear flow.
//
//     u = 2/(l+1) Ca u_inf - 2/(l+1) S f + (l-1)/(l+1) K u         (eq. 17)
//
// S: single layer of f = kappa n, K: double layer (bem/stokes_operator.hpp).
// lambda = 1: u is explicit. lambda != 1: the second-kind equation is solved
// iteratively (Picard iteration as in the paper, or GMRES) on the deflated
// operator K~ = K - P + Q, where, per drop, P is the weighted-L2 projector
// onto the 6 rigid-body motions (eigenvalue +1 of K, the lambda -> infinity
// singularity) and Q v = n <n, v> / <n, n> removes the expansion mode
// (eigenvalue -1, n its left eigenvector; the lambda -> 0 singularity).
// The solution of the deflated equation v gives u = v + k/(1-k) P v with
// k = (l-1)/(l+1) (Wielandt deflation; docs/bem.md). Converges for
// 0 < lambda < infinity, uniformly.
//
// Units: lengths in drop radii, time in mu a / sigma, velocities in sigma/mu.
#pragma once

#include <Eigen/Core>

#include "bem/stokes_operator.hpp"
#include "bem/surface_data.hpp"

namespace asmesh {

/// Imposed flow u_inf(x) = u0 + grad x (a linear flow; G = 1 so that the
/// strain rate is carried by Ca).
struct LinearFlow {
  Eigen::Vector3d u0 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d grad = Eigen::Matrix3d::Zero();

  static LinearFlow none() { return {}; }
  /// Simple shear u = y e_x.
  static LinearFlow shear();
  /// Axisymmetric strain (u_r, u_z) = (-r/2, z): grad = diag(-1/2, -1/2, 1).
  static LinearFlow axisymmetric_strain();
  /// Planar extension u = (x, -y, 0).
  static LinearFlow planar_extension();
  Eigen::Vector3d operator()(const Eigen::Vector3d& x) const { return u0 + grad * x; }
};

enum class BemIteration {
  kPicard,  ///< v <- b + k K~ v (the paper's iteration)
  kGmres,   ///< restarted GMRES on (I - k K~) v = b
};

struct BemSolveParams {
  double lambda = 1.0;  ///< viscosity ratio, finite and > 0
  double ca = 0.0;      ///< capillary number (multiplies the imposed flow)
  LinearFlow flow;
  BemIteration iteration = BemIteration::kGmres;
  /// Converged when the weighted residual norm of the deflated equation,
  /// |b - (I - k K~) v|_w, is <= tolerance |b|_w (|a|_w^2 = sum w_i |a_i|^2).
  double tolerance = 1e-10;
  int max_iterations = 200;  ///< cap on operator applications (matvecs)
  int gmres_restart = 40;
  /// Use the velocity passed in as the initial guess (e.g. the last time
  /// step's); otherwise start from the explicit part b.
  bool warm_start = false;
  /// Purge the rigid-body and expansion modes. Off only to demonstrate
  /// why they are purged.
  bool deflate = true;
};

struct BemSolveResult {
  int iterations = 0;     ///< double-layer applications
  double residual = 0.0;  ///< final relative residual (0 for lambda = 1)
};

/// u_inf at every node.
void imposed_velocity(const BemSurfaceData& data, const LinearFlow& flow, NodeVectors& out);

/// Solves eq. (17) for the node velocities u (node order of op.data()).
/// With warm_start, u on entry is the initial guess (size must match).
/// Throws Error(ASM_E_INVALID_ARGUMENT) for lambda outside (0, inf), a
/// non-finite Ca or flow, a bad tolerance or caps; Error(ASM_E_NOT_CONVERGED)
/// if max_iterations is reached (u then holds the last iterate).
BemSolveResult solve_bem_velocity(const StokesOperator& op, const BemSolveParams& params,
                                  NodeVectors& u);

/// The deflation pieces, exposed for tests: per surface, P v (rigid-body
/// projection, weighted L2) and Q v = n <n, v>_w / <n, n>_w.
void rigid_projection(const BemSurfaceData& data, const NodeVectors& v, NodeVectors& out);
void normal_projection(const BemSurfaceData& data, const NodeVectors& v, NodeVectors& out);

}  // namespace asmesh
