// Local parabolic representation of a surface known only by its nodes.
//
// At a node x0 with nearby nodes x_j (its one ring, Nc >= 5, optionally more)
// the surface is fitted in a local orthonormal frame (t1, t2, n) by the height
//
//     w(u, v) = a u^2 + b u v + c v^2 + d u + e v          (node at the origin)
//
// by weighted least squares over the x_j; the frame is then rotated so that
// the fitted surface is tangent to it at the node (n <- n - d t1 - e t2,
// normalised; Anderson-mixed to converge faster) and the fit repeated until
// |d|, |e| < tol. This is the local
// paraboloid of Zinchenko, Rother & Davis, Phys. Fluids 9 (1997) 1493, used by
// Cristini, Blawzdziewicz & Loewenberg, J. Comput. Phys. 168 (2001) 445 for
// the normals and curvatures of eq. (18) and for the surface onto which the
// remesher places new and relaxed nodes (Sec. 2.3.1, A.1.2).
//
// Sign convention. The normal keeps the side of the caller's guess (give the
// outward one). A principal curvature is positive where the surface bends
// away from the normal: a sphere of radius R with its outward normal has
// kmin = kmax = +1/R, and curvature_sum() = kmin + kmax = 2/R = div_s(n), the
// factor of the paper's traction jump f = (kmin + kmax) n, eq. (18). Note
// that this is the SUM, twice the conventional mean curvature.
//
// Everything here is a pure function of points: no mesh, no allocation, no
// exceptions (degenerate input gives a status and finite placeholder values,
// never NaN). See docs/geometry.md for the method and its measured accuracy.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace asmesh {

/// Outcome of fit_paraboloid().
enum class FitStatus : std::uint8_t {
  kOk = 0,          ///< converged: |d|, |e| < slope_tol
  kNotConverged,    ///< iteration cap reached; the last (finite) fit is returned
  kTooFewPoints,    ///< fewer than 5 points with positive weight
  kIllConditioned,  ///< the points do not determine the 5 coefficients
                    ///< (collinear, on a conic through x0, or a poor guess)
  kInvalidInput,    ///< non-finite input, zero normal guess, points at x0 only
};

/// Short English name of a status ("ok", "not converged", ...).
const char* to_string(FitStatus status);

/// Tuning of fit_paraboloid(). The defaults are what compute_vertex_geometry
/// uses; all quantities are dimensionless.
struct FitOptions {
  /// Converged when max(|d|, |e|) < slope_tol (the tangent slope, radians).
  double slope_tol = 1e-10;
  /// Cap on the number of least-squares solves (frame updates + 1).
  int max_iterations = 10;
  /// Ill-conditioned when the reciprocal condition number (1-norm estimate)
  /// of the column-equilibrated 5x5 normal matrix falls below this. The
  /// matrix is formed from coordinates divided by the RMS neighbour distance,
  /// so the test does not depend on the mesh size. One rings of icospheres
  /// and ellipsoids give 0.1 .. 0.75; 1e-4 (a design matrix condition number
  /// of about 100) rejects rings that would amplify the fit's truncation
  /// error by more than that, so that compute_vertex_geometry moves them to
  /// the two-ring fit.
  double min_rcond = 1e-4;
  /// Also fit the coefficient m of the osculating-quadric term: the height
  /// solves w = F + m w^2, F the paraboloid above (docs/geometry.md,
  /// "Quadric term"). Exact for spheres, and for any quadric of revolution
  /// at its axis (the tips of spheroids), where the paraboloid alone misses
  /// the quartic part and overestimates the curvature by about
  /// (kappa r)^2 / 4 at ring radius r. It needs points at two or more
  /// distances from the node (the first and second rings); where they do
  /// not determine m (a flat patch, a ring at one radius) or the term would
  /// exceed half the paraboloid's height at a point, the fit is the plain
  /// paraboloid (m = 0).
  bool quadric = false;
  /// The quadric fit is kept only where the points resolve the surface:
  /// kappa h <= this, kappa the fit's largest |principal curvature| and h
  /// the RMS distance of the points (the two rings of a coarse mesh on a
  /// strongly curved surface span beyond what the model describes).
  double quadric_max_kappa_h = 1.0;
};

/// The fitted surface: frame, origin and coefficients of
/// F(u, v) = a u^2 + b u v + c v^2 + d u + e v (+ the cubic terms), and the
/// height w(u, v) = F for m = 0, else the root of w = F + m w^2 nearest F,
/// w = 2 F / (1 + sqrt(1 - 4 m F)) (continued linearly in F where
/// 1 - 4 m F < 1/4, so that w is defined and C1 everywhere). A point with
/// local coordinates (u, v, w) is origin + u t1 + v t2 + w n. The frame is
/// right-handed (t1 x t2 = n) and n is the frame of the final fit, so d and e
/// are below the slope tolerance when the fit converged.
struct LocalFit {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d t1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d t2 = Eigen::Vector3d::UnitY();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double a = 0, b = 0, c = 0, d = 0, e = 0;
  /// Cubic terms c30 u^3 + c21 u^2 v + c12 u v^2 + c03 v^3 (add_cubic_terms;
  /// 0 for a plain paraboloid). They do not change the curvature at the node.
  double c30 = 0, c21 = 0, c12 = 0, c03 = 0;
  /// Quadric term (FitOptions::quadric; 0 for a plain paraboloid). It does
  /// not change the curvature at the node. A sphere of radius R with its
  /// outward normal: m = -1/(2R).
  double m = 0;

  /// Local coordinates (u, v, w) of a global point.
  Eigen::Vector3d to_local(const Eigen::Vector3d& p) const;
  /// Global point with local coordinates (u, v, w).
  Eigen::Vector3d to_global(double u, double v, double w) const;
};

