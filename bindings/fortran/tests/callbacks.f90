! fortran.callbacks: the radius callback of create_star and the log
! callback, written as bind(C) Fortran procedures with a context passed
! through user_data (c_loc of a derived type); a callback returning
! non-zero gives ASM_E_CALLBACK and leaves the handle as it was.
module callbacks_support
  use asmesh
  implicit none

  !> Context of the radius callback: an ellipsoid's semi-axes, a counter.
  type :: shape_ctx
    real(c_double) :: axes(3) = 1
    integer :: calls = 0
    integer :: directions = 0
    integer(c_int) :: fail_with = 0
  end type

  !> Context of the log callback: what arrived.
  type :: log_ctx
    integer :: count = 0
    integer :: last_level = -1
    character(len=:), allocatable :: text
  end type

contains

  !> r(d) of the ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1.
  function ellipsoid_radius(out_r, dirs, n, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(out) :: out_r(n)
    real(c_double), intent(in) :: dirs(3, n)
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    type(shape_ctx), pointer :: ctx
    integer(c_size_t) :: i
    call c_f_pointer(user_data, ctx)
    ctx%calls = ctx%calls + 1
    ctx%directions = ctx%directions + int(n)
    do i = 1, n
      out_r(i) = 1 / sqrt(sum((dirs(:, i) / ctx%axes)**2))
    end do
    rc = ctx%fail_with
  end function ellipsoid_radius

  !> r = 1.5 everywhere; no context.
  function constant_radius(out_r, dirs, n, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(out) :: out_r(n)
    real(c_double), intent(in) :: dirs(3, n)
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    out_r = 1.5_c_double + 0 * dirs(1, :)
    rc = 0
    if (c_associated(user_data)) rc = 1
  end function constant_radius

  !> Radii must be positive: a negative one makes the library fail.
  function negative_radius(out_r, dirs, n, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(out) :: out_r(n)
    real(c_double), intent(in) :: dirs(3, n)
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    out_r = -1 + 0 * dirs(1, :)
    rc = 0
    if (c_associated(user_data)) rc = 0
  end function negative_radius

  subroutine collect_log(level, message, user_data) bind(C)
    integer(c_int32_t), value :: level
    type(c_ptr), value :: message
    type(c_ptr), value :: user_data
    type(log_ctx), pointer :: ctx
    call c_f_pointer(user_data, ctx)
    ctx%count = ctx%count + 1
    ctx%last_level = level
    if (.not. allocated(ctx%text)) ctx%text = ''
    ctx%text = ctx%text // asmesh_string(message) // new_line('a')
  end subroutine collect_log

end module callbacks_support

program test_callbacks
  use asmesh
  use asmesh_test_support
  use callbacks_support
  implicit none
  real(c_double), parameter :: pi = acos(-1.0_c_double)

  call test_star()
  call test_failing_callback()
  call test_log()
  call report_done('fortran.callbacks')

contains

  subroutine test_star()
    type(asm_mesh_t) :: m
    type(shape_ctx), target :: ctx
    real(c_double) :: c(3)
    ctx%axes = [2.0_c_double, 1.0_c_double, 0.5_c_double]
    call m%create_star(3, ellipsoid_radius, c_loc(ctx))
    call check(ctx%calls == 1, 'the radius callback is called once')
    call check(ctx%directions == m%vertex_count(), 'with all directions at once')
    call check(m%vertex_count() == 642, 'star level 3 has 642 vertices')
    call check_close(m%volume(), 4 * pi / 3, 5d-2, 'volume of the star-shaped ellipsoid')
    call m%create_star(2, constant_radius, center=[1.0_c_double, 0.0_c_double, -1.0_c_double])
    c = m%centroid()
    call check_close(c(1), 1.0_c_double, 1d-12, 'centre x of the star')
    call check_close(c(3), -1.0_c_double, 1d-12, 'centre z of the star')
    call check_close(m%volume(), 4 * pi / 3 * 1.5_c_double**3, 5d-2, 'volume of the r = 1.5 star')
    call m%destroy()
  end subroutine test_star

  subroutine test_failing_callback()
    type(asm_mesh_t) :: m
    type(shape_ctx), target :: ctx
    integer :: stat
    character(len=:), allocatable :: errmsg
    call m%create_sphere(1, 1.0_c_double)
    ctx%fail_with = 7
    call m%create_star(2, ellipsoid_radius, c_loc(ctx), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_CALLBACK, errmsg, 'callback returning 7', 'radius callback', '7')
    call check(ctx%calls == 1, 'the failing callback was called')
    call check(m%vertex_count() == 42, 'the handle keeps its old mesh after ASM_E_CALLBACK')
    ! Any non-zero value (here 1, chosen by the callback from user_data).
    call m%create_star(1, constant_radius, c_loc(ctx), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_CALLBACK, errmsg, 'callback returning 1')
    ! Invalid radii are the library's check.
    call m%create_star(1, negative_radius, stat=stat, errmsg=errmsg)
    call check(stat /= ASM_OK, 'negative radii are rejected')
    call check(len(errmsg) > 0, 'with a message')
    call m%destroy()
  end subroutine test_failing_callback

  subroutine test_log()
    type(asm_mesh_t) :: a, b, c
    type(log_ctx), target :: ctx
    integer :: stat, before
    character(len=:), allocatable :: errmsg
    call asmesh_set_log_callback(collect_log, ASM_LOG_DEBUG, c_loc(ctx))
    ! Failures are logged at ASM_LOG_DEBUG.
    call a%create_sphere(-2, 1.0_c_double, stat=stat, errmsg=errmsg)
    call check(stat == ASM_E_INVALID_ARGUMENT, 'a failure to log')
    call check(ctx%count >= 1, 'the log callback received the failure')
    call check(ctx%last_level == ASM_LOG_DEBUG, 'at ASM_LOG_DEBUG')
    call check(contains_text(ctx%text, 'subdivisions'), 'with the message: ' // ctx%text)
    ! Merging meshes whose fields differ logs a warning.
    call a%create_sphere(1, 1.0_c_double)
    call b%create_sphere(0, 1.0_c_double, center=[4.0_c_double, 0.0_c_double, 0.0_c_double])
    call a%field_add('only_in_a', 1)
    call asmesh_set_log_callback(collect_log, ASM_LOG_WARNING, c_loc(ctx))
    before = ctx%count
    call c%merge(a, b)
    call check(ctx%count == before + 1, 'merge logged one warning')
    call check(ctx%last_level == ASM_LOG_WARNING, 'at ASM_LOG_WARNING')
    call check(contains_text(ctx%text, 'only_in_a'), 'naming the field')
    call check(c%field_count() == 0, 'the field was dropped')
    ! Debug messages are now filtered out.
    before = ctx%count
    call a%create_sphere(-2, 1.0_c_double, stat=stat)
    call check(ctx%count == before, 'messages above max_level are not delivered')
    ! Removed: nothing arrives any more.
    call asmesh_set_log_callback()
    call c%merge(a, b)
    call check(ctx%count == before, 'no messages after removing the callback')
    call a%destroy()
    call b%destroy()
    call c%destroy()
  end subroutine test_log

end program test_callbacks
