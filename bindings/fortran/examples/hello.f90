program hello
  use asmesh
  implicit none
  type(asm_mesh_t) :: drop
  real(c_double), allocatable :: xyz(:, :)
  integer(c_int32_t), allocatable :: tri(:, :)
  integer :: stat
  character(len=:), allocatable :: errmsg

  ! Without stat=, a failure stops the program with the library's message.
  call drop%create_sphere(3, 1.0_c_double)
  print '(i0, a, i0, a)', drop%vertex_count(), ' vertices, ', drop%triangle_count(), ' triangles'
  print '(a, f7.4, a, f7.4)', 'area ', drop%area(), ', volume ', drop%volume()

  ! Arrays are xyz(3, n) and tri(3, m), with 1-based vertex numbers.
  allocate(xyz(3, drop%vertex_count()), tri(3, drop%triangle_count()))
  call drop%get_vertices(xyz)
  call drop%get_triangles(tri)
  print '(a, 3(1x, i0))', 'triangle 1:', tri(:, 1)

  ! With stat=, the wrapper returns the status and errmsg the message.
  tri(3, 1) = tri(1, 1)
  call drop%create(xyz, tri, stat=stat, errmsg=errmsg)
  if (stat /= ASM_OK) print '(a)', asmesh_status_string(stat) // ': ' // errmsg
  call drop%destroy()
  ! Main-program allocatables live until exit: free them explicitly.
  deallocate(xyz, tri)
  if (allocated(errmsg)) deallocate(errmsg)
end program hello
