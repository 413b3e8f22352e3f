! legacy_cfd — how a legacy Fortran boundary-integral code drives asmesh.
!
! The code keeps its own node and element arrays, fixed-size, in a module
! (what used to be COMMON /NODES/ and /ELEMS/). Each time step it moves its
! nodes with its own velocities, hands the new positions to asmesh, has
! asmesh restructure the mesh with the element size the code wants (its own
! array hnod, handed over by a bind(C) length-scale callback), and reads
! the new mesh - whose node count has changed - back into its arrays.
! Errors: most calls pass ierr (stat=) and report like the rest of the code;
! calls without stat= stop the program with the library's message.
module cfd_nodes
  use asmesh, only: c_double, c_int32_t
  implicit none
  integer, parameter :: MAXNOD = 20000, MAXELE = 2 * MAXNOD
  integer :: nnod, nele
  real(c_double) :: xnod(3, MAXNOD)      ! node coordinates
  real(c_double) :: unod(3, MAXNOD)      ! node velocities
  real(c_double), target :: hnod(MAXNOD) ! wanted local element size
  real(c_double) :: cnod(MAXNOD)         ! surfactant concentration
  integer(c_int32_t) :: iele(3, MAXELE)  ! element -> nodes, 1-based
end module cfd_nodes

module cfd_flow
  use cfd_nodes
  implicit none
  real(c_double), parameter :: RATE = 0.1d0   ! extensional rate
contains
  !> Velocity of an axisymmetric extensional flow at the nodes.
  subroutine velo
    integer :: i
    do i = 1, nnod
      unod(1, i) = RATE * xnod(1, i)
      unod(2, i) = -0.5d0 * RATE * xnod(2, i)
      unod(3, i) = -0.5d0 * RATE * xnod(3, i)
    end do
  end subroutine velo

  !> Local element size the code wants: finer near the tips |x| large.
  subroutine lscale
    integer :: i
    do i = 1, nnod
      hnod(i) = 0.2d0 / (1.0d0 + abs(xnod(1, i)))
    end do
  end subroutine lscale
end module cfd_flow

module cfd_remesh
  use asmesh
  implicit none
  real(c_double), parameter :: ALPHA = 0.25d0   ! asmesh resolution: edge ~ ALPHA * L
contains
  !> asmesh's length-scale callback: the wanted element size hnod of the
  !> code, passed as user_data = c_loc(hnod), as the length scale L = hnod /
  !> ALPHA. asmesh calls it with the nodes it was given by set_vertices, in
  !> the same order, so hnod(i) belongs to node i.
  function cfd_hnod_length(out_length, mesh, xyz, normals, curvatures, n, user_data) result(rc) bind(C)
    integer(c_size_t), value :: n
    real(c_double), intent(inout) :: out_length(n)
    type(c_ptr), value :: mesh
    real(c_double), intent(in) :: xyz(3, n), normals(3, n), curvatures(2, n)
    type(c_ptr), value :: user_data
    integer(c_int) :: rc
    real(c_double), pointer :: h(:)
    rc = 1                                 ! no sizes: fail (ASM_E_CALLBACK)
    if (.not. c_associated(user_data) .or. .not. c_associated(mesh)) return
    if (size(xyz, 2) /= size(normals, 2) .or. size(curvatures, 1) /= 2) return
    call c_f_pointer(user_data, h, [n])
    out_length = h / ALPHA
    rc = 0
  end function cfd_hnod_length
end module cfd_remesh

