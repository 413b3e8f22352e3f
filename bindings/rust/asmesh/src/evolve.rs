//! Evolution: imposed flows, velocity sources, the mesh's simulation time,
//! and time steps (`asm_step`, `asm_advance`).
use std::cell::RefCell;
use std::ffi::c_void;
use std::fmt;
use std::marker::PhantomData;
use std::os::raw::c_int;
use std::ptr::{self, NonNull};

use crate::callback::{self, check_callbacks, CallbackResult};
use crate::error::{check, infallible, Result};
use crate::mesh::Mesh;
use crate::params::{params_ptr, Params};
use crate::restructure::invalid;
use crate::sys;

/// Imposed linear flows u = G x of unit strain rate (`ASM_FLOW_*`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Flow {
    /// u = 0 (relaxation).
    None,
    /// u = y e_x.
    Shear,
    /// (u_r, u_z) = (-r/2, z).
    AxisymmetricStrain,
    /// u = (x, -y, 0).
    PlanarExtension,
}

impl Flow {
    pub fn code(self) -> i32 {
        match self {
            Flow::None => sys::ASM_FLOW_NONE,
            Flow::Shear => sys::ASM_FLOW_SHEAR,
            Flow::AxisymmetricStrain => sys::ASM_FLOW_AXISYMMETRIC_STRAIN,
            Flow::PlanarExtension => sys::ASM_FLOW_PLANAR_EXTENSION,
        }
    }

    /// The velocity gradient G (rows: u_i = sum_j G[i][j] x_j).
    pub fn gradient(self) -> [[f64; 3]; 3] {
        flow_gradient(self.code()).expect("asm_flow_gradient refused a known flow")
    }
}

/// The velocity gradient of a flow given by its C code (`asm_flow_gradient`);
/// unknown codes fail with `InvalidArgument`.
pub fn flow_gradient(flow: i32) -> Result<[[f64; 3]; 3]> {
    let mut g = [[0.0; 3]; 3];
    check(unsafe { sys::asm_flow_gradient(g.as_mut_ptr() as *mut f64, flow) })?;
    Ok(g)
}

type VelocityFn<'a> = dyn FnMut(&[[f64; 3]], f64, &mut [[f64; 3]]) -> CallbackResult + Send + 'a;

/// The closure of a callback source. A RefCell: the trampoline gets it
/// through a const pointer; a re-entrant call (the closure stepping a mesh
/// with its own source) is refused instead of aliasing the `&mut`.
struct VelocityCtx<'a> {
    f: RefCell<Box<VelocityFn<'a>>>,
}

unsafe extern "C" fn velocity_trampoline(
    out_u: *mut f64,
    xyz: *const f64,
    n: usize,
    time: f64,
    user_data: *mut c_void,
) -> c_int {
    // SAFETY: user_data is the VelocityCtx boxed in the Velocity that the
    // caller borrows for the C call; xyz and out_u hold n triples.
    let ctx = &*(user_data as *const VelocityCtx<'_>);
    callback::run_shared(|| {
        let mut f = ctx
            .f
            .try_borrow_mut()
            .map_err(|_| "the velocity callback was re-entered (it used its own Velocity)")?;
        let (x, u): (&[[f64; 3]], &mut [[f64; 3]]) = if n == 0 {
            (&[], &mut [])
        } else {
            (
                std::slice::from_raw_parts(xyz as *const [f64; 3], n),
                std::slice::from_raw_parts_mut(out_u as *mut [f64; 3], n),
            )
        };
        f(x, time, u)
    })
}

/// A velocity source for [`Mesh::step`] (`asm_velocity`): a host linear
/// flow, a host closure, or drops in Stokes flow. Freed on drop. `Send`,
/// not `Sync`. The lifetime is that of what a callback closure borrows.
pub struct Velocity<'a> {
    raw: NonNull<sys::asm_velocity>,
    // Dropped after the C source (Drop::drop runs first).
    _ctx: Option<Box<VelocityCtx<'a>>>,
    _borrow: PhantomData<&'a mut ()>,
}

