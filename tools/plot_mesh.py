#!/usr/bin/python3
"""Render a triangle mesh file to a shaded 3D picture (PNG).

    /usr/bin/python3 tools/plot_mesh.py MESH [-o OUT.png] [--color-by WHAT]
                                        [--closeup] [--elev E --azim A] ...

Reads .off, .obj and .ply (ASCII or binary; the asmesh CLI converts anything
else: `asmesh convert in.drc in.ply`). Draws the surfaces facing the viewer as
flat-shaded polygons lit from a fixed direction, with the mesh edges drawn
thinly on top, in an orthographic view with equal aspect. --color-by colours
the surface by vertex coordination number ("valence"), by surface (drop)
index, by height, or by a PLY vertex field (e.g. a surfactant
concentration); --closeup adds a second panel around the point farthest from
the centroid (a high-curvature tip) or around --closeup-at.

Needs Python 3 with numpy and matplotlib (Debian: python3-matplotlib); runs
with the Agg backend, so no display is needed.
"""

import argparse
import os
import re
import struct
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402


class MeshError(Exception):
    """A mesh file that cannot be read; the message names file and place."""


# --------------------------------------------------------------- readers ---

def _triangulate(polygons, path):
    """Fan-triangulates a list of index lists into an (n, 3) int array."""
    tris = []
    for k, poly in enumerate(polygons):
        if len(poly) < 3:
            raise MeshError("%s: face %d has %d vertices" % (path, k, len(poly)))
        for i in range(1, len(poly) - 1):
            tris.append((poly[0], poly[i], poly[i + 1]))
    return np.asarray(tris, dtype=np.int64).reshape(-1, 3)


def read_off(path):
    with open(path, "r", encoding="utf-8", errors="replace") as f:
        lines = [(n + 1, line.split("#", 1)[0].split()) for n, line in enumerate(f)]
    lines = [(n, t) for n, t in lines if t]
    if not lines or not lines[0][1][0].endswith("OFF"):
        raise MeshError("%s: no OFF header" % path)
    head = lines[0][1][1:]
    rest = lines[1:]
    if not head:
        if not rest:
            raise MeshError("%s: no counts after the OFF header" % path)
        head = rest[0][1]
        rest = rest[1:]
    try:
        nv, nf = int(head[0]), int(head[1])
    except (ValueError, IndexError):
        raise MeshError("%s: bad counts line" % path)
    if len(rest) < nv + nf:
        raise MeshError("%s: expected %d vertex and %d face lines, found %d lines"
                        % (path, nv, nf, len(rest)))
    try:
        verts = np.array([[float(x) for x in t[:3]] for _, t in rest[:nv]])
        polys = [[int(x) for x in t[1:1 + int(t[0])]] for _, t in rest[nv:nv + nf]]
    except ValueError as e:
        raise MeshError("%s: %s" % (path, e))
    return verts.reshape(-1, 3), _triangulate(polys, path), {}


def read_obj(path):
    verts, polys = [], []
    with open(path, "r", encoding="utf-8", errors="replace") as f:
        for n, line in enumerate(f, 1):
            t = line.split()
            if not t:
                continue
            try:
                if t[0] == "v":
                    verts.append([float(x) for x in t[1:4]])
                elif t[0] == "f":
                    poly = []
                    for item in t[1:]:
                        i = int(item.split("/")[0])
                        poly.append(i - 1 if i > 0 else len(verts) + i)
                    polys.append(poly)
            except ValueError as e:
                raise MeshError("%s:%d: %s" % (path, n, e))
    return np.array(verts).reshape(-1, 3), _triangulate(polys, path), {}


_PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}


def _ply_header(f, path):
    if f.readline().strip() != b"ply":
        raise MeshError("%s: not a PLY file" % path)
    fmt, elements = None, []
    while True:
        line = f.readline()
        if not line:
            raise MeshError("%s: the header has no end_header" % path)
        t = line.decode("ascii", "replace").split()
        if not t or t[0] in ("comment", "obj_info"):
            continue
        if t[0] == "format":
            fmt = t[1]
        elif t[0] == "element":
            elements.append((t[1], int(t[2]), []))
        elif t[0] == "property":
            if t[1] == "list":
                elements[-1][2].append((t[4], _PLY_TYPES[t[2]], _PLY_TYPES[t[3]]))
            else:
                elements[-1][2].append((t[2], _PLY_TYPES[t[1]], None))
        elif t[0] == "end_header":
            return fmt, elements


