# Adaptive restructuring: user length scales, asm_restructure, per-vertex
# geometry and mesh quality.

"""
    MAX_LENGTH_SCALES

Most length-scale functions one mesh holds (`ASM_MAX_LENGTH_SCALES`).
"""
const MAX_LENGTH_SCALES = 8

"""
    VALENCE_BINS

Bins of [`Quality`](@ref)`.valence` (`ASM_VALENCE_BINS`).
"""
const VALENCE_BINS = 16

"""
    RestructureReport

Report of [`restructure!`](@ref): the C struct `asm_restructure_report`,
field for field (`nodes_in`, `nodes_out`, `nodes_added`, `nodes_removed`,
`flips`, `relax_iterations`, `passes`, `converged` (1 or 0),
`energy_before`, `energy_after`, `max_tension`, `max_speed`,
`target_nodes`, `seconds`, `kept_nodes`: input nodes kept as sharp features
with `features = 1`, their neighbours kept too).
"""
struct RestructureReport
    struct_size::Csize_t
    nodes_in::Int64
    nodes_out::Int64
    nodes_added::Int64
    nodes_removed::Int64
    flips::Int64
    relax_iterations::Int64
    passes::Int32
    converged::Int32
    energy_before::Float64
    energy_after::Float64
    max_tension::Float64
    max_speed::Float64
    target_nodes::Float64
    seconds::Float64
    kept_nodes::Int64
end

"""
    Quality

Mesh quality from [`quality`](@ref): the C struct `asm_quality`, field for
field (`vertices`, `triangles`, `edge_ratio_mean`, `edge_ratio_std`,
`edge_ratio_min`, `edge_ratio_max`, `min_angle_deg`, `max_angle_deg`,
`energy`, `target_nodes`, and `valence::NTuple{16,Int64}` where
`valence[k + 1]` counts the nodes of valence k, the last bin Nc >= 15).
"""
struct Quality
    struct_size::Csize_t
    vertices::Int64
    triangles::Int64
    edge_ratio_mean::Float64
    edge_ratio_std::Float64
    edge_ratio_min::Float64
    edge_ratio_max::Float64
    min_angle_deg::Float64
    max_angle_deg::Float64
    energy::Float64
    target_nodes::Float64
    valence::NTuple{VALENCE_BINS,Int64}
end

_zero(::Type{NTuple{N,T}}) where {N,T} = ntuple(_ -> zero(T), N)
_zero(::Type{T}) where {T} = zero(T)

# A report struct for the C library: zeros, struct_size = sizeof(T).
_report(::Type{T}) where {T} =
    Ref(T(Csize_t(sizeof(T)), (_zero(fieldtype(T, i)) for i in 2:fieldcount(T))...))

# ------------------------------------------------------------ length scales

# What add_length_scale! keeps in the CallbackContext.
struct _LengthScaleFn{F}
    f::F
    with_mesh::Bool
end

# asm_length_scale_fn: int (*)(double *out_length, const asm_mesh *mesh,
#     const double *xyz, const double *normals, const double *curvatures,
#     size_t n, void *user_data)
function _length_scale_trampoline(out::Ptr{Cdouble}, mesh::Ptr{Cvoid}, xyz::Ptr{Cdouble},
                                  normals::Ptr{Cdouble}, curvatures::Ptr{Cdouble}, n::Csize_t,
                                  ud::Ptr{Cvoid})::Cint
    return _guarded_shared(ud) do spec
        count = Int(n)
        x = copy(unsafe_wrap(Array, xyz, (3, count)))
        nrm = copy(unsafe_wrap(Array, normals, (3, count)))
        k = copy(unsafe_wrap(Array, curvatures, (2, count)))
        local r
        if spec.with_mesh
            view = MeshView(mesh)
            try
                r = spec.f(view, x, nrm, k)
            finally
                view.ptr = C_NULL      # the view is valid during the call only
            end
        else
            r = spec.f(x, nrm, k)
        end
        length(r) == count || throw(DimensionMismatch(
            "the length-scale function returned $(length(r)) values for $count vertices"))
        dst = unsafe_wrap(Array, out, count)
        i = 0
        for v in r
            i += 1
            dst[i] = Float64(v)
        end
    end
end

