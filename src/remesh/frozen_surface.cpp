#include "remesh/frozen_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/error.hpp"

namespace asmesh {

namespace {

// How far outside (in barycentric units) the best triangle of the nearest
// vertex's star may be before the neighbours' stars are searched too.
constexpr double kOutside = 1e-2;

// locate()'s shortcut into the face hint: for points within this fraction of
// the triangle's longest edge of its plane.
constexpr double kNearPlane = 0.05;

// Newton's tolerance in the projections onto the corner fits, relative to
// the point's distance from the fit's node (about an edge). The point
// returned lies on the fitted surface whatever the tolerance (its height is
// the fit's at the final parameters); the tolerance bounds only how far
// along the surface it may be from the exact closest point: 1e-7 of an
// edge, against relaxation steps of 1e-2 to 1e-1 of an edge. With the
// default 1e-12 nearly every projection took two Newton iterations, the
// second confirming the first to rounding; with 1e-7 seven in ten take one
// (mean 2.00 -> 1.30 in a 1e4 refinement of the sphere; docs/remesher.md,
// "Session 10").
ProjectOptions corner_projection() {
  ProjectOptions o;
  o.tol = 1e-7;
  return o;
}
const ProjectOptions kCornerProjection = corner_projection();

// Barycentric coordinates of the projection of p onto the plane of (a, b, c).
// n = (b - a) x (c - a), passed where the caller needs it too.
Vec3 barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n) {
  const double nn = n.squaredNorm();
  if (!(nn > 0)) return Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3);
  const double wa = (c - b).cross(p - b).dot(n) / nn;
  const double wb = (a - c).cross(p - c).dot(n) / nn;
  return Vec3(wa, wb, 1.0 - wa - wb);
}

Vec3 barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return barycentric(p, a, b, c, (b - a).cross(c - a));
}

}  // namespace

FrozenSurface::FrozenSurface(const SurfaceMesh& mesh, const GeometryOptions& options)
    // Relaxed and added nodes land between the input's nodes, where the
    // paraboloid misses the surface's quartic (and cubic) part: the fits of
    // frozen_surface_geometry() carry them where the rings resolve them.
    : mesh_(mesh), geo_(compute_vertex_geometry(mesh_, options)) {
  const index_t n = mesh_.vertex_slots();
  kappa_.resize(n);
  for (index_t v = 0; v < n; ++v) {
    if (mesh_.vertex_deleted(v)) continue;
    const FitStatus s = geo_.status[v];
    if (s != FitStatus::kOk && s != FitStatus::kNotConverged)
      fail(ASM_E_INVALID_MESH, "the local surface fit at vertex ", v, " failed (", to_string(s),
           "; valence ", mesh_.valence(v),
           "): its neighbours do not determine a smooth surface there (degenerate or folded)");
    kappa_[v] = std::max(std::abs(geo_.kmin[v]), std::abs(geo_.kmax[v]));
  }
  rho0_.assign(n, 0.0);
}

void FrozenSurface::set_polyhedral(std::vector<std::uint8_t> flat,
                                   const std::vector<double>& mean_edge) {
  flat_ = std::move(flat);
  flat_.resize(static_cast<std::size_t>(size()), 0);
  for (index_t v = 0; v < size(); ++v)
    if (flat_[v] && mean_edge[v] > 0) kappa_[v] = std::min(kappa_[v], 1.0 / mean_edge[v]);
}

void FrozenSurface::best_face_around(index_t v, const Vec3& p, SurfaceLocation& best,
                                     double& score) const {
  if (!flat_.empty()) {
    best_face_near_ridges(v, p, best, score);
    return;
  }
  mesh_.for_each_outgoing(v, [&](index_t h) {
    const index_t f = SurfaceMesh::face_of(h);
    const Vec3 b =
        barycentric(p, mesh_.position(mesh_.corner(f, 0)), mesh_.position(mesh_.corner(f, 1)),
                    mesh_.position(mesh_.corner(f, 2)));
    const double s = b.minCoeff();
    if (s > score) {
      score = s;
      best.face = f;
      best.bary = b;
    }
  });
}

