// Mesh file formats: readers and writers on plain arrays (MeshData).
//
// The one public internal header of src/io. Readers check syntax, counts,
// numbers, truncation and magic, refuse header counts beyond ReadLimits or
// beyond what the file's size can hold before allocating anything, and give
// the file name with the line (text) or byte offset (binary) of the first
// problem. They do not validate topology (closed, manifold, oriented): the
// core does that on the MeshData they return. Every failure throws
// asmesh::Error (ASM_E_IO, ASM_E_FORMAT, ASM_E_LIMIT, ASM_E_UNSUPPORTED,
// ASM_E_INVALID_ARGUMENT); nothing is printed. See docs/io.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh_data.hpp"

namespace asmesh::io {

/// ASM_FORMAT_* from the file name's extension (case-insensitive): .obj,
/// .off, .ply, .vtp, .drc (also .draco). Fails with ASM_E_UNSUPPORTED.
std::int32_t format_from_path(const std::string& path);

/// Wavefront OBJ: v and f records (f with v, v/vt, v//vn, v/vt/vn; negative
/// indices are relative); polygons are fan-triangulated; other records are
/// ignored.
MeshData read_obj(const std::string& path, const ReadLimits& limits);

/// OFF: "OFF" magic, counts, vertices, faces "k i j l ..." (fan-triangulated,
/// trailing colour values ignored), '#' comments.
MeshData read_off(const std::string& path, const ReadLimits& limits);

/// PLY (ascii, binary_little_endian, binary_big_endian). Vertex properties
/// other than x, y, z become fields (NAME_0..NAME_{k-1} grouped into a
/// k-component field NAME); faces from vertex_indices / vertex_index; other
/// elements are skipped. asmesh comments restore field flags and metadata.
MeshData read_ply(const std::string& path, const ReadLimits& limits);

/// Draco (.drc) file: read_file_bytes + decode_draco.
MeshData read_draco(const std::string& path, const ReadLimits& limits);

/// Decodes a Draco buffer (any Draco encoder; point clouds are refused).
MeshData decode_draco(const void* data, std::size_t size, const ReadLimits& limits);

/// Writes geometry only ("v x y z", "f a b c"; shortest exact decimals).
void write_obj(const std::string& path, const MeshData& mesh);

/// Writes geometry only.
void write_off(const std::string& path, const MeshData& mesh);

/// Writes vertices, every field (float64 properties) and triangles; asmesh
/// comments keep field flags and metadata. Binary little-endian unless ascii.
void write_ply(const std::string& path, const MeshData& mesh, bool ascii);

/// Draco options: bits 0 = exact (float64, sequential encoding, order kept,
/// bit-for-bit); 8..24 = edgebreaker with positions and fields quantized to
/// that many bits (25..30: ASM_E_UNSUPPORTED, see docs/io.md). speed 0 (best
/// compression) .. 10 (fastest).
struct DracoOptions {
  int bits = 0;
  int speed = 5;
};

void write_draco(const std::string& path, const MeshData& mesh, const DracoOptions& options);

std::vector<unsigned char> encode_draco(const MeshData& mesh, const DracoOptions& options);

/// VTK XML PolyData with raw appended binary data: points, triangles, every
/// field as Float64 point data, "surface_id" (Int32) when surface_ids is not
/// null (one per vertex), metadata as FieldData string arrays.
void write_vtp(const std::string& path, const MeshData& mesh,
               const std::vector<std::int32_t>* surface_ids);

/// ParaView collection (.pvd): one DataSet per frame, (time, file relative to
/// the .pvd's directory).
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& frames);

/// Reads by format (ASM_FORMAT_AUTO: from the extension). VTP is write-only
/// (ASM_E_UNSUPPORTED).
MeshData read_file(const std::string& path, std::int32_t format, const ReadLimits& limits);

/// Writes by format (ASM_FORMAT_AUTO: from the extension). draco is used for
/// ASM_FORMAT_DRACO, ply_ascii for PLY, surface_ids (may be null) for VTP.
void write_file(const std::string& path, const MeshData& mesh, std::int32_t format,
                const DracoOptions& draco, bool ply_ascii,
                const std::vector<std::int32_t>* surface_ids);

}  // namespace asmesh::io
