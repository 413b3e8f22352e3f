! fortran.evolve: flows, velocity sources (linear, a bind(C) velocity
! callback with a context through user_data, drops), the mesh's time, step
! and advance; errors as stat/errmsg (a failing callback gives
! ASM_E_CALLBACK and leaves the mesh as it was); and one step of a drop in
! shear against the same calls made in C (support/reference.c), bit for bit.
module evolve_support
  use asmesh
  implicit none

  !> Context of uniform_velocity.
  type :: flow_ctx
    real(c_double) :: u(3) = 0
    integer :: calls = 0
    real(c_double) :: last_time = -1
    integer(c_int) :: fail_with = 0
  end type

contains

  !> u = ctx%u at every point.
  function uniform_velocity(out_u, xyz, n, time, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(out) :: out_u(3, n)
    real(c_double), intent(in) :: xyz(3, n)
    real(c_double), value :: time
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    type(flow_ctx), pointer :: ctx
    integer(c_size_t) :: i
    call c_f_pointer(user_data, ctx)
    ctx%calls = ctx%calls + 1
    ctx%last_time = time
    do i = 1, n
      out_u(:, i) = ctx%u + 0 * xyz(:, i)
    end do
    rc = ctx%fail_with
  end function uniform_velocity

  !> u = (3 z, 0, 0); no context.
  function shear_z_velocity(out_u, xyz, n, time, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(out) :: out_u(3, n)
    real(c_double), intent(in) :: xyz(3, n)
    real(c_double), value :: time
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    out_u(1, :) = 3 * xyz(3, :)
    out_u(2:3, :) = 0
    rc = 0
    if (c_associated(user_data) .or. time < 0) rc = 1
  end function shear_z_velocity

  !> A NaN velocity at point 4: the library refuses it.
  function nan_velocity(out_u, xyz, n, time, user_data) result(rc) bind(C)
    use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan
    integer(c_size_t), value :: n
    real(c_double), intent(out) :: out_u(3, n)
    real(c_double), intent(in) :: xyz(3, n)
    real(c_double), value :: time
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    out_u = 0 * xyz
    out_u(1, 4) = ieee_value(time, ieee_quiet_nan)
    rc = 0
    if (c_associated(user_data)) rc = 1
  end function nan_velocity

  !> Always fails (a length scale that breaks a step).
  function failing_length(out_length, mesh, xyz, normals, curvatures, n, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(inout) :: out_length(n)
    type(c_ptr), value :: mesh
    real(c_double), intent(in) :: xyz(3, n), normals(3, n), curvatures(2, n)
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    out_length = out_length + 0 * (xyz(1, :) + normals(1, :) + curvatures(1, :))
    rc = 9
    if (c_associated(user_data) .or. .not. c_associated(mesh)) rc = 8
  end function failing_length

end module evolve_support

program test_evolve
  use asmesh
  use asmesh_test_support
  use evolve_support
  implicit none

  call test_flows()
  call test_velocities()
  call test_errors()
  call test_step_and_advance()
  call test_velocity_handles()
  call test_drop_against_c()
  call report_done('fortran.evolve')

contains

  subroutine test_flows()
    real(c_double) :: g(3, 3)
    integer :: stat
    character(len=:), allocatable :: errmsg
    call asmesh_flow_gradient(ASM_FLOW_SHEAR, g)
    call check(g(1, 2) == 1 .and. count(g /= 0) == 1, 'shear: u = y e_x, G(1, 2) = 1')
    call asmesh_flow_gradient(ASM_FLOW_PLANAR_EXTENSION, g)
    call check(g(1, 1) == 1 .and. g(2, 2) == -1 .and. count(g /= 0) == 2, 'planar extension')
    call asmesh_flow_gradient(ASM_FLOW_AXISYMMETRIC_STRAIN, g)
    call check(g(1, 1) == -0.5_c_double .and. g(2, 2) == -0.5_c_double .and. g(3, 3) == 1, &
               'axisymmetric strain')
    call asmesh_flow_gradient(ASM_FLOW_NONE, g)
    call check(all(g == 0), 'no flow')
    call asmesh_flow_gradient(17, g, stat=stat, errmsg=errmsg)
    call check(all(g == 0), 'a zero gradient after the failure')
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'flow 17')
  end subroutine test_flows

  subroutine test_velocities()
    type(asm_mesh_t) :: m
    type(asm_velocity_t) :: lin, cb
    type(flow_ctx), target :: ctx
    real(c_double), allocatable :: xyz(:, :), u(:, :)
    real(c_double) :: u0(3), g(3, 3)
    integer :: n, i
    logical :: ok
    call m%create_sphere(1, 1.0_c_double)
    n = m%vertex_count()
    allocate(xyz(3, n), u(3, n + 5))
    call m%get_vertices(xyz)
    u0 = [0.5_c_double, -1.0_c_double, 2.0_c_double]
    call asmesh_flow_gradient(ASM_FLOW_SHEAR, g)
    call lin%create_linear(g, u0)
    call m%velocities(lin, u)
    ok = .true.
    do i = 1, n
      ok = ok .and. u(1, i) == u0(1) + xyz(2, i) .and. u(2, i) == u0(2) .and. u(3, i) == u0(3)
    end do
    call check(ok, 'linear flow u = u0 + G x at the nodes')
    call asmesh_flow_gradient(ASM_FLOW_PLANAR_EXTENSION, g)
    call lin%create_linear(g)
    call m%velocities(lin, u)
    call check(all(u(1, 1:n) == xyz(1, :)) .and. all(u(2, 1:n) == -xyz(2, :)) .and. all(u(3, 1:n) == 0), &
               'planar extension without u0')
    ctx%u = [1.0_c_double, 2.0_c_double, 3.0_c_double]
    call cb%create_callback(uniform_velocity, c_loc(ctx))
    call m%set_time(1.25_c_double)
    call check(m%time() == 1.25_c_double, 'set_time / time')
    call m%velocities(cb, u)
    call check(ctx%calls == 1 .and. ctx%last_time == 1.25_c_double, 'the callback sees the mesh time')
    call check(all(u(1, 1:n) == 1) .and. all(u(2, 1:n) == 2) .and. all(u(3, 1:n) == 3), &
               'the callback velocities')
    call cb%create_callback(shear_z_velocity)
    call m%velocities(cb, u)
    call check(all(u(1, 1:n) == 3 * xyz(3, :)), 'a callback without context')
    call m%destroy()
    call lin%destroy()
    call cb%destroy()
    deallocate(xyz, u)
  end subroutine test_velocities

  subroutine test_errors()
    use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_positive_inf
    type(asm_mesh_t) :: m
    type(asm_velocity_t) :: v, calm
    type(flow_ctx), target :: ctx
    type(asm_step_report) :: r
    real(c_double), allocatable :: xyz(:, :), after(:, :), u(:, :)
    real(c_double) :: g(3, 3)
    integer :: stat, n
    character(len=:), allocatable :: errmsg
    call m%create_sphere(2, 1.0_c_double)
    n = m%vertex_count()
    allocate(xyz(3, n), after(3, n), u(2, n))
    call m%get_vertices(xyz)
    call v%create_drops(0.1_c_double, -1.0_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'viscosity ratio -1')
    call check(.not. v%is_associated(), 'no source after the failure')
    g = 0
    g(2, 3) = ieee_value(g(2, 3), ieee_positive_inf)
    call v%create_linear(g, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'an infinite gradient')
    call m%set_time(ieee_value(g(1, 1), ieee_positive_inf), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'an infinite time')
    g = 0
    call calm%create_linear(g)
    call m%velocities(calm, u, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'velocities into (2, n)', '(3, n)')
    call m%step(calm, -0.1_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'dt -0.1')
    call m%get_vertices(after)
    call check(all(after == xyz) .and. m%time() == 0, 'the mesh is unchanged after a bad dt')
    ! A failing velocity callback: ASM_E_CALLBACK, the mesh unchanged.
    ctx%fail_with = 4
    call v%create_callback(uniform_velocity, c_loc(ctx))
    call m%step(v, 0.01_c_double, report=r, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_CALLBACK, errmsg, 'velocity callback returning 4')
    call check(ctx%calls >= 1, 'the callback was called')
    call m%get_vertices(after)
    call check(all(after == xyz) .and. m%time() == 0 .and. m%vertex_count() == n, &
               'the mesh is unchanged after ASM_E_CALLBACK')
    call v%create_callback(nan_velocity)
    call m%step(v, 0.01_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_CALLBACK, errmsg, 'a NaN velocity')
    ! A failing length scale fails the step too.
    call m%add_length_scale(failing_length)
    call m%step(calm, 0.01_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_CALLBACK, errmsg, 'a failing length scale in a step')
    call m%get_vertices(after)
    call check(all(after == xyz) .and. m%time() == 0, 'unchanged')
    call m%destroy()
    call v%destroy()
    call calm%destroy()
    deallocate(xyz, after, u)
  end subroutine test_errors

  subroutine test_step_and_advance()
    type(asm_mesh_t) :: m
    type(asm_velocity_t) :: right
    type(asm_params_t) :: p
    type(asm_step_report) :: r
    type(flow_ctx), target :: ctx
    real(c_double) :: c(3)
    integer :: stat
    character(len=:), allocatable :: errmsg
    call m%create_sphere(2, 1.0_c_double)
    ctx%u = [1.0_c_double, 0.0_c_double, 0.0_c_double]
    call right%create_callback(uniform_velocity, c_loc(ctx))
    call m%step(right, 0.1_c_double, report=r)
    call check(r%struct_size == c_sizeof(r), 'struct_size set by the wrapper')
    call check(r%steps == 1 .and. r%dt == 0.1_c_double, 'one step of 0.1')
    call check(abs(r%time - 0.1_c_double) < 1d-15 .and. m%time() == r%time, 'time advanced')
    call check(r%vertices == m%vertex_count(), 'report: vertices after')
    c = m%centroid()
    call check_close(c(1), 0.1_c_double, 1d-3, 'the drop moved by u dt')
    call check_close(r%volume, m%volume(), 1d-12, 'report: volume')
    call m%advance(right, 0.3_c_double, 1000, report=r)
    call check(r%steps >= 1 .and. m%time() == 0.3_c_double, 'advance lands on t_end')
    c = m%centroid()
    call check_close(c(1), 0.3_c_double, 1d-2, 'the drop moved to x = 0.3')
    call p%create()
    call p%set_double(ASM_PARAM_TIME_STEP_FACTOR, 1d-3)
    call m%advance(right, 10.0_c_double, 2, p, r, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_LIMIT, errmsg, 'advance beyond max_steps')
    call check(r%steps == 2 .and. m%time() > 0.3_c_double .and. m%time() < 10, &
               'the report says how far it got')
    call m%destroy()
    call right%destroy()
    call p%destroy()
  end subroutine test_step_and_advance

  subroutine test_velocity_handles()
    type(asm_velocity_t) :: a, b, empty
    call a%create_drops(0.1_c_double, 2.0_c_double)
    call check(a%is_associated() .and. c_associated(a%handle()), 'a drops source')
    call b%move_from(a)
    call check(.not. a%is_associated() .and. b%is_associated(), 'move_from')
    b = empty
    call check(.not. b%is_associated(), 'assigning an empty source destroys')
    call a%destroy()
    call a%destroy()
    call b%destroy()
  end subroutine test_velocity_handles

  subroutine test_drop_against_c()
    type(asm_mesh_t) :: m
    type(asm_velocity_t) :: drops
    type(asm_params_t) :: p
    type(asm_step_report) :: r, rc
    real(c_double), allocatable :: xyz(:, :), xyz_c(:, :)
    real(c_double) :: t_c, g(3, 3)
    integer(c_size_t) :: n_c
    integer :: n
    call m%create_sphere(2, 1.0_c_double)
    call p%create()
    call p%set_int(ASM_PARAM_MAX_THREADS, 1)
    call asmesh_flow_gradient(ASM_FLOW_SHEAR, g)
    call drops%create_drops(0.1_c_double, 1.0_c_double, g)
    call m%step(drops, 0.01_c_double, p, r)
    n = m%vertex_count()
    allocate(xyz(3, n), xyz_c(3, 2 * n + 1000))
    call m%get_vertices(xyz)
    rc%struct_size = c_sizeof(rc)
    call check(asmref_drop_step(2_c_int32_t, 0.1_c_double, 1.0_c_double, 0.01_c_double, xyz_c, &
                                int(size(xyz_c, 2), c_size_t), n_c, t_c, rc) == ASM_OK, 'the C reference stepped')
    call check(int(n_c) == n, 'same vertex count as the C API')
    call check(all(bits(xyz) == bits(xyz_c(:, 1:n))), 'same coordinates as the C API, bit for bit')
    call check(m%time() == t_c .and. r%time == rc%time .and. r%time == 0.01_c_double, 'same time')
    call check(r%vertices == rc%vertices .and. r%iterations == rc%iterations .and. &
               r%max_speed == rc%max_speed .and. r%volume == rc%volume .and. &
               r%restructure_converged == rc%restructure_converged, 'the same report as C')
    call check(r%max_speed > 0, 'the drop moves in shear')
    call m%destroy()
    call drops%destroy()
    call p%destroy()
    deallocate(xyz, xyz_c)
  end subroutine test_drop_against_c

end program test_evolve
