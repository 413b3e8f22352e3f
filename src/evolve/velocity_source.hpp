// Velocity sources of the evolution equation (15), x' = u (Sec. 2.3.2, 4.1):
// where the node velocities of asm_step / asm_mesh_velocities come from.
//
//  - LinearVelocity: a host linear flow u = u0 + G x (eq. 16);
//  - CallbackVelocity: a host function on arrays of points (called once per
//    evaluation, on the calling thread, never inside an OpenMP region);
//  - DropsVelocity: drops of viscosity ratio lambda with constant tension in
//    the imposed flow Ca G x, velocities from the boundary-integral equation
//    (17) with f = (kmin + kmax) n (18) over every surface of the mesh; normals
//    and curvatures from the local parabolic fits (src/geometry), warm-started
//    from the caller's last velocities.
//
// A source is immutable (shared by hosts across steps and meshes); the state
// a step carries (the warm start) belongs to the mesh and is passed in.
// Velocities are 3 doubles per vertex slot (x, y, z); deleted slots get 0.
// Units: lengths in drop radii, time in mu a / sigma, velocities in sigma / mu.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "asmesh/asmesh.h"
#include "core/surface_mesh.hpp"
#include "geometry/vertex_geometry.hpp"

namespace asmesh {

/// The parabolic-fit geometry of one configuration, computed on first use
/// (the drops source and the normal-velocity projection share it).
class GeometryCache {
 public:
  explicit GeometryCache(const SurfaceMesh& mesh) : mesh_(mesh) {}
  const VertexGeometry& get();
  /// Throws Error(ASM_E_INVALID_MESH) naming the first vertex whose fit
  /// failed (status other than ok / not converged): its normal and
  /// curvatures would be placeholders.
  const VertexGeometry& checked();

 private:
  const SurfaceMesh& mesh_;
  std::optional<VertexGeometry> geo_;
  bool checked_ = false;
};

/// Inputs of one evaluation besides the mesh.
struct VelocityRequest {
  double time = 0.0;
  double bem_tolerance = 1e-8;  ///< relative residual of the drop solver
  int bem_max_iterations = 200;
  /// Initial guess of an iterative source (3 per vertex slot); ignored when
  /// null or of another size.
  const std::vector<double>* warm = nullptr;
};

struct VelocityStats {
  int iterations = 0;     ///< drop-solver operator applications
  double residual = 0.0;  ///< final relative residual (0 where explicit)
};

class VelocitySource {
 public:
  virtual ~VelocitySource() = default;
  /// Writes the velocity of every vertex slot of `mesh` into u (resized to
  /// 3 * vertex_slots). Throws Error: ASM_E_CALLBACK (a host callback failed
  /// or gave a non-finite value, naming the vertex), ASM_E_NOT_CONVERGED (the
  /// drop solver's cap), ASM_E_INVALID_MESH (a fit failed).
  virtual VelocityStats evaluate(const SurfaceMesh& mesh, const VelocityRequest& request,
                                 GeometryCache& geometry, std::vector<double>& u) const = 0;
};

/// u = u0 + G x.
class LinearVelocity final : public VelocitySource {
 public:
  /// Throws Error(ASM_E_INVALID_ARGUMENT) for a non-finite coefficient.
  LinearVelocity(const Eigen::Matrix3d& gradient, const Eigen::Vector3d& u0);
  VelocityStats evaluate(const SurfaceMesh& mesh, const VelocityRequest& request,
                         GeometryCache& geometry, std::vector<double>& u) const override;

 private:
  Eigen::Matrix3d grad_;
  Eigen::Vector3d u0_;
};

/// The host's asm_velocity_fn: called once per evaluation with the live
/// vertices in index order (n points), on the calling thread.
class CallbackVelocity final : public VelocitySource {
 public:
  /// Throws Error(ASM_E_INVALID_ARGUMENT) for a null function.
  CallbackVelocity(asm_velocity_fn fn, void* user_data);
  VelocityStats evaluate(const SurfaceMesh& mesh, const VelocityRequest& request,
                         GeometryCache& geometry, std::vector<double>& u) const override;

 private:
  asm_velocity_fn fn_;
  void* user_data_;
};

/// Drops in Stokes flow, eq. (17)-(18).
///
/// Flux correction (on by default): both fluids are incompressible, so the
/// exact velocity has zero net flux through every drop surface; the
/// discrete one has an O(1/N) flux (5e-4 of the volume per unit time on a
/// 642-node 1.25:0.8:1 ellipsoid), which is removed per surface as
/// u <- u - n <n, u>_w / <n, n>_w (node weights w of the quadrature): the
/// expansion eigensolution purged from the velocity itself (Sec. 4.1.1).
/// It changes u by O(1/N) and cuts the volume drift of a drop in shear
/// about tenfold (docs/evolve.md).
class DropsVelocity final : public VelocitySource {
 public:
  /// Throws Error(ASM_E_INVALID_ARGUMENT) for lambda outside (0, inf), a
  /// non-finite Ca or gradient, or a gradient with a trace (eq. (17) needs
  /// an incompressible imposed flow).
  DropsVelocity(const Eigen::Matrix3d& gradient, double capillary_number, double lambda,
                bool flux_correction = true);
  VelocityStats evaluate(const SurfaceMesh& mesh, const VelocityRequest& request,
                         GeometryCache& geometry, std::vector<double>& u) const override;
  double lambda() const { return lambda_; }

 private:
  Eigen::Matrix3d grad_;
  double ca_, lambda_;
  bool flux_correction_;
};

}  // namespace asmesh
