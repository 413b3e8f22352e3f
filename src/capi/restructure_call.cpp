// The C layer's restructuring (restructure_call.hpp): host length-scale
// callbacks, the warm-start velocity carried through the node changes, and
// the C report struct.
#include "capi/restructure_call.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "geometry/vertex_geometry.hpp"
#include "remesh/restructure_rounds.hpp"

namespace asmesh::capi {

namespace {

// Name of the temporary field that carries asm_mesh::warm_velocity through a
// restructuring ("asm_" names are reserved: no host field can clash).
const char* const kWarmVelocityField = "asm_warm_velocity";

bool fit_usable(FitStatus s) { return s == FitStatus::kOk || s == FitStatus::kNotConverged; }

// Moves the temporary warm-velocity field (if present) back into
// mesh.warm_velocity and removes it from the mesh's fields, on every path out
// of restructure_mesh. On success and on ASM_E_NOT_CONVERGED the field holds
// the velocities interpolated at the new nodes; on any other error the mesh
// is unchanged and the field holds the original values.
class WarmVelocityCarrier {
 public:
  explicit WarmVelocityCarrier(asm_mesh& mesh) : mesh_(mesh) {
    const std::size_t slots = static_cast<std::size_t>(mesh.mesh.vertex_slots());
    if (mesh.warm_velocity.empty()) return;
    if (mesh.warm_velocity.size() != 3 * slots || mesh.mesh.find_field(kWarmVelocityField)) {
      mesh.warm_velocity.clear();  // stale: no longer matches the vertex set
      return;
    }
    FieldData f;
    f.name = kWarmVelocityField;
    f.components = 3;
    f.flags = 0;
    f.values = mesh.warm_velocity;  // copy: a bad_alloc here leaves everything as it was
    mesh.mesh.fields().push_back(std::move(f));
    added_ = true;
  }
  ~WarmVelocityCarrier() {
    if (!added_) return;
    auto& fs = mesh_.mesh.fields();
    for (auto it = fs.begin(); it != fs.end(); ++it)
      if (it->name == kWarmVelocityField) {
        mesh_.warm_velocity = std::move(it->values);
        fs.erase(it);
        break;
      }
  }
  WarmVelocityCarrier(const WarmVelocityCarrier&) = delete;
  WarmVelocityCarrier& operator=(const WarmVelocityCarrier&) = delete;

 private:
  asm_mesh& mesh_;
  bool added_ = false;
};

// Carries the hosts' length scales of one round to the nodes of its output,
// for the next round (restructure_mesh with max_rounds > 1): the callbacks
// are called once per asm_restructure, on the nodes the host gave (hosts
// fill their own per-node arrays for them), so a later round gets them
// interpolated like any vertex field. Stored as 1/L (0 for no bound, which
// interpolates), in a temporary "asm_" field removed on every path out.
class LengthCarrier {
 public:
  LengthCarrier(SurfaceMesh& mesh, const std::vector<double>& user_L) : mesh_(mesh) {
    if (user_L.empty() || mesh.find_field(kUserLengthField)) return;
    FieldData f;
    f.name = kUserLengthField;
    f.components = 1;
    f.flags = 0;
    f.values.resize(user_L.size());
    for (std::size_t i = 0; i < user_L.size(); ++i) f.values[i] = 1.0 / user_L[i];
    mesh.fields().push_back(std::move(f));
    added_ = true;
  }
  ~LengthCarrier() { take(); }
  /// The carried lengths on the mesh's current vertex slots (empty if none),
  /// the field removed.
  std::vector<double> take() {
    std::vector<double> L;
    if (!added_) return L;
    auto& fs = mesh_.fields();
    for (auto it = fs.begin(); it != fs.end(); ++it)
      if (it->name == kUserLengthField) {
        L = std::move(it->values);
        fs.erase(it);
        break;
      }
    added_ = false;
    for (double& x : L) x = x > 0 ? 1.0 / x : std::numeric_limits<double>::infinity();
    return L;
  }
  LengthCarrier(const LengthCarrier&) = delete;
  LengthCarrier& operator=(const LengthCarrier&) = delete;

