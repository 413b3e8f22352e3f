// asmesh's restructuring against CGAL 5.5's isotropic remeshing
// (CGAL::Polygon_mesh_processing::isotropic_remeshing, 5 iterations, the
// peer measured in shared/design/PERFORMANCE.md), same input, same run.
// Usage:
//   bench_remesh_cgal SHAPE LEVEL NODES   one case (SHAPE: sphere, ellipsoid
//                                         (1:1:4), bumpy, star; input the
//                                         icosphere of LEVEL on it; NODES the
//                                         wanted output node count of asmesh)
//   bench_remesh_cgal table [MAXNODES]    the table of docs/benchmarks.md
//
// Times are process CPU seconds of the call and, in brackets, wall-clock
// seconds (CGAL's remeshing is sequential; asmesh uses OMP_NUM_THREADS
// threads: with 1 the two agree on an idle machine, with 2 the wall clock is
// what a host waits for). The ratios are per output node, CPU and wall.
// asmesh: alpha is chosen so that the integral of rho0 over the input is
// NODES (rho0 ~ alpha^-2), restructure() with default parameters, one thread
// unless OMP_NUM_THREADS says otherwise. CGAL: the uniform target edge
// length is the mean l0 over asmesh's output edges ("the same mean target
// edge length"); CGAL 5.5 has no curvature-adaptive sizing. Quality:
//  - std l/l_target: the standard deviation of l / l_target over edges, with
//    l_target = l0 (eq. A.4 on the output's own fits, the tests' measure) for
//    asmesh and CGAL's uniform target for CGAL: each against the target it
//    was given;
//  - min angle over all triangles; % of nodes with valence 5-7.
// "again": one more restructuring of asmesh's own output (the cost of a time
// step's restructuring) and one more CGAL iteration on CGAL's output.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "../tests/unit/remesh_test_util.hpp"
#include "core/error.hpp"
#include "core/generators.hpp"
#include "remesh/restructure_rounds.hpp"

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;

using namespace asmesh;

namespace {

// Process CPU time and wall-clock time (wall is a measure only on an idle
// machine; CPU time counts every thread).
struct Clock {
  double cpu, wall;
};
Clock now() {
  return {
      static_cast<double>(std::clock()) / CLOCKS_PER_SEC,
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count()};
}
Clock since(const Clock& t0) {
  const Clock t = now();
  return {t.cpu - t0.cpu, t.wall - t0.wall};
}

SurfaceMesh make_shape(const std::string& shape, int level) {
  if (shape == "sphere") return make_sphere(level, 1.0, Vec3::Zero());
  if (shape == "ellipsoid") return make_ellipsoid(level, Vec3(1, 1, 4), Vec3::Zero());
  if (shape == "bumpy")  // r = 1 + 0.3 sin(5 theta) cos(4 phi) (the case)
    return make_star(level, Vec3::Zero(), [](const double* d, std::size_t n, double* r) {
      for (std::size_t i = 0; i < n; ++i) {
        const double theta = std::acos(std::max(-1.0, std::min(1.0, d[3 * i + 2])));
        const double phi = std::atan2(d[3 * i + 1], d[3 * i]);
        r[i] = 1.0 + 0.3 * std::sin(5 * theta) * std::cos(4 * phi);
      }
    });
  if (shape == "star")  // bench_remesh's star-shaped particle
    return make_star(level, Vec3::Zero(), [](const double* d, std::size_t n, double* r) {
      for (std::size_t i = 0; i < n; ++i) {
        const double x = d[3 * i], y = d[3 * i + 1], z = d[3 * i + 2];
        r[i] = 1.0 + 0.3 * std::exp(-8 * ((x - 1) * (x - 1) + y * y + z * z)) +
               0.15 * std::sin(3 * x) * std::cos(2 * y) * z;
      }
    });
  fail(ASM_E_INVALID_ARGUMENT, "unknown shape '", shape, "'");
}

CgalMesh to_cgal(const SurfaceMesh& m) {
  CgalMesh c;
  std::vector<CgalMesh::Vertex_index> id(static_cast<std::size_t>(m.vertex_slots()));
  for (index_t v = 0; v < m.vertex_slots(); ++v)
    if (!m.vertex_deleted(v)) {
      const Vec3& p = m.position(v);
      id[v] = c.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z()));
    }
  for (index_t f = 0; f < m.face_slots(); ++f)
    if (!m.face_deleted(f)) c.add_face(id[m.corner(f, 0)], id[m.corner(f, 1)], id[m.corner(f, 2)]);
  return c;
}

