#include "remesh/restructure.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "remesh/field_transfer.hpp"
#include "remesh/frozen_surface.hpp"
#include "remesh/length_scale.hpp"
#include "remesh/relax.hpp"
#include "remesh/repair.hpp"
#include "remesh/targets.hpp"

namespace asmesh {

namespace {

// Caps the OpenMP team size for the duration of one call, then restores the
// caller's setting (0 = leave the host's setting alone).
class ThreadCap {
 public:
  explicit ThreadCap(int cap) : old_(omp_get_max_threads()), set_(cap > 0) {
    if (set_) omp_set_num_threads(cap);
  }
  ~ThreadCap() {
    if (set_) omp_set_num_threads(old_);
  }
  ThreadCap(const ThreadCap&) = delete;
  ThreadCap& operator=(const ThreadCap&) = delete;

 private:
  int old_;
  bool set_;
};

void check_positive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v))
    fail(ASM_E_INVALID_ARGUMENT, "parameter '", name, "' = ", v, " must be positive and finite");
}

}  // namespace

RestructureReport restructure(SurfaceMesh& mesh, const Params& params,
                              const RestructureInputs& inputs, const RestructureTuning& tuning,
                              RestructureReport* report_on_failure) {
  const auto t0 = std::chrono::steady_clock::now();
  const double alpha = params.get(ASM_PARAM_ALPHA);
  const double eps = params.get(ASM_PARAM_EPSILON);
  const double step = params.get(ASM_PARAM_RELAX_STEP);
  const double L0 = params.get(ASM_PARAM_MAX_LENGTH);
  const double c2 = params.get(ASM_PARAM_GAP_COEFFICIENT);
  const std::int64_t max_passes = params.get_int(ASM_PARAM_MAX_PASSES);
  const std::int64_t max_vertices = params.get_int(ASM_PARAM_MAX_VERTICES);
  check_positive(alpha, "alpha");
  check_positive(eps, "epsilon");
  check_positive(step, "relax_step");
  if (!(L0 >= 0) || !(c2 >= 0))
    fail(ASM_E_INVALID_ARGUMENT, "parameters 'max_length' (", L0, ") and 'gap_coefficient' (", c2,
         ") must be >= 0");
  if (max_passes < 1) fail(ASM_E_INVALID_ARGUMENT, "parameter 'max_passes' must be >= 1");
  if (!inputs.user_L.empty()) {
    if (inputs.user_L.size() != static_cast<std::size_t>(mesh.vertex_slots()))
      fail(ASM_E_INVALID_ARGUMENT, "user length scales: ", inputs.user_L.size(), " values for ",
           mesh.vertex_slots(), " vertices");
    for (std::size_t i = 0; i < inputs.user_L.size(); ++i)
      if (!(inputs.user_L[i] > 0))
        fail(ASM_E_INVALID_ARGUMENT, "user length scale at vertex ", i, " is ", inputs.user_L[i],
             ": it must be positive (+inf for none)");
  }
  ThreadCap threads(static_cast<int>(params.get_int(ASM_PARAM_MAX_THREADS)));

  RestructureReport rep;
  rep.nodes_in = mesh.vertex_count();

  // Work on a copy (failure atomicity); repair it for the fits, then freeze.
  SurfaceMesh work = mesh;
  std::vector<index_t> kept(static_cast<std::size_t>(work.vertex_slots()));
  for (index_t v = 0; v < work.vertex_slots(); ++v) kept[v] = v;
  {
    // Track which input vertices survive the repair (for user_L).
    FieldData id{"__asmesh_input_id", 1, 0, {}};
    id.values.resize(static_cast<std::size_t>(work.vertex_slots()));
    for (index_t v = 0; v < work.vertex_slots(); ++v) id.values[v] = v;
    work.fields().push_back(std::move(id));
    rep.repairs = repair_valence(work);
    const FieldData& f = work.fields().back();
    kept.resize(static_cast<std::size_t>(work.vertex_slots()));
    for (index_t v = 0; v < work.vertex_slots(); ++v) kept[v] = static_cast<index_t>(f.values[v]);
    work.fields().pop_back();
  }
  FrozenSurface frozen(work);

  // Length scale and rho0 on the frozen nodes, once per call (eq. 5-8, 14).
  std::vector<double> user_L;
  if (!inputs.user_L.empty()) {
    user_L.resize(kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i) user_L[i] = inputs.user_L[kept[i]];
  }
  LengthScaleOptions lso;
  lso.alpha = alpha;
  lso.L0 = L0;
  lso.c2 = c2;
  lso.user_L = &user_L;
  LengthScale ls = compute_length_scale(frozen, lso);
  rep.target_nodes = integrate_density(frozen.mesh(), ls.rho0);
  // The node cap, before refining (N ~ integral of rho0, Sec. 2.1; the 5%
  // margin covers the scatter of the final count about it).
  if (rep.target_nodes * 1.05 > static_cast<double>(max_vertices))
    fail(ASM_E_LIMIT, "restructuring at alpha = ", alpha, " needs about ",
         static_cast<long long>(rep.target_nodes), " nodes (integral of rho0 dS), more than "
         "max_vertices = ", max_vertices);
  frozen.set_density(std::move(ls.rho0));

  // Current nodes start at the frozen ones.
  NodeState state;
  state.resize(work.vertex_slots());
  for (index_t v = 0; v < work.vertex_slots(); ++v) state.hint[v] = v;
  project_all(work, frozen, state);

  Targets targets;
  compute_targets(work, state.rho0, targets);
  {
    const EnergyStats e = mesh_energy(work, targets);
    rep.energy_before = e.energy;
  }

  TopologyOptions topo = tuning.topology;
  topo.local.step = step;
  topo.local.epsilon = eps;
  topo.max_vertices = static_cast<index_t>(std::min<std::int64_t>(max_vertices, 2000000000));
  ReconnectOptions rec = tuning.reconnect;
  OperationScratch scratch;

  // One pass: global relaxation (eq. 9, 11) with a reconnection sweep (A.1)
  // every kRelaxChunk steps, so the relaxation never works against a
  // non-Delaunay configuration; then additions and subtractions (eq. 12).
  // Returns true if nothing changed and eq. (11) holds.
  constexpr int kRelaxChunk = 5;
  auto pass_once = [&]() {
    ++rep.passes;
    RelaxResult rr;
    long flips = 0;
    int steps = 0;
    for (;;) {
      RelaxOptions chunk{step, eps, std::min(kRelaxChunk, tuning.global_relax_iterations - steps)};
      rr = relax_global(work, frozen, state, targets, chunk);
      steps += rr.iterations;
      const ReconnectResult rc = reconnect(work, state, rec);
      flips += rc.flips;
      if ((rr.converged && rc.flips == 0) || steps >= tuning.global_relax_iterations) break;
      if (rr.iterations == 0 && rc.flips == 0) break;
    }
    rep.relax_iterations += steps;
    rep.max_speed = rr.max_speed;
    rep.held_nodes = rr.held;
    rep.flips += flips;
    if (flips > 0) compute_targets(work, state.rho0, targets);
    const long add = add_nodes(work, frozen, state, targets, topo, scratch);
    const long sub = subtract_nodes(work, frozen, state, targets, topo, scratch);
    rep.added += add;
    rep.removed += sub;
    return rr.converged && flips == 0 && add == 0 && sub == 0;
  };

  // Valence constraint (docs/remesher.md): the fits live on the frozen input,
  // so Nc >= 5 is needed only on the output. Phase 1 lets reconnection leave
  // Nc = 4; the clean-up raises every node back to Nc >= 5 (link flips chosen
  // by the Delaunay margin, else subtraction); phase 2 is the paper's
  // algorithm with Nc >= 5 from that near-equilibrium mesh.
  const std::int64_t phase2_passes = std::min<std::int64_t>(10, std::max<std::int64_t>(1, max_passes / 2));
  const std::int64_t phase1_passes = std::max<std::int64_t>(1, max_passes - phase2_passes);
  rec.min_valence = std::min(tuning.pass_min_valence, 5);
  topo.reconnect = rec;
  for (std::int64_t pass = 0; pass < phase1_passes; ++pass)
    if (pass_once()) break;
  rec.min_valence = 5;
  topo.reconnect = rec;
  {
    std::vector<index_t> stuck;
    rep.flips += raise_valence(work, state, rec, &stuck);
    if (!stuck.empty()) {
      compute_targets(work, state.rho0, targets);
      rep.removed += subtract_low_valence(work, frozen, state, targets, topo, scratch, stuck);
      rep.flips += raise_valence(work, state, rec, &stuck);
    }
    rep.low_valence_left = static_cast<long>(stuck.size());
    compute_targets(work, state.rho0, targets);
  }
  // Phase 2 gets the passes phase 1 left (at least one).
  const std::int64_t phase2_left = std::max<std::int64_t>(1, max_passes - rep.passes);
  for (std::int64_t pass = 0; pass < phase2_left; ++pass)
    if (pass_once()) {
      rep.converged = true;
      break;
    }
  rep.relax_iterations += scratch.relax_iterations;
  rep.blocked_subtractions = scratch.blocked_subtractions;

  compute_targets(work, state.rho0, targets);
  const EnergyStats e = mesh_energy(work, targets);
  rep.energy_after = e.energy;
  rep.max_rel_deviation = e.max_rel;
  rep.target_nodes_out = integrate_density(work, state.rho0);

  transfer_fields(frozen, mesh, work, state);
  work.compact();
  rep.nodes_out = work.vertex_count();
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string problem = work.check_consistency();
  if (!problem.empty()) fail(ASM_E_INTERNAL, "restructured mesh is inconsistent: ", problem);

  std::swap(mesh, work);
  if (!rep.converged) {
    if (report_on_failure) *report_on_failure = rep;
    fail(ASM_E_NOT_CONVERGED, "restructuring did not converge in ", max_passes,
         " passes (max |xdot| = ", rep.max_speed, ", epsilon = ", eps,
         "); the mesh is valid and restructured, but not fully equilibrated");
  }
  return rep;
}

}  // namespace asmesh