void FrozenSurface::best_face_near_ridges(index_t v, const Vec3& p, SurfaceLocation& best,
                                          double& score) const {
  // Next to a sharp edge a point over one side also projects into the
  // triangles of the other side, on or near their border (a point of a cube
  // face near its edge lies in the prism of the adjacent face's triangle):
  // among the triangles that hold p's projection (to kInside), the one
  // whose plane is nearest. Scores above 1 rank such triangles (2 - the
  // plane distance over the triangle's longest edge), so that a later star
  // searched by locate() compares the same way.
  constexpr double kInside = -1e-9;
  mesh_.for_each_outgoing(v, [&](index_t h) {
    const index_t f = SurfaceMesh::face_of(h);
    const Vec3 &a = mesh_.position(mesh_.corner(f, 0)), &c1 = mesh_.position(mesh_.corner(f, 1)),
               &c2 = mesh_.position(mesh_.corner(f, 2));
    const Vec3 nrm = (c1 - a).cross(c2 - a);
    const Vec3 b = barycentric(p, a, c1, c2, nrm);
    double s = b.minCoeff();
    const double nn = nrm.norm();
    if (s >= kInside && nn > 0) {
      const double edge = std::sqrt(
          std::max({(c1 - a).squaredNorm(), (c2 - c1).squaredNorm(), (a - c2).squaredNorm()}));
      s = 2.0 - std::min(1.0, std::abs(nrm.dot(p - a)) / (nn * edge));
    }
    if (s > score) {
      score = s;
      best.face = f;
      best.bary = b;
    }
  });
}

SurfaceLocation FrozenSurface::locate(const Vec3& p, index_t hint, index_t face_hint) const {
  SurfaceLocation loc;
  // (Not at a kept, polyhedral corner: there the triangle of the other side
  // of a sharp edge can hold the point too; best_face_near_ridges decides.)
  if (face_hint >= 0 && face_hint < mesh_.face_slots() && !mesh_.face_deleted(face_hint) &&
      p.allFinite() && !polyhedral(mesh_.corner(face_hint, 0)) &&
      !polyhedral(mesh_.corner(face_hint, 1)) && !polyhedral(mesh_.corner(face_hint, 2))) {
    const Vec3& a = mesh_.position(mesh_.corner(face_hint, 0));
    const Vec3& c1 = mesh_.position(mesh_.corner(face_hint, 1));
    const Vec3& c2 = mesh_.position(mesh_.corner(face_hint, 2));
    const Vec3 nrm = (c1 - a).cross(c2 - a);
    const Vec3 b = barycentric(p, a, c1, c2, nrm);
    // Inside, and near the plane: the prisms over neighbouring triangles
    // overlap only within about the height times their dihedral angle, so
    // there the triangle is the one the walk would find (or as good).
    const double height = std::abs(nrm.dot(p - a));  // times |nrm|
    const double edge2 =
        std::max({(c1 - a).squaredNorm(), (c2 - c1).squaredNorm(), (a - c2).squaredNorm()});
    if (b.minCoeff() >= 0 &&
        height * height <= kNearPlane * kNearPlane * edge2 * nrm.squaredNorm()) {
      int k = 0;
      b.maxCoeff(&k);
      loc.face = face_hint;
      loc.bary = b;
      loc.vertex = mesh_.corner(face_hint, k);
      return loc;
    }
  }
  index_t v = (hint >= 0 && hint < size() && !mesh_.vertex_deleted(hint)) ? hint : 0;
  while (mesh_.vertex_deleted(v)) ++v;
  if (!p.allFinite()) {
    // No point to look for (a caller's step went non-finite): the hint
    // vertex itself, so that every query still names a frozen triangle.
    at_vertex(v, loc);
    return loc;
  }
  double best = (mesh_.position(v) - p).squaredNorm();
  // Greedy descent of the distance; each step strictly decreases it, so it
  // ends (the cap only guards against rounding).
  for (index_t step = 0; step < size(); ++step) {
    index_t next = v;
    mesh_.for_each_outgoing(v, [&](index_t h) {
      const index_t w = mesh_.to(h);
      const double d = (mesh_.position(w) - p).squaredNorm();
      if (d < best) {
        best = d;
        next = w;
      }
    });
    if (next == v) break;
    v = next;
  }
  loc.vertex = v;
  double score = -std::numeric_limits<double>::infinity();
  best_face_around(v, p, loc, score);
  // (Near ridges, also where no triangle of the star has p on its plane:
  // the nearest vertex can be across the ridge from p's own triangle.)
  if (score < -kOutside || (!flat_.empty() && score < 2.0 - 1e-12)) {
    // p projects well outside the star of its nearest vertex (non-Delaunay
    // input): try the stars of its neighbours too. (Slightly outside is the
    // rule next to a convex vertex, where the point lies above the vertex
    // and every face plane tilts away: the clamp below handles that.)
    mesh_.for_each_outgoing(v, [&](index_t h) { best_face_around(mesh_.to(h), p, loc, score); });
  }
  if (loc.face == kInvalid) {
    // No face scored (coordinates so large that the barycentric weights
    // overflowed): the nearest vertex itself.
    at_vertex(v, loc);
    return loc;
  }
  // Clamp to the triangle (points slightly outside get its nearest edge).
  Vec3 b = loc.bary.cwiseMax(0.0);
  const double s = b.sum();
  loc.bary = s > 0 ? Vec3(b / s) : Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3);
  return loc;
}

