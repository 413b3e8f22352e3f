! fortran.errors: error propagation through stat/errmsg: bad meshes
! (ASM_E_INVALID_MESH naming the element), bad parameters, bad arguments
! caught on the Fortran side, and failed calls leaving handles unchanged.
program test_errors
  use asmesh
  use asmesh_test_support
  implicit none

  call test_bad_meshes()
  call test_bad_parameters()
  call test_bad_arguments()
  call report_done('fortran.errors')

contains

  subroutine test_bad_meshes()
    type(asm_mesh_t) :: m
    real(c_double) :: xyz(3, 4), xyz5(3, 5)
    integer(c_int32_t) :: tri(3, 4), bad(3, 4)
    integer :: stat
    character(len=:), allocatable :: errmsg
    call tetrahedron(xyz, tri)

    ! Index past the last vertex (1-based 5 -> C index 4).
    bad = tri
    bad(2, 3) = 5
    call m%create(xyz, bad, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_MESH, errmsg, 'vertex index out of range', 'triangle 2', 'vertex 4')
    call check(contains_text(errmsg, 'asm_mesh_create'), 'errmsg names the function')
    call check(errmsg == asmesh_last_error(), 'errmsg is asm_last_error()')
    call check(.not. m%is_associated(), 'a failed create leaves the handle empty')

    ! Index 0 is "vertex -1" for the library.
    bad = tri
    bad(1, 1) = 0
    call m%create(xyz, bad, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_MESH, errmsg, 'vertex index 0', 'triangle 0')

    ! Degenerate triangle.
    bad = tri
    bad(:, 4) = [2, 2, 4]
    call m%create(xyz, bad, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_MESH, errmsg, 'repeated vertex', 'triangle 3', 'degenerate')

    ! Inside-out surface (all triangles reversed).
    bad = tri([1, 3, 2], :)
    call m%create(xyz, bad, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_MESH, errmsg, 'inside-out tetrahedron', 'volume')

    ! A vertex no triangle uses.
    xyz5(:, 1:4) = xyz
    xyz5(:, 5) = 0
    call m%create(xyz5, tri, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_MESH, errmsg, 'unused vertex', 'vertex 4')

    ! Non-finite coordinate.
    xyz5(:, 1:4) = xyz
    xyz5(2, 3) = ieee_nan()
    call m%create(xyz5(:, 1:4), tri, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_MESH, errmsg, 'NaN coordinate', 'vertex 2', 'y')

    ! A failed call on a live handle leaves it as it was.
    call m%create(xyz, tri)
    call m%create(xyz, bad, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_MESH, errmsg, 'bad create on a live handle')
    call check(m%is_associated() .and. m%vertex_count() == 4, 'the old mesh is kept')
    xyz5(:, 1:4) = xyz
    xyz5(1, 2) = 0      ! vertex 2 onto vertex 1: triangles degenerate
    call m%set_vertices(xyz5(:, 1:4), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_MESH, errmsg, 'set_vertices making triangles degenerate', 'triangle')
    call check_close(m%volume(), 1.0_c_double / 6, 1d-14, 'the mesh is unchanged after a failed set_vertices')
    call m%set_vertices(xyz5, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'set_vertices with 5 vertices for 4')
    call m%destroy()
  end subroutine test_bad_meshes

  subroutine test_bad_parameters()
    type(asm_params_t) :: p
    integer :: stat
    character(len=:), allocatable :: errmsg
    real(c_double) :: lo, hi, v
    integer(c_int64_t) :: i
    call p%create()
    call p%set_double(ASM_PARAM_ALPHA, 50.0_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'alpha = 50', 'alpha', 'bounds')
    call check_close(p%get_double(ASM_PARAM_ALPHA), 0.2_c_double, 0d0, 'a rejected value leaves the old one')
    call p%set_double(ASM_PARAM_ALPHA, ieee_nan(), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'alpha = NaN', 'alpha')
    call p%set_int(ASM_PARAM_MAX_PASSES, -3, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'max_passes = -3', 'max_passes')
    call p%set_double(ASM_PARAM_MAX_PASSES, 1.0_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'double setter on an int key', 'max_passes')
    call p%set_double(999, 1.0_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'unknown key', '999')
    v = p%get_double(ASM_PARAM_MAX_PASSES, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'get_double of an int key', 'get_int')
    i = p%get_int(ASM_PARAM_ALPHA, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'get_int of a double key', 'get_double')
    call asmesh_param_bounds(0, lo, hi, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'bounds of key 0')
    call check(asmesh_param_type(ASM_PARAM_COUNT_, stat=stat, errmsg=errmsg) == 0, 'type of an unknown key is 0')
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'type of ASM_PARAM_COUNT_')
    call p%destroy()
    ! Setting on an empty handle: the library reports the NULL argument.
    call p%set_double(ASM_PARAM_ALPHA, 0.3_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'set on an empty params handle', 'params')
  end subroutine test_bad_parameters

  subroutine test_bad_arguments()
    type(asm_mesh_t) :: m, empty
    real(c_double) :: xyz(4, 4), v, c(3)
    integer(c_int32_t) :: tri(3, 4), t2(2, 4)
    integer :: stat, n
    character(len=:), allocatable :: errmsg, s
    xyz = 0
    tri = 1
    call m%create(xyz, tri, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'xyz of shape (4, n)', 'shape (3, n)')
    call m%create(xyz(1:3, :), t2, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'triangles of shape (2, m)', 'shape (3, n)')
    call m%create_sphere(-1, 1.0_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'subdivisions = -1', 'subdivisions')
    call m%create_sphere(2, -1.0_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'radius = -1', 'radius')
    call m%create_sphere(40, 1.0_c_double, stat=stat, errmsg=errmsg)
    call check(stat /= ASM_OK, 'subdivisions = 40 fails')
    ! Queries on an empty handle.
    n = empty%vertex_count(stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'vertex_count of an empty handle', 'NULL')
    call check(n == 0, 'a failed count is 0')
    call m%create_sphere(1, 1.0_c_double)
    v = m%area(surface=0, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'surface 0', 'numbered from 1')
    v = m%volume(surface=2, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'surface 2 of a one-surface mesh', 'surface 1')
    c = m%centroid(surface=-5, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'surface -5', 'surface -5')
    s = m%field_name(0, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'field index 0', 'start at 1')
    s = m%field_name(1, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'field index 1 of no fields')
    s = m%metadata_key(0, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'metadata index 0', 'start at 1')
    call m%field_add('bad name!', 1, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'field name with a blank', 'bad name!')
    call m%field_add('asm_reserved', 1, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'reserved field name', 'asm_reserved')
    call m%field_add('f', 17, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, '17 components', '17')
    n = m%field_components('none', stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_NOT_FOUND, errmsg, 'components of a missing field', 'none')
    n = m%field_flags('none', stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_NOT_FOUND, errmsg, 'flags of a missing field', 'none')
    call m%set_metadata('bad key', 'x', stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'metadata key with a blank')
    call m%destroy()
  end subroutine test_bad_arguments

  function ieee_nan() result(x)
    use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan
    real(c_double) :: x
    x = ieee_value(x, ieee_quiet_nan)
  end function ieee_nan

end program test_errors
