// `asmesh sphere` and `asmesh shape`: initial meshes from the library's
// generators (icosahedral sphere, scaled ellipsoid, star-shaped surfaces).
#include <memory>

#include "../../examples/shapes.h"
#include "common.hpp"

namespace asmcli {
namespace {

struct SphereOptions {
  OutputOptions out;
  int subdivisions = 0;
  double radius = 1.0;
  std::string center = "0,0,0";
};

void run_sphere(const SphereOptions& o) {
  const std::array<double, 3> c = parse_triple(o.center);
  Mesh mesh;
  check_argument(asm_mesh_create_sphere(mesh.out(), o.subdivisions, o.radius, c.data()));
  write_output(mesh, o.out);
  report_written(mesh, o.out.path);
}

struct ShapeOptions {
  OutputOptions out;
  std::string kind;
  int subdivisions = 5;
  double radius = 1.0;
  std::string center = "0,0,0";
  double amplitude = 0.3;
  int m = 5;
  int n = 4;
  std::string axes = "2,1,1";
};

void run_shape(const ShapeOptions& o, const CLI::App& sub) {
  const auto given = [&](const char* name) { return sub.count(name) > 0; };
  const auto only_for = [&](const char* name, const char* kind) {
    if (given(name) && o.kind != kind)
      throw CommandError(std::string(name) + " applies to --kind " + kind + " only", kExitUsage);
  };
  only_for("--amplitude", "bumpy");
  only_for("--m", "bumpy");
  only_for("--n", "bumpy");
  only_for("--axes", "ellipsoid");
  if (given("--radius") && o.kind == "ellipsoid")
    throw CommandError("--radius does not apply to --kind ellipsoid (use --axes A,B,C)",
                       kExitUsage);

  const std::array<double, 3> c = parse_triple(o.center);
  Mesh mesh;
  if (o.kind == "particle") {
    double scale = o.radius;
    check_argument(asm_mesh_create_star(mesh.out(), o.subdivisions, shape_particle_radius,
                                        c.data(), &scale));
  } else if (o.kind == "bumpy") {
    shape_bumpy_params p{o.radius, o.amplitude, o.m, o.n};
    check_argument(
        asm_mesh_create_star(mesh.out(), o.subdivisions, shape_bumpy_radius, c.data(), &p));
  } else {  // ellipsoid; CLI11's IsMember admits nothing else
    const std::array<double, 3> a = parse_triple(o.axes);
    check_argument(
        asm_mesh_create_ellipsoid(mesh.out(), o.subdivisions, a[0], a[1], a[2], c.data()));
  }
  write_output(mesh, o.out);
  report_written(mesh, o.out.path);
}

}  // namespace

void register_generate(CLI::App& app) {
  // Each subcommand's options live in a shared object that its callback owns.
  auto sphere_opts = std::make_shared<SphereOptions>();
  SphereOptions& sphere = *sphere_opts;
  CLI::App* s = app.add_subcommand("sphere", "Write an icosahedral sphere");
  s->footer(
      "The icosahedron subdivided K times (each triangle into four) and projected onto the\n"
      "sphere: 10*4^K+2 vertices (12, 42, 162, 642, 2562, 10242, ...).\n");
  s->add_option("-k,--subdivisions", sphere.subdivisions, "Subdivision level K")
      ->required()
      ->type_name("K");
  s->add_option("-r,--radius", sphere.radius, "Radius")->type_name("R");
  s->add_option("-c,--center", sphere.center, "Centre")->check(triple_validator(false));
  add_output_options(s, sphere.out);
  s->callback([sphere_opts] { run_sphere(*sphere_opts); });

  auto shape_opts = std::make_shared<ShapeOptions>();
  ShapeOptions& shape = *shape_opts;
  CLI::App* t = app.add_subcommand("shape", "Write a particle, bumpy sphere or ellipsoid");
  t->footer(
      "particle and bumpy are star-shaped, x = c + r(d) d, on the icosahedral sphere of\n"
      "level K (asm_mesh_create_star; the paper's construction of initial meshes):\n"
      "  particle   irregular particle with six high-curvature asperities, our stand-in for\n"
      "             the paper's Fig. 1 (formula in examples/shapes.h), scaled by R\n"
      "  bumpy      r = R (1 + A sin(m theta) cos(n phi)), the remeshing benchmark shape\n"
      "  ellipsoid  the icosahedral sphere scaled to semi-axes A,B,C along x, y, z\n");
  t->add_option("--kind", shape.kind, "Shape")
      ->required()
      ->check(CLI::IsMember({"particle", "bumpy", "ellipsoid"}));
  t->add_option("-k,--subdivisions", shape.subdivisions, "Subdivision level K")
      ->type_name("K");
  t->add_option("-r,--radius", shape.radius, "Scale R of particle and bumpy")
      ->type_name("R");
  t->add_option("-c,--center", shape.center, "Centre")->check(triple_validator(false));
  t->add_option("--amplitude", shape.amplitude, "bumpy: amplitude A");
  t->add_option("--m", shape.m, "bumpy: polar wave number m");
  t->add_option("--n", shape.n, "bumpy: azimuthal wave number n");
  t->add_option("--axes", shape.axes, "ellipsoid: semi-axes")->check(triple_validator(true));
  add_output_options(t, shape.out);
  t->callback([shape_opts, t] { run_shape(*shape_opts, *t); });
}

}  // namespace asmcli
