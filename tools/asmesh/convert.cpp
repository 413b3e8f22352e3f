// `asmesh convert IN OUT`: between the formats, by file extension. Fields and
// metadata go as far as the output format holds them (asmesh.h, Mesh I/O).
#include <memory>

#include "common.hpp"

namespace asmcli {
namespace {

struct ConvertOptions {
  std::string in;
  OutputOptions out;
};

}  // namespace

void register_convert(CLI::App& app) {
  auto opts = std::make_shared<ConvertOptions>();
  ConvertOptions& o = *opts;
  CLI::App* sub = app.add_subcommand("convert", "Convert a mesh file to another format");
  sub->footer(
      "Formats follow the extensions: reads .ply .off .obj .drc; writes .ply .off .obj .vtp\n"
      ".drc. OBJ and OFF hold geometry only; PLY and VTP also hold the vertex fields; Draco\n"
      "holds fields and metadata. Exact Draco (--quantization 0) and the text formats keep\n"
      "every coordinate bit for bit.\n");
  sub->add_option("IN", o.in, "Input file")->required();
  add_output_options(sub, o.out);
  sub->callback([opts] {
    const Mesh mesh = Mesh::read(opts->in);
    write_output(mesh, opts->out);
    report_written(mesh, opts->out.path);
  });
}

}  // namespace asmcli
