# Mesh files, in-memory Draco buffers and .vtp/.pvd time series.

"""
    FORMATS

File formats by name, for the `format` keyword of [`read_mesh`](@ref) and
[`write_mesh`](@ref): `:auto` (from the file name's extension), `:obj`,
`:off`, `:ply`, `:vtp` (write only) and `:draco` (`.drc`). The C API's
integer `ASM_FORMAT_*` values are accepted too.
"""
const FORMATS = Dict{Symbol,Int32}(:auto => 0, :obj => 1, :off => 2, :ply => 3,
                                   :vtp => 4, :draco => 5)

_format(f::Integer) = Int32(f)
function _format(f::Symbol)
    v = get(FORMATS, f, Int32(-1))
    v < 0 && throw(ArgumentError("unknown mesh format :$f; known: " *
                                 join((":" * string(k) for k in sort!(collect(keys(FORMATS)))), ", ")))
    return v
end

"""
    read_mesh(path; format = :auto, params = nothing) -> Mesh

Reads and validates a mesh file (OBJ, OFF, PLY, Draco). Errors name the
file and line: `:ASM_E_IO` (cannot open), `:ASM_E_FORMAT` (malformed),
`:ASM_E_INVALID_MESH`, `:ASM_E_LIMIT` (beyond `max_vertices`). PLY vertex
properties other than x, y, z and Draco attributes become fields.
"""
function read_mesh(path::AbstractString; format = :auto, params::Union{Params,Nothing} = nothing)
    fmt = _format(format)
    return _new_mesh() do out
        @asmcall(asm_mesh_read, Int32, (Ptr{Ptr{Cvoid}}, Cstring, Int32, Ptr{Cvoid}),
                 out, path, fmt, _opt(params))
    end
end

"""
    write_mesh(m::Mesh, path; format = :auto, params = nothing) -> path

Writes a mesh. OBJ/OFF hold geometry only; PLY and VTP also every field
(VTP with the surface ids); Draco every field and the metadata. Parameters
`:draco_bits`, `:draco_speed` and `:ply_ascii` apply.
"""
function write_mesh(m::Mesh, path::AbstractString; format = :auto,
                    params::Union{Params,Nothing} = nothing)
    _check(@asmcall(asm_mesh_write, Int32, (Ptr{Cvoid}, Cstring, Int32, Ptr{Cvoid}),
                    m, path, _format(format), _opt(params)))
    return path
end

"""
    encode(m::Mesh; params = nothing) -> Vector{UInt8}

The mesh as a Draco buffer (same rules as `write_mesh` with `:draco`).
"""
function encode(m::Mesh; params::Union{Params,Nothing} = nothing)
    data = Ref{Ptr{Cvoid}}(C_NULL)
    size = Ref{Csize_t}(0)
    status = @asmcall(asm_mesh_encode, Int32,
                      (Ptr{Ptr{Cvoid}}, Ptr{Csize_t}, Ptr{Cvoid}, Ptr{Cvoid}),
                      data, size, m, _opt(params))
    try
        _check(status)
        return copy(unsafe_wrap(Array, Ptr{UInt8}(data[]), Int(size[])))
    finally
        @asmcall(asm_free, Cvoid, (Ptr{Cvoid},), data[])
    end
end

"""
    decode(data::AbstractVector{UInt8}; params = nothing) -> Mesh

A mesh from a Draco buffer (from `encode` or any Draco encoder).
"""
function decode(data::AbstractVector{UInt8}; params::Union{Params,Nothing} = nothing)
    bytes = convert(Vector{UInt8}, data)
    return _new_mesh() do out
        @asmcall(asm_mesh_decode, Int32, (Ptr{Ptr{Cvoid}}, Ptr{UInt8}, Csize_t, Ptr{Cvoid}),
                 out, bytes, length(bytes), _opt(params))
    end
end

# ------------------------------------------------------------------- series

"""
    Series(directory, prefix)

A time series of VTK XML files (an `asm_series` handle): each
[`write_frame`](@ref) writes `directory/prefix_000000.vtp`, ... and rewrites
`directory/prefix.pvd`, so the collection is always complete. The directory
must exist. `close` it when done (the files stay).
"""
mutable struct Series <: Handle
    ptr::Ptr{Cvoid}
    function Series(ptr::Ptr{Cvoid}, ::Val{:own})
        s = new(ptr)
        finalizer(close, s)
        return s
    end
end

_destroy(::Series, ptr::Ptr{Cvoid}) = @asmcall(asm_series_destroy, Cvoid, (Ptr{Cvoid},), ptr)

function Series(directory::AbstractString, prefix::AbstractString)
    return _new_handle(Series) do out
        @asmcall(asm_series_create, Int32, (Ptr{Ptr{Cvoid}}, Cstring, Cstring),
                 out, directory, prefix)
    end
end

Base.deepcopy_internal(::Series, ::IdDict) =
    throw(ArgumentError("an Asmesh.Series cannot be copied"))

"""
    write_frame(s::Series, m::Mesh, time::Real) -> s

Writes one frame at `time` (times must not decrease).
"""
function write_frame(s::Series, m::Mesh, time::Real)
    _check(@asmcall(asm_series_write, Int32, (Ptr{Cvoid}, Ptr{Cvoid}, Float64), s, m, time))
    return s
end

Base.show(io::IO, s::Series) = print(io, isopen(s) ? "Asmesh.Series(open)" : "Asmesh.Series(closed)")