/// Principal curvatures and directions of a fitted surface at one point.
struct SurfaceCurvature {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit, side of LocalFit::n
  double kmin = 0, kmax = 0;                           ///< kmin <= kmax, see sign convention
  Eigen::Vector3d dir_min = Eigen::Vector3d::UnitX();  ///< unit tangent, direction of kmin
  Eigen::Vector3d dir_max = Eigen::Vector3d::UnitY();  ///< unit tangent, direction of kmax

  /// kmin + kmax = div_s(n), the curvature of eq. (18). Twice the mean curvature.
  double curvature_sum() const { return kmin + kmax; }
  double gaussian_curvature() const { return kmin * kmax; }
};

/// Result of fit_paraboloid(): the fit and the geometry at the node.
struct FitResult : SurfaceCurvature {
  FitStatus status = FitStatus::kInvalidInput;
  int iterations = 0;       ///< least-squares solves performed
  LocalFit fit;             ///< the final fit (valid when ok() or kNotConverged)
  double rcond = 0;         ///< see FitOptions::min_rcond (of the last solve)
  double rms_residual = 0;  ///< weighted RMS of the height residuals (length)
  bool quadric = false;     ///< the quadric term was fitted (FitOptions::quadric)

  bool ok() const { return status == FitStatus::kOk; }
};

/// \brief Fits the local paraboloid at x0 and returns normal, principal
///        curvatures and directions there.
/// \param x0           the node (origin of the fit; the fit passes through it)
/// \param pts          n neighbouring points (one ring, optionally second ring)
/// \param n            number of points; at least 5 with positive weight
/// \param normal_guess initial normal, e.g. the area-weighted normal of the
///                     adjacent triangles; need not be unit. Its side is kept:
///                     the result has normal . normal_guess > 0.
/// \param options      tolerances
/// \param weights      optional per-point weights (>= 0, n of them); nullptr
///                     means all 1. Zero-weight points are ignored.
/// On a status other than kOk / kNotConverged, the geometry fields hold finite
/// placeholders (normal = the normalised guess or +z, curvatures 0).
FitResult fit_paraboloid(const Eigen::Vector3d& x0, const Eigen::Vector3d* pts, int n,
                         const Eigen::Vector3d& normal_guess, const FitOptions& options = {},
                         const double* weights = nullptr);

/// \brief Adds the cubic terms to a converged fit from the neighbours' heights
///        and fitted normals (a cubic Hermite correction; docs/geometry.md,
///        "Cubic terms"): c30..c03 and the slopes d, e by least squares over
///        the heights z_j - (a u^2 + b u v + c v^2) and the slopes of the
///        neighbours' normals, with a, b, c (the curvature at the node) kept.
/// \param pts, normals n neighbouring points (those of the fit) and their
///        unit normals. Returns false, the fit unchanged, if they do not
///        determine the six coefficients (rcond < 1e-6, or fewer than 3
///        points with a normal within 70 degrees of the fit's).
bool add_cubic_terms(LocalFit& fit, const Eigen::Vector3d* pts, const Eigen::Vector3d* normals,
                     int n);

/// \brief Normal at the node of a third-order graph: w = d u + e v + a u^2 +
///        b u v + c v^2 + c30 u^3 + c21 u^2 v + c12 u v^2 + c03 v^3 fitted by
///        unweighted least squares to n points in the frame of `fit` (a
///        converged fit at the node, which is the origin; the fit itself is
///        not changed). For the first and second rings (docs/geometry.md,
///        "Cubic two-ring normal"): the slope error is third order in the
///        spacing where the paraboloid's is second (its cubic aliasing).
/// Returns false, `normal` unchanged, if the points do not determine the
/// nine coefficients (fewer than 12, or a pivot below 1e-8 of the largest
/// in the equilibrated normal equations) or the tangent plane tilts by more
/// than 0.1 rad from the fit's.
bool cubic_graph_normal(const LocalFit& fit, const Eigen::Vector3d* pts, int n,
                        Eigen::Vector3d& normal);

/// Height w(u, v) of the fitted surface over its tangent plane (local coordinates).
double fit_height(const LocalFit& fit, double u, double v);

/// Global point of the fitted surface over local (u, v).
Eigen::Vector3d fit_point(const LocalFit& fit, double u, double v);

/// Normal, principal curvatures and directions of the fitted surface at (u, v)
/// (at (0, 0) this is what fit_paraboloid reports). Exact for the paraboloid,
/// with its full metric (first fundamental form), not only the Hessian.
SurfaceCurvature fit_curvature(const LocalFit& fit, double u, double v);

/// Tuning of project_onto_fit().
struct ProjectOptions {
  int max_iterations = 20;  ///< Newton steps
  double tol = 1e-12;       ///< on the step and the gradient, relative to |p - origin|
};

/// Result of project_onto_fit().
struct Projection {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< on the fitted surface
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< of the fitted surface there
  double u = 0, v = 0;   ///< local coordinates of point (its height is fit_height(u, v))
  bool closest = false;  ///< true: Newton converged to the closest point;
                         ///< false: vertical projection (fallback)
  int iterations = 0;
};

/// \brief Projects p onto the fitted surface: the closest point of the
///        paraboloid to p, by Newton's method on (u, v) for the squared
///        distance, started from the tangent-plane projection of p, with
///        backtracking. Falls back to the vertical projection (the point of
///        the surface straight along n from p) if the Hessian is not positive
///        definite or Newton does not converge; Projection::closest says which.
Projection project_onto_fit(const LocalFit& fit, const Eigen::Vector3d& p,
                            const ProjectOptions& options = {});

}  // namespace asmesh
