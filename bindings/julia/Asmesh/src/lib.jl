# Locating and loading libasmesh, calling into it, statuses and AsmeshError.

"""
    BINDING_API_MAJOR

Major version of the asmesh C API that this binding is written against.
Loading the package fails if the run-time library reports another major.
"""
const BINDING_API_MAJOR = 0

# Status codes of asmesh.h.
const ASM_OK = Int32(0)
const ASM_E_INVALID_ARGUMENT = Int32(-1)
const ASM_E_INVALID_MESH = Int32(-2)
const ASM_E_IO = Int32(-3)
const ASM_E_FORMAT = Int32(-4)
const ASM_E_OUT_OF_MEMORY = Int32(-5)
const ASM_E_CALLBACK = Int32(-6)
const ASM_E_NOT_CONVERGED = Int32(-7)
const ASM_E_UNSUPPORTED = Int32(-8)
const ASM_E_INTERNAL = Int32(-9)
const ASM_E_LIMIT = Int32(-10)
const ASM_E_NOT_FOUND = Int32(-11)

const _lib_handle = Ref{Ptr{Cvoid}}(C_NULL)
const _lib_path = Ref{String}("")
# Function pointers of every C function the binding uses, filled by
# __init__ and only read afterwards (safe from any thread). C_NULL marks a
# function that the loaded library lacks.
const _FPTRS = Dict{Symbol,Ptr{Cvoid}}()

"""
    library_path() -> String

Path of the libasmesh that the binding loaded.
"""
library_path() = _lib_path[]

function _locate_library()
    path = get(ENV, "ASMESH_LIBRARY", "")
    if !isempty(path)
        isfile(path) || error("Asmesh: ENV[\"ASMESH_LIBRARY\"] = \"$path\" is not a file")
        return path
    end
    name = Libdl.find_library(["libasmesh", "libasmesh.so.$(BINDING_API_MAJOR)"])
    isempty(name) && error("Asmesh: cannot find libasmesh. Set ENV[\"ASMESH_LIBRARY\"] " *
                           "to the path of libasmesh.so (e.g. build/libasmesh.so), or put " *
                           "its folder on LD_LIBRARY_PATH, before `using Asmesh`.")
    return name
end

# libasmesh throws and catches C++ exceptions internally (every failure
# becomes a status code at its boundary). In a Julia whose libunwind exports
# the C++ unwinder entry points and comes first in the process (Debian's
# julia packages), libstdc++'s throw finds libunwind's _Unwind_RaiseException,
# which cannot unwind the library's frames: the first failing call would
# abort the whole process. Refuse to load there, with the remedy.
function _check_unwinder()
    get(ENV, "ASMESH_SKIP_UNWIND_CHECK", "") == "1" && return nothing
    Sys.islinux() || return nothing
    p = ccall(:dlsym, Ptr{Cvoid}, (Ptr{Cvoid}, Cstring), C_NULL, "_Unwind_RaiseException")
    p == C_NULL && return nothing
    info = zeros(UInt, 4)   # Dl_info: dli_fname, dli_fbase, dli_sname, dli_saddr
    ccall(:dladdr, Cint, (Ptr{Cvoid}, Ptr{UInt}), p, info) == 0 && return nothing
    info[1] == 0 && return nothing
    file = unsafe_string(Ptr{UInt8}(info[1]))
    if startswith(basename(file), "libunwind")
        error("Asmesh: in this Julia process C++ exceptions are unwound by $file, " *
              "which cannot unwind libasmesh's frames (every failing asmesh call would " *
              "abort the process). Start julia with LD_PRELOAD=libgcc_s.so.1 (the " *
              "wrapper bin/julia-asmesh made by tools/julia-runtime.sh does), or set " *
              "ENV[\"ASMESH_SKIP_UNWIND_CHECK\"] = \"1\" to load anyway.")
    end
    return nothing
end

function _load_library()
    _check_unwinder()
    path = _locate_library()
    handle = Libdl.dlopen(path)
    _lib_handle[] = handle
    _lib_path[] = Libdl.dlpath(handle)
    empty!(_FPTRS)
    for c_name in Iterators.flatten((first.(WRAPPED), _INTERNAL))
        _FPTRS[c_name] = Libdl.dlsym_e(handle, c_name)
    end
    _FPTRS[:asm_version] == C_NULL &&
        error("Asmesh: $(_lib_path[]) has no asm_version(): not an asmesh library")
    v = version()
    v.major == BINDING_API_MAJOR ||
        error("Asmesh: $(_lib_path[]) is libasmesh $v, but this binding is written " *
              "for the C API major version $BINDING_API_MAJOR")
    return nothing
end

function _fptr(c_name::Symbol)
    p = get(_FPTRS, c_name, C_NULL)
    p == C_NULL && _missing_function(c_name)
    return p
end

@noinline function _missing_function(c_name::Symbol)
    haskey(_FPTRS, c_name) ||
        error("Asmesh: $c_name is not in Asmesh.WRAPPED or Asmesh._INTERNAL")
    throw(AsmeshError(ASM_E_UNSUPPORTED, :ASM_E_UNSUPPORTED,
                      "$c_name is not in $(_lib_path[]) (libasmesh $(version_string()))"))
