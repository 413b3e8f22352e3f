# A red-blood-cell-like membrane: a biconcave star-shaped surface built by
# asm_mesh_create_star with the radius computed in Julia, a strain field kept
# in a Julia array (and stored on the mesh), the mesh restructured with a
# length scale computed from that array -- finer where the membrane is more
# strained -- and a .vtp file for ParaView.
#
#     ASMESH_LIBRARY=build/libasmesh.so \
#       julia --project=bindings/julia/Asmesh bindings/julia/Asmesh/examples/membrane.jl [OUTDIR]
#
# Lengths are in units of the cell radius R (the library's length unit).

using Asmesh

# A biconcave disc in the form of Evans & Fung (1972): the half-thickness at
# distance rho from the axis, z(rho) = R/2 sqrt(1 - (rho/R)^2) (c0 + c1
# (rho/R)^2 + c2 (rho/R)^4). Their mean red cell has (c0, c1, c2) = (0.207,
# 2.003, -1.123), a centre 0.21 R thin; this cell is a little swollen (centre
# 0.3 R, rim 0.67 R), on which the remesher equilibrates in a dozen passes.
const R = 1.0
const C0, C1, C2 = 0.3, 1.8, -1.0

half_thickness(rho) = (u = min(rho / R, 1.0)^2; 0.5 * R * sqrt(1 - u) * (C0 + C1 * u + C2 * u^2))

# Distance from the center to the surface along the unit direction (x, y, z):
# the root t of t|z| = half_thickness(t sqrt(x^2 + y^2)), found by bisection
# (the shape is star-shaped about its center: one root per direction).
function cell_radius(x, y, z)
    s = sqrt(x^2 + y^2)
    c = abs(z)
    s < 1e-14 && return half_thickness(0.0) / c
    lo, hi = 0.0, R / s
    for _ in 1:60
        t = 0.5 * (lo + hi)
        t * c < half_thickness(t * s) ? (lo = t) : (hi = t)
    end
    return 0.5 * (lo + hi)
end

# The library calls the radius function once with all directions (3×n).
cell_radii(dirs) = [cell_radius(dirs[1, i], dirs[2, i], dirs[3, i]) for i in 1:size(dirs, 2)]

# Area of the triangles around each vertex (a third of each).
function vertex_areas(xyz, tri)
    a = zeros(size(xyz, 2))
    for k in 1:size(tri, 2)
        i, j, l = tri[1, k], tri[2, k], tri[3, k]
        e1 = xyz[:, j] .- xyz[:, i]
        e2 = xyz[:, l] .- xyz[:, i]
        n = (e1[2] * e2[3] - e1[3] * e2[2], e1[3] * e2[1] - e1[1] * e2[3], e1[1] * e2[2] - e1[2] * e2[1])
        ak = 0.5 * sqrt(n[1]^2 + n[2]^2 + n[3]^2)
        a[i] += ak / 3; a[j] += ak / 3; a[l] += ak / 3
    end
    return a
end

# Mean length of the edges at each vertex.
function mean_edge_lengths(xyz, tri)
    total = zeros(size(xyz, 2))
    count = zeros(Int, size(xyz, 2))
    for k in 1:size(tri, 2), (i, j) in ((1, 2), (2, 3), (3, 1))
        a, b = tri[i, k], tri[j, k]            # each edge twice, once per side
        l = sqrt(sum(abs2, xyz[:, a] .- xyz[:, b]))
        total[a] += l; total[b] += l
        count[a] += 1; count[b] += 1
    end
    return total ./ count
end

# The length scale L (eq. 5 of the paper; edges come out about alpha * L
# long) from the strain: shorter where the membrane is more strained, in
# tension or compression. (L0 and beta are this example's choices.)
strain_length_scale(strain; L0 = 1.0, beta = 2.0) = L0 ./ (1 .+ beta .* abs.(strain))

# The adaptive step: the strain array, one value per current node, becomes a
# user length scale of the mesh (a Julia function called by the library
# through a @cfunction trampoline), and the mesh is restructured. Afterwards
# the array belongs to nodes that no longer exist, so the length scale is
# removed again; the "strain" field followed the nodes through the remesher.
function adapt!(mesh, strain; alpha = 0.3)
    add_length_scale!(mesh) do xyz, normals, curvatures
        size(xyz, 2) == length(strain) ||
            error("the strain array has $(length(strain)) values for $(size(xyz, 2)) nodes")
        strain_length_scale(strain)
    end
    report = try
        restructure!(mesh; params = Params(alpha = alpha))
    finally
        clear_length_scales!(mesh)
    end
    return report
end

function main(outdir)
    subdivisions = 3
    mesh = create_star(cell_radii, subdivisions)
    sphere = create_sphere(subdivisions)   # same nodes and triangles, radius 1

    # Areal strain of the membrane relative to a sphere of the same area: the
    # local area stretch of the map sphere -> cell, normalised to mean 1.
    tri = triangles(mesh)
    a_cell = vertex_areas(vertices(mesh), tri)
    a_sphere = vertex_areas(vertices(sphere), tri)
    strain = (a_cell ./ a_sphere) .* (sum(a_sphere) / sum(a_cell)) .- 1
    close(sphere)

    field_add!(mesh, "strain")
    field_set!(mesh, "strain", strain)
    metadata_set!(mesh, "shape", "biconcave red cell (Evans-Fung form), R = $R")

    before = vertex_count(mesh)
    report = adapt!(mesh, strain)
    after = vertex_count(mesh)
    report.nodes_in == before && report.nodes_out == after && report.converged == 1 ||
        error("unexpected restructuring report $report")
    println("membrane: restructured ", before, " -> ", after, " vertices in ", report.passes,
            " passes (", report.nodes_added, " added, ", report.nodes_removed, " removed, ",
            report.flips, " flips)")
    # Where the strain is high the new mesh is finer: the mean length of the
    # edges at each node, against the strain the remesher carried over.
    s = field_get(mesh, "strain")
    field_add!(mesh, "length_scale")
    field_set!(mesh, "length_scale", strain_length_scale(s))
    h = mean_edge_lengths(vertices(mesh), triangles(mesh))
    hi = abs.(s) .> 0.5
    fine, coarse = sum(h[hi]) / count(hi), sum(h[.!hi]) / count(.!hi)
    println("membrane: mean edge ", round(fine, digits = 3), " at nodes with |strain| > 0.5, ",
            round(coarse, digits = 3), " elsewhere")
    fine < coarse || error("the strained nodes are not the finer ones")

    mkpath(outdir)
    path = write_mesh(mesh, joinpath(outdir, "membrane.vtp"))
    xyz = vertices(mesh)
    rho = sqrt.(xyz[1, :] .^ 2 .+ xyz[2, :] .^ 2)
    center = 2 * minimum(abs.(xyz[3, rho .< 0.2]))     # biconcave: thin center,
    rim = 2 * maximum(xyz[3, :])                        # thick rim
    println("membrane: ", vertex_count(mesh), " vertices, area ", round(area(mesh), digits = 4),
            ", volume ", round(volume(mesh), digits = 4),
            ", thickness ", round(center, digits = 3), " (center) / ", round(rim, digits = 3), " (rim)",
            ", strain ", round(minimum(strain), digits = 3), " .. ", round(maximum(strain), digits = 3))
    println("membrane: wrote ", path)
    return mesh
end

main(isempty(ARGS) ? mktempdir() : ARGS[1])
