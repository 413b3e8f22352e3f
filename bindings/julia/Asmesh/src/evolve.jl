# Evolution: imposed flows, velocity sources, the mesh's simulation time and
# time steps (asm_step, asm_advance).

"""
    FLOWS

Imposed linear flows u = G x of unit strain rate by name (`ASM_FLOW_*`):
`:none` (u = 0), `:shear` (u = y e_x), `:axisymmetric_strain` ((u_r, u_z) =
(-r/2, z)), `:planar_extension` (u = (x, -y, 0)).
"""
const FLOWS = Dict{Symbol,Int32}(:none => 0, :shear => 1, :axisymmetric_strain => 2,
                                 :planar_extension => 3)

_flow(f::Integer) = Int32(f)
function _flow(f::Symbol)
    v = get(FLOWS, f, Int32(-1))
    v < 0 && throw(ArgumentError("unknown flow :$f; known: " *
                                 join((":" * string(k) for k in sort!(collect(keys(FLOWS)))), ", ")))
    return v
end

"""
    flow_gradient(flow) -> Matrix{Float64}

The velocity gradient G of a named flow (`:shear`, ... or the C API's
`ASM_FLOW_*` integer), as a 3×3 matrix with u = G x, i.e. `G[i, j]` =
du_i/dx_j (`asm_flow_gradient`).
"""
function flow_gradient(flow)
    out = zeros(9)
    _check(@asmcall(asm_flow_gradient, Int32, (Ptr{Float64}, Int32), out, _flow(flow)))
    return permutedims(reshape(out, 3, 3))     # C: row-major
end

# 3×3 matrix (u = G x) or flow name -> the C API's 9 doubles, row-major.
_gradient(flow::Union{Symbol,Integer}) = _gradient(flow_gradient(flow))
function _gradient(g::AbstractMatrix{<:Real})
    size(g) == (3, 3) || throw(DimensionMismatch("a velocity gradient is 3×3, got $(join(size(g), '×'))"))
    return Float64[g[i, j] for i in 1:3 for j in 1:3]     # row by row
end

"""
    Velocity

A velocity source for [`step!`](@ref) (an `asm_velocity` handle): made by
[`linear_velocity`](@ref), [`callback_velocity`](@ref) or
[`drops_velocity`](@ref). Freed by the garbage collector or by `close`
(idempotent). A callback source holds its Julia function in `ctx`.
"""
mutable struct Velocity <: Handle
    ptr::Ptr{Cvoid}
    ctx::Union{CallbackContext,Nothing}
    function Velocity(ptr::Ptr{Cvoid}, ::Val{:own})
        v = new(ptr, nothing)
        finalizer(close, v)
        return v
    end
end

_destroy(::Velocity, ptr::Ptr{Cvoid}) = @asmcall(asm_velocity_destroy, Cvoid, (Ptr{Cvoid},), ptr)

"""
    linear_velocity(gradient; u0 = nothing) -> Velocity

Host linear flow u = u0 + G x (eq. 16): `gradient` is a 3×3 matrix G
(`G[i, j]` = du_i/dx_j) or a flow name (`:shear`, ...); `u0` a 3-vector or
`nothing` (zero).
"""
function linear_velocity(gradient; u0 = nothing)
    g = _gradient(gradient)
    u = _center(u0)
    return _new_handle(Velocity) do out
        @asmcall(asm_velocity_create_linear, Int32, (Ptr{Ptr{Cvoid}}, Ptr{Float64}, Ptr{Float64}),
                 out, g, u)
    end
end

# asm_velocity_fn: int (*)(double *out_u, const double *xyz, size_t n,
#     double time, void *user_data)
function _velocity_trampoline(out_u::Ptr{Cdouble}, xyz::Ptr{Cdouble}, n::Csize_t, time::Cdouble,
                              ud::Ptr{Cvoid})::Cint
    return _guarded_shared(ud) do f
        count = Int(n)
        x = copy(unsafe_wrap(Array, xyz, (3, count)))
        u = f(x, time)
        length(u) == 3 * count || throw(DimensionMismatch(
            "the velocity function returned $(length(u)) values for $count points (3×$count wanted)"))
        dst = unsafe_wrap(Array, out_u, 3 * count)
        i = 0
        for v in u
            i += 1
            dst[i] = Float64(v)
        end
    end
end

"""
    callback_velocity(f) -> Velocity

Host velocities: `f(xyz, t)` gets the points (3×n) and the time and returns
their velocities (3×n), once per stage of a step, on the calling thread.
An exception thrown by `f` aborts the step (the mesh unchanged) and is
re-thrown as is once the C call has returned; non-finite velocities are an
`AsmeshError` `:ASM_E_CALLBACK`.

    v = callback_velocity((x, t) -> [x[2, :]'; zeros(2, size(x, 2))])   # shear
"""
function callback_velocity(f)
    ctx = CallbackContext(f)
    cb = @cfunction(_velocity_trampoline, Cint, (Ptr{Cdouble}, Ptr{Cdouble}, Csize_t, Cdouble, Ptr{Cvoid}))
    v = GC.@preserve ctx begin
        _new_handle(Velocity) do out
            @asmcall(asm_velocity_create_callback, Int32, (Ptr{Ptr{Cvoid}}, Ptr{Cvoid}, Ptr{Cvoid}),
                     out, cb, pointer_from_objref(ctx))
        end
    end
    v.ctx = ctx        # lives as long as the source
    return v
