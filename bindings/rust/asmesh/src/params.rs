//! Parameters: an opaque set with typed setters keyed by [`Param`].
use std::fmt;
use std::ptr::{self, NonNull};

use crate::error::{check, Result};
use crate::sys;
use crate::util;

/// A parameter key (`ASM_PARAM_*`). New keys are new constants.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Param(pub i32);

/// What a key holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ParamType {
    Double,
    Int,
}

impl Param {
    /// double, resolution alpha (eq. 3); 0.2
    pub const ALPHA: Param = Param(sys::ASM_PARAM_ALPHA);
    /// double, L0 (eq. 5); 0 = volume-equivalent radius
    pub const MAX_LENGTH: Param = Param(sys::ASM_PARAM_MAX_LENGTH);
    /// double, equilibration epsilon (eq. 11); 0.05
    pub const EPSILON: Param = Param(sys::ASM_PARAM_EPSILON);
    /// double, relaxation step (A.1.1); 0.25
    pub const RELAX_STEP: Param = Param(sys::ASM_PARAM_RELAX_STEP);
    /// double, c2 (eq. 7); 0 = no gap scale
    pub const GAP_COEFFICIENT: Param = Param(sys::ASM_PARAM_GAP_COEFFICIENT);
    /// int, restructuring pass cap; 100
    pub const MAX_PASSES: Param = Param(sys::ASM_PARAM_MAX_PASSES);
    /// int, OpenMP thread cap; 0 = host's
    pub const MAX_THREADS: Param = Param(sys::ASM_PARAM_MAX_THREADS);
    /// int, node cap for any mesh; 2e7
    pub const MAX_VERTICES: Param = Param(sys::ASM_PARAM_MAX_VERTICES);
    /// int, Draco quantization bits; 0 = exact
    pub const DRACO_BITS: Param = Param(sys::ASM_PARAM_DRACO_BITS);
    /// int, Draco speed 0 (best) .. 10; 5
    pub const DRACO_SPEED: Param = Param(sys::ASM_PARAM_DRACO_SPEED);
    /// int, 1 = write ASCII PLY; 0
    pub const PLY_ASCII: Param = Param(sys::ASM_PARAM_PLY_ASCII);
    /// double, C in dt = C l_min (`Mesh::step` with dt = 0)
    pub const TIME_STEP_FACTOR: Param = Param(sys::ASM_PARAM_TIME_STEP_FACTOR);
    /// double, relative residual of the drop solver
    pub const BEM_TOLERANCE: Param = Param(sys::ASM_PARAM_BEM_TOLERANCE);
    /// int, cap on the drop solver's iterations
    pub const BEM_MAX_ITERATIONS: Param = Param(sys::ASM_PARAM_BEM_MAX_ITERATIONS);
    /// int, 1 = move nodes with n (n . u) only; 0 = with u
    pub const NORMAL_VELOCITY: Param = Param(sys::ASM_PARAM_NORMAL_VELOCITY);
    /// int, 1 = restructuring keeps sharp edges, corners and cone points; 0
    pub const FEATURES: Param = Param(sys::ASM_PARAM_FEATURES);
    /// double, reconnection's offset towards Nc 6 (0 = the paper's A.1); 0.25
    pub const VALENCE_BAND: Param = Param(sys::ASM_PARAM_VALENCE_BAND);

    /// The library's lower-case name ("alpha", ...), `None` for an unknown key.
    pub fn name(self) -> Option<&'static str> {
        // SAFETY: returns NULL or a static string.
        let p = unsafe { sys::asm_param_name(self.0) };
        if p.is_null() {
            None
        } else {
            Some(unsafe { util::static_str(p) })
        }
    }

    /// Whether the key holds a double or an integer.
    pub fn kind(self) -> Result<ParamType> {
        let mut t = 0i32;
        check(unsafe { sys::asm_param_type(&mut t, self.0) })?;
        Ok(if t == sys::ASM_PARAM_TYPE_INT {
            ParamType::Int
        } else {
            ParamType::Double
        })
    }

    /// Inclusive bounds (integer keys report them as doubles).
    pub fn bounds(self) -> Result<(f64, f64)> {
        let (mut lo, mut hi) = (0.0, 0.0);
        check(unsafe { sys::asm_params_bounds(&mut lo, &mut hi, self.0) })?;
        Ok((lo, hi))
    }

    /// The default of a double key (the paper's value).
    pub fn default_double(self) -> Result<f64> {
        let mut v = 0.0;
        check(unsafe { sys::asm_params_get_double(&mut v, ptr::null(), self.0) })?;
        Ok(v)
    }

    /// The default of an integer key.
    pub fn default_int(self) -> Result<i64> {
        let mut v = 0i64;
        check(unsafe { sys::asm_params_get_int(&mut v, ptr::null(), self.0) })?;
        Ok(v)
    }
}

