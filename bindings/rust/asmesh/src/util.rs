//! String conversions at the C boundary.
use std::ffi::{CStr, CString};
use std::os::raw::c_char;

use crate::error::{Error, Result, Status};

/// `&str` -> `CString`, refusing interior NUL bytes (ASM_E_INVALID_ARGUMENT).
pub(crate) fn cstring(what: &str, s: &str) -> Result<CString> {
    CString::new(s).map_err(|_| {
        Error::new(
            Status::InvalidArgument,
            format!("{what}: the string {s:?} contains a NUL byte"),
        )
    })
}

/// A path as a C string (its bytes on Unix).
pub(crate) fn cpath(what: &str, p: &std::path::Path) -> Result<CString> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        CString::new(p.as_os_str().as_bytes()).map_err(|_| {
            Error::new(
                Status::InvalidArgument,
                format!("{what}: the path {p:?} contains a NUL byte"),
            )
        })
    }
    #[cfg(not(unix))]
    {
        match p.to_str() {
            Some(s) => cstring(what, s),
            None => Err(Error::new(
                Status::InvalidArgument,
                format!("{what}: the path {p:?} is not UTF-8"),
            )),
        }
    }
}

/// Copies a NUL-terminated C string ("" for NULL).
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string valid for the call.
pub(crate) unsafe fn owned_string(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    CStr::from_ptr(p).to_string_lossy().into_owned()
}

/// A static NUL-terminated string of the library as `&'static str`.
///
/// # Safety
/// `p` is NULL or a static NUL-terminated ASCII string of the library.
pub(crate) unsafe fn static_str(p: *const c_char) -> &'static str {
    if p.is_null() {
        return "";
    }
    CStr::from_ptr(p).to_str().unwrap_or("")
}
