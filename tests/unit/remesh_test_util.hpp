// Helpers shared by the remesh_*_test.cpp files.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/params.hpp"
#include "core/surface_mesh.hpp"
#include "remesh/frozen_surface.hpp"
#include "remesh/length_scale.hpp"
#include "remesh/node_state.hpp"
#include "remesh/quality.hpp"
#include "remesh/restructure.hpp"
#include "remesh/targets.hpp"

namespace asmesh {
namespace test {

inline Params params(double alpha, double c2 = 0) {
  Params p;
  p.set(ASM_PARAM_ALPHA, alpha, ASM_PARAM_TYPE_DOUBLE);
  if (c2 > 0) p.set(ASM_PARAM_GAP_COEFFICIENT, c2, ASM_PARAM_TYPE_DOUBLE);
  p.set(ASM_PARAM_MAX_THREADS, 1, ASM_PARAM_TYPE_INT);
  return p;
}

inline std::string describe(const RestructureReport& r) {
  std::ostringstream os;
  os << "nodes " << r.nodes_in << " -> " << r.nodes_out << " (target " << r.target_nodes
     << ", on output " << r.target_nodes_out << "), +" << r.added << " -" << r.removed << " flips " << r.flips << " passes " << r.passes
     << " relax " << r.relax_iterations << " E " << r.energy_before << " -> " << r.energy_after
     << " max|l/l0-1| " << r.max_rel_deviation << " vmax " << r.max_speed << " held " << r.held_nodes << " blocked-sub " << r.blocked_subtractions << " lowNc " << r.low_valence_left << " conv "
     << r.converged << " " << r.seconds << " s";
  return os.str();
}

inline double mean_edge(const SurfaceMesh& m) {
  double s = 0;
  long n = 0;
  for (index_t h = 0; h < 3 * m.face_slots(); ++h) {
    if (m.face_deleted(SurfaceMesh::face_of(h)) || m.from(h) > m.to(h)) continue;
    s += (m.position(m.to(h)) - m.position(m.from(h))).norm();
    ++n;
  }
  return s / n;
}

struct Quality {
  double mean_ratio = 0, std_ratio = 0;  // l / l0 over edges
  double frac_nc_5_7 = 0;
  double min_angle_deg = 180;
  int max_nc = 0;
};

inline std::string describe(const Quality& q) {
  std::ostringstream os;
  os << " l/l0 mean " << q.mean_ratio << " std " << q.std_ratio << " Nc5-7 " << q.frac_nc_5_7
     << " min angle " << q.min_angle_deg << " max Nc " << q.max_nc;
  return os.str();
}

/// Edge statistics against the targets l0 of the restructured mesh's own
/// surface (a fresh frozen copy, length scale at `alpha`): the library's
/// measure_quality (src/remesh/quality.hpp), as asm_mesh_quality reports it.
inline Quality quality(const SurfaceMesh& m, double alpha, double c2 = 0) {
  LengthScaleOptions o;
  o.alpha = alpha;
  o.c2 = c2;
  const MeshQuality mq = measure_quality(m, o);
  Quality q;
  q.mean_ratio = mq.edge_ratio_mean;
  q.std_ratio = mq.edge_ratio_std;
  q.frac_nc_5_7 = mq.frac_valence_5_7;
  q.min_angle_deg = mq.min_angle_deg;
  q.max_nc = mq.max_valence;
  return q;
}

}  // namespace test
}  // namespace asmesh
