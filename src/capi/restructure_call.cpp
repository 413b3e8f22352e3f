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

// A vertex field added to the mesh for one restructuring, so that the engine
// carries it to the new nodes like any field ("asm_" names are reserved: no
// host field can clash); removed on every path out. After a successful
// restructuring (or ASM_E_NOT_CONVERGED) take() gives the values at the new
// nodes; after any other error the mesh is unchanged and they are the ones given.
class TemporaryField {
 public:
  TemporaryField(SurfaceMesh& mesh, const char* name, int components, std::vector<double> values)
      : mesh_(mesh), name_(name) {
    if (values.empty() || mesh.find_field(name)) return;
    FieldData f;
    f.name = name;
    f.components = components;
    f.flags = 0;
    f.values = std::move(values);
    mesh.fields().push_back(std::move(f));
    added_ = true;
  }
  ~TemporaryField() { take(); }
  TemporaryField(const TemporaryField&) = delete;
  TemporaryField& operator=(const TemporaryField&) = delete;

  bool added() const { return added_; }
  /// The field's values on the mesh's current vertex slots (empty if it was
  /// not added), the field removed.
  std::vector<double> take() {
    std::vector<double> values;
    if (!added_) return values;
    auto& fs = mesh_.fields();
    for (auto it = fs.begin(); it != fs.end(); ++it)
      if (it->name == name_) {
        values = std::move(it->values);
        fs.erase(it);
        break;
      }
    added_ = false;
    return values;
  }

 private:
  SurfaceMesh& mesh_;
  const char* name_;
  bool added_ = false;
};

bool fit_usable(FitStatus s) { return s == FitStatus::kOk || s == FitStatus::kNotConverged; }

const char* const kWarmVelocityField = "asm_warm_velocity";

// asm_mesh::warm_velocity if it still matches the vertex set (else it is
// stale and cleared), as the values to carry; a copy, so that a bad_alloc
// here leaves everything as it was.
std::vector<double> warm_velocity_to_carry(asm_mesh& mesh) {
  const std::size_t slots = static_cast<std::size_t>(mesh.mesh.vertex_slots());
  if (mesh.warm_velocity.size() != 3 * slots || mesh.mesh.find_field(kWarmVelocityField))
    mesh.warm_velocity.clear();
  return mesh.warm_velocity;
}

// Carries mesh.warm_velocity through a restructuring and puts it back, at the
// new nodes where the restructuring went through, on every path out.
class WarmVelocityCarrier {
 public:
  explicit WarmVelocityCarrier(asm_mesh& mesh)
      : mesh_(mesh), field_(mesh.mesh, kWarmVelocityField, 3, warm_velocity_to_carry(mesh)) {}
  ~WarmVelocityCarrier() {
    if (field_.added()) mesh_.warm_velocity = field_.take();
  }
  WarmVelocityCarrier(const WarmVelocityCarrier&) = delete;
  WarmVelocityCarrier& operator=(const WarmVelocityCarrier&) = delete;

 private:
  asm_mesh& mesh_;
  TemporaryField field_;
};

// Carries the hosts' length scales of one round to the nodes of its output,
// for the next round (restructure_mesh with max_rounds > 1): the callbacks
// are called once per asm_restructure, on the nodes the host gave (hosts
// fill their own per-node arrays for them), so a later round gets them
// interpolated like any vertex field. Carried as 1/L (0 for no bound, which
// interpolates).
class LengthCarrier {
 public:
  LengthCarrier(SurfaceMesh& mesh, const std::vector<double>& user_L)
      : field_(mesh, "asm_user_length", 1, inverses(user_L)) {}
  /// The carried lengths on the mesh's current vertex slots (empty if none).
  std::vector<double> take() { return inverses(field_.take()); }

 private:
  static std::vector<double> inverses(std::vector<double> x) {
    for (double& v : x) v = v > 0 ? 1.0 / v : std::numeric_limits<double>::infinity();
    return x;
  }
  TemporaryField field_;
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
  full.kept_nodes = r.kept_nodes;
  std::memcpy(out, &full, std::min(out->struct_size, sizeof full));
}

}  // namespace asmesh::capi
