#include "remesh/field_transfer.hpp"

#include <algorithm>

#include "asmesh/asmesh.h"
#include "core/parallel.hpp"
#include "remesh/length_scale.hpp"

namespace asmesh {

namespace {

double integral(const std::vector<double>& area, const FieldData& f, int c, index_t n) {
  double s = 0;
  for (index_t v = 0; v < n; ++v)
    s += f.values[static_cast<std::size_t>(v) * f.components + c] * area[v];
  return s;
}

}  // namespace

double field_integral(const SurfaceMesh& mesh, const FieldData& field, int c) {
  const std::vector<double> area = node_areas(mesh);  // zero on deleted slots
  return integral(area, field, c, mesh.vertex_slots());
}

void transfer_fields(const FrozenSurface& frozen, const SurfaceMesh& input, SurfaceMesh& mesh,
                     const NodeState& state) {
  if (mesh.fields().empty()) return;
  const index_t n = mesh.vertex_slots();
  std::vector<SurfaceLocation> loc(static_cast<std::size_t>(n));
  ParallelErrors errors;  // no exception may leave the region (core/parallel.hpp)
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (index_t v = 0; v < n; ++v)
    errors.run([&] {
      if (!mesh.vertex_deleted(v)) loc[v] = frozen.locate(mesh.position(v), state.hint[v]);
    });
  errors.rethrow();
  const std::vector<double> area = node_areas(mesh);
  const std::vector<double> in_area = node_areas(input);
  for (std::size_t i = 0; i < mesh.fields().size(); ++i) {
    FieldData& f = mesh.fields()[i];
    const FieldData& src = frozen.mesh().fields()[i];
    const int m = f.components;
    f.values.assign(static_cast<std::size_t>(n) * m, 0.0);
    for (index_t v = 0; v < n; ++v)
      if (!mesh.vertex_deleted(v))
        for (int c = 0; c < m; ++c)
          f.values[static_cast<std::size_t>(v) * m + c] = frozen.interpolate(src.values, m, c, loc[v]);
    if (!(f.flags & ASM_FIELD_CONSERVED)) continue;
    const FieldData& orig = input.fields()[i];
    for (int c = 0; c < m; ++c) {
      const double target = integral(in_area, orig, c, input.vertex_slots());
      const double now = integral(area, f, c, n);
      double lo = 0, hi = 0;
      for (index_t v = 0; v < n; ++v) {
        if (mesh.vertex_deleted(v)) continue;
        const double x = f.values[static_cast<std::size_t>(v) * m + c];
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      const bool one_sign = lo >= 0 || hi <= 0;
      double total = 0;
      for (index_t v = 0; v < n; ++v) total += area[v];
      if (one_sign && now != 0 && target != 0 && (now > 0) == (target > 0)) {
        const double scale = target / now;
        for (index_t v = 0; v < n; ++v) f.values[static_cast<std::size_t>(v) * m + c] *= scale;
      } else if (total > 0) {
        const double shift = (target - now) / total;
        for (index_t v = 0; v < n; ++v)
          if (!mesh.vertex_deleted(v)) f.values[static_cast<std::size_t>(v) * m + c] += shift;
      }
    }
  }
}

}  // namespace asmesh
