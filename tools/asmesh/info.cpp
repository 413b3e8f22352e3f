// `asmesh info FILE [--alpha A] [--json]`: counts, measures and mesh quality
// of a file; with --alpha also the quality against the optimal edge lengths
// of that resolution (asm_mesh_quality).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "common.hpp"

namespace asmcli {
namespace {

using Json = nlohmann::ordered_json;

/// Quality measures computed from the vertex and triangle arrays.
struct Stats {
  size_t edges = 0;
  double min_angle_deg = std::numeric_limits<double>::infinity();
  double max_angle_deg = 0.0;
  double edge_min = std::numeric_limits<double>::infinity();
  double edge_max = 0.0;
  double edge_mean = 0.0;
  std::map<int, size_t> valence;  // coordination number -> vertex count
  std::array<double, 3> box_min{}, box_max{};
};

double distance(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/// Angle at corner a of triangle (a, b, c), in degrees.
double corner_angle_deg(const double* a, const double* b, const double* c) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double cross[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                           u[0] * v[1] - u[1] * v[0]};
  const double sine = std::sqrt(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]);
  const double cosine = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  return std::atan2(sine, cosine) * (180.0 / 3.14159265358979323846);
}

Stats compute_stats(const std::vector<double>& xyz, const std::vector<int32_t>& tri) {
  Stats s;
  const size_t nv = xyz.size() / 3;
  std::vector<int> incident(nv, 0);
  double edge_sum = 0.0;
  for (size_t t = 0; t < tri.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      const int32_t a = tri[t + static_cast<size_t>(k)];
      const int32_t b = tri[t + static_cast<size_t>((k + 1) % 3)];
      const int32_t c = tri[t + static_cast<size_t>((k + 2) % 3)];
      const double* pa = &xyz[3 * static_cast<size_t>(a)];
      const double* pb = &xyz[3 * static_cast<size_t>(b)];
      const double* pc = &xyz[3 * static_cast<size_t>(c)];
      const double angle = corner_angle_deg(pa, pb, pc);
      s.min_angle_deg = std::min(s.min_angle_deg, angle);
      s.max_angle_deg = std::max(s.max_angle_deg, angle);
      ++incident[static_cast<size_t>(a)];
      // In a closed oriented manifold each edge appears as the half-edges
      // a->b and b->a exactly once each: count it from the one with a < b.
      if (a < b) {
        const double l = distance(pa, pb);
        s.edge_min = std::min(s.edge_min, l);
        s.edge_max = std::max(s.edge_max, l);
        edge_sum += l;
        ++s.edges;
      }
    }
  }
  s.edge_mean = s.edges ? edge_sum / static_cast<double>(s.edges) : 0.0;
  // Closed manifold with single-fan stars: neighbours = incident triangles.
  for (int v : incident) ++s.valence[v];
  for (int k = 0; k < 3; ++k) {
    s.box_min[static_cast<size_t>(k)] = std::numeric_limits<double>::infinity();
    s.box_max[static_cast<size_t>(k)] = -std::numeric_limits<double>::infinity();
  }
  for (size_t i = 0; i < xyz.size(); ++i) {
    s.box_min[i % 3] = std::min(s.box_min[i % 3], xyz[i]);
    s.box_max[i % 3] = std::max(s.box_max[i % 3], xyz[i]);
  }
  return s;
}

