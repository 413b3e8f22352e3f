! Small assertion helpers shared by the Fortran tests. A failed check prints
! what failed and stops with a non-zero exit code.
module asmesh_test_support
  use, intrinsic :: iso_fortran_env, only: error_unit, output_unit
  use asmesh
  implicit none
  private
  public :: check, check_close, check_stat, contains_text, tmp_path, tetrahedron, report_done
  public :: bits, asmref_layout, asmref_restructure_sphere, asmref_drop_step

  ! The C side of the comparisons (support/reference.c): the same calls made
  ! in C against asmesh.h, and the structs' layouts as C lays them out.
  interface
    function asmref_layout(which, size, offsets, cap) result(n) bind(C, name="asmref_layout")
      import :: c_int32_t, c_size_t
      integer(c_int32_t), value :: which
      integer(c_size_t), intent(out) :: size
      integer(c_size_t), intent(out) :: offsets(*)
      integer(c_size_t), value :: cap
      integer(c_size_t) :: n
    end function

    function asmref_restructure_sphere(level, alpha, xyz, cap, n, report) result(st) &
        bind(C, name="asmref_restructure_sphere")
      import :: c_int32_t, c_size_t, c_double, asm_restructure_report
      integer(c_int32_t), value :: level
      real(c_double), value :: alpha
      real(c_double), intent(inout) :: xyz(3, *)
      integer(c_size_t), value :: cap
      integer(c_size_t), intent(out) :: n
      type(asm_restructure_report), intent(inout) :: report
      integer(c_int32_t) :: st
    end function

    function asmref_drop_step(level, ca, lambda, dt, xyz, cap, n, time, report) result(st) &
        bind(C, name="asmref_drop_step")
      import :: c_int32_t, c_size_t, c_double, asm_step_report
      integer(c_int32_t), value :: level
      real(c_double), value :: ca, lambda, dt
      real(c_double), intent(inout) :: xyz(3, *)
      integer(c_size_t), value :: cap
      integer(c_size_t), intent(out) :: n
      real(c_double), intent(out) :: time
      type(asm_step_report), intent(inout) :: report
      integer(c_int32_t) :: st
    end function
  end interface

  integer, save :: n_checks = 0

contains

  subroutine check(condition, what)
    logical, intent(in) :: condition
    character(len=*), intent(in) :: what
    n_checks = n_checks + 1
    if (.not. condition) then
      write (error_unit, '(a)') 'FAILED: ' // what
      error stop 1
    end if
  end subroutine check

  subroutine check_close(a, b, tol, what)
    real(c_double), intent(in) :: a, b, tol
    character(len=*), intent(in) :: what
    character(len=80) :: buf
    write (buf, '(2(es24.16))') a, b
    call check(abs(a - b) <= tol * max(1.0_c_double, abs(b)), what // ' (got, expected: ' // trim(buf) // ')')
  end subroutine check_close

  !> stat must be `expected`; errmsg (if given) must contain every `needles` entry.
  subroutine check_stat(stat, expected, errmsg, what, needle1, needle2)
    integer, intent(in) :: stat, expected
    character(len=*), intent(in) :: errmsg, what
    character(len=*), intent(in), optional :: needle1, needle2
    call check(stat == expected, what // ': expected ' // asmesh_status_string(expected) // &
               ', got ' // asmesh_status_string(stat) // ' [' // errmsg // ']')
    if (expected /= ASM_OK) call check(len(errmsg) > 0, what // ': errmsg is empty')
    if (present(needle1)) call check(contains_text(errmsg, needle1), &
                                     what // ': errmsg "' // errmsg // '" lacks "' // needle1 // '"')
    if (present(needle2)) call check(contains_text(errmsg, needle2), &
                                     what // ': errmsg "' // errmsg // '" lacks "' // needle2 // '"')
  end subroutine check_stat

  logical function contains_text(haystack, needle)
    character(len=*), intent(in) :: haystack, needle
    contains_text = index(haystack, needle) > 0
  end function contains_text

  !> $ASMESH_TEST_TMP/name (or ./name).
  function tmp_path(name) result(path)
    character(len=*), intent(in) :: name
    character(len=:), allocatable :: path
    character(len=4096) :: dir
    integer :: n, st
    call get_environment_variable('ASMESH_TEST_TMP', dir, n, st)
    if (st /= 0 .or. n == 0) then
      path = name
    else
      path = dir(1:n) // '/' // name
    end if
  end function tmp_path

  !> Unit tetrahedron, outward triangles, 1-based.
  subroutine tetrahedron(xyz, tri)
    real(c_double), intent(out) :: xyz(3, 4)
    integer(c_int32_t), intent(out) :: tri(3, 4)
    xyz = reshape([0d0, 0d0, 0d0, 1d0, 0d0, 0d0, 0d0, 1d0, 0d0, 0d0, 0d0, 1d0], [3, 4])
    tri = reshape([1, 3, 2, 1, 2, 4, 1, 4, 3, 2, 3, 4], [3, 4])
  end subroutine tetrahedron

  !> The bit patterns of doubles, for comparisons bit for bit.
  function bits(a) result(b)
    real(c_double), intent(in) :: a(:, :)
    integer(c_int64_t) :: b(size(a))
    b = transfer(a, b)
  end function bits

  subroutine report_done(name)
    character(len=*), intent(in) :: name
    write (output_unit, '(a, ": ", i0, " checks passed")') name, n_checks
  end subroutine report_done

end module asmesh_test_support
