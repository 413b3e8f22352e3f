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
/// surface (a fresh frozen copy, length scale at `alpha`).
inline Quality quality(const SurfaceMesh& m, double alpha, double c2 = 0) {
  FrozenSurface fz(m);
  LengthScaleOptions o;
  o.alpha = alpha;
  o.c2 = c2;
  LengthScale ls = compute_length_scale(fz, o);
  Targets t;
  compute_targets(m, ls.rho0, t);
  Quality q;
  std::vector<double> r;
  for (index_t h = 0; h < 3 * m.face_slots(); ++h) {
    if (m.face_deleted(SurfaceMesh::face_of(h)) || m.from(h) > m.to(h)) continue;
    r.push_back((m.position(m.to(h)) - m.position(m.from(h))).norm() / t.edge(m.from(h), m.to(h)));
  }
  for (double x : r) q.mean_ratio += x / r.size();
  for (double x : r) q.std_ratio += (x - q.mean_ratio) * (x - q.mean_ratio) / r.size();
  q.std_ratio = std::sqrt(q.std_ratio);
  int good = 0;
  for (index_t v = 0; v < m.vertex_slots(); ++v) {
    if (m.vertex_deleted(v)) continue;
    const int nc = m.valence(v);
    good += nc >= 5 && nc <= 7;
    q.max_nc = std::max(q.max_nc, nc);
  }
  q.frac_nc_5_7 = static_cast<double>(good) / m.vertex_count();
  for (index_t f = 0; f < m.face_slots(); ++f) {
    if (m.face_deleted(f)) continue;
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = m.position(m.corner(f, k)), b = m.position(m.corner(f, (k + 1) % 3)),
                 c = m.position(m.corner(f, (k + 2) % 3));
      const Vec3 u = b - a, w = c - a;
      q.min_angle_deg = std::min(q.min_angle_deg, std::atan2(u.cross(w).norm(), u.dot(w)) * 180 / M_PI);
    }
  }
  return q;
}

}  // namespace test
}  // namespace asmesh