Json describe(const std::string& path, const Mesh& mesh) {
  const std::vector<double> xyz = mesh.vertices();
  const std::vector<int32_t> tri = mesh.triangles();
  const std::vector<int32_t> sid = mesh.surface_ids();
  const Stats s = compute_stats(xyz, tri);
  const size_t nv = xyz.size() / 3, nt = tri.size() / 3, ns = mesh.surface_count();

  Json j;
  j["file"] = path;
  j["file_bytes"] = file_size(path);
  j["vertices"] = nv;
  j["triangles"] = nt;
  j["edges"] = s.edges;
  j["surfaces"] = ns;
  // asm_mesh_read accepts only closed, manifold, oriented meshes.
  j["closed"] = true;
  j["manifold"] = true;
  const long long euler = static_cast<long long>(nv) - static_cast<long long>(s.edges) +
                          static_cast<long long>(nt);
  j["euler_characteristic"] = euler;
  j["genus"] = (2 * static_cast<long long>(ns) - euler) / 2;  // summed over surfaces
  j["area"] = mesh.area();
  j["volume"] = mesh.volume();
  const std::array<double, 3> c = mesh.centroid();
  j["centroid"] = {c[0], c[1], c[2]};
  j["bounding_box"] = {{"min", {s.box_min[0], s.box_min[1], s.box_min[2]}},
                       {"max", {s.box_max[0], s.box_max[1], s.box_max[2]}}};
  j["min_angle_deg"] = s.min_angle_deg;
  j["max_angle_deg"] = s.max_angle_deg;
  j["edge_length_min"] = s.edge_min;
  j["edge_length_max"] = s.edge_max;
  j["edge_length_mean"] = s.edge_mean;
  Json valence = Json::object();
  for (const auto& [k, count] : s.valence) valence[std::to_string(k)] = count;
  j["valence"] = valence;

  std::vector<size_t> sv(ns, 0), st(ns, 0);
  for (int32_t id : sid) ++sv[static_cast<size_t>(id)];
  for (size_t t = 0; t < nt; ++t) ++st[static_cast<size_t>(sid[static_cast<size_t>(tri[3 * t])])];
  Json per = Json::array();
  for (size_t i = 0; i < ns; ++i) {
    const int32_t si = static_cast<int32_t>(i);
    const std::array<double, 3> ci = mesh.centroid(si);
    per.push_back({{"vertices", sv[i]},
                   {"triangles", st[i]},
                   {"area", mesh.area(si)},
                   {"volume", mesh.volume(si)},
                   {"centroid", {ci[0], ci[1], ci[2]}}});
  }
  j["per_surface"] = per;

  Json fields = Json::object();
  size_t nf = 0;
  check(asm_mesh_field_count(&nf, mesh.get()));
  for (size_t i = 0; i < nf; ++i) {
    const char* name = nullptr;
    int32_t comps = 0;
    check(asm_mesh_field_name(&name, mesh.get(), i));
    check(asm_mesh_field_components(&comps, mesh.get(), name));
    fields[name] = comps;
  }
  j["fields"] = fields;

  Json meta = Json::object();
  size_t nm = 0;
  check(asm_mesh_metadata_count(&nm, mesh.get()));
  for (size_t i = 0; i < nm; ++i) {
    const char* key = nullptr;
    const char* value = nullptr;
    check(asm_mesh_metadata_key(&key, mesh.get(), i));
    check(asm_mesh_get_metadata(&value, mesh.get(), key));
    meta[key] = value;
  }
  j["metadata"] = meta;
  return j;
}

std::string triple_text(const Json& a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", a[0].get<double>(), a[1].get<double>(),
                a[2].get<double>());
  return buf;
}

