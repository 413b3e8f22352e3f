# Meshes: creation, copies, counts, geometry.

"""
    Mesh(vertices::AbstractMatrix{<:Real}, triangles::AbstractMatrix{<:Integer})

A mesh (an `asm_mesh` handle) of one or more closed, oriented, manifold
triangulated surfaces. `vertices` is 3×N (one column of x, y, z per vertex),
`triangles` 3×M of **1-based** vertex indices, counter-clockwise seen from
outside. The library validates the input (`asm_mesh_create`); a bad mesh
throws an `AsmeshError` with code `:ASM_E_INVALID_MESH` and a message naming
the first offending element (numbered from 0, as in C). The arrays are
copied.

Other constructors: [`create_sphere`](@ref), [`create_ellipsoid`](@ref),
[`create_star`](@ref), [`read_mesh`](@ref), [`decode`](@ref), `copy`, `merge`.

A mesh also holds (in `length_scales`) the contexts of the Julia functions
registered with [`add_length_scale!`](@ref): the C mesh points to them, so
they live as long as the `Mesh` does. `copy` and `merge` (whose C
counterparts copy the registrations) share them with the new mesh.
"""
mutable struct Mesh <: Handle
    ptr::Ptr{Cvoid}
    length_scales::Vector{CallbackContext}
    function Mesh(ptr::Ptr{Cvoid}, ::Val{:own})
        m = new(ptr, CallbackContext[])
        finalizer(close, m)
        return m
    end
end

function _destroy(m::Mesh, ptr::Ptr{Cvoid})
    @asmcall(asm_mesh_destroy, Cvoid, (Ptr{Cvoid},), ptr)
    empty!(m.length_scales)   # nothing can call them any more
    return nothing
end

"""
    MeshView

A read-only view of the mesh that a length-scale function registered with
`add_length_scale!(f, m; with_mesh = true)` is asked about (the C
callback's `const asm_mesh *`). It answers the queries that change nothing
(`vertex_count`, `vertices`, `triangles`, `field_get`, `metadata_get`, ...)
during the call only; afterwards it is closed.
"""
mutable struct MeshView <: Handle
    ptr::Ptr{Cvoid}
end

# Functions that only read a mesh accept a MeshView as well.
const _MeshLike = Union{Mesh,MeshView}

_new_mesh(create) = _new_handle(create, Mesh)

function _xyz(vertices::AbstractMatrix{<:Real}, what = "vertices")
    size(vertices, 1) == 3 || throw(DimensionMismatch(
        "$what must be a 3×N matrix (one column per vertex), got $(join(size(vertices), '×'))"))
    return convert(Matrix{Float64}, vertices)
end

function _triangles0(triangles::AbstractMatrix{<:Integer})
    size(triangles, 1) == 3 || throw(DimensionMismatch(
        "triangles must be a 3×M matrix (one column per triangle), got $(join(size(triangles), '×'))"))
    t = Matrix{Int32}(undef, 3, size(triangles, 2))
    for (i, v) in enumerate(triangles)
        t[i] = Int32(Int64(v) - 1)   # 1-based (Julia) to 0-based (C)
    end
    return t
end

function Mesh(vertices::AbstractMatrix{<:Real}, triangles::AbstractMatrix{<:Integer})
    xyz = _xyz(vertices)
    tri = _triangles0(triangles)
    return _new_mesh() do out
        @asmcall(asm_mesh_create, Int32,
                 (Ptr{Ptr{Cvoid}}, Ptr{Float64}, Csize_t, Ptr{Int32}, Csize_t),
                 out, xyz, size(xyz, 2), tri, size(tri, 2))
    end
end

"""
    create_sphere(subdivisions = 3; radius = 1.0, center = nothing) -> Mesh

Icosahedral sphere: 10·4^subdivisions + 2 vertices (12, 42, 162, 642, ...).
`center` is a 3-vector or `nothing` (the origin).
"""
function create_sphere(subdivisions::Integer = 3; radius::Real = 1.0, center = nothing)
    c = _center(center)
    return _new_mesh() do out
        @asmcall(asm_mesh_create_sphere, Int32, (Ptr{Ptr{Cvoid}}, Int32, Float64, Ptr{Float64}),
                 out, subdivisions, radius, c)
    end
