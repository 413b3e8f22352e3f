# Tests of the Julia binding. Run as
#
#     ASMESH_LIBRARY=build/libasmesh.so \
#       julia --project=bindings/julia/Asmesh bindings/julia/Asmesh/test/runtests.jl
#
# (Pkg.test() would want the package registry.) Ends with a line
# "N passed, N failed" and exits non-zero if anything failed.

using Test
using Asmesh
using Libdl
import Test: record, finish

# ------------------------------------------------------------ counting ---

"Test set that counts results (nested sets add into their parent) and prints failures at once."
mutable struct CountingTestSet <: Test.AbstractTestSet
    description::String
    passed::Int
    failed::Int
    broken::Int
end
CountingTestSet(description::AbstractString; kwargs...) = CountingTestSet(description, 0, 0, 0)

record(ts::CountingTestSet, ::Test.Pass) = (ts.passed += 1; nothing)
record(ts::CountingTestSet, ::Test.Broken) = (ts.broken += 1; nothing)
function record(ts::CountingTestSet, r::Union{Test.Fail,Test.Error})
    ts.failed += 1
    println("--- FAILED in testset \"", ts.description, "\":")
    show(stdout, r)
    println()
    return nothing
end
function record(ts::CountingTestSet, child::CountingTestSet)
    ts.passed += child.passed
    ts.failed += child.failed
    ts.broken += child.broken
    return nothing
end
function finish(ts::CountingTestSet)
    if Test.get_testset_depth() > 0
        record(Test.get_testset(), ts)
    end
    return ts
end

# ------------------------------------------------------------- helpers ---

struct CallbackBoom <: Exception
    n::Int
end
struct LogBoom <: Exception end

"The AsmeshError thrown by f(), or nothing."
function asmesh_error(f)
    try
        f()
    catch err
        err isa AsmeshError && return err
        rethrow()
    end
    return nothing
end

"""
Whether f() throws an AsmeshError with `code` (or one of a tuple of codes)
whose message contains every string in `parts`.
"""
function throws_code(f, code, parts::AbstractString...)
    e = asmesh_error(f)
    e === nothing && (println("  (no AsmeshError thrown)"); return false)
    ok = e.code in (code isa Symbol ? (code,) : code) && all(p -> occursin(p, e.message), parts)
    ok || println("  (got ", e.code, ": \"", e.message, "\")")
    return ok
end

const HEADER = get(ENV, "ASMESH_HEADER",
                   joinpath(@__DIR__, "..", "..", "..", "..", "include", "asmesh", "asmesh.h"))

"Names of the ASM_API functions declared in the C header."
function header_functions(path)
    text = read(path, String)
    text = replace(text, r"/\*.*?\*/"s => " ")
    text = replace(text, r"//[^\n]*" => " ")
    text = join(filter(l -> !startswith(lstrip(l), "#"), split(text, '\n')), '\n')
    return Set(Symbol(m.captures[1]) for m in eachmatch(r"\bASM_API\b[^;{}]*?\b(asm_\w+)\s*\("s, text))
end


"The struct definitions of the header: name => [(field, Julia type), ...]."
function header_structs(path)
    text = replace(read(path, String), r"/\*.*?\*/"s => " ")
    defines = Dict(m.captures[1] => parse(Int, m.captures[2])
                   for m in eachmatch(r"#define\s+(ASM_\w+)\s+\(?(-?\d+)\)?", text))
    ctypes = Dict("size_t" => Csize_t, "int64_t" => Int64, "int32_t" => Int32, "double" => Float64)
    structs = Dict{String,Vector{Pair{Symbol,Type}}}()
    for m in eachmatch(r"typedef struct (\w+) \{([^}]*)\} (\w+);", text)
        fields = Pair{Symbol,Type}[]
        for f in eachmatch(r"(\w+)\s+(\w+)(?:\[(\w+)\])?;", m.captures[2])
            T = ctypes[f.captures[1]]
            if f.captures[3] !== nothing
                n = something(tryparse(Int, f.captures[3]), get(defines, f.captures[3], -1))
                T = NTuple{n,T}
            end
            push!(fields, Symbol(f.captures[2]) => T)
        end
        structs[m.captures[1]] = fields
    end
    return structs, defines
end


const README = joinpath(@__DIR__, "..", "README.md")

"The ```julia blocks of the README, each with the indented block after the next \"prints\"."
function readme_examples(path)
    text = read(path, String)
    examples = Tuple{String,String}[]
    for m in eachmatch(r"```julia\n(.*?)```\n(.*?)(?=```|\z)"s, text)
        p = match(r"prints\n\n((?:    [^\n]*\n)+)", m.captures[2])
        push!(examples, (m.captures[1], p === nothing ? "" : replace(p.captures[1], r"^    "m => "")))
    end
    return examples
end

"What `code` prints, run in a fresh module."
function printed_by(code)
    mod = Module()
    Core.eval(mod, :(using Asmesh))
    path = tempname()
    open(path, "w") do io
        redirect_stdout(io) do
            include_string(mod, code)
        end
    end
    text = read(path, String)
    rm(path)
    return text
end

"A function of the loaded libasmesh, looked up directly (raw C calls, not the binding)."
raw(name::Symbol) = Libdl.dlsym(Libdl.dlopen(Asmesh.library_path()), name)

"The bytes of an isbits value."
bytes(x) = collect(reinterpret(UInt8, [x]))

# A regular tetrahedron, outward-oriented, with 1-based triangles.
const TET_V = [1.0 1.0 -1.0 -1.0;
               1.0 -1.0 1.0 -1.0;
               1.0 -1.0 -1.0 1.0]
const TET_T = Int32[1 1 1 2;
                    2 3 4 4;
                    3 4 2 3]

function tetrahedron()
    m = Mesh(TET_V, TET_T)
    if volume(m) < 0   # (never: the library refuses inward orientation)
        error("bad test tetrahedron")
    end
    return m
end

# ---------------------------------------------------------------- tests ---

ts = @testset CountingTestSet "Asmesh" begin

