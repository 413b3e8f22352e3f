//! Adaptive restructuring: user length scales, `asm_restructure`, per-vertex
//! geometry and mesh quality.
use std::ffi::c_void;
use std::os::raw::c_int;
use std::ptr;
use std::sync::Arc;

use crate::callback::{self, check_callbacks, CallbackResult};
use crate::error::{check, infallible, Error, Result, Status};
use crate::mesh::Mesh;
use crate::params::{params_ptr, Params};
use crate::sys;
use crate::util::{cstring, owned_string};

/// A read-only view of the mesh that a length-scale callback is asked about
/// (the `const asm_mesh *` of `asm_length_scale_fn`), valid during the call
/// only. It reads counts, connectivity, fields and metadata; nothing that
/// could run callbacks or change the mesh.
#[derive(Clone, Copy)]
pub struct MeshRef<'a> {
    raw: &'a sys::asm_mesh,
}

impl<'a> MeshRef<'a> {
    fn ptr(&self) -> *const sys::asm_mesh {
        self.raw
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        let mut n = 0;
        infallible("asm_mesh_vertex_count", unsafe {
            sys::asm_mesh_vertex_count(&mut n, self.ptr())
        });
        n
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        let mut n = 0;
        infallible("asm_mesh_triangle_count", unsafe {
            sys::asm_mesh_triangle_count(&mut n, self.ptr())
        });
        n
    }

    /// The triangles (0-based vertex indices).
    pub fn triangles(&self) -> Vec<[i32; 3]> {
        let mut t = vec![[0; 3]; self.triangle_count()];
        infallible("asm_mesh_get_triangles", unsafe {
            sys::asm_mesh_get_triangles(t.as_mut_ptr() as *mut i32, t.len(), self.ptr())
        });
        t
    }

    /// A field's values, vertex-major (e.g. a membrane-strain field).
    pub fn field_get(&self, name: &str) -> Result<Vec<f64>> {
        let n = cstring("MeshRef::field_get", name)?;
        let mut k = 0;
        check(unsafe { sys::asm_mesh_field_components(&mut k, self.ptr(), n.as_ptr()) })?;
        let mut v = vec![0.0; self.vertex_count() * k as usize];
        check(unsafe { sys::asm_mesh_field_get(v.as_mut_ptr(), v.len(), self.ptr(), n.as_ptr()) })?;
        Ok(v)
    }

    /// A metadata value ([`Status::NotFound`] if absent).
    pub fn get_metadata(&self, key: &str) -> Result<String> {
        let k = cstring("MeshRef::get_metadata", key)?;
        let mut p = ptr::null();
        check(unsafe { sys::asm_mesh_get_metadata(&mut p, self.ptr(), k.as_ptr()) })?;
        Ok(unsafe { owned_string(p) })
    }
}

/// What a length-scale callback is called with: the mesh's current
/// vertices, their unit outward normals and principal curvatures
/// `[kmin, kmax]` (from the local parabolic fits), and the mesh itself.
pub struct LengthScaleInput<'a> {
    pub mesh: MeshRef<'a>,
    pub xyz: &'a [[f64; 3]],
    pub normals: &'a [[f64; 3]],
    pub curvatures: &'a [[f64; 2]],
}

type LengthScaleFn = dyn Fn(&LengthScaleInput<'_>, &mut [f64]) -> CallbackResult + Send + Sync + 'static;

/// A registered length-scale closure, shared by every mesh whose C mesh may
/// call it (see [`Mesh`]).
#[derive(Clone)]
pub(crate) struct LengthScaleRef(Arc<Box<LengthScaleFn>>);

// A Mesh stays UnwindSafe as it was before it held closures: a panic in a
// closure is caught before it reaches C and resumed after the call, which
// leaves the C mesh unchanged; the closure's own state is the caller's, as
// for any closure shared through an Arc.
impl std::panic::UnwindSafe for LengthScaleRef {}
impl std::panic::RefUnwindSafe for LengthScaleRef {}

unsafe extern "C" fn length_scale_trampoline(
    out_length: *mut f64,
    mesh: *const sys::asm_mesh,
    xyz: *const f64,
    normals: *const f64,
    curvatures: *const f64,
    n: usize,
    user_data: *mut c_void,
) -> c_int {
    // SAFETY: user_data is the Box<LengthScaleFn> inside an Arc that a Mesh
    // holding this registration keeps alive; the arrays hold n vertices
    // (the header's contract); mesh is valid for the call.
    let f = &*(user_data as *const Box<LengthScaleFn>);
    callback::run_shared(|| {
        let input = if n == 0 {
            LengthScaleInput {
                mesh: MeshRef { raw: &*mesh },
                xyz: &[],
                normals: &[],
                curvatures: &[],
            }
        } else {
            LengthScaleInput {
                mesh: MeshRef { raw: &*mesh },
                xyz: std::slice::from_raw_parts(xyz as *const [f64; 3], n),
                normals: std::slice::from_raw_parts(normals as *const [f64; 3], n),
                curvatures: std::slice::from_raw_parts(curvatures as *const [f64; 2], n),
            }
        };
        let out: &mut [f64] = if n == 0 {
            &mut []
        } else {
            std::slice::from_raw_parts_mut(out_length, n)
        };
        f(&input, out)
    })
}

/// Report of [`Mesh::restructure`] (`asm_restructure_report`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RestructureReport {
    /// Vertices before and after.
    pub nodes_in: usize,
    pub nodes_out: usize,
    /// By three-node additions (Fig. 10) and repair.
    pub nodes_added: usize,
    /// By one-node subtractions (Fig. 11) and repair.
    pub nodes_removed: usize,
    /// Reconnections (A.1).
    pub flips: usize,
    /// Relaxation steps of eq. (9), global + local.
    pub relax_iterations: usize,
    /// Restructuring passes.
    pub passes: u32,
    /// Eq. (11), (12) and (A.1) hold everywhere.
    pub converged: bool,
    /// Mesh energy eq. (1) of the input and of the output.
    pub energy_before: f64,
    pub energy_after: f64,
    /// Max over edges of |l / l0 - 1| at the end.
    pub max_tension: f64,
    /// Max relaxation speed of eq. (11) at the end.
    pub max_speed: f64,
    /// Integral of rho0 over the output (eq. 14).
    pub target_nodes: f64,
    /// Wall-clock time of the call.
    pub seconds: f64,
    /// Input nodes kept as sharp features (`Param::FEATURES`; their
    /// neighbours are kept too), in the last round.
    pub kept_nodes: usize,
}