end

"""
    create_ellipsoid(subdivisions, a, b, c; center = nothing) -> Mesh

Ellipsoid with semi-axes `a`, `b`, `c` along x, y, z (the icosahedral sphere
mesh scaled).
"""
function create_ellipsoid(subdivisions::Integer, a::Real, b::Real, c::Real; center = nothing)
    ctr = _center(center)
    return _new_mesh() do out
        @asmcall(asm_mesh_create_ellipsoid, Int32,
                 (Ptr{Ptr{Cvoid}}, Int32, Float64, Float64, Float64, Ptr{Float64}),
                 out, subdivisions, a, b, c, ctr)
    end
end

"""
    create_star(radius, subdivisions; center = nothing, pointwise = false) -> Mesh

Star-shaped surface x = center + r(d) d: the icosahedral sphere of the given
subdivision level with each node moved to radius r along its unit direction
d. `radius(dirs)` receives all directions at once as a 3×n
`Matrix{Float64}` and returns n radii (finite, positive); with
`pointwise = true` it is called as `radius(x, y, z)` for each direction.
An exception thrown by `radius` aborts the call and is re-thrown as is.

    m = create_star(d -> [1 + 0.3 * d[3, i]^2 for i in 1:size(d, 2)], 3)
"""
function create_star(radius, subdivisions::Integer; center = nothing, pointwise::Bool = false)
    c = _center(center)
    fn = pointwise ? _Pointwise(radius) : radius
    return _new_mesh() do out
        _with_context(fn) do ud
            cb = @cfunction(_radius_trampoline, Cint,
                            (Ptr{Cdouble}, Ptr{Cdouble}, Csize_t, Ptr{Cvoid}))
            @asmcall(asm_mesh_create_star, Int32,
                     (Ptr{Ptr{Cvoid}}, Int32, Ptr{Cvoid}, Ptr{Float64}, Ptr{Cvoid}),
                     out, subdivisions, cb, c, ud)
        end
    end
end

"""
    copy(m::Mesh) -> Mesh

Deep copy with fields, metadata, time and length-scale functions
(`asm_mesh_clone`). `deepcopy` does the same.
"""
function Base.copy(m::Mesh)
    c = _new_mesh() do out
        @asmcall(asm_mesh_clone, Int32, (Ptr{Ptr{Cvoid}}, Ptr{Cvoid}), out, m)
    end
    append!(c.length_scales, m.length_scales)   # the C clone holds them too
    return c
end
Base.deepcopy_internal(m::Mesh, ::IdDict) = copy(m)

"""
    merge(a::Mesh, b::Mesh) -> Mesh

A new mesh with the surfaces of `a` followed by those of `b`
(`asm_mesh_merge`). Fields present in both with the same number of
components are kept, others dropped (with a warning to the log callback).
The result holds both meshes' length-scale functions.
"""
function Base.merge(a::Mesh, b::Mesh)
    m = _new_mesh() do out
        @asmcall(asm_mesh_merge, Int32, (Ptr{Ptr{Cvoid}}, Ptr{Cvoid}, Ptr{Cvoid}), out, a, b)
    end
    append!(m.length_scales, a.length_scales)   # the C merge holds both meshes' callbacks
    append!(m.length_scales, b.length_scales)
    return m
end

function _count(c_fn::Ptr{Cvoid}, m::_MeshLike)
    out = Ref{Csize_t}(0)
    _check(ccall(c_fn, Int32, (Ptr{Csize_t}, Ptr{Cvoid}), out, m))
    return Int(out[])
end