@testset "every C API function is wrapped" begin
    declared = header_functions(HEADER)
    @test length(declared) >= 50
    wrapped = Set(first.(Asmesh.WRAPPED))
    unwrapped = Set(first.(Asmesh.DELIBERATELY_UNWRAPPED))
    missing_ = sort!(collect(setdiff(declared, union(wrapped, unwrapped))))
    isempty(missing_) || println("  not wrapped (add to Asmesh.WRAPPED or DELIBERATELY_UNWRAPPED): ", missing_)
    @test isempty(missing_)
    stale = sort!(collect(setdiff(union(wrapped, unwrapped), declared)))
    isempty(stale) || println("  listed but not in the header: ", stale)
    @test isempty(stale)
    @test isempty(intersect(wrapped, unwrapped))
    @test all(r -> length(last(r)) > 20, Asmesh.DELIBERATELY_UNWRAPPED)   # a reason is given
    for (c_name, jl_name) in Asmesh.WRAPPED
        @test isdefined(Asmesh, jl_name)
        @test Asmesh._FPTRS[c_name] != C_NULL   # the loaded library has it
    end
    # Each wrapper is exercised below (its name occurs in this file).
    source = read(@__FILE__, String)
    for jl_name in unique(last.(Asmesh.WRAPPED))
        used = occursin(Regex("(?<![A-Za-z0-9_])" * replace(string(jl_name), "!" => "\\!") *
                              "(?![A-Za-z0-9_!])"), source)
        used || println("  wrapper never used in runtests.jl: ", jl_name)
        @test used
    end
end

@testset "version and status" begin
    v = version()
    @test v isa VersionNumber
    @test v.major == BINDING_API_MAJOR
    @test version_string() == string(v)
    @test isfile(Asmesh.library_path())
    @test status_string(0) == "ASM_OK"
    @test status_string(Asmesh.ASM_E_INVALID_MESH) == "ASM_E_INVALID_MESH"
    @test status_string(-11) == "ASM_E_NOT_FOUND"
    @test !isempty(status_string(12345))
    e = asmesh_error(() -> create_sphere(-1))
    @test e isa AsmeshError
    @test e.status == Asmesh.ASM_E_INVALID_ARGUMENT
    @test e.code === :ASM_E_INVALID_ARGUMENT
    @test occursin("subdivisions", e.message)
    @test last_error() == e.message        # the thread's last error
    @test occursin("AsmeshError(ASM_E_INVALID_ARGUMENT)", sprint(showerror, e))
end

@testset "params" begin
    @test paramnames()[1:3] == [:alpha, :max_length, :epsilon]
    @test paramname(1) === :alpha
    @test paramname(9999) === nothing
    @test paramtype(:alpha) === Float64
    @test paramtype(:max_passes) === Int64
    @test paramtype(1) === Float64
    lo, hi = parambounds(:alpha)
    @test 0 < lo < 0.2 < hi
    @test getparam(nothing, :alpha) == 0.2          # the paper's default
    @test getparam(nothing, :max_passes) == 100

    p = Params(alpha = 0.1, max_passes = 50)
    @test getparam(p, :alpha) == 0.1
    @test p[:max_passes] === Int64(50)
    @test setparam!(p, :epsilon, 0.1) === p
    @test p[:epsilon] == 0.1
    p[:max_threads] = 2
    @test getparam(p, "max_threads") == 2
    @test getparam(p, 7) == 2                        # ASM_PARAM_MAX_THREADS
    @test occursin("alpha = 0.1", sprint(show, p))

    q = copy(p)
    setparam!(q, :alpha, 0.3)
    @test p[:alpha] == 0.1 && q[:alpha] == 0.3
    r = deepcopy(p)
    @test r[:alpha] == 0.1 && r.ptr != p.ptr

    # Bad values: AsmeshError naming the parameter and its bounds; p unchanged.
    @test throws_code(() -> setparam!(p, :alpha, -1.0), :ASM_E_INVALID_ARGUMENT, "alpha", "bounds")
    @test p[:alpha] == 0.1
    @test throws_code(() -> setparam!(p, :alpha, NaN), :ASM_E_INVALID_ARGUMENT, "alpha")
    @test throws_code(() -> setparam!(p, :max_passes, -5), :ASM_E_INVALID_ARGUMENT, "max_passes")
    @test throws_code(() -> setparam!(p, 999, 1.0), :ASM_E_INVALID_ARGUMENT, "999")
    @test throws_code(() -> parambounds(999), :ASM_E_INVALID_ARGUMENT)
    @test throws_code(() -> paramtype(0), :ASM_E_INVALID_ARGUMENT)
    @test_throws ArgumentError setparam!(p, :no_such_parameter, 1.0)
    @test_throws InexactError setparam!(p, :max_passes, 2.5)

    close(p)
    @test !isopen(p)
    close(p)                                         # idempotent
    @test throws_code(() -> getparam(p, :alpha), :ASM_E_INVALID_ARGUMENT, "closed")
    @test sprint(show, p) == "Asmesh.Params(closed)"
end

@testset "mesh from arrays, 1-based indices" begin
    m = tetrahedron()
    @test vertex_count(m) == 4
    @test triangle_count(m) == 4
    @test surface_count(m) == 1
    @test vertices(m) == TET_V
    @test triangles(m) == TET_T
    @test eltype(triangles(m)) === Int32
    @test surface_ids(m) == Int32[1, 1, 1, 1]
    @test volume(m) ≈ 8 / 3
    @test area(m) ≈ 4 * sqrt(3) / 4 * 8
    @test centroid(m) ≈ [0.0, 0.0, 0.0] atol = 1e-14
    @test occursin("4 vertices", sprint(show, m))

    # Any Real/Integer matrices are converted.
    m2 = Mesh(Float32.(TET_V), Int64.(TET_T))
    @test vertices(m2) == TET_V

    # Round trip of a generated mesh.
    s = create_sphere(2)
    t = triangles(s)
    @test minimum(t) == 1 && maximum(t) == vertex_count(s)
    s2 = Mesh(vertices(s), t)
    @test triangles(s2) == t
    @test volume(s2) ≈ volume(s)
end

