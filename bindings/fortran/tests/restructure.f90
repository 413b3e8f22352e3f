! fortran.restructure: length-scale callbacks (bind(C) functions with a
! context through user_data), restructure, geometry and quality; errors as
! stat/errmsg (a failing callback gives ASM_E_CALLBACK and leaves the mesh
! as it was); the report structs' layouts against the C compiler's; and a
! restructured sphere against the same calls made in C (support/reference.c),
! bit for bit.
module restructure_support
  use asmesh
  implicit none

  !> Context of strain_length: the program's own per-node array.
  type :: strain_ctx
    real(c_double), allocatable :: strain(:)
    integer :: calls = 0
    integer(c_int) :: fail_with = 0
  end type

contains

  !> L = 0.3 / (1 + 4 |strain|) from the context's array.
  function strain_length(out_length, mesh, xyz, normals, curvatures, n, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(inout) :: out_length(n)
    type(c_ptr), value :: mesh
    real(c_double), intent(in) :: xyz(3, n), normals(3, n), curvatures(2, n)
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    type(strain_ctx), pointer :: ctx
    call c_f_pointer(user_data, ctx)
    ctx%calls = ctx%calls + 1
    rc = ctx%fail_with
    if (rc /= 0) return
    if (size(ctx%strain) /= int(n) .or. .not. c_associated(mesh)) then
      rc = 2
      return
    end if
    out_length = 0.3_c_double / (1 + 4 * abs(ctx%strain)) + 0 * (xyz(1, :) + normals(1, :) + curvatures(1, :))
  end function strain_length

  !> L = 0.05 on the upper half (z > 0), no bound elsewhere; no context.
  function pole_length(out_length, mesh, xyz, normals, curvatures, n, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(inout) :: out_length(n)
    type(c_ptr), value :: mesh
    real(c_double), intent(in) :: xyz(3, n), normals(3, n), curvatures(2, n)
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    integer(c_size_t) :: i
    rc = 0
    if (c_associated(user_data) .or. .not. c_associated(mesh)) rc = 1
    do i = 1, n
      if (.not. (out_length(i) > huge(1.0_c_double))) rc = 3   ! arrives as +Inf
      if (xyz(3, i) > 0) out_length(i) = 0.05_c_double + 0 * (normals(1, i) + curvatures(1, i))
    end do
  end function pole_length

  !> Writes a negative length at vertex 7 (0-based): the library refuses it.
  function negative_length(out_length, mesh, xyz, normals, curvatures, n, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(inout) :: out_length(n)
    type(c_ptr), value :: mesh
    real(c_double), intent(in) :: xyz(3, n), normals(3, n), curvatures(2, n)
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    out_length(8) = -1 + 0 * (xyz(1, 1) + normals(1, 1) + curvatures(1, 1))
    rc = 0
    if (c_associated(user_data) .or. .not. c_associated(mesh)) rc = 1
  end function negative_length

  !> Reads the length scale from the mesh's own field 'h' (raw C query on
  !> the mesh argument).
  function field_length(out_length, mesh, xyz, normals, curvatures, n, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(inout) :: out_length(n)
    type(c_ptr), value :: mesh
    real(c_double), intent(in) :: xyz(3, n), normals(3, n), curvatures(2, n)
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    rc = 0
    if (c_associated(user_data)) rc = 1
    if (asm_mesh_field_get(out_length, n, mesh, 'h' // c_null_char) /= ASM_OK) rc = 4
    out_length = out_length + 0 * (xyz(1, :) + normals(1, :) + curvatures(1, :))
  end function field_length

end module restructure_support

program test_restructure
  use asmesh
  use asmesh_test_support
  use restructure_support
  implicit none

  call test_layouts()
  call test_length_scale_and_geometry()
  call test_errors()
  call test_copies_share_registrations()
  call test_against_c()
  call report_done('fortran.restructure')

contains

  !> The byte offset of a component from the start of its struct.
  integer function offset(base, component)
    type(c_ptr), intent(in) :: base, component
    offset = int(transfer(component, 0_c_intptr_t) - transfer(base, 0_c_intptr_t))
  end function offset

  subroutine check_layout(which, name, size_f, offsets_f)
    integer, intent(in) :: which
    character(len=*), intent(in) :: name
    integer(c_size_t), intent(in) :: size_f
    integer, intent(in) :: offsets_f(:)
    integer(c_size_t) :: size_c, off(32), n
    integer :: i
    n = asmref_layout(int(which, c_int32_t), size_c, off, 32_c_size_t)
    call check(n == size(offsets_f), name // ': as many components as C has fields')
    call check(size_f == size_c, name // ': c_sizeof equals C sizeof')
    do i = 1, int(n)
      call check(offsets_f(i) == int(off(i)), name // ': offset of component ' // achar(48 + i / 10) // &
                 achar(48 + mod(i, 10)) // ' equals C offsetof')
    end do
  end subroutine check_layout

  subroutine test_layouts()
    type(asm_restructure_report), target :: r
    type(asm_quality), target :: q
    type(asm_step_report), target :: s
    type(c_ptr) :: b
    b = c_loc(r)
    call check_layout(1, 'asm_restructure_report', c_sizeof(r), [ &
      offset(b, c_loc(r%struct_size)), offset(b, c_loc(r%nodes_in)), offset(b, c_loc(r%nodes_out)), &
      offset(b, c_loc(r%nodes_added)), offset(b, c_loc(r%nodes_removed)), offset(b, c_loc(r%flips)), &
      offset(b, c_loc(r%relax_iterations)), offset(b, c_loc(r%passes)), offset(b, c_loc(r%converged)), &
      offset(b, c_loc(r%energy_before)), offset(b, c_loc(r%energy_after)), offset(b, c_loc(r%max_tension)), &
      offset(b, c_loc(r%max_speed)), offset(b, c_loc(r%target_nodes)), offset(b, c_loc(r%seconds)), &
      offset(b, c_loc(r%kept_nodes))])
    b = c_loc(q)
    call check_layout(2, 'asm_quality', c_sizeof(q), [ &
      offset(b, c_loc(q%struct_size)), offset(b, c_loc(q%vertices)), offset(b, c_loc(q%triangles)), &
      offset(b, c_loc(q%edge_ratio_mean)), offset(b, c_loc(q%edge_ratio_std)), &
      offset(b, c_loc(q%edge_ratio_min)), offset(b, c_loc(q%edge_ratio_max)), &
      offset(b, c_loc(q%min_angle_deg)), offset(b, c_loc(q%max_angle_deg)), offset(b, c_loc(q%energy)), &
      offset(b, c_loc(q%target_nodes)), offset(b, c_loc(q%valence))])
    b = c_loc(s)
    call check_layout(3, 'asm_step_report', c_sizeof(s), [ &
      offset(b, c_loc(s%struct_size)), offset(b, c_loc(s%time)), offset(b, c_loc(s%dt)), &
      offset(b, c_loc(s%steps)), offset(b, c_loc(s%vertices)), offset(b, c_loc(s%iterations)), &
      offset(b, c_loc(s%residual)), offset(b, c_loc(s%max_speed)), offset(b, c_loc(s%volume)), &
      offset(b, c_loc(s%nodes_added)), offset(b, c_loc(s%nodes_removed)), offset(b, c_loc(s%flips)), &
      offset(b, c_loc(s%restructure_converged)), offset(b, c_loc(s%reserved_)), &
      offset(b, c_loc(s%seconds_velocity)), offset(b, c_loc(s%seconds_restructure))])
  end subroutine test_layouts

  subroutine test_length_scale_and_geometry()
    type(asm_mesh_t) :: m
    type(asm_quality) :: q
    real(c_double), allocatable :: xyz(:, :), l(:), nrm(:, :), curv(:, :), gap(:)
    integer :: i, n
    call m%create_sphere(2, 1.0_c_double)
    n = m%vertex_count()
    allocate(xyz(3, n), l(n), nrm(3, n), curv(2, n), gap(n))
    call m%get_vertices(xyz)
    call m%add_length_scale(pole_length)
    call m%geometry(ASM_GEOMETRY_LENGTH_SCALE, l)
    do i = 1, n
      if (xyz(3, i) > 0) then
        call check(l(i) <= 0.05_c_double, 'the callback bounds L on the upper half')
      else
        call check(l(i) > 0.05_c_double, 'and only there')
      end if
    end do
    call check(asmesh_geometry_components(ASM_GEOMETRY_NORMALS) == 3, 'normals have 3 components')
    call check(asmesh_geometry_components(ASM_GEOMETRY_CURVATURES) == 2, 'curvatures have 2')
    call check(asmesh_geometry_components(ASM_GEOMETRY_DENSITY) == 1, 'density has 1')
    call m%geometry(ASM_GEOMETRY_NORMALS, nrm)
    call check(all(abs(sum(nrm * xyz, dim=1) - 1) < 1d-2), 'normals of the unit sphere are x')
    call m%geometry(ASM_GEOMETRY_CURVATURES, curv)
    call check(all(abs(curv - 1) < 0.1_c_double), 'curvatures of the unit sphere are 1')
    call m%geometry(ASM_GEOMETRY_GAP, gap)
    call check(all(gap > huge(1.0_c_double)), 'one surface: no gap')
    call m%quality(q)
    call check(q%struct_size == c_sizeof(q), 'struct_size set by the wrapper')
    call check(q%vertices == n, 'quality counts the vertices')
    call check(sum(q%valence) == n, 'the valence histogram counts every node')
    call check(q%valence(6) + q%valence(7) == n, 'icosahedral sphere: Nc = 5 or 6')
    call check(q%min_angle_deg > 0 .and. q%max_angle_deg < 180, 'angles')
    call m%clear_length_scales()
    call m%geometry(ASM_GEOMETRY_LENGTH_SCALE, l)
    call check(all(l > 0.05_c_double), 'cleared: the callback no longer bounds L')
    call m%destroy()
    deallocate(xyz, l, nrm, curv, gap)
  end subroutine test_length_scale_and_geometry

  subroutine test_errors()
    type(asm_mesh_t) :: m
    type(asm_params_t) :: p
    type(asm_restructure_report) :: r
    type(strain_ctx), target :: ctx
    real(c_double), allocatable :: xyz(:, :), after(:, :), wrong(:, :), l(:)
    integer :: stat, k, n
    character(len=:), allocatable :: errmsg
    call m%create_sphere(2, 1.0_c_double)
    n = m%vertex_count()
    allocate(xyz(3, n), after(3, n), wrong(2, n), l(n))
    call m%get_vertices(xyz)
    ! Bad arguments.
    k = asmesh_geometry_components(99, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'geometry quantity 99')
    call m%geometry(ASM_GEOMETRY_NORMALS, wrong, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'normals into (2, n)', '(3, n)')
    call m%geometry(99, l, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'geometry of quantity 99')
    call p%create()
    call p%set_double(ASM_PARAM_ALPHA, -0.3_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'alpha -0.3', 'alpha')
    call p%set_int(ASM_PARAM_MAX_VERTICES, 20)
    call m%restructure(p, r, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_LIMIT, errmsg, 'restructure beyond max_vertices')
    call m%get_vertices(after)
    call check(all(after == xyz), 'the mesh is unchanged after ASM_E_LIMIT')
    ! A failing callback: ASM_E_CALLBACK, the mesh unchanged.
    allocate(ctx%strain(n))
    ctx%strain = 0
    ctx%fail_with = 3
    call m%add_length_scale(strain_length, c_loc(ctx))
    call m%restructure(stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_CALLBACK, errmsg, 'length-scale callback returning 3')
    call check(ctx%calls == 1, 'the callback was called once')
    call m%get_vertices(after)
    call check(all(after == xyz) .and. m%vertex_count() == n, 'the mesh is unchanged after ASM_E_CALLBACK')
    call m%geometry(ASM_GEOMETRY_LENGTH_SCALE, l, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_CALLBACK, errmsg, 'geometry with the failing callback')
    ! Lengths <= 0 are the library's check, naming the vertex.
    call m%clear_length_scales()
    call m%add_length_scale(negative_length)
    call m%restructure(stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_CALLBACK, errmsg, 'a negative length', '7')
    call m%get_vertices(after)
    call check(all(after == xyz), 'the mesh is unchanged after a bad length')
    ! At most ASM_MAX_LENGTH_SCALES registrations.
    call m%clear_length_scales()
    do k = 1, ASM_MAX_LENGTH_SCALES
      call m%add_length_scale(pole_length)
    end do
    call m%add_length_scale(pole_length, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_LIMIT, errmsg, 'one length scale too many')
    ! A callback that reads the mesh's own field.
    call m%clear_length_scales()
    call m%field_add('h', 1)
    l = 0.125_c_double
    call m%field_set('h', l)
    call m%add_length_scale(field_length)
    l = 0
    call m%geometry(ASM_GEOMETRY_LENGTH_SCALE, l)
    call check(all(l <= 0.125_c_double) .and. all(l > 0), 'L from the mesh field h')
    call m%destroy()
    call p%destroy()
    deallocate(xyz, after, wrong, l)
  end subroutine test_errors

  !> Assignment and merge copy the registrations (the C library does): the
  !> copies call the same callback with the same user_data.
  subroutine test_copies_share_registrations()
    type(asm_mesh_t) :: a, b, c, other
    type(strain_ctx), target :: ctx
    real(c_double), allocatable :: l(:)
    integer :: stat
    character(len=:), allocatable :: errmsg
    call a%create_sphere(1, 1.0_c_double)
    allocate(ctx%strain(a%vertex_count()), l(a%vertex_count()))
    ctx%strain = 1
    call a%add_length_scale(strain_length, c_loc(ctx))
    b = a
    call b%geometry(ASM_GEOMETRY_LENGTH_SCALE, l)
    call check(ctx%calls == 1, 'the copy calls the callback')
    call check(all(l <= 0.3_c_double / 5), 'with the same context')
    call b%clear_length_scales()
    call b%geometry(ASM_GEOMETRY_LENGTH_SCALE, l)
    call check(ctx%calls == 1, 'cleared on the copy')
    call a%geometry(ASM_GEOMETRY_LENGTH_SCALE, l)
    call check(ctx%calls == 2, 'still registered on the original')
    call other%create_sphere(1, 0.5_c_double, [3.0_c_double, 0.0_c_double, 0.0_c_double])
    call c%merge(a, other)
    deallocate(l)
    allocate(l(c%vertex_count()))
    ctx%fail_with = 5
    call c%geometry(ASM_GEOMETRY_LENGTH_SCALE, l, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_CALLBACK, errmsg, 'the merge holds a''s callback')
    call check(ctx%calls == 3, 'the merge called it')
    call a%destroy()
    call b%destroy()
    call c%destroy()
    call other%destroy()
    deallocate(l)
  end subroutine test_copies_share_registrations

  subroutine test_against_c()
    type(asm_mesh_t) :: m
    type(asm_params_t) :: p
    type(asm_restructure_report) :: r, rc
    real(c_double), allocatable :: xyz(:, :), xyz_c(:, :)
    integer(c_size_t) :: n_c
    integer :: n
    call m%create_sphere(3, 1.0_c_double)
    call p%create()
    call p%set_double(ASM_PARAM_ALPHA, 0.3_c_double)
    call p%set_int(ASM_PARAM_MAX_THREADS, 1)
    call m%restructure(p, r)
    n = m%vertex_count()
    allocate(xyz(3, n), xyz_c(3, 2 * n + 1000))
    call m%get_vertices(xyz)
    rc%struct_size = c_sizeof(rc)
    call check(asmref_restructure_sphere(3_c_int32_t, 0.3_c_double, xyz_c, int(size(xyz_c, 2), c_size_t), &
                                         n_c, rc) == ASM_OK, 'the C reference restructured')
    call check(int(n_c) == n, 'same vertex count as the C API')
    call check(all(bits(xyz) == bits(xyz_c(:, 1:n))), 'same coordinates as the C API, bit for bit')
    call check(r%nodes_in == 642 .and. r%nodes_out == n, 'report: nodes in and out')
    call check(r%nodes_out < 642 .and. r%passes >= 1, 'alpha 0.3 coarsens level 3')
    call check(r%nodes_added == rc%nodes_added .and. r%nodes_removed == rc%nodes_removed .and. &
               r%flips == rc%flips .and. r%passes == rc%passes .and. r%converged == rc%converged, &
               'the same report counts as C')
    call check(r%energy_after == rc%energy_after .and. r%target_nodes == rc%target_nodes, &
               'the same report energies as C')
    call m%destroy()
    call p%destroy()
    deallocate(xyz, xyz_c)
  end subroutine test_against_c

end program test_restructure
