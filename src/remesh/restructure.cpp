#include "remesh/restructure.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "remesh/features.hpp"
#include "remesh/field_transfer.hpp"
#include "remesh/frozen_surface.hpp"
#include "remesh/length_scale.hpp"
#include "remesh/relax.hpp"
#include "remesh/reorder.hpp"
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

double since(std::chrono::steady_clock::time_point& t) {
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

void check_positive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v))
    fail(ASM_E_INVALID_ARGUMENT, "parameter '", name, "' = ", v, " must be positive and finite");
}

// The safety net before the result is accepted: the rules asm_mesh_create
// applies (finite positions, no degenerate triangle, every surface a positive
// volume), plus no fold (a triangle standing more than 78 degrees off the
// smooth surface's normal at one of its corners, or facing against the sum
// of its corners' area-weighted normals), no edge cutting across the
// body (its ends' normals more than 120 degrees apart and twice as far as on
// any input edge), and every surface's volume within a factor kVolumeFactor
// of its frozen input's (the nodes stay on that surface, so only the chordal
// error of a coarse input may change it). Returns "" or what is wrong.
constexpr double kVolumeFactor = 4.0;
// A triangle standing more than 78 degrees off the surface normal at a
// corner counts as folded: the fold guard of the relaxation (relax.cpp)
// never steps a star beyond that, so only a pleat (a star whose triangles
// face in nearly opposite directions) gets there.
constexpr double kFoldCos = 0.2;
std::string output_problem(const SurfaceMesh& work, const FrozenSurface& frozen,
                           const NodeState& state) {
  std::ostringstream os;
  for (index_t v = 0; v < work.vertex_slots(); ++v)
    if (!work.vertex_deleted(v) && !work.position(v).allFinite()) {
      os << "node " << v << " has a non-finite position";
      return os.str();
    }
  const SurfaceMesh& in = frozen.mesh();
  // The output's own (unit) area-weighted vertex normals: a triangle facing
  // against their sum at its corners is folded whatever the fits say.
  std::vector<Vec3> area(static_cast<std::size_t>(work.vertex_slots()), Vec3::Zero());
  for (index_t f = 0; f < work.face_slots(); ++f) {
    if (work.face_deleted(f)) continue;
    const Vec3 a = work.face_area_vector(f);
    for (int k = 0; k < 3; ++k) area[work.corner(f, k)] += a;
  }
  for (Vec3& a : area) a.normalize();
  long folded = 0;
  index_t fold_node = kInvalid;
  for (index_t f = 0; f < work.face_slots(); ++f) {
    if (work.face_deleted(f)) continue;
    const Vec3 a = work.face_area_vector(f);
    if (work.face_degenerate(f)) {  // asm_mesh_create's rule
      os << "a triangle is degenerate (zero area)";
      return os.str();
    }
    index_t bad = kInvalid;
    // (A kept node of a sharp edge has no one normal: only the test against
    // the stars below applies at its corner.)
    for (int k = 0; k < 3 && bad == kInvalid; ++k)
      if (!state.is_pinned(work.corner(f, k)) &&
          !(a.dot(state.normal[work.corner(f, k)]) > kFoldCos * a.norm()))
        bad = work.corner(f, k);
    const index_t c0 = work.corner(f, 0);
    if (bad == kInvalid &&
        !(a.dot(area[c0] + area[work.corner(f, 1)] + area[work.corner(f, 2)]) > 0))
      bad = c0;
    if (bad != kInvalid && folded++ == 0) fold_node = bad;
  }
  // Long chords: an edge whose ends' surface normals differ by more than 120
  // degrees, and by more than twice as much as on any input edge, cuts
  // across the body instead of following the surface. Catches meshes whose
  // nodes crowded into one region (intersecting surfaces with a gap length
  // scale, found by fuzzing: volume 3.7 -> 1.0 with every node on its
  // sphere, no fold).
  if (folded == 0) {
    auto least_dot = [](const SurfaceMesh& m, const Vec3* n) {
      double least = 1;
      for (index_t h = 0; h < 3 * m.face_slots(); ++h)
        if (!m.face_deleted(SurfaceMesh::face_of(h)) && m.from(h) < m.to(h))
          least = std::min(least, n[m.from(h)].dot(n[m.to(h)]));
      return least;
    };
    // (Kept nodes: their stars' area-weighted normals.)
    std::vector<Vec3> normal = state.normal;
    for (index_t v = 0; v < work.vertex_slots(); ++v)
      if (!work.vertex_deleted(v) && state.is_pinned(v)) normal[v] = area[v];
    const double out = least_dot(work, normal.data());
    // (At 90 degrees a coarse but sound mesh was refused: a level-2 star
    // restructured at alpha 1, where edges are as long as the radii of
    // curvature, had an edge with normals 90.2 degrees apart in one build.)
    if (out < -0.5) {
      // Allowed: twice the input's largest angle (a flip of two input
      // triangles joins their far corners), at least 120 degrees.
      const double deg = 180 / 3.141592653589793;
      const double input =
          std::acos(std::clamp(least_dot(in, frozen.geometry().normal.data()), -1.0, 1.0));
      const double angle = std::acos(std::clamp(out, -1.0, 1.0));
      if (angle > 2 * input) {
        os << "an edge cuts across the surface (its ends' normals are " << angle * deg
           << " degrees apart, at most " << input * deg << " on the input)";
        return os.str();
      }
    }
  }
  if (folded > 0) {
    os << folded << " of its " << work.face_count()
       << " triangles are folded over (standing more than 78 degrees off the surface or "
          "facing against their corners' stars; the first at node "
       << fold_node << ")";
    return os.str();
  }
  // A surface of the output is compared with the frozen surface its first
  // node lies on.
  const std::vector<double> vout = work.volumes(), vfrozen = in.volumes();
  std::vector<index_t> origin(vout.size(), kInvalid);
  for (index_t v = 0; v < work.vertex_slots(); ++v) {
    if (work.vertex_deleted(v)) continue;
    index_t& o = origin[static_cast<std::size_t>(work.surface_of(v))];
    if (o == kInvalid) o = in.surface_of(state.hint[v]);
  }
  for (std::size_t s = 0; s < vout.size(); ++s) {
    const double vol = vout[s];
    const double vin = origin[s] == kInvalid ? vol : vfrozen[static_cast<std::size_t>(origin[s])];
    if (!(vol > 0) || !(vol <= kVolumeFactor * vin) || !(kVolumeFactor * vol >= vin)) {
      os << "surface " << s << " encloses a volume of " << vol << " (the input's: " << vin << ")";
      return os.str();
    }
  }
  return os.str();
}

