//! Safe Rust API for asmesh, adaptive meshes on closed surfaces after
//! Cristini, Blawzdziewicz & Loewenberg, J. Comput. Phys. 168 (2001) 445.
//!
//! ```no_run
//! let drop = asmesh::Mesh::sphere(3, 1.0, None)?;
//! println!("{} vertices, volume {:.4}", drop.vertex_count(), drop.volume(asmesh::Surface::All)?);
//! # Ok::<(), asmesh::Error>(())
//! ```
//!
//! * Handles ([`Mesh`], [`Params`], [`Series`]) free their C object on drop.
//!   They are `Send` (a handle may move to another thread) but not `Sync`:
//!   the C library allows distinct handles on distinct threads at once, but
//!   one handle must not be used by two threads at a time, and `&Mesh` on
//!   two threads would do that even for reads. Share one behind a `Mutex`.
//! * Every fallible call returns [`Result`]; an [`Error`] carries the
//!   [`Status`] (the `ASM_E_*` code) and the library's message, which names
//!   what was wrong and where (argument, vertex, triangle, file and line).
//! * Arrays are slices: vertices `&[[f64; 3]]`, triangles `&[[i32; 3]]` with
//!   0-based vertex indices, as in C.
//! * Callbacks are closures. A closure returning `Err` makes the call fail
//!   with [`Status::Callback`] and the closure's message; a closure that
//!   panics never unwinds into C: the panic is caught in the trampoline,
//!   the library is told to stop, and the panic is resumed (with
//!   `std::panic::resume_unwind`) once the C call has returned.
//! * Length-scale closures ([`Mesh::add_length_scale`]) live as long as the
//!   mesh holds them: they are reference-counted, and clones and merges of
//!   the mesh (which copy the C registrations) share them.
//!
//! Adding a wrapper for a new C function: declare it in `asmesh-sys` (the
//! test `header_sync` insists), then a method that calls it inside `unsafe`
//! and passes the status to `check` (and, for callbacks, a trampoline that
//! runs the closure through `callback::run`).

mod callback;
mod error;
mod evolve;
mod io;
mod log;
mod mesh;
mod params;
mod restructure;
mod util;

pub use asmesh_sys as sys;
pub use callback::CallbackResult;
pub use error::{last_error_message, status_string, Error, Result, Status};
pub use evolve::{flow_gradient, Flow, StepReport, Velocity};
pub use io::{Format, Series};
pub use log::{clear_log_callback, set_log_callback, LogLevel};
pub use mesh::{FieldFlags, Mesh, Surface};
pub use params::{Param, ParamType, Params};
pub use restructure::{geometry_components, Geometry, LengthScaleInput, MeshRef, Quality, RestructureReport};

/// Run-time library version as MAJOR*10000 + MINOR*100 + PATCH.
pub fn version() -> u32 {
    // SAFETY: no arguments, no failure.
    unsafe { sys::asm_version() }
}

/// Run-time library version "MAJOR.MINOR.PATCH".
pub fn version_string() -> &'static str {
    // SAFETY: the library returns a static NUL-terminated string.
    unsafe { util::static_str(sys::asm_version_string()) }
}

/// C functions of `asmesh.h` that have no safe wrapper of their own, with the
/// reason. The test `tests/coverage.rs` fails for any C function that is
/// neither called by this crate nor listed here.
pub const DELIBERATELY_UNWRAPPED: &[(&str, &str)] = &[(
    "asm_free",
    "memory the library returns (asm_mesh_encode) is copied into a Vec<u8> and freed \
     inside Mesh::encode; Rust code never owns library memory",
)];