@testset "invalid meshes throw AsmeshError naming the element" begin
    # Index out of range: vertex 5 (1-based) of 4; the library counts from 0.
    t = copy(TET_T)
    t[3, 2] = 5
    @test throws_code(() -> Mesh(TET_V, t), :ASM_E_INVALID_MESH, "triangle 1", "vertex 4")
    # Inward orientation (every triangle flipped).
    @test throws_code(() -> Mesh(TET_V, TET_T[[1, 3, 2], :]), :ASM_E_INVALID_MESH)
    # One triangle flipped.
    t = copy(TET_T)
    t[2, 4], t[3, 4] = t[3, 4], t[2, 4]
    @test throws_code(() -> Mesh(TET_V, t), :ASM_E_INVALID_MESH)
    # Not closed (a triangle missing).
    @test throws_code(() -> Mesh(TET_V, TET_T[:, 1:3]), :ASM_E_INVALID_MESH)
    # A non-finite coordinate names the vertex.
    v = copy(TET_V)
    v[2, 3] = NaN
    @test throws_code(() -> Mesh(v, TET_T), :ASM_E_INVALID_MESH, "vertex 2")
    # Index 0 in Julia's 1-based numbering is -1 for the library.
    t = copy(TET_T)
    t[1, 1] = 0
    @test throws_code(() -> Mesh(TET_V, t), :ASM_E_INVALID_MESH, "triangle 0")
    # Shapes are checked on the Julia side.
    @test_throws DimensionMismatch Mesh(permutedims(TET_V), TET_T)
    @test_throws DimensionMismatch Mesh(TET_V, permutedims(TET_T))
    @test_throws InexactError Mesh(TET_V, fill(typemax(Int64), 3, 4))
end

@testset "generators" begin
    for (k, n) in enumerate([12, 42, 162, 642])
        m = create_sphere(k - 1)
        @test vertex_count(m) == n
        @test triangle_count(m) == 2n - 4
    end
    s = create_sphere(4; radius = 2.0, center = [1.0, 2.0, 3.0])
    @test area(s) ≈ 4π * 4 rtol = 5e-3
    @test volume(s) ≈ 4π / 3 * 8 rtol = 5e-3
    @test centroid(s) ≈ [1.0, 2.0, 3.0] atol = 1e-12
    @test throws_code(() -> create_sphere(3; radius = -1.0), :ASM_E_INVALID_ARGUMENT, "radius")
    @test_throws DimensionMismatch create_sphere(1; center = [0.0, 0.0])

    e = create_ellipsoid(4, 1.0, 2.0, 0.5; center = (0.0, 0.0, 1.0))
    @test volume(e) ≈ 4π / 3 * 1.0 * 2.0 * 0.5 rtol = 5e-3
    @test centroid(e) ≈ [0.0, 0.0, 1.0] atol = 1e-12
    @test maximum(vertices(e)[2, :]) ≈ 2.0
    @test throws_code(() -> create_ellipsoid(2, 1.0, 0.0, 1.0), :ASM_E_INVALID_ARGUMENT)
end

@testset "star-shaped surfaces through a Julia callback" begin
    calls = Ref(0)
    radius(d) = (calls[] += 1; [1.0 + 0.25 * d[3, i]^2 for i in 1:size(d, 2)])
    m = create_star(radius, 3; center = [0.0, 0.0, 0.5])
    @test calls[] == 1                       # one call with all directions
    @test vertex_count(m) == 642
    z = vertices(m)[3, :]
    @test maximum(z) ≈ 0.5 + 1.25
    @test minimum(z) ≈ 0.5 - 1.25
    # pointwise = true: radius(x, y, z) per direction.
    m2 = create_star((x, y, z) -> 2.0, 2; pointwise = true)
    @test all(c -> isapprox(sqrt(sum(abs2, c)), 2.0), eachcol(vertices(m2)))
    # A do-block works as well.
    m3 = create_star(1) do d
        fill(0.5, size(d, 2))
    end
    @test area(m3) ≈ area(create_sphere(1; radius = 0.5))

    # Failing callbacks: the Julia exception is re-thrown as is, after the
    # C call returned; the library stays usable.
    @test_throws CallbackBoom create_star(d -> throw(CallbackBoom(7)), 2)
    e = try
        create_star(d -> throw(CallbackBoom(7)), 2)
    catch err
        err
    end
    @test e isa CallbackBoom && e.n == 7
    @test_throws DimensionMismatch create_star(d -> ones(3), 2)          # wrong count
    @test_throws MethodError create_star(d -> fill("x", size(d, 2)), 1)  # not numbers
    @test throws_code(() -> create_star(d -> fill(-1.0, size(d, 2)), 1), :ASM_E_INVALID_ARGUMENT)
    @test throws_code(() -> create_star(d -> fill(NaN, size(d, 2)), 1), :ASM_E_INVALID_ARGUMENT)
    @test vertex_count(create_star(d -> ones(size(d, 2)), 1)) == 42
end

@testset "copies, merges, surfaces, set_vertices!" begin
    a = create_sphere(2)
    field_add!(a, "c")
    metadata_set!(a, "time", "1.5")
    b = copy(a)
    @test b.ptr != a.ptr
    @test field_names(b) == ["c"] && metadata_get(b, "time") == "1.5"
    d = deepcopy(a)
    @test d.ptr != a.ptr && vertices(d) == vertices(a)
    close(a)
    @test vertex_count(b) == 162                 # copies are independent

    c = create_sphere(2; radius = 0.5, center = [3.0, 0.0, 0.0])
    m = merge(b, c)
    @test surface_count(m) == 2
    @test vertex_count(m) == 324
    ids = surface_ids(m)
    @test ids[1] == 1 && ids[end] == 2 && Set(ids) == Set(Int32[1, 2])
    @test area(m) ≈ area(m, 1) + area(m, 2)
    @test volume(m, 2) ≈ volume(c)
    @test centroid(m, 2) ≈ [3.0, 0.0, 0.0] atol = 1e-12
    @test throws_code(() -> area(m, 3), :ASM_E_INVALID_ARGUMENT, "surface 2")
    @test_throws ArgumentError volume(m, 0)
    @test occursin("2 surfaces", sprint(show, m))

    v = vertices(c)
    set_vertices!(c, 2 .* v)
    @test volume(c) ≈ 8 * volume(create_sphere(2; radius = 0.5, center = [3.0, 0.0, 0.0])) rtol = 1e-9
    bad = copy(v)
    bad[1, 5] = Inf
    @test throws_code(() -> set_vertices!(c, bad), (:ASM_E_INVALID_MESH, :ASM_E_INVALID_ARGUMENT), "vertex 4")
    @test vertices(c) == 2 .* v                  # unchanged after the failure
    @test throws_code(() -> set_vertices!(c, v[:, 1:10]), :ASM_E_INVALID_ARGUMENT)
end

