//! Mesh files, in-memory Draco buffers and VTK time series.
use std::ffi::c_void;
use std::path::Path;
use std::ptr::{self, NonNull};

use crate::error::{check, Result};
use crate::mesh::Mesh;
use crate::params::{params_ptr, Params};
use crate::sys;
use crate::util::{cpath, cstring};

/// File formats (`ASM_FORMAT_*`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Format {
    /// From the file name's extension.
    Auto,
    /// Wavefront .obj (geometry only).
    Obj,
    /// .off (geometry only).
    Off,
    /// .ply, ASCII or binary, with fields.
    Ply,
    /// VTK XML PolyData .vtp (write only).
    Vtp,
    /// Google Draco .drc, with fields and metadata.
    Draco,
}

impl Format {
    pub fn code(self) -> i32 {
        match self {
            Format::Auto => sys::ASM_FORMAT_AUTO,
            Format::Obj => sys::ASM_FORMAT_OBJ,
            Format::Off => sys::ASM_FORMAT_OFF,
            Format::Ply => sys::ASM_FORMAT_PLY,
            Format::Vtp => sys::ASM_FORMAT_VTP,
            Format::Draco => sys::ASM_FORMAT_DRACO,
        }
    }
}

impl Mesh {
    /// Reads a mesh file and validates it. Errors name the file and line.
    pub fn read(path: impl AsRef<Path>, format: Format, params: Option<&Params>) -> Result<Mesh> {
        let p = cpath("Mesh::read", path.as_ref())?;
        let mut raw = ptr::null_mut();
        check(unsafe { sys::asm_mesh_read(&mut raw, p.as_ptr(), format.code(), params_ptr(params)) })?;
        Ok(unsafe { Mesh::from_raw(NonNull::new(raw).expect("asm_mesh_read returned NULL")) })
    }

    /// Writes a mesh file (see the header for what each format holds).
    pub fn write(&self, path: impl AsRef<Path>, format: Format, params: Option<&Params>) -> Result<()> {
        let p = cpath("Mesh::write", path.as_ref())?;
        check(unsafe { sys::asm_mesh_write(self.as_ptr(), p.as_ptr(), format.code(), params_ptr(params)) })
    }

    /// Encodes the mesh as Draco (with fields and metadata).
    pub fn encode(&self, params: Option<&Params>) -> Result<Vec<u8>> {
        let mut data: *mut c_void = ptr::null_mut();
        let mut size = 0usize;
        check(unsafe { sys::asm_mesh_encode(&mut data, &mut size, self.as_ptr(), params_ptr(params)) })?;
        // SAFETY: on success data holds size bytes owned by the library.
        let bytes = if size == 0 {
            Vec::new()
        } else {
            unsafe { std::slice::from_raw_parts(data as *const u8, size) }.to_vec()
        };
        unsafe { sys::asm_free(data) };
        Ok(bytes)
    }

    /// Decodes a Draco buffer (from [`encode`](Self::encode) or any Draco encoder).
    pub fn decode(data: &[u8], params: Option<&Params>) -> Result<Mesh> {
        let mut raw = ptr::null_mut();
        check(unsafe {
            sys::asm_mesh_decode(
                &mut raw,
                data.as_ptr() as *const c_void,
                data.len(),
                params_ptr(params),
            )
        })?;
        Ok(unsafe { Mesh::from_raw(NonNull::new(raw).expect("asm_mesh_decode returned NULL")) })
    }
}

/// A VTK time series: DIR/PREFIX_000000.vtp, ... and DIR/PREFIX.pvd,
/// rewritten after every frame (`asm_series`). Freed on drop (the files
/// stay). `Send`, not `Sync`.
pub struct Series {
    raw: NonNull<sys::asm_series>,
}

// SAFETY: an asm_series may be used from any one thread at a time.
unsafe impl Send for Series {}

impl Series {
    /// Starts a series in an existing directory.
    pub fn create(directory: impl AsRef<Path>, prefix: &str) -> Result<Series> {
        let d = cpath("Series::create", directory.as_ref())?;
        let p = cstring("Series::create", prefix)?;
        let mut raw = ptr::null_mut();
        check(unsafe { sys::asm_series_create(&mut raw, d.as_ptr(), p.as_ptr()) })?;
        Ok(Series {
            raw: NonNull::new(raw).expect("asm_series_create returned NULL"),
        })
    }

    /// Writes one frame at `time` (times must not decrease).
    pub fn write(&mut self, mesh: &Mesh, time: f64) -> Result<()> {
        check(unsafe { sys::asm_series_write(self.raw.as_ptr(), mesh.as_ptr(), time) })
    }

    /// The C handle, still owned by `self`.
    pub fn as_mut_ptr(&mut self) -> *mut sys::asm_series {
        self.raw.as_ptr()
    }
}

impl Drop for Series {
    fn drop(&mut self) {
        unsafe { sys::asm_series_destroy(self.raw.as_ptr()) }
    }
}

impl std::fmt::Debug for Series {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Series").finish_non_exhaustive()
    }
}
