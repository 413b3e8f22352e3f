#!/usr/bin/env python3
"""Writes the generated part of the seed corpora in tests/fuzz/corpus/.

    python3 tests/fuzz/make_corpus.py build-h5/libasmesh.so

Meshes come from the library itself (through ctypes on the C API): an
octahedron, icospheres of level 0 and 1, with a field and metadata, written
as OBJ, OFF, PLY (ascii, binary little- and big-endian) and Draco (exact and
quantized). The structured inputs of fuzz_ply_binary and fuzz_restructure
are packed here too. The small hand-written seeds (CRLF, quads, relative
indices, bad indices, huge counts) sit beside them in the corpus folders.
"""
import ctypes
import os
import struct
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "corpus")

OBJ, OFF, PLY, DRACO = 1, 2, 3, 5
DRACO_BITS, PLY_ASCII = 9, 11


class Lib:
    def __init__(self, path):
        self.c = ctypes.CDLL(path)
        self.c.asm_last_error.restype = ctypes.c_char_p
        self.c.asm_mesh_create_sphere.argtypes = [
            ctypes.POINTER(ctypes.c_void_p), ctypes.c_int32, ctypes.c_double, ctypes.c_void_p]
        self.c.asm_mesh_create.argtypes = [
            ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(ctypes.c_double), ctypes.c_size_t,
            ctypes.POINTER(ctypes.c_int32), ctypes.c_size_t]
        self.c.asm_mesh_write.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int32,
                                          ctypes.c_void_p]
        self.c.asm_mesh_field_add.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int32,
                                              ctypes.c_int32]
        self.c.asm_mesh_field_set.argtypes = [ctypes.c_void_p, ctypes.c_char_p,
                                              ctypes.POINTER(ctypes.c_double), ctypes.c_size_t]
        self.c.asm_mesh_set_metadata.argtypes = [ctypes.c_void_p, ctypes.c_char_p,
                                                 ctypes.c_char_p]
        self.c.asm_mesh_vertex_count.argtypes = [ctypes.POINTER(ctypes.c_size_t), ctypes.c_void_p]
        self.c.asm_params_create.argtypes = [ctypes.POINTER(ctypes.c_void_p)]
        self.c.asm_params_set_int.argtypes = [ctypes.c_void_p, ctypes.c_int32, ctypes.c_int64]
        self.c.asm_mesh_destroy.argtypes = [ctypes.c_void_p]

    def ok(self, status):
        if status != 0:
            raise RuntimeError(self.c.asm_last_error().decode())

    def sphere(self, level):
        m = ctypes.c_void_p()
        self.ok(self.c.asm_mesh_create_sphere(ctypes.byref(m), level, 1.0, None))
        return m

    def octahedron(self):
        xyz = (ctypes.c_double * 18)(1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1)
        tri = (ctypes.c_int32 * 24)(0, 2, 4, 1, 4, 2, 0, 4, 3, 1, 3, 4,
                                    0, 5, 2, 1, 2, 5, 0, 3, 5, 1, 5, 3)
        m = ctypes.c_void_p()
        self.ok(self.c.asm_mesh_create(ctypes.byref(m), xyz, 6, tri, 8))
        return m

    def with_fields(self, m):
        n = ctypes.c_size_t()
        self.ok(self.c.asm_mesh_vertex_count(ctypes.byref(n), m))
        self.ok(self.c.asm_mesh_field_add(m, b"c", 1, 1))
        self.ok(self.c.asm_mesh_field_set(
            m, b"c", (ctypes.c_double * n.value)(*[0.5 + 0.01 * i for i in range(n.value)]),
            n.value))
        self.ok(self.c.asm_mesh_field_add(m, b"u", 3, 0))
        self.ok(self.c.asm_mesh_field_set(
            m, b"u", (ctypes.c_double * (3 * n.value))(*[-1e-3 * i for i in range(3 * n.value)]),
            3 * n.value))
        self.ok(self.c.asm_mesh_set_metadata(m, b"time", b"0.25"))
        self.ok(self.c.asm_mesh_set_metadata(m, b"note", b"seed with spaces %"))
        return m

    def write(self, m, fmt, path):
        self.ok(self.c.asm_mesh_write(m, path.encode(), fmt, None))
        with open(path, "rb") as f:
            return f.read()


def ply_to_big_endian(data):
    """Swaps the bytes of a binary little-endian PLY written by asmesh
    (double properties, uchar count + int indices)."""
    head_end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:head_end].decode()
    body = data[head_end:]
    nv = nf = 0
    nprops = 0
    element = None
    for line in header.splitlines():
        words = line.split()
        if words[:1] == ["element"]:
            element = words[1]
            if element == "vertex":
                nv = int(words[2])
            elif element == "face":
                nf = int(words[2])
        elif words[:1] == ["property"] and element == "vertex":
            nprops += 1
    out = bytearray()
    pos = 0
    for _ in range(nv * nprops):
        out += struct.pack(">d", struct.unpack_from("<d", body, pos)[0])
        pos += 8
    for _ in range(nf):
        k = body[pos]
        out.append(k)
        pos += 1
        for _ in range(k):
            out += struct.pack(">i", struct.unpack_from("<i", body, pos)[0])
            pos += 4
    header = header.replace("binary_little_endian", "binary_big_endian")
    return header.encode() + bytes(out)