def read_ply(path):
    with open(path, "rb") as f:
        try:
            fmt, elements = _ply_header(f, path)
        except (KeyError, IndexError, ValueError) as e:
            raise MeshError("%s: bad PLY header (%s)" % (path, e))
        body = f.read()
    data = {}
    if fmt == "ascii":
        tokens = body.split()
        pos = 0
        for name, count, props in elements:
            if all(p[2] is None for p in props):
                n = count * len(props)
                block = np.array(tokens[pos:pos + n], dtype=float).reshape(count, len(props))
                pos += n
                data[name] = {p[0]: block[:, i] for i, p in enumerate(props)}
                continue
            rows = {p[0]: [] for p in props}
            for _ in range(count):
                for pname, _, ltype in props:
                    if ltype is None:
                        rows[pname].append(float(tokens[pos]))
                        pos += 1
                    else:
                        k = int(tokens[pos])
                        rows[pname].append([int(x) for x in tokens[pos + 1:pos + 1 + k]])
                        pos += 1 + k
            data[name] = rows
    elif fmt in ("binary_little_endian", "binary_big_endian"):
        end = "<" if fmt == "binary_little_endian" else ">"
        pos = 0
        for name, count, props in elements:
            if all(p[2] is None for p in props):
                dt = np.dtype([(p[0], end + p[1]) for p in props])
                arr = np.frombuffer(body, dtype=dt, count=count, offset=pos)
                pos += dt.itemsize * count
                data[name] = {p[0]: arr[p[0]] for p in props}
                continue
            # Fast path: one list property whose rows all have the same length.
            if len(props) == 1 and count > 0:
                pname, ctype, ltype = props[0]
                k = int(np.frombuffer(body, dtype=end + ctype, count=1, offset=pos)[0])
                dt = np.dtype([("n", end + ctype), ("i", end + ltype, (k,))])
                if pos + dt.itemsize * count <= len(body):
                    arr = np.frombuffer(body, dtype=dt, count=count, offset=pos)
                    if np.all(arr["n"] == k):
                        pos += dt.itemsize * count
                        data[name] = {pname: arr["i"]}
                        continue
            rows = {p[0]: [] for p in props}
            for _ in range(count):
                for pname, ptype, ltype in props:
                    if ltype is None:
                        s = np.dtype(ptype).itemsize
                        rows[pname].append(struct.unpack_from(end + ptype_char(ptype), body, pos)[0])
                        pos += s
                    else:
                        k = struct.unpack_from(end + ptype_char(ptype), body, pos)[0]
                        pos += np.dtype(ptype).itemsize
                        s = np.dtype(ltype).itemsize
                        rows[pname].append(list(struct.unpack_from(
                            end + ptype_char(ltype) * k, body, pos)))
                        pos += s * k
            data[name] = rows
    else:
        raise MeshError("%s: unknown PLY format '%s'" % (path, fmt))
    if "vertex" not in data or "face" not in data:
        raise MeshError("%s: no vertex or face element" % path)
    v = data["vertex"]
    verts = np.column_stack([np.asarray(v[c], dtype=float) for c in "xyz"])
    f = data["face"]
    key = "vertex_indices" if "vertex_indices" in f else "vertex_index"
    faces = f[key]
    if isinstance(faces, np.ndarray) and faces.ndim == 2 and faces.shape[1] == 3:
        tris = faces.astype(np.int64)
    else:
        tris = _triangulate([list(p) for p in faces], path)
    fields = {}
    for pname, values in v.items():
        if pname in "xyz":
            continue
        m = re.fullmatch(r"(.+)_(\d+)", pname)
        base, comp = (m.group(1), int(m.group(2))) if m else (pname, None)
        fields.setdefault(base if m else pname, []).append((comp, np.asarray(values, float)))
    out = {}
    for base, comps in fields.items():
        comps.sort(key=lambda c: -1 if c[0] is None else c[0])
        out[base] = np.column_stack([c[1] for c in comps])
    return verts, tris, out


def ptype_char(ptype):
    return {"i1": "b", "u1": "B", "i2": "h", "u2": "H", "i4": "i", "u4": "I",
            "f4": "f", "f8": "d"}[ptype]