void FrozenSurface::at_vertex(index_t v, SurfaceLocation& loc) const {
  const index_t h = mesh_.outgoing(v);
  loc.vertex = v;
  loc.face = SurfaceMesh::face_of(h);
  loc.bary = Vec3::Zero();
  for (int k = 0; k < 3; ++k)
    if (mesh_.corner(loc.face, k) == v) loc.bary[k] = 1;
}

Vec3 FrozenSurface::blend(const Vec3& p, const SurfaceLocation& loc, Vec3* normal) const {
  // Each fit's projection is trusted only near the triangle: a paraboloid
  // fitted on a coarse or distorted star can be steep, and its closest (or
  // vertical) point to p then lies far from the frozen surface; blending it
  // in throws the node off the surface (measured on fuzzed inputs: nodes
  // 1e14 away after a few passes). So the offset of each projection from the
  // point of the frozen triangle under p is held to the triangle's longest
  // edge (continuously: a longer offset is shortened to that length). The
  // bound is never reached on ordinary meshes, where the fits and the
  // triangle agree to the chordal error.
  const index_t f = loc.face;
  Vec3 c[3];
  for (int k = 0; k < 3; ++k) c[k] = mesh_.position(mesh_.corner(f, k));
  const Vec3 flat = loc.bary[0] * c[0] + loc.bary[1] * c[1] + loc.bary[2] * c[2];
  const double reach2 = std::max(
      {(c[1] - c[0]).squaredNorm(), (c[2] - c[1]).squaredNorm(), (c[0] - c[2]).squaredNorm()});
  Vec3 q = Vec3::Zero(), n = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    if (!(loc.bary[k] != 0)) continue;
    const index_t v = mesh_.corner(f, k);
    if (polyhedral(v)) {  // the fit does not resolve the surface here: the triangle itself
      q += loc.bary[k] * flat;
      n += loc.bary[k] * mesh_.face_area_vector(f).normalized();
      continue;
    }
    const Projection pr = project_onto_fit(geo_.fit[v], p, kCornerProjection);
    Vec3 point = pr.point;
    const double d2 = (point - flat).squaredNorm();
    if (!(d2 <= reach2))  // far (or not finite): shortened towards the triangle
      point = d2 < std::numeric_limits<double>::infinity()
                  ? Vec3(flat + (point - flat) * std::sqrt(reach2 / d2))
                  : flat;
    q += loc.bary[k] * point;
    n += loc.bary[k] * (pr.normal.allFinite() ? pr.normal : mesh_.face_area_vector(f).normalized());
  }
  *normal = n;
  return q;
}

SurfacePoint FrozenSurface::project(const Vec3& p, index_t hint, index_t face_hint) const {
  SurfacePoint out;
  SurfaceLocation loc = locate(p, hint, face_hint);
  // A non-finite p has no projection: the location found is the hint
  // vertex, and the surface point is that vertex.
  const Vec3 x = p.allFinite() ? p : mesh_.position(loc.vertex);
  // Two rounds: the second locates the blended point itself, so the weights
  // belong to the triangle under the surface point rather than under p.
  for (int round = 0; round < 2; ++round) {
    Vec3 n;
    const Vec3 q = blend(x, loc, &n);
    out.point = q;
    out.normal = n.normalized();
    if (round == 0) {
      // Re-blend only if q lies over another triangle than p. (q over p's
      // triangle -- the usual case -- needs no walk.)
      const index_t f = loc.face;
      const Vec3 bq =
          barycentric(q, mesh_.position(mesh_.corner(f, 0)), mesh_.position(mesh_.corner(f, 1)),
                      mesh_.position(mesh_.corner(f, 2)));
      if (bq.minCoeff() >= 0) {
        loc.bary = bq;
        break;
      }
      const SurfaceLocation again = locate(q, loc.vertex);  // q is outside loc.face
      if (again.face == loc.face) {
        loc = again;
        break;
      }
      loc = again;
    }
  }
  out.loc = loc;
  for (int k = 0; k < 3; ++k) {
    const index_t v = mesh_.corner(loc.face, k);
    out.rho0 += loc.bary[k] * rho0_[v];
    out.kappa += loc.bary[k] * kappa_[v];
  }
  return out;
}

double FrozenSurface::interpolate(const std::vector<double>& values, int components, int c,
                                  const SurfaceLocation& loc) const {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t v = static_cast<std::size_t>(mesh_.corner(loc.face, k));
    s += loc.bary[k] *
         values[v * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)];
  }
  return s;
}

}  // namespace asmesh
