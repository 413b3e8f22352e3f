// Work lists of the restructuring (docs/remesher.md, "O(N): work lists"):
// which nodes changed since each procedure last looked at them, so that
// later passes touch only the regions that change instead of sweeping the
// whole mesh. Every change of a node's position or of its star's
// connectivity is recorded with touch(); each procedure takes its own list.
//
// Lists hold vertex slots, each at most once; take() hands them over in
// increasing index order, so the work done does not depend on the order in
// which nodes were touched (nor on the thread count).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/surface_mesh.hpp"

namespace asmesh {

class WorkSet {
 public:
  void add(index_t v) {
    if (static_cast<std::size_t>(v) >= flag_.size())
      flag_.resize(static_cast<std::size_t>(v) + 1 + flag_.size() / 2, 0);
    if (!flag_[v]) {
      flag_[v] = 1;
      list_.push_back(v);
    }
  }
  /// Every live vertex of `mesh`.
  void add_all(const SurfaceMesh& mesh) {
    for (index_t v = 0; v < mesh.vertex_slots(); ++v)
      if (!mesh.vertex_deleted(v)) add(v);
  }
  bool contains(index_t v) const { return static_cast<std::size_t>(v) < flag_.size() && flag_[v]; }
  std::size_t size() const { return list_.size(); }
  bool empty() const { return list_.empty(); }
  /// Moves the live members, sorted, into `out` (replacing its contents) and
  /// empties the set.
  void take(const SurfaceMesh& mesh, std::vector<index_t>& out) {
    out.clear();
    for (index_t v : list_) {
      flag_[v] = 0;
      if (v < mesh.vertex_slots() && !mesh.vertex_deleted(v)) out.push_back(v);
    }
    list_.clear();
    std::sort(out.begin(), out.end());
  }

 private:
  std::vector<std::uint8_t> flag_;
  std::vector<index_t> list_;
};

/// Scratch of reconnect_active: when each halfedge was last tested and when
/// a flip last changed each node's star, on one clock (a flip advances it),
/// so that a test whose inputs have not changed since it was made in the
/// same call is not made again: its answer would be the same.
struct FlipClock {
  std::vector<std::uint32_t> tested;   ///< by halfedge slot
  std::vector<std::uint32_t> changed;  ///< by vertex slot
  std::uint32_t now = 0;
};

struct Activity {
  WorkSet retarget;  ///< rho0 or star connectivity changed: targets (A.2-A.5) to refresh around
  WorkSet relax;     ///< velocity (eq. 9) to re-evaluate
  WorkSet flip;      ///< spokes and link edges to re-test for (A.1)
  WorkSet scan;      ///< regions (eq. 12-13) around to re-count
  WorkSet sweep;     ///< scratch of reconnect_active (kept: its flags span the mesh)
  FlipClock clock;   ///< scratch of reconnect_active
  /// v moved or its star changed.
  void touch(index_t v) {
    retarget.add(v);
    relax.add(v);
    flip.add(v);
    scan.add(v);
  }
  void touch_all(const SurfaceMesh& mesh) {
    retarget.add_all(mesh);
    relax.add_all(mesh);
    flip.add_all(mesh);
    scan.add_all(mesh);
  }
};

}  // namespace asmesh