@testset "fields" begin
    m = create_sphere(1)
    n = vertex_count(m)
    @test field_count(m) == 0
    @test field_add!(m, "strain") === m
    field_add!(m, "velocity"; components = 3)
    field_add!(m, "surfactant"; conserved = true)
    @test field_count(m) == 3
    @test field_names(m) == [field_name(m, i) for i in 1:3]
    @test Set(field_names(m)) == Set(["strain", "velocity", "surfactant"])
    @test field_components(m, "velocity") == 3
    @test field_components(m, "strain") == 1
    @test field_flags(m, "surfactant") == Asmesh.FIELD_CONSERVED
    @test field_flags(m, "strain") == 0
    @test field_get(m, "strain") == zeros(n)
    @test size(field_get(m, "velocity")) == (3, n)

    s = collect(1.0:n)
    field_set!(m, "strain", s)
    @test field_get(m, "strain") == s
    u = vertices(m) .* 0.5
    field_set!(m, "velocity", u)
    @test field_get(m, "velocity") == u
    field_set!(m, "velocity", vec(u))            # c·N values, vertex-major
    @test field_get(m, "velocity") == u
    field_set!(m, "strain", 1:n)                 # integers and ranges convert
    @test field_get(m, "strain") == s

    @test throws_code(() -> field_set!(m, "strain", ones(n + 1)), :ASM_E_INVALID_ARGUMENT, "strain")
    @test throws_code(() -> field_set!(m, "strain", fill(NaN, n)), :ASM_E_INVALID_ARGUMENT)
    @test throws_code(() -> field_get(m, "nope"), :ASM_E_NOT_FOUND, "nope")
    @test throws_code(() -> field_add!(m, "strain"), :ASM_E_INVALID_ARGUMENT, "exists")
    @test throws_code(() -> field_add!(m, "bad name"), :ASM_E_INVALID_ARGUMENT)
    @test throws_code(() -> field_add!(m, "asm_reserved"), :ASM_E_INVALID_ARGUMENT)
    @test throws_code(() -> field_add!(m, "wide"; components = 17), :ASM_E_INVALID_ARGUMENT, "components")
    @test throws_code(() -> field_name(m, 4), :ASM_E_INVALID_ARGUMENT, "index 3")
    @test_throws BoundsError field_name(m, 0)
    @test_throws ArgumentError field_add!(m, "nul\0byte")  # no embedded NULs in C strings

    @test field_remove!(m, "velocity") === m
    @test field_count(m) == 2
    @test throws_code(() -> field_remove!(m, "velocity"), :ASM_E_NOT_FOUND)
    @test occursin("fields", sprint(show, m))
end

@testset "metadata" begin
    m = create_sphere(0)
    @test metadata_count(m) == 0
    @test metadata_set!(m, "time", "0.25") === m
    metadata_set!(m, "author", "asmesh.jl ✓")    # UTF-8
    @test metadata_count(m) == 2
    @test metadata_get(m, "time") == "0.25"
    @test metadata_get(m, "author") == "asmesh.jl ✓"
    @test [metadata_key(m, i) for i in 1:2] == ["author", "time"]   # sorted by key
    @test metadata(m) == Dict("time" => "0.25", "author" => "asmesh.jl ✓")
    metadata_set!(m, "time", "0.5")
    @test metadata_get(m, "time") == "0.5"
    @test throws_code(() -> metadata_get(m, "missing"), :ASM_E_NOT_FOUND, "missing")
    @test metadata_get(m, "missing", nothing) === nothing
    @test metadata_get(m, "time", "x") == "0.5"
    @test throws_code(() -> metadata_key(m, 3), :ASM_E_INVALID_ARGUMENT)
    @test metadata_delete!(m, "time") === m
    @test metadata_count(m) == 1
    @test throws_code(() -> metadata_set!(m, "bad key!", "v"), :ASM_E_INVALID_ARGUMENT)
    @test throws_code(() -> metadata_set!(m, "big", "x"^70000), :ASM_E_INVALID_ARGUMENT)
end

@testset "log callback" begin
    messages = Tuple{Int32,String}[]
    set_log_callback((level, msg) -> push!(messages, (level, msg)); max_level = Asmesh.LOG_DEBUG)
    try
        asmesh_error(() -> create_sphere(-3))
        @test any(m -> m[1] == Asmesh.LOG_DEBUG && occursin("subdivisions", m[2]), messages)
        # Merging meshes whose fields differ logs a warning.
        empty!(messages)
        a = field_add!(create_sphere(1), "only_in_a")
        merge(a, create_sphere(1; center = [5.0, 0.0, 0.0]))
        @test any(m -> m[1] == Asmesh.LOG_WARNING && occursin("only_in_a", m[2]), messages)

        # max_level filters.
        set_log_callback((level, msg) -> push!(messages, (level, msg)); max_level = Asmesh.LOG_ERROR)
        empty!(messages)
        asmesh_error(() -> create_sphere(-3))
        @test isempty(messages)

        # An exception in the log callback is re-thrown when the call returns.
        set_log_callback((level, msg) -> throw(LogBoom()); max_level = Asmesh.LOG_DEBUG)
        @test_throws LogBoom create_sphere(-3)
        @test vertex_count(create_sphere(0)) == 12   # nothing pending afterwards
    finally
        set_log_callback(nothing)
    end
    empty!(messages)
    asmesh_error(() -> create_sphere(-3))
    @test isempty(messages)
end

