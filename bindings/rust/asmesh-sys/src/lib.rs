//! Raw declarations of the asmesh C API, `include/asmesh/asmesh.h`.
//!
//! One `extern "C"` declaration per function of the header, with the C
//! parameter names, one constant per integer `ASM_*` macro, the opaque handle
//! types and the callback typedefs. Nothing here is safe to call without
//! reading the header's contract; use the `asmesh` crate instead.
//!
//! Type mapping: `int32_t` → `i32`, `int64_t` → `i64`, `uint32_t` → `u32`,
//! `size_t` → `usize`, `double` → `f64`, `int` → `c_int`, `char` → `c_char`,
//! `T *` → `*mut T`, `const T *` → `*const T`, `asm_mesh **` →
//! `*mut *mut asm_mesh`, a function-pointer typedef → `Option<unsafe extern
//! "C" fn(..)>` (so that NULL is `None`). The test `tests/header_sync.rs`
//! parses the header and this file and fails if any declaration, typedef or
//! constant differs, so the two cannot drift.
//!
//! Linking: `build.rs` finds `libasmesh` through `ASMESH_LIB_DIR` or the
//! pkg-config file `asmesh.pc` and tells dependants where it is through
//! `DEP_ASMESH_LIB_DIR` / `DEP_ASMESH_INCLUDE` (see the README).
#![allow(non_camel_case_types)]

use std::marker::{PhantomData, PhantomPinned};
use std::os::raw::{c_char, c_int, c_void};

// ------------------------------------------------------------ status codes --

/// Result of every fallible call: `ASM_OK` or one of the `ASM_E_*` codes.
pub type asm_status = i32;

pub const ASM_OK: asm_status = 0;
pub const ASM_E_INVALID_ARGUMENT: asm_status = -1;
pub const ASM_E_INVALID_MESH: asm_status = -2;
pub const ASM_E_IO: asm_status = -3;
pub const ASM_E_FORMAT: asm_status = -4;
pub const ASM_E_OUT_OF_MEMORY: asm_status = -5;
pub const ASM_E_CALLBACK: asm_status = -6;
pub const ASM_E_NOT_CONVERGED: asm_status = -7;
pub const ASM_E_UNSUPPORTED: asm_status = -8;
pub const ASM_E_INTERNAL: asm_status = -9;
pub const ASM_E_LIMIT: asm_status = -10;
pub const ASM_E_NOT_FOUND: asm_status = -11;

// -------------------------------------------------------------- log levels --

pub const ASM_LOG_ERROR: i32 = 0;
pub const ASM_LOG_WARNING: i32 = 1;
pub const ASM_LOG_INFO: i32 = 2;
pub const ASM_LOG_DEBUG: i32 = 3;

// -------------------------------------------------------------- parameters --

pub const ASM_PARAM_ALPHA: i32 = 1;
pub const ASM_PARAM_MAX_LENGTH: i32 = 2;
pub const ASM_PARAM_EPSILON: i32 = 3;
pub const ASM_PARAM_RELAX_STEP: i32 = 4;
pub const ASM_PARAM_GAP_COEFFICIENT: i32 = 5;
pub const ASM_PARAM_MAX_PASSES: i32 = 6;
pub const ASM_PARAM_MAX_THREADS: i32 = 7;
pub const ASM_PARAM_MAX_VERTICES: i32 = 8;
pub const ASM_PARAM_DRACO_BITS: i32 = 9;
pub const ASM_PARAM_DRACO_SPEED: i32 = 10;
pub const ASM_PARAM_PLY_ASCII: i32 = 11;
pub const ASM_PARAM_TIME_STEP_FACTOR: i32 = 12;
pub const ASM_PARAM_BEM_TOLERANCE: i32 = 13;
pub const ASM_PARAM_BEM_MAX_ITERATIONS: i32 = 14;
pub const ASM_PARAM_NORMAL_VELOCITY: i32 = 15;
pub const ASM_PARAM_FEATURES: i32 = 16;
pub const ASM_PARAM_VALENCE_BAND: i32 = 17;
pub const ASM_PARAM_COUNT_: i32 = 18;