 private:
  static constexpr const char* kUserLengthField = "asm_user_length";
  SurfaceMesh& mesh_;
  bool added_ = false;
};

}  // namespace

HostGeometry host_geometry(const SurfaceMesh& m) {
  const index_t n = m.vertex_slots();
  const std::size_t un = static_cast<std::size_t>(n);
  const VertexGeometry g = compute_vertex_geometry(m, surface_geometry());
  HostGeometry h;
  h.xyz.assign(3 * un, 0.0);
  h.normals.assign(3 * un, 0.0);
  h.curvatures.assign(2 * un, 0.0);
  for (index_t v = 0; v < n; ++v) {
    if (m.vertex_deleted(v)) continue;
    const std::size_t i = static_cast<std::size_t>(v);
    Vec3 nv;
    if (fit_usable(g.status[v])) {
      nv = g.normal[v];
      h.curvatures[2 * i] = g.kmin[v];
      h.curvatures[2 * i + 1] = g.kmax[v];
    } else {
      nv = area_weighted_normal(m, v);
      const double len = nv.norm();
      if (len > 0) nv /= len;
    }
    for (int c = 0; c < 3; ++c) {
      h.xyz[3 * i + c] = m.position(v)[c];
      h.normals[3 * i + c] = nv[c];
    }
  }
  return h;
}

std::vector<double> user_length_scales(const asm_mesh& mesh) {
  if (mesh.length_scales.empty()) return {};
  const SurfaceMesh& m = mesh.mesh;
  const index_t n = m.vertex_slots();
  const std::size_t un = static_cast<std::size_t>(n);
  const HostGeometry g = host_geometry(m);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> L(un, inf), out(un);
  for (std::size_t k = 0; k < mesh.length_scales.size(); ++k) {
    const asm_length_scale_entry& e = mesh.length_scales[k];
    std::fill(out.begin(), out.end(), inf);
    const int rc = e.fn(out.data(), &mesh, g.xyz.data(), g.normals.data(), g.curvatures.data(), un,
                        e.user_data);
    if (rc != 0) fail(ASM_E_CALLBACK, "length-scale callback ", k, " returned ", rc);
    for (index_t v = 0; v < n; ++v) {
      if (m.vertex_deleted(v)) continue;
      const double x = out[static_cast<std::size_t>(v)];
      if (!(x > 0))
        fail(ASM_E_CALLBACK, "length-scale callback ", k, " gave length ", x, " at vertex ", v,
             ": lengths must be > 0 (+INFINITY for no bound)");
      L[static_cast<std::size_t>(v)] = std::min(L[static_cast<std::size_t>(v)], x);
    }
  }
  return L;
}

RestructureReport restructure_mesh(asm_mesh& mesh, const Params& params,
                                   RestructureReport* report_on_failure, int max_rounds) {
  // Callbacks first: they see the mesh exactly as the host left it, once per
  // call; later rounds get their values carried to the new nodes.
  std::vector<double> user_L = user_length_scales(mesh);
  const auto one_round = [&](RestructureReport* on_failure) {
    RestructureInputs inputs;
    inputs.user_L = std::move(user_L);
    user_L.clear();
    LengthCarrier lengths(mesh.mesh, max_rounds > 1 ? inputs.user_L : std::vector<double>{});
    WarmVelocityCarrier carrier(mesh);
    const RestructureReport r =
        restructure(mesh.mesh, params, inputs, RestructureTuning{}, on_failure);
    user_L = lengths.take();
    return r;
  };
  if (max_rounds <= 1) return one_round(report_on_failure);
  // Strong guarantee over all rounds: a later round that fails (other than
  // by its pass cap) puts back the mesh the host gave.
  SurfaceMesh saved_mesh = mesh.mesh;
  std::vector<double> saved_warm = mesh.warm_velocity;
  try {
    return restructure_rounds(max_rounds, one_round, report_on_failure);
  } catch (const Error& e) {
    if (e.status() != ASM_E_NOT_CONVERGED) {
      mesh.mesh = std::move(saved_mesh);
      mesh.warm_velocity = std::move(saved_warm);
    }
    throw;
  } catch (...) {
    mesh.mesh = std::move(saved_mesh);
    mesh.warm_velocity = std::move(saved_warm);
    throw;
  }
}

void check_struct_size(std::size_t struct_size, const char* what) {
  if (struct_size < sizeof(std::size_t) || struct_size > kMaxReportSize)
    fail(ASM_E_INVALID_ARGUMENT, what, "->struct_size = ", struct_size, " is outside ",
         sizeof(std::size_t), "..", kMaxReportSize, " (set it to sizeof the struct)");
}

void fill_restructure_report(asm_restructure_report* out, const RestructureReport& r) {
  check_struct_size(out->struct_size, "report");
  asm_restructure_report full;
  std::memset(&full, 0, sizeof full);
  full.struct_size = out->struct_size;
  // The input repair (Nc = 3, 4) only removes nodes or flips edges; its
  // removals are the count difference the passes do not explain.
  const long repair_removed = std::max<long>(
      0, static_cast<long>(r.nodes_in) + r.added - r.removed - static_cast<long>(r.nodes_out));
  full.nodes_in = r.nodes_in;
  full.nodes_out = r.nodes_out;
  full.nodes_added = r.added;
  full.nodes_removed = r.removed + repair_removed;
  full.flips = r.flips + std::max<long>(0, r.repairs - repair_removed);
  full.relax_iterations = r.relax_iterations;
  full.passes = r.passes;
  full.converged = r.converged ? 1 : 0;
  full.energy_before = r.energy_before;
  full.energy_after = r.energy_after;
  full.max_tension = r.max_rel_deviation;
  full.max_speed = r.max_speed;
  full.target_nodes = r.target_nodes_out;
  full.seconds = r.seconds;
  std::memcpy(out, &full, std::min(out->struct_size, sizeof full));
}

}  // namespace asmesh::capi