@testset "I/O round trips" begin
    mktempdir() do dir
        m = create_sphere(2)
        field_add!(m, "strain")
        field_set!(m, "strain", vertices(m)[3, :])
        metadata_set!(m, "time", "2.5")
        v, t = vertices(m), triangles(m)

        for ext in ("obj", "off", "ply", "drc")
            path = joinpath(dir, "sphere." * ext)
            @test write_mesh(m, path) == path
            @test isfile(path)
            r = read_mesh(path)
            @test triangles(r) == t
            @test vertices(r) ≈ v
        end
        # Formats by name; PLY keeps fields; exact Draco keeps everything bit for bit.
        r = read_mesh(joinpath(dir, "sphere.ply"); format = :ply)
        @test field_get(r, "strain") ≈ field_get(m, "strain")
        r = read_mesh(joinpath(dir, "sphere.drc"); format = :draco)
        @test vertices(r) == v
        @test field_get(r, "strain") == field_get(m, "strain")
        @test metadata_get(r, "time") == "2.5"
        # Explicit format regardless of the extension, and ASCII PLY by parameter.
        path = joinpath(dir, "sphere.txt")
        write_mesh(m, path; format = :ply, params = Params(ply_ascii = 1))
        @test startswith(read(path, String), "ply\nformat ascii")
        @test triangles(read_mesh(path; format = :ply)) == t
        write_mesh(m, joinpath(dir, "int.obj"); format = 1)    # ASM_FORMAT_OBJ
        @test vertex_count(read_mesh(joinpath(dir, "int.obj"))) == 162
        # VTP is write-only.
        vtp = write_mesh(m, joinpath(dir, "sphere.vtp"))
        @test occursin("PolyData", read(vtp, String))
        @test occursin("strain", read(vtp, String))
        @test asmesh_error(() -> read_mesh(vtp)) isa AsmeshError

        # Errors: missing file, malformed file, bad format name.
        missing_path = joinpath(dir, "missing.obj")
        @test throws_code(() -> read_mesh(missing_path), :ASM_E_IO, missing_path)
        bad = joinpath(dir, "bad.obj")
        write(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 x\n")
        @test throws_code(() -> read_mesh(bad), :ASM_E_FORMAT, "bad.obj")
        open_mesh = joinpath(dir, "open.obj")
        write(open_mesh, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n")
        @test throws_code(() -> read_mesh(open_mesh), :ASM_E_INVALID_MESH)
        @test throws_code(() -> write_mesh(m, joinpath(dir, "no", "such", "dir.obj")), :ASM_E_IO)
        @test throws_code(() -> write_mesh(m, joinpath(dir, "x.unknown")),
                          (:ASM_E_INVALID_ARGUMENT, :ASM_E_UNSUPPORTED), "x.unknown")
        @test throws_code(() -> read_mesh(bad; format = 99), :ASM_E_INVALID_ARGUMENT, "format")
        @test_throws ArgumentError read_mesh(bad; format = :stl)
        # The node cap applies when reading.
        @test throws_code(() -> read_mesh(joinpath(dir, "sphere.ply"); params = Params(max_vertices = 100)),
                          :ASM_E_LIMIT)

        # Time series: frames and an always-complete .pvd.
        s = Series(dir, "run")
        for (k, time) in enumerate((0.0, 0.5, 1.0))
            set_vertices!(m, v .* (1 + 0.1k))
            @test write_frame(s, m, time) === s
        end
        @test isfile(joinpath(dir, "run_000000.vtp")) && isfile(joinpath(dir, "run_000002.vtp"))
        pvd = read(joinpath(dir, "run.pvd"), String)
        @test length(collect(eachmatch(r"<DataSet", pvd))) == 3
        @test throws_code(() -> write_frame(s, m, 0.25), :ASM_E_INVALID_ARGUMENT, "time")
        close(s)
        close(s)
        @test throws_code(() -> write_frame(s, m, 2.0), :ASM_E_INVALID_ARGUMENT, "closed")
        @test throws_code(() -> Series(joinpath(dir, "nope"), "run"), :ASM_E_IO, "nope")
        @test_throws ArgumentError deepcopy(Series(dir, "other"))
    end
end

@testset "in-memory Draco" begin
    m = create_sphere(3)
    field_add!(m, "u"; components = 3)
    field_set!(m, "u", vertices(m))
    metadata_set!(m, "name", "drop")
    bytes = encode(m)
    @test bytes isa Vector{UInt8} && !isempty(bytes)
    r = decode(bytes)
    @test vertices(r) == vertices(m)
    @test triangles(r) == triangles(m)
    @test field_get(r, "u") == vertices(m)
    @test metadata_get(r, "name") == "drop"
    # Quantized: smaller, vertices close, vertex order kept.
    small = encode(m; params = Params(draco_bits = 14, draco_speed = 0))
    @test length(small) < length(bytes)
    q = decode(small)
    @test vertex_count(q) == vertex_count(m)
    @test maximum(abs.(vertices(q) .- vertices(m))) < 1e-3
    @test decode(view(bytes, 1:length(bytes))) isa Mesh
    @test throws_code(() -> decode(UInt8[]), :ASM_E_FORMAT)
    @test asmesh_error(() -> decode(rand(UInt8, 100))) isa AsmeshError
    @test throws_code(() -> decode(bytes; params = Params(max_vertices = 10)), :ASM_E_LIMIT)
end

@testset "distinct handles on distinct threads" begin
    # (Meaningful with JULIA_NUM_THREADS > 1, as under CTest.)
    n = 8
    volumes = zeros(n)
    messages = fill("", n)
    Threads.@threads for i in 1:n
        m = create_sphere(3; radius = i)
        field_add!(m, "f")
        field_set!(m, "f", fill(Float64(i), vertex_count(m)))
        e = asmesh_error(() -> create_sphere(-i))   # the last error is per thread
        messages[i] = e === nothing ? "" : e.message
        volumes[i] = volume(m) / sum(field_get(m, "f")) * vertex_count(m) * i
    end
    @test all(i -> volumes[i] ≈ volume(create_sphere(3)) * i^3, 1:n)
    @test all(i -> occursin(string(-i), messages[i]), 1:n)
end

@testset "handles: close, finalizers" begin
    m = create_sphere(1)
    @test isopen(m)
    close(m)
    @test !isopen(m)
    close(m)                                           # idempotent
    @test throws_code(() -> vertex_count(m), :ASM_E_INVALID_ARGUMENT, "Mesh", "closed")
    @test throws_code(() -> vertices(m), :ASM_E_INVALID_ARGUMENT, "closed")
    @test throws_code(() -> merge(m, create_sphere(0)), :ASM_E_INVALID_ARGUMENT, "closed")
    @test sprint(show, m) == "Asmesh.Mesh(closed)"
    # Finalizers free what the program drops (run them all now).
    for i in 1:300
        x = create_sphere(2)
        field_add!(x, "f")
        i % 3 == 0 && close(x)
        Params(alpha = 0.3)
    end
    GC.gc(true)
    GC.gc(true)
    @test vertex_count(create_sphere(0)) == 12
end

@testset "report structs and constants mirror the header" begin
    structs, defines = header_structs(HEADER)
    @test length(structs) >= 3
    for (c_name, T) in ("asm_restructure_report" => RestructureReport, "asm_quality" => Quality,
                        "asm_step_report" => StepReport)
        fields = structs[c_name]
        @test collect(fieldnames(T)) == first.(fields)
        @test collect(fieldtypes(T)) == last.(fields)
        @test isbitstype(T)
        @test first(fields) == (:struct_size => Csize_t)
    end
    @test sizeof(Quality) == 8 * (11 + 16)
    @test fieldoffset(StepReport, 14) == 100     # reserved_ after the int32 restructure_converged
    @test Asmesh.VALENCE_BINS == defines["ASM_VALENCE_BINS"]
    @test Asmesh.MAX_LENGTH_SCALES == defines["ASM_MAX_LENGTH_SCALES"]
    for (name, v) in Asmesh.GEOMETRY
        @test defines["ASM_GEOMETRY_" * uppercase(string(name))] == v
    end
    @test length(Asmesh.GEOMETRY) == count(k -> startswith(k, "ASM_GEOMETRY_"), keys(defines))
    for (name, v) in Asmesh.FLOWS
        @test defines["ASM_FLOW_" * uppercase(string(name))] == v
    end
    @test length(Asmesh.FLOWS) == count(k -> startswith(k, "ASM_FLOW_"), keys(defines))
    # The new parameters come from the library by name.
    @test paramtype(:time_step_factor) === Float64
    @test paramtype(:normal_velocity) === Int64
    @test getparam(nothing, :bem_max_iterations) > 0
end

@testset "length scales, geometry, quality" begin
    m = create_sphere(2)
    n = vertex_count(m)
    calls = Ref(0)
    @test add_length_scale!(m) do xyz, normals, curvatures
        calls[] += 1
        @test size(xyz) == (3, n) && size(normals) == (3, n) && size(curvatures) == (2, n)
        [x[3] > 0 ? 0.05 : Inf for x in eachcol(xyz)]
    end === m
    l = geometry(m, :length_scale)
    @test calls[] == 1
    z = vertices(m)[3, :]
    @test all(l[z .> 0] .<= 0.05) && all(l[z .<= 0] .> 0.05)
    @test geometry_components(:normals) == 3
    @test geometry_components(:curvatures) == 2
    @test geometry_components(Asmesh.GEOMETRY[:gap]) == 1
    nrm = geometry(m, :normals)
    @test size(nrm) == (3, n)
    @test all(abs.(sum(nrm .* vertices(m); dims = 1) .- 1) .< 1e-2)
    @test all(abs.(geometry(m, :curvatures) .- 1) .< 0.1)
    @test all(isinf, geometry(m, :gap))
    @test geometry(m, 3) isa Vector{Float64}     # ASM_GEOMETRY_MEAN_CURVATURE
    q = quality(m)
    @test q isa Quality && calls[] == 2
    @test q.vertices == n && q.triangles == 2n - 4
    @test sum(q.valence) == n && q.valence[6] + q.valence[7] == n   # Nc = 5, 6
    @test 0 < q.min_angle_deg < q.max_angle_deg < 180
    # with_mesh = true: a read-only view of the mesh, valid during the call.
    field_add!(m, "h")
    field_set!(m, "h", fill(0.125, n))
    seen = Ref{Any}(nothing)
    clear_length_scales!(m)
    add_length_scale!(m; with_mesh = true) do view, xyz, normals, curvatures
        seen[] = view
        @test vertex_count(view) == size(xyz, 2) && field_names(view) == ["h"]
        field_get(view, "h")
    end
    l = geometry(m, :length_scale)
    @test all(0 .< l .<= 0.125)
    @test seen[] isa MeshView && !isopen(seen[])
    @test throws_code(() -> vertex_count(seen[]), :ASM_E_INVALID_ARGUMENT, "closed")
    @test_throws MethodError field_set!(seen[], "h", zeros(n))   # read-only
    @test clear_length_scales!(m) === m
    @test isempty(m.length_scales)
    @test all(geometry(m, :length_scale) .> 0.125)
end

@testset "restructure!: errors and callbacks" begin
    m = create_sphere(2)
    v, t = vertices(m), triangles(m)
    unchanged() = vertices(m) == v && triangles(m) == t
    @test throws_code(() -> geometry_components(99), :ASM_E_INVALID_ARGUMENT)
    @test throws_code(() -> geometry(m, 99), :ASM_E_INVALID_ARGUMENT)
    @test_throws ArgumentError geometry(m, :no_such_quantity)
    @test throws_code(() -> restructure!(m; params = Params(max_vertices = 20)), :ASM_E_LIMIT)
    @test unchanged()
    @test throws_code(() -> setparam!(Params(), :time_step_factor, -1.0), :ASM_E_INVALID_ARGUMENT,
                      "time_step_factor")
    # An exception in the length-scale function: re-thrown as is, mesh unchanged.
    add_length_scale!((xyz, nrm, k) -> throw(CallbackBoom(3)), m)
    e = try
        restructure!(m; params = Params(alpha = 0.3))
    catch err
        err
    end
    @test e isa CallbackBoom && e.n == 3
    @test unchanged()
    @test_throws CallbackBoom geometry(m, :length_scale)
    @test_throws CallbackBoom quality(m)
    @test geometry(m, :mean_curvature) isa Vector   # needs no length scale
    clear_length_scales!(m)
    # Bad lengths are the library's check: ASM_E_CALLBACK naming the vertex.
    add_length_scale!((xyz, nrm, k) -> [i == 8 ? -1.0 : Inf for i in 1:size(xyz, 2)], m)
    @test throws_code(() -> restructure!(m), :ASM_E_CALLBACK, "7")
    @test unchanged()
    clear_length_scales!(m)
    add_length_scale!((xyz, nrm, k) -> fill(NaN, size(xyz, 2)), m)
    @test throws_code(() -> restructure!(m), :ASM_E_CALLBACK)
    clear_length_scales!(m)
    add_length_scale!((xyz, nrm, k) -> ones(3), m)               # wrong count
    @test_throws DimensionMismatch restructure!(m)
    clear_length_scales!(m)
    for i in 1:Asmesh.MAX_LENGTH_SCALES
        add_length_scale!((xyz, nrm, k) -> fill(Inf, size(xyz, 2)), m)
    end
    @test throws_code(() -> add_length_scale!((xyz, nrm, k) -> 1.0, m), :ASM_E_LIMIT)
    @test length(m.length_scales) == Asmesh.MAX_LENGTH_SCALES
    clear_length_scales!(m)
    @test unchanged()
    r = restructure!(m; params = Params(alpha = 0.3))          # nothing left pending
    @test r isa RestructureReport && r.nodes_out == vertex_count(m)
end

@testset "copies and merges keep the length-scale functions alive" begin
    calls = Ref(0)
    function make()
        a = create_sphere(1)
        scale = fill(0.2, vertex_count(a))   # captured by the function only
        add_length_scale!(a) do xyz, nrm, k
            calls[] += 1
            scale[1:size(xyz, 2)]
        end
        return copy(a), merge(a, create_sphere(1; center = [4.0, 0.0, 0.0]))
    end
    b, c = make()                  # a is garbage now
    GC.gc(true)
    GC.gc(true)
    @test length(b.length_scales) == 1 && length(c.length_scales) == 1
    @test all(geometry(b, :length_scale) .<= 0.2)
    @test calls[] == 1
    @test surface_count(c) == 2
    @test_throws BoundsError geometry(c, :length_scale)   # the function sees c's 84 nodes
    @test calls[] == 2
    close(b)
    @test isempty(b.length_scales)
    m = create_sphere(1)
    for i in 1:5
        add_length_scale!((xyz, nrm, k) -> fill(Inf, size(xyz, 2)), m)
    end
    @test throws_code(() -> merge(m, m), :ASM_E_LIMIT)    # 10 > MAX_LENGTH_SCALES
end

@testset "restructure! matches the C API bit for bit" begin
    p = Params(alpha = 0.3, max_threads = 1)
    m = create_sphere(3)
    r = restructure!(m; params = p)
    # The same calls through the raw C symbols.
    out = Ref{Ptr{Cvoid}}(C_NULL)
    @test ccall(raw(:asm_mesh_create_sphere), Int32, (Ptr{Ptr{Cvoid}}, Int32, Float64, Ptr{Float64}),
                out, 3, 1.0, C_NULL) == 0
    cm = out[]
    cp = Ref{Ptr{Cvoid}}(C_NULL)
    @test ccall(raw(:asm_params_create), Int32, (Ptr{Ptr{Cvoid}},), cp) == 0
    @test ccall(raw(:asm_params_set_double), Int32, (Ptr{Cvoid}, Int32, Float64), cp[], 1, 0.3) == 0
    @test ccall(raw(:asm_params_set_int), Int32, (Ptr{Cvoid}, Int32, Int64), cp[], 7, 1) == 0
    buf = zeros(UInt8, 256)
    buf[1:8] = reinterpret(UInt8, [UInt64(sizeof(RestructureReport))])
    @test ccall(raw(:asm_restructure), Int32, (Ptr{Cvoid}, Ptr{Cvoid}, Ptr{UInt8}), cm, cp[], buf) == 0
    nv = Ref{Csize_t}(0)
    @test ccall(raw(:asm_mesh_vertex_count), Int32, (Ptr{Csize_t}, Ptr{Cvoid}), nv, cm) == 0
    xyz = Matrix{Float64}(undef, 3, nv[])
    @test ccall(raw(:asm_mesh_get_vertices), Int32, (Ptr{Float64}, Csize_t, Ptr{Cvoid}), xyz, nv[], cm) == 0
    ccall(raw(:asm_params_destroy), Cvoid, (Ptr{Cvoid},), cp[])
    ccall(raw(:asm_mesh_destroy), Cvoid, (Ptr{Cvoid},), cm)
    @test vertex_count(m) == nv[]
    @test reinterpret(UInt64, vec(vertices(m))) == reinterpret(UInt64, vec(xyz))
    # The report: the same bytes as C wrote, but for the wall-clock seconds.
    i = findfirst(==(:seconds), fieldnames(RestructureReport))
    k = Int(fieldoffset(RestructureReport, i))
    n = sizeof(RestructureReport)
    @test bytes(r)[1:k] == buf[1:k]
    @test bytes(r)[k+9:n] == buf[k+9:n]
    @test all(iszero, buf[sizeof(RestructureReport)+1:end])   # C wrote no more than struct_size
    @test r.nodes_in == 642 && r.nodes_out == nv[] < 642 && r.passes >= 1
end

@testset "flows and velocity sources" begin
    @test flow_gradient(:shear) == [0.0 1.0 0.0; 0.0 0.0 0.0; 0.0 0.0 0.0]
    @test flow_gradient(:planar_extension) == [1.0 0.0 0.0; 0.0 -1.0 0.0; 0.0 0.0 0.0]
    @test flow_gradient(2) == [-0.5 0.0 0.0; 0.0 -0.5 0.0; 0.0 0.0 1.0]   # axisymmetric strain
    @test flow_gradient(:none) == zeros(3, 3)
    @test throws_code(() -> flow_gradient(42), :ASM_E_INVALID_ARGUMENT)
    @test_throws ArgumentError flow_gradient(:swirl)
    m = create_sphere(1)
    x = vertices(m)
    lin = linear_velocity(:shear; u0 = [0.5, -1.0, 2.0])
    @test velocities(m, lin) == [0.5 .+ x[2, :]'; fill(-1.0, 1, 42); fill(2.0, 1, 42)]
    G = [0.0 0.0 3.0; 0.0 0.0 0.0; 0.0 0.0 0.0]     # u = 3 z e_x: rows of G are du_i
    @test velocities(m, linear_velocity(G)) == [3 .* x[3, :]'; zeros(2, 42)]
    times = Float64[]
    cb = callback_velocity((p, t) -> (push!(times, t); p .* 2))
    @test set_mesh_time!(m, 1.25) === m
    @test mesh_time(m) == 1.25
    @test velocities(m, cb) == 2 .* x
    @test times == [1.25]
    @test mesh_time(copy(m)) == 1.25
    d = drops_velocity(:shear; capillary_number = 0.1, viscosity_ratio = 2.0)
    @test d isa Velocity && isopen(d)
    close(d)
    close(d)
    @test throws_code(() -> velocities(m, d), :ASM_E_INVALID_ARGUMENT, "closed")
    @test_throws ArgumentError deepcopy(lin)
    @test drops_velocity(; capillary_number = 0.0) isa Velocity   # relaxation, no imposed flow
end

@testset "step!: errors and callbacks" begin
    m = create_sphere(2)
    v, t = vertices(m), triangles(m)
    unchanged() = vertices(m) == v && triangles(m) == t && mesh_time(m) == 0.0
    @test throws_code(() -> drops_velocity(:shear; capillary_number = 0.1, viscosity_ratio = -1.0),
                      :ASM_E_INVALID_ARGUMENT)
    @test throws_code(() -> linear_velocity([NaN 0 0; 0 0 0; 0 0 0]), :ASM_E_INVALID_ARGUMENT)
    @test_throws DimensionMismatch linear_velocity(zeros(2, 2))
    @test throws_code(() -> set_mesh_time!(m, Inf), :ASM_E_INVALID_ARGUMENT)
    calm = linear_velocity(:none)
    @test throws_code(() -> step!(m, calm, -0.1), :ASM_E_INVALID_ARGUMENT)
    @test unchanged()
    # An exception in the velocity function: re-thrown as is, mesh unchanged.
    boom = callback_velocity((p, t) -> throw(CallbackBoom(11)))
    e = try
        step!(m, boom, 0.01)
    catch err
        err
    end
    @test e isa CallbackBoom && e.n == 11
    @test unchanged()
    @test_throws CallbackBoom velocities(m, boom)
    @test_throws DimensionMismatch step!(m, callback_velocity((p, t) -> zeros(3)), 0.01)
    @test throws_code(() -> step!(m, callback_velocity((p, t) -> fill(NaN, size(p))), 0.01),
                      :ASM_E_CALLBACK)
    @test unchanged()
    # A throwing length scale fails a step the same way.
    add_length_scale!((xyz, nrm, k) -> throw(CallbackBoom(12)), m)
    @test_throws CallbackBoom step!(m, calm, 0.01)
    @test unchanged()
    clear_length_scales!(m)
    @test step!(m, calm, 0.01).steps == 1      # nothing left pending
end

@testset "step! and advance! move a drop" begin
    m = create_sphere(2)
    right = callback_velocity((p, t) -> repeat([1.0, 0.0, 0.0], 1, size(p, 2)))
    r = step!(m, right, 0.1)
    @test r isa StepReport && r.steps == 1 && r.dt == 0.1
    @test r.time ≈ 0.1 && mesh_time(m) == r.time
    @test r.vertices == vertex_count(m)
    @test centroid(m)[1] ≈ 0.1 atol = 1e-3
    @test r.volume ≈ volume(m)
    r = advance!(m, right, 0.3)
    @test r.steps >= 1 && mesh_time(m) == 0.3
    @test centroid(m)[1] ≈ 0.3 atol = 1e-2
    @test throws_code(() -> advance!(m, right, 10.0; max_steps = 2,
                                     params = Params(time_step_factor = 1e-3)), :ASM_E_LIMIT)
    @test 0.3 < mesh_time(m) < 10
end

@testset "step! of a drop matches the C API bit for bit" begin
    m = create_sphere(2)
    d = drops_velocity(:shear; capillary_number = 0.1, viscosity_ratio = 1.0)
    r = step!(m, d, 0.01; params = Params(max_threads = 1))
    # The same calls through the raw C symbols.
    out = Ref{Ptr{Cvoid}}(C_NULL)
    @test ccall(raw(:asm_mesh_create_sphere), Int32, (Ptr{Ptr{Cvoid}}, Int32, Float64, Ptr{Float64}),
                out, 2, 1.0, C_NULL) == 0
    cm = out[]
    cp = Ref{Ptr{Cvoid}}(C_NULL)
    @test ccall(raw(:asm_params_create), Int32, (Ptr{Ptr{Cvoid}},), cp) == 0
    @test ccall(raw(:asm_params_set_int), Int32, (Ptr{Cvoid}, Int32, Int64), cp[], 7, 1) == 0
    g = zeros(9)
    @test ccall(raw(:asm_flow_gradient), Int32, (Ptr{Float64}, Int32), g, 1) == 0
    cv = Ref{Ptr{Cvoid}}(C_NULL)
    @test ccall(raw(:asm_velocity_create_drops), Int32, (Ptr{Ptr{Cvoid}}, Ptr{Float64}, Float64, Float64),
                cv, g, 0.1, 1.0) == 0
    buf = zeros(UInt8, 256)
    buf[1:8] = reinterpret(UInt8, [UInt64(sizeof(StepReport))])
    @test ccall(raw(:asm_step), Int32, (Ptr{Cvoid}, Ptr{Cvoid}, Ptr{Cvoid}, Float64, Ptr{UInt8}),
                cm, cp[], cv[], 0.01, buf) == 0
    nv = Ref{Csize_t}(0)
    @test ccall(raw(:asm_mesh_vertex_count), Int32, (Ptr{Csize_t}, Ptr{Cvoid}), nv, cm) == 0
    xyz = Matrix{Float64}(undef, 3, nv[])
    @test ccall(raw(:asm_mesh_get_vertices), Int32, (Ptr{Float64}, Csize_t, Ptr{Cvoid}), xyz, nv[], cm) == 0
    t = Ref(0.0)
    @test ccall(raw(:asm_mesh_time), Int32, (Ptr{Float64}, Ptr{Cvoid}), t, cm) == 0
    ccall(raw(:asm_velocity_destroy), Cvoid, (Ptr{Cvoid},), cv[])
    ccall(raw(:asm_params_destroy), Cvoid, (Ptr{Cvoid},), cp[])
    ccall(raw(:asm_mesh_destroy), Cvoid, (Ptr{Cvoid},), cm)
    @test vertex_count(m) == nv[]
    @test reinterpret(UInt64, vec(vertices(m))) == reinterpret(UInt64, vec(xyz))
    @test mesh_time(m) === t[] && r.time == 0.01
    k = fieldoffset(StepReport, fieldcount(StepReport) - 1)   # up to the two timings
    @test bytes(r)[1:k] == buf[1:k]
    @test r.max_speed > 0 && r.steps == 1
end

@testset "the README's examples run as shown" begin
    examples = readme_examples(README)
    @test length(examples) >= 2
    for (i, (code, shown)) in enumerate(examples)
        @test !isempty(shown)
        out = printed_by(code)
        if i == 1
            @test out == shown          # the basics: exactly
        else
            # Node counts and passes depend on the remesher's details.
            mask(t) = replace(t, r"[0-9]+" => "#")
            @test mask(out) == mask(shown)
            mask(out) == mask(shown) || println("  README example $i printed:\n", out)
        end
    end
end

end # top-level testset

println(ts.passed, " passed, ", ts.failed, " failed")
exit(ts.failed == 0 && ts.passed > 0 ? 0 : 1)
