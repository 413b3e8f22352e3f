// Optimal triangle areas, node length scales and edge lengths on the current
// mesh, and node counts of local regions: the averaging operations of
// Appendix A.2 (eq. A.2-A.7).
#pragma once

#include <cstdint>
#include <vector>

#include "core/surface_mesh.hpp"
#include "remesh/activity.hpp"

namespace asmesh {

/// Targets on the current mesh; vertex arrays by vertex slot, A0 by face slot.
struct Targets {
  std::vector<double> rho_bar;  ///< eq. (A.3)
  std::vector<double> A0;       ///< eq. (A.2)
  std::vector<double> rootA0;   ///< sqrt(A0), by face slot (what eq. A.5 averages)
  std::vector<double> l0p;      ///< l0'(i), eq. (A.5)
  /// l0 of the edge (a, b), eq. (A.4).
  double edge(index_t a, index_t b) const { return 0.5 * (l0p[a] + l0p[b]); }
};

/// Stamp-based vertex/face marks and ring collection without per-call allocation.
class Marks {
 public:
  void begin(index_t vertex_slots, index_t face_slots);
  bool vertex(index_t v) const { return vmark_[v] == stamp_; }
  bool face(index_t f) const { return fmark_[f] == stamp_; }
  void mark_vertex(index_t v) { vmark_[v] = stamp_; }
  void mark_face(index_t f) { fmark_[f] = stamp_; }

 private:
  std::vector<std::uint32_t> vmark_, fmark_;
  std::uint32_t stamp_ = 0;
};

/// Appends to `out` the seeds and every vertex within `rings` edges of them,
/// each once (uses `marks`, starting a new stamp). If `layer_end` is given,
/// layer_end[r] is out's size after ring r (r = 0 .. rings; 0 = the seeds).
void collect_rings(const SurfaceMesh& mesh, const std::vector<index_t>& seeds, int rings,
                   std::vector<index_t>& out, Marks& marks, std::size_t* layer_end = nullptr);

/// All targets from rho0 at the current nodes; OpenMP parallel.
void compute_targets(const SurfaceMesh& mesh, const std::vector<double>& rho0, Targets& t);

/// Recomputes the targets that depend on rho0 at `changed` (or on the
/// connectivity around them): rho_bar within one ring, A0 of the faces there,
/// l0' within two more rings. Grows the arrays to the mesh's slot counts.
void refresh_targets(const SurfaceMesh& mesh, const std::vector<double>& rho0,
                     const std::vector<index_t>& changed, Targets& t, Marks& marks,
                     std::vector<index_t>& scratch);

/// Brings the targets up to date with the changes recorded in
/// activity.retarget (taken): refresh_targets() around them, or
/// compute_targets() when they are more than a quarter of the mesh. Every
/// node whose velocity (eq. 9) the refreshed l0' enter -- one ring beyond
/// the refreshed ones -- goes into activity.relax. Returns the number of
/// nodes whose targets were recomputed.
std::size_t sync_targets(const SurfaceMesh& mesh, const std::vector<double>& rho0, Targets& t,
                         Activity& activity, Marks& marks, std::vector<index_t>& scratch);

/// Node counts of a local region S_loc given by its vertex set (A.6, A.7).
struct RegionCount {
  double n = 0;   ///< actual nodes; border nodes weighted by the fraction of their triangles inside
  double n0 = 0;  ///< optimal nodes n S_loc / S0, eq. (A.6)
  double area = 0;  ///< S_loc: actual area of the region's triangles
  double S0 = 0;    ///< eq. (A.7): sum of their optimal areas
};

/// The region S_loc of the seeds (they and their first and second rings,
/// A.1.2) into `region` (as collect_rings(seeds, 2) lists it), and its count
/// (A.6, A.7): its triangles are those with all three corners in it, a node
/// counts by the fraction of its triangles inside. One sweep: the seeds and
/// their first ring have all their neighbours in the region, so all their
/// triangles are its without a test.
RegionCount count_local_region(const SurfaceMesh& mesh, const Targets& t,
                               const std::vector<index_t>& seeds, std::vector<index_t>& region,
                               Marks& marks);

}  // namespace asmesh
