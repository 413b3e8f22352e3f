! fortran.mesh: every mesh, field, metadata and parameter wrapper, and the
! free functions (version, status names, parameter queries).
program test_mesh
  use asmesh
  use asmesh_test_support
  implicit none
  real(c_double), parameter :: pi = acos(-1.0_c_double)

  call test_version_and_status()
  call test_create_from_arrays()
  call test_generators()
  call test_clone_merge_move()
  call test_fields()
  call test_metadata()
  call test_params()
  call report_done('fortran.mesh')

contains

  subroutine test_version_and_status()
    character(len=:), allocatable :: v
    integer :: major, minor, patch, dot1, dot2
    v = asmesh_version_string()
    dot1 = index(v, '.')
    dot2 = index(v, '.', back=.true.)
    call check(dot1 > 1 .and. dot2 > dot1, 'version string ' // v // ' is MAJOR.MINOR.PATCH')
    read (v(1:dot1 - 1), *) major
    read (v(dot1 + 1:dot2 - 1), *) minor
    read (v(dot2 + 1:), *) patch
    call check(asmesh_version() == major * 10000 + minor * 100 + patch, 'asmesh_version matches the string')
    call check(asmesh_status_string(ASM_OK) == 'ASM_OK', 'status name of ASM_OK')
    call check(asmesh_status_string(ASM_E_INVALID_MESH) == 'ASM_E_INVALID_MESH', 'status name of ASM_E_INVALID_MESH')
    call check(asmesh_status_string(ASM_E_NOT_FOUND) == 'ASM_E_NOT_FOUND', 'status name of ASM_E_NOT_FOUND')
    call check(asmesh_string(c_null_ptr) == '', 'asmesh_string(NULL) is empty')
  end subroutine test_version_and_status

  subroutine test_create_from_arrays()
    type(asm_mesh_t) :: mesh
    real(c_double) :: mesh_area, params_create   ! the module's specific names do not leak
    real(c_double) :: xyz(3, 4), back(3, 10), c(3)
    integer(c_int32_t) :: tri(3, 4), tback(3, 6), ids(8)
    integer :: stat
    character(len=:), allocatable :: errmsg
    call tetrahedron(xyz, tri)
    call check(.not. mesh%is_associated(), 'a new handle is empty')
    call mesh%create(xyz, tri, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_OK, errmsg, 'create tetrahedron')
    call check(errmsg == '', 'errmsg is empty on success')
    call check(mesh%is_associated(), 'handle holds a mesh')
    call check(c_associated(mesh%handle()), 'handle() is the C pointer')
    call check(mesh%vertex_count() == 4, 'vertex count')
    call check(mesh%triangle_count() == 4, 'triangle count')
    call check(mesh%surface_count() == 1, 'surface count')
    call check_close(mesh%volume(), 1.0_c_double / 6, 1d-14, 'tetrahedron volume')
    mesh_area = mesh%area()
    params_create = mesh_area
    call check_close(params_create, 1.5_c_double + sqrt(3.0_c_double) / 2, 1d-14, 'tetrahedron area')
    call check_close(mesh%area(surface=1), mesh%area(), 1d-14, 'area of surface 1')
    call check_close(mesh%volume(surface=ASM_ALL_SURFACES), 1.0_c_double / 6, 1d-14, 'volume, all surfaces')
    c = mesh%centroid()
    call check_close(c(1), 0.25_c_double, 1d-14, 'centroid x')
    call check_close(c(3), 0.25_c_double, 1d-14, 'centroid z')
    c = mesh%centroid(surface=1)
    call check_close(c(2), 0.25_c_double, 1d-14, 'centroid y, surface 1')

    ! Larger work arrays than needed: only the first columns are written.
    back = -7
    call mesh%get_vertices(back)
    call check(all(back(:, 1:4) == xyz), 'vertices come back unchanged')
    call check(all(back(:, 5:) == -7), 'columns past the vertex count are untouched')
    tback = -7
    call mesh%get_triangles(tback)
    call check(all(tback(:, 1:4) == tri), 'triangles come back 1-based')
    call check(all(tback(:, 5:) == -7), 'columns past the triangle count are untouched')
    ids = -7
    call mesh%get_surface_ids(ids)
    call check(all(ids(1:4) == 1), 'surface ids are 1-based')
    call check(all(ids(5:) == -7), 'entries past the vertex count are untouched')

    ! Sections of the work arrays are fine too.
    back(:, 1:4) = 2 * xyz
    call mesh%set_vertices(back(:, 1:4))
    call check_close(mesh%volume(), 8.0_c_double / 6, 1d-13, 'volume after scaling by 2')
    call mesh%get_vertices(back(:, 1:4))
    call check(all(back(:, 1:4) == 2 * xyz), 'set_vertices then get_vertices')

    ! Too small a buffer is an error, not an overflow.
    call mesh%get_vertices(back(:, 1:3), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'get_vertices with capacity 3', 'capacity')
    call mesh%get_triangles(tback(:, 1:2), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'get_triangles with capacity 2', 'capacity')
    call check(all(tback(:, 1:2) == tri(:, 1:2)), 'a failed get_triangles leaves the buffer as it was')
    call mesh%get_surface_ids(ids(1:2), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'get_surface_ids with capacity 2', 'capacity')
    call mesh%destroy()
    call check(.not. mesh%is_associated(), 'destroyed handle is empty')
  end subroutine test_create_from_arrays

  subroutine test_generators()
    type(asm_mesh_t) :: s, e
    real(c_double) :: c(3)
    call s%create_sphere(3, 1.0_c_double)
    call check(s%vertex_count() == 642, 'sphere level 3 has 642 vertices')
    call check(s%triangle_count() == 1280, 'sphere level 3 has 1280 triangles')
    call check_close(s%volume(), 4 * pi / 3, 2d-2, 'sphere volume')
    call s%create_sphere(1, 2.0_c_double, center=[1.0_c_double, 2.0_c_double, 3.0_c_double])
    call check(s%vertex_count() == 42, 'create_sphere replaces the mesh held')
    c = s%centroid()
    call check_close(c(1), 1.0_c_double, 1d-12, 'centered sphere x')
    call check_close(c(2), 2.0_c_double, 1d-12, 'centered sphere y')
    call check_close(c(3), 3.0_c_double, 1d-12, 'centered sphere z')
    call e%create_ellipsoid(3, 2.0_c_double, 1.0_c_double, 0.5_c_double)
    call check_close(e%volume(), 4 * pi / 3, 3d-2, 'ellipsoid volume')
    call e%create_ellipsoid(2, 1.0_c_double, 1.0_c_double, 1.0_c_double, center=[5.0_c_double, 0.0_c_double, 0.0_c_double])
    c = e%centroid()
    call check_close(c(1), 5.0_c_double, 1d-12, 'centered ellipsoid x')
    call s%destroy()
    call e%destroy()
  end subroutine test_generators

  subroutine test_clone_merge_move()
    type(asm_mesh_t) :: a, b, c, d
    integer(c_int32_t) :: ids(42 + 12)
    real(c_double) :: v
    call a%create_sphere(1, 1.0_c_double)
    call b%create_sphere(0, 0.5_c_double, center=[3.0_c_double, 0.0_c_double, 0.0_c_double])
    call c%clone_from(a)
    call check(c%vertex_count() == 42 .and. c%is_associated(), 'clone_from copies')
    call check(.not. c_associated(c%handle(), a%handle()), 'a clone is a different mesh')
    call d%merge(a, b)
    call check(d%surface_count() == 2, 'merged mesh has two surfaces')
    call check(d%vertex_count() == 54, 'merged vertex count')
    call check_close(d%volume(), a%volume() + b%volume(), 1d-12, 'merged volume is the sum')
    call check_close(d%volume(surface=2), b%volume(), 1d-12, 'volume of surface 2 is that of b')
    call check_close(d%area(surface=1), a%area(), 1d-12, 'area of surface 1 is that of a')
    call d%get_surface_ids(ids)
    call check(all(ids(1:42) == 1) .and. all(ids(43:) == 2), 'surface ids of the merged mesh are 1 and 2')
    v = d%volume()
    call c%move_from(d)
    call check(.not. d%is_associated(), 'move_from empties the source')
    call check_close(c%volume(), v, 1d-15, 'move_from moves the mesh')
    call c%move_from(c)
    call check(c%is_associated(), 'moving a handle into itself keeps it')
    call a%destroy()
    call b%destroy()
    call c%destroy()
  end subroutine test_clone_merge_move

  subroutine test_fields()
    type(asm_mesh_t) :: m
    real(c_double), allocatable :: vel(:, :), conc(:), back2(:, :), back1(:)
    integer :: n, i, stat
    character(len=:), allocatable :: errmsg
    character(len=32) :: padded
    call m%create_sphere(1, 1.0_c_double)
    n = m%vertex_count()
    call check(m%field_count() == 0, 'no fields at first')
    call m%field_add('velocity', 3)
    padded = 'surfactant'     ! blank-padded fixed-length names work
    call m%field_add(padded, 1, flags=ASM_FIELD_CONSERVED)
    call check(m%field_count() == 2, 'two fields')
    call check(m%field_components('velocity') == 3, 'velocity has 3 components')
    call check(m%field_components(padded) == 1, 'surfactant has 1 component')
    call check(m%field_flags('velocity') == 0, 'velocity flags')
    call check(m%field_flags('surfactant') == ASM_FIELD_CONSERVED, 'surfactant is conserved')
    call check((m%field_name(1) == 'velocity' .and. m%field_name(2) == 'surfactant') .or. &
               (m%field_name(2) == 'velocity' .and. m%field_name(1) == 'surfactant'), 'field names')
    allocate(vel(3, n), conc(n), back2(3, n), back1(n))
    back2 = 1
    call m%field_get('velocity', back2)
    call check(all(back2 == 0), 'a new field is zero')
    do i = 1, n
      vel(:, i) = [real(i, c_double), -real(i, c_double), 0.5_c_double * i]
      conc(i) = 1 + 0.01_c_double * i
    end do
    call m%field_set('velocity', vel)
    call m%field_set('surfactant', conc)
    call m%field_get('velocity', back2)
    call check(all(back2 == vel), 'velocity (3, n) round trip')
    call m%field_get('surfactant', back1)
    call check(all(back1 == conc), 'surfactant (n) round trip')
    deallocate(back1)
    allocate(back1(3 * n))
    call m%field_get('velocity', back1)
    call check(all(back1 == reshape(vel, [3 * n])), 'flat view is vertex-major')
    call m%field_set('velocity', 2 * back1)
    call m%field_get('velocity', back2)
    call check(all(back2 == 2 * vel), 'flat field_set')
    ! Shape (components, n) is checked for rank-2 arrays.
    call m%field_get('surfactant', back2, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'rank-2 get of a 1-component field', 'components')
    call m%field_set('surfactant', back2, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'rank-2 set of a 1-component field', 'components')
    call m%field_get('nosuch', back2, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_NOT_FOUND, errmsg, 'rank-2 get of a missing field', 'nosuch')
    ! Clones keep fields.
    block
      type(asm_mesh_t) :: c
      call c%clone_from(m)
      call check(c%field_count() == 2, 'clone keeps the fields')
      call c%field_get('velocity', back2)
      call check(all(back2 == 2 * vel), 'clone keeps the values')
      call c%destroy()
    end block
    call m%field_remove('velocity')
    call check(m%field_count() == 1, 'field removed')
    call m%field_remove('velocity', stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_NOT_FOUND, errmsg, 'removing a missing field', 'velocity')
    call check(m%field_name(1) == 'surfactant', 'remaining field')
    call m%destroy()
  end subroutine test_fields

  subroutine test_metadata()
    type(asm_mesh_t) :: m
    integer :: stat
    character(len=:), allocatable :: errmsg, v
    call m%create_sphere(0, 1.0_c_double)
    call check(m%metadata_count() == 0, 'no metadata at first')
    call m%set_metadata('time', '0.125')
    call m%set_metadata('case', 'drop breakup, Ca = 0.4')
    call check(m%metadata_count() == 2, 'two entries')
    call check(m%get_metadata('time') == '0.125', 'time value')
    call check(m%get_metadata('case') == 'drop breakup, Ca = 0.4', 'case value')
    call check(m%metadata_key(1) == 'case' .and. m%metadata_key(2) == 'time', 'keys sorted, 1-based')
    call m%set_metadata('time', '0.25')
    call check(m%get_metadata('time') == '0.25', 'value replaced')
    call m%remove_metadata('case')
    call check(m%metadata_count() == 1, 'entry removed')
    v = m%get_metadata('case', stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_NOT_FOUND, errmsg, 'removed key', 'case')
    call check(v == '', 'failed get_metadata returns ""')
    call m%destroy()
  end subroutine test_metadata

  subroutine test_params()
    type(asm_params_t) :: p, q, empty
    real(c_double) :: lo, hi
    call check(.not. p%is_associated(), 'new params handle is empty')
    call check_close(empty%get_double(ASM_PARAM_ALPHA), 0.2_c_double, 0d0, 'an empty handle reads the defaults')
    call p%create()
    call check(p%is_associated() .and. c_associated(p%handle()), 'params created')
    call check_close(p%get_double(ASM_PARAM_ALPHA), 0.2_c_double, 0d0, 'default alpha')
    call check_close(p%get_double(ASM_PARAM_EPSILON), 0.05_c_double, 0d0, 'default epsilon')
    call check(p%get_int(ASM_PARAM_MAX_PASSES) == 100_c_int64_t, 'default max_passes')
    call p%set_double(ASM_PARAM_ALPHA, 0.3_c_double)
    call p%set_int(ASM_PARAM_MAX_PASSES, 50)
    call p%set_int(ASM_PARAM_MAX_VERTICES, 1000000_c_int64_t)
    call check_close(p%get_double(ASM_PARAM_ALPHA), 0.3_c_double, 0d0, 'alpha set')
    call check(p%get_int(ASM_PARAM_MAX_PASSES) == 50, 'max_passes set (int32 value)')
    call check(p%get_int(ASM_PARAM_MAX_VERTICES) == 1000000, 'max_vertices set (int64 value)')
    call q%clone_from(p)
    call p%set_double(ASM_PARAM_ALPHA, 0.4_c_double)
    call check_close(q%get_double(ASM_PARAM_ALPHA), 0.3_c_double, 0d0, 'clone is independent')
    call q%move_from(p)
    call check(.not. p%is_associated(), 'move_from empties the source')
    call check_close(q%get_double(ASM_PARAM_ALPHA), 0.4_c_double, 0d0, 'moved params')
    call asmesh_param_bounds(ASM_PARAM_ALPHA, lo, hi)
    call check(lo <= 0.2_c_double .and. 0.2_c_double <= hi .and. lo < hi, 'alpha bounds contain the default')
    call check(asmesh_param_type(ASM_PARAM_ALPHA) == ASM_PARAM_TYPE_DOUBLE, 'alpha is a double')
    call check(asmesh_param_type(ASM_PARAM_MAX_PASSES) == ASM_PARAM_TYPE_INT, 'max_passes is an int')
    call check(asmesh_param_name(ASM_PARAM_ALPHA) == 'alpha', 'name of alpha')
    call check(asmesh_param_name(999) == '', 'name of an unknown key is ""')
    call q%destroy()
  end subroutine test_params

end program test_mesh
