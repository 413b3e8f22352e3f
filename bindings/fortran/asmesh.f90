! asmesh — Fortran 2018 interface to the asmesh C library.
!
!   use asmesh
!   type(asm_mesh_t) :: mesh
!   call mesh%create_sphere(3, 1.0_c_double)
!   print *, mesh%vertex_count(), mesh%area()
!   call mesh%destroy()
!
! Conventions (see bindings/fortran/README.md for the long version):
!
!  * Handles. asm_mesh_t, asm_params_t, asm_series_t and asm_velocity_t each own one C handle.
!    Free it with %destroy() (a no-op on an empty handle, so destroying twice
!    is safe). Assignment `b = a` makes an independent deep copy (through
!    asm_mesh_clone / asm_params_clone); both must be destroyed. %move_from(a)
!    transfers the handle without copying and leaves `a` empty. asm_series_t
!    has no C clone: assigning a non-empty series stops the program; use
!    %move_from. A `final` procedure frees a handle still held when its
!    variable goes away, as a safety net only: it frees only if the variable
!    is the one the handle was created in or assigned to (it remembers that
!    variable's address), so that compiler temporaries - bitwise copies that
!    some compilers finalize - can never free a handle twice. Do not return
!    handles from functions (gfortran 12 does not finalize function results);
!    use a subroutine with an intent(inout) or intent(out) argument.
!  * Indices are 1-based: triangle corners, surface numbers (get_surface_ids,
!    area/volume/centroid), field and metadata indices. They are converted
!    to and from the C library's 0-based indices. Messages that come from
!    the library itself (errmsg) name elements with its 0-based numbers.
!  * Arrays: coordinates real(c_double) :: xyz(3, n), triangles
!    integer(c_int32_t) :: tri(3, m), vertex fields values(components, n)
!    or flat values(components*n). Buffers filled by get_* may be larger than
!    needed (fixed-size work arrays): only the first columns are written.
!  * Strings in are passed with trailing blanks removed (trim), so that
!    blank-padded fixed-length variables work; strings out are
!    character(len=:), allocatable.
!  * Errors. Every wrapper takes optional `stat` (integer) and `errmsg`
!    (character(len=:), allocatable). With `stat` present the wrapper
!    returns ASM_OK or the ASM_E_* code and fills errmsg with the library's
!    message ("" on success). Without `stat` a failure stops the program with
!    `error stop` and the message, as legacy codes expect (errmsg alone, as
!    for ALLOCATE, does not prevent that). Failed calls leave their handles
!    as they were.
!  * The raw C interfaces and every ASM_* constant of module asmesh_c are
!    re-exported, as are the ISO_C_BINDING names callbacks need (c_ptr,
!    c_loc, c_f_pointer, c_funloc, c_double, c_int, c_int32_t, c_size_t, ...).
!
! Adding a wrapper for a new C function:
! an interface in asmesh_c.f90, a `procedure ::` line in the type, and a
! subroutine here that calls it and passes its status to finish() (a new
! free function asmesh_* also goes into the public list below).
module asmesh_handles
  use, intrinsic :: iso_c_binding
  use asmesh_c
  implicit none
  ! Only the types and the asmesh_* functions are public; module asmesh
  ! (at the end of this file) re-exports them with asmesh_c, so that the
  ! specific procedures (mesh_create, ...) never clash with a user's names.
  private
  public :: asm_mesh_t, asm_params_t, asm_series_t, asm_velocity_t
  public :: asmesh_string, asmesh_status_string, asmesh_last_error, asmesh_version, &
            asmesh_version_string, asmesh_set_log_callback, asmesh_param_bounds, &
            asmesh_param_type, asmesh_param_name, asmesh_geometry_components, &
            asmesh_flow_gradient

  ! ----------------------------------------------------------------- types ---
  type :: asm_mesh_t
    private
    type(c_ptr) :: ptr = c_null_ptr    ! the asm_mesh *
    type(c_ptr) :: owner = c_null_ptr  ! address of the variable that owns ptr
  contains
    procedure :: create => mesh_create
    procedure :: create_sphere => mesh_create_sphere
    procedure :: create_ellipsoid => mesh_create_ellipsoid
    procedure :: create_star => mesh_create_star
    procedure :: clone_from => mesh_clone_from
    procedure :: merge => mesh_merge
    procedure :: move_from => mesh_move_from
    procedure :: destroy => mesh_destroy
    procedure :: is_associated => mesh_is_associated
    procedure :: handle => mesh_handle
    procedure :: vertex_count => mesh_vertex_count
    procedure :: triangle_count => mesh_triangle_count
    procedure :: surface_count => mesh_surface_count
    procedure :: get_vertices => mesh_get_vertices
    procedure :: get_triangles => mesh_get_triangles
    procedure :: get_surface_ids => mesh_get_surface_ids
    procedure :: set_vertices => mesh_set_vertices
    procedure :: area => mesh_area
    procedure :: volume => mesh_volume
    procedure :: centroid => mesh_centroid
    procedure :: field_add => mesh_field_add
    procedure :: field_remove => mesh_field_remove
    procedure :: field_count => mesh_field_count
    procedure :: field_name => mesh_field_name
    procedure :: field_components => mesh_field_components
    procedure :: field_flags => mesh_field_flags
    procedure, private :: mesh_field_get_1, mesh_field_get_2
    generic :: field_get => mesh_field_get_1, mesh_field_get_2
    procedure, private :: mesh_field_set_1, mesh_field_set_2
    generic :: field_set => mesh_field_set_1, mesh_field_set_2
    procedure :: set_metadata => mesh_set_metadata
    procedure :: remove_metadata => mesh_remove_metadata
    procedure :: get_metadata => mesh_get_metadata
    procedure :: metadata_count => mesh_metadata_count
    procedure :: metadata_key => mesh_metadata_key
    procedure :: read => mesh_read
    procedure :: write => mesh_write
    procedure :: encode => mesh_encode
    procedure :: decode => mesh_decode
    procedure :: add_length_scale => mesh_add_length_scale
    procedure :: clear_length_scales => mesh_clear_length_scales
    procedure :: restructure => mesh_restructure
    procedure, private :: mesh_geometry_1, mesh_geometry_2
    generic :: geometry => mesh_geometry_1, mesh_geometry_2
    procedure :: quality => mesh_quality
    procedure :: time => mesh_time
    procedure :: set_time => mesh_set_time
    procedure :: velocities => mesh_velocities
    procedure :: step => mesh_step
    procedure :: advance => mesh_advance
    procedure, private :: mesh_assign
    generic :: assignment(=) => mesh_assign
    final :: mesh_final
  end type asm_mesh_t

  type :: asm_params_t
    private
    type(c_ptr) :: ptr = c_null_ptr
    type(c_ptr) :: owner = c_null_ptr
  contains
    procedure :: create => params_create
    procedure :: clone_from => params_clone_from
    procedure :: move_from => params_move_from
    procedure :: destroy => params_destroy
    procedure :: is_associated => params_is_associated
    procedure :: handle => params_get_handle
    procedure :: set_double => params_set_double
    procedure, private :: params_set_int32, params_set_int64
    generic :: set_int => params_set_int32, params_set_int64
    procedure :: get_double => params_get_double
    procedure :: get_int => params_get_int
    procedure, private :: params_assign
    generic :: assignment(=) => params_assign
    final :: params_final
  end type asm_params_t

  type :: asm_series_t
    private
    type(c_ptr) :: ptr = c_null_ptr
    type(c_ptr) :: owner = c_null_ptr
  contains
    procedure :: create => series_create
    procedure :: write => series_write
    procedure :: move_from => series_move_from
    procedure :: destroy => series_destroy
    procedure :: is_associated => series_is_associated
    procedure :: handle => series_handle
    procedure, private :: series_assign
    generic :: assignment(=) => series_assign
    final :: series_final
  end type asm_series_t

  !> A velocity source for step/advance (asm_velocity): a linear flow, a
  !> bind(C) velocity callback, or drops in Stokes flow. No C clone: it
  !> cannot be copied (assigning a non-empty one stops); use %move_from.
  type :: asm_velocity_t
    private
    type(c_ptr) :: ptr = c_null_ptr
    type(c_ptr) :: owner = c_null_ptr
  contains
    procedure :: create_linear => velocity_create_linear
    procedure :: create_callback => velocity_create_callback
    procedure :: create_drops => velocity_create_drops
    procedure :: move_from => velocity_move_from
    procedure :: destroy => velocity_destroy
    procedure :: is_associated => velocity_is_associated
    procedure :: handle => velocity_handle
    procedure, private :: velocity_assign
    generic :: assignment(=) => velocity_assign
    final :: velocity_final
  end type asm_velocity_t

  interface
    function c_strlen(s) result(n) bind(C, name="strlen")
      import :: c_ptr, c_size_t
      type(c_ptr), value :: s
      integer(c_size_t) :: n
    end function
  end interface

contains

  ! ================================================================ helpers ==

  !> Converts a NUL-terminated C string to a Fortran string ("" for NULL).
  function asmesh_string(p) result(s)
    type(c_ptr), intent(in) :: p
    character(len=:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer :: i, n
    if (.not. c_associated(p)) then
      s = ''
      return
    end if
    n = int(c_strlen(p))
    call c_f_pointer(p, chars, [n])
    allocate(character(len=n) :: s)
    do i = 1, n
      s(i:i) = chars(i)
    end do
  end function asmesh_string

  !> Fortran string -> NUL-terminated C string, trailing blanks removed.
  pure function to_c(s) result(c)
    character(len=*), intent(in) :: s
    character(kind=c_char, len=:), allocatable :: c
    c = trim(s) // c_null_char
  end function to_c

  ! Note on errmsg: gfortran 12 loses the length of a deferred-length
  ! optional dummy that is passed on to another optional dummy, so the
  ! helpers below return the message in a non-optional `msg` and each
  ! wrapper assigns its own errmsg: if (present(errmsg)) errmsg = msg.

  !> Passes a library status on: sets stat and msg, or stops on failure.
  subroutine finish(status, stat, msg)
    integer(c_int32_t), intent(in) :: status
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out) :: msg
    if (status == ASM_OK) then
      if (present(stat)) stat = ASM_OK
      msg = ''
    else
      call fail(status, asmesh_string(asm_last_error()), stat, msg)
    end if
  end subroutine finish

  !> Reports a failure detected here or in the library: with stat, sets it
  !> and msg; without, stops the program with the message.
  subroutine fail(status, message, stat, msg)
    integer(c_int32_t), intent(in) :: status
    character(len=*), intent(in) :: message
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out) :: msg
    msg = message
    if (present(stat)) then
      stat = int(status)
    else
      msg = 'asmesh: ' // asmesh_status_string(int(status)) // ': ' // message
      error stop msg
    end if
  end subroutine fail

  function mesh_addr(x) result(p)
    type(asm_mesh_t), intent(in), target :: x
    type(c_ptr) :: p
    p = c_loc(x)
  end function mesh_addr

  function params_addr(x) result(p)
    type(asm_params_t), intent(in), target :: x
    type(c_ptr) :: p
    p = c_loc(x)
  end function params_addr

  function series_addr(x) result(p)
    type(asm_series_t), intent(in), target :: x
    type(c_ptr) :: p
    p = c_loc(x)
  end function series_addr

  function velocity_addr(x) result(p)
    type(asm_velocity_t), intent(in), target :: x
    type(c_ptr) :: p
    p = c_loc(x)
  end function velocity_addr

  !> Velocity gradient G(i, j) (u_i = sum_j G(i, j) x_j) -> the C API's
  !> 9 doubles, row-major.
  pure function row_major(g) result(flat)
    real(c_double), intent(in) :: g(3, 3)
    real(c_double) :: flat(9)
    flat = reshape(transpose(g), [9])
  end function row_major

  function params_handle(params) result(p)
    type(asm_params_t), intent(in), optional :: params
    type(c_ptr) :: p
    p = c_null_ptr
    if (present(params)) p = params%ptr
  end function params_handle

  !> Replaces the mesh held by self with p (which self then owns).
  subroutine adopt_mesh(self, p)
    class(asm_mesh_t), intent(inout) :: self
    type(c_ptr), intent(in) :: p
    call asm_mesh_destroy(self%ptr)
    self%ptr = p
    self%owner = mesh_addr(self)
  end subroutine adopt_mesh

  !> 1-based surface number (or ASM_ALL_SURFACES, or absent = all) -> C.
  subroutine surface_index(where, surface, out, ok, stat, msg)
    character(len=*), intent(in) :: where
    integer, intent(in), optional :: surface
    integer(c_int32_t), intent(out) :: out
    logical, intent(out) :: ok
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out) :: msg
    ok = .true.
    out = ASM_ALL_SURFACES
    msg = ''
    if (.not. present(surface)) return
    if (surface == ASM_ALL_SURFACES) return
    if (surface >= 1) then
      out = int(surface - 1, c_int32_t)
      return
    end if
    ok = .false.
    call fail(ASM_E_INVALID_ARGUMENT, where // ': surface ' // itoa(surface) // &
              ' does not exist (surfaces are numbered from 1; ASM_ALL_SURFACES selects all)', &
              stat, msg)
  end subroutine surface_index

  ! ========================================================= free functions ==

  !> Name of a status code, e.g. "ASM_E_INVALID_MESH".
  function asmesh_status_string(status) result(s)
    integer, intent(in) :: status
    character(len=:), allocatable :: s
    s = asmesh_string(asm_status_string(int(status, c_int32_t)))
  end function asmesh_status_string

  !> Message of the last failure of the library on this thread ("" if none).
  function asmesh_last_error() result(s)
    character(len=:), allocatable :: s
    s = asmesh_string(asm_last_error())
  end function asmesh_last_error

  !> Run-time version MAJOR*10000 + MINOR*100 + PATCH.
  function asmesh_version() result(v)
    integer :: v
    v = int(asm_version())
  end function asmesh_version

  !> Run-time version "MAJOR.MINOR.PATCH".
  function asmesh_version_string() result(s)
    character(len=:), allocatable :: s
    s = asmesh_string(asm_version_string())
  end function asmesh_version_string

  !> Installs a process-wide log callback (a bind(C) subroutine with the
  !> interface asm_log_fn) for messages up to max_level (default
  !> ASM_LOG_INFO). user_data (e.g. c_loc of a target variable that outlives
  !> the registration) is passed back on every call. Without fn, removes it.
  subroutine asmesh_set_log_callback(fn, max_level, user_data)
    procedure(asm_log_fn), optional :: fn
    integer, intent(in), optional :: max_level
    type(c_ptr), intent(in), optional :: user_data
    integer(c_int32_t) :: level
    type(c_ptr) :: ud
    level = ASM_LOG_INFO
    if (present(max_level)) level = int(max_level, c_int32_t)
    ud = c_null_ptr
    if (present(user_data)) ud = user_data
    if (present(fn)) then
      call asm_set_log_callback(c_funloc(fn), level, ud)
    else
      call asm_set_log_callback(c_null_funptr, level, c_null_ptr)
    end if
  end subroutine asmesh_set_log_callback

  !> Inclusive bounds of a parameter key.
  subroutine asmesh_param_bounds(key, min_value, max_value, stat, errmsg)
    integer, intent(in) :: key
    real(c_double), intent(out) :: min_value, max_value
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    min_value = 0
    max_value = 0
    call finish(asm_params_bounds(min_value, max_value, int(key, c_int32_t)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine asmesh_param_bounds

  !> ASM_PARAM_TYPE_DOUBLE or ASM_PARAM_TYPE_INT (0 on failure).
  function asmesh_param_type(key, stat, errmsg) result(t)
    integer, intent(in) :: key
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer :: t
    integer(c_int32_t) :: out
    out = 0
    call finish(asm_param_type(out, int(key, c_int32_t)), stat, msg)
    if (present(errmsg)) errmsg = msg
    t = int(out)
  end function asmesh_param_type

  !> Lower-case name of a key ("alpha", ...); "" for an unknown key.
  function asmesh_param_name(key) result(s)
    integer, intent(in) :: key
    character(len=:), allocatable :: s
    s = asmesh_string(asm_param_name(int(key, c_int32_t)))
  end function asmesh_param_name

  ! ============================================================ asm_mesh_t ==

  !> Mesh from xyz(3, n) and 1-based triangles tri(3, m) (counter-clockwise
  !> seen from outside). Pass sections xyz(:, 1:n), tri(:, 1:m) of larger
  !> work arrays. Validated as asm_mesh_create does.
  subroutine mesh_create(self, xyz, triangles, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    real(c_double), intent(in), contiguous :: xyz(:, :)
    integer(c_int32_t), intent(in), contiguous :: triangles(:, :)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t), allocatable :: tri0(:, :)
    integer(c_int32_t) :: st
    type(c_ptr) :: out
    if (size(xyz, 1) /= 3 .or. size(triangles, 1) /= 3) then
      call fail(ASM_E_INVALID_ARGUMENT, 'asm_mesh_t%create: xyz and triangles must have shape (3, n)', &
                stat, msg)
      if (present(errmsg)) errmsg = msg
      return
    end if
    allocate(tri0(3, size(triangles, 2)))
    tri0(:, :) = triangles - 1_c_int32_t
    st = asm_mesh_create(out, xyz, int(size(xyz, 2), c_size_t), tri0, int(size(triangles, 2), c_size_t))
    if (st == ASM_OK) call adopt_mesh(self, out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_create

  !> Icosahedral sphere (10*4**subdivisions + 2 vertices).
  subroutine mesh_create_sphere(self, subdivisions, radius, center, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    integer, intent(in) :: subdivisions
    real(c_double), intent(in) :: radius
    real(c_double), intent(in), optional :: center(3)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out
    st = asm_mesh_create_sphere(out, int(subdivisions, c_int32_t), radius, center)
    if (st == ASM_OK) call adopt_mesh(self, out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_create_sphere

  !> Ellipsoid with semi-axes a, b, c along x, y, z.
  subroutine mesh_create_ellipsoid(self, subdivisions, a, b, c, center, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    integer, intent(in) :: subdivisions
    real(c_double), intent(in) :: a, b, c
    real(c_double), intent(in), optional :: center(3)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out
    st = asm_mesh_create_ellipsoid(out, int(subdivisions, c_int32_t), a, b, c, center)
    if (st == ASM_OK) call adopt_mesh(self, out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_create_ellipsoid

  !> Star-shaped surface: radius is a bind(C) function with the interface
  !> asm_radius_fn, called once with all directions; user_data (c_loc of a
  !> target variable, typically a derived type) is passed back to it. A
  !> non-zero return gives ASM_E_CALLBACK.
  subroutine mesh_create_star(self, subdivisions, radius, user_data, center, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    integer, intent(in) :: subdivisions
    procedure(asm_radius_fn) :: radius
    type(c_ptr), intent(in), optional :: user_data
    real(c_double), intent(in), optional :: center(3)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out, ud
    ud = c_null_ptr
    if (present(user_data)) ud = user_data
    st = asm_mesh_create_star(out, int(subdivisions, c_int32_t), c_funloc(radius), center, ud)
    if (st == ASM_OK) call adopt_mesh(self, out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_create_star

  !> self = deep copy of source (fields and metadata included).
  subroutine mesh_clone_from(self, source, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    type(asm_mesh_t), intent(in) :: source
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out
    st = asm_mesh_clone(out, source%ptr)
    if (st == ASM_OK) call adopt_mesh(self, out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_clone_from

  !> self = the surfaces of a and b in one mesh (asm_mesh_merge).
  subroutine mesh_merge(self, a, b, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    type(asm_mesh_t), intent(in) :: a, b
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out
    st = asm_mesh_merge(out, a%ptr, b%ptr)
    if (st == ASM_OK) call adopt_mesh(self, out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_merge

  !> Moves the handle of source into self (no copy); source becomes empty.
  subroutine mesh_move_from(self, source)
    class(asm_mesh_t), intent(inout) :: self
    type(asm_mesh_t), intent(inout) :: source
    type(c_ptr) :: p
    if (c_associated(self%ptr, source%ptr)) return
    p = source%ptr
    source%ptr = c_null_ptr
    source%owner = c_null_ptr
    call adopt_mesh(self, p)
  end subroutine mesh_move_from

  !> Frees the mesh; the handle becomes empty. Safe to call again.
  impure elemental subroutine mesh_destroy(self)
    class(asm_mesh_t), intent(inout) :: self
    call asm_mesh_destroy(self%ptr)
    self%ptr = c_null_ptr
    self%owner = c_null_ptr
  end subroutine mesh_destroy

  !> .true. if the handle holds a mesh.
  logical function mesh_is_associated(self)
    class(asm_mesh_t), intent(in) :: self
    mesh_is_associated = c_associated(self%ptr)
  end function mesh_is_associated

  !> The asm_mesh * for raw asmesh_c calls (still owned by self).
  function mesh_handle(self) result(p)
    class(asm_mesh_t), intent(in) :: self
    type(c_ptr) :: p
    p = self%ptr
  end function mesh_handle

  impure elemental subroutine mesh_assign(lhs, rhs)
    class(asm_mesh_t), intent(inout) :: lhs
    type(asm_mesh_t), intent(in) :: rhs
    type(c_ptr) :: copy
    integer(c_int32_t) :: st
    character(len=:), allocatable :: msg
    copy = c_null_ptr
    if (c_associated(rhs%ptr)) then
      st = asm_mesh_clone(copy, rhs%ptr)
      if (st /= ASM_OK) call fail(st, 'assignment of asm_mesh_t: ' // asmesh_last_error(), msg=msg)
    end if
    call adopt_mesh(lhs, copy)   ! clone first: a = a stays valid
    if (.not. c_associated(copy)) lhs%owner = c_null_ptr
  end subroutine mesh_assign

  impure elemental subroutine mesh_final(self)
    type(asm_mesh_t), intent(inout) :: self
    if (c_associated(self%ptr) .and. c_associated(self%owner, mesh_addr(self))) &
      call asm_mesh_destroy(self%ptr)
    self%ptr = c_null_ptr
    self%owner = c_null_ptr
  end subroutine mesh_final

  integer function mesh_vertex_count(self, stat, errmsg) result(n)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_size_t) :: out
    out = 0
    call finish(asm_mesh_vertex_count(out, self%ptr), stat, msg)
    if (present(errmsg)) errmsg = msg
    n = int(out)
  end function mesh_vertex_count

  integer function mesh_triangle_count(self, stat, errmsg) result(n)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_size_t) :: out
    out = 0
    call finish(asm_mesh_triangle_count(out, self%ptr), stat, msg)
    if (present(errmsg)) errmsg = msg
    n = int(out)
  end function mesh_triangle_count

  integer function mesh_surface_count(self, stat, errmsg) result(n)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_size_t) :: out
    out = 0
    call finish(asm_mesh_surface_count(out, self%ptr), stat, msg)
    if (present(errmsg)) errmsg = msg
    n = int(out)
  end function mesh_surface_count

  !> Copies the vertices into xyz(3, capacity >= vertex_count).
  subroutine mesh_get_vertices(self, xyz, stat, errmsg)
    class(asm_mesh_t), intent(in) :: self
    real(c_double), intent(inout), contiguous :: xyz(:, :)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    if (size(xyz, 1) /= 3) then
      call fail(ASM_E_INVALID_ARGUMENT, 'asm_mesh_t%get_vertices: xyz must have shape (3, n)', stat, msg)
      if (present(errmsg)) errmsg = msg
      return
    end if
    call finish(asm_mesh_get_vertices(xyz, int(size(xyz, 2), c_size_t), self%ptr), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_get_vertices

  !> Copies the triangles, 1-based, into tri(3, capacity >= triangle_count).
  subroutine mesh_get_triangles(self, triangles, stat, errmsg)
    class(asm_mesh_t), intent(in) :: self
    integer(c_int32_t), intent(inout), contiguous :: triangles(:, :)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    integer(c_size_t) :: m
    if (size(triangles, 1) /= 3) then
      call fail(ASM_E_INVALID_ARGUMENT, 'asm_mesh_t%get_triangles: triangles must have shape (3, m)', &
                stat, msg)
      if (present(errmsg)) errmsg = msg
      return
    end if
    st = asm_mesh_get_triangles(triangles, int(size(triangles, 2), c_size_t), self%ptr)
    if (st == ASM_OK) then
      st = asm_mesh_triangle_count(m, self%ptr)
      triangles(:, 1:m) = triangles(:, 1:m) + 1_c_int32_t
    end if
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_get_triangles

  !> Copies the 1-based surface number of each vertex into ids(capacity).
  subroutine mesh_get_surface_ids(self, ids, stat, errmsg)
    class(asm_mesh_t), intent(in) :: self
    integer(c_int32_t), intent(inout), contiguous :: ids(:)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    integer(c_size_t) :: n
    st = asm_mesh_get_surface_ids(ids, int(size(ids), c_size_t), self%ptr)
    if (st == ASM_OK) then
      st = asm_mesh_vertex_count(n, self%ptr)
      ids(1:n) = ids(1:n) + 1_c_int32_t
    end if
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_get_surface_ids

  !> Replaces all vertex positions; xyz(3, vertex_count).
  subroutine mesh_set_vertices(self, xyz, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    real(c_double), intent(in), contiguous :: xyz(:, :)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    if (size(xyz, 1) /= 3) then
      call fail(ASM_E_INVALID_ARGUMENT, 'asm_mesh_t%set_vertices: xyz must have shape (3, n)', stat, msg)
      if (present(errmsg)) errmsg = msg
      return
    end if
    call finish(asm_mesh_set_vertices(self%ptr, xyz, int(size(xyz, 2), c_size_t)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_set_vertices

  !> Area of surface (1-based) or, without it, of all surfaces.
  real(c_double) function mesh_area(self, surface, stat, errmsg) result(v)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(in), optional :: surface
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: s
    logical :: ok
    v = 0
    call surface_index('asm_mesh_t%area', surface, s, ok, stat, msg)
    if (ok) call finish(asm_mesh_area(v, self%ptr, s), stat, msg)
    if (present(errmsg)) errmsg = msg
  end function mesh_area

  !> Enclosed volume of surface (1-based) or of all surfaces.
  real(c_double) function mesh_volume(self, surface, stat, errmsg) result(v)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(in), optional :: surface
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: s
    logical :: ok
    v = 0
    call surface_index('asm_mesh_t%volume', surface, s, ok, stat, msg)
    if (ok) call finish(asm_mesh_volume(v, self%ptr, s), stat, msg)
    if (present(errmsg)) errmsg = msg
  end function mesh_volume

  !> Centroid of the volume enclosed by surface (1-based) or by all.
  function mesh_centroid(self, surface, stat, errmsg) result(c)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(in), optional :: surface
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    real(c_double) :: c(3)
    integer(c_int32_t) :: s
    logical :: ok
    c = 0
    call surface_index('asm_mesh_t%centroid', surface, s, ok, stat, msg)
    if (ok) call finish(asm_mesh_centroid(c, self%ptr, s), stat, msg)
    if (present(errmsg)) errmsg = msg
  end function mesh_centroid

  ! ---------------------------------------------------------------- fields --

  !> Adds a zero field of 1..16 components; flags 0 or ASM_FIELD_CONSERVED.
  subroutine mesh_field_add(self, name, components, flags, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    character(len=*), intent(in) :: name
    integer, intent(in) :: components
    integer, intent(in), optional :: flags
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: f
    f = 0
    if (present(flags)) f = int(flags, c_int32_t)
    call finish(asm_mesh_field_add(self%ptr, to_c(name), int(components, c_int32_t), f), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_field_add

  subroutine mesh_field_remove(self, name, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    character(len=*), intent(in) :: name
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_mesh_field_remove(self%ptr, to_c(name)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_field_remove

  integer function mesh_field_count(self, stat, errmsg) result(n)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_size_t) :: out
    out = 0
    call finish(asm_mesh_field_count(out, self%ptr), stat, msg)
    if (present(errmsg)) errmsg = msg
    n = int(out)
  end function mesh_field_count

  !> Name of field index (1-based).
  function mesh_field_name(self, index, stat, errmsg) result(s)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(in) :: index
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    character(len=:), allocatable :: s
    type(c_ptr) :: out
    integer(c_int32_t) :: st
    s = ''
    if (index < 1) then
      call fail(ASM_E_INVALID_ARGUMENT, 'asm_mesh_t%field_name: field indices start at 1', stat, msg)
      if (present(errmsg)) errmsg = msg
      return
    end if
    st = asm_mesh_field_name(out, self%ptr, int(index - 1, c_size_t))
    if (st == ASM_OK) s = asmesh_string(out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end function mesh_field_name

  integer function mesh_field_components(self, name, stat, errmsg) result(n)
    class(asm_mesh_t), intent(in) :: self
    character(len=*), intent(in) :: name
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: out
    out = 0
    call finish(asm_mesh_field_components(out, self%ptr, to_c(name)), stat, msg)
    if (present(errmsg)) errmsg = msg
    n = int(out)
  end function mesh_field_components

  integer function mesh_field_flags(self, name, stat, errmsg) result(n)
    class(asm_mesh_t), intent(in) :: self
    character(len=*), intent(in) :: name
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: out
    out = 0
    call finish(asm_mesh_field_flags(out, self%ptr, to_c(name)), stat, msg)
    if (present(errmsg)) errmsg = msg
    n = int(out)
  end function mesh_field_flags

  !> Field values, flat (vertex-major), into values(capacity >= n*components).
  subroutine mesh_field_get_1(self, name, values, stat, errmsg)
    class(asm_mesh_t), intent(in) :: self
    character(len=*), intent(in) :: name
    real(c_double), intent(inout), contiguous :: values(:)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_mesh_field_get(values, int(size(values), c_size_t), self%ptr, to_c(name)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_field_get_1

  !> Field values into values(components, capacity >= vertex_count).
  subroutine mesh_field_get_2(self, name, values, stat, errmsg)
    class(asm_mesh_t), intent(in) :: self
    character(len=*), intent(in) :: name
    real(c_double), intent(inout), contiguous :: values(:, :)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: k, st
    st = asm_mesh_field_components(k, self%ptr, to_c(name))
    if (st == ASM_OK .and. k /= size(values, 1)) then
      call fail(ASM_E_INVALID_ARGUMENT, 'asm_mesh_t%field_get: values must have shape (components, n) = (' &
                // itoa(int(k)) // ', n) for field ''' // trim(name) // '''', stat, msg)
      if (present(errmsg)) errmsg = msg
      return
    end if
    if (st == ASM_OK) st = asm_mesh_field_get(values, int(size(values), c_size_t), self%ptr, to_c(name))
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_field_get_2

  !> Sets a field from flat values(vertex_count * components).
  subroutine mesh_field_set_1(self, name, values, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    character(len=*), intent(in) :: name
    real(c_double), intent(in), contiguous :: values(:)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_mesh_field_set(self%ptr, to_c(name), values, int(size(values), c_size_t)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_field_set_1

  !> Sets a field from values(components, vertex_count).
  subroutine mesh_field_set_2(self, name, values, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    character(len=*), intent(in) :: name
    real(c_double), intent(in), contiguous :: values(:, :)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: k, st
    st = asm_mesh_field_components(k, self%ptr, to_c(name))
    if (st == ASM_OK .and. k /= size(values, 1)) then
      call fail(ASM_E_INVALID_ARGUMENT, 'asm_mesh_t%field_set: values must have shape (components, n) = (' &
                // itoa(int(k)) // ', n) for field ''' // trim(name) // '''', stat, msg)
      if (present(errmsg)) errmsg = msg
      return
    end if
    if (st == ASM_OK) st = asm_mesh_field_set(self%ptr, to_c(name), values, int(size(values), c_size_t))
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_field_set_2

  ! -------------------------------------------------------------- metadata --

  subroutine mesh_set_metadata(self, key, value, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    character(len=*), intent(in) :: key, value
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_mesh_set_metadata(self%ptr, to_c(key), to_c(value)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_set_metadata

  !> Removes a metadata entry (asm_mesh_set_metadata with value NULL).
  subroutine mesh_remove_metadata(self, key, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    character(len=*), intent(in) :: key
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_mesh_set_metadata(self%ptr, to_c(key)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_remove_metadata

  function mesh_get_metadata(self, key, stat, errmsg) result(s)
    class(asm_mesh_t), intent(in) :: self
    character(len=*), intent(in) :: key
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    character(len=:), allocatable :: s
    type(c_ptr) :: out
    integer(c_int32_t) :: st
    s = ''
    st = asm_mesh_get_metadata(out, self%ptr, to_c(key))
    if (st == ASM_OK) s = asmesh_string(out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end function mesh_get_metadata

  integer function mesh_metadata_count(self, stat, errmsg) result(n)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_size_t) :: out
    out = 0
    call finish(asm_mesh_metadata_count(out, self%ptr), stat, msg)
    if (present(errmsg)) errmsg = msg
    n = int(out)
  end function mesh_metadata_count

  !> Key of metadata entry index (1-based; entries are sorted by key).
  function mesh_metadata_key(self, index, stat, errmsg) result(s)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(in) :: index
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    character(len=:), allocatable :: s
    type(c_ptr) :: out
    integer(c_int32_t) :: st
    s = ''
    if (index < 1) then
      call fail(ASM_E_INVALID_ARGUMENT, 'asm_mesh_t%metadata_key: metadata indices start at 1', stat, msg)
      if (present(errmsg)) errmsg = msg
      return
    end if
    st = asm_mesh_metadata_key(out, self%ptr, int(index - 1, c_size_t))
    if (st == ASM_OK) s = asmesh_string(out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end function mesh_metadata_key

  ! ------------------------------------------------------------------- I/O --

  !> Reads a mesh file (format ASM_FORMAT_*, default from the extension).
  subroutine mesh_read(self, path, format, params, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    character(len=*), intent(in) :: path
    integer, intent(in), optional :: format
    type(asm_params_t), intent(in), optional :: params
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st, fmt
    type(c_ptr) :: out
    fmt = ASM_FORMAT_AUTO
    if (present(format)) fmt = int(format, c_int32_t)
    st = asm_mesh_read(out, to_c(path), fmt, params_handle(params))
    if (st == ASM_OK) call adopt_mesh(self, out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_read

  !> Writes a mesh file (format ASM_FORMAT_*, default from the extension).
  subroutine mesh_write(self, path, format, params, stat, errmsg)
    class(asm_mesh_t), intent(in) :: self
    character(len=*), intent(in) :: path
    integer, intent(in), optional :: format
    type(asm_params_t), intent(in), optional :: params
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: fmt
    fmt = ASM_FORMAT_AUTO
    if (present(format)) fmt = int(format, c_int32_t)
    call finish(asm_mesh_write(self%ptr, to_c(path), fmt, params_handle(params)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_write

  !> Encodes the mesh as Draco into buffer (allocated here).
  subroutine mesh_encode(self, buffer, params, stat, errmsg)
    class(asm_mesh_t), intent(in) :: self
    integer(c_int8_t), allocatable, intent(out) :: buffer(:)
    type(asm_params_t), intent(in), optional :: params
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: data
    integer(c_size_t) :: n
    integer(c_int8_t), pointer :: view(:)
    data = c_null_ptr
    n = 0
    st = asm_mesh_encode(data, n, self%ptr, params_handle(params))
    if (st == ASM_OK) then
      call c_f_pointer(data, view, [n])
      allocate(buffer(n))
      buffer(:) = view(:)
      call asm_free(data)
    else
      allocate(buffer(0))
    end if
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_encode

  !> Decodes a Draco buffer (from encode or any Draco encoder) into self.
  subroutine mesh_decode(self, buffer, params, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    integer(c_int8_t), intent(in), contiguous :: buffer(:)
    type(asm_params_t), intent(in), optional :: params
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out
    st = asm_mesh_decode(out, buffer, int(size(buffer), c_size_t), params_handle(params))
    if (st == ASM_OK) call adopt_mesh(self, out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_decode

  ! --------------------------------------------------------- restructuring --

  !> Registers a user length scale (one of the L_k of eq. 5) on the mesh: fn
  !> is a bind(C) function with the interface asm_length_scale_fn, called
  !> once per restructure/step (and per geometry of a length quantity and
  !> quality) with the mesh's vertices; user_data (c_loc of a target, e.g.
  !> the program's own array) is passed back to it. At most
  !> ASM_MAX_LENGTH_SCALES (ASM_E_LIMIT beyond). The registration is copied
  !> by assignment, clone_from and merge: user_data must outlive the mesh
  !> and every copy of it (or call %clear_length_scales on the copies).
  subroutine mesh_add_length_scale(self, fn, user_data, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    procedure(asm_length_scale_fn) :: fn
    type(c_ptr), intent(in), optional :: user_data
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    type(c_ptr) :: ud
    ud = c_null_ptr
    if (present(user_data)) ud = user_data
    call finish(asm_mesh_add_length_scale(self%ptr, c_funloc(fn), ud), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_add_length_scale

  !> Removes every length-scale callback of the mesh.
  subroutine mesh_clear_length_scales(self, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_mesh_clear_length_scales(self%ptr), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_clear_length_scales

  !> Restructures the mesh in place (asm_restructure). report (optional)
  !> gets the counts; struct_size is set here. Failures leave the mesh as it
  !> was, except ASM_E_NOT_CONVERGED: the mesh IS restructured (valid, not
  !> fully equilibrated) and report is filled.
  subroutine mesh_restructure(self, params, report, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    type(asm_params_t), intent(in), optional :: params
    type(asm_restructure_report), intent(out), optional :: report
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    type(asm_restructure_report) :: r
    integer(c_int32_t) :: st
    r%struct_size = c_sizeof(r)
    st = asm_restructure(self%ptr, params_handle(params), r)
    if (present(report)) report = r
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_restructure

  !> Components (doubles per vertex) of a geometry quantity ASM_GEOMETRY_*
  !> (0 on failure).
  function asmesh_geometry_components(quantity, stat, errmsg) result(k)
    integer, intent(in) :: quantity
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer :: k
    integer(c_int32_t) :: out
    out = 0
    call finish(asm_geometry_components(out, int(quantity, c_int32_t)), stat, msg)
    if (present(errmsg)) errmsg = msg
    k = int(out)
  end function asmesh_geometry_components

  !> A per-vertex quantity ASM_GEOMETRY_*, flat (vertex-major) into
  !> values(capacity >= vertex_count * components).
  subroutine mesh_geometry_1(self, quantity, values, params, stat, errmsg)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(in) :: quantity
    real(c_double), intent(inout), contiguous :: values(:)
    type(asm_params_t), intent(in), optional :: params
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_mesh_geometry(values, int(size(values), c_size_t), self%ptr, params_handle(params), &
                                  int(quantity, c_int32_t)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_geometry_1

  !> A per-vertex quantity into values(components, capacity >= vertex_count),
  !> e.g. normals(3, n) for ASM_GEOMETRY_NORMALS.
  subroutine mesh_geometry_2(self, quantity, values, params, stat, errmsg)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(in) :: quantity
    real(c_double), intent(inout), contiguous :: values(:, :)
    type(asm_params_t), intent(in), optional :: params
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: k, st
    k = 0
    st = asm_geometry_components(k, int(quantity, c_int32_t))
    if (st == ASM_OK .and. k /= size(values, 1)) then
      call fail(ASM_E_INVALID_ARGUMENT, 'asm_mesh_t%geometry: values must have shape (components, n) = (' &
                // itoa(int(k)) // ', n) for quantity ' // itoa(quantity), stat, msg)
      if (present(errmsg)) errmsg = msg
      return
    end if
    if (st == ASM_OK) st = asm_mesh_geometry(values, int(size(values), c_size_t), self%ptr, &
                                             params_handle(params), int(quantity, c_int32_t))
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_geometry_2

  !> The mesh's quality (asm_mesh_quality) into q; calls the length scales.
  !> q%valence(k + 1) counts the nodes of valence k.
  subroutine mesh_quality(self, q, params, stat, errmsg)
    class(asm_mesh_t), intent(in) :: self
    type(asm_quality), intent(out) :: q
    type(asm_params_t), intent(in), optional :: params
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    q%struct_size = c_sizeof(q)
    call finish(asm_mesh_quality(q, self%ptr, params_handle(params)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_quality

  ! ------------------------------------------------------------- evolution --

  !> Velocity gradient G(i, j), u_i = sum_j G(i, j) x_j, of a named flow
  !> ASM_FLOW_* (zero on failure). A subroutine, not a function: gfortran 12
  !> loses errmsg through array-valued functions.
  subroutine asmesh_flow_gradient(flow, g, stat, errmsg)
    integer, intent(in) :: flow
    real(c_double), intent(out) :: g(3, 3)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    real(c_double) :: flat(9)
    integer(c_int32_t) :: st
    flat = 0
    g = 0
    st = asm_flow_gradient(flat, int(flow, c_int32_t))
    if (st == ASM_OK) g = transpose(reshape(flat, [3, 3]))
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine asmesh_flow_gradient

  !> Simulation time of the mesh (0 after creation; advanced by step).
  real(c_double) function mesh_time(self, stat, errmsg) result(t)
    class(asm_mesh_t), intent(in) :: self
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    t = 0
    call finish(asm_mesh_time(t, self%ptr), stat, msg)
    if (present(errmsg)) errmsg = msg
  end function mesh_time

  !> Sets the simulation time (finite).
  subroutine mesh_set_time(self, time, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    real(c_double), intent(in) :: time
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_mesh_set_time(self%ptr, time), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_set_time

  !> Velocities of a source at the nodes, u(3, capacity >= vertex_count),
  !> without moving them (the full velocity).
  subroutine mesh_velocities(self, velocity, u, params, stat, errmsg)
    class(asm_mesh_t), intent(in) :: self
    type(asm_velocity_t), intent(in) :: velocity
    real(c_double), intent(inout), contiguous :: u(:, :)
    type(asm_params_t), intent(in), optional :: params
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    if (size(u, 1) /= 3) then
      call fail(ASM_E_INVALID_ARGUMENT, 'asm_mesh_t%velocities: u must have shape (3, n)', stat, msg)
      if (present(errmsg)) errmsg = msg
      return
    end if
    call finish(asm_mesh_velocities(u, int(size(u, 2), c_size_t), self%ptr, params_handle(params), &
                                    velocity%ptr), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_velocities

  !> One step of x' = u (Heun) and a restructuring (asm_step); dt = 0 picks
  !> dt = ASM_PARAM_TIME_STEP_FACTOR * l_min. Failures leave the mesh as it
  !> was; report (optional) says what happened.
  subroutine mesh_step(self, velocity, dt, params, report, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    type(asm_velocity_t), intent(in) :: velocity
    real(c_double), intent(in) :: dt
    type(asm_params_t), intent(in), optional :: params
    type(asm_step_report), intent(out), optional :: report
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    type(asm_step_report) :: r
    integer(c_int32_t) :: st
    r%struct_size = c_sizeof(r)
    st = asm_step(self%ptr, params_handle(params), velocity%ptr, dt, r)
    if (present(report)) report = r
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_step

  !> Automatic steps until the mesh time is t_end, at most max_steps
  !> (ASM_E_LIMIT beyond). On a failure the mesh is left after the last
  !> successful step, and report says how far it got.
  subroutine mesh_advance(self, velocity, t_end, max_steps, params, report, stat, errmsg)
    class(asm_mesh_t), intent(inout) :: self
    type(asm_velocity_t), intent(in) :: velocity
    real(c_double), intent(in) :: t_end
    integer, intent(in) :: max_steps
    type(asm_params_t), intent(in), optional :: params
    type(asm_step_report), intent(out), optional :: report
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    type(asm_step_report) :: r
    integer(c_int32_t) :: st
    r%struct_size = c_sizeof(r)
    st = asm_advance(self%ptr, params_handle(params), velocity%ptr, t_end, int(max_steps, c_int64_t), r)
    if (present(report)) report = r
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine mesh_advance

  ! ========================================================== asm_params_t ==

  !> Creates a params object holding the defaults (replacing any held).
  subroutine params_create(self, stat, errmsg)
    class(asm_params_t), intent(inout) :: self
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out
    st = asm_params_create(out)
    if (st == ASM_OK) then
      call asm_params_destroy(self%ptr)
      self%ptr = out
      self%owner = params_addr(self)
    end if
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine params_create

  subroutine params_clone_from(self, source, stat, errmsg)
    class(asm_params_t), intent(inout) :: self
    type(asm_params_t), intent(in) :: source
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out
    st = asm_params_clone(out, source%ptr)
    if (st == ASM_OK) then
      call asm_params_destroy(self%ptr)
      self%ptr = out
      self%owner = params_addr(self)
    end if
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine params_clone_from

  subroutine params_move_from(self, source)
    class(asm_params_t), intent(inout) :: self
    type(asm_params_t), intent(inout) :: source
    type(c_ptr) :: p
    if (c_associated(self%ptr, source%ptr)) return
    p = source%ptr
    source%ptr = c_null_ptr
    source%owner = c_null_ptr
    call asm_params_destroy(self%ptr)
    self%ptr = p
    self%owner = params_addr(self)
  end subroutine params_move_from

  impure elemental subroutine params_destroy(self)
    class(asm_params_t), intent(inout) :: self
    call asm_params_destroy(self%ptr)
    self%ptr = c_null_ptr
    self%owner = c_null_ptr
  end subroutine params_destroy

  logical function params_is_associated(self)
    class(asm_params_t), intent(in) :: self
    params_is_associated = c_associated(self%ptr)
  end function params_is_associated

  function params_get_handle(self) result(p)
    class(asm_params_t), intent(in) :: self
    type(c_ptr) :: p
    p = self%ptr
  end function params_get_handle

  impure elemental subroutine params_assign(lhs, rhs)
    class(asm_params_t), intent(inout) :: lhs
    type(asm_params_t), intent(in) :: rhs
    type(c_ptr) :: copy
    integer(c_int32_t) :: st
    character(len=:), allocatable :: msg
    copy = c_null_ptr
    if (c_associated(rhs%ptr)) then
      st = asm_params_clone(copy, rhs%ptr)
      if (st /= ASM_OK) call fail(st, 'assignment of asm_params_t: ' // asmesh_last_error(), msg=msg)
    end if
    call asm_params_destroy(lhs%ptr)
    lhs%ptr = copy
    lhs%owner = c_null_ptr
    if (c_associated(copy)) lhs%owner = params_addr(lhs)
  end subroutine params_assign

  impure elemental subroutine params_final(self)
    type(asm_params_t), intent(inout) :: self
    if (c_associated(self%ptr) .and. c_associated(self%owner, params_addr(self))) &
      call asm_params_destroy(self%ptr)
    self%ptr = c_null_ptr
    self%owner = c_null_ptr
  end subroutine params_final

  !> Sets a double key (ASM_PARAM_ALPHA, ...); out-of-range values fail
  !> with ASM_E_INVALID_ARGUMENT and the bounds in errmsg.
  subroutine params_set_double(self, key, value, stat, errmsg)
    class(asm_params_t), intent(inout) :: self
    integer, intent(in) :: key
    real(c_double), intent(in) :: value
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_params_set_double(self%ptr, int(key, c_int32_t), value), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine params_set_double

  subroutine params_set_int32(self, key, value, stat, errmsg)
    class(asm_params_t), intent(inout) :: self
    integer, intent(in) :: key
    integer(c_int32_t), intent(in) :: value
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_params_set_int(self%ptr, int(key, c_int32_t), int(value, c_int64_t)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine params_set_int32

  subroutine params_set_int64(self, key, value, stat, errmsg)
    class(asm_params_t), intent(inout) :: self
    integer, intent(in) :: key
    integer(c_int64_t), intent(in) :: value
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_params_set_int(self%ptr, int(key, c_int32_t), value), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine params_set_int64

  !> Reads a double key (an empty asm_params_t reads the defaults).
  real(c_double) function params_get_double(self, key, stat, errmsg) result(v)
    class(asm_params_t), intent(in) :: self
    integer, intent(in) :: key
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    v = 0
    call finish(asm_params_get_double(v, self%ptr, int(key, c_int32_t)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end function params_get_double

  !> Reads an integer key (an empty asm_params_t reads the defaults).
  integer(c_int64_t) function params_get_int(self, key, stat, errmsg) result(v)
    class(asm_params_t), intent(in) :: self
    integer, intent(in) :: key
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    v = 0
    call finish(asm_params_get_int(v, self%ptr, int(key, c_int32_t)), stat, msg)
    if (present(errmsg)) errmsg = msg
  end function params_get_int

  ! ========================================================== asm_series_t ==

  !> Starts a VTK series DIR/PREFIX_000000.vtp ... + DIR/PREFIX.pvd.
  subroutine series_create(self, directory, prefix, stat, errmsg)
    class(asm_series_t), intent(inout) :: self
    character(len=*), intent(in) :: directory, prefix
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out
    st = asm_series_create(out, to_c(directory), to_c(prefix))
    if (st == ASM_OK) then
      call asm_series_destroy(self%ptr)
      self%ptr = out
      self%owner = series_addr(self)
    end if
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine series_create

  !> Writes one frame at time (times must not decrease).
  subroutine series_write(self, mesh, time, stat, errmsg)
    class(asm_series_t), intent(inout) :: self
    type(asm_mesh_t), intent(in) :: mesh
    real(c_double), intent(in) :: time
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    call finish(asm_series_write(self%ptr, mesh%ptr, time), stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine series_write

  subroutine series_move_from(self, source)
    class(asm_series_t), intent(inout) :: self
    type(asm_series_t), intent(inout) :: source
    type(c_ptr) :: p
    if (c_associated(self%ptr, source%ptr)) return
    p = source%ptr
    source%ptr = c_null_ptr
    source%owner = c_null_ptr
    call asm_series_destroy(self%ptr)
    self%ptr = p
    self%owner = series_addr(self)
  end subroutine series_move_from

  !> Frees the series handle (the files stay). Safe to call again.
  impure elemental subroutine series_destroy(self)
    class(asm_series_t), intent(inout) :: self
    call asm_series_destroy(self%ptr)
    self%ptr = c_null_ptr
    self%owner = c_null_ptr
  end subroutine series_destroy

  logical function series_is_associated(self)
    class(asm_series_t), intent(in) :: self
    series_is_associated = c_associated(self%ptr)
  end function series_is_associated

  function series_handle(self) result(p)
    class(asm_series_t), intent(in) :: self
    type(c_ptr) :: p
    p = self%ptr
  end function series_handle

  !> A series cannot be copied (the C API has no clone for it): assigning a
  !> non-empty one stops the program. Assigning an empty one destroys lhs.
  impure elemental subroutine series_assign(lhs, rhs)
    class(asm_series_t), intent(inout) :: lhs
    type(asm_series_t), intent(in) :: rhs
    if (c_associated(rhs%ptr)) &
      error stop 'asmesh: an asm_series_t cannot be copied; use %move_from'
    call asm_series_destroy(lhs%ptr)
    lhs%ptr = c_null_ptr
    lhs%owner = c_null_ptr
  end subroutine series_assign

  impure elemental subroutine series_final(self)
    type(asm_series_t), intent(inout) :: self
    if (c_associated(self%ptr) .and. c_associated(self%owner, series_addr(self))) &
      call asm_series_destroy(self%ptr)
    self%ptr = c_null_ptr
    self%owner = c_null_ptr
  end subroutine series_final

  ! ======================================================== asm_velocity_t ==

  !> Replaces the source held by self with p.
  subroutine adopt_velocity(self, p)
    class(asm_velocity_t), intent(inout) :: self
    type(c_ptr), intent(in) :: p
    call asm_velocity_destroy(self%ptr)
    self%ptr = p
    self%owner = velocity_addr(self)
  end subroutine adopt_velocity

  !> Host linear flow u = u0 + G x (eq. 16), G(i, j) as from
  !> asmesh_flow_gradient (scale it for a rate); u0 defaults to 0.
  subroutine velocity_create_linear(self, gradient, u0, stat, errmsg)
    class(asm_velocity_t), intent(inout) :: self
    real(c_double), intent(in) :: gradient(3, 3)
    real(c_double), intent(in), optional :: u0(3)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out
    out = c_null_ptr
    st = asm_velocity_create_linear(out, row_major(gradient), u0)
    if (st == ASM_OK) call adopt_velocity(self, out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine velocity_create_linear

  !> Host velocities: fn is a bind(C) function with the interface
  !> asm_velocity_fn, called once per stage of a step; user_data (c_loc of a
  !> target) is passed back and must outlive the source. A non-zero return
  !> (or a non-finite velocity) gives ASM_E_CALLBACK, the mesh unchanged.
  subroutine velocity_create_callback(self, fn, user_data, stat, errmsg)
    class(asm_velocity_t), intent(inout) :: self
    procedure(asm_velocity_fn) :: fn
    type(c_ptr), intent(in), optional :: user_data
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out, ud
    out = c_null_ptr
    ud = c_null_ptr
    if (present(user_data)) ud = user_data
    st = asm_velocity_create_callback(out, c_funloc(fn), ud)
    if (st == ASM_OK) call adopt_velocity(self, out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine velocity_create_callback

  !> Drops of viscosity ratio lambda (> 0) with constant tension in the
  !> imposed flow Ca G x (no gradient: no imposed flow), velocities from the
  !> boundary-integral equation (17).
  subroutine velocity_create_drops(self, capillary_number, viscosity_ratio, gradient, stat, errmsg)
    class(asm_velocity_t), intent(inout) :: self
    real(c_double), intent(in) :: capillary_number, viscosity_ratio
    real(c_double), intent(in), optional :: gradient(3, 3)
    integer, intent(out), optional :: stat
    character(len=:), allocatable, intent(out), optional :: errmsg
    character(len=:), allocatable :: msg
    integer(c_int32_t) :: st
    type(c_ptr) :: out
    out = c_null_ptr
    if (present(gradient)) then
      st = asm_velocity_create_drops(out, row_major(gradient), capillary_number, viscosity_ratio)
    else
      st = asm_velocity_create_drops(out, capillary_number=capillary_number, viscosity_ratio=viscosity_ratio)
    end if
    if (st == ASM_OK) call adopt_velocity(self, out)
    call finish(st, stat, msg)
    if (present(errmsg)) errmsg = msg
  end subroutine velocity_create_drops

  subroutine velocity_move_from(self, source)
    class(asm_velocity_t), intent(inout) :: self
    type(asm_velocity_t), intent(inout) :: source
    type(c_ptr) :: p
    if (c_associated(self%ptr, source%ptr)) return
    p = source%ptr
    source%ptr = c_null_ptr
    source%owner = c_null_ptr
    call adopt_velocity(self, p)
  end subroutine velocity_move_from

  !> Frees the source. Safe to call again.
  impure elemental subroutine velocity_destroy(self)
    class(asm_velocity_t), intent(inout) :: self
    call asm_velocity_destroy(self%ptr)
    self%ptr = c_null_ptr
    self%owner = c_null_ptr
  end subroutine velocity_destroy

  logical function velocity_is_associated(self)
    class(asm_velocity_t), intent(in) :: self
    velocity_is_associated = c_associated(self%ptr)
  end function velocity_is_associated

  function velocity_handle(self) result(p)
    class(asm_velocity_t), intent(in) :: self
    type(c_ptr) :: p
    p = self%ptr
  end function velocity_handle

  !> A velocity source cannot be copied (no C clone): assigning a non-empty
  !> one stops the program. Assigning an empty one destroys lhs.
  impure elemental subroutine velocity_assign(lhs, rhs)
    class(asm_velocity_t), intent(inout) :: lhs
    type(asm_velocity_t), intent(in) :: rhs
    if (c_associated(rhs%ptr)) &
      error stop 'asmesh: an asm_velocity_t cannot be copied; use %move_from'
    call asm_velocity_destroy(lhs%ptr)
    lhs%ptr = c_null_ptr
    lhs%owner = c_null_ptr
  end subroutine velocity_assign

  impure elemental subroutine velocity_final(self)
    type(asm_velocity_t), intent(inout) :: self
    if (c_associated(self%ptr) .and. c_associated(self%owner, velocity_addr(self))) &
      call asm_velocity_destroy(self%ptr)
    self%ptr = c_null_ptr
    self%owner = c_null_ptr
  end subroutine velocity_final

  ! ================================================================= misc ==

  pure function itoa(i) result(s)
    integer, intent(in) :: i
    character(len=:), allocatable :: s
    character(len=24) :: buf
    write (buf, '(i0)') i
    s = trim(buf)
  end function itoa

end module asmesh_handles

!> The module programs use: the handle types and asmesh_* functions, the raw
!> C interfaces and ASM_* constants (asmesh_c), and ISO_C_BINDING.
module asmesh
  use, intrinsic :: iso_c_binding
  use asmesh_c
  use asmesh_handles
  implicit none
  public
end module asmesh
