"""
    Asmesh

Julia binding of asmesh, the C library for adaptive meshes on evolving closed
surfaces (Cristini, Blawzdziewicz & Loewenberg, J. Comput. Phys. 168, 2001).

The library is found through `ENV["ASMESH_LIBRARY"]` (the path of
`libasmesh.so`), else through the usual search paths (`LD_LIBRARY_PATH`, the
system's); its major version must match [`BINDING_API_MAJOR`](@ref).

Conventions of the binding (the C header `asmesh.h` is the manual for what
each call does):

- Vertices are `3×N Matrix{Float64}` (one column per vertex), triangles
  `3×M Matrix{Int32}` of **1-based** vertex indices (counter-clockwise seen
  from outside). Surface ids and the `index` arguments of `field_name` and
  `metadata_key` are 1-based too; surface selection `nothing` means all
  surfaces. The binding converts to and from the C API's 0-based indices.
  Element numbers inside library *messages* stay the library's 0-based ones.
- Fields are `Vector{Float64}` (1 component) or `c×N Matrix{Float64}`.
- Every non-OK status of the C library is thrown as an [`AsmeshError`](@ref).
- Handles ([`Mesh`](@ref), [`Params`](@ref), [`Series`](@ref)) are freed by
  the garbage collector or at once by `close` (idempotent); a closed handle
  raises an `AsmeshError` with code `:ASM_E_INVALID_ARGUMENT`.
- An exception thrown by a Julia callback (radius, length-scale, velocity or
  log function) is caught, the C call is aborted cleanly, and the exception
  is re-thrown once the C call has returned.
- Length-scale functions registered on a mesh are referenced by the `Mesh`
  (and shared by its copies and merges, which the C library gives the same
  registrations), so they live as long as some mesh may call them.
- Thread safety as in C: distinct handles from distinct threads at once, one
  handle only under the host's own lock.
"""
module Asmesh

using Libdl

include("lib.jl")
include("callbacks.jl")
include("params.jl")
include("mesh.jl")
include("fields.jl")
include("io.jl")
include("restructure.jl")
include("evolve.jl")

"""
    WRAPPED

Every `ASM_API` function of `asmesh.h` that the binding wraps, as
`c_name => julia_name` (a function of this module, or a Base function
extended for the binding's types). The test suite parses the header and
fails if a function is neither here nor in [`DELIBERATELY_UNWRAPPED`](@ref).

To wrap a new C function: add its pair here, write the method with
`@asmcall` and `_check` (callbacks: a top-level trampoline using
`_guarded`, passed with `@cfunction` and a [`CallbackContext`](@ref) through
`_with_context`; see `create_star`), and exercise it in `test/runtests.jl`.
"""
const WRAPPED = Pair{Symbol,Symbol}[
    # status, version, logging
    :asm_status_string => :status_string,
    :asm_last_error => :last_error,
    :asm_version => :version,
    :asm_version_string => :version_string,
    :asm_set_log_callback => :set_log_callback,
    # parameters
    :asm_params_create => :Params,
    :asm_params_clone => :copy,
    :asm_params_destroy => :close,
    :asm_params_set_double => :setparam!,
    :asm_params_set_int => :setparam!,
    :asm_params_get_double => :getparam,
    :asm_params_get_int => :getparam,
    :asm_params_bounds => :parambounds,
    :asm_param_type => :paramtype,
    :asm_param_name => :paramname,
    # meshes
    :asm_mesh_create => :Mesh,
    :asm_mesh_create_sphere => :create_sphere,
    :asm_mesh_create_ellipsoid => :create_ellipsoid,
    :asm_mesh_create_star => :create_star,
    :asm_mesh_destroy => :close,
    :asm_mesh_clone => :copy,
    :asm_mesh_merge => :merge,
    :asm_mesh_vertex_count => :vertex_count,
    :asm_mesh_triangle_count => :triangle_count,
    :asm_mesh_surface_count => :surface_count,
    :asm_mesh_get_vertices => :vertices,
    :asm_mesh_get_triangles => :triangles,
    :asm_mesh_get_surface_ids => :surface_ids,
    :asm_mesh_set_vertices => :set_vertices!,
    :asm_mesh_area => :area,
    :asm_mesh_volume => :volume,
    :asm_mesh_centroid => :centroid,
    # fields
    :asm_mesh_field_add => :field_add!,
    :asm_mesh_field_remove => :field_remove!,
    :asm_mesh_field_count => :field_count,
    :asm_mesh_field_name => :field_name,
    :asm_mesh_field_components => :field_components,
    :asm_mesh_field_flags => :field_flags,
    :asm_mesh_field_get => :field_get,
    :asm_mesh_field_set => :field_set!,
    # metadata
    :asm_mesh_set_metadata => :metadata_set!,
    :asm_mesh_get_metadata => :metadata_get,
    :asm_mesh_metadata_count => :metadata_count,
    :asm_mesh_metadata_key => :metadata_key,
    # I/O
    :asm_mesh_read => :read_mesh,
    :asm_mesh_write => :write_mesh,
    :asm_mesh_encode => :encode,
    :asm_mesh_decode => :decode,
    :asm_series_create => :Series,
    :asm_series_write => :write_frame,
    :asm_series_destroy => :close,
    # adaptive restructuring
    :asm_mesh_add_length_scale => :add_length_scale!,
    :asm_mesh_clear_length_scales => :clear_length_scales!,
    :asm_restructure => :restructure!,
    :asm_geometry_components => :geometry_components,
    :asm_mesh_geometry => :geometry,
    :asm_mesh_quality => :quality,
    # evolution
    :asm_flow_gradient => :flow_gradient,
    :asm_velocity_create_linear => :linear_velocity,
    :asm_velocity_create_callback => :callback_velocity,
    :asm_velocity_create_drops => :drops_velocity,
    :asm_velocity_destroy => :close,
    :asm_mesh_time => :mesh_time,
    :asm_mesh_set_time => :set_mesh_time!,
    :asm_mesh_velocities => :velocities,
    :asm_step => :step!,
    :asm_advance => :advance!,
]

"""
    DELIBERATELY_UNWRAPPED

`ASM_API` functions with no Julia wrapper of their own, as `c_name => reason`.
"""
const DELIBERATELY_UNWRAPPED = Pair{Symbol,String}[
    :asm_free => "used inside `encode` only: the library's buffer is copied " *
                 "into a Vector{UInt8} and freed at once, so Julia code never " *
                 "holds memory that the library owns",
]

# C functions the binding calls besides the wrapped ones.
const _INTERNAL = Symbol[:asm_free]

export AsmeshError, BINDING_API_MAJOR,
       status_string, last_error, version, version_string, set_log_callback,
       Params, setparam!, getparam, parambounds, paramtype, paramname, paramnames,
       Mesh, create_sphere, create_ellipsoid, create_star,
       vertex_count, triangle_count, surface_count, vertices, triangles,
       surface_ids, set_vertices!, area, volume, centroid,
       field_add!, field_remove!, field_count, field_name, field_names,
       field_components, field_flags, field_get, field_set!,
       metadata_set!, metadata_delete!, metadata_get, metadata_count,
       metadata_key, metadata,
       read_mesh, write_mesh, encode, decode, Series, write_frame,
       add_length_scale!, clear_length_scales!, restructure!, RestructureReport,
       geometry_components, geometry, quality, Quality, MeshView,
       flow_gradient, Velocity, linear_velocity, callback_velocity, drops_velocity,
       mesh_time, set_mesh_time!, velocities, step!, advance!, StepReport

function __init__()
    _load_library()
    _init_param_names()
    return nothing
end

end # module
