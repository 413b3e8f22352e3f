# Parameters: an opaque asm_params object, keys by name (Symbol) or number.

"""
    Params(; name = value, ...)

A set of asmesh parameters (an `asm_params` handle), holding the paper's
defaults plus the keyword arguments given, e.g.
`Params(alpha = 0.1, max_passes = 50)`. Keys are the library's parameter
names as Symbols (see [`paramnames`](@ref)); values are checked by the
library (an out-of-range value throws an `AsmeshError` naming the parameter
and its bounds). Read and write with `getparam`/`setparam!` or `p[:alpha]`.
Functions taking `params` accept `nothing` for the defaults.
"""
mutable struct Params <: Handle
    ptr::Ptr{Cvoid}
    function Params(ptr::Ptr{Cvoid}, ::Val{:own})
        p = new(ptr)
        finalizer(close, p)
        return p
    end
end

_destroy(::Params, ptr::Ptr{Cvoid}) =
    @asmcall(asm_params_destroy, Cvoid, (Ptr{Cvoid},), ptr)

function Params(; kwargs...)
    p = _new_handle(Params) do out
        @asmcall(asm_params_create, Int32, (Ptr{Ptr{Cvoid}},), out)
    end
    for (k, v) in kwargs
        setparam!(p, k, v)
    end
    return p
end

"""
    copy(p::Params) -> Params

An independent copy (`asm_params_clone`).
"""
function Base.copy(p::Params)
    return _new_handle(Params) do out
        @asmcall(asm_params_clone, Int32, (Ptr{Ptr{Cvoid}}, Ptr{Cvoid}), out, p)
    end
end
Base.deepcopy_internal(p::Params, ::IdDict) = copy(p)

# name <-> key tables, from asm_param_name at load time.
const _PARAM_KEYS = Dict{Symbol,Int32}()
const _PARAM_NAMES = Dict{Int32,Symbol}()

function _init_param_names()
    empty!(_PARAM_KEYS)
    empty!(_PARAM_NAMES)
    # Keys are small positive integers, only ever appended.
    for key in Int32(1):Int32(1023)
        name = paramname(key)
        name === nothing && continue
        _PARAM_KEYS[name] = key
        _PARAM_NAMES[key] = name
    end
    return nothing
end

"""
    paramname(key::Integer) -> Union{Symbol,Nothing}

The library's name of a parameter key (`asm_param_name`), `nothing` if the
key is unknown.
"""
function paramname(key::Integer)
    s = @asmcall(asm_param_name, Cstring, (Int32,), key)
    return s == C_NULL ? nothing : Symbol(unsafe_string(s))
end

"""
    paramnames() -> Vector{Symbol}

Names of every parameter that the loaded library knows, in key order.
"""
paramnames() = [_PARAM_NAMES[k] for k in sort!(collect(keys(_PARAM_NAMES)))]

_paramkey(key::Integer) = Int32(key)
function _paramkey(name::Symbol)
    key = get(_PARAM_KEYS, name, Int32(0))
    key == 0 && throw(ArgumentError("unknown asmesh parameter :$name; known: " *
                                    join((":" * string(n) for n in paramnames()), ", ")))
    return key
end
_paramkey(name::AbstractString) = _paramkey(Symbol(name))

"""
    paramtype(key) -> Type

`Float64` or `Int64`: the type of a parameter (`asm_param_type`); `key` is a
Symbol (`:alpha`) or the C API's integer key.
"""
function paramtype(key)
    out = Ref{Int32}(0)
    _check(@asmcall(asm_param_type, Int32, (Ptr{Int32}, Int32), out, _paramkey(key)))
    return out[] == 2 ? Int64 : Float64   # ASM_PARAM_TYPE_INT = 2, _DOUBLE = 1
end

"""
    parambounds(key) -> (min, max)

Inclusive bounds of a parameter (`asm_params_bounds`), as Float64.
"""
function parambounds(key)
    lo = Ref{Float64}(0.0)
    hi = Ref{Float64}(0.0)
    _check(@asmcall(asm_params_bounds, Int32, (Ptr{Float64}, Ptr{Float64}, Int32),
                    lo, hi, _paramkey(key)))
    return (lo[], hi[])
end

"""
    setparam!(p::Params, key, value) -> p

Sets a parameter by name (`setparam!(p, :alpha, 0.2)`) or integer key;
integer parameters need an integral value. Throws an `AsmeshError`
(`:ASM_E_INVALID_ARGUMENT`, message naming the parameter and its bounds) if
the library refuses the value; `p` is then unchanged.
"""
function setparam!(p::Params, key, value::Real)
    k = _paramkey(key)
    if paramtype(k) === Int64
        v = Int64(value)   # InexactError for a non-integral value
        _check(@asmcall(asm_params_set_int, Int32, (Ptr{Cvoid}, Int32, Int64), p, k, v))
    else
        _check(@asmcall(asm_params_set_double, Int32, (Ptr{Cvoid}, Int32, Float64),
                        p, k, Float64(value)))
    end
    return p
end

"""
    getparam(p::Union{Params,Nothing}, key) -> Float64 or Int64

Reads a parameter; `p = nothing` reads the default.
"""
function getparam(p::Union{Params,Nothing}, key)
    k = _paramkey(key)
    if paramtype(k) === Int64
        out = Ref{Int64}(0)
        _check(@asmcall(asm_params_get_int, Int32, (Ptr{Int64}, Ptr{Cvoid}, Int32),
                        out, _opt(p), k))
    else
        out = Ref{Float64}(0.0)
        _check(@asmcall(asm_params_get_double, Int32, (Ptr{Float64}, Ptr{Cvoid}, Int32),
                        out, _opt(p), k))
    end
    return out[]
end

Base.getindex(p::Params, key) = getparam(p, key)
Base.setindex!(p::Params, value, key) = (setparam!(p, key, value); p)

function Base.show(io::IO, p::Params)
    if !isopen(p)
        print(io, "Asmesh.Params(closed)")
        return
    end
    print(io, "Asmesh.Params(")
    print(io, join((string(n, " = ", getparam(p, n)) for n in paramnames()), ", "))
    print(io, ")")
end