SurfaceMesh from_cgal(CgalMesh c) {
  c.collect_garbage();
  MeshData d;
  for (const auto v : c.vertices()) {
    const Kernel::Point_3& p = c.point(v);
    d.xyz.insert(d.xyz.end(), {p.x(), p.y(), p.z()});
  }
  for (const auto f : c.faces())
    for (const auto v : c.vertices_around_face(c.halfedge(f)))
      d.tri.push_back(static_cast<std::int32_t>(static_cast<std::size_t>(v)));
  return SurfaceMesh::from_data(std::move(d), 100000000);
}

// Edge, angle and valence statistics against a uniform target (CGAL's).
struct Stats {
  double mean = 0, std = 0, min_angle = 180, nc57 = 0;
};
Stats uniform_stats(const SurfaceMesh& m, double target) {
  Stats s;
  double sum = 0, sum2 = 0;
  long n = 0;
  for (index_t h = 0; h < 3 * m.face_slots(); ++h) {
    if (m.face_deleted(SurfaceMesh::face_of(h)) || m.from(h) > m.to(h)) continue;
    const double r = (m.position(m.to(h)) - m.position(m.from(h))).norm() / target;
    sum += r;
    sum2 += r * r;
    ++n;
  }
  s.mean = sum / n;
  s.std = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
  const test::Quality q = test::quality(m, 1.0);  // angles and valences only
  s.min_angle = q.min_angle_deg;
  s.nc57 = q.frac_nc_5_7;
  return s;
}

double mean_target(const SurfaceMesh& m, double alpha) {
  FrozenSurface fz(m);
  LengthScaleOptions o;
  o.alpha = alpha;
  LengthScale ls = compute_length_scale(fz, o);
  Targets t;
  compute_targets(m, ls.rho0, t);
  double s = 0;
  long n = 0;
  for (index_t h = 0; h < 3 * m.face_slots(); ++h) {
    if (m.face_deleted(SurfaceMesh::face_of(h)) || m.from(h) > m.to(h)) continue;
    s += t.edge(m.from(h), m.to(h));
    ++n;
  }
  return s / n;
}

// alpha for which the integral of rho0 over the input is `nodes`.
double alpha_for(const SurfaceMesh& m, double nodes) {
  FrozenSurface fz(m);
  LengthScaleOptions o;
  o.alpha = 1.0;
  const LengthScale ls = compute_length_scale(fz, o);
  return std::sqrt(integrate_density(fz.mesh(), ls.rho0) / nodes);
}

