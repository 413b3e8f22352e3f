// asm_restructure's engine: adaptive restructuring of a SurfaceMesh after
// Cristini, Blawzdziewicz & Loewenberg 2001, Sec. 2 and Appendix A.
//
// One call: repair the input for the fits (Nc >= 5), freeze its surface
// representation (frozen_surface.hpp), compute L and rho0 on it (eq. 5-8,
// 14), then repeat passes of {global relaxation (eq. 9, 11) with a
// reconnection sweep (A.1) every few steps; three-node addition, each
// followed by reconnection and relaxation of its region; one-node
// subtraction (eq. 12-13)} until (11), (12) and (A.1) hold everywhere.
// Phase 1 lets reconnection leave Nc = 4 (the fits are on the frozen input,
// not on the current mesh); a clean-up restores Nc >= 5 and phase 2 runs the
// same passes with the paper's Nc >= 5 constraint. See docs/remesher.md.
#pragma once

#include <functional>
#include <vector>

#include "core/params.hpp"
#include "core/surface_mesh.hpp"
#include "remesh/operations.hpp"
#include "remesh/reconnect.hpp"

namespace asmesh {

/// Inputs beyond Params.
struct RestructureInputs {
  /// Per input vertex user length scale entering eq. (5) (+inf = none);
  /// empty = none. Filled by the C layer from host callbacks.
  std::vector<double> user_L;
};

/// What one pass did (RestructureTuning::on_pass; benchmarks and tests).
struct PassTrace {
  int pass = 0;   ///< 1-based, over both phases
  int phase = 1;  ///< 1 (Nc >= 4 allowed) or 2 (the paper's Nc >= 5)
  /// The check before convergence: every node was put on every work list
  /// after a pass that changed nothing. With exact work lists it finds
  /// nothing to do (tests/unit/remesh_worklist_test.cpp).
  bool verification = false;
  index_t nodes = 0;       ///< live nodes after the pass
  int relax_steps = 0;     ///< global Heun steps
  long relaxed_nodes = 0;  ///< node updates of those steps (sum over steps)
  long flips = 0, added = 0, removed = 0;
  double max_speed = 0;  ///< eq. (11) at the end of the relaxation
  double seconds_relax = 0, seconds_reconnect = 0, seconds_add = 0, seconds_subtract = 0;
};

/// Internal knobs (defaults are the documented choices; tests and benchmarks
/// may vary them).
struct RestructureTuning {
  /// The fits of the frozen surface (geometry/vertex_geometry.hpp).
  GeometryOptions geometry = frozen_surface_geometry();
  TopologyOptions topology;
  ReconnectOptions reconnect;
  int global_relax_iterations = 50;  ///< cap per pass
  /// Relaxation cap of a pass that follows one whose additions and
  /// subtractions changed more than bulk_fraction of the nodes.
  int bulk_relax_iterations = 10;
  double bulk_fraction = 0.01;
  /// Bulk refinement of at least this many nodes renumbers the mesh
  /// spatially after each pass (remesh/reorder.hpp).
  index_t reorder_min_nodes = 20000;
  /// Least Nc a reconnection or subtraction may leave during phase 1 (4: the
  /// documented deviation; 5: the paper's constraint throughout). The
  /// output always has Nc >= 5 where the clean-up can reach it.
  int pass_min_valence = 4;
  /// End phase 1 with a verification pass too (PassTrace::verification;
  /// for the tests of the work lists: phase 2 always ends with one).
  bool verify_phase1 = false;
  /// Run phase 2's full check even where phase 1 ended with one that found
  /// nothing and the clean-up changed nothing (off: it cannot find anything;
  /// on: for the tests that show that).
  bool verify_phase2_after_phase1 = false;
  /// The final check of the output (restructure.cpp: finite, no degenerate
  /// or folded triangle, volumes positive and near the input's); off only
  /// to look at what a failing input would have given (tools, never the C API).
  bool check_output = true;
  /// Called after every pass (may be empty).
  std::function<void(const PassTrace&)> on_pass;
};

struct RestructureReport {
  index_t nodes_in = 0, nodes_out = 0;
  long added = 0, removed = 0, flips = 0;
  long blocked_subtractions = 0;  ///< regions over-resolved where no fill qualified
  long repairs = 0;               ///< operations of the input repair
  long kept_nodes = 0;            ///< unresolved input nodes kept in place (ASM_PARAM_FEATURES)
  int passes = 0;
  long relax_iterations = 0;  ///< global + local Heun steps
  double energy_before = 0;   ///< eq. (1) on the (repaired) input
  double energy_after = 0;
  double max_rel_deviation = 0;  ///< max |l / l0 - 1| at the end
  double target_nodes = 0;       ///< integral of rho0 over the surface (Sec. 2.1)
  /// The same integral on the output mesh (rho0 at its nodes, its node
  /// areas): the better estimate where the input polyhedron is coarse (its
  /// chordal area error biases target_nodes low).
  double target_nodes_out = 0;
  double max_speed = 0;       ///< max |xdot| at the end, eq. (11)
  long low_valence_left = 0;  ///< nodes with Nc < 5 the clean-up could not raise
  long held_nodes = 0;        ///< nodes the fold guard held in the last relaxation step
  double seconds = 0;
  /// Where the time went: repair + fits + length scale; global relaxation;
  /// reconnection sweeps; additions; subtractions; valence clean-up; fields
  /// and compaction. They add up to about `seconds`.
  double seconds_setup = 0, seconds_relax = 0, seconds_reconnect = 0, seconds_add = 0,
         seconds_subtract = 0, seconds_cleanup = 0, seconds_finish = 0;
  bool converged = false;
};

/// \brief Restructures `mesh` in place (strong guarantee: on any error the
///        mesh is unchanged, except ASM_E_NOT_CONVERGED, below). The result
///        is compact; fields are carried.
/// Throws Error: ASM_E_INVALID_ARGUMENT (parameters, user_L), ASM_E_INVALID_MESH
/// (input the fits cannot accept, with the reason), ASM_E_LIMIT (the estimated
/// node count exceeds MAX_VERTICES; checked before refining),
/// ASM_E_NOT_CONVERGED (pass cap reached: in that case the restructured mesh
/// IS swapped in -- it is valid, only not fully equilibrated -- and the report
/// is written to `*report_on_failure` if given). A result that fails the
/// final check (non-finite, degenerate or folded triangles, a surface inside
/// out or far from the input's volume: an input whose fits do not resolve
/// its surface) is ASM_E_INVALID_MESH ("restructuring this mesh failed:
/// ..."), the mesh unchanged.
RestructureReport restructure(SurfaceMesh& mesh, const Params& params,
                              const RestructureInputs& inputs = {},
                              const RestructureTuning& tuning = {},
                              RestructureReport* report_on_failure = nullptr);

}  // namespace asmesh
