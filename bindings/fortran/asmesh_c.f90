! asmesh_c — raw ISO_C_BINDING interfaces to the asmesh C API.
!
! One bind(C) interface per function of include/asmesh/asmesh.h, with the
! C name, and one named constant per ASM_* macro with its value. Nothing here
! converts anything: indices are 0-based, strings must be NUL-terminated
! (trim(s)//c_null_char), handles are type(c_ptr). Most programs use the
! module `asmesh` instead, which re-exports everything below and adds the
! handle types, 1-based indices, string conversion and error handling.
!
! Mapping rules (so that a new C function is a few lines here):
!   T *out (single output, T scalar)     -> T, intent(inout) :: out
!       (inout, not out: a failed call leaves outputs as they were, and
!       with intent(out) the compiler may drop the caller's initial value)
!   asm_xxx **out                        -> type(c_ptr), intent(inout) :: out
!   const char **out                     -> type(c_ptr), intent(inout) :: out
!   asm_xxx * / const asm_xxx * (handle) -> type(c_ptr), value
!   const double *xyz (array)            -> real(c_double), intent(in) :: xyz(*)
!   const double *center (may be NULL)   -> real(c_double), intent(in), optional :: center(3)
!   const char *s                        -> character(kind=c_char), intent(in) :: s(*)
!   const char *s (may be NULL)          -> ... , optional
!   int32_t / int64_t / size_t / double  -> integer(c_int32_t) / integer(c_int64_t) /
!                                           integer(c_size_t) / real(c_double), value
!   function pointer                     -> type(c_funptr), value (c_funloc of a
!                                           procedure with the abstract interface below)
!   uint32_t                             -> integer(c_int32_t) (values < 2**31)
!   const char * result                  -> type(c_ptr) result
!   struct asm_xxx_report * (may be NULL)-> type(asm_xxx_report), intent(inout), optional
!                                           (a bind(C) derived type mirroring the struct)
!
! The CTest test fortran.header_sync checks that every function and every
! ASM_* integer macro of the header is declared here, with the same value.
module asmesh_c
  use, intrinsic :: iso_c_binding, only: c_int, c_int8_t, c_int32_t, c_int64_t, &
                                         c_size_t, c_double, c_char, c_ptr, c_funptr, &
                                         c_null_char, c_null_ptr, c_null_funptr, &
                                         c_loc, c_funloc, c_f_pointer, c_associated
  implicit none
  public

  ! ---------------------------------------------------------- status codes ---
  integer(c_int32_t), parameter :: ASM_OK = 0
  integer(c_int32_t), parameter :: ASM_E_INVALID_ARGUMENT = -1
  integer(c_int32_t), parameter :: ASM_E_INVALID_MESH = -2
  integer(c_int32_t), parameter :: ASM_E_IO = -3
  integer(c_int32_t), parameter :: ASM_E_FORMAT = -4
  integer(c_int32_t), parameter :: ASM_E_OUT_OF_MEMORY = -5
  integer(c_int32_t), parameter :: ASM_E_CALLBACK = -6
  integer(c_int32_t), parameter :: ASM_E_NOT_CONVERGED = -7
  integer(c_int32_t), parameter :: ASM_E_UNSUPPORTED = -8
  integer(c_int32_t), parameter :: ASM_E_INTERNAL = -9
  integer(c_int32_t), parameter :: ASM_E_LIMIT = -10
  integer(c_int32_t), parameter :: ASM_E_NOT_FOUND = -11

  ! ------------------------------------------------------------ log levels ---
  integer(c_int32_t), parameter :: ASM_LOG_ERROR = 0
  integer(c_int32_t), parameter :: ASM_LOG_WARNING = 1
  integer(c_int32_t), parameter :: ASM_LOG_INFO = 2
  integer(c_int32_t), parameter :: ASM_LOG_DEBUG = 3

  ! ------------------------------------------------------------ parameters ---
  integer(c_int32_t), parameter :: ASM_PARAM_ALPHA = 1
  integer(c_int32_t), parameter :: ASM_PARAM_MAX_LENGTH = 2
  integer(c_int32_t), parameter :: ASM_PARAM_EPSILON = 3
  integer(c_int32_t), parameter :: ASM_PARAM_RELAX_STEP = 4
  integer(c_int32_t), parameter :: ASM_PARAM_GAP_COEFFICIENT = 5
  integer(c_int32_t), parameter :: ASM_PARAM_MAX_PASSES = 6
  integer(c_int32_t), parameter :: ASM_PARAM_MAX_THREADS = 7
  integer(c_int32_t), parameter :: ASM_PARAM_MAX_VERTICES = 8
  integer(c_int32_t), parameter :: ASM_PARAM_DRACO_BITS = 9
  integer(c_int32_t), parameter :: ASM_PARAM_DRACO_SPEED = 10
  integer(c_int32_t), parameter :: ASM_PARAM_PLY_ASCII = 11
  integer(c_int32_t), parameter :: ASM_PARAM_TIME_STEP_FACTOR = 12
  integer(c_int32_t), parameter :: ASM_PARAM_BEM_TOLERANCE = 13
  integer(c_int32_t), parameter :: ASM_PARAM_BEM_MAX_ITERATIONS = 14
  integer(c_int32_t), parameter :: ASM_PARAM_NORMAL_VELOCITY = 15
  integer(c_int32_t), parameter :: ASM_PARAM_FEATURES = 16
  integer(c_int32_t), parameter :: ASM_PARAM_VALENCE_BAND = 17
  integer(c_int32_t), parameter :: ASM_PARAM_COUNT_ = 18
  integer(c_int32_t), parameter :: ASM_PARAM_TYPE_DOUBLE = 1
  integer(c_int32_t), parameter :: ASM_PARAM_TYPE_INT = 2

  ! ---------------------------------------------------- surfaces, fields ---
  integer(c_int32_t), parameter :: ASM_ALL_SURFACES = -1
  integer(c_int32_t), parameter :: ASM_FIELD_CONSERVED = 1

  ! --------------------------------------------------------------- formats ---
  integer(c_int32_t), parameter :: ASM_FORMAT_AUTO = 0
  integer(c_int32_t), parameter :: ASM_FORMAT_OBJ = 1
  integer(c_int32_t), parameter :: ASM_FORMAT_OFF = 2
  integer(c_int32_t), parameter :: ASM_FORMAT_PLY = 3
  integer(c_int32_t), parameter :: ASM_FORMAT_VTP = 4
  integer(c_int32_t), parameter :: ASM_FORMAT_DRACO = 5

  ! ---------------------------------------------- restructuring, geometry ---
  integer(c_int32_t), parameter :: ASM_MAX_LENGTH_SCALES = 8
  integer(c_int32_t), parameter :: ASM_GEOMETRY_NORMALS = 1
  integer(c_int32_t), parameter :: ASM_GEOMETRY_CURVATURES = 2
  integer(c_int32_t), parameter :: ASM_GEOMETRY_MEAN_CURVATURE = 3
  integer(c_int32_t), parameter :: ASM_GEOMETRY_LENGTH_SCALE = 4
  integer(c_int32_t), parameter :: ASM_GEOMETRY_DENSITY = 5
  integer(c_int32_t), parameter :: ASM_GEOMETRY_EDGE_LENGTH = 6
  integer(c_int32_t), parameter :: ASM_GEOMETRY_GAP = 7
  integer(c_int32_t), parameter :: ASM_VALENCE_BINS = 16

  ! ----------------------------------------------------------------- flows ---
  integer(c_int32_t), parameter :: ASM_FLOW_NONE = 0
  integer(c_int32_t), parameter :: ASM_FLOW_SHEAR = 1
  integer(c_int32_t), parameter :: ASM_FLOW_AXISYMMETRIC_STRAIN = 2
  integer(c_int32_t), parameter :: ASM_FLOW_PLANAR_EXTENSION = 3

  ! --------------------------------------------------------------- structs ---
  ! Mirrors of the header's report structs, component for component (the
  ! test fortran.header_sync compares names, kinds and order; the tests
  ! compare c_sizeof and offsets with the C compiler's). struct_size must be
  ! set to c_sizeof(the variable) before a call; the wrappers do that.

  !> Report of asm_restructure.
  type, bind(C) :: asm_restructure_report
    integer(c_size_t) :: struct_size = 0
    integer(c_int64_t) :: nodes_in = 0
    integer(c_int64_t) :: nodes_out = 0
    integer(c_int64_t) :: nodes_added = 0
    integer(c_int64_t) :: nodes_removed = 0
    integer(c_int64_t) :: flips = 0
    integer(c_int64_t) :: relax_iterations = 0
    integer(c_int32_t) :: passes = 0
    integer(c_int32_t) :: converged = 0
    real(c_double) :: energy_before = 0
    real(c_double) :: energy_after = 0
    real(c_double) :: max_tension = 0
    real(c_double) :: max_speed = 0
    real(c_double) :: target_nodes = 0
    real(c_double) :: seconds = 0
    integer(c_int64_t) :: kept_nodes = 0
  end type asm_restructure_report

  !> Mesh quality of asm_mesh_quality; valence(k + 1) counts nodes of Nc = k.
  type, bind(C) :: asm_quality
    integer(c_size_t) :: struct_size = 0
    integer(c_int64_t) :: vertices = 0
    integer(c_int64_t) :: triangles = 0
    real(c_double) :: edge_ratio_mean = 0
    real(c_double) :: edge_ratio_std = 0
    real(c_double) :: edge_ratio_min = 0
    real(c_double) :: edge_ratio_max = 0
    real(c_double) :: min_angle_deg = 0
    real(c_double) :: max_angle_deg = 0
    real(c_double) :: energy = 0
    real(c_double) :: target_nodes = 0
    integer(c_int64_t) :: valence(ASM_VALENCE_BINS) = 0
  end type asm_quality

  !> Report of asm_step / asm_advance.
  type, bind(C) :: asm_step_report
    integer(c_size_t) :: struct_size = 0
    real(c_double) :: time = 0
    real(c_double) :: dt = 0
    integer(c_int64_t) :: steps = 0
    integer(c_int64_t) :: vertices = 0
    integer(c_int64_t) :: iterations = 0
    real(c_double) :: residual = 0
    real(c_double) :: max_speed = 0
    real(c_double) :: volume = 0
    integer(c_int64_t) :: nodes_added = 0
    integer(c_int64_t) :: nodes_removed = 0
    integer(c_int64_t) :: flips = 0
    integer(c_int32_t) :: restructure_converged = 0
    integer(c_int32_t) :: reserved_ = 0
    real(c_double) :: seconds_velocity = 0
    real(c_double) :: seconds_restructure = 0
  end type asm_step_report

  ! ------------------------------------------------------------- callbacks ---
  abstract interface
    !> asm_radius_fn: for n unit directions dirs(:, i) write the radii out_r(i);
    !> return 0, or anything else to abort the call with ASM_E_CALLBACK.
    function asm_radius_fn(out_r, dirs, n, user_data) result(rc) bind(C)
      import :: c_int, c_size_t, c_double, c_ptr
      integer(c_size_t), value :: n
      real(c_double), intent(out) :: out_r(n)
      real(c_double), intent(in) :: dirs(3, n)
      type(c_ptr), value :: user_data
      integer(c_int) :: rc
    end function asm_radius_fn

    !> asm_log_fn: level is ASM_LOG_*; message is a NUL-terminated C string
    !> valid only during the call (convert it with asmesh_string).
    subroutine asm_log_fn(level, message, user_data) bind(C)
      import :: c_int32_t, c_ptr
      integer(c_int32_t), value :: level
      type(c_ptr), value :: message
      type(c_ptr), value :: user_data
    end subroutine asm_log_fn

    !> asm_length_scale_fn: for the mesh's n vertices xyz(:, i), with unit
    !> outward normals(:, i) and principal curvatures(:, i) = (kmin, kmax),
    !> write lengths out_length(i) > 0 (they arrive as +Inf = no bound);
    !> mesh may be read with the raw asm_mesh_* queries, never changed.
    !> Return 0, or anything else to abort the call with ASM_E_CALLBACK.
    function asm_length_scale_fn(out_length, mesh, xyz, normals, curvatures, n, user_data) &
        result(rc) bind(C)
      import :: c_int, c_size_t, c_double, c_ptr
      integer(c_size_t), value :: n
      real(c_double), intent(inout) :: out_length(n)
      type(c_ptr), value :: mesh
      real(c_double), intent(in) :: xyz(3, n), normals(3, n), curvatures(2, n)
      type(c_ptr), value :: user_data
      integer(c_int) :: rc
    end function asm_length_scale_fn

    !> asm_velocity_fn: write the velocities out_u(:, i) at the n points
    !> xyz(:, i) at time; return 0, or anything else for ASM_E_CALLBACK.
    function asm_velocity_fn(out_u, xyz, n, time, user_data) result(rc) bind(C)
      import :: c_int, c_size_t, c_double, c_ptr
      integer(c_size_t), value :: n
      real(c_double), intent(out) :: out_u(3, n)
      real(c_double), intent(in) :: xyz(3, n)
      real(c_double), value :: time
      type(c_ptr), value :: user_data
      integer(c_int) :: rc
    end function asm_velocity_fn
  end interface

  interface
    ! ------------------------------------------------------- status, version
    function asm_status_string(status) result(r) bind(C, name="asm_status_string")
      import :: c_int32_t, c_ptr
      integer(c_int32_t), value :: status
      type(c_ptr) :: r
    end function

    function asm_last_error() result(r) bind(C, name="asm_last_error")
      import :: c_ptr
      type(c_ptr) :: r
    end function

    function asm_version() result(r) bind(C, name="asm_version")
      import :: c_int32_t
      integer(c_int32_t) :: r
    end function

    function asm_version_string() result(r) bind(C, name="asm_version_string")
      import :: c_ptr
      type(c_ptr) :: r
    end function

    ! ------------------------------------------------------ memory, logging
    subroutine asm_free(ptr) bind(C, name="asm_free")
      import :: c_ptr
      type(c_ptr), value :: ptr
    end subroutine

    subroutine asm_set_log_callback(fn, max_level, user_data) bind(C, name="asm_set_log_callback")
      import :: c_funptr, c_int32_t, c_ptr
      type(c_funptr), value :: fn
      integer(c_int32_t), value :: max_level
      type(c_ptr), value :: user_data
    end subroutine

    ! ------------------------------------------------------------ parameters
    function asm_params_create(out) result(r) bind(C, name="asm_params_create")
      import :: c_int32_t, c_ptr
      type(c_ptr), intent(inout) :: out
      integer(c_int32_t) :: r
    end function

    function asm_params_clone(out, params) result(r) bind(C, name="asm_params_clone")
      import :: c_int32_t, c_ptr
      type(c_ptr), intent(inout) :: out
      type(c_ptr), value :: params
      integer(c_int32_t) :: r
    end function

    subroutine asm_params_destroy(params) bind(C, name="asm_params_destroy")
      import :: c_ptr
      type(c_ptr), value :: params
    end subroutine

    function asm_params_set_double(params, key, value) result(r) bind(C, name="asm_params_set_double")
      import :: c_int32_t, c_ptr, c_double
      type(c_ptr), value :: params
      integer(c_int32_t), value :: key
      real(c_double), value :: value
      integer(c_int32_t) :: r
    end function

    function asm_params_set_int(params, key, value) result(r) bind(C, name="asm_params_set_int")
      import :: c_int32_t, c_int64_t, c_ptr
      type(c_ptr), value :: params
      integer(c_int32_t), value :: key
      integer(c_int64_t), value :: value
      integer(c_int32_t) :: r
    end function

    function asm_params_get_double(out, params, key) result(r) bind(C, name="asm_params_get_double")
      import :: c_int32_t, c_ptr, c_double
      real(c_double), intent(inout) :: out
      type(c_ptr), value :: params
      integer(c_int32_t), value :: key
      integer(c_int32_t) :: r
    end function

    function asm_params_get_int(out, params, key) result(r) bind(C, name="asm_params_get_int")
      import :: c_int32_t, c_int64_t, c_ptr
      integer(c_int64_t), intent(inout) :: out
      type(c_ptr), value :: params
      integer(c_int32_t), value :: key
      integer(c_int32_t) :: r
    end function

    function asm_params_bounds(out_min, out_max, key) result(r) bind(C, name="asm_params_bounds")
      import :: c_int32_t, c_double
      real(c_double), intent(inout) :: out_min, out_max
      integer(c_int32_t), value :: key
      integer(c_int32_t) :: r
    end function

    function asm_param_type(out, key) result(r) bind(C, name="asm_param_type")
      import :: c_int32_t
      integer(c_int32_t), intent(inout) :: out
      integer(c_int32_t), value :: key
      integer(c_int32_t) :: r
    end function

    function asm_param_name(key) result(r) bind(C, name="asm_param_name")
      import :: c_int32_t, c_ptr
      integer(c_int32_t), value :: key
      type(c_ptr) :: r
    end function

    ! ---------------------------------------------------------------- meshes
    function asm_mesh_create(out, xyz, n_vertices, triangles, n_triangles) result(r) &
        bind(C, name="asm_mesh_create")
      import :: c_int32_t, c_ptr, c_double, c_size_t
      type(c_ptr), intent(inout) :: out
      real(c_double), intent(in) :: xyz(*)
      integer(c_size_t), value :: n_vertices
      integer(c_int32_t), intent(in) :: triangles(*)
      integer(c_size_t), value :: n_triangles
      integer(c_int32_t) :: r
    end function

    function asm_mesh_create_sphere(out, subdivisions, radius, center) result(r) &
        bind(C, name="asm_mesh_create_sphere")
      import :: c_int32_t, c_ptr, c_double
      type(c_ptr), intent(inout) :: out
      integer(c_int32_t), value :: subdivisions
      real(c_double), value :: radius
      real(c_double), intent(in), optional :: center(3)
      integer(c_int32_t) :: r
    end function

    function asm_mesh_create_ellipsoid(out, subdivisions, a, b, c, center) result(r) &
        bind(C, name="asm_mesh_create_ellipsoid")
      import :: c_int32_t, c_ptr, c_double
      type(c_ptr), intent(inout) :: out
      integer(c_int32_t), value :: subdivisions
      real(c_double), value :: a, b, c
      real(c_double), intent(in), optional :: center(3)
      integer(c_int32_t) :: r
    end function

    function asm_mesh_create_star(out, subdivisions, radius, center, user_data) result(r) &
        bind(C, name="asm_mesh_create_star")
      import :: c_int32_t, c_ptr, c_funptr, c_double
      type(c_ptr), intent(inout) :: out
      integer(c_int32_t), value :: subdivisions
      type(c_funptr), value :: radius
      real(c_double), intent(in), optional :: center(3)
      type(c_ptr), value :: user_data
      integer(c_int32_t) :: r
    end function

    subroutine asm_mesh_destroy(mesh) bind(C, name="asm_mesh_destroy")
      import :: c_ptr
      type(c_ptr), value :: mesh
    end subroutine

    function asm_mesh_clone(out, mesh) result(r) bind(C, name="asm_mesh_clone")
      import :: c_int32_t, c_ptr
      type(c_ptr), intent(inout) :: out
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: r
    end function

    function asm_mesh_merge(out, a, b) result(r) bind(C, name="asm_mesh_merge")
      import :: c_int32_t, c_ptr
      type(c_ptr), intent(inout) :: out
      type(c_ptr), value :: a, b
      integer(c_int32_t) :: r
    end function

    function asm_mesh_vertex_count(out, mesh) result(r) bind(C, name="asm_mesh_vertex_count")
      import :: c_int32_t, c_ptr, c_size_t
      integer(c_size_t), intent(inout) :: out
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: r
    end function

    function asm_mesh_triangle_count(out, mesh) result(r) bind(C, name="asm_mesh_triangle_count")
      import :: c_int32_t, c_ptr, c_size_t
      integer(c_size_t), intent(inout) :: out
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: r
    end function

    function asm_mesh_surface_count(out, mesh) result(r) bind(C, name="asm_mesh_surface_count")
      import :: c_int32_t, c_ptr, c_size_t
      integer(c_size_t), intent(inout) :: out
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: r
    end function

    function asm_mesh_get_vertices(out, capacity, mesh) result(r) bind(C, name="asm_mesh_get_vertices")
      import :: c_int32_t, c_ptr, c_size_t, c_double
      real(c_double), intent(inout) :: out(*)
      integer(c_size_t), value :: capacity
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: r
    end function

    function asm_mesh_get_triangles(out, capacity, mesh) result(r) bind(C, name="asm_mesh_get_triangles")
      import :: c_int32_t, c_ptr, c_size_t
      integer(c_int32_t), intent(inout) :: out(*)
      integer(c_size_t), value :: capacity
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: r
    end function

    function asm_mesh_get_surface_ids(out, capacity, mesh) result(r) bind(C, name="asm_mesh_get_surface_ids")
      import :: c_int32_t, c_ptr, c_size_t
      integer(c_int32_t), intent(inout) :: out(*)
      integer(c_size_t), value :: capacity
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: r
    end function

    function asm_mesh_set_vertices(mesh, xyz, n_vertices) result(r) bind(C, name="asm_mesh_set_vertices")
      import :: c_int32_t, c_ptr, c_size_t, c_double
      type(c_ptr), value :: mesh
      real(c_double), intent(in) :: xyz(*)
      integer(c_size_t), value :: n_vertices
      integer(c_int32_t) :: r
    end function

    function asm_mesh_area(out, mesh, surface) result(r) bind(C, name="asm_mesh_area")
      import :: c_int32_t, c_ptr, c_double
      real(c_double), intent(inout) :: out
      type(c_ptr), value :: mesh
      integer(c_int32_t), value :: surface
      integer(c_int32_t) :: r
    end function

    function asm_mesh_volume(out, mesh, surface) result(r) bind(C, name="asm_mesh_volume")
      import :: c_int32_t, c_ptr, c_double
      real(c_double), intent(inout) :: out
      type(c_ptr), value :: mesh
      integer(c_int32_t), value :: surface
      integer(c_int32_t) :: r
    end function

    function asm_mesh_centroid(out, mesh, surface) result(r) bind(C, name="asm_mesh_centroid")
      import :: c_int32_t, c_ptr, c_double
      real(c_double), intent(inout) :: out(3)
      type(c_ptr), value :: mesh
      integer(c_int32_t), value :: surface
      integer(c_int32_t) :: r
    end function

    ! ---------------------------------------------------------- vertex fields
    function asm_mesh_field_add(mesh, name, components, flags) result(r) bind(C, name="asm_mesh_field_add")
      import :: c_int32_t, c_ptr, c_char
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int32_t), value :: components, flags
      integer(c_int32_t) :: r
    end function

    function asm_mesh_field_remove(mesh, name) result(r) bind(C, name="asm_mesh_field_remove")
      import :: c_int32_t, c_ptr, c_char
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int32_t) :: r
    end function

    function asm_mesh_field_count(out, mesh) result(r) bind(C, name="asm_mesh_field_count")
      import :: c_int32_t, c_ptr, c_size_t
      integer(c_size_t), intent(inout) :: out
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: r
    end function

    function asm_mesh_field_name(out, mesh, index) result(r) bind(C, name="asm_mesh_field_name")
      import :: c_int32_t, c_ptr, c_size_t
      type(c_ptr), intent(inout) :: out
      type(c_ptr), value :: mesh
      integer(c_size_t), value :: index
      integer(c_int32_t) :: r
    end function

    function asm_mesh_field_components(out, mesh, name) result(r) bind(C, name="asm_mesh_field_components")
      import :: c_int32_t, c_ptr, c_char
      integer(c_int32_t), intent(inout) :: out
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int32_t) :: r
    end function

    function asm_mesh_field_flags(out, mesh, name) result(r) bind(C, name="asm_mesh_field_flags")
      import :: c_int32_t, c_ptr, c_char
      integer(c_int32_t), intent(inout) :: out
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int32_t) :: r
    end function

    function asm_mesh_field_get(out, capacity, mesh, name) result(r) bind(C, name="asm_mesh_field_get")
      import :: c_int32_t, c_ptr, c_size_t, c_double, c_char
      real(c_double), intent(inout) :: out(*)
      integer(c_size_t), value :: capacity
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int32_t) :: r
    end function

    function asm_mesh_field_set(mesh, name, values, n_values) result(r) bind(C, name="asm_mesh_field_set")
      import :: c_int32_t, c_ptr, c_size_t, c_double, c_char
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: name(*)
      real(c_double), intent(in) :: values(*)
      integer(c_size_t), value :: n_values
      integer(c_int32_t) :: r
    end function

    ! --------------------------------------------------------------- metadata
    function asm_mesh_set_metadata(mesh, key, value) result(r) bind(C, name="asm_mesh_set_metadata")
      import :: c_int32_t, c_ptr, c_char
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: key(*)
      character(kind=c_char), intent(in), optional :: value(*)
      integer(c_int32_t) :: r
    end function

    function asm_mesh_get_metadata(out, mesh, key) result(r) bind(C, name="asm_mesh_get_metadata")
      import :: c_int32_t, c_ptr, c_char
      type(c_ptr), intent(inout) :: out
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: key(*)
      integer(c_int32_t) :: r
    end function

    function asm_mesh_metadata_count(out, mesh) result(r) bind(C, name="asm_mesh_metadata_count")
      import :: c_int32_t, c_ptr, c_size_t
      integer(c_size_t), intent(inout) :: out
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: r
    end function

    function asm_mesh_metadata_key(out, mesh, index) result(r) bind(C, name="asm_mesh_metadata_key")
      import :: c_int32_t, c_ptr, c_size_t
      type(c_ptr), intent(inout) :: out
      type(c_ptr), value :: mesh
      integer(c_size_t), value :: index
      integer(c_int32_t) :: r
    end function

    ! -------------------------------------------------------------------- I/O
    function asm_mesh_read(out, path, format, params) result(r) bind(C, name="asm_mesh_read")
      import :: c_int32_t, c_ptr, c_char
      type(c_ptr), intent(inout) :: out
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int32_t), value :: format
      type(c_ptr), value :: params
      integer(c_int32_t) :: r
    end function

    function asm_mesh_write(mesh, path, format, params) result(r) bind(C, name="asm_mesh_write")
      import :: c_int32_t, c_ptr, c_char
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int32_t), value :: format
      type(c_ptr), value :: params
      integer(c_int32_t) :: r
    end function

    function asm_mesh_encode(out, out_size, mesh, params) result(r) bind(C, name="asm_mesh_encode")
      import :: c_int32_t, c_ptr, c_size_t
      type(c_ptr), intent(inout) :: out
      integer(c_size_t), intent(inout) :: out_size
      type(c_ptr), value :: mesh
      type(c_ptr), value :: params
      integer(c_int32_t) :: r
    end function

    function asm_mesh_decode(out, data, size, params) result(r) bind(C, name="asm_mesh_decode")
      import :: c_int32_t, c_int8_t, c_ptr, c_size_t
      type(c_ptr), intent(inout) :: out
      integer(c_int8_t), intent(in) :: data(*)
      integer(c_size_t), value :: size
      type(c_ptr), value :: params
      integer(c_int32_t) :: r
    end function

    function asm_series_create(out, directory, prefix) result(r) bind(C, name="asm_series_create")
      import :: c_int32_t, c_ptr, c_char
      type(c_ptr), intent(inout) :: out
      character(kind=c_char), intent(in) :: directory(*)
      character(kind=c_char), intent(in) :: prefix(*)
      integer(c_int32_t) :: r
    end function

    function asm_series_write(series, mesh, time) result(r) bind(C, name="asm_series_write")
      import :: c_int32_t, c_ptr, c_double
      type(c_ptr), value :: series
      type(c_ptr), value :: mesh
      real(c_double), value :: time
      integer(c_int32_t) :: r
    end function

    subroutine asm_series_destroy(series) bind(C, name="asm_series_destroy")
      import :: c_ptr
      type(c_ptr), value :: series
    end subroutine

    ! ------------------------------------------------------- restructuring
    function asm_mesh_add_length_scale(mesh, fn, user_data) result(r) &
        bind(C, name="asm_mesh_add_length_scale")
      import :: c_int32_t, c_ptr, c_funptr
      type(c_ptr), value :: mesh
      type(c_funptr), value :: fn
      type(c_ptr), value :: user_data
      integer(c_int32_t) :: r
    end function

    function asm_mesh_clear_length_scales(mesh) result(r) bind(C, name="asm_mesh_clear_length_scales")
      import :: c_int32_t, c_ptr
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: r
    end function

    function asm_restructure(mesh, params, report) result(r) bind(C, name="asm_restructure")
      import :: c_int32_t, c_ptr, asm_restructure_report
      type(c_ptr), value :: mesh
      type(c_ptr), value :: params
      type(asm_restructure_report), intent(inout), optional :: report
      integer(c_int32_t) :: r
    end function

    function asm_geometry_components(out, quantity) result(r) bind(C, name="asm_geometry_components")
      import :: c_int32_t
      integer(c_int32_t), intent(inout) :: out
      integer(c_int32_t), value :: quantity
      integer(c_int32_t) :: r
    end function

    function asm_mesh_geometry(out, capacity, mesh, params, quantity) result(r) &
        bind(C, name="asm_mesh_geometry")
      import :: c_int32_t, c_ptr, c_size_t, c_double
      real(c_double), intent(inout) :: out(*)
      integer(c_size_t), value :: capacity
      type(c_ptr), value :: mesh
      type(c_ptr), value :: params
      integer(c_int32_t), value :: quantity
      integer(c_int32_t) :: r
    end function

    function asm_mesh_quality(out, mesh, params) result(r) bind(C, name="asm_mesh_quality")
      import :: c_int32_t, c_ptr, asm_quality
      type(asm_quality), intent(inout) :: out
      type(c_ptr), value :: mesh
      type(c_ptr), value :: params
      integer(c_int32_t) :: r
    end function

    ! ----------------------------------------------------------- evolution
    function asm_flow_gradient(out, flow) result(r) bind(C, name="asm_flow_gradient")
      import :: c_int32_t, c_double
      real(c_double), intent(inout) :: out(9)
      integer(c_int32_t), value :: flow
      integer(c_int32_t) :: r
    end function

    function asm_velocity_create_linear(out, gradient, u0) result(r) &
        bind(C, name="asm_velocity_create_linear")
      import :: c_int32_t, c_ptr, c_double
      type(c_ptr), intent(inout) :: out
      real(c_double), intent(in) :: gradient(9)
      real(c_double), intent(in), optional :: u0(3)
      integer(c_int32_t) :: r
    end function

    function asm_velocity_create_callback(out, fn, user_data) result(r) &
        bind(C, name="asm_velocity_create_callback")
      import :: c_int32_t, c_ptr, c_funptr
      type(c_ptr), intent(inout) :: out
      type(c_funptr), value :: fn
      type(c_ptr), value :: user_data
      integer(c_int32_t) :: r
    end function

    function asm_velocity_create_drops(out, gradient, capillary_number, viscosity_ratio) result(r) &
        bind(C, name="asm_velocity_create_drops")
      import :: c_int32_t, c_ptr, c_double
      type(c_ptr), intent(inout) :: out
      real(c_double), intent(in), optional :: gradient(9)
      real(c_double), value :: capillary_number, viscosity_ratio
      integer(c_int32_t) :: r
    end function

    subroutine asm_velocity_destroy(velocity) bind(C, name="asm_velocity_destroy")
      import :: c_ptr
      type(c_ptr), value :: velocity
    end subroutine

    function asm_mesh_time(out, mesh) result(r) bind(C, name="asm_mesh_time")
      import :: c_int32_t, c_ptr, c_double
      real(c_double), intent(inout) :: out
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: r
    end function

    function asm_mesh_set_time(mesh, time) result(r) bind(C, name="asm_mesh_set_time")
      import :: c_int32_t, c_ptr, c_double
      type(c_ptr), value :: mesh
      real(c_double), value :: time
      integer(c_int32_t) :: r
    end function

    function asm_mesh_velocities(out, capacity, mesh, params, velocity) result(r) &
        bind(C, name="asm_mesh_velocities")
      import :: c_int32_t, c_ptr, c_size_t, c_double
      real(c_double), intent(inout) :: out(*)
      integer(c_size_t), value :: capacity
      type(c_ptr), value :: mesh
      type(c_ptr), value :: params
      type(c_ptr), value :: velocity
      integer(c_int32_t) :: r
    end function

    function asm_step(mesh, params, velocity, dt, report) result(r) bind(C, name="asm_step")
      import :: c_int32_t, c_ptr, c_double, asm_step_report
      type(c_ptr), value :: mesh
      type(c_ptr), value :: params
      type(c_ptr), value :: velocity
      real(c_double), value :: dt
      type(asm_step_report), intent(inout), optional :: report
      integer(c_int32_t) :: r
    end function

    function asm_advance(mesh, params, velocity, t_end, max_steps, report) result(r) &
        bind(C, name="asm_advance")
      import :: c_int32_t, c_int64_t, c_ptr, c_double, asm_step_report
      type(c_ptr), value :: mesh
      type(c_ptr), value :: params
      type(c_ptr), value :: velocity
      real(c_double), value :: t_end
      integer(c_int64_t), value :: max_steps
      type(asm_step_report), intent(inout), optional :: report
      integer(c_int32_t) :: r
    end function
  end interface
end module asmesh_c
