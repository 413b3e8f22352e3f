// The two boundary integrals of eq. (17), discretised by the trapezoid rule
// on the nodes with singularity subtraction (Sec. 4.1.1; Zinchenko, Rother &
// Davis 1997), behind one small interface so that a fast multipole version
// can replace the O(N^2) direct sum.
//
// Normalisation (docs/bem.md derives it). With r = x' - x (source minus
// target), r = |r| and outward normals n,
//
//     G(r) = (I/r + r r / r^3) / (8 pi),      T(r) = (3 / (2 pi)) r r r / r^5,
//
// eq. (17) holds exactly as printed. These are Pozrikidis' (1992) kernels
// with his factors folded in: G = G_P / (8 pi), T = -T_P / (4 pi) with
// T_P(r) = -6 r r r / r^5. Over a closed surface S and a target x,
//
//     integral_S G(x' - x) . n(x') dS' = 0                        (any x),
//     PV integral_S T(x' - x) . n(x') dS' = I (x on S), 2 I (x inside), 0 (outside).
//
// Singularity subtraction (x = x_i a node of surface S_i):
//
//   single layer   integral G . f dS', f = kappa n (eq. 18):
//       sum over own-surface nodes j != i of  w_j G(x_j - x_i) . n_j (kappa_j - kappa_i)
//     + sum over other-surface nodes j    of  w_j G(x_j - x_i) . n_j kappa_j
//   double layer   PV integral [T . v] . n dS':
//       sum over own-surface nodes j != i of  w_j [T(x_j - x_i) . (v_j - v_i)] . n_j  +  v_i
//     + sum over other-surface nodes j    of  w_j [T(x_j - x_i) . v_j] . n_j
//
// The subtracted integrands are bounded near x_i, so leaving out the node's
// own term (j = i) costs O(w_i) = O(h^2) locally and keeps the O(1/N) accuracy
// of the rule. Other surfaces need no subtraction: their integrands are
// smooth while the surfaces are apart (ill-resolved only when the gap is
// below the node spacing).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <cstring>

#include "bem/surface_data.hpp"

namespace asmesh {

/// G = kStokesletFactor (I/r + r r/r^3).
constexpr double kStokesletFactor = 0.039788735772973833942;  // 1 / (8 pi)
/// T = kStressletFactor r r r / r^5, r = x' - x.
constexpr double kStressletFactor = 0.47746482927568600731;  // 3 / (2 pi)

/// 1/sqrt(x) for normal x > 0, to about 1.5 ulp (max relative error 3.2e-16
/// measured): a bit-level seed (relative error < 3.5%) and four Newton steps
/// y <- y (3/2 - x/2 y^2), each squaring the error. Branch-free and made of
/// multiply-adds only, so that loops calling it vectorise (unlike
/// 1.0 / std::sqrt under -fmath-errno).
inline double inverse_sqrt(double x) {
  std::uint64_t i;
  std::memcpy(&i, &x, sizeof i);
  i = 0x5FE6EB50C7B537A9ull - (i >> 1);
  double y;
  std::memcpy(&y, &i, sizeof y);
  const double h = 0.5 * x;
  y = y * (1.5 - h * y * y);
  y = y * (1.5 - h * y * y);
  y = y * (1.5 - h * y * y);
  y = y * (1.5 - h * y * y);
  return y;
}

/// Reference kernels (scalar, for tests and off-surface evaluation).
/// G(r) . a
Eigen::Vector3d stokeslet_apply(const Eigen::Vector3d& r, const Eigen::Vector3d& a);
/// [T(r) . v] . n, i.e. T_ijk v_j n_k.
Eigen::Vector3d stresslet_apply(const Eigen::Vector3d& r, const Eigen::Vector3d& v,
                                const Eigen::Vector3d& n);

/// The discretised single- and double-layer operators on the nodes of one
/// set of surfaces. Results are deterministic: each target's sum is formed
/// by one thread in a fixed order, so any thread count gives the same bits.
class StokesOperator {
 public:
  virtual ~StokesOperator() = default;
  /// The nodes the operator acts on.
  virtual const BemSurfaceData& data() const = 0;
  /// out_i = integral G(x' - x_i) . f(x') dS' with f = kappa n (the data's
  /// normals and curvature sums), subtracted as in the header comment.
  virtual void apply_single(NodeVectors& out) const = 0;
  /// out_i = PV integral [T(x' - x_i) . v(x')] . n(x') dS', subtracted.
  /// `out` must not be `v`.
  virtual void apply_double(const NodeVectors& v, NodeVectors& out) const = 0;
  /// Both in one pass (the default calls the two).
  virtual void apply_single_double(const NodeVectors& v, NodeVectors& single,
                                   NodeVectors& dbl) const;
};

/// Direct O(N^2) summation: OpenMP over targets (the host's thread
/// settings), SIMD over sources.
class DirectStokesOperator final : public StokesOperator {
 public:
  /// Takes the data (moved or copied in). Throws Error(ASM_E_INVALID_ARGUMENT)
  /// if the arrays are inconsistent (BemSurfaceData::index_surfaces()).
  explicit DirectStokesOperator(BemSurfaceData data);
  const BemSurfaceData& data() const override { return d_; }
  void apply_single(NodeVectors& out) const override;
  void apply_double(const NodeVectors& v, NodeVectors& out) const override;
  void apply_single_double(const NodeVectors& v, NodeVectors& single,
                           NodeVectors& dbl) const override;

 private:
  BemSurfaceData d_;
  std::vector<double> wnx_, wny_, wnz_;  // w n, the weighted normals
};

}  // namespace asmesh