def save(harness, name, data):
    folder = os.path.join(CORPUS, harness)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


OCTA_XYZ = [1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1]
OCTA_TRI = [0, 2, 4, 1, 4, 2, 0, 4, 3, 1, 3, 4, 0, 5, 2, 1, 2, 5, 0, 3, 5, 1, 5, 3]


def ply_binary_inputs():
    """Inputs of fuzz_ply_binary: 8 bytes choosing the header, then the
    body (see fuzz_ply_binary.cpp)."""
    # Little-endian, x y z double, list uchar int, 6 vertices, 8 faces.
    sel = bytes([0x00, 7 | 7 << 3, 7 | 1 << 3, 0, 2, 4, 0, 4 << 2])
    body = b"".join(struct.pack("<d", v) for v in OCTA_XYZ)
    for t in range(8):
        body += bytes([3]) + struct.pack("<3i", *OCTA_TRI[3 * t:3 * t + 3])
    save("fuzz_ply_binary", "octahedron_le_double.bin", sel + body)
    # Big-endian, float coordinates, list ushort uchar, faces first, an edge
    # element after them.
    sel = bytes([0x01 | 0x10 | 0x20, 6 | 6 << 3, 6 | 3 << 3, 0, 2, 4, 0, 1 << 2])
    body = b""
    for t in range(8):
        body += struct.pack(">H", 3) + bytes(OCTA_TRI[3 * t:3 * t + 3])
    body += b"".join(struct.pack(">f", v) for v in OCTA_XYZ)
    save("fuzz_ply_binary", "octahedron_be_float_faces_first.bin", sel + body)
    # Two extra vertex properties (u_0 u_1 as double), the asmesh field
    # comment for u, a scalar after the face list.
    sel = bytes([0x04 | 0x40, 7 | 7 << 3, 7 | 1 << 3, 7 | 7 << 2, 2, 4, 0 | 0 << 2 | 1 << 4,
                 1 | 4 << 2])
    body = b""
    for v in range(6):
        body += struct.pack("<3d", *OCTA_XYZ[3 * v:3 * v + 3]) + struct.pack("<2d", v, -v)
    for t in range(8):
        body += bytes([3]) + struct.pack("<3i", *OCTA_TRI[3 * t:3 * t + 3]) + bytes([200])
    save("fuzz_ply_binary", "octahedron_field_u.bin", sel + body)


def restructure_inputs():
    """Inputs of fuzz_restructure (see fuzz_restructure.cpp): mode, four
    parameter bytes, then the construction's bytes."""
    def i16(x):
        return struct.pack("<h", int(round(x * 32767)))
    # Raw arrays that form the tetrahedron (scale 2^0 = byte 32).
    tet = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]
    raw = bytes([0, 1, 0x40, 0, 1, 0, 0, 32]) + b"".join(i16(x * 0.5) for x in tet)
    raw += bytes([0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3])
    save("fuzz_restructure", "raw_tetrahedron.bin", raw)


def main():
    lib = Lib(sys.argv[1] if len(sys.argv) > 1 else "build-h5/libasmesh.so")
    tmp = tempfile.mkdtemp()
    meshes = {
        "octahedron": lib.octahedron(),
        "sphere1": lib.sphere(1),
        "sphere0_fields": lib.with_fields(lib.sphere(0)),
    }
    for name, m in meshes.items():
        if name != "sphere0_fields":
            save("fuzz_read_obj", name + ".obj", lib.write(m, OBJ, os.path.join(tmp, "a.obj")))
            save("fuzz_read_off", name + ".off", lib.write(m, OFF, os.path.join(tmp, "a.off")))
        le = lib.write(m, PLY, os.path.join(tmp, "a.ply"))
        save("fuzz_read_ply", name + "_le.ply", le)
        save("fuzz_read_ply", name + "_be.ply", ply_to_big_endian(le))
        save("fuzz_read_ply", name + "_ascii.ply", write_ascii_ply(lib, m, tmp))
        for bits in (0, 12):
            drc = write_draco(lib, m, tmp, bits)
            save("fuzz_read_draco", "%s_bits%d.drc" % (name, bits), drc)
            save("fuzz_decode", "%s_bits%d.drc" % (name, bits), drc)
    for m in meshes.values():
        lib.c.asm_mesh_destroy(m)
    ply_binary_inputs()
    restructure_inputs()


def write_params(lib, pairs):
    p = ctypes.c_void_p()
    lib.ok(lib.c.asm_params_create(ctypes.byref(p)))
    for key, value in pairs:
        lib.ok(lib.c.asm_params_set_int(p, key, value))
    return p


def write_ascii_ply(lib, m, tmp):
    path = os.path.join(tmp, "ascii.ply")
    lib.ok(lib.c.asm_mesh_write(m, path.encode(), PLY, write_params(lib, [(PLY_ASCII, 1)])))
    with open(path, "rb") as f:
        return f.read()


def write_draco(lib, m, tmp, bits):
    path = os.path.join(tmp, "a.drc")
    lib.ok(lib.c.asm_mesh_write(m, path.encode(), DRACO, write_params(lib, [(DRACO_BITS, bits)])))
    with open(path, "rb") as f:
        return f.read()


if __name__ == "__main__":
    main()
