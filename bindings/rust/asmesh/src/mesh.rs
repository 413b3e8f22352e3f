//! Meshes: creation, generators, copies, counts, arrays, measures, vertex
//! fields and metadata.
use std::ffi::c_void;
use std::fmt;
use std::ops::BitOr;
use std::os::raw::c_int;
use std::ptr::{self, NonNull};

use crate::callback::{self, CallbackResult};
use crate::error::{check, infallible, Error, Result, Status};
use crate::restructure::LengthScaleRef;
use crate::sys;
use crate::util::{cstring, owned_string};

/// Which surfaces a measure covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Surface {
    /// All surfaces (`ASM_ALL_SURFACES`).
    All,
    /// One surface, 0-based (surfaces are numbered by their lowest vertex).
    Index(usize),
}

impl Surface {
    fn code(self, what: &str) -> Result<i32> {
        match self {
            Surface::All => Ok(sys::ASM_ALL_SURFACES),
            Surface::Index(i) => i32::try_from(i).map_err(|_| {
                Error::new(
                    Status::InvalidArgument,
                    format!("{what}: surface {i} does not exist"),
                )
            }),
        }
    }
}

/// Field flags (`ASM_FIELD_*`), combined with `|`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct FieldFlags(pub i32);

impl FieldFlags {
    pub const NONE: FieldFlags = FieldFlags(0);
    /// A density whose surface integral the remesher conserves.
    pub const CONSERVED: FieldFlags = FieldFlags(sys::ASM_FIELD_CONSERVED);

    pub fn contains(self, other: FieldFlags) -> bool {
        self.0 & other.0 == other.0
    }
}

impl BitOr for FieldFlags {
    type Output = FieldFlags;
    fn bitor(self, rhs: FieldFlags) -> FieldFlags {
        FieldFlags(self.0 | rhs.0)
    }
}

/// One or more closed, oriented, manifold triangulated surfaces with named
/// vertex fields and metadata (`asm_mesh`). Freed on drop. `Send`, not
/// `Sync` (see the crate documentation).
///
/// The mesh also owns the closures registered with
/// [`add_length_scale`](Self::add_length_scale): the C mesh holds pointers to
/// them, and `asm_mesh_clone` / `asm_mesh_merge` copy those registrations, so
/// each closure is reference-counted (`Arc`) and every `Mesh` whose C mesh
/// may hold it keeps a reference: clones share the closures of their source,
/// merges those of both inputs.
pub struct Mesh {
    raw: NonNull<sys::asm_mesh>,
    pub(crate) length_scales: Vec<LengthScaleRef>,
}

// SAFETY: an asm_mesh may be used from any one thread at a time; the
// length-scale closures it holds are Send + Sync.
unsafe impl Send for Mesh {}

/// Wraps the `out` of a successful create-like call.
fn adopt(code: sys::asm_status, raw: *mut sys::asm_mesh) -> Result<Mesh> {
    check(code)?;
    Ok(Mesh {
        raw: NonNull::new(raw).expect("asmesh returned ASM_OK and a NULL mesh"),
        length_scales: Vec::new(),
    })
}

fn center_ptr(center: &Option<[f64; 3]>) -> *const f64 {
    center.as_ref().map_or(ptr::null(), |c| c.as_ptr())
}

type RadiusFn<'a> = dyn FnMut(&[[f64; 3]], &mut [f64]) -> CallbackResult + 'a;

/// Closure and error of `asm_mesh_create_star`'s radius callback.
struct RadiusCtx<'a> {
    f: &'a mut RadiusFn<'a>,
    error: Option<String>,
}

