#include "remesh/relax.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/parallel.hpp"

namespace asmesh {

namespace {

// Node v to the frozen surface's point near x (sampled there); a kept node
// (remesh/features.hpp) stays where it is.
void move_to(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state, index_t v,
             const Vec3& x) {
  if (state.is_pinned(v)) return;
  const SurfacePoint s = state.project(frozen, v, x);
  mesh.set_position(v, s.point);
  state.sample(v, s);
}

}  // namespace

void project_all(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state) {
  const index_t n = mesh.vertex_slots();
  state.resize(n);
  ParallelErrors errors;  // no exception may leave a region (core/parallel.hpp)
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (index_t v = 0; v < n; ++v) errors.run([&] {
    if (mesh.vertex_deleted(v)) return;
    const SurfacePoint s = state.project(frozen, v, mesh.position(v));
    if (!state.is_pinned(v)) mesh.set_position(v, s.point);  // (kept nodes stay)
    state.sample(v, s);
  });
  errors.rethrow();
}

Vec3 node_velocity(const SurfaceMesh& mesh, const NodeState& state, const Targets& t, index_t v,
                   StepScale* scale) {
  if (state.is_pinned(v)) {  // kept where it is (remesh/features.hpp)
    if (scale) *scale = StepScale{};
    return Vec3::Zero();
  }
  const Vec3& x = mesh.position(v);
  double lsum = 0, lmin = 1e300;
  int nc = 0;
  constexpr int kKept = 16;  // edge lengths kept for the second loop
  double lengths[kKept];
  bool by_kept = false;
  mesh.for_each_outgoing(v, [&](index_t h) {
    const index_t w = mesh.to(h);
    by_kept = by_kept || state.is_pinned(w);
    const double l = (mesh.position(w) - x).norm();
    if (nc < kKept) lengths[nc] = l;
    lsum += l;
    lmin = std::min(lmin, l);
    ++nc;
  });
  const double cap = kCompressionCap * lsum / nc;
  Vec3 f = Vec3::Zero();
  double stiff = 0;  // half the trace of the tangent stiffness (used next to kept nodes only)
  int k = 0;
  mesh.for_each_outgoing(v, [&](index_t h) {
    const index_t w = mesh.to(h);
    const Vec3 e = mesh.position(w) - x;
    const double l = k < kKept ? lengths[k] : e.norm();
    ++k;
    const double l0 = std::min(t.edge(v, w), cap);
    if (l > 0 && l0 > 0) {
      f += e * ((l - l0) / (l0 * l));  // e_hat * gamma / l0, eq. (9)
      if (by_kept) stiff += 0.5 / l0 + 0.5 * std::max(0.0, l - l0) / (l0 * l);
    }
  });
  if (scale) {
    scale->length = std::min(t.l0p[v], cap);
    scale->max_move = kMaxMove * lmin;
    // (Only next to kept nodes, where it was needed: elsewhere the step is
    // the paper's, and stars stay below the limit but in bulk refinement.)
    scale->stiffness = by_kept ? stiff : 0.0;
  }
  const Vec3& n = state.normal[v];
  return f - n * n.dot(f);  // P = I - n n
}

namespace {

// Fold measure of v's star with the nodes at position(w) and v's surface
// normal `normal`: the least cosine between a triangle's normal and it (-1
// for a collapsed triangle).
template <class Position>
double fold_measure_at(const SurfaceMesh& mesh, index_t v, const Vec3& normal, Position position) {
  double q = 1;
  mesh.for_each_outgoing(v, [&](index_t h) {
    const index_t f = SurfaceMesh::face_of(h);
    const Vec3& p0 = position(mesh.corner(f, 0));
    const Vec3 a = (position(mesh.corner(f, 1)) - p0).cross(position(mesh.corner(f, 2)) - p0);
    const double n = a.norm();
    q = std::min(q, n > 0 ? a.dot(normal) / n : -1.0);
  });
  return q;
}

// ... as the nodes are now.
double fold_measure(const SurfaceMesh& mesh, const NodeState& state, index_t v) {
  return fold_measure_at(mesh, v, state.normal[v],
                         [&](index_t w) -> const Vec3& { return mesh.position(w); });
}

// The fold guard: a step is refused if it leaves the star below the limit
// and worse than it was.
constexpr double kFoldLimit = 0.2;  // cos 78 degrees
bool step_folds(const SurfaceMesh& mesh, const NodeState& state, index_t v, double before) {
  const double after = fold_measure(mesh, state, v);
  return after < kFoldLimit && after < before;
}

}  // namespace

RelaxResult relax_global(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state,
                         Targets& targets, const RelaxOptions& opt) {
  const index_t n = mesh.vertex_slots();
  RelaxResult r;
  std::vector<Vec3> x0(n), v1(n);
  std::vector<StepScale> len(n);
  std::vector<std::uint8_t> revert(n, 0), was_held(n, 0);
  std::vector<double> fold0(n);
  ParallelErrors errors;  // no exception may leave a region (core/parallel.hpp)
  for (;;) {
    compute_targets(mesh, state.rho0, targets);
    double vmax = 0;
    long held = 0;
#pragma omp parallel for schedule(static) reduction(max : vmax) reduction(+ : held) if (n > kParallelMin)
    for (index_t v = 0; v < n; ++v) errors.run([&] {
      if (mesh.vertex_deleted(v)) return;
      v1[v] = node_velocity(mesh, state, targets, v, &len[v]);
      fold0[v] = fold_measure(mesh, state, v);
      if (was_held[v])
        ++held;
      else
        vmax = std::max(vmax, v1[v].norm());
    });
    errors.rethrow();
    r.max_speed = vmax;
    r.held = held;
    r.converged = vmax < opt.epsilon;  // eq. (11), over the nodes free to move
    if (r.converged || r.iterations >= opt.max_iterations) break;
    ++r.iterations;
    // Heun: predictor, projection, corrector, projection.
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (index_t v = 0; v < n; ++v) errors.run([&] {
      if (mesh.vertex_deleted(v)) return;
      x0[v] = mesh.position(v);
      move_to(mesh, frozen, state, v, x0[v] + len[v].move(opt.step, v1[v]));
    });
    errors.rethrow();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (index_t v = 0; v < n; ++v) errors.run([&] {
      if (mesh.vertex_deleted(v)) return;
      // Corrector velocity at the predicted positions (targets of the step start).
      v1[v] = 0.5 * (v1[v] + node_velocity(mesh, state, targets, v));
    });
    errors.rethrow();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (index_t v = 0; v < n; ++v) errors.run([&] {
      if (mesh.vertex_deleted(v)) return;
      move_to(mesh, frozen, state, v, x0[v] + len[v].move(opt.step, v1[v]));
    });
    errors.rethrow();
    // Fold guard: nodes whose star folded go back to the step's start (two
    // phases, so the outcome does not depend on the thread schedule).
    std::fill(was_held.begin(), was_held.end(), 0);
    for (int round = 0; round < 3; ++round) {
      long reverted = 0;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
      for (index_t v = 0; v < n; ++v) errors.run([&] {
        revert[v] = !mesh.vertex_deleted(v) && (mesh.position(v) - x0[v]).squaredNorm() > 0 &&
                    step_folds(mesh, state, v, fold0[v]);
      });
      errors.rethrow();
#pragma omp parallel for schedule(static) reduction(+ : reverted) if (n > kParallelMin)
      for (index_t v = 0; v < n; ++v) errors.run([&] {
        if (!revert[v]) return;
        move_to(mesh, frozen, state, v, x0[v]);
        was_held[v] = 1;
        ++reverted;
      });
      errors.rethrow();
      if (reverted == 0) break;
    }
  }
  return r;
}

RelaxResult relax_active(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state,
                         Targets& targets, Activity& act, const RelaxOptions& opt,
                         ActiveRelaxScratch& s, long* node_steps) {
  RelaxResult r;
  std::vector<std::uint32_t>& stamp = s.eval_stamp;
  ParallelErrors errors;  // no exception may leave a region (core/parallel.hpp)
  // The targets (A.2-A.5) follow the nodes' rho0 samples at the start of
  // the call and before convergence is declared, not after every step:
  // within a call's few steps a node moves by a fraction of an edge and its
  // rho0 by a fraction of that over L (docs/remesher.md, "Session 10").
  // Convergence is declared only on targets synced to the positions it is
  // declared at.
  bool synced = false;
  for (;;) {
    const std::size_t slots = static_cast<std::size_t>(mesh.vertex_slots());
    if (s.speed.size() < slots) {
      s.speed.resize(slots, 0.0);
      s.held.resize(slots, 0);
      stamp.resize(slots, 0);
      s.x0.resize(slots);
      s.v1.resize(slots);
      s.len.resize(slots);
      s.n0.resize(slots);
      s.revert.resize(slots);
      s.stepped.resize(slots, 0);
    }
    if (!synced) {
      sync_targets(mesh, state.rho0, targets, act, s.marks, s.refresh);
      synced = true;
    }
    act.relax.take(mesh, s.eval);
    if (++s.round == 0) {  // wrapped: clear
      std::fill(stamp.begin(), stamp.end(), 0);
      s.round = 1;
    }
    const std::uint32_t round = s.round;
    const index_t ne = static_cast<index_t>(s.eval.size());
#pragma omp parallel for schedule(static) if (ne > kParallelMin)
    for (index_t i = 0; i < ne; ++i) errors.run([&] {
      const index_t v = s.eval[i];
      s.v1[v] = node_velocity(mesh, state, targets, v, &s.len[v]);
      s.speed[v] = s.v1[v].norm();
      stamp[v] = round;
    });
    errors.rethrow();
    s.fast.clear();
    double vmax = 0;
    const double settle = kSettle * opt.epsilon;
    bool any = false;
    for (const index_t v : s.eval) {
      if (s.held[v]) continue;  // the fold guard holds it: not counted (as relax_global)
      vmax = std::max(vmax, s.speed[v]);
      any = any || s.speed[v] >= opt.epsilon;
      if (s.speed[v] >= opt.epsilon || (s.stepped[v] && s.speed[v] >= settle)) s.fast.push_back(v);
    }
    r.max_speed = vmax;
    // eq. (11): every node not evaluated is unchanged since its last
    // evaluation, which was below epsilon. (The settling nodes move only
    // along with a node above epsilon, so they cannot keep this going.)
    r.converged = !any;
    if (r.converged && !act.retarget.empty()) {
      // The targets lag the steps since the sync: sync them, evaluate again.
      for (const index_t v : s.fast) act.relax.add(v);
      synced = false;
      continue;
    }
    if (r.converged) break;
    if (r.iterations >= opt.max_iterations) {
      for (const index_t v : s.fast) act.relax.add(v);  // the next call goes on from here
      break;
    }
    ++r.iterations;
    // The fast nodes and their neighbours step.
    s.marks.begin(mesh.vertex_slots(), mesh.face_slots());
    s.moving.clear();
    for (const index_t v : s.fast) {
      if (!s.marks.vertex(v)) {
        s.marks.mark_vertex(v);
        s.moving.push_back(v);
      }
      mesh.for_each_outgoing(v, [&](index_t h) {
        const index_t w = mesh.to(h);
        if (!s.marks.vertex(w)) {
          s.marks.mark_vertex(w);
          s.moving.push_back(w);
        }
      });
    }
    std::sort(s.moving.begin(), s.moving.end());
    for (const index_t v : s.prev_moving) s.stepped[v] = 0;
    for (const index_t v : s.moving) s.stepped[v] = 1;
    s.prev_moving = s.moving;
    const index_t nm = static_cast<index_t>(s.moving.size());
    if (node_steps) *node_steps += nm;
#pragma omp parallel if (nm > kParallelMin)
    {
      // Velocities of the neighbours not evaluated above; positions and
      // normals at the step start (the fold guard's measure before the
      // step is taken from them where it is needed).
#pragma omp for schedule(static)
      for (index_t i = 0; i < nm; ++i) errors.run([&] {
        const index_t v = s.moving[i];
        if (stamp[v] != round) {
          s.v1[v] = node_velocity(mesh, state, targets, v, &s.len[v]);
          s.speed[v] = s.v1[v].norm();
        }
        s.n0[v] = state.normal[v];
        s.x0[v] = mesh.position(v);
      });
      // Heun: predictor, projection, corrector, projection.
#pragma omp for schedule(static)
      for (index_t i = 0; i < nm; ++i) errors.run([&] {
        const index_t v = s.moving[i];
        move_to(mesh, frozen, state, v, s.x0[v] + s.len[v].move(opt.step, s.v1[v]));
      });
#pragma omp for schedule(static)
      for (index_t i = 0; i < nm; ++i) errors.run([&] {
        const index_t v = s.moving[i];
        s.v1[v] = 0.5 * (s.v1[v] + node_velocity(mesh, state, targets, v));
      });
#pragma omp for schedule(static)
      for (index_t i = 0; i < nm; ++i) errors.run([&] {
        const index_t v = s.moving[i];
        move_to(mesh, frozen, state, v, s.x0[v] + s.len[v].move(opt.step, s.v1[v]));
        s.held[v] = 0;
      });
    }
    errors.rethrow();
    // Fold guard, as in relax_global (two phases per round: thread-count independent).
    long held = 0;
    for (int rnd = 0; rnd < 3; ++rnd) {
      long reverted = 0;
#pragma omp parallel if (nm > kParallelMin)
      {
#pragma omp for schedule(static)
        for (index_t i = 0; i < nm; ++i) errors.run([&] {
          const index_t v = s.moving[i];
          s.revert[v] = false;
          if (!((mesh.position(v) - s.x0[v]).squaredNorm() > 0)) return;
          const double after = fold_measure(mesh, state, v);
          if (!(after < kFoldLimit)) return;
          // The star at the step start: moving nodes at x0 (s.marks holds
          // the moving set), the others where they are.
          const double before = fold_measure_at(mesh, v, s.n0[v], [&](index_t w) -> const Vec3& {
            return s.marks.vertex(w) ? s.x0[w] : mesh.position(w);
          });
          s.revert[v] = after < before;
        });
#pragma omp for schedule(static) reduction(+ : reverted)
        for (index_t i = 0; i < nm; ++i) errors.run([&] {
          const index_t v = s.moving[i];
          if (!s.revert[v]) return;
          move_to(mesh, frozen, state, v, s.x0[v]);
          s.held[v] = 1;
          ++reverted;
        });
      }
      errors.rethrow();
      if (reverted == 0) break;
    }
    for (const index_t v : s.moving) {
      act.touch(v);
      held += s.held[v];
    }
    r.held = held;
  }
  return r;
}

RelaxResult relax_local(SurfaceMesh& mesh, const FrozenSurface& frozen, NodeState& state,
                        Targets& targets, const std::vector<index_t>& nodes,
                        const RelaxOptions& opt, LocalRelaxScratch& s) {
  const std::size_t m = nodes.size();
  s.x0.resize(m);
  s.v1.resize(m);
  s.x1.resize(m);
  s.len.resize(m);
  s.fold0.resize(m);
  RelaxResult r;
  for (;;) {
    double vmax = 0;
    for (std::size_t i = 0; i < m; ++i) {
      s.v1[i] = node_velocity(mesh, state, targets, nodes[i], &s.len[i]);
      s.fold0[i] = fold_measure(mesh, state, nodes[i]);
      vmax = std::max(vmax, s.v1[i].norm());
    }
    r.max_speed = vmax;
    r.converged = vmax < opt.epsilon;
    if (r.converged || r.iterations >= opt.max_iterations) break;
    ++r.iterations;
    for (std::size_t i = 0; i < m; ++i) {
      const index_t v = nodes[i];
      s.x0[i] = mesh.position(v);
      move_to(mesh, frozen, state, v, s.x0[i] + s.len[i].move(opt.step, s.v1[i]));
    }
    for (std::size_t i = 0; i < m; ++i) {
      const index_t v = nodes[i];
      s.x1[i] = s.x0[i] +
                s.len[i].move(opt.step, 0.5 * (s.v1[i] + node_velocity(mesh, state, targets, v)));
    }
    for (std::size_t i = 0; i < m; ++i) {
      const index_t v = nodes[i];
      move_to(mesh, frozen, state, v, s.x1[i]);
    }
    for (int round = 0; round < 3; ++round) {  // fold guard, as in relax_global
      int reverted = 0;
      for (std::size_t i = 0; i < m; ++i) {
        const index_t v = nodes[i];
        if ((mesh.position(v) - s.x0[i]).squaredNorm() > 0 &&
            step_folds(mesh, state, v, s.fold0[i])) {
          move_to(mesh, frozen, state, v, s.x0[i]);
          ++reverted;
        }
      }
      if (reverted == 0) break;
    }
  }
  if (r.iterations > 0) refresh_targets(mesh, state.rho0, nodes, targets, s.marks, s.refresh);
  return r;
}

EnergyStats mesh_energy(const SurfaceMesh& mesh, const Targets& t) {
  EnergyStats e;
  for (index_t h = 0; h < 3 * mesh.face_slots(); ++h) {
    if (mesh.face_deleted(SurfaceMesh::face_of(h))) continue;
    const index_t a = mesh.from(h), b = mesh.to(h);
    if (a > b) continue;  // each edge once
    const double l = (mesh.position(b) - mesh.position(a)).norm();
    const double l0 = t.edge(a, b);
    e.energy += 0.5 * (l - l0) * (l - l0);
    if (l0 > 0) e.max_rel = std::max(e.max_rel, std::abs(l / l0 - 1.0));
  }
  return e;
}

}  // namespace asmesh
