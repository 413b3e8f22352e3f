//! Status codes and errors.
use std::fmt;

use crate::sys;
use crate::util;

/// The `ASM_E_*` code of a failed call.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Status {
    /// `ASM_E_INVALID_ARGUMENT`: NULL pointer, bad size or value.
    InvalidArgument,
    /// `ASM_E_INVALID_MESH`: the mesh violates the input rules.
    InvalidMesh,
    /// `ASM_E_IO`: a file cannot be opened, read or written.
    Io,
    /// `ASM_E_FORMAT`: malformed file or buffer contents.
    Format,
    /// `ASM_E_OUT_OF_MEMORY`.
    OutOfMemory,
    /// `ASM_E_CALLBACK`: a host callback failed.
    Callback,
    /// `ASM_E_NOT_CONVERGED`: an iteration cap was reached; the mesh is valid.
    NotConverged,
    /// `ASM_E_UNSUPPORTED`: feature or format not available.
    Unsupported,
    /// `ASM_E_INTERNAL`: a bug in asmesh.
    Internal,
    /// `ASM_E_LIMIT`: a size cap from the params is hit.
    Limit,
    /// `ASM_E_NOT_FOUND`: no field or metadata entry of that name.
    NotFound,
    /// A code this version of the crate does not know (a newer library).
    Unknown(i32),
}

impl Status {
    /// The status of a C code (`None` for `ASM_OK`).
    pub fn from_code(code: i32) -> Option<Status> {
        Some(match code {
            sys::ASM_OK => return None,
            sys::ASM_E_INVALID_ARGUMENT => Status::InvalidArgument,
            sys::ASM_E_INVALID_MESH => Status::InvalidMesh,
            sys::ASM_E_IO => Status::Io,
            sys::ASM_E_FORMAT => Status::Format,
            sys::ASM_E_OUT_OF_MEMORY => Status::OutOfMemory,
            sys::ASM_E_CALLBACK => Status::Callback,
            sys::ASM_E_NOT_CONVERGED => Status::NotConverged,
            sys::ASM_E_UNSUPPORTED => Status::Unsupported,
            sys::ASM_E_INTERNAL => Status::Internal,
            sys::ASM_E_LIMIT => Status::Limit,
            sys::ASM_E_NOT_FOUND => Status::NotFound,
            other => Status::Unknown(other),
        })
    }

    /// The C code (`ASM_E_*`).
    pub fn code(self) -> i32 {
        match self {
            Status::InvalidArgument => sys::ASM_E_INVALID_ARGUMENT,
            Status::InvalidMesh => sys::ASM_E_INVALID_MESH,
            Status::Io => sys::ASM_E_IO,
            Status::Format => sys::ASM_E_FORMAT,
            Status::OutOfMemory => sys::ASM_E_OUT_OF_MEMORY,
            Status::Callback => sys::ASM_E_CALLBACK,
            Status::NotConverged => sys::ASM_E_NOT_CONVERGED,
            Status::Unsupported => sys::ASM_E_UNSUPPORTED,
            Status::Internal => sys::ASM_E_INTERNAL,
            Status::Limit => sys::ASM_E_LIMIT,
            Status::NotFound => sys::ASM_E_NOT_FOUND,
            Status::Unknown(c) => c,
        }
    }

    /// The library's name of the code, e.g. "ASM_E_INVALID_MESH".
    pub fn name(self) -> &'static str {
        status_string(self.code())
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A failed call: the status and the library's message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    status: Status,
    message: String,
}

impl Error {
    pub(crate) fn new(status: Status, message: impl Into<String>) -> Error {
        Error {
            status,
            message: message.into(),
        }
    }

    /// The error of a failed C call: its status and `asm_last_error()`.
    pub(crate) fn from_last(code: i32) -> Error {
        let status = Status::from_code(code).unwrap_or(Status::Internal);
        Error {
            status,
            message: last_error_message(),
        }
    }

    pub(crate) fn with_detail(mut self, detail: &str) -> Error {
        self.message.push_str(": ");
        self.message.push_str(detail);
        self
    }

    /// The `ASM_E_*` status.
    pub fn status(&self) -> Status {
        self.status
    }

    /// The C code of the status.
    pub fn code(&self) -> i32 {
        self.status.code()
    }

    /// What was wrong and where, e.g. "asm_mesh_create: triangle 2 (corner 1)
    /// uses vertex 4, but vertices are numbered 0..3".
    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.status.name(), self.message)
    }
}

impl std::error::Error for Error {}

/// `std::result::Result` with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Status of a C call -> Result. First resumes a panic that a callback
/// raised during the call on this thread.
pub(crate) fn check(code: sys::asm_status) -> Result<()> {
    crate::callback::resume_pending_panic();
    if code == sys::ASM_OK {
        Ok(())
    } else {
        Err(Error::from_last(code))
    }
}

/// For calls that cannot fail on a valid handle with a buffer sized by this
/// crate: a failure is a bug in asmesh or here.
pub(crate) fn infallible(what: &str, code: sys::asm_status) {
    if let Err(e) = check(code) {
        panic!("asmesh: {what} failed on a valid handle: {e}");
    }
}

/// The library's name of a status code ("ASM_OK", "ASM_E_FORMAT", ...).
pub fn status_string(code: i32) -> &'static str {
    // SAFETY: returns a static string for any code.
    unsafe { util::static_str(sys::asm_status_string(code)) }
}

/// The message of the last failed call on this thread ("" if none).
/// [`Error::message`] already holds it for every error this crate returns.
pub fn last_error_message() -> String {
    // SAFETY: never NULL; copied before any other call on this thread.
    unsafe { util::owned_string(sys::asm_last_error()) }
}