// An unequilibrated result (the pass cap reached) is also checked against
// its own surface fits, the ones asm_mesh_geometry reports: a triangle
// facing against the fitted normals at all three of its corners is folded,
// though it may face along the input's fits (docs/reliability.md, fuzz
// finding 9: two 12-node spheres at one pass). A converged result is not
// refitted (the cost of a round's setup, on every time step).
std::string own_fit_problem(const SurfaceMesh& work) {
  const VertexGeometry g = compute_vertex_geometry(work, surface_geometry());
  // (Where a node's fit is unusable asm_mesh_geometry reports its
  // area-weighted normal: so does this check.)
  auto normal = [&](index_t v) {
    return g.status[v] == FitStatus::kOk || g.status[v] == FitStatus::kNotConverged
               ? g.normal[v]
               : area_weighted_normal(work, v);
  };
  long folded = 0;
  index_t first = kInvalid;
  for (index_t f = 0; f < work.face_slots(); ++f) {
    if (work.face_deleted(f)) continue;
    const Vec3 a = work.face_area_vector(f);
    bool against = true;
    for (int k = 0; k < 3 && against; ++k) {
      const index_t c = work.corner(f, k);
      against = !(a.dot(normal(c)) > 0);
    }
    if (against && folded++ == 0) first = work.corner(f, 0);
  }
  if (folded == 0) return "";
  std::ostringstream os;
  os << folded << " of its " << work.face_count()
     << " triangles face against its own surface fits at all three corners (the first at node "
     << first << ")";
  return os.str();
}