void run_case(const std::string& shape, int level, double nodes) {
  const SurfaceMesh input = make_shape(shape, level);
  const double alpha = alpha_for(input, nodes);
  Params p = test::params(alpha);
  p.set(ASM_PARAM_MAX_THREADS, 0, ASM_PARAM_TYPE_INT);  // OMP_NUM_THREADS decides

  // BENCH_VERIFY_PHASE2=1: phase 2's full check also after a verified
  // phase 1 (RestructureTuning::verify_phase2_after_phase1; the engine
  // before 2026-12-23), to measure what skipping it saves.
  RestructureTuning tuning;
  const char* v2 = std::getenv("BENCH_VERIFY_PHASE2");
  tuning.verify_phase2_after_phase1 = v2 && std::atoi(v2) == 1;
  // BENCH_VALENCE_BAND=B: ReconnectOptions::valence_band (0: the paper's
  // criterion A.1 alone, the engine before 2026-12-23).
  if (const char* b = std::getenv("BENCH_VALENCE_BAND"))
    p.set(ASM_PARAM_VALENCE_BAND, std::atof(b), ASM_PARAM_TYPE_DOUBLE);
  SurfaceMesh ours = input;
  RestructureReport r;
  Clock t0 = now();
  try {
    r = restructure_stable(ours, p, tuning, &r);
  } catch (const Error& e) {
    std::printf("asmesh: %s\n", e.what());
  }
  const Clock ours_s = since(t0);
  const test::Quality q = test::quality(ours, alpha);
  SurfaceMesh ours2 = ours;
  RestructureReport r2;
  t0 = now();
  try {
    r2 = restructure_stable(ours2, p, tuning, &r2);
  } catch (const Error& e) {
    std::printf("asmesh again: %s\n", e.what());
  }
  const Clock ours2_s = since(t0);
  const double target = mean_target(ours, alpha);

  CgalMesh cm = to_cgal(input);
  t0 = now();
  PMP::isotropic_remeshing(faces(cm), target, cm, CGAL::parameters::number_of_iterations(5));
  const Clock cgal_s = since(t0);
  cm.collect_garbage();
  const SurfaceMesh theirs = from_cgal(cm);
  const Stats cs = uniform_stats(theirs, target);
  t0 = now();
  PMP::isotropic_remeshing(faces(cm), target, cm, CGAL::parameters::number_of_iterations(1));
  const Clock cgal2_s = since(t0);

  const double ours_us = 1e6 * ours_s.cpu / ours.vertex_count();
  const double cgal_us = 1e6 * cgal_s.cpu / theirs.vertex_count();
  const double ours_wall_us = 1e6 * ours_s.wall / ours.vertex_count();
  const double cgal_wall_us = 1e6 * cgal_s.wall / theirs.vertex_count();
  std::printf(
      "| %s L%d | %d | alpha %.4g, l_t %.4g | asmesh %d: %.2f s (%.2f s wall), %.3g us/node, "
      "std %.3f, min %.1f, Nc5-7 %.1f %%, %d passes%s, again %.2f s (%.2f s wall) | CGAL %d: "
      "%.2f s (%.2f s wall), %.3g us/node, std %.3f, min %.1f, Nc5-7 %.1f %%, again %.2f s | "
      "time/node CGAL/asmesh CPU %.2f wall %.2f, std asmesh/CGAL %.2f, min angle asmesh/CGAL "
      "%.2f |\n",
      shape.c_str(), level, static_cast<int>(input.vertex_count()), alpha, target,
      static_cast<int>(ours.vertex_count()), ours_s.cpu, ours_s.wall, ours_us, q.std_ratio,
      q.min_angle_deg, 100 * q.frac_nc_5_7, r.passes, r.converged ? "" : " (NOT converged)",
      ours2_s.cpu, ours2_s.wall, static_cast<int>(theirs.vertex_count()), cgal_s.cpu, cgal_s.wall,
      cgal_us, cs.std, cs.min_angle, 100 * cs.nc57, cgal2_s.cpu, cgal_us / ours_us,
      cgal_wall_us / ours_wall_us, q.std_ratio / cs.std, q.min_angle_deg / cs.min_angle);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "table";
  std::printf("threads %d (OMP_NUM_THREADS), CGAL %s\n", omp_get_max_threads(), CGAL_VERSION_STR);
  try {
    if (what == "table") {
      const double max_nodes = argc > 2 ? std::atof(argv[2]) : 1e6;
      // (level, nodes): ~1e4 from 2562, ~1e5 from 40962, the issue's
      // 164k -> 475k, ~1e6 from 655362.
      const struct {
        int level;
        double nodes;
      } sizes[] = {{4, 1e4}, {6, 1e5}, {7, 4.75e5}, {8, 1e6}};
      for (const auto& s : sizes) {
        if (s.nodes > max_nodes) break;
        for (const char* shape : {"sphere", "ellipsoid", "bumpy", "star"})
          run_case(shape, s.level, s.nodes);
      }
    } else {
      run_case(what, argc > 2 ? std::atoi(argv[2]) : 4, argc > 3 ? std::atof(argv[3]) : 1e4);
    }
  } catch (const Error& e) {
    std::printf("error: %s\n", e.what());
    return 1;
  }
  return 0;
}
