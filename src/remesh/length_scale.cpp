#include "remesh/length_scale.hpp"

#include <algorithm>
#include <memory>
#include <nanoflann.hpp>

#include "core/error.hpp"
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
  if (!(opt.L0 > 0))
    for (index_t s = 0; s < ns; ++s) L0[s] = std::cbrt(3.0 * mesh.volume(s) / (4.0 * M_PI));

  LengthScale out;
  out.L.assign(n, inf);
  out.L1.assign(n, inf);
  out.L2.assign(n, inf);
  out.gap.assign(n, inf);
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

#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (index_t v = 0; v < n; ++v) {
    if (mesh.vertex_deleted(v)) continue;
    const double L1 = curvature_length(geo.kmin[v], geo.kmax[v]);  // eq. (6)
    double L = std::min(L0[mesh.surface_of(v)], L1);
    out.L1[v] = L1;
    if (gap) {
      const Vec3& x = mesh.position(v);
      double h = inf, L1p = inf;
      for (index_t s = 0; s < ns; ++s) {
        if (s == mesh.surface_of(v)) continue;
        std::size_t idx = 0;
        double d2 = 0;
        trees[s]->knnSearch(x.data(), 1, &idx, &d2);
        const index_t w = clouds[s].ids[idx];
        // Refine to the closest point of w's fit; L1' there (eq. 8).
        const Projection pr = project_onto_fit(geo.fit[w], x);
        const double d = std::min((pr.point - x).norm(), std::sqrt(d2));
        if (d < h) {
          h = d;
          const SurfaceCurvature c = fit_curvature(geo.fit[w], pr.u, pr.v);
          L1p = curvature_length(c.kmin, c.kmax);
        }
      }
      out.gap[v] = h;
      const double inv_LR = (std::isfinite(L1) ? 1.0 / L1 : 0.0) + (std::isfinite(L1p) ? 1.0 / L1p : 0.0);
      if (inv_LR > 0 && std::isfinite(h)) {
        const double L2 = opt.c2 * std::sqrt(h / inv_LR);  // eq. (7), L_R from eq. (8)
        out.L2[v] = L2;
        L = std::min(L, L2);
      }
    }
    if (opt.user_L && !opt.user_L->empty()) {
      const double u = (*opt.user_L)[v];
      if (u > 0) L = std::min(L, u);
    }
    out.L[v] = L;
    out.rho0[v] = kC0 / (opt.alpha * opt.alpha * L * L);  // eq. (14)
  }
  return out;
}

}  // namespace asmesh