pub const ASM_PARAM_TYPE_DOUBLE: i32 = 1;
pub const ASM_PARAM_TYPE_INT: i32 = 2;

// --------------------------------------------------------- surfaces, fields --

pub const ASM_ALL_SURFACES: i32 = -1;
pub const ASM_FIELD_CONSERVED: i32 = 1;

// ----------------------------------------------------------------- formats --

pub const ASM_FORMAT_AUTO: i32 = 0;
pub const ASM_FORMAT_OBJ: i32 = 1;
pub const ASM_FORMAT_OFF: i32 = 2;
pub const ASM_FORMAT_PLY: i32 = 3;
pub const ASM_FORMAT_VTP: i32 = 4;
pub const ASM_FORMAT_DRACO: i32 = 5;

// ------------------------------------------------- restructuring, geometry --

/// Most length-scale callbacks one mesh holds.
pub const ASM_MAX_LENGTH_SCALES: usize = 8;

pub const ASM_GEOMETRY_NORMALS: i32 = 1;
pub const ASM_GEOMETRY_CURVATURES: i32 = 2;
pub const ASM_GEOMETRY_MEAN_CURVATURE: i32 = 3;
pub const ASM_GEOMETRY_LENGTH_SCALE: i32 = 4;
pub const ASM_GEOMETRY_DENSITY: i32 = 5;
pub const ASM_GEOMETRY_EDGE_LENGTH: i32 = 6;
pub const ASM_GEOMETRY_GAP: i32 = 7;

/// Bins of `asm_quality::valence` (the last counts Nc >= ASM_VALENCE_BINS - 1).
pub const ASM_VALENCE_BINS: usize = 16;

// ------------------------------------------------------------------ flows --

pub const ASM_FLOW_NONE: i32 = 0;
pub const ASM_FLOW_SHEAR: i32 = 1;
pub const ASM_FLOW_AXISYMMETRIC_STRAIN: i32 = 2;
pub const ASM_FLOW_PLANAR_EXTENSION: i32 = 3;

// ----------------------------------------------------------- opaque handles --

/// Opaque parameter set (`asm_params *`).
#[repr(C)]
pub struct asm_params {
    _private: [u8; 0],
    _marker: PhantomData<(*mut u8, PhantomPinned)>,
}

/// Opaque mesh (`asm_mesh *`).
#[repr(C)]
pub struct asm_mesh {
    _private: [u8; 0],
    _marker: PhantomData<(*mut u8, PhantomPinned)>,
}

/// Opaque VTK time series (`asm_series *`).
#[repr(C)]
pub struct asm_series {
    _private: [u8; 0],
    _marker: PhantomData<(*mut u8, PhantomPinned)>,
}

/// Opaque velocity source of `asm_step` (`asm_velocity *`).
#[repr(C)]
pub struct asm_velocity {
    _private: [u8; 0],
    _marker: PhantomData<(*mut u8, PhantomPinned)>,
}

// ----------------------------------------------------------------- structs --
//
// Mirrors of the header's report structs, field for field (the test
// header_sync compares names, types and order). Set `struct_size` to
// `size_of::<T>()` before passing one to the library.

/// Report of `asm_restructure`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct asm_restructure_report {
    pub struct_size: usize,
    pub nodes_in: i64,
    pub nodes_out: i64,
    pub nodes_added: i64,
    pub nodes_removed: i64,
    pub flips: i64,
    pub relax_iterations: i64,
    pub passes: i32,
    pub converged: i32,
    pub energy_before: f64,
    pub energy_after: f64,
    pub max_tension: f64,
    pub max_speed: f64,
    pub target_nodes: f64,
    pub seconds: f64,
    pub kept_nodes: i64,
}

