# Callbacks from C into Julia.
#
# No closures go through @cfunction (closure cfunctions need a newer Julia
# and are unsupported on some CPUs): each callback kind has one top-level
# trampoline function, and the Julia function to call travels in a
# CallbackContext whose address is the C API's `void *user_data`. The
# context is kept alive with GC.@preserve for the length of the C call (or,
# for the process-wide log callback, by a global reference).
#
# A trampoline never lets an exception unwind into C: it catches it, stores
# it in the context and returns non-zero, so the library aborts the
# operation cleanly (ASM_E_CALLBACK, handle unchanged); the wrapper then
# re-throws the stored exception once the C call has returned.
#
# Callbacks that live beyond one C call (the length scales a mesh holds, the
# function of a velocity source) keep their context in the Julia object that
# owns the C registration (`Mesh.length_scales`, `Velocity.ctx`), and their
# trampolines use `_guarded_shared`: the exception goes to task-local
# storage (a context may be shared by copies of a mesh used on other
# threads), and `_check_callbacks` re-throws it after the C call.
#
# Adding a callback-taking wrapper: a top-level trampoline whose body runs
# inside `_guarded(ud) do f ... end` (see `_radius_trampoline`) and the call
# inside `_with_context(f) do ud ... end` with `@cfunction(trampoline, Cint,
# (...))` (see `create_star`); or, for a registration that outlives the
# call, `_guarded_shared` and `_check_callbacks` (see `add_length_scale!`).

"""
    CallbackContext(fn)

What a trampoline receives as `user_data`: the Julia function to call and,
after a failure, the exception it threw (and its backtrace).
"""
mutable struct CallbackContext
    fn::Any
    error::Any
    backtrace::Any
    CallbackContext(fn) = new(fn, nothing, nothing)
end

# Runs body(fn) for the context behind `ud`; returns 0, or 1 after storing
# the exception that body threw. For use inside trampolines only.
@inline function _guarded(body, ud::Ptr{Cvoid})::Cint
    ctx = unsafe_pointer_to_objref(ud)::CallbackContext
    try
        body(ctx.fn)
        return Cint(0)
    catch err
        if ctx.error === nothing
            ctx.error = err
            ctx.backtrace = catch_backtrace()
        end
        return Cint(1)
    end
end

# Calls ccall_body(user_data) with a new context for fn; re-throws the
# callback's exception if there was one, else returns the C call's status
# (for the caller to _check, or to hand to _new_handle).
function _with_context(ccall_body, fn)
    ctx = CallbackContext(fn)
    status = GC.@preserve ctx ccall_body(pointer_from_objref(ctx))
    err = ctx.error
    err === nothing || throw(err)
    return Int32(status)
end

const _PENDING_KEY = :asmesh_callback_exception

# As _guarded, for contexts that outlive one C call: the (first) exception
# is kept in the calling task's local storage, not in the shared context.
@inline function _guarded_shared(body, ud::Ptr{Cvoid})::Cint
    ctx = unsafe_pointer_to_objref(ud)::CallbackContext
    try
        body(ctx.fn)
        return Cint(0)
    catch err
        tls = task_local_storage()
        haskey(tls, _PENDING_KEY) || (tls[_PENDING_KEY] = err)
        return Cint(1)
    end
end

# Status of a C call that may have run shared callbacks: re-throws the
# exception one of them raised during the call, then checks as _check.
function _check_callbacks(status::Int32)
    tls = task_local_storage()
    if haskey(tls, _PENDING_KEY)
        err = pop!(tls, _PENDING_KEY)
        # The callback's exception is the one to report; one the log
        # callback raised during the same call is dropped with it.
        log = _LOG_CTX[]
        log === nothing || (log.error = nothing)
        throw(err)
    end
    return _check(status)
end

# ------------------------------------------------------------ radius (star)

# asm_radius_fn: int (*)(double *out_r, const double *dirs, size_t n, void *)
function _radius_trampoline(out_r::Ptr{Cdouble}, dirs::Ptr{Cdouble}, n::Csize_t,
                            ud::Ptr{Cvoid})::Cint
    return _guarded(ud) do f
        count = Int(n)
        d = copy(unsafe_wrap(Array, dirs, (3, count)))
        r = f(d)
        length(r) == count || throw(DimensionMismatch(
            "the radius function returned $(length(r)) values for $count directions"))
        out = unsafe_wrap(Array, out_r, count)
        i = 0
        for x in r
            i += 1
            out[i] = Float64(x)
        end
    end
end

# Radius function called once per direction as f(x, y, z).
struct _Pointwise{F}
    f::F
end
(p::_Pointwise)(d::Matrix{Float64}) = [p.f(d[1, i], d[2, i], d[3, i]) for i in 1:size(d, 2)]

# --------------------------------------------------------------------- log

"""
    LOG_ERROR, LOG_WARNING, LOG_INFO, LOG_DEBUG

Log levels of [`set_log_callback`](@ref) (`ASM_LOG_*` of the C API).
"""
const LOG_ERROR = Int32(0)
const LOG_WARNING = Int32(1)
const LOG_INFO = Int32(2)
const LOG_DEBUG = Int32(3)

# The installed log context, rooted here while the library may call it; the
# previous one stays rooted too, for a message that a second thread may be
# delivering while the callback is replaced.
const _LOG_CTX = Ref{Any}(nothing)
const _LOG_CTX_PREVIOUS = Ref{Any}(nothing)

# asm_log_fn: void (*)(int32_t level, const char *message, void *user_data)
function _log_trampoline(level::Int32, message::Cstring, ud::Ptr{Cvoid})::Cvoid
    _guarded(ud) do f
        f(level, message == C_NULL ? "" : unsafe_string(message))
    end
    return nothing
end

"""
    set_log_callback(f; max_level = LOG_INFO)
    set_log_callback(nothing)

Installs a process-wide receiver of the library's diagnostics: `f(level::Int32,
message::String)` is called, on the thread that called the library, for each
message up to `max_level` (`LOG_ERROR` < `LOG_WARNING` < `LOG_INFO` <
`LOG_DEBUG`; every failure is logged at `LOG_DEBUG`). `nothing` removes it.

The C log callback cannot abort the library call: if `f` throws, its (first)
exception is re-thrown by the binding when that asmesh call returns.
"""
function set_log_callback(f; max_level::Integer = LOG_INFO)
    if f === nothing
        @asmcall(asm_set_log_callback, Cvoid, (Ptr{Cvoid}, Int32, Ptr{Cvoid}),
                 C_NULL, Int32(max_level), C_NULL)
        _LOG_CTX_PREVIOUS[] = _LOG_CTX[]
        _LOG_CTX[] = nothing
    else
        ctx = CallbackContext(f)
        _LOG_CTX_PREVIOUS[] = _LOG_CTX[]
        _LOG_CTX[] = ctx
        cb = @cfunction(_log_trampoline, Cvoid, (Int32, Cstring, Ptr{Cvoid}))
        @asmcall(asm_set_log_callback, Cvoid, (Ptr{Cvoid}, Int32, Ptr{Cvoid}),
                 cb, Int32(max_level), pointer_from_objref(ctx))
    end
    return nothing
end

@inline function _rethrow_log_error()
    ctx = _LOG_CTX[]
    ctx === nothing && return nothing
    _rethrow_log_error(ctx::CallbackContext)
end

@inline function _rethrow_log_error(ctx::CallbackContext)
    err = ctx.error
    if err !== nothing
        ctx.error = nothing
        ctx.backtrace = nothing
        throw(err)
    end
    return nothing
end