void print_text(const Json& j) {
  std::printf("file        %s (%lld bytes)\n", j["file"].get<std::string>().c_str(),
              j["file_bytes"].get<long long>());
  std::printf("vertices    %zu\n", j["vertices"].get<size_t>());
  std::printf("triangles   %zu\n", j["triangles"].get<size_t>());
  std::printf("edges       %zu\n", j["edges"].get<size_t>());
  std::printf("surfaces    %zu, closed and manifold; Euler characteristic %lld, genus %lld\n",
              j["surfaces"].get<size_t>(), j["euler_characteristic"].get<long long>(),
              j["genus"].get<long long>());
  std::printf("area        %.10g\n", j["area"].get<double>());
  std::printf("volume      %.10g\n", j["volume"].get<double>());
  std::printf("centroid    %s\n", triple_text(j["centroid"]).c_str());
  std::printf("bounds      %s .. %s\n", triple_text(j["bounding_box"]["min"]).c_str(),
              triple_text(j["bounding_box"]["max"]).c_str());
  std::printf("angles      min %.4g deg, max %.4g deg\n", j["min_angle_deg"].get<double>(),
              j["max_angle_deg"].get<double>());
  std::printf("edge length min %.6g, mean %.6g, max %.6g\n", j["edge_length_min"].get<double>(),
              j["edge_length_mean"].get<double>(), j["edge_length_max"].get<double>());
  std::printf("valence    ");
  for (const auto& [k, count] : j["valence"].items())
    std::printf(" %s: %zu", k.c_str(), count.get<size_t>());
  std::printf("\n");
  if (j.contains("alpha")) {
    std::printf("alpha       %g: l/l0 mean %.4f, std %.4f, min %.4f, max %.4f\n",
                j["alpha"].get<double>(), j["edge_ratio_mean"].get<double>(),
                j["edge_ratio_std"].get<double>(), j["edge_ratio_min"].get<double>(),
                j["edge_ratio_max"].get<double>());
    std::printf("            energy %.6g; integral of rho0 %.1f nodes\n", j["energy"].get<double>(),
                j["target_nodes"].get<double>());
  }
  if (j["surfaces"].get<size_t>() > 1) {
    size_t i = 0;
    for (const Json& s : j["per_surface"])
      std::printf("surface %-3zu %zu vertices, area %.6g, volume %.6g, centroid %s\n", i++,
                  s["vertices"].get<size_t>(), s["area"].get<double>(),
                  s["volume"].get<double>(), triple_text(s["centroid"]).c_str());
  }
  std::printf("fields     ");
  if (j["fields"].empty()) std::printf(" none");
  for (const auto& [name, comps] : j["fields"].items())
    std::printf(" %s (%d)", name.c_str(), comps.get<int>());
  std::printf("\n");
  std::printf("metadata   ");
  if (j["metadata"].empty()) std::printf(" none");
  std::printf("\n");
  for (const auto& [key, value] : j["metadata"].items())
    std::printf("  %s = %s\n", key.c_str(), value.get<std::string>().c_str());
}

struct InfoOptions {
  std::string path;
  double alpha = 0.2;
  CLI::Option* alpha_option = nullptr;  // given: quality against optimal edge lengths
  bool json = false;
};

}  // namespace

void register_info(CLI::App& app) {
  auto opts = std::make_shared<InfoOptions>();
  InfoOptions& o = *opts;
  CLI::App* sub = app.add_subcommand(
      "info", "Counts, area, volume and mesh quality (angles, edge lengths, valence) of a file");
  sub->footer(
      "Reads .ply, .off, .obj and .drc. The library accepts only closed, oriented, manifold\n"
      "meshes (each edge shared by two triangles, each vertex star one fan, positive volume)\n"
      "and refuses anything else with a message naming the element (exit status 1); so\n"
      "'closed' and 'manifold' are true for every file that loads. JSON keys: docs/cli.md.\n");
  sub->add_option("FILE", o.path, "Mesh file")->required();
  o.alpha_option =
      sub->add_option("--alpha", o.alpha,
                      "Also measure edges against the optimal lengths of resolution alpha "
                      "(l/l0, energy, integral of rho0)")
          ->type_name("A");
  sub->add_flag("--json", o.json, "Print one JSON object instead (keys: docs/cli.md)");
  sub->callback([opts] {
    Params params;
    const bool quality = opts->alpha_option->count() > 0;
    if (quality) params.set_double(ASM_PARAM_ALPHA, opts->alpha);
    const Mesh mesh = Mesh::read(opts->path);
    Json j = describe(opts->path, mesh);
    if (quality) add_quality_keys(j, mesh_quality(mesh, params), opts->alpha);
    if (opts->json)
      std::cout << j.dump(2, ' ', false, Json::error_handler_t::replace) << std::endl;
    else
      print_text(j);
  });
}

}  // namespace asmcli
