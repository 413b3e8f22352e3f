# Named per-vertex fields and string metadata.

"""
    FIELD_CONSERVED

Field flag (`ASM_FIELD_CONSERVED`): a density whose surface integral the
remesher conserves (e.g. surfactant concentration).
"""
const FIELD_CONSERVED = Int32(1)

"""
    field_add!(m::Mesh, name; components = 1, conserved = false) -> m

Adds a zero-initialised per-vertex field of 1..16 components. Names are
1..63 characters of `[A-Za-z0-9_.-]`, unique, not starting with `asm_`.
"""
function field_add!(m::Mesh, name::AbstractString; components::Integer = 1,
                    conserved::Bool = false)
    flags = conserved ? FIELD_CONSERVED : Int32(0)
    _check(@asmcall(asm_mesh_field_add, Int32, (Ptr{Cvoid}, Cstring, Int32, Int32),
                    m, name, components, flags))
    return m
end

"""
    field_remove!(m::Mesh, name) -> m

Removes a field (`AsmeshError` `:ASM_E_NOT_FOUND` if there is none).
"""
function field_remove!(m::Mesh, name::AbstractString)
    _check(@asmcall(asm_mesh_field_remove, Int32, (Ptr{Cvoid}, Cstring), m, name))
    return m
end

"Number of fields."
function field_count(m::_MeshLike)
    out = Ref{Csize_t}(0)
    _check(@asmcall(asm_mesh_field_count, Int32, (Ptr{Csize_t}, Ptr{Cvoid}), out, m))
    return Int(out[])
end

"""
    field_name(m::Mesh, index::Integer) -> String

Name of field `index` (**1-based**).
"""
function field_name(m::_MeshLike, index::Integer)
    index >= 1 || throw(BoundsError(1:field_count(m), index))
    out = Ref{Cstring}(C_NULL)
    _check(@asmcall(asm_mesh_field_name, Int32, (Ptr{Cstring}, Ptr{Cvoid}, Csize_t),
                    out, m, index - 1))
    return unsafe_string(out[])
end

"Names of all fields, in index order."
field_names(m::_MeshLike) = [field_name(m, i) for i in 1:field_count(m)]

"Number of components of a field."
function field_components(m::_MeshLike, name::AbstractString)
    out = Ref{Int32}(0)
    _check(@asmcall(asm_mesh_field_components, Int32, (Ptr{Int32}, Ptr{Cvoid}, Cstring),
                    out, m, name))
    return Int(out[])
end

"Flags of a field (`FIELD_CONSERVED` or 0)."
function field_flags(m::_MeshLike, name::AbstractString)
    out = Ref{Int32}(0)
    _check(@asmcall(asm_mesh_field_flags, Int32, (Ptr{Int32}, Ptr{Cvoid}, Cstring),
                    out, m, name))
    return out[]
end

"""
    field_get(m::Mesh, name) -> Vector{Float64} or Matrix{Float64}

A copy of a field's values: a vector of N values for a 1-component field,
else a c×N matrix (one column per vertex).
"""
function field_get(m::_MeshLike, name::AbstractString)
    c = field_components(m, name)
    n = vertex_count(m)
    values = c == 1 ? Vector{Float64}(undef, n) : Matrix{Float64}(undef, c, n)
    _check(@asmcall(asm_mesh_field_get, Int32, (Ptr{Float64}, Csize_t, Ptr{Cvoid}, Cstring),
                    values, length(values), m, name))
    return values
end

"""
    field_set!(m::Mesh, name, values::AbstractArray{<:Real}) -> m

Sets a field's values: N values for a 1-component field, a c×N matrix (or
c·N values, vertex-major) otherwise; all finite.
"""
function field_set!(m::Mesh, name::AbstractString, values::AbstractArray{<:Real})
    v = convert(Array{Float64}, values)
    _check(@asmcall(asm_mesh_field_set, Int32, (Ptr{Cvoid}, Cstring, Ptr{Float64}, Csize_t),
                    m, name, v, length(v)))
    return m
end

# ------------------------------------------------------------------ metadata

"""
    metadata_set!(m::Mesh, key, value::AbstractString) -> m

Sets a metadata entry (keys as field names; values UTF-8, at most 65535
bytes). See also [`metadata_delete!`](@ref).
"""
function metadata_set!(m::Mesh, key::AbstractString, value::AbstractString)
    _check(@asmcall(asm_mesh_set_metadata, Int32, (Ptr{Cvoid}, Cstring, Cstring), m, key, value))
    return m
end

"""
    metadata_delete!(m::Mesh, key) -> m

Removes a metadata entry (`asm_mesh_set_metadata` with a NULL value).
"""
function metadata_delete!(m::Mesh, key::AbstractString)
    _check(@asmcall(asm_mesh_set_metadata, Int32, (Ptr{Cvoid}, Cstring, Ptr{Cvoid}),
                    m, key, C_NULL))
    return m
end

"""
    metadata_get(m::Mesh, key) -> String
    metadata_get(m::Mesh, key, default)

A metadata value. Without `default` a missing key throws an `AsmeshError`
with code `:ASM_E_NOT_FOUND`.
"""
function metadata_get(m::_MeshLike, key::AbstractString)
    out = Ref{Cstring}(C_NULL)
    _check(@asmcall(asm_mesh_get_metadata, Int32, (Ptr{Cstring}, Ptr{Cvoid}, Cstring), out, m, key))
    return unsafe_string(out[])
end

function metadata_get(m::_MeshLike, key::AbstractString, default)
    try
        return metadata_get(m, key)
    catch err
        err isa AsmeshError && err.code === :ASM_E_NOT_FOUND && return default
        rethrow()
    end
end

"Number of metadata entries."
function metadata_count(m::_MeshLike)
    out = Ref{Csize_t}(0)
    _check(@asmcall(asm_mesh_metadata_count, Int32, (Ptr{Csize_t}, Ptr{Cvoid}), out, m))
    return Int(out[])
end

"""
    metadata_key(m::Mesh, index::Integer) -> String

Key of metadata entry `index` (**1-based**; entries are sorted by key).
"""
function metadata_key(m::_MeshLike, index::Integer)
    index >= 1 || throw(BoundsError(1:metadata_count(m), index))
    out = Ref{Cstring}(C_NULL)
    _check(@asmcall(asm_mesh_metadata_key, Int32, (Ptr{Cstring}, Ptr{Cvoid}, Csize_t),
                    out, m, index - 1))
    return unsafe_string(out[])
end

"""
    metadata(m::Mesh) -> Dict{String,String}

All metadata entries.
"""
function metadata(m::_MeshLike)
    d = Dict{String,String}()
    for i in 1:metadata_count(m)
        k = metadata_key(m, i)
        d[k] = metadata_get(m, k)
    end
    return d
end
