! fortran.error_stop_*: without `stat`, a failure stops the program with
! `error stop` and the library's message; CTest checks the output. The
! scenario is the first command-line argument.
program test_error_stop
  use asmesh
  implicit none
  type(asm_mesh_t) :: m
  type(asm_params_t) :: p
  type(asm_series_t) :: s, t
  character(len=32) :: scenario
  real(c_double) :: xyz(3, 4)
  integer(c_int32_t) :: tri(3, 4)
  call get_command_argument(1, scenario)
  select case (trim(scenario))
  case ('mesh')
    xyz = 0
    tri = 1
    call m%create(xyz, tri)
  case ('param')
    call p%create()
    call p%set_double(ASM_PARAM_EPSILON, -1.0_c_double)
  case ('series_copy')
    call s%create('.', 'f_copy')
    t = s
  case default
    error stop 'unknown scenario'
  end select
  print '(a)', 'NOT STOPPED'
end program test_error_stop
