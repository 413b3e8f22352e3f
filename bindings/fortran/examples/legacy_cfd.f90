! legacy_cfd — how a legacy Fortran boundary-integral code drives asmesh.
!
! The code keeps its own node and element arrays, fixed-size, in a module
! (what used to be COMMON /NODES/ and /ELEMS/). Each time step it moves its
! nodes with its own velocities, hands the new positions to asmesh, asks
! for the geometry it needs, and reads the mesh back into its arrays (after
! restructuring, once asm_restructure exists, the node count changes).
! Errors: most calls pass ierr (stat=) and report like the rest of the code;
! calls without stat= stop the program with the library's message.
module cfd_nodes
  use asmesh, only: c_double, c_int32_t
  implicit none
  integer, parameter :: MAXNOD = 20000, MAXELE = 2 * MAXNOD
  integer :: nnod, nele
  real(c_double) :: xnod(3, MAXNOD)      ! node coordinates
  real(c_double) :: unod(3, MAXNOD)      ! node velocities
  real(c_double) :: hnod(MAXNOD)         ! wanted local element size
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

program legacy_cfd
  use asmesh
  use cfd_nodes
  use cfd_flow
  implicit none
  type(asm_mesh_t) :: drop
  type(asm_params_t) :: par
  type(asm_series_t) :: movie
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
  call par%set_double(ASM_PARAM_ALPHA, 0.25d0, stat=ierr, errmsg=msg)
  if (ierr .ne. ASM_OK) write (*, '(a, a)') ' *** PARAMETER IGNORED: ', msg

  call movie%create('.', 'legacy_cfd')
  call movie%write(drop, time)
  write (*, '(a)') '  step     time   nodes  elems        volume          area'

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

    ! ---- RESTRUCTURE: waiting for asm_restructure ------------------------
    ! When asm_restructure lands, the code restructures here with its own
    ! length scale: lscale fills hnod(1:nnod), and a bind(C) callback hands
    ! hnod to asmesh for the nodes asmesh asks about, e.g.
    !     call lscale
    !     call drop%restructure(length_scale=cfd_hnod_callback, params=par, stat=ierr)
    ! after which nnod, nele, xnod, iele and cnod change and are read back
    ! by getmsh below. Until then lscale only reports the range of sizes.
    call lscale
    ! ---------------------------------------------------------------------

    call getmsh(drop)
    call drop%field_get('surfactant', cnod(1:nnod))
    area = drop%area()
    write (*, '(i6, f9.3, i8, i7, 2f14.8)') istep, time, nnod, nele, drop%volume(), area
    call movie%write(drop, time)
  end do

  write (*, '(a, es10.3)') ' relative volume change ', abs(drop%volume() - vol0) / vol0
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
