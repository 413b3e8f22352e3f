// libFuzzer harness: binary PLY bodies behind headers that are valid by
// construction. The first 8 input bytes choose the header (endianness, the
// types of x, y, z, extra vertex properties and their names, the face list's
// count and item types, other elements and properties, their order, the
// counts); the rest of the input is the binary body. So the fuzzer spends
// its time in the body reader (records, lists, truncation, indices, field
// grouping) instead of rediscovering the header grammar. The file goes
// through asm_mesh_read as in fuzz_read.
#include "fuzz_common.hpp"

namespace {

constexpr int32_t kMaxVertices = 100000;

const char* const kTypes[8] = {"char", "uchar", "short", "ushort",
                               "int",  "uint",  "float", "double"};
const char* const kIntTypes[6] = {"char", "uchar", "short", "ushort", "int", "uint"};
// Extra vertex property names: NAME_k runs that group into fields, a name
// that clashes with a run, a duplicate of a coordinate.
const char* const kNames[8] = {"u_0", "u_1", "u_2", "s", "u", "x", "w_1", "nx"};

struct Bits {
  const uint8_t* p;
  size_t n;
  size_t i = 0;
  uint8_t next() { return i < n ? p[i++] : 0; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static asm_params* params = fuzz::reader_params(kMaxVertices);
  Bits b{data, size < 8 ? size : 8};
  const uint8_t b0 = b.next(), b1 = b.next(), b2 = b.next(), b3 = b.next();
  const uint8_t b4 = b.next(), b5 = b.next(), b6 = b.next(), b7 = b.next();
  const bool big = b0 & 1;
  const int extra = (b0 >> 1) & 3;
  const bool vertex_list = (b0 >> 3) & 1;
  const bool other_element = (b0 >> 4) & 1;
  const bool faces_first = (b0 >> 5) & 1;
  const int face_extra = (b0 >> 6) & 3;

  std::string h = "ply\nformat ";
  h += big ? "binary_big_endian" : "binary_little_endian";
  h += " 1.0\n";
  if (b7 & 1) h += "comment asmesh field u 2 1\n";
  if (b7 & 2) h += "comment asmesh meta time 0.5\n";
  std::string vertex = "element vertex " + std::to_string(4 + b4 % 64) + "\n";
  const int order = b6 % 4;  // where x, y, z sit among the extra properties
  std::string xyz = std::string("property ") + kTypes[b1 & 7] + " x\nproperty " +
                    kTypes[(b1 >> 3) & 7] + " y\nproperty " + kTypes[b2 & 7] + " z\n";
  std::string extras;
  for (int k = 0; k < extra; ++k)
    extras += std::string("property ") + kTypes[(b3 >> (2 * k)) & 7] + " " +
              kNames[(b6 >> (2 + k)) & 7] + "\n";
  if (vertex_list) extras += "property list uchar float texcoord\n";
  vertex += order == 0 ? xyz + extras : extras + xyz;
  std::string face = "element face " + std::to_string(4 + b5 % 128) + "\n";
  if (face_extra == 2) face += "property list uchar uint other_list\n";
  face += std::string("property list ") + kIntTypes[(b2 >> 3) % 6] + " " +
          kIntTypes[(b7 >> 2) % 6] + ((b7 >> 5) & 1 ? " vertex_index\n" : " vertex_indices\n");
  if (face_extra == 1) face += "property uchar red\n";
  if (face_extra == 3) face += "property list int double weights\n";
  const std::string other =
      "element edge " + std::to_string(b5 >> 5) + "\nproperty int vertex1\nproperty int vertex2\n";
  if (other_element && (b7 & 0x80)) h += other;
  h += faces_first ? face + vertex : vertex + face;
  if (other_element && !(b7 & 0x80)) h += other;
  h += "end_header\n";

  std::vector<uint8_t> file(h.begin(), h.end());
  if (size > 8) file.insert(file.end(), data + 8, data + size);
  const fuzz::MemFile mem(file.data(), file.size());
  asm_mesh* mesh = reinterpret_cast<asm_mesh*>(&params);  // must be reset
  const asm_status st = asm_mesh_read(&mesh, mem.path(), ASM_FORMAT_PLY, params);
  // A declared field comment may name properties this header lacks, and
  // property names may clash: both are format errors like any other.
  fuzz::check_read_result(st, mesh, kMaxVertices);
  return 0;
}