/// Mesh quality of `asm_mesh_quality`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct asm_quality {
    pub struct_size: usize,
    pub vertices: i64,
    pub triangles: i64,
    pub edge_ratio_mean: f64,
    pub edge_ratio_std: f64,
    pub edge_ratio_min: f64,
    pub edge_ratio_max: f64,
    pub min_angle_deg: f64,
    pub max_angle_deg: f64,
    pub energy: f64,
    pub target_nodes: f64,
    pub valence: [i64; ASM_VALENCE_BINS],
}

/// Report of `asm_step` / `asm_advance`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct asm_step_report {
    pub struct_size: usize,
    pub time: f64,
    pub dt: f64,
    pub steps: i64,
    pub vertices: i64,
    pub iterations: i64,
    pub residual: f64,
    pub max_speed: f64,
    pub volume: f64,
    pub nodes_added: i64,
    pub nodes_removed: i64,
    pub flips: i64,
    pub restructure_converged: i32,
    pub reserved_: i32,
    pub seconds_velocity: f64,
    pub seconds_restructure: f64,
}

// --------------------------------------------------------------- callbacks --

/// `asm_log_fn`: level is one of `ASM_LOG_*`; message is valid only during the call.
pub type asm_log_fn =
    Option<unsafe extern "C" fn(level: i32, message: *const c_char, user_data: *mut c_void)>;

/// `asm_radius_fn`: writes `n` radii for `n` unit directions; 0 = success.
pub type asm_radius_fn = Option<
    unsafe extern "C" fn(out_r: *mut f64, dirs: *const f64, n: usize, user_data: *mut c_void) -> c_int,
>;

/// `asm_length_scale_fn`: writes `n` lengths (arriving as +inf) for the
/// mesh's `n` vertices; 0 = success.
pub type asm_length_scale_fn = Option<
    unsafe extern "C" fn(
        out_length: *mut f64,
        mesh: *const asm_mesh,
        xyz: *const f64,
        normals: *const f64,
        curvatures: *const f64,
        n: usize,
        user_data: *mut c_void,
    ) -> c_int,
>;

/// `asm_velocity_fn`: writes `3 n` velocities at `n` points at `time`; 0 = success.
pub type asm_velocity_fn = Option<
    unsafe extern "C" fn(
        out_u: *mut f64,
        xyz: *const f64,
        n: usize,
        time: f64,
        user_data: *mut c_void,
    ) -> c_int,
>;

// --------------------------------------------------------------- functions --