program legacy_cfd
  use asmesh
  use cfd_nodes
  use cfd_flow
  use cfd_remesh
  implicit none
  type(asm_mesh_t) :: drop
  type(asm_params_t) :: par
  type(asm_series_t) :: movie
  type(asm_restructure_report) :: rep
  integer :: istep, nstep, ierr, i
  real(c_double) :: time, dt, vol0, area
  character(len=:), allocatable :: msg

  nstep = 5
  dt = 0.2d0
  time = 0.0d0

  ! ---- initial geometry: the code's own arrays, filled from an asmesh sphere
  call drop%create_sphere(3, 1.0d0)
  call getmsh(drop)
  do i = 1, nnod
    cnod(i) = 1.0d0
  end do

  ! ---- hand the arrays to asmesh (sections: only nnod/nele are used) ------
  call drop%create(xnod(:, 1:nnod), iele(:, 1:nele), stat=ierr, errmsg=msg)
  if (ierr .ne. ASM_OK) then
    write (*, '(a, a)') ' *** MESH ERROR: ', msg
    stop 1
  end if
  call drop%field_add('surfactant', 1, flags=ASM_FIELD_CONSERVED)
  call drop%field_set('surfactant', cnod(1:nnod))
  vol0 = drop%volume()

  call par%create()
  call par%set_double(ASM_PARAM_ALPHA, ALPHA, stat=ierr, errmsg=msg)
  if (ierr .ne. ASM_OK) write (*, '(a, a)') ' *** PARAMETER IGNORED: ', msg

  ! The code's element sizes become one of asmesh's length scales.
  call drop%add_length_scale(cfd_hnod_length, c_loc(hnod))

  call movie%create('.', 'legacy_cfd')
  call movie%write(drop, time)
  write (*, '(a)') '  step     time   nodes  elems  added removed        volume          area'

  do istep = 1, nstep
    ! ---- the code's own physics on its own arrays ----------------------
    call velo
    do i = 1, nnod
      xnod(:, i) = xnod(:, i) + dt * unod(:, i)
    end do
    time = time + dt

    ! ---- new positions to asmesh ----------------------------------------
    call drop%set_vertices(xnod(:, 1:nnod), stat=ierr, errmsg=msg)
    if (ierr .ne. ASM_OK) then
      write (*, '(a, i4, a, a)') ' *** STEP ', istep, ': ', msg
      stop 1
    end if
    call drop%set_metadata('time', real_to_text(time))

    ! ---- RESTRUCTURE: with the code's own element sizes -------------------
    ! lscale fills hnod(1:nnod) for the current nodes; cfd_hnod_length hands
    ! them to asmesh. Afterwards nnod, nele, xnod, iele and cnod have changed
    ! and are read back by getmsh and field_get below.
    call lscale
    call drop%restructure(par, rep, stat=ierr, errmsg=msg)
    if (ierr .ne. ASM_OK .and. ierr .ne. ASM_E_NOT_CONVERGED) then
      write (*, '(a, i4, a, a)') ' *** RESTRUCTURE ', istep, ': ', msg
      stop 1
    end if
    ! ---------------------------------------------------------------------

    call getmsh(drop)
    call drop%field_get('surfactant', cnod(1:nnod))
    area = drop%area()
    write (*, '(i6, f9.3, i8, i7, 2i7, 2f14.8)') istep, time, nnod, nele, rep%nodes_added, &
      rep%nodes_removed, drop%volume(), area
    call movie%write(drop, time)
  end do

  write (*, '(a, es10.3)') ' relative volume change ', abs(drop%volume() - vol0) / vol0
  call lscale
  write (*, '(a, 2f8.4)') ' wanted element sizes   ', minval(hnod(1:nnod)), maxval(hnod(1:nnod))
  write (*, '(a)') ' frames in legacy_cfd.pvd'
  call movie%destroy()
  call par%destroy()
  call drop%destroy()

  if (allocated(msg)) deallocate(msg)
contains

  !> Reads the mesh back into the code's arrays (checks the fixed sizes).
  subroutine getmsh(mesh)
    type(asm_mesh_t), intent(in) :: mesh
    nnod = mesh%vertex_count()
    nele = mesh%triangle_count()
    if (nnod .gt. MAXNOD .or. nele .gt. MAXELE) then
      write (*, '(a, 2i8)') ' *** MAXNOD/MAXELE TOO SMALL FOR ', nnod, nele
      stop 1
    end if
    call mesh%get_vertices(xnod)
    call mesh%get_triangles(iele)
  end subroutine getmsh

  function real_to_text(x) result(s)
    real(c_double), intent(in) :: x
    character(len=:), allocatable :: s
    character(len=32) :: buf
    write (buf, '(g0)') x
    s = trim(adjustl(buf))
  end function real_to_text

end program legacy_cfd