end

"""
    @asmcall c_name RetType (ArgTypes...) args...

`ccall` of the C function `c_name` of the loaded libasmesh (its pointer is
looked up once at load time).
"""
macro asmcall(c_name, ret, argtypes, args...)
    c_name isa Symbol || error("@asmcall: the first argument is a bare C function name")
    return esc(:(ccall(Asmesh._fptr($(QuoteNode(c_name))), $ret, $argtypes, $(args...))))
end

"""
    AsmeshError(status::Int32, code::Symbol, message::String)

Thrown for every non-OK status of the C library. `code` is the status's name
(`:ASM_E_INVALID_MESH`, ...), `message` the library's `asm_last_error()`
text, e.g. `"asm_mesh_create: triangle 3 uses vertex 40, but there are only
12 vertices"` (element numbers in messages count from 0, as in C).
"""
struct AsmeshError <: Exception
    status::Int32
    code::Symbol
    message::String
end

function Base.showerror(io::IO, e::AsmeshError)
    print(io, "AsmeshError(", e.code, "): ", e.message)
end

"""
    status_string(status) -> String

Name of a status code: `"ASM_OK"`, `"ASM_E_FORMAT"`, ...
"""
status_string(status::Integer) =
    unsafe_string(@asmcall(asm_status_string, Cstring, (Int32,), status))

"""
    last_error() -> String

The C library's message for the last failure on the calling thread (`""` if
none). The binding puts it into every [`AsmeshError`](@ref); there is rarely a
need to call this.
"""
last_error() = unsafe_string(@asmcall(asm_last_error, Cstring, ()))

"""
    version() -> VersionNumber

Run-time version of the loaded library (from `asm_version()`).
"""
function version()
    v = @asmcall(asm_version, UInt32, ())
    return VersionNumber(v ÷ 10000, (v ÷ 100) % 100, v % 100)
end

"""
    version_string() -> String

Run-time version string `"MAJOR.MINOR.PATCH"`.
"""
version_string() = unsafe_string(@asmcall(asm_version_string, Cstring, ()))

@noinline _status_error(status::Int32) =
    AsmeshError(status, Symbol(status_string(status)), last_error())

# Checks a status returned by the C library: re-throws an exception that the
# log callback raised during the call, then throws AsmeshError if not OK.
@inline function _check(status::Int32)
    _rethrow_log_error()
    status == ASM_OK || throw(_status_error(status))
    return nothing
end

# ------------------------------------------------------------------ handles

"""
Abstract type of the binding's handle types (`Mesh`, `Params`, `Series`):
mutable structs holding the C pointer in `ptr` (C_NULL once closed).
"""
abstract type Handle end

Base.isopen(h::Handle) = h.ptr != C_NULL

# Passing a handle to ccall as Ptr{Cvoid} roots the Julia object during the
# call and refuses a closed handle.
Base.cconvert(::Type{Ptr{Cvoid}}, h::Handle) = h
function Base.unsafe_convert(::Type{Ptr{Cvoid}}, h::Handle)
    p = h.ptr
    p == C_NULL && _closed_error(h)
    return p
end

@noinline _closed_error(h::Handle) =
    throw(AsmeshError(ASM_E_INVALID_ARGUMENT, :ASM_E_INVALID_ARGUMENT,
                      "this Asmesh.$(nameof(typeof(h))) has been closed"))

"""
    close(h)

Frees the C object of a `Mesh`, `Params` or `Series` now rather than at
garbage collection. Idempotent; any later use of `h` throws an AsmeshError.
"""
function Base.close(h::Handle)
    p = h.ptr
    if p != C_NULL
        h.ptr = C_NULL
        _destroy(h, p)
    end
    return nothing
end

# Runs create(out::Ref{Ptr{Cvoid}}) -> status and wraps the new object. The
# object is owned (freed by the GC) before the status is checked, so that
# nothing leaks if the check throws (e.g. a log callback's exception).
function _new_handle(create, ::Type{T}) where {T<:Handle}
    out = Ref{Ptr{Cvoid}}(C_NULL)
    status = Int32(create(out))
    h = out[] == C_NULL ? nothing : T(out[], Val(:own))
    _check(status)
    h === nothing && throw(AsmeshError(ASM_E_INTERNAL, :ASM_E_INTERNAL,
                                       "the library returned ASM_OK but no $(nameof(T))"))
    return h
end

# `nothing` for optional handles (params, ...) means NULL: the defaults.
_opt(::Nothing) = C_NULL
_opt(h::Handle) = h

# 3-vector or nothing (NULL) for center arguments.
_center(::Nothing) = Ptr{Cdouble}(C_NULL)
function _center(c)
    length(c) == 3 || throw(DimensionMismatch("center must have 3 coordinates, got $(length(c))"))
    return Float64[c[1], c[2], c[3]]
end

# 1-based surface index (nothing = all surfaces) to the C API's int32.
_surface(::Nothing) = Int32(-1)
_surface(s::Integer) = s >= 1 ? Int32(s - 1) :
    throw(ArgumentError("surface index $s: surfaces are numbered from 1 (use nothing for all)"))