fn count(v: i64) -> usize {
    usize::try_from(v).unwrap_or(0)
}

impl From<&sys::asm_restructure_report> for RestructureReport {
    fn from(r: &sys::asm_restructure_report) -> Self {
        RestructureReport {
            nodes_in: count(r.nodes_in),
            nodes_out: count(r.nodes_out),
            nodes_added: count(r.nodes_added),
            nodes_removed: count(r.nodes_removed),
            flips: count(r.flips),
            relax_iterations: count(r.relax_iterations),
            passes: u32::try_from(r.passes).unwrap_or(0),
            converged: r.converged != 0,
            energy_before: r.energy_before,
            energy_after: r.energy_after,
            max_tension: r.max_tension,
            max_speed: r.max_speed,
            target_nodes: r.target_nodes,
            seconds: r.seconds,
            kept_nodes: count(r.kept_nodes),
        }
    }
}

/// Per-vertex quantities of [`Mesh::geometry`] (`ASM_GEOMETRY_*`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Geometry {
    /// [3] unit outward normal.
    Normals,
    /// [2] kmin, kmax.
    Curvatures,
    /// [1] (kmin + kmax) / 2.
    MeanCurvature,
    /// [1] L of eq. (5), with the gap scale and the length-scale callbacks.
    LengthScale,
    /// [1] optimal node density rho0, eq. (14).
    Density,
    /// [1] optimal edge length l0' at the node, eq. (A.4).
    EdgeLength,
    /// [1] distance to the nearest other surface; +inf if none.
    Gap,
}

impl Geometry {
    pub fn code(self) -> i32 {
        match self {
            Geometry::Normals => sys::ASM_GEOMETRY_NORMALS,
            Geometry::Curvatures => sys::ASM_GEOMETRY_CURVATURES,
            Geometry::MeanCurvature => sys::ASM_GEOMETRY_MEAN_CURVATURE,
            Geometry::LengthScale => sys::ASM_GEOMETRY_LENGTH_SCALE,
            Geometry::Density => sys::ASM_GEOMETRY_DENSITY,
            Geometry::EdgeLength => sys::ASM_GEOMETRY_EDGE_LENGTH,
            Geometry::Gap => sys::ASM_GEOMETRY_GAP,
        }
    }

    /// Doubles per vertex (`asm_geometry_components`).
    pub fn components(self) -> usize {
        geometry_components(self.code()).expect("asm_geometry_components refused a known quantity")
    }
}

/// Doubles per vertex of a geometry quantity given by its C code
/// (`asm_geometry_components`); unknown codes fail with `InvalidArgument`.
pub fn geometry_components(quantity: i32) -> Result<usize> {
    let mut k = 0i32;
    check(unsafe { sys::asm_geometry_components(&mut k, quantity) })?;
    Ok(k as usize)
}

/// Mesh quality of [`Mesh::quality`] (`asm_quality`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Quality {
    pub vertices: usize,
    pub triangles: usize,
    /// Mean, standard deviation, min and max over edges of l / l0 (A.5).
    pub edge_ratio_mean: f64,
    pub edge_ratio_std: f64,
    pub edge_ratio_min: f64,
    pub edge_ratio_max: f64,
    /// Smallest and largest triangle angle, degrees.
    pub min_angle_deg: f64,
    pub max_angle_deg: f64,
    /// Mesh energy, eq. (1).
    pub energy: f64,
    /// Integral of rho0 over the surface, eq. (14).
    pub target_nodes: f64,
    /// `valence[k]` counts nodes of Nc = k; the last bin Nc >= 15.
    pub valence: [usize; sys::ASM_VALENCE_BINS],
}