/// A set of parameters (`asm_params`), starting from the defaults. Functions
/// that take `Option<&Params>` use the defaults for `None`.
pub struct Params {
    raw: NonNull<sys::asm_params>,
}

// SAFETY: an asm_params may be used from any one thread at a time.
unsafe impl Send for Params {}

impl Params {
    /// The defaults.
    pub fn new() -> Result<Params> {
        let mut raw = ptr::null_mut();
        check(unsafe { sys::asm_params_create(&mut raw) })?;
        Ok(Params {
            raw: NonNull::new(raw).expect("asm_params_create returned NULL"),
        })
    }

    /// A copy (`asm_params_clone`); `Clone` does the same and panics only
    /// when out of memory.
    pub fn try_clone(&self) -> Result<Params> {
        let mut raw = ptr::null_mut();
        check(unsafe { sys::asm_params_clone(&mut raw, self.as_ptr()) })?;
        Ok(Params {
            raw: NonNull::new(raw).expect("asm_params_clone returned NULL"),
        })
    }

    /// Sets a double key. Unknown keys, integer keys, NaN and values out of
    /// bounds fail with `InvalidArgument` (the message names the parameter
    /// and its bounds); the set is then unchanged.
    pub fn set_double(&mut self, key: Param, value: f64) -> Result<()> {
        check(unsafe { sys::asm_params_set_double(self.as_mut_ptr(), key.0, value) })
    }

    /// Sets an integer key; same rules as [`set_double`](Self::set_double).
    pub fn set_int(&mut self, key: Param, value: i64) -> Result<()> {
        check(unsafe { sys::asm_params_set_int(self.as_mut_ptr(), key.0, value) })
    }

    /// Reads a double key.
    pub fn get_double(&self, key: Param) -> Result<f64> {
        let mut v = 0.0;
        check(unsafe { sys::asm_params_get_double(&mut v, self.as_ptr(), key.0) })?;
        Ok(v)
    }

    /// Reads an integer key.
    pub fn get_int(&self, key: Param) -> Result<i64> {
        let mut v = 0i64;
        check(unsafe { sys::asm_params_get_int(&mut v, self.as_ptr(), key.0) })?;
        Ok(v)
    }

    /// The C handle, still owned by `self`.
    pub fn as_ptr(&self) -> *const sys::asm_params {
        self.raw.as_ptr()
    }

    /// The C handle, still owned by `self`.
    pub fn as_mut_ptr(&mut self) -> *mut sys::asm_params {
        self.raw.as_ptr()
    }

    /// Gives up ownership; free the result with `asm_params_destroy`.
    pub fn into_raw(self) -> *mut sys::asm_params {
        let p = self.raw.as_ptr();
        std::mem::forget(self);
        p
    }

    /// Takes ownership of a handle from `asm_params_create`/`_clone`.
    ///
    /// # Safety
    /// `raw` is a live asm_params that nothing else frees or uses concurrently.
    pub unsafe fn from_raw(raw: NonNull<sys::asm_params>) -> Params {
        Params { raw }
    }
}

impl Clone for Params {
    fn clone(&self) -> Params {
        self.try_clone()
            .unwrap_or_else(|e| panic!("asmesh: cloning Params: {e}"))
    }
}

impl Drop for Params {
    fn drop(&mut self) {
        unsafe { sys::asm_params_destroy(self.raw.as_ptr()) }
    }
}

impl fmt::Debug for Params {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut d = f.debug_struct("Params");
        for key in 1..sys::ASM_PARAM_COUNT_ {
            let k = Param(key);
            if let (Some(name), Ok(t)) = (k.name(), k.kind()) {
                match t {
                    ParamType::Int => d.field(name, &self.get_int(k).ok()),
                    _ => d.field(name, &self.get_double(k).ok()),
                };
            }
        }
        d.finish()
    }
}

/// `Option<&Params>` -> C pointer (NULL = defaults).
pub(crate) fn params_ptr(p: Option<&Params>) -> *const sys::asm_params {
    p.map_or(ptr::null(), Params::as_ptr)
}