unsafe extern "C" fn radius_trampoline(
    out_r: *mut f64,
    dirs: *const f64,
    n: usize,
    user_data: *mut c_void,
) -> c_int {
    // SAFETY: user_data is the RadiusCtx of Mesh::star, alive for the call;
    // dirs holds n xyz triples and out_r n doubles (the header's contract).
    let ctx = &mut *(user_data as *mut RadiusCtx<'_>);
    let (dirs, radii): (&[[f64; 3]], &mut [f64]) = if n == 0 {
        (&[], &mut [])
    } else {
        (
            std::slice::from_raw_parts(dirs as *const [f64; 3], n),
            std::slice::from_raw_parts_mut(out_r, n),
        )
    };
    let RadiusCtx { f, error } = ctx;
    callback::run(error, || f(dirs, radii))
}

impl Mesh {
    /// A mesh from vertices and 0-based triangles (counter-clockwise seen
    /// from outside), validated as `asm_mesh_create` does: the first problem
    /// fails with [`Status::InvalidMesh`] and a message naming the element.
    pub fn new(vertices: &[[f64; 3]], triangles: &[[i32; 3]]) -> Result<Mesh> {
        let mut raw = ptr::null_mut();
        let code = unsafe {
            sys::asm_mesh_create(
                &mut raw,
                vertices.as_ptr() as *const f64,
                vertices.len(),
                triangles.as_ptr() as *const i32,
                triangles.len(),
            )
        };
        adopt(code, raw)
    }

    /// [`new`](Self::new) from flat interleaved arrays (lengths multiples of 3).
    pub fn from_flat(xyz: &[f64], triangles: &[i32]) -> Result<Mesh> {
        #[allow(clippy::manual_is_multiple_of)] // is_multiple_of needs Rust 1.87
        if xyz.len() % 3 != 0 || triangles.len() % 3 != 0 {
            return Err(Error::new(
                Status::InvalidArgument,
                format!(
                    "Mesh::from_flat: array lengths {} and {} must be multiples of 3",
                    xyz.len(),
                    triangles.len()
                ),
            ));
        }
        let mut raw = ptr::null_mut();
        let code = unsafe {
            sys::asm_mesh_create(
                &mut raw,
                xyz.as_ptr(),
                xyz.len() / 3,
                triangles.as_ptr(),
                triangles.len() / 3,
            )
        };
        adopt(code, raw)
    }

    /// Icosahedral sphere: 10 * 4^subdivisions + 2 vertices.
    pub fn sphere(subdivisions: i32, radius: f64, center: Option<[f64; 3]>) -> Result<Mesh> {
        let mut raw = ptr::null_mut();
        let code =
            unsafe { sys::asm_mesh_create_sphere(&mut raw, subdivisions, radius, center_ptr(&center)) };
        adopt(code, raw)
    }

    /// Ellipsoid with semi-axes `[a, b, c]` along x, y, z.
    pub fn ellipsoid(subdivisions: i32, axes: [f64; 3], center: Option<[f64; 3]>) -> Result<Mesh> {
        let mut raw = ptr::null_mut();
        let code = unsafe {
            sys::asm_mesh_create_ellipsoid(
                &mut raw,
                subdivisions,
                axes[0],
                axes[1],
                axes[2],
                center_ptr(&center),
            )
        };
        adopt(code, raw)
    }

    /// Star-shaped surface x = c + r(d) d: `radius(dirs, radii)` is called
    /// once with all unit directions and fills one radius per direction. An
    /// `Err` from the closure fails with [`Status::Callback`] and its
    /// message; a panic in it is resumed after the C call returns.
    pub fn star<F>(subdivisions: i32, center: Option<[f64; 3]>, mut radius: F) -> Result<Mesh>
    where
        F: FnMut(&[[f64; 3]], &mut [f64]) -> CallbackResult,
    {
        let mut ctx = RadiusCtx {
            f: &mut radius,
            error: None,
        };
        let mut raw = ptr::null_mut();
        let code = unsafe {
            sys::asm_mesh_create_star(
                &mut raw,
                subdivisions,
                Some(radius_trampoline),
                center_ptr(&center),
                &mut ctx as *mut RadiusCtx<'_> as *mut c_void,
            )
        };
        let error = ctx.error.take();
        adopt(code, raw).map_err(|e| match error {
            Some(detail) if e.status() == Status::Callback => e.with_detail(&detail),
            _ => e,
        })
    }

    /// Deep copy with fields, metadata, simulation time and length-scale
    /// callbacks (`asm_mesh_clone`; the copy shares the closures). `Clone`
    /// does the same and panics only when out of memory.
    pub fn try_clone(&self) -> Result<Mesh> {
        let mut raw = ptr::null_mut();
        let code = unsafe { sys::asm_mesh_clone(&mut raw, self.as_ptr()) };
        let mut m = adopt(code, raw)?;
        m.length_scales = self.length_scales.clone();
        Ok(m)
    }

    /// The surfaces of `b` added to a copy of `a`. Fields in both with the
    /// same components are kept, others dropped (logged as a warning). The
    /// result keeps the length-scale closures of both inputs alive for as
    /// long as the C mesh may hold them.
    pub fn merge(a: &Mesh, b: &Mesh) -> Result<Mesh> {
        let mut raw = ptr::null_mut();
        let code = unsafe { sys::asm_mesh_merge(&mut raw, a.as_ptr(), b.as_ptr()) };
        let mut m = adopt(code, raw)?;
        m.length_scales = a.length_scales.iter().chain(&b.length_scales).cloned().collect();
        Ok(m)
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        let mut n = 0;
        infallible("asm_mesh_vertex_count", unsafe {
            sys::asm_mesh_vertex_count(&mut n, self.as_ptr())
        });
        n
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        let mut n = 0;
        infallible("asm_mesh_triangle_count", unsafe {
            sys::asm_mesh_triangle_count(&mut n, self.as_ptr())
        });
        n
    }

    /// Number of closed surfaces.
    pub fn surface_count(&self) -> usize {
        let mut n = 0;
        infallible("asm_mesh_surface_count", unsafe {
            sys::asm_mesh_surface_count(&mut n, self.as_ptr())
        });
        n
    }

    /// Copies the vertices into `out` (at least `vertex_count()` long);
    /// returns how many were written.
    pub fn copy_vertices(&self, out: &mut [[f64; 3]]) -> Result<usize> {
        check(unsafe { sys::asm_mesh_get_vertices(out.as_mut_ptr() as *mut f64, out.len(), self.as_ptr()) })?;
        Ok(self.vertex_count())
    }

    /// Copies the triangles into `out` (at least `triangle_count()` long).
    pub fn copy_triangles(&self, out: &mut [[i32; 3]]) -> Result<usize> {
        check(unsafe {
            sys::asm_mesh_get_triangles(out.as_mut_ptr() as *mut i32, out.len(), self.as_ptr())
        })?;
        Ok(self.triangle_count())
    }

    /// Copies the 0-based surface index of each vertex into `out`.
    pub fn copy_surface_ids(&self, out: &mut [i32]) -> Result<usize> {
        check(unsafe { sys::asm_mesh_get_surface_ids(out.as_mut_ptr(), out.len(), self.as_ptr()) })?;
        Ok(self.vertex_count())
    }

    /// The vertices.
    pub fn vertices(&self) -> Vec<[f64; 3]> {
        let mut v = vec![[0.0; 3]; self.vertex_count()];
        infallible("asm_mesh_get_vertices", unsafe {
            sys::asm_mesh_get_vertices(v.as_mut_ptr() as *mut f64, v.len(), self.as_ptr())
        });
        v
    }

    /// The triangles (0-based vertex indices).
    pub fn triangles(&self) -> Vec<[i32; 3]> {
        let mut t = vec![[0; 3]; self.triangle_count()];
        infallible("asm_mesh_get_triangles", unsafe {
            sys::asm_mesh_get_triangles(t.as_mut_ptr() as *mut i32, t.len(), self.as_ptr())
        });
        t
    }

    /// The surface index of each vertex.
    pub fn surface_ids(&self) -> Vec<i32> {
        let mut s = vec![0; self.vertex_count()];
        infallible("asm_mesh_get_surface_ids", unsafe {
            sys::asm_mesh_get_surface_ids(s.as_mut_ptr(), s.len(), self.as_ptr())
        });
        s
    }

    /// Replaces all vertex positions (same count; connectivity unchanged).
    /// On failure the mesh is unchanged.
    pub fn set_vertices(&mut self, xyz: &[[f64; 3]]) -> Result<()> {
        check(unsafe { sys::asm_mesh_set_vertices(self.as_mut_ptr(), xyz.as_ptr() as *const f64, xyz.len()) })
    }

    /// Surface area.
    pub fn area(&self, surface: Surface) -> Result<f64> {
        let s = surface.code("Mesh::area")?;
        let mut v = 0.0;
        check(unsafe { sys::asm_mesh_area(&mut v, self.as_ptr(), s) })?;
        Ok(v)
    }

    /// Enclosed volume.
    pub fn volume(&self, surface: Surface) -> Result<f64> {
        let s = surface.code("Mesh::volume")?;
        let mut v = 0.0;
        check(unsafe { sys::asm_mesh_volume(&mut v, self.as_ptr(), s) })?;
        Ok(v)
    }

    /// Centroid of the enclosed volume.
    pub fn centroid(&self, surface: Surface) -> Result<[f64; 3]> {
        let s = surface.code("Mesh::centroid")?;
        let mut c = [0.0; 3];
        check(unsafe { sys::asm_mesh_centroid(c.as_mut_ptr(), self.as_ptr(), s) })?;
        Ok(c)
    }

    // ------------------------------------------------------------ fields --

    /// Adds a zero-initialised field of 1..16 components.
    pub fn field_add(&mut self, name: &str, components: i32, flags: FieldFlags) -> Result<()> {
        let n = cstring("Mesh::field_add", name)?;
        check(unsafe { sys::asm_mesh_field_add(self.as_mut_ptr(), n.as_ptr(), components, flags.0) })
    }

    /// Removes a field ([`Status::NotFound`] if there is none of that name).
    pub fn field_remove(&mut self, name: &str) -> Result<()> {
        let n = cstring("Mesh::field_remove", name)?;
        check(unsafe { sys::asm_mesh_field_remove(self.as_mut_ptr(), n.as_ptr()) })
    }

    /// Number of fields.
    pub fn field_count(&self) -> usize {
        let mut n = 0;
        infallible("asm_mesh_field_count", unsafe {
            sys::asm_mesh_field_count(&mut n, self.as_ptr())
        });
        n
    }

    /// Name of field `index` (0-based).
    pub fn field_name(&self, index: usize) -> Result<String> {
        let mut p = ptr::null();
        check(unsafe { sys::asm_mesh_field_name(&mut p, self.as_ptr(), index) })?;
        Ok(unsafe { owned_string(p) })
    }

    /// Names of all fields.
    pub fn field_names(&self) -> Vec<String> {
        (0..self.field_count())
            .filter_map(|i| self.field_name(i).ok())
            .collect()
    }

    /// Number of components of a field.
    pub fn field_components(&self, name: &str) -> Result<i32> {
        let n = cstring("Mesh::field_components", name)?;
        let mut k = 0;
        check(unsafe { sys::asm_mesh_field_components(&mut k, self.as_ptr(), n.as_ptr()) })?;
        Ok(k)
    }

    /// Flags of a field.
    pub fn field_flags(&self, name: &str) -> Result<FieldFlags> {
        let n = cstring("Mesh::field_flags", name)?;
        let mut f = 0;
        check(unsafe { sys::asm_mesh_field_flags(&mut f, self.as_ptr(), n.as_ptr()) })?;
        Ok(FieldFlags(f))
    }

    /// A field's values, vertex-major (components of vertex 0 first).
    pub fn field_get(&self, name: &str) -> Result<Vec<f64>> {
        let k = self.field_components(name)?;
        let mut v = vec![0.0; self.vertex_count() * k as usize];
        let n = cstring("Mesh::field_get", name)?;
        check(unsafe { sys::asm_mesh_field_get(v.as_mut_ptr(), v.len(), self.as_ptr(), n.as_ptr()) })?;
        Ok(v)
    }

    /// Sets a field's values (vertices * components, all finite).
    pub fn field_set(&mut self, name: &str, values: &[f64]) -> Result<()> {
        let n = cstring("Mesh::field_set", name)?;
        check(unsafe {
            sys::asm_mesh_field_set(self.as_mut_ptr(), n.as_ptr(), values.as_ptr(), values.len())
        })
    }

    // ---------------------------------------------------------- metadata --

    /// Sets a metadata entry (UTF-8 value of at most 65535 bytes).
    pub fn set_metadata(&mut self, key: &str, value: &str) -> Result<()> {
        let k = cstring("Mesh::set_metadata", key)?;
        let v = cstring("Mesh::set_metadata", value)?;
        check(unsafe { sys::asm_mesh_set_metadata(self.as_mut_ptr(), k.as_ptr(), v.as_ptr()) })
    }

    /// Removes a metadata entry.
    pub fn remove_metadata(&mut self, key: &str) -> Result<()> {
        let k = cstring("Mesh::remove_metadata", key)?;
        check(unsafe { sys::asm_mesh_set_metadata(self.as_mut_ptr(), k.as_ptr(), ptr::null()) })
    }

    /// A metadata value ([`Status::NotFound`] if absent).
    pub fn get_metadata(&self, key: &str) -> Result<String> {
        let k = cstring("Mesh::get_metadata", key)?;
        let mut p = ptr::null();
        check(unsafe { sys::asm_mesh_get_metadata(&mut p, self.as_ptr(), k.as_ptr()) })?;
        Ok(unsafe { owned_string(p) })
    }

    /// Number of metadata entries.
    pub fn metadata_count(&self) -> usize {
        let mut n = 0;
        infallible("asm_mesh_metadata_count", unsafe {
            sys::asm_mesh_metadata_count(&mut n, self.as_ptr())
        });
        n
    }

    /// Key of metadata entry `index` (0-based; entries sorted by key).
    pub fn metadata_key(&self, index: usize) -> Result<String> {
        let mut p = ptr::null();
        check(unsafe { sys::asm_mesh_metadata_key(&mut p, self.as_ptr(), index) })?;
        Ok(unsafe { owned_string(p) })
    }

    /// All metadata entries, sorted by key.
    pub fn metadata(&self) -> Result<Vec<(String, String)>> {
        (0..self.metadata_count())
            .map(|i| {
                let k = self.metadata_key(i)?;
                let v = self.get_metadata(&k)?;
                Ok((k, v))
            })
            .collect()
    }

    // --------------------------------------------------------------- raw --

    /// The C handle, still owned by `self`.
    pub fn as_ptr(&self) -> *const sys::asm_mesh {
        self.raw.as_ptr()
    }

    /// The C handle, still owned by `self`.
    pub fn as_mut_ptr(&mut self) -> *mut sys::asm_mesh {
        self.raw.as_ptr()
    }

    /// Gives up ownership; free the result with `asm_mesh_destroy`. The
    /// length-scale closures registered on the mesh are leaked (the C mesh,
    /// and any copy C makes of it, may call them at any later time).
    pub fn into_raw(self) -> *mut sys::asm_mesh {
        let mut this = std::mem::ManuallyDrop::new(self);
        std::mem::forget(std::mem::take(&mut this.length_scales));
        this.raw.as_ptr()
    }

    /// Takes ownership of a handle made by the C API.
    ///
    /// # Safety
    /// `raw` is a live asm_mesh that nothing else frees or uses concurrently,
    /// and the `user_data` of every length-scale callback registered on it
    /// outlives it.
    pub unsafe fn from_raw(raw: NonNull<sys::asm_mesh>) -> Mesh {
        Mesh {
            raw,
            length_scales: Vec::new(),
        }
    }
}

impl Clone for Mesh {
    fn clone(&self) -> Mesh {
        self.try_clone()
            .unwrap_or_else(|e| panic!("asmesh: cloning a Mesh: {e}"))
    }
}

impl Drop for Mesh {
    fn drop(&mut self) {
        // The C mesh goes first; the closures it pointed to after it (fields
        // drop after this body).
        unsafe { sys::asm_mesh_destroy(self.raw.as_ptr()) }
    }
}

impl fmt::Debug for Mesh {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Mesh")
            .field("vertices", &self.vertex_count())
            .field("triangles", &self.triangle_count())
            .field("surfaces", &self.surface_count())
            .field("fields", &self.field_names())
            .finish()
    }
}
