// `asmesh remesh IN OUT --alpha A [...] [--json]`: one asm_restructure of a
// mesh file (Sec. 2.2 and App. A of the paper), the result written to OUT
// and its report and quality printed. Also the quality keys that `asmesh
// info --alpha A` adds (asm_mesh_quality).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "common.hpp"

namespace asmcli {

asm_quality mesh_quality(const Mesh& mesh, const Params& params) {
  asm_quality q;
  std::memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  check(asm_mesh_quality(&q, mesh.get(), params.get()));
  return q;
}

void add_quality_keys(nlohmann::ordered_json& j, const asm_quality& q, double alpha) {
  j["alpha"] = alpha;
  j["edge_ratio_mean"] = q.edge_ratio_mean;
  j["edge_ratio_std"] = q.edge_ratio_std;
  j["edge_ratio_min"] = q.edge_ratio_min;
  j["edge_ratio_max"] = q.edge_ratio_max;
  j["energy"] = q.energy;
  j["target_nodes"] = q.target_nodes;
}

namespace {

using Json = nlohmann::ordered_json;

/// Exit status when the pass cap was reached (the mesh is still written).
constexpr int kExitNotConverged = 3;

struct RemeshOptions {
  std::string in;
  OutputOptions out;
  double alpha = 0.2;
  double max_length = 0.0;
  double gap_coefficient = 0.0;
  double epsilon = 0.05;
  int64_t max_passes = 100;
  bool features = false;
  double valence_band = 0.25;
  bool json = false;
};

/// Coordination number -> number of vertices, as `info` reports it: in a
/// closed manifold mesh each vertex has as many neighbours as triangles.
Json valence_json(const Mesh& mesh) {
  const std::vector<int32_t> tri = mesh.triangles();
  std::vector<int> incident(mesh.vertex_count(), 0);
  for (int32_t v : tri) ++incident[static_cast<size_t>(v)];
  std::map<int, size_t> hist;
  for (int n : incident) ++hist[n];
  Json j = Json::object();
  for (const auto& [k, count] : hist) j[std::to_string(k)] = count;
  return j;
}

void run(const RemeshOptions& o) {
  Params params;
  params.set_double(ASM_PARAM_ALPHA, o.alpha);
  params.set_double(ASM_PARAM_MAX_LENGTH, o.max_length);
  params.set_double(ASM_PARAM_GAP_COEFFICIENT, o.gap_coefficient);
  params.set_double(ASM_PARAM_EPSILON, o.epsilon);
  params.set_int(ASM_PARAM_MAX_PASSES, o.max_passes);
  params.set_int(ASM_PARAM_FEATURES, o.features ? 1 : 0);
  params.set_double(ASM_PARAM_VALENCE_BAND, o.valence_band);
  // The output's extension is checked before the (possibly long) run.
  const std::string ext = extension_of(o.out.path);
  if (o.out.quantization != 0 && ext != "drc" && ext != "draco")
    throw CommandError(
        "--quantization applies to Draco (.drc) output only, not to '" + o.out.path + "'",
        kExitUsage);
  if (o.out.ascii && ext != "ply")
    throw CommandError("--ascii applies to PLY (.ply) output only, not to '" + o.out.path + "'",
                       kExitUsage);

  Mesh mesh = Mesh::read(o.in);
  asm_restructure_report r;
  std::memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  const asm_status st = asm_restructure(mesh.get(), params.get(), &r);
  std::string not_converged;
  if (st == ASM_E_NOT_CONVERGED)
    not_converged = asm_last_error();
  else
    check_argument(st);
  write_output(mesh, o.out);

  const asm_quality q = mesh_quality(mesh, params);
  Json j;
  j["input"] = o.in;
  j["output"] = o.out.path;
  j["output_bytes"] = file_size(o.out.path);
  j["vertices"] = mesh.vertex_count();
  j["triangles"] = mesh.triangle_count();
  j["surfaces"] = mesh.surface_count();
  j["converged"] = r.converged != 0;
  j["seconds"] = r.seconds;
  j["passes"] = r.passes;
  j["nodes_in"] = r.nodes_in;
  j["nodes_added"] = r.nodes_added;
  j["nodes_removed"] = r.nodes_removed;
  j["flips"] = r.flips;
  j["relax_iterations"] = r.relax_iterations;
  j["energy_before"] = r.energy_before;
  j["max_tension"] = r.max_tension;
  j["max_speed"] = r.max_speed;
  j["kept_nodes"] = r.kept_nodes;
  add_quality_keys(j, q, o.alpha);
  j["min_angle_deg"] = q.min_angle_deg;
  j["max_angle_deg"] = q.max_angle_deg;
  j["valence"] = valence_json(mesh);
  j["area"] = mesh.area();
  j["volume"] = mesh.volume();

  if (o.json) {
    std::cout << j.dump(2, ' ', false, Json::error_handler_t::replace) << std::endl;
  } else {
    std::printf("remeshed    %s at alpha %g: %lld -> %zu vertices (+%lld -%lld, %lld flips)\n",
                o.in.c_str(), o.alpha, static_cast<long long>(r.nodes_in), mesh.vertex_count(),
                static_cast<long long>(r.nodes_added), static_cast<long long>(r.nodes_removed),
                static_cast<long long>(r.flips));
    std::printf("passes      %d, %s, %.3g s\n", r.passes,
                r.converged ? "converged" : "NOT converged (pass cap reached)", r.seconds);
    std::printf("edges l/l0  mean %.4f, std %.4f, min %.4f, max %.4f\n", q.edge_ratio_mean,
                q.edge_ratio_std, q.edge_ratio_min, q.edge_ratio_max);
    std::printf("energy      %.6g (input %.6g); integral of rho0 %.1f nodes\n", q.energy,
                r.energy_before, q.target_nodes);
    std::printf("angles      min %.4g deg, max %.4g deg\n", q.min_angle_deg, q.max_angle_deg);
    std::printf("valence    ");
    for (const auto& [k, count] : j["valence"].items())
      std::printf(" %s: %zu", k.c_str(), count.get<size_t>());
    std::printf("\n");
    report_written(mesh, o.out.path);
  }
  std::fflush(stdout);
  if (!not_converged.empty())
    throw CommandError(not_converged + " (written to '" + o.out.path + "')", kExitNotConverged);
}

}  // namespace

void register_remesh(CLI::App& app) {
  auto opts = std::make_shared<RemeshOptions>();
  RemeshOptions& o = *opts;
  CLI::App* sub = app.add_subcommand(
      "remesh", "Restructure a mesh adaptively at resolution alpha (asm_restructure)");
  sub->footer(
      "Node density follows the local length scale L = min(L0, L1 curvature, L2 gap) of eq. (5)\n"
      "with edges near alpha L. Nodes stay on the input's smooth surface. Exit status 3: the\n"
      "pass cap (--max-passes) was reached; the mesh is still written (valid, not fully\n"
      "equilibrated) and reported with \"converged\": false. JSON keys: docs/cli.md.\n");
  sub->add_option("IN", o.in, "Input mesh file (.ply .off .obj .drc)")->required();
  add_output_options(sub, o.out);
  sub->add_option("--alpha", o.alpha, "Resolution alpha of eq. (3): edge length / L")
      ->required()
      ->type_name("A");
  sub->add_option("--max-length", o.max_length,
                  "Upper bound L0 of eq. (5); 0 = each surface's volume-equivalent radius")
      ->type_name("L0");
  sub->add_option("--gap-coefficient", o.gap_coefficient,
                  "c2 of eq. (7) (refinement in gaps between surfaces); 0 = off")
      ->type_name("C2");
  sub->add_option("--epsilon", o.epsilon, "Equilibration tolerance of eq. (11)")->type_name("E");
  sub->add_option("--max-passes", o.max_passes, "Cap on the restructuring passes")->type_name("N");
  sub->add_flag("--features", o.features,
                "Keep the nodes the surface fits do not resolve (sharp edges, corners, cone points "
                "of CAD or scanned input) in place instead of refining or refusing them");
  sub->add_option("--valence-band", o.valence_band,
                  "Offset of reconnection criterion (A.1) in favour of flips towards Nc 6; 0 = "
                  "the paper's criterion alone")
      ->type_name("B");
  sub->add_flag("--json", o.json, "Print one JSON object instead (keys: docs/cli.md)");
  sub->callback([opts] { run(*opts); });
}

}  // namespace asmcli
