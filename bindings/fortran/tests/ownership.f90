! fortran.ownership: handle safety. Destroying twice, assignment (a deep
! copy), self-assignment, assignment of an empty handle, arrays and
! components of handles, compiler temporaries (array constructors), scope
! exit and DEALLOCATE (the final procedure), intent(out), move_from.
! Built with -fsanitize=address where available, so a double free or a
! use after free aborts the test and a handle that is never freed is
! reported as a leak at exit.
module ownership_support
  use asmesh
  implicit none
  type :: drop_state
    type(asm_mesh_t) :: mesh
    real(c_double) :: time = 0
  end type
contains
  !> intent(out): the handle passed in is finalized (freed) on entry.
  subroutine remake(m)
    type(asm_mesh_t), intent(out) :: m
    call m%create_sphere(0, 3.0_c_double)
  end subroutine remake
end module ownership_support

program test_ownership
  use asmesh
  use asmesh_test_support
  use ownership_support
  implicit none

  call test_destroy_twice()
  call test_assignment()
  call test_arrays_and_components()
  call test_temporaries()
  call test_finalization()
  call test_params_and_series()
  call test_velocity()
  call report_done('fortran.ownership')

contains

  subroutine test_destroy_twice()
    type(asm_mesh_t) :: m, never
    type(asm_params_t) :: p
    type(asm_series_t) :: s
    call never%destroy()
    call m%create_sphere(1, 1.0_c_double)
    call m%destroy()
    call m%destroy()
    call check(.not. m%is_associated(), 'destroyed twice, still empty')
    call m%create_sphere(0, 1.0_c_double)
    call check(m%vertex_count() == 12, 'a destroyed handle can be reused')
    call m%destroy()
    call p%destroy()
    call p%create()
    call p%destroy()
    call p%destroy()
    call s%destroy()
    call s%destroy()
  end subroutine test_destroy_twice

  subroutine test_assignment()
    type(asm_mesh_t) :: a, b, empty
    real(c_double), allocatable :: xyz(:, :)
    call a%create_sphere(1, 1.0_c_double)
    b = a
    call check(b%is_associated(), 'b = a gives b a mesh')
    call check(.not. c_associated(a%handle(), b%handle()), 'b = a is a deep copy')
    allocate(xyz(3, b%vertex_count()))
    call b%get_vertices(xyz)
    call b%set_vertices(2 * xyz)
    call check(abs(b%volume() - 8 * a%volume()) < 1d-12, 'changing b leaves a alone')
    a = a
    call check(a%is_associated() .and. a%vertex_count() == 42, 'a = a keeps a valid')
    a = b
    call check(abs(a%volume() - b%volume()) < 1d-15, 'a = b replaces a (old mesh freed)')
    b = empty
    call check(.not. b%is_associated(), 'b = empty frees b')
    empty = empty
    call check(.not. empty%is_associated(), 'empty = empty')
    call a%destroy()
    call b%destroy()
  end subroutine test_assignment

  subroutine test_arrays_and_components()
    type(asm_mesh_t) :: a, arr(3)
    type(drop_state) :: s1, s2
    integer :: i
    call a%create_sphere(0, 1.0_c_double)
    arr = a                       ! elemental: three independent clones
    do i = 1, 3
      call check(arr(i)%vertex_count() == 12, 'array element holds a clone')
      call check(.not. c_associated(arr(i)%handle(), a%handle()), 'array element is not a')
    end do
    call arr(2)%create_sphere(1, 1.0_c_double)
    arr(3) = arr(2)
    call check(arr(3)%vertex_count() == 42, 'element to element')
    s1%time = 2
    call s1%mesh%create_sphere(1, 1.0_c_double)
    s2 = s1                       ! intrinsic assignment uses the component's assignment
    call check(s2%mesh%is_associated(), 'component copied')
    call check(.not. c_associated(s1%mesh%handle(), s2%mesh%handle()), 'component is a deep copy')
    call s1%mesh%destroy()
    call check(s2%mesh%vertex_count() == 42, 'the copy survives the original')
    call a%destroy()
    ! arr and s2 are freed by the final procedure on return.
  end subroutine test_arrays_and_components

  subroutine test_temporaries()
    type(asm_mesh_t) :: a, b, pair(2)
    call a%create_sphere(0, 1.0_c_double)
    call b%create_sphere(1, 1.0_c_double)
    ! The array constructor holds bitwise copies of a and b; a compiler that
    ! finalizes it must not free a's and b's meshes (they are not its own).
    pair = [a, b]
    call check(pair(1)%vertex_count() == 12 .and. pair(2)%vertex_count() == 42, 'pair = [a, b]')
    call check(a%vertex_count() == 12 .and. b%vertex_count() == 42, 'a and b survive the constructor')
    associate (alias => a)
      call check(alias%vertex_count() == 12, 'associate names the same mesh')
    end associate
    call remake(a)
    call check(a%vertex_count() == 12 .and. abs(a%area() - b%area()) > 1, 'intent(out) dummy remade')
    call a%destroy()
    call b%destroy()
    call pair%destroy()
  end subroutine test_temporaries

  subroutine test_finalization()
    type(asm_mesh_t), allocatable :: heap, heaps(:)
    block
      type(asm_mesh_t) :: scoped
      call scoped%create_sphere(2, 1.0_c_double)
      call check(scoped%vertex_count() == 162, 'scoped mesh')
    end block                      ! freed by the final procedure
    allocate(heap)
    call heap%create_sphere(1, 1.0_c_double)
    deallocate(heap)               ! freed by the final procedure
    allocate(heaps(2))
    call heaps(1)%create_sphere(1, 1.0_c_double)
    call heaps(2)%create_sphere(0, 1.0_c_double)
    deallocate(heaps)
    allocate(heap)
    call heap%create_sphere(0, 1.0_c_double)
    call heap%destroy()
    deallocate(heap)               ! explicit destroy then final: no double free
  end subroutine test_finalization

  subroutine test_params_and_series()
    type(asm_params_t) :: p, q, r
    type(asm_series_t) :: s, t
    call p%create()
    call p%set_double(ASM_PARAM_ALPHA, 0.3_c_double)
    q = p
    call p%set_double(ASM_PARAM_ALPHA, 0.1_c_double)
    call check(abs(q%get_double(ASM_PARAM_ALPHA) - 0.3_c_double) < 1d-15, 'params assignment is a copy')
    q = q
    call check(abs(q%get_double(ASM_PARAM_ALPHA) - 0.3_c_double) < 1d-15, 'q = q')
    q = r
    call check(.not. q%is_associated(), 'q = empty')
    call p%destroy()
    call s%create(tmp_path(''), 'f_owner')
    s = t                          ! assigning an empty series: s is freed
    call check(.not. s%is_associated(), 's = empty series')
  end subroutine test_params_and_series

  !> Velocity sources: destroy twice, move_from, assignment of an empty one,
  !> and one left to the final procedure at scope exit.
  subroutine test_velocity()
    type(asm_velocity_t) :: a, b, empty, left
    call a%destroy()
    call a%create_drops(0.1_c_double, 1.0_c_double)
    call a%create_drops(0.2_c_double, 2.0_c_double)   ! replaces (frees) the first
    call b%move_from(a)
    call b%move_from(b)
    call check(b%is_associated() .and. .not. a%is_associated(), 'velocity move_from')
    a = empty
    b = empty
    call check(.not. b%is_associated(), 'velocity = empty')
    call b%destroy()
    call left%create_drops(0.1_c_double, 1.0_c_double)   ! freed by the final procedure
  end subroutine test_velocity

end program test_ownership
