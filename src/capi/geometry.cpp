// asm_geometry_components, asm_mesh_geometry, asm_mesh_quality: per-vertex
// geometry from the local fits, the length scales of eq. (5)-(8), (14),
// (A.4), and the mesh quality against them.
#include <algorithm>
#include <cstring>
#include <vector>

#include "capi/restructure_call.hpp"
#include "remesh/frozen_surface.hpp"
#include "remesh/length_scale.hpp"
#include "remesh/quality.hpp"
#include "remesh/targets.hpp"

using asmesh::fail;
using asmesh::capi::guarded;
using asmesh::capi::require;

namespace {

int32_t components_or_fail(int32_t quantity) {
  switch (quantity) {
    case ASM_GEOMETRY_NORMALS:
      return 3;
    case ASM_GEOMETRY_CURVATURES:
      return 2;
    case ASM_GEOMETRY_MEAN_CURVATURE:
    case ASM_GEOMETRY_LENGTH_SCALE:
    case ASM_GEOMETRY_DENSITY:
    case ASM_GEOMETRY_EDGE_LENGTH:
    case ASM_GEOMETRY_GAP:
      return 1;
    default:
      fail(ASM_E_INVALID_ARGUMENT, "quantity = ", quantity,
           " is not an ASM_GEOMETRY_* value (1..7)");
  }
}

// The length-scale options of the params, with the user length scales.
asmesh::LengthScaleOptions length_options(const asmesh::Params& p,
                                          const std::vector<double>* user_L) {
  asmesh::LengthScaleOptions o;
  o.alpha = p.get(ASM_PARAM_ALPHA);
  o.L0 = p.get(ASM_PARAM_MAX_LENGTH);
  o.c2 = p.get(ASM_PARAM_GAP_COEFFICIENT);
  o.user_L = user_L;
  return o;
}

std::vector<double> compute_quantity(const asm_mesh& mesh, const asmesh::Params& p,
                                     int32_t quantity) {
  const asmesh::SurfaceMesh& m = mesh.mesh;
  const std::size_t n = static_cast<std::size_t>(m.vertex_slots());
  switch (quantity) {
    case ASM_GEOMETRY_NORMALS:
      return asmesh::capi::host_geometry(m).normals;
    case ASM_GEOMETRY_CURVATURES:
      return asmesh::capi::host_geometry(m).curvatures;
    case ASM_GEOMETRY_MEAN_CURVATURE: {
      const std::vector<double> k = asmesh::capi::host_geometry(m).curvatures;
      std::vector<double> h(n);
      for (std::size_t v = 0; v < n; ++v) h[v] = 0.5 * (k[2 * v] + k[2 * v + 1]);
      return h;
    }
    case ASM_GEOMETRY_GAP: {
      // h does not depend on c2; any positive c2 makes compute_length_scale
      // measure it. No callback is needed.
      asmesh::LengthScaleOptions o = length_options(p, nullptr);
      if (!(o.c2 > 0)) o.c2 = 1.0;
      const asmesh::FrozenSurface frozen(m);
      return asmesh::compute_length_scale(frozen, o).gap;
    }
    default:
      break;
  }
  // LENGTH_SCALE, DENSITY, EDGE_LENGTH: the callbacks, then eq. (5)-(8), (14).
  const std::vector<double> user_L = asmesh::capi::user_length_scales(mesh);
  const asmesh::FrozenSurface frozen(m);
  asmesh::LengthScale ls = asmesh::compute_length_scale(frozen, length_options(p, &user_L));
  if (quantity == ASM_GEOMETRY_LENGTH_SCALE) return std::move(ls.L);
  if (quantity == ASM_GEOMETRY_DENSITY) return std::move(ls.rho0);
  asmesh::Targets t;  // l0' of eq. (A.5) from rho_bar and A0 (A.2-A.3)
  asmesh::compute_targets(m, ls.rho0, t);
  return std::move(t.l0p);
}

}  // namespace

extern "C" {

ASM_API asm_status asm_geometry_components(int32_t* out, int32_t quantity) {
  return guarded("asm_geometry_components", [&] {
    require(out, "out");
    *out = components_or_fail(quantity);
  });
}

ASM_API asm_status asm_mesh_geometry(double* out, size_t capacity, const asm_mesh* mesh,
                                     const asm_params* params, int32_t quantity) {
  return guarded("asm_mesh_geometry", [&] {
    require(out, "out");
    require(mesh, "mesh");
    const int32_t c = components_or_fail(quantity);
    const size_t needed = static_cast<size_t>(mesh->mesh.vertex_slots()) * c;
    if (capacity < needed)
      fail(ASM_E_INVALID_ARGUMENT, "capacity ", capacity, " is too small: ", needed, " doubles (",
           mesh->mesh.vertex_slots(), " vertices x ", c, " components) are needed");
    const std::vector<double> values =
        compute_quantity(*mesh, asmesh::capi::params_or_default(params), quantity);
    std::copy(values.begin(), values.end(), out);
  });
}

ASM_API asm_status asm_mesh_quality(asm_quality* out, const asm_mesh* mesh,
                                    const asm_params* params) {
  return guarded("asm_mesh_quality", [&] {
    require(out, "out");
    require(mesh, "mesh");
    asmesh::capi::check_struct_size(out->struct_size, "out");
    const asmesh::Params& p = asmesh::capi::params_or_default(params);
    const std::vector<double> user_L = asmesh::capi::user_length_scales(*mesh);
    const asmesh::MeshQuality q = asmesh::measure_quality(mesh->mesh, length_options(p, &user_L));
    asm_quality full;
    std::memset(&full, 0, sizeof full);
    full.struct_size = out->struct_size;
    full.vertices = q.vertices;
    full.triangles = q.triangles;
    full.edge_ratio_mean = q.edge_ratio_mean;
    full.edge_ratio_std = q.edge_ratio_std;
    full.edge_ratio_min = q.edge_ratio_min;
    full.edge_ratio_max = q.edge_ratio_max;
    full.min_angle_deg = q.min_angle_deg;
    full.max_angle_deg = q.max_angle_deg;
    full.energy = q.energy;
    full.target_nodes = q.target_nodes;
    for (std::size_t k = 0; k < q.valence.size(); ++k)
      full.valence[std::min<std::size_t>(k, ASM_VALENCE_BINS - 1)] += q.valence[k];
    std::memcpy(out, &full, std::min(out->struct_size, sizeof full));
  });
}

}  // extern "C"