"""
    add_length_scale!(f, m::Mesh; with_mesh = false) -> m

Registers a user length scale, one of the L_k of eq. (5) (L = min(L0, L1,
L2, user...)), at most [`MAX_LENGTH_SCALES`](@ref) per mesh. The library
calls `f(xyz, normals, curvatures)` once per [`restructure!`](@ref),
[`step!`](@ref) and [`geometry`](@ref)/[`quality`](@ref) of a length
quantity, with the mesh's current vertices (3×n), their unit outward
normals (3×n) and principal curvatures (2×n: kmin, kmax); `f` returns n
lengths (`Inf` = no bound at that vertex, else > 0). With `with_mesh =
true` it is called as `f(view, xyz, normals, curvatures)`, `view` a
read-only [`MeshView`](@ref) of the mesh (e.g. to `field_get` a strain
field). An exception thrown by `f` makes the calling function fail and is
re-thrown as is once the C call has returned, the mesh unchanged.

The function stays registered (and referenced by `m`) until
[`clear_length_scales!`](@ref); `copy(m)` and `merge` share it.

    add_length_scale!(m) do xyz, normals, curvatures
        [x[3] > 0 ? 0.05 : Inf for x in eachcol(xyz)]
    end
"""
function add_length_scale!(f, m::Mesh; with_mesh::Bool = false)
    ctx = CallbackContext(_LengthScaleFn(f, with_mesh))
    cb = @cfunction(_length_scale_trampoline, Cint,
                    (Ptr{Cdouble}, Ptr{Cvoid}, Ptr{Cdouble}, Ptr{Cdouble}, Ptr{Cdouble}, Csize_t,
                     Ptr{Cvoid}))
    status = GC.@preserve ctx @asmcall(asm_mesh_add_length_scale, Int32,
                                       (Ptr{Cvoid}, Ptr{Cvoid}, Ptr{Cvoid}),
                                       m, cb, pointer_from_objref(ctx))
    _check(status)
    push!(m.length_scales, ctx)    # rooted as long as the C mesh may call it
    return m
end

"""
    clear_length_scales!(m::Mesh) -> m

Removes every length-scale function of the mesh.
"""
function clear_length_scales!(m::Mesh)
    _check(@asmcall(asm_mesh_clear_length_scales, Int32, (Ptr{Cvoid},), m))
    empty!(m.length_scales)
    return m
end

# ------------------------------------------------------------ restructure

"""
    restructure!(m::Mesh; params = nothing) -> RestructureReport

Restructures the mesh in place (`asm_restructure`, Sec. 2.2 and App. A of
the paper): length scales from curvature, gaps and the registered
functions; relaxation, node addition and subtraction, reconnection.
Failures throw an `AsmeshError` and leave the mesh unchanged, except
`:ASM_E_NOT_CONVERGED`: the pass cap was reached and the mesh IS
restructured (valid, not fully equilibrated).
"""
function restructure!(m::Mesh; params::Union{Params,Nothing} = nothing)
    r = _report(RestructureReport)
    _check_callbacks(@asmcall(asm_restructure, Int32,
                              (Ptr{Cvoid}, Ptr{Cvoid}, Ptr{RestructureReport}),
                              m, _opt(params), r))
    return r[]
end

# ---------------------------------------------------------------- geometry

"""
    GEOMETRY

Per-vertex quantities of [`geometry`](@ref) by name (`ASM_GEOMETRY_*`):
`:normals` (3), `:curvatures` (2: kmin, kmax), `:mean_curvature`,
`:length_scale` (L of eq. 5), `:density` (rho0, eq. 14), `:edge_length`
(l0', eq. A.4), `:gap` (distance to the nearest other surface; `Inf` if
none).
"""
const GEOMETRY = Dict{Symbol,Int32}(:normals => 1, :curvatures => 2, :mean_curvature => 3,
                                    :length_scale => 4, :density => 5, :edge_length => 6,
                                    :gap => 7)

_quantity(q::Integer) = Int32(q)
function _quantity(q::Symbol)
    v = get(GEOMETRY, q, Int32(0))
    v == 0 && throw(ArgumentError("unknown geometry quantity :$q; known: " *
                                  join((":" * string(k) for k in sort!(collect(keys(GEOMETRY)))), ", ")))
    return v
end

"""
    geometry_components(quantity) -> Int

Doubles per vertex of a geometry quantity (`asm_geometry_components`).
"""
function geometry_components(quantity)
    out = Ref{Int32}(0)
    _check(@asmcall(asm_geometry_components, Int32, (Ptr{Int32}, Int32), out, _quantity(quantity)))
    return Int(out[])
end

"""
    geometry(m::Mesh, quantity; params = nothing) -> Vector{Float64} or Matrix{Float64}

A per-vertex quantity from the local parabolic fits (see [`GEOMETRY`](@ref)):
a `Vector` for one component, else a components×N `Matrix`. Length
quantities use `params` (alpha, max_length, gap_coefficient) and call the
mesh's length-scale functions.
"""
function geometry(m::Mesh, quantity; params::Union{Params,Nothing} = nothing)
    q = _quantity(quantity)
    k = geometry_components(q)
    n = vertex_count(m)
    out = k == 1 ? Vector{Float64}(undef, n) : Matrix{Float64}(undef, k, n)
    _check_callbacks(@asmcall(asm_mesh_geometry, Int32,
                              (Ptr{Float64}, Csize_t, Ptr{Cvoid}, Ptr{Cvoid}, Int32),
                              out, length(out), m, _opt(params), q))
    return out
end

"""
    quality(m::Mesh; params = nothing) -> Quality

The mesh's quality against the optimal edge lengths of the params' alpha
(`asm_mesh_quality`; calls the length-scale functions).
"""
function quality(m::Mesh; params::Union{Params,Nothing} = nothing)
    q = _report(Quality)
    _check_callbacks(@asmcall(asm_mesh_quality, Int32, (Ptr{Quality}, Ptr{Cvoid}, Ptr{Cvoid}),
                              q, m, _opt(params)))
    return q[]
end
