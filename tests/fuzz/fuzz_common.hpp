// Shared pieces of the libFuzzer harnesses (tests/fuzz): the input as a file
// (a memfd, so that asm_mesh_read runs its real path), and the oracles every
// harness applies to what the library returns. Only the public C API is used.
//
// An oracle that fails calls fuzz_fail(), which prints what went wrong and
// aborts: libFuzzer then saves the input as a crash.
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "asmesh/asmesh.h"

namespace fuzz {

[[noreturn]] inline void fuzz_fail(const char* what, asm_status status = ASM_OK) {
  std::fprintf(stderr, "fuzz oracle failed: %s (status %s, last error \"%s\")\n", what,
               asm_status_string(status), asm_last_error());
  std::abort();
}

/// The bytes as an anonymous in-memory file, readable through
/// /proc/self/fd/N (a regular file: asm_mesh_read takes it like any other).
class MemFile {
 public:
  MemFile(const uint8_t* data, size_t size) {
    fd_ = memfd_create("asmesh-fuzz", MFD_CLOEXEC);
    if (fd_ < 0) fuzz_fail("memfd_create failed");
    size_t done = 0;
    while (done < size) {
      const ssize_t n = write(fd_, data + done, size - done);
      if (n <= 0) fuzz_fail("writing the memfd failed");
      done += static_cast<size_t>(n);
    }
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  MemFile(const MemFile&) = delete;
  MemFile& operator=(const MemFile&) = delete;
  ~MemFile() { close(fd_); }
  const char* path() const { return path_.c_str(); }

 private:
  int fd_ = -1;
  std::string path_;
};

/// Messages are for people: not empty, no control characters (a hostile
/// file must not put terminal escapes into a host's log), bounded length.
inline void check_message(asm_status status) {
  const char* msg = asm_last_error();
  if (msg == nullptr) fuzz_fail("asm_last_error() returned NULL", status);
  const size_t n = std::strlen(msg);
  if (n == 0) fuzz_fail("a failure left an empty message", status);
  if (n > 2048) fuzz_fail("message longer than 2048 bytes", status);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(msg[i]);
    if (c < 0x20 || c == 0x7f) fuzz_fail("message holds a control character", status);
  }
}

/// Statuses that no input may produce: a bug in asmesh (INTERNAL), an
/// allocation beyond what a small input justifies (OUT_OF_MEMORY), or a
/// code that makes no sense for the call.
inline void check_status(asm_status status, std::initializer_list<asm_status> allowed) {
  for (asm_status a : allowed)
    if (status == a) return;
  fuzz_fail("unexpected status", status);
}

struct Arrays {
  std::vector<double> xyz;
  std::vector<int32_t> tri;
  std::vector<int32_t> surface;
};

inline Arrays arrays_of(const asm_mesh* m) {
  Arrays a;
  size_t nv = 0, nt = 0;
  if (asm_mesh_vertex_count(&nv, m) != ASM_OK || asm_mesh_triangle_count(&nt, m) != ASM_OK)
    fuzz_fail("counts of a valid mesh failed");
  a.xyz.resize(3 * nv);
  a.tri.resize(3 * nt);
  a.surface.resize(nv);
  if (asm_mesh_get_vertices(a.xyz.data(), nv, m) != ASM_OK ||
      asm_mesh_get_triangles(a.tri.data(), nt, m) != ASM_OK ||
      asm_mesh_get_surface_ids(a.surface.data(), nv, m) != ASM_OK)
    fuzz_fail("copying a valid mesh out failed");
  return a;
}

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// What holds for every mesh the library hands out: at least 4 vertices and
/// triangles, finite coordinates, indices in range, every surface a positive
/// volume, the arrays accepted again by asm_mesh_create, and an exact Draco
/// round trip giving back the same arrays bit for bit (fields included).
inline void check_valid_mesh(const asm_mesh* m) {
  const Arrays a = arrays_of(m);
  const size_t nv = a.xyz.size() / 3, nt = a.tri.size() / 3;
  if (nv < 4 || nt < 4) fuzz_fail("a valid mesh has fewer than 4 vertices or triangles");
  for (double x : a.xyz)
    if (!std::isfinite(x)) fuzz_fail("a valid mesh has a non-finite coordinate");
  for (int32_t i : a.tri)
    if (i < 0 || static_cast<size_t>(i) >= nv) fuzz_fail("a triangle index is out of range");
  size_t surfaces = 0;
  if (asm_mesh_surface_count(&surfaces, m) != ASM_OK || surfaces == 0)
    fuzz_fail("surface count of a valid mesh");
  for (size_t s = 0; s < surfaces; ++s) {
    double volume = 0.0, area = 0.0;
    if (asm_mesh_volume(&volume, m, static_cast<int32_t>(s)) != ASM_OK ||
        asm_mesh_area(&area, m, static_cast<int32_t>(s)) != ASM_OK)
      fuzz_fail("measures of a valid mesh failed");
    if (!(volume > 0.0) || !(area > 0.0)) fuzz_fail("a surface has no positive volume or area");
  }

  asm_mesh* again = nullptr;
  asm_status st = asm_mesh_create(&again, a.xyz.data(), nv, a.tri.data(), nt);
  if (st != ASM_OK) fuzz_fail("asm_mesh_create refuses the arrays of a valid mesh", st);
  asm_mesh_destroy(again);

  void* buf = nullptr;
  size_t size = 0;
  st = asm_mesh_encode(&buf, &size, m, nullptr);
  if (st == ASM_E_INVALID_ARGUMENT && std::strstr(asm_last_error(), "metadata key") &&
      std::strstr(asm_last_error(), "must have 1..255 bytes for Draco")) {
    // Draco's documented limit on metadata keys (a PLY file may hold longer
    // ones): a clean refusal, no round trip to check.
    check_message(st);
    return;
  }
  if (st == ASM_E_UNSUPPORTED && std::strstr(asm_last_error(), "field 'asm_vertex_index'")) {
    // A field of the name Draco files reserve for the vertex order (from a
    // PLY property): refused, documented in docs/io.md.
    check_message(st);
    return;
  }
  if (st != ASM_OK) fuzz_fail("exact Draco encoding of a valid mesh failed", st);
  asm_mesh* back = nullptr;
  st = asm_mesh_decode(&back, buf, size, nullptr);
  asm_free(buf);
  if (st != ASM_OK) fuzz_fail("decoding asmesh's own Draco buffer failed", st);
  const Arrays b = arrays_of(back);
  if (!same_bits(a.xyz, b.xyz) || a.tri != b.tri || a.surface != b.surface)
    fuzz_fail("the exact Draco round trip changed the mesh");
  size_t nf = 0, nf_back = 0;
  if (asm_mesh_field_count(&nf, m) != ASM_OK || asm_mesh_field_count(&nf_back, back) != ASM_OK ||
      nf != nf_back)
    fuzz_fail("the exact Draco round trip changed the field count");
  for (size_t f = 0; f < nf; ++f) {
    const char* name = nullptr;
    int32_t k = 0, k_back = 0;
    if (asm_mesh_field_name(&name, m, f) != ASM_OK ||
        asm_mesh_field_components(&k, m, name) != ASM_OK ||
        asm_mesh_field_components(&k_back, back, name) != ASM_OK || k != k_back)
      fuzz_fail("the exact Draco round trip lost a field");
    std::vector<double> u(nv * static_cast<size_t>(k)), w(u.size());
    if (asm_mesh_field_get(u.data(), u.size(), m, name) != ASM_OK ||
        asm_mesh_field_get(w.data(), w.size(), back, name) != ASM_OK || !same_bits(u, w))
      fuzz_fail("the exact Draco round trip changed a field's values");
  }
  asm_mesh_destroy(back);
}

/// A reader's result: on failure no handle and a proper message; on
/// success a valid mesh.
inline void check_read_result(asm_status st, asm_mesh* m, int32_t max_vertices) {
  if (st != ASM_OK) {
    if (m != nullptr) fuzz_fail("a failed read returned a handle", st);
    check_status(st, {ASM_E_FORMAT, ASM_E_LIMIT, ASM_E_INVALID_MESH});
    check_message(st);
    return;
  }
  if (m == nullptr) fuzz_fail("a successful read returned no handle");
  size_t nv = 0;
  if (asm_mesh_vertex_count(&nv, m) != ASM_OK || nv > static_cast<size_t>(max_vertices))
    fuzz_fail("a read mesh exceeds the vertex cap");
  check_valid_mesh(m);
  asm_mesh_destroy(m);
}

/// Params for the readers: a node cap small enough that no input reaches
/// the allocator's limits, large enough for every seed.
inline asm_params* reader_params(int32_t max_vertices) {
  asm_params* p = nullptr;
  if (asm_params_create(&p) != ASM_OK ||
      asm_params_set_int(p, ASM_PARAM_MAX_VERTICES, max_vertices) != ASM_OK)
    fuzz_fail("setting up the params failed");
  return p;
}

}  // namespace fuzz