"Number of vertices."
vertex_count(m::_MeshLike) = _count(_fptr(:asm_mesh_vertex_count), m)
"Number of triangles."
triangle_count(m::_MeshLike) = _count(_fptr(:asm_mesh_triangle_count), m)
"Number of closed surfaces (connected components)."
surface_count(m::_MeshLike) = _count(_fptr(:asm_mesh_surface_count), m)

"""
    vertices(m::Mesh) -> Matrix{Float64}

The vertex coordinates, 3×N (a copy).
"""
function vertices(m::_MeshLike)
    n = vertex_count(m)
    xyz = Matrix{Float64}(undef, 3, n)
    _check(@asmcall(asm_mesh_get_vertices, Int32, (Ptr{Float64}, Csize_t, Ptr{Cvoid}), xyz, n, m))
    return xyz
end

"""
    triangles(m::Mesh) -> Matrix{Int32}

The triangles, 3×M, as **1-based** vertex indices.
"""
function triangles(m::_MeshLike)
    n = triangle_count(m)
    t = Matrix{Int32}(undef, 3, n)
    _check(@asmcall(asm_mesh_get_triangles, Int32, (Ptr{Int32}, Csize_t, Ptr{Cvoid}), t, n, m))
    t .+= Int32(1)
    return t
end

"""
    surface_ids(m::Mesh) -> Vector{Int32}

The surface of each vertex, **1-based** (surfaces are numbered by their
lowest vertex index).
"""
function surface_ids(m::_MeshLike)
    n = vertex_count(m)
    s = Vector{Int32}(undef, n)
    _check(@asmcall(asm_mesh_get_surface_ids, Int32, (Ptr{Int32}, Csize_t, Ptr{Cvoid}), s, n, m))
    s .+= Int32(1)
    return s
end

"""
    set_vertices!(m::Mesh, vertices::AbstractMatrix{<:Real}) -> m

Replaces all vertex positions (3×N, N = vertex_count(m); connectivity
unchanged). The library refuses non-finite coordinates, degenerate triangles
and non-positive volumes; the mesh is then unchanged.
"""
function set_vertices!(m::Mesh, vertices::AbstractMatrix{<:Real})
    xyz = _xyz(vertices)
    _check(@asmcall(asm_mesh_set_vertices, Int32, (Ptr{Cvoid}, Ptr{Float64}, Csize_t),
                    m, xyz, size(xyz, 2)))
    return m
end

function _measure(c_fn::Ptr{Cvoid}, m::_MeshLike, surface)
    out = Ref{Float64}(0.0)
    _check(ccall(c_fn, Int32, (Ptr{Float64}, Ptr{Cvoid}, Int32), out, m, _surface(surface)))
    return out[]
end

"""
    area(m::Mesh, surface = nothing) -> Float64

Area of surface `surface` (1-based) or, for `nothing`, of all surfaces.
"""
area(m::_MeshLike, surface = nothing) = _measure(_fptr(:asm_mesh_area), m, surface)

"""
    volume(m::Mesh, surface = nothing) -> Float64

Enclosed volume of one surface (1-based) or the sum over all (`nothing`).
"""
volume(m::_MeshLike, surface = nothing) = _measure(_fptr(:asm_mesh_volume), m, surface)

"""
    centroid(m::Mesh, surface = nothing) -> Vector{Float64}

Centroid of the enclosed volume of one surface (1-based) or of all.
"""
function centroid(m::_MeshLike, surface = nothing)
    out = zeros(3)
    _check(@asmcall(asm_mesh_centroid, Int32, (Ptr{Float64}, Ptr{Cvoid}, Int32),
                    out, m, _surface(surface)))
    return out
end

function Base.show(io::IO, m::Mesh)
    if !isopen(m)
        print(io, "Asmesh.Mesh(closed)")
        return
    end
    ns = surface_count(m)
    print(io, "Asmesh.Mesh(", vertex_count(m), " vertices, ", triangle_count(m),
          " triangles, ", ns, ns == 1 ? " surface" : " surfaces")
    nf = field_count(m)
    nf > 0 && print(io, ", fields ", join(field_names(m), ", "))
    print(io, ")")
end
