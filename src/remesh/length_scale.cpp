#include "remesh/length_scale.hpp"

#include <algorithm>
#include <memory>
#include <nanoflann.hpp>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "remesh/node_state.hpp"

namespace asmesh {

namespace {

// nanoflann adaptor over the frozen nodes of one surface.
struct SurfaceCloud {
  const SurfaceMesh* mesh;
  std::vector<index_t> ids;
  std::size_t kdtree_get_point_count() const { return ids.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const {
    return mesh->position(ids[i])[static_cast<int>(d)];
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};
using SurfaceTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, SurfaceCloud>,
                                        SurfaceCloud, 3, std::size_t>;

}  // namespace

std::vector<double> node_areas(const SurfaceMesh& mesh) {
  std::vector<double> a(static_cast<std::size_t>(mesh.vertex_slots()), 0.0);
  for (index_t f = 0; f < mesh.face_slots(); ++f) {
    if (mesh.face_deleted(f)) continue;
    const double third = mesh.face_area(f) / 3.0;
    for (int k = 0; k < 3; ++k) a[mesh.corner(f, k)] += third;
  }
  return a;
}

double integrate_density(const SurfaceMesh& mesh, const std::vector<double>& rho0) {
  const std::vector<double> a = node_areas(mesh);
  double s = 0;
  for (index_t v = 0; v < mesh.vertex_slots(); ++v)
    if (!mesh.vertex_deleted(v)) s += rho0[v] * a[v];
  return s;
}

LengthScale compute_length_scale(const FrozenSurface& frozen, const LengthScaleOptions& opt) {
  const SurfaceMesh& mesh = frozen.mesh();
  const VertexGeometry& geo = frozen.geometry();
  const index_t n = mesh.vertex_slots();
  const index_t ns = mesh.surface_count();
  const double inf = std::numeric_limits<double>::infinity();
  if (opt.user_L && !opt.user_L->empty() && opt.user_L->size() != static_cast<std::size_t>(n))
    fail(ASM_E_INVALID_ARGUMENT, "user length scales: ", opt.user_L->size(), " values for ", n,
         " nodes");

  // L0: the volume-equivalent radius (3V / 4 pi)^(1/3) of each surface (Sec. 3).
  std::vector<double> L0(static_cast<std::size_t>(ns), opt.L0);
  if (!(opt.L0 > 0)) {
    const std::vector<double> vol = mesh.volumes();
    for (index_t s = 0; s < ns; ++s) L0[s] = std::cbrt(3.0 * vol[s] / (4.0 * M_PI));
  }

  LengthScale out;
  out.L.assign(n, inf);
  out.L1.assign(n, inf);
  out.L2.assign(n, inf);
  out.gap.assign(n, inf);
  out.gap_weight.assign(n, 0.0);
  out.rho0.assign(n, 0.0);

  // One kd-tree per surface, for the gap h of eq. (7).
  const bool gap = opt.c2 > 0 && ns > 1;
  std::vector<SurfaceCloud> clouds;
  std::vector<std::unique_ptr<SurfaceTree>> trees;
  if (gap) {
    clouds.resize(ns);
    for (SurfaceCloud& c : clouds) c.mesh = &mesh;
    for (index_t v = 0; v < n; ++v)
      if (!mesh.vertex_deleted(v)) clouds[mesh.surface_of(v)].ids.push_back(v);
    for (index_t s = 0; s < ns; ++s)
      trees.emplace_back(new SurfaceTree(3, clouds[s], nanoflann::KDTreeSingleIndexAdaptorParams(16)));
  }

  ParallelErrors errors;  // no exception may leave the region (core/parallel.hpp)
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (index_t v = 0; v < n; ++v) errors.run([&] {
    if (mesh.vertex_deleted(v)) return;
    double L1 = curvature_length(geo.kmin[v], geo.kmax[v]);  // eq. (6)
    if (opt.min_L1 && !opt.min_L1->empty()) L1 = std::max(L1, (*opt.min_L1)[v]);
    // The other length scales of eq. (5): L0, L1 and the user's.
    double L = std::min(L0[mesh.surface_of(v)], L1);
    if (opt.user_L && !opt.user_L->empty()) {
      const double u = (*opt.user_L)[v];
      if (u > 0) L = std::min(L, u);
    }
    out.L1[v] = L1;
    if (gap) {
      // eq. (7)-(8) against every other surface, each entering with its
      // facing weight (gap_length); the smallest result counts.
      const Vec3& x = mesh.position(v);
      const Vec3& nx = geo.normal[v];
      // The surface that sets L (the smallest result; if none is below L,
      // the nearest) is the one whose L2 and weight are reported.
      double best = L, best_h = inf;
      for (index_t s = 0; s < ns; ++s) {
        if (s == mesh.surface_of(v)) continue;
        std::size_t idx = 0;
        double d2 = 0;
        trees[s]->knnSearch(x.data(), 1, &idx, &d2);
        const index_t w = clouds[s].ids[idx];
        // Refine to the closest point of w's fit; L1' there (eq. 8). If the
        // fit's point is farther than the node w itself (a fallback
        // projection), the node stands for the closest point.
        const Projection pr = project_onto_fit(geo.fit[w], x);
        const double dp = (pr.point - x).norm(), dn = std::sqrt(d2);
        const bool on_fit = dp <= dn;
        const Vec3 q = on_fit ? pr.point : mesh.position(w);
        const Vec3 nq = on_fit ? pr.normal : geo.normal[w];
        const double h = on_fit ? dp : dn;
        const SurfaceCurvature c = fit_curvature(geo.fit[w], pr.u, pr.v);
        const double L1p = curvature_length(c.kmin, c.kmax);
        const double inv_LR =
            (std::isfinite(L1) ? 1.0 / L1 : 0.0) + (std::isfinite(L1p) ? 1.0 / L1p : 0.0);
        const double L2 = inv_LR > 0 ? opt.c2 * std::sqrt(h / inv_LR) : inf;  // eq. (7), (8)
        const double wgt = facing_weight(nx, x, nq, q);
        const double Lg = gap_length(L, L2, wgt);
        out.gap[v] = std::min(out.gap[v], h);
        if (Lg < best || (Lg == best && h < best_h)) {
          best = Lg;
          best_h = h;
          out.L2[v] = L2;
          out.gap_weight[v] = wgt;
        }
      }
      L = best;
    }
    out.L[v] = L;
    out.rho0[v] = optimal_density(opt.alpha, L);  // eq. (14)
  });
  errors.rethrow();
  return out;
}

}  // namespace asmesh