end

"""
    drops_velocity(gradient = nothing; capillary_number, viscosity_ratio = 1.0) -> Velocity

Drops of viscosity ratio lambda (> 0) with constant tension in the imposed
flow Ca G x (`gradient`: a 3×3 matrix, a flow name or `nothing` for none):
node velocities from the boundary-integral equation (17) over every surface
of the mesh (Sec. 4.1).
"""
function drops_velocity(gradient = nothing; capillary_number::Real, viscosity_ratio::Real = 1.0)
    g = gradient === nothing ? Ptr{Float64}(C_NULL) : _gradient(gradient)
    return _new_handle(Velocity) do out
        @asmcall(asm_velocity_create_drops, Int32, (Ptr{Ptr{Cvoid}}, Ptr{Float64}, Float64, Float64),
                 out, g, capillary_number, viscosity_ratio)
    end
end

Base.deepcopy_internal(::Velocity, ::IdDict) =
    throw(ArgumentError("an Asmesh.Velocity cannot be copied (the C API has no clone)"))

# ---------------------------------------------------------------- time

"""
    mesh_time(m) -> Float64

Simulation time of the mesh (0 after creation or reading; advanced by
[`step!`](@ref), kept by `copy`).
"""
function mesh_time(m::_MeshLike)
    out = Ref{Float64}(0.0)
    _check(@asmcall(asm_mesh_time, Int32, (Ptr{Float64}, Ptr{Cvoid}), out, m))
    return out[]
end

"""
    set_mesh_time!(m::Mesh, t) -> m

Sets the simulation time (finite).
"""
function set_mesh_time!(m::Mesh, t::Real)
    _check(@asmcall(asm_mesh_set_time, Int32, (Ptr{Cvoid}, Float64), m, t))
    return m
end

"""
    velocities(m::Mesh, v::Velocity; params = nothing) -> Matrix{Float64}

The source's velocities (3×N) at the mesh's nodes and time, without moving
them (the full velocity, whatever `normal_velocity`).
"""
function velocities(m::Mesh, v::Velocity; params::Union{Params,Nothing} = nothing)
    n = vertex_count(m)
    u = Matrix{Float64}(undef, 3, n)
    _check_callbacks(@asmcall(asm_mesh_velocities, Int32,
                              (Ptr{Float64}, Csize_t, Ptr{Cvoid}, Ptr{Cvoid}, Ptr{Cvoid}),
                              u, n, m, _opt(params), v))
    return u
end

# ---------------------------------------------------------------- steps

"""
    StepReport

Report of [`step!`](@ref) / [`advance!`](@ref): the C struct
`asm_step_report`, field for field (`time`, `dt`, `steps`, `vertices`,
`iterations`, `residual`, `max_speed`, `volume`, `nodes_added`,
`nodes_removed`, `flips`, `restructure_converged` (1 or 0), `reserved_`,
`seconds_velocity`, `seconds_restructure`).
"""
struct StepReport
    struct_size::Csize_t
    time::Float64
    dt::Float64
    steps::Int64
    vertices::Int64
    iterations::Int64
    residual::Float64
    max_speed::Float64
    volume::Float64
    nodes_added::Int64
    nodes_removed::Int64
    flips::Int64
    restructure_converged::Int32
    reserved_::Int32
    seconds_velocity::Float64
    seconds_restructure::Float64
end

"""
    step!(m::Mesh, v::Velocity, dt = 0.0; params = nothing) -> StepReport

One step of x' = u (Heun), then a restructuring with the mesh's length
scales, and the mesh time advanced (`asm_step`). `dt = 0` picks
`time_step_factor` × the shortest edge. Failures throw and leave the mesh
as it was.
"""
function step!(m::Mesh, v::Velocity, dt::Real = 0.0; params::Union{Params,Nothing} = nothing)
    r = _report(StepReport)
    _check_callbacks(@asmcall(asm_step, Int32,
                              (Ptr{Cvoid}, Ptr{Cvoid}, Ptr{Cvoid}, Float64, Ptr{StepReport}),
                              m, _opt(params), v, dt, r))
    return r[]
end

"""
    advance!(m::Mesh, v::Velocity, t_end; max_steps = 1_000_000, params = nothing) -> StepReport

Automatic steps until the mesh time reaches `t_end` (the last one shortened
to land on it), at most `max_steps` (`:ASM_E_LIMIT` beyond). On a failure
the mesh is left after the last successful step: [`mesh_time`](@ref) says
how far it got.
"""
function advance!(m::Mesh, v::Velocity, t_end::Real; max_steps::Integer = 1_000_000,
                  params::Union{Params,Nothing} = nothing)
    r = _report(StepReport)
    _check_callbacks(@asmcall(asm_advance, Int32,
                              (Ptr{Cvoid}, Ptr{Cvoid}, Ptr{Cvoid}, Float64, Int64, Ptr{StepReport}),
                              m, _opt(params), v, t_end, max_steps, r))
    return r[]
end
