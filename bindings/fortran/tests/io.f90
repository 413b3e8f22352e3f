! fortran.io: file round trips in $ASMESH_TEST_TMP (OBJ, OFF, PLY with
! fields, Draco with fields and metadata, VTP), the in-memory Draco
! buffer, a VTK series, and I/O and format errors.
program test_io
  use asmesh
  use asmesh_test_support
  implicit none

  call test_round_trips()
  call test_buffer()
  call test_series()
  call test_errors()
  call report_done('fortran.io')

contains

  subroutine make_mesh(m)
    type(asm_mesh_t), intent(inout) :: m
    real(c_double), allocatable :: t(:)
    integer :: i
    call m%create_ellipsoid(2, 1.5_c_double, 1.0_c_double, 0.75_c_double)
    call m%field_add('temperature', 1, flags=ASM_FIELD_CONSERVED)
    allocate(t(m%vertex_count()))
    t = [(0.5_c_double * i, i = 1, size(t))]
    call m%field_set('temperature', t)
    call m%set_metadata('time', '1.5')
  end subroutine make_mesh

  !> Same connectivity and coordinates (exactly).
  subroutine check_same(a, b, what)
    type(asm_mesh_t), intent(in) :: a, b
    character(len=*), intent(in) :: what
    real(c_double), allocatable :: xa(:, :), xb(:, :)
    integer(c_int32_t), allocatable :: ta(:, :), tb(:, :)
    call check(a%vertex_count() == b%vertex_count(), what // ': vertex count')
    call check(a%triangle_count() == b%triangle_count(), what // ': triangle count')
    allocate(xa(3, a%vertex_count()), xb(3, b%vertex_count()))
    allocate(ta(3, a%triangle_count()), tb(3, b%triangle_count()))
    call a%get_vertices(xa)
    call b%get_vertices(xb)
    call a%get_triangles(ta)
    call b%get_triangles(tb)
    call check(all(xa == xb), what // ': coordinates')
    call check(all(ta == tb), what // ': triangles')
  end subroutine check_same

  subroutine test_round_trips()
    type(asm_mesh_t) :: m, r
    type(asm_params_t) :: p
    real(c_double), allocatable :: t1(:), t2(:)
    character(len=256) :: padded
    call make_mesh(m)
    allocate(t1(m%vertex_count()), t2(m%vertex_count()))
    call m%field_get('temperature', t1)

    call m%write(tmp_path('f_mesh.obj'))
    call r%read(tmp_path('f_mesh.obj'))
    call check_same(m, r, 'OBJ')

    ! Blank-padded fixed-length paths, explicit format.
    padded = tmp_path('f_mesh.off')
    call m%write(padded, format=ASM_FORMAT_OFF)
    call r%read(padded, format=ASM_FORMAT_OFF)
    call check_same(m, r, 'OFF')

    call m%write(tmp_path('f_mesh.ply'))
    call r%read(tmp_path('f_mesh.ply'))
    call check_same(m, r, 'binary PLY')
    call r%field_get('temperature', t2)
    call check(all(t1 == t2), 'PLY keeps the field')

    call p%create()
    call p%set_int(ASM_PARAM_PLY_ASCII, 1)
    call m%write(tmp_path('f_mesh_ascii.ply'), params=p)
    call r%read(tmp_path('f_mesh_ascii.ply'), params=p)
    call check_same(m, r, 'ASCII PLY')

    call m%write(tmp_path('f_mesh.drc'))
    call r%read(tmp_path('f_mesh.drc'))
    call check_same(m, r, 'Draco')
    call r%field_get('temperature', t2)
    call check(all(t1 == t2), 'Draco keeps the field')
    call check(r%field_flags('temperature') == ASM_FIELD_CONSERVED, 'Draco keeps the field flags')
    call check(r%get_metadata('time') == '1.5', 'Draco keeps the metadata')

    call m%write(tmp_path('f_mesh.vtp'))
    call check(file_exists(tmp_path('f_mesh.vtp')), 'VTP written')

    call p%destroy()
    call m%destroy()
    call r%destroy()
  end subroutine test_round_trips

  subroutine test_buffer()
    type(asm_mesh_t) :: m, r
    type(asm_params_t) :: p
    integer(c_int8_t), allocatable :: buf(:), small(:)
    integer :: stat
    character(len=:), allocatable :: errmsg
    call make_mesh(m)
    call m%encode(buf)
    call check(size(buf) > 100, 'Draco buffer is not empty')
    call r%decode(buf)
    call check_same(m, r, 'encode/decode')
    call check(r%get_metadata('time') == '1.5', 'buffer keeps the metadata')
    ! Quantized: smaller, same vertex count.
    call p%create()
    call p%set_int(ASM_PARAM_DRACO_BITS, 14)
    call m%encode(small, params=p)
    call check(size(small) < size(buf), 'quantized buffer is smaller')
    call r%decode(small, params=p)
    call check(r%vertex_count() == m%vertex_count(), 'quantized round trip keeps the vertices')
    ! Garbage is a format error; the handle keeps its mesh.
    buf(1:8) = 0_c_int8_t
    call r%decode(buf(1:40), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_FORMAT, errmsg, 'decoding garbage')
    call check(r%vertex_count() == m%vertex_count(), 'failed decode leaves the handle')
    call p%destroy()
    call m%destroy()
    call r%destroy()
  end subroutine test_buffer

  subroutine test_series()
    type(asm_series_t) :: s, moved
    type(asm_mesh_t) :: m
    integer :: stat, k
    character(len=:), allocatable :: errmsg
    real(c_double), allocatable :: xyz(:, :)
    call m%create_sphere(1, 1.0_c_double)
    allocate(xyz(3, m%vertex_count()))
    call check(.not. s%is_associated(), 'new series is empty')
    call s%create(tmp_path(''), 'f_series')
    call check(s%is_associated() .and. c_associated(s%handle()), 'series created')
    do k = 0, 2
      call m%get_vertices(xyz)
      xyz(1, :) = xyz(1, :) * 1.1_c_double
      call m%set_vertices(xyz)
      call s%write(m, 0.5_c_double * k)
    end do
    call check(file_exists(tmp_path('f_series.pvd')), 'pvd written')
    call check(file_exists(tmp_path('f_series_000002.vtp')), 'third frame written')
    call s%write(m, 0.1_c_double, stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_INVALID_ARGUMENT, errmsg, 'time going back', 'time')
    call moved%move_from(s)
    call check(.not. s%is_associated() .and. moved%is_associated(), 'series moved')
    call moved%write(m, 2.0_c_double)
    call check(file_exists(tmp_path('f_series_000003.vtp')), 'moved series keeps counting')
    call moved%destroy()
    call moved%destroy()
    call s%create(tmp_path('no/such/dir'), 'x', stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_IO, errmsg, 'series in a missing directory', 'no/such/dir')
    call m%destroy()
  end subroutine test_series

  subroutine test_errors()
    type(asm_mesh_t) :: m
    integer :: stat, u
    character(len=:), allocatable :: errmsg
    call m%read(tmp_path('does_not_exist.obj'), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_IO, errmsg, 'missing file', 'does_not_exist.obj')
    call check(.not. m%is_associated(), 'failed read leaves the handle empty')
    open (newunit=u, file=tmp_path('f_bad.off'), status='replace', action='write')
    write (u, '(a)') 'OFF'
    write (u, '(a)') '4 4 0'
    write (u, '(a)') '0 0 0'
    write (u, '(a)') '1 0 zero'
    write (u, '(a)') '0 1 0'
    write (u, '(a)') '0 0 1'
    write (u, '(a)') '3 0 2 1'
    write (u, '(a)') '3 0 1 3'
    write (u, '(a)') '3 0 3 2'
    write (u, '(a)') '3 1 2 3'
    close (u)
    call m%read(tmp_path('f_bad.off'), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_FORMAT, errmsg, 'malformed OFF', 'f_bad.off', ':4')
    call m%read(tmp_path('f_mesh.xyz'), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_UNSUPPORTED, errmsg, 'unknown extension', '.xyz')
    call m%create_sphere(0, 1.0_c_double)
    call m%write(tmp_path('no/such/dir/m.obj'), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_IO, errmsg, 'writing into a missing directory')
    call m%read(tmp_path('f_mesh.vtp'), stat=stat, errmsg=errmsg)
    call check_stat(stat, ASM_E_UNSUPPORTED, errmsg, 'reading VTP', 'write-only')
    call check(m%vertex_count() == 12, 'failed read leaves the old mesh')
    call m%destroy()
  end subroutine test_errors

  logical function file_exists(path)
    character(len=*), intent(in) :: path
    inquire (file=path, exist=file_exists)
  end function file_exists

end program test_io