// SAFETY: an asm_velocity may be used from any one thread at a time, and
// the closure is Send.
unsafe impl Send for Velocity<'_> {}

fn adopt_velocity<'a>(
    code: sys::asm_status,
    raw: *mut sys::asm_velocity,
    ctx: Option<Box<VelocityCtx<'a>>>,
) -> Result<Velocity<'a>> {
    check(code)?;
    Ok(Velocity {
        raw: NonNull::new(raw).expect("asmesh returned ASM_OK and a NULL velocity source"),
        _ctx: ctx,
        _borrow: PhantomData,
    })
}

impl Velocity<'static> {
    /// Host linear flow u = u0 + G x (eq. 16); `gradient` rows as in
    /// [`Flow::gradient`], e.g. `Flow::Shear.gradient()` scaled by a rate.
    pub fn linear(gradient: [[f64; 3]; 3], u0: Option<[f64; 3]>) -> Result<Velocity<'static>> {
        let mut raw = ptr::null_mut();
        let code = unsafe {
            sys::asm_velocity_create_linear(
                &mut raw,
                gradient.as_ptr() as *const f64,
                u0.as_ref().map_or(ptr::null(), |u| u.as_ptr()),
            )
        };
        adopt_velocity(code, raw, None)
    }

    /// Drops of viscosity ratio `viscosity_ratio` (> 0) with constant
    /// tension in the imposed flow Ca G x (`None`: no imposed flow), node
    /// velocities from the boundary-integral equation (17) over every
    /// surface of the mesh.
    pub fn drops(
        gradient: Option<[[f64; 3]; 3]>,
        capillary_number: f64,
        viscosity_ratio: f64,
    ) -> Result<Velocity<'static>> {
        let mut raw = ptr::null_mut();
        let code = unsafe {
            sys::asm_velocity_create_drops(
                &mut raw,
                gradient
                    .as_ref()
                    .map_or(ptr::null(), |g| g.as_ptr() as *const f64),
                capillary_number,
                viscosity_ratio,
            )
        };
        adopt_velocity(code, raw, None)
    }
}

impl<'a> Velocity<'a> {
    /// Host velocities: `f(points, time, u)` fills one velocity per point,
    /// once per stage of a step, on the calling thread. An `Err` (or a
    /// non-finite velocity) fails the call with [`Status::Callback`](crate::Status::Callback),
    /// the mesh unchanged; a panic is resumed once the C call has returned.
    pub fn callback<F>(f: F) -> Result<Velocity<'a>>
    where
        F: FnMut(&[[f64; 3]], f64, &mut [[f64; 3]]) -> CallbackResult + Send + 'a,
    {
        let ctx = Box::new(VelocityCtx {
            f: RefCell::new(Box::new(f)),
        });
        let user_data = &*ctx as *const VelocityCtx<'a> as *mut c_void;
        let mut raw = ptr::null_mut();
        let code =
            unsafe { sys::asm_velocity_create_callback(&mut raw, Some(velocity_trampoline), user_data) };
        adopt_velocity(code, raw, Some(ctx))
    }

    /// The C handle, still owned by `self`.
    pub fn as_ptr(&self) -> *const sys::asm_velocity {
        self.raw.as_ptr()
    }
}

impl Drop for Velocity<'_> {
    fn drop(&mut self) {
        unsafe { sys::asm_velocity_destroy(self.raw.as_ptr()) }
    }
}

impl fmt::Debug for Velocity<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Velocity")
            .field("callback", &self._ctx.is_some())
            .finish_non_exhaustive()
    }
}

/// Report of [`Mesh::step`] / [`Mesh::advance`] (`asm_step_report`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepReport {
    /// Mesh time after the call.
    pub time: f64,
    /// The (last) step taken.
    pub dt: f64,
    /// Steps taken (1 for `step`).
    pub steps: usize,
    /// Vertices after restructuring.
    pub vertices: usize,
    /// Drop-solver iterations, summed over stages and steps.
    pub iterations: usize,
    /// Largest final relative residual of the solver.
    pub residual: f64,
    /// Max |u| over the nodes in the (last) step.
    pub max_speed: f64,
    /// Total enclosed volume after the call.
    pub volume: f64,
    /// By restructuring, summed.
    pub nodes_added: usize,
    pub nodes_removed: usize,
    pub flips: usize,
    /// `false` if any restructuring hit its pass cap (logged as a warning).
    pub restructure_converged: bool,
    /// Wall-clock time in the velocity source and in restructuring.
    pub seconds_velocity: f64,
    pub seconds_restructure: f64,
}