impl From<&sys::asm_quality> for Quality {
    fn from(q: &sys::asm_quality) -> Self {
        let mut valence = [0usize; sys::ASM_VALENCE_BINS];
        for (v, &c) in valence.iter_mut().zip(q.valence.iter()) {
            *v = count(c);
        }
        Quality {
            vertices: count(q.vertices),
            triangles: count(q.triangles),
            edge_ratio_mean: q.edge_ratio_mean,
            edge_ratio_std: q.edge_ratio_std,
            edge_ratio_min: q.edge_ratio_min,
            edge_ratio_max: q.edge_ratio_max,
            min_angle_deg: q.min_angle_deg,
            max_angle_deg: q.max_angle_deg,
            energy: q.energy,
            target_nodes: q.target_nodes,
            valence,
        }
    }
}

impl Mesh {
    /// Registers a user length scale L_k of eq. (5) (at most
    /// `ASM_MAX_LENGTH_SCALES`, [`Status::Limit`] beyond). `f(input, out)`
    /// is called once per restructuring, geometry of a length quantity or
    /// quality measure, on the calling thread, with `out` (one length per
    /// vertex) filled with +inf (= no bound); each written length must be
    /// positive. An `Err` fails that call with [`Status::Callback`] and the
    /// closure's message, the mesh unchanged; a panic is resumed once the C
    /// call has returned. The closure is `Fn + Send + Sync` because clones
    /// of the mesh share it (and may live on other threads).
    pub fn add_length_scale<F>(&mut self, f: F) -> Result<()>
    where
        F: Fn(&LengthScaleInput<'_>, &mut [f64]) -> CallbackResult + Send + Sync + 'static,
    {
        let ctx = LengthScaleRef(Arc::new(Box::new(f)));
        let user_data = &*ctx.0 as *const Box<LengthScaleFn> as *mut c_void;
        check(unsafe {
            sys::asm_mesh_add_length_scale(self.as_mut_ptr(), Some(length_scale_trampoline), user_data)
        })?;
        self.length_scales.push(ctx);
        Ok(())
    }

    /// Removes every length-scale callback (and drops this mesh's references
    /// to the closures).
    pub fn clear_length_scales(&mut self) -> Result<()> {
        check(unsafe { sys::asm_mesh_clear_length_scales(self.as_mut_ptr()) })?;
        self.length_scales.clear();
        Ok(())
    }

    /// Number of length-scale closures this mesh keeps alive.
    pub fn length_scale_count(&self) -> usize {
        self.length_scales.len()
    }

    /// Restructures the mesh in place (`asm_restructure`, Sec. 2.2 and App.
    /// A of the paper). Errors leave the mesh unchanged, except
    /// [`Status::NotConverged`]: the pass cap was reached and the mesh IS
    /// restructured (valid, not fully equilibrated).
    pub fn restructure(&mut self, params: Option<&Params>) -> Result<RestructureReport> {
        let mut r = sys::asm_restructure_report {
            struct_size: std::mem::size_of::<sys::asm_restructure_report>(),
            ..Default::default()
        };
        check_callbacks(unsafe { sys::asm_restructure(self.as_mut_ptr(), params_ptr(params), &mut r) })?;
        Ok(RestructureReport::from(&r))
    }

    /// A per-vertex quantity, vertex-major (`quantity.components()` values
    /// per vertex). Length quantities call the length-scale callbacks.
    pub fn geometry(&self, quantity: Geometry, params: Option<&Params>) -> Result<Vec<f64>> {
        let mut v = vec![0.0; self.vertex_count() * quantity.components()];
        check_callbacks(unsafe {
            sys::asm_mesh_geometry(
                v.as_mut_ptr(),
                v.len(),
                self.as_ptr(),
                params_ptr(params),
                quantity.code(),
            )
        })?;
        Ok(v)
    }

    /// The mesh's quality against the optimal edge lengths of the params'
    /// alpha (calls the length-scale callbacks).
    pub fn quality(&self, params: Option<&Params>) -> Result<Quality> {
        let mut q = sys::asm_quality {
            struct_size: std::mem::size_of::<sys::asm_quality>(),
            ..Default::default()
        };
        check_callbacks(unsafe { sys::asm_mesh_quality(&mut q, self.as_ptr(), params_ptr(params)) })?;
        Ok(Quality::from(&q))
    }
}

/// For messages of checks made on the Rust side.
pub(crate) fn invalid(message: String) -> Error {
    Error::new(Status::InvalidArgument, message)
}