def read_mesh(path):
    ext = os.path.splitext(path)[1].lower()
    readers = {".off": read_off, ".obj": read_obj, ".ply": read_ply}
    if ext not in readers:
        raise MeshError("%s: cannot read '%s' files (use .off, .obj or .ply; "
                        "`asmesh convert` makes them)" % (path, ext))
    try:
        verts, tris, fields = readers[ext](path)
    except OSError as e:
        raise MeshError("%s: %s" % (path, e.strerror))
    except (ValueError, IndexError, struct.error) as e:
        raise MeshError("%s: malformed file (%s)" % (path, e))
    if len(tris) == 0 or tris.min() < 0 or tris.max() >= len(verts):
        raise MeshError("%s: no triangles, or a vertex index out of range" % path)
    return verts, tris, fields


# ------------------------------------------------------------ geometry ---

def view_frame(elev, azim):
    """Unit vectors towards the eye, to the screen's right and up."""
    e, a = np.radians(elev), np.radians(azim)
    eye = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    right = np.cross([0.0, 0.0, 1.0], eye)
    if np.linalg.norm(right) < 1e-9:
        right = np.array([0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(eye, right)
    return eye, right, up


def valence(tris, n):
    # closed manifold: neighbours of a vertex = triangles around it
    return np.bincount(tris.ravel(), minlength=n)


def surface_ids(tris, n):
    parent = np.arange(n)

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i
    for a, b, c in tris:
        for u, w in ((a, b), (b, c)):
            ru, rw = find(u), find(w)
            if ru != rw:
                parent[max(ru, rw)] = min(ru, rw)
    roots = np.array([find(i) for i in range(n)])
    _, ids = np.unique(roots, return_inverse=True)  # numbered by lowest vertex
    return ids


# ------------------------------------------------------------- colours ---

VALENCE_COLOURS = {3: "#6a3d9a", 4: "#1b4f9c", 5: "#3a7cc9", 6: "#d3dae4",
                   7: "#f4a259", 8: "#d7301f", 9: "#7f0000"}
BASE_COLOUR = "#c4d3e6"


def valence_colour(k):
    k = int(min(max(k, 3), 9))
    return matplotlib.colors.to_rgb(VALENCE_COLOURS[k])


def colouring(what, verts, tris, fields):
    """Returns (per-vertex rgb or None, per-face rgb, legend handles, scalar
    mappable for a colour bar or None)."""
    n = len(verts)
    if what == "none":
        rgb = np.tile(matplotlib.colors.to_rgb(BASE_COLOUR), (len(tris), 1))
        return None, rgb, [], None
    if what == "valence":
        val = valence(tris, n)
        vrgb = np.array([valence_colour(k) for k in val])
        counts = np.bincount(val, minlength=10)
        handles = []
        for k in range(3, 10):             # 9 stands for 9 and more
            count = counts[k] if k < 9 else counts[9:].sum()
            if count:
                label = "%s%d: %d" % ("\u2265" if k == 9 and counts[10:].any() else "", k, count)
                handles.append(Patch(facecolor=valence_colour(k), edgecolor="0.3",
                                     linewidth=0.5, label=label))
        return vrgb, None, handles, None
    if what == "surface":
        ids = surface_ids(tris, n)
        cmap = plt.get_cmap("tab10")
        rgb = np.array([cmap(i % 10)[:3] for i in ids[tris[:, 0]]])
        rgb = 0.55 * rgb + 0.45  # pastel, so that shading stays readable
        return None, rgb, [], None
    if what == "z":
        values = verts[:, 2]
        label = "z"
    elif what in fields:
        values = fields[what]
        values = values[:, 0] if values.shape[1] == 1 else np.linalg.norm(values, axis=1)
        label = what if fields[what].shape[1] == 1 else "|%s|" % what
    else:
        raise MeshError("--color-by %s: no such field (this file has: %s)"
                        % (what, ", ".join(sorted(fields)) or "none"))
    norm = matplotlib.colors.Normalize(values.min(), values.max())
    cmap = plt.get_cmap("viridis")
    mappable = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    mappable.set_array(values)
    mappable.label = label
    return cmap(norm(values))[:, :3], None, [], mappable


# ------------------------------------------------------------- drawing ---

def draw(ax, verts, tris, vrgb, frgb, elev, azim, edges=True, edge_width=0.3,
         edge_alpha=0.4, centre=None, half=None, keep=None, zoom=1.45):
    """Draws the front-facing triangles (those in `keep`, default all) of a
    closed mesh on a 3D axes: flat shading, fixed light, thin edges."""
    eye, right, up = view_frame(elev, azim)
    p = verts[tris]                                   # (t, 3, 3)
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    length = np.linalg.norm(normal, axis=1)
    normal /= np.where(length > 0, length, 1)[:, None]
    front = normal @ eye > 0                          # back faces are hidden
    if keep is not None:
        front &= keep
    idx = np.nonzero(front)[0]
    p, normal = p[idx], normal[idx]

    # A key light from the upper left, a little in front of the viewer, and a
    # weak fill light from the lower right; both fixed relative to the view.
    key = 0.62 * eye + 0.62 * up - 0.48 * right
    key /= np.linalg.norm(key)
    fill = 0.5 * eye - 0.4 * up + 0.75 * right
    fill /= np.linalg.norm(fill)
    half_vec = (key + eye) / np.linalg.norm(key + eye)
    diffuse = 0.62 * np.clip(normal @ key, 0, None) + 0.2 * np.clip(normal @ fill, 0, None)
    specular = np.clip(normal @ half_vec, 0, None) ** 40
    shade = (0.32 + diffuse)[:, None]
    spec = 0.18 * specular[:, None]

    polys, colours = [], []
    if vrgb is None:                                  # one colour per face
        base = frgb[idx]
        polys.extend(p)
        colours.append(np.clip(base * shade + spec, 0, 1))
    else:                                             # one colour per vertex:
        centroid = p.mean(axis=1)                     # each triangle in three
        for c in range(3):                            # quads, one per corner
            a, b, d = p[:, c], p[:, (c + 1) % 3], p[:, (c + 2) % 3]
            quad = np.stack([a, 0.5 * (a + b), centroid, 0.5 * (a + d)], axis=1)
            polys.extend(quad)
            base = vrgb[tris[idx, c]]
            colours.append(np.clip(base * shade + spec, 0, 1))
    colours = np.concatenate(colours)
    rgba = np.column_stack([colours, np.ones(len(colours))])
    edge_rgba = rgba.copy()                           # closes hairline seams

    if edges:
        e = np.concatenate([tris[idx][:, [0, 1]], tris[idx][:, [1, 2]], tris[idx][:, [2, 0]]])
        e = np.unique(np.sort(e, axis=1), axis=0)
        seg = verts[e]
        mean_len = np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1).mean()
        # Pull the edges towards the viewer (along the line of sight, so they
        # do not move on screen): the painter's sort then draws each edge
        # after the faces it borders, but still before nearer surfaces.
        seg = seg + 0.7 * mean_len * eye
        polys.extend(seg)
        line = np.tile([0.10, 0.12, 0.16, edge_alpha], (len(seg), 1))
        rgba = np.concatenate([rgba, np.zeros((len(seg), 4))])
        edge_rgba = np.concatenate([edge_rgba, line])

    coll = Poly3DCollection(polys, facecolors=rgba, edgecolors=edge_rgba,
                            linewidths=edge_width, zsort="average")
    ax.add_collection3d(coll)

    if centre is None:
        lo, hi = verts.min(axis=0), verts.max(axis=0)
        centre = 0.5 * (lo + hi)
        # half the longest side: an elongated shape fits in any view (the
        # same as the diagonal / sqrt(3) for a cube-like bounding box)
        half = 0.5 * np.max(hi - lo) * 1.08
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        setter(c - half, c + half)
    ax.set_proj_type("ortho")
    ax.view_init(elev=elev, azim=azim)
    ax.set_box_aspect((1, 1, 1), zoom=zoom)
    ax.set_axis_off()
    return len(idx)


def closeup_view(verts, tris, at, radius, elev, azim):
    """Faces near `at` (or the vertex farthest from the centroid) and a view
    that looks at that point from the side."""
    centroid = verts.mean(axis=0)
    if at is None:
        at = verts[np.argmax(np.linalg.norm(verts - centroid, axis=1))]
    at = np.asarray(at, dtype=float)
    if radius is None:
        radius = 0.075 * np.linalg.norm(verts.max(axis=0) - verts.min(axis=0))
    # Keep the faces near the window (its frame clips them; those farther
    # away than the window's corners cannot show up in it).
    keep = np.all(np.linalg.norm(verts[tris] - at, axis=2) < 6 * radius, axis=1)
    u = at - centroid
    u /= np.linalg.norm(u) if np.linalg.norm(u) > 0 else 1
    eye, _, _ = view_frame(elev, azim)
    side = eye - (eye @ u) * u
    if np.linalg.norm(side) < 1e-6:
        side = np.cross(u, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    tilt = np.radians(45)              # from the tip's axis: see its flank
    view = np.cos(tilt) * u + np.sin(tilt) * side
    at = at - 0.9 * radius * u         # the tip and its base, not the void
    c_elev = np.degrees(np.arcsin(np.clip(view[2], -1, 1)))
    c_azim = np.degrees(np.arctan2(view[1], view[0]))
    return keep, at, radius, c_elev, c_azim


def parse_triple(text):
    try:
        v = [float(x) for x in text.split(",")]
    except ValueError:
        v = []
    if len(v) != 3:
        raise argparse.ArgumentTypeError("'%s' is not X,Y,Z" % text)
    return v


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="Render a mesh (.off, .obj, .ply) to a shaded 3D PNG picture.")
    ap.add_argument("mesh", help="mesh file (.off, .obj, .ply)")
    ap.add_argument("-o", "--output", help="PNG file (default: the mesh's name with .png)")
    ap.add_argument("--color-by", default="none",
                    help="none, valence (coordination number), surface (drop index), z, "
                         "or the name of a PLY vertex field (default: none)")
    ap.add_argument("--elev", type=float, default=22.0, help="view elevation, degrees")
    ap.add_argument("--azim", type=float, default=-58.0, help="view azimuth, degrees")
    ap.add_argument("--closeup", action="store_true",
                    help="add a panel around the point farthest from the centroid")
    ap.add_argument("--closeup-at", type=parse_triple, metavar="X,Y,Z",
                    help="centre of the close-up (implies --closeup)")
    ap.add_argument("--closeup-radius", type=float, metavar="R",
                    help="half-width of the close-up window (default: 0.075 of the "
                         "bounding box diagonal)")
    ap.add_argument("--no-edges", action="store_true", help="do not draw the mesh edges")
    ap.add_argument("--edge-width", type=float, default=0.3, help="edge width, points")
    ap.add_argument("--title", help="title (default: file name and counts)")
    ap.add_argument("--size", type=float, default=6.0, help="panel size, inches")
    ap.add_argument("--dpi", type=int, default=200)
    args = ap.parse_args(argv)

    try:
        verts, tris, fields = read_mesh(args.mesh)
        vrgb, frgb, handles, mappable = colouring(args.color_by, verts, tris, fields)
    except MeshError as e:
        print("plot_mesh: %s" % e, file=sys.stderr)
        return 1
    out = args.output or os.path.splitext(args.mesh)[0] + ".png"
    closeup = args.closeup or args.closeup_at is not None
    panels = 2 if closeup else 1

    # Square panels side by side under a title band; 3D axes keep their box
    # square, so a square rectangle is exactly what they fill (and clip to).
    band = 0.55
    width, height = args.size * panels, args.size + band
    fig = plt.figure(figsize=(width, height))
    rect_h = args.size / height

    def panel(i, label):
        ax = fig.add_axes([i / panels, 0.0, 1.0 / panels, rect_h], projection="3d")
        if panels > 1:
            fig.text((i + 0.02) / panels, rect_h + 0.01, label, fontsize=12, va="bottom")
        return ax

    ax = panel(0, "(a)")
    draw(ax, verts, tris, vrgb, frgb, args.elev, args.azim, not args.no_edges,
         args.edge_width)
    if closeup:
        keep, at, radius, c_elev, c_azim = closeup_view(
            verts, tris, args.closeup_at, args.closeup_radius, args.elev, args.azim)
        ax2 = panel(1, "(b) close-up")
        draw(ax2, verts, tris, vrgb, frgb, c_elev, c_azim, not args.no_edges,
             args.edge_width * 1.5, edge_alpha=0.55, centre=at, half=radius, keep=keep,
             zoom=1.0)
        inset = 0.0015
        fig.add_artist(matplotlib.patches.Rectangle(
            (0.5 + inset, inset * width / height), 0.5 - 2 * inset,
            rect_h - 2 * inset * width / height, transform=fig.transFigure, fill=False,
            edgecolor="0.6", linewidth=0.8))
    title = args.title
    if title is None:
        title = "%s: %d vertices, %d triangles" % (os.path.basename(args.mesh),
                                                    len(verts), len(tris))
    fig.suptitle(title, y=1 - 0.12 * band / height, fontsize=13, va="top")
    if handles:
        fig.legend(handles=handles, loc="lower left", title="coordination number",
                   fontsize=9, title_fontsize=9, frameon=False, ncol=len(handles))
    if mappable is not None:
        cax = fig.add_axes([0.3 / panels, 0.06, 0.4 / panels, 0.018])
        fig.colorbar(mappable, cax=cax, orientation="horizontal", label=mappable.label)
    fig.savefig(out, dpi=args.dpi, facecolor="white")
    print("wrote %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