extern "C" {
    // Status and version.
    pub fn asm_status_string(status: asm_status) -> *const c_char;
    pub fn asm_last_error() -> *const c_char;
    pub fn asm_version() -> u32;
    pub fn asm_version_string() -> *const c_char;

    // Memory and logging.
    pub fn asm_free(ptr: *mut c_void);
    pub fn asm_set_log_callback(r#fn: asm_log_fn, max_level: i32, user_data: *mut c_void);

    // Parameters.
    pub fn asm_params_create(out: *mut *mut asm_params) -> asm_status;
    pub fn asm_params_clone(out: *mut *mut asm_params, params: *const asm_params) -> asm_status;
    pub fn asm_params_destroy(params: *mut asm_params);
    pub fn asm_params_set_double(params: *mut asm_params, key: i32, value: f64) -> asm_status;
    pub fn asm_params_set_int(params: *mut asm_params, key: i32, value: i64) -> asm_status;
    pub fn asm_params_get_double(out: *mut f64, params: *const asm_params, key: i32) -> asm_status;
    pub fn asm_params_get_int(out: *mut i64, params: *const asm_params, key: i32) -> asm_status;
    pub fn asm_params_bounds(out_min: *mut f64, out_max: *mut f64, key: i32) -> asm_status;
    pub fn asm_param_type(out: *mut i32, key: i32) -> asm_status;
    pub fn asm_param_name(key: i32) -> *const c_char;

    // Meshes.
    pub fn asm_mesh_create(
        out: *mut *mut asm_mesh,
        xyz: *const f64,
        n_vertices: usize,
        triangles: *const i32,
        n_triangles: usize,
    ) -> asm_status;
    pub fn asm_mesh_create_sphere(
        out: *mut *mut asm_mesh,
        subdivisions: i32,
        radius: f64,
        center: *const f64,
    ) -> asm_status;
    pub fn asm_mesh_create_ellipsoid(
        out: *mut *mut asm_mesh,
        subdivisions: i32,
        a: f64,
        b: f64,
        c: f64,
        center: *const f64,
    ) -> asm_status;
    pub fn asm_mesh_create_star(
        out: *mut *mut asm_mesh,
        subdivisions: i32,
        radius: asm_radius_fn,
        center: *const f64,
        user_data: *mut c_void,
    ) -> asm_status;
    pub fn asm_mesh_destroy(mesh: *mut asm_mesh);
    pub fn asm_mesh_clone(out: *mut *mut asm_mesh, mesh: *const asm_mesh) -> asm_status;
    pub fn asm_mesh_merge(out: *mut *mut asm_mesh, a: *const asm_mesh, b: *const asm_mesh) -> asm_status;
    pub fn asm_mesh_vertex_count(out: *mut usize, mesh: *const asm_mesh) -> asm_status;
    pub fn asm_mesh_triangle_count(out: *mut usize, mesh: *const asm_mesh) -> asm_status;
    pub fn asm_mesh_surface_count(out: *mut usize, mesh: *const asm_mesh) -> asm_status;
    pub fn asm_mesh_get_vertices(out: *mut f64, capacity: usize, mesh: *const asm_mesh) -> asm_status;
    pub fn asm_mesh_get_triangles(out: *mut i32, capacity: usize, mesh: *const asm_mesh) -> asm_status;
    pub fn asm_mesh_get_surface_ids(out: *mut i32, capacity: usize, mesh: *const asm_mesh) -> asm_status;
    pub fn asm_mesh_set_vertices(mesh: *mut asm_mesh, xyz: *const f64, n_vertices: usize) -> asm_status;
    pub fn asm_mesh_area(out: *mut f64, mesh: *const asm_mesh, surface: i32) -> asm_status;
    pub fn asm_mesh_volume(out: *mut f64, mesh: *const asm_mesh, surface: i32) -> asm_status;
    pub fn asm_mesh_centroid(out: *mut f64, mesh: *const asm_mesh, surface: i32) -> asm_status;

    // Vertex fields.
    pub fn asm_mesh_field_add(
        mesh: *mut asm_mesh,
        name: *const c_char,
        components: i32,
        flags: i32,
    ) -> asm_status;
    pub fn asm_mesh_field_remove(mesh: *mut asm_mesh, name: *const c_char) -> asm_status;
    pub fn asm_mesh_field_count(out: *mut usize, mesh: *const asm_mesh) -> asm_status;
    pub fn asm_mesh_field_name(out: *mut *const c_char, mesh: *const asm_mesh, index: usize) -> asm_status;
    pub fn asm_mesh_field_components(out: *mut i32, mesh: *const asm_mesh, name: *const c_char)
        -> asm_status;
    pub fn asm_mesh_field_flags(out: *mut i32, mesh: *const asm_mesh, name: *const c_char) -> asm_status;
    pub fn asm_mesh_field_get(
        out: *mut f64,
        capacity: usize,
        mesh: *const asm_mesh,
        name: *const c_char,
    ) -> asm_status;
    pub fn asm_mesh_field_set(
        mesh: *mut asm_mesh,
        name: *const c_char,
        values: *const f64,
        n_values: usize,
    ) -> asm_status;

    // Metadata.
    pub fn asm_mesh_set_metadata(mesh: *mut asm_mesh, key: *const c_char, value: *const c_char)
        -> asm_status;
    pub fn asm_mesh_get_metadata(
        out: *mut *const c_char,
        mesh: *const asm_mesh,
        key: *const c_char,
    ) -> asm_status;
    pub fn asm_mesh_metadata_count(out: *mut usize, mesh: *const asm_mesh) -> asm_status;
    pub fn asm_mesh_metadata_key(out: *mut *const c_char, mesh: *const asm_mesh, index: usize) -> asm_status;

    // Mesh I/O.
    pub fn asm_mesh_read(
        out: *mut *mut asm_mesh,
        path: *const c_char,
        format: i32,
        params: *const asm_params,
    ) -> asm_status;
    pub fn asm_mesh_write(
        mesh: *const asm_mesh,
        path: *const c_char,
        format: i32,
        params: *const asm_params,
    ) -> asm_status;
    pub fn asm_mesh_encode(
        out: *mut *mut c_void,
        out_size: *mut usize,
        mesh: *const asm_mesh,
        params: *const asm_params,
    ) -> asm_status;
    pub fn asm_mesh_decode(
        out: *mut *mut asm_mesh,
        data: *const c_void,
        size: usize,
        params: *const asm_params,
    ) -> asm_status;
    pub fn asm_series_create(
        out: *mut *mut asm_series,
        directory: *const c_char,
        prefix: *const c_char,
    ) -> asm_status;
    pub fn asm_series_write(series: *mut asm_series, mesh: *const asm_mesh, time: f64) -> asm_status;
    pub fn asm_series_destroy(series: *mut asm_series);

    // Adaptive restructuring.
    pub fn asm_mesh_add_length_scale(
        mesh: *mut asm_mesh,
        r#fn: asm_length_scale_fn,
        user_data: *mut c_void,
    ) -> asm_status;
    pub fn asm_mesh_clear_length_scales(mesh: *mut asm_mesh) -> asm_status;
    pub fn asm_restructure(
        mesh: *mut asm_mesh,
        params: *const asm_params,
        report: *mut asm_restructure_report,
    ) -> asm_status;
    pub fn asm_geometry_components(out: *mut i32, quantity: i32) -> asm_status;
    pub fn asm_mesh_geometry(
        out: *mut f64,
        capacity: usize,
        mesh: *const asm_mesh,
        params: *const asm_params,
        quantity: i32,
    ) -> asm_status;
    pub fn asm_mesh_quality(
        out: *mut asm_quality,
        mesh: *const asm_mesh,
        params: *const asm_params,
    ) -> asm_status;

    // Evolution.
    pub fn asm_flow_gradient(out: *mut f64, flow: i32) -> asm_status;
    pub fn asm_velocity_create_linear(
        out: *mut *mut asm_velocity,
        gradient: *const f64,
        u0: *const f64,
    ) -> asm_status;
    pub fn asm_velocity_create_callback(
        out: *mut *mut asm_velocity,
        r#fn: asm_velocity_fn,
        user_data: *mut c_void,
    ) -> asm_status;
    pub fn asm_velocity_create_drops(
        out: *mut *mut asm_velocity,
        gradient: *const f64,
        capillary_number: f64,
        viscosity_ratio: f64,
    ) -> asm_status;
    pub fn asm_velocity_destroy(velocity: *mut asm_velocity);
    pub fn asm_mesh_time(out: *mut f64, mesh: *const asm_mesh) -> asm_status;
    pub fn asm_mesh_set_time(mesh: *mut asm_mesh, time: f64) -> asm_status;
    pub fn asm_mesh_velocities(
        out: *mut f64,
        capacity: usize,
        mesh: *const asm_mesh,
        params: *const asm_params,
        velocity: *const asm_velocity,
    ) -> asm_status;
    pub fn asm_step(
        mesh: *mut asm_mesh,
        params: *const asm_params,
        velocity: *const asm_velocity,
        dt: f64,
        report: *mut asm_step_report,
    ) -> asm_status;
    pub fn asm_advance(
        mesh: *mut asm_mesh,
        params: *const asm_params,
        velocity: *const asm_velocity,
        t_end: f64,
        max_steps: i64,
        report: *mut asm_step_report,
    ) -> asm_status;
}