fn count(v: i64) -> usize {
    usize::try_from(v).unwrap_or(0)
}

impl From<&sys::asm_step_report> for StepReport {
    fn from(r: &sys::asm_step_report) -> Self {
        StepReport {
            time: r.time,
            dt: r.dt,
            steps: count(r.steps),
            vertices: count(r.vertices),
            iterations: count(r.iterations),
            residual: r.residual,
            max_speed: r.max_speed,
            volume: r.volume,
            nodes_added: count(r.nodes_added),
            nodes_removed: count(r.nodes_removed),
            flips: count(r.flips),
            restructure_converged: r.restructure_converged != 0,
            seconds_velocity: r.seconds_velocity,
            seconds_restructure: r.seconds_restructure,
        }
    }
}

fn new_step_report() -> sys::asm_step_report {
    sys::asm_step_report {
        struct_size: std::mem::size_of::<sys::asm_step_report>(),
        ..Default::default()
    }
}

impl Mesh {
    /// Simulation time (0 after creation; advanced by `step`, kept by clones).
    pub fn time(&self) -> f64 {
        let mut t = 0.0;
        infallible("asm_mesh_time", unsafe {
            sys::asm_mesh_time(&mut t, self.as_ptr())
        });
        t
    }

    /// Sets the simulation time (finite).
    pub fn set_time(&mut self, time: f64) -> Result<()> {
        check(unsafe { sys::asm_mesh_set_time(self.as_mut_ptr(), time) })
    }

    /// A source's velocity at each vertex at the mesh's time, without moving
    /// the nodes (the full velocity, whatever `ASM_PARAM_NORMAL_VELOCITY`).
    pub fn velocities(&self, velocity: &Velocity<'_>, params: Option<&Params>) -> Result<Vec<[f64; 3]>> {
        let mut u = vec![[0.0; 3]; self.vertex_count()];
        check_callbacks(unsafe {
            sys::asm_mesh_velocities(
                u.as_mut_ptr() as *mut f64,
                u.len(),
                self.as_ptr(),
                params_ptr(params),
                velocity.as_ptr(),
            )
        })?;
        Ok(u)
    }

    /// One Heun step of x' = u followed by restructuring (`asm_step`);
    /// `dt = 0` picks ASM_PARAM_TIME_STEP_FACTOR * l_min. Errors leave the
    /// mesh as it was.
    pub fn step(&mut self, velocity: &Velocity<'_>, dt: f64, params: Option<&Params>) -> Result<StepReport> {
        let mut r = new_step_report();
        check_callbacks(unsafe {
            sys::asm_step(
                self.as_mut_ptr(),
                params_ptr(params),
                velocity.as_ptr(),
                dt,
                &mut r,
            )
        })?;
        Ok(StepReport::from(&r))
    }

    /// Automatic steps until the mesh time reaches `t_end`, at most
    /// `max_steps` ([`Status::Limit`](crate::Status::Limit) beyond). On an
    /// error the mesh is left after the last successful step: its
    /// [`time`](Self::time) says how far it got.
    pub fn advance(
        &mut self,
        velocity: &Velocity<'_>,
        t_end: f64,
        max_steps: u64,
        params: Option<&Params>,
    ) -> Result<StepReport> {
        let max = i64::try_from(max_steps)
            .map_err(|_| invalid(format!("Mesh::advance: max_steps {max_steps} is too large")))?;
        let mut r = new_step_report();
        check_callbacks(unsafe {
            sys::asm_advance(
                self.as_mut_ptr(),
                params_ptr(params),
                velocity.as_ptr(),
                t_end,
                max,
                &mut r,
            )
        })?;
        Ok(StepReport::from(&r))
    }
}
