module drop_scales
  use asmesh
  implicit none
contains
  !> Length scale from the program's own array: user_data = c_loc(h).
  function my_length(out_length, mesh, xyz, normals, curvatures, n, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(inout) :: out_length(n)     ! arrives as +Inf: no bound
    type(c_ptr), value :: mesh
    real(c_double), intent(in) :: xyz(3, n), normals(3, n), curvatures(2, n)
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    real(c_double), pointer :: h(:)
    call c_f_pointer(user_data, h, [n])
    ! Finer (h) near the poles, where the outward normal is along z, and
    ! finer still where the surface is more curved than the unit sphere.
    where (abs(normals(3, :)) > 0.8d0 .and. abs(xyz(3, :)) > 0) &
      out_length = h / max(1.0d0, curvatures(2, :))
    rc = 0                                  ! non-zero: the call fails with ASM_E_CALLBACK
    if (.not. c_associated(mesh)) rc = 1    ! (mesh: readable with the asm_mesh_* queries)
  end function my_length
end module drop_scales

program drop
  use asmesh
  use drop_scales
  implicit none
  type(asm_mesh_t) :: mesh
  type(asm_params_t) :: par
  type(asm_velocity_t) :: shear
  type(asm_restructure_report) :: rep
  type(asm_step_report) :: step
  real(c_double), allocatable, target :: h(:)
  real(c_double) :: g(3, 3)
  integer :: k, stat
  character(len=:), allocatable :: errmsg

  call mesh%create_sphere(3, 1.0d0)
  call par%create()
  call par%set_double(ASM_PARAM_ALPHA, 0.3d0)
  allocate(h(mesh%vertex_count()))
  h = 0.5d0
  call mesh%add_length_scale(my_length, c_loc(h))   ! h must outlive the registration
  call mesh%restructure(par, rep)
  print '(a, i0, a, i0, a, i0, a)', 'restructured: ', rep%nodes_in, ' -> ', rep%nodes_out, &
    ' vertices in ', rep%passes, ' passes'
  call mesh%clear_length_scales()                   ! h has the old node count

  ! A drop of viscosity ratio 1 in shear at Ca = 0.1: three steps.
  call asmesh_flow_gradient(ASM_FLOW_SHEAR, g)       ! g(i, j) = du_i / dx_j
  call shear%create_drops(0.1d0, 1.0d0, g)
  do k = 1, 3
    call mesh%step(shear, 0.01d0, par, step)
    print '(a, f4.2, a, i0, a, f6.4)', 't = ', step%time, ': ', step%vertices, ' vertices, volume ', step%volume
  end do

  ! With stat=, a bad argument comes back as a status and a message.
  call mesh%step(shear, -1.0d0, par, stat=stat, errmsg=errmsg)
  print '(a)', asmesh_status_string(stat)

  call shear%destroy()
  call par%destroy()
  call mesh%destroy()
  deallocate(h)
  if (allocated(errmsg)) deallocate(errmsg)
end program drop