// Triangles of the (repaired) input facing against the fitted normal at one
// of their corners: an input that does not resolve its own surface.
long faces_against_fits(const FrozenSurface& frozen) {
  const SurfaceMesh& m = frozen.mesh();
  long n = 0;
  for (index_t f = 0; f < m.face_slots(); ++f) {
    if (m.face_deleted(f)) continue;
    const Vec3 a = m.face_area_vector(f);
    for (int k = 0; k < 3; ++k)
      if (!(a.dot(frozen.geometry().normal[m.corner(f, k)]) > 0)) {
        ++n;
        break;
      }
  }
  return n;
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
  const bool features = params.get_int(ASM_PARAM_FEATURES) != 0;
  const double valence_band = params.get(ASM_PARAM_VALENCE_BAND);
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
    rep.repairs = repair_valence(work, features);
    const FieldData& f = work.fields().back();
    kept.resize(static_cast<std::size_t>(work.vertex_slots()));
    for (index_t v = 0; v < work.vertex_slots(); ++v) kept[v] = static_cast<index_t>(f.values[v]);
    work.fields().pop_back();
  }
  // A large input in an arbitrary order (an icosphere's subdivision order,
  // another tool's file order) is renumbered along a Morton curve before the
  // frozen surface is built from it: the relaxation and every projection
  // walk it node by node, and on 1e5-1e6 nodes out-of-order neighbours cost
  // more than the work (docs/remesher.md, "O(N): memory locality").
  if (work.vertex_count() >= tuning.reorder_min_nodes) {
    const std::vector<index_t> map = reorder_spatially(work);
    if (!map.empty()) {
      std::vector<index_t> kept_new(static_cast<std::size_t>(work.vertex_slots()));
      for (std::size_t v = 0; v < map.size(); ++v)
        if (map[v] != kInvalid) kept_new[static_cast<std::size_t>(map[v])] = kept[v];
      kept.swap(kept_new);
    }
  }
  FrozenSurface frozen(work, tuning.geometry);
  // Sharp edges, corners and cone points (remesh/features.hpp): kept, on
  // the polyhedron, with L1 no shorter than their edges.
  Unresolved unresolved;
  if (features) {
    unresolved = unresolved_nodes(frozen);
    refuse_unresolved_surfaces(frozen.mesh(), unresolved, kept);
    if (unresolved.count > 0) frozen.set_polyhedral(unresolved.flag, unresolved.mean_edge);
    rep.kept_nodes = unresolved.count;
  }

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
  std::vector<double> min_L1;
  if (unresolved.count > 0) {
    min_L1.assign(unresolved.flag.size(), 0.0);
    for (std::size_t v = 0; v < min_L1.size(); ++v)
      if (unresolved.flag[v]) min_L1[v] = unresolved.mean_edge[v] / alpha;
    lso.min_L1 = &min_L1;
  }
  LengthScale ls = compute_length_scale(frozen, lso);
  // The kept nodes (remesh/features.hpp): frozen and current nodes are one
  // and the same here.
  std::vector<std::uint8_t> kept_nodes;
  if (unresolved.count > 0) {
    kept_nodes = kept_band(frozen.mesh(), unresolved.flag);
    grade_from_kept(frozen.mesh(), kept_nodes, alpha, ls.L, ls.rho0);
  }
  rep.target_nodes = integrate_density(frozen.mesh(), ls.rho0);
  // The node cap, before refining (N ~ integral of rho0, Sec. 2.1; the 5%
  // margin covers the scatter of the final count about it).
  // (Written so that NaN fails too; an infinite target, from a zero length
  // scale, e.g. touching surfaces with c2 > 0, cannot be cast to an integer.)
  if (!(rep.target_nodes * 1.05 <= static_cast<double>(max_vertices))) {
    if (!std::isfinite(rep.target_nodes))
      fail(ASM_E_LIMIT, "restructuring at alpha = ", alpha,
           " needs unboundedly many nodes: "
           "the length scale L of eq. (5) is zero at some node (surfaces touching, with "
           "gap_coefficient = ",
           c2, "?); max_vertices = ", max_vertices);
    fail(ASM_E_LIMIT, "restructuring at alpha = ", alpha, " needs about ",
         static_cast<long long>(std::min(rep.target_nodes, 9e18)),
         " nodes (integral of rho0 dS), more than max_vertices = ", max_vertices);
  }
  frozen.set_density(std::move(ls.rho0));

  // Current nodes start at the frozen ones.
  NodeState state;
  state.resize(work.vertex_slots());
  for (index_t v = 0; v < work.vertex_slots(); ++v) state.hint[v] = v;
  if (unresolved.count > 0) state.pinned = std::move(kept_nodes);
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
  // Additions stop at MAX_VERTICES and at a runaway bound: N ~ integral of
  // rho0 (Sec. 2.1), so twice that (plus a margin for tiny meshes) means the
  // passes are not converging (measured: the bumpy sphere, whose
  // poles are conical points, grew from 2562 to 64 000 nodes for a target
  // of 10 000; docs/remesher.md). The call then ends ASM_E_NOT_CONVERGED.
  const double runaway = 2.0 * rep.target_nodes + 1000.0;
  topo.max_vertices = static_cast<index_t>(
      std::min<double>(std::min<std::int64_t>(max_vertices, 2000000000),
                       std::max<double>(runaway, static_cast<double>(work.vertex_count()))));
  ReconnectOptions rec = tuning.reconnect;
  rec.valence_band = valence_band;  // (the key decides, not the tuning; topo.reconnect = rec below)
  OperationScratch scratch;

  // One pass: relaxation (eq. 9, 11) with a reconnection sweep (A.1) every
  // kRelaxChunk steps, so the relaxation never works against a non-Delaunay
  // configuration; then additions and subtractions (eq. 12). All on work
  // lists (docs/remesher.md, "O(N): work lists"): only the nodes whose
  // surroundings changed are evaluated, tested and counted. `verify` puts
  // every node on every list first (the check before declaring convergence).
  // Returns true if nothing changed and eq. (11) holds.
  constexpr int kRelaxChunk = 5;
  int phase = 1;
  Activity act;
  act.touch_all(work);
  ActiveRelaxScratch relax_scratch;
  std::vector<index_t> candidates;
  // Nodes added + removed by the last pass; before the first, the expected
  // change of the node count (a coarse input is refined in bulk at once).
  double last_ops = std::abs(rep.target_nodes - static_cast<double>(work.vertex_count()));
  bool quiet_before = false;  // the last pass changed nothing (for PassTrace)
  std::chrono::steady_clock::time_point clock = t0;
  rep.seconds_setup = since(clock);
  // Spatial renumbering of `work` with everything indexed by its vertices.
  auto renumber = [&]() {
    std::vector<index_t> lists[4];
    act.retarget.take(work, lists[0]);
    act.relax.take(work, lists[1]);
    act.flip.take(work, lists[2]);
    act.scan.take(work, lists[3]);
    const std::vector<index_t> map = reorder_spatially(work);
    if (map.empty()) {  // not rebuilt: put the lists back
      for (index_t v : lists[0]) act.retarget.add(v);
      for (index_t v : lists[1]) act.relax.add(v);
      for (index_t v : lists[2]) act.flip.add(v);
      for (index_t v : lists[3]) act.scan.add(v);
      return;
    }
    NodeState moved;
    moved.resize(work.vertex_slots());
    for (std::size_t v = 0; v < map.size(); ++v) {
      const index_t w = map[v];
      if (w == kInvalid) continue;
      moved.hint[w] = state.hint[v];
      moved.face[w] = state.face[v];
      moved.rho0[w] = state.rho0[v];
      moved.kappa[w] = state.kappa[v];
      moved.normal[w] = state.normal[v];
      moved.pinned[w] = state.pinned[v];
    }
    state = std::move(moved);
    for (index_t v : lists[0]) act.retarget.add(map[v]);
    for (index_t v : lists[1]) act.relax.add(map[v]);
    for (index_t v : lists[2]) act.flip.add(map[v]);
    for (index_t v : lists[3]) act.scan.add(map[v]);
    compute_targets(work, state.rho0, targets);
    relax_scratch = ActiveRelaxScratch{};
    scratch.lock.assign(scratch.lock.size(), 0);
  };
  // The next pass starts with every node on every list (act.touch_all above).
  bool lists_full = true;
  bool last_full = false;  // the last pass started so (a full check)
  auto pass_once = [&](bool verify) {
    ++rep.passes;
    if (verify) act.touch_all(work);
    last_full = verify || lists_full;
    lists_full = false;
    PassTrace tr;
    tr.pass = rep.passes;
    tr.phase = phase;
    tr.verification = verify && quiet_before;
    RelaxResult rr;
    long flips = 0;
    int steps = 0, rounds = 0;
    // While the operations still change more than a bulk_fraction of the
    // nodes per pass, their regions are changed again in the next pass:
    // relaxing them to eq. (11) first is wasted (docs/remesher.md).
    const int cap = last_ops > tuning.bulk_fraction * work.vertex_count()
                        ? std::min(tuning.bulk_relax_iterations, tuning.global_relax_iterations)
                        : tuning.global_relax_iterations;
    for (;;) {
      RelaxOptions chunk{step, eps, std::min(kRelaxChunk, cap - steps)};
      rr = relax_active(work, frozen, state, targets, act, chunk, relax_scratch, &tr.relaxed_nodes);
      steps += rr.iterations;
      tr.seconds_relax += since(clock);
      const ReconnectResult rc = reconnect_active(work, state, act, rec);
      flips += rc.flips;
      tr.seconds_reconnect += since(clock);
      if ((rr.converged && rc.flips == 0) || steps >= cap) break;
      if (rr.iterations == 0 && rc.flips == 0) break;
      // Flips without relaxation steps (a cycle of flips) must not loop forever.
      if (++rounds > tuning.global_relax_iterations / kRelaxChunk + 2) break;
    }
    rep.relax_iterations += steps;
    rep.max_speed = rr.max_speed;
    rep.held_nodes = rr.held;
    rep.flips += flips;
    tr.seconds_relax += since(clock);
    begin_operations(work, scratch);
    operation_candidates(work, act, scratch, candidates);
    const long add = add_nodes(work, frozen, state, targets, topo, scratch, act, candidates);
    tr.seconds_add = since(clock);
    const long sub = subtract_nodes(work, frozen, state, targets, topo, scratch, act, candidates);
    tr.seconds_subtract = since(clock);
    rep.added += add;
    rep.removed += sub;
    last_ops = static_cast<double>(add + sub);
    rep.seconds_relax += tr.seconds_relax;
    rep.seconds_reconnect += tr.seconds_reconnect;
    rep.seconds_add += tr.seconds_add;
    rep.seconds_subtract += tr.seconds_subtract;
    tr.nodes = work.vertex_count();
    tr.relax_steps = steps;
    tr.flips = flips;
    tr.added = add;
    tr.removed = sub;
    tr.max_speed = rr.max_speed;
    if (tuning.on_pass) tuning.on_pass(tr);
    // Bulk refinement appends nodes far from their neighbours in memory:
    // renumber along a Morton curve while it goes on (docs/remesher.md).
    if (add > 0 && last_ops > tuning.bulk_fraction * work.vertex_count() &&
        work.vertex_count() >= tuning.reorder_min_nodes)
      renumber();
    since(clock);
    return rr.converged && flips == 0 && add == 0 && sub == 0;
  };

  // Valence constraint (docs/remesher.md): the fits live on the frozen input,
  // so Nc >= 5 is needed only on the output. Phase 1 lets reconnection leave
  // Nc = 4; the clean-up raises every node back to Nc >= 5 (link flips chosen
  // by the Delaunay margin, else subtraction); phase 2 is the paper's
  // algorithm with Nc >= 5 from that near-equilibrium mesh.
  const std::int64_t phase2_passes =
      std::min<std::int64_t>(10, std::max<std::int64_t>(1, max_passes / 2));
  // A cap of one pass gets phase 2's pass only (the paper's algorithm, Nc >= 5),
  // so that the cap holds exactly; from two on each phase has at least one.
  const std::int64_t phase1_passes =
      max_passes > 1 ? std::max<std::int64_t>(1, max_passes - phase2_passes) : 0;
  rec.min_valence = std::min(tuning.pass_min_valence, 5);
  topo.reconnect = rec;
  bool phase1_quiet = false;
  for (std::int64_t pass = 0; pass < phase1_passes && !phase1_quiet; ++pass)
    phase1_quiet = pass_once(false);
  if (phase1_quiet && tuning.verify_phase1 && rep.passes < max_passes) {
    quiet_before = true;
    phase1_quiet = pass_once(true);
    quiet_before = false;
  }
  // Phase 1 ended with a full check that found nothing (its first pass on
  // an equilibrated input -- a verifying round of asm_restructure, a time
  // step's restructuring that has nothing to do -- or its verification).
  const bool phase1_verified = phase1_quiet && last_full;
  rec.min_valence = 5;
  topo.reconnect = rec;
  phase = 2;
  since(clock);
  long cleanup_ops = 0;
  {
    std::vector<index_t> stuck;
    cleanup_ops += raise_valence(work, state, rec, &stuck);
    if (!stuck.empty()) {
      compute_targets(work, state.rho0, targets);
      const long removed = subtract_low_valence(work, frozen, state, targets, topo, scratch, stuck);
      rep.removed += removed;
      cleanup_ops += removed + raise_valence(work, state, rec, &stuck);
    }
    rep.flips += cleanup_ops;
    rep.low_valence_left = static_cast<long>(stuck.size());
    compute_targets(work, state.rho0, targets);
    act.touch_all(work);  // the clean-up's flips and removals are not tracked one by one
  }
  rep.seconds_cleanup = since(clock);
  // Phase 2 gets the passes phase 1 left (at least one), unless phase 1
  // verified the mesh and the clean-up changed nothing: phase 2's stricter
  // Nc >= 5 allows a subset of phase 1's flips and subtractions (its
  // additions and relaxation are the same), so its full pass would find
  // nothing either (it was run, and found nothing, in every measured case;
  // docs/remesher.md, "Speed").
  if (phase1_verified && cleanup_ops == 0 && !tuning.verify_phase2_after_phase1)
    rep.converged = true;
  const std::int64_t phase2_left =
      rep.converged ? 0 : std::max<std::int64_t>(1, max_passes - rep.passes);
  // Convergence is declared only by a pass that started with every node on
  // every list (a full check of eq. 11, 12 and A.1) and changed nothing.
  bool verified = true;  // the clean-up put every node on every list
  for (std::int64_t pass = 0; pass < phase2_left; ++pass) {
    // (Phase 1 ended quiet and the clean-up changed nothing: phase 2's
    // stricter Nc >= 5 allows a subset of phase 1's flips and subtractions,
    // so its first, full pass must find nothing either.)
    quiet_before = pass > 0 ? verified : phase1_quiet && cleanup_ops == 0;
    const bool quiet = pass_once(verified);
    if (quiet && verified) {
      rep.converged = true;
      break;
    }
    verified = quiet;
  }
  rep.relax_iterations += scratch.relax_iterations;
  rep.blocked_subtractions = scratch.blocked_subtractions;

  compute_targets(work, state.rho0, targets);
  const EnergyStats e = mesh_energy(work, targets);
  rep.energy_after = e.energy;
  rep.max_rel_deviation = e.max_rel;
  rep.target_nodes_out = integrate_density(work, state.rho0);

  // The result must be a mesh asm_mesh_create accepts, on the input's
  // surface and facing the same way. Inputs whose fits cannot carry the
  // restructuring (coarse, distorted stars; found by fuzzing) could fold or
  // turn it inside out; the mesh is then left as it was (docs/reliability.md).
  if (tuning.check_output) {
    std::string problem = output_problem(work, frozen, state);
    if (problem.empty() && !rep.converged) problem = own_fit_problem(work);
    if (!problem.empty()) {
      const long against = faces_against_fits(frozen);
      std::string why;
      // (Sharp edges and corners are one such input: ASM_PARAM_FEATURES.)
      const char* hint =
          features ? "" : ", or set ASM_PARAM_FEATURES = 1 if it has sharp edges or corners";
      if (against > 0)
        why = "the input does not resolve its own surface (" + std::to_string(against) +
              " of its triangles face against the local surface fits at their corners): refine "
              "it" +
              hint + "; ";
      else if (const Unresolved u = unresolved_nodes(frozen); u.count > 0) {
        std::ostringstream os;
        os << std::setprecision(3) << "the input does not resolve its own surface (" << u.count
           << " of its nodes have edges longer than their fitted radius of curvature or fits "
              "turned against their triangles, up to "
           << u.worst_kh << " times the radius at input node "
           << kept[static_cast<std::size_t>(u.worst_node)] << "): refine it" << hint << "; ";
        why = os.str();
      }
      fail(ASM_E_INVALID_MESH, "restructuring this mesh failed: ", problem, " after ", rep.passes,
           " passes (max |xdot| = ", rep.max_speed, "); ", why, "the mesh is unchanged");
    }
  }

  transfer_fields(frozen, mesh, work, state);
  work.compact();
  rep.nodes_out = work.vertex_count();
  rep.seconds_finish = since(clock);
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
