//! The process-wide log callback.
use std::ffi::{c_void, CStr};
use std::os::raw::c_char;
use std::panic::{self, AssertUnwindSafe};
use std::sync::{Arc, Mutex, MutexGuard};

use crate::callback::park_panic;
use crate::sys;

/// Message levels (`ASM_LOG_*`), most severe first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum LogLevel {
    Error,
    Warning,
    Info,
    Debug,
}

impl LogLevel {
    pub fn code(self) -> i32 {
        match self {
            LogLevel::Error => sys::ASM_LOG_ERROR,
            LogLevel::Warning => sys::ASM_LOG_WARNING,
            LogLevel::Info => sys::ASM_LOG_INFO,
            LogLevel::Debug => sys::ASM_LOG_DEBUG,
        }
    }

    /// The level of a code; codes beyond the known ones read as `Debug`.
    pub fn from_code(code: i32) -> LogLevel {
        match code {
            sys::ASM_LOG_ERROR => LogLevel::Error,
            sys::ASM_LOG_WARNING => LogLevel::Warning,
            sys::ASM_LOG_INFO => LogLevel::Info,
            _ => LogLevel::Debug,
        }
    }
}

type LogFn = dyn Fn(LogLevel, &str) + Send + Sync + 'static;

/// The installed closure. The trampoline clones the Arc and calls it with
/// the lock released, so a callback may log or reinstall itself.
static LOGGER: Mutex<Option<Arc<LogFn>>> = Mutex::new(None);

fn logger() -> MutexGuard<'static, Option<Arc<LogFn>>> {
    LOGGER.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

unsafe extern "C" fn log_trampoline(level: i32, message: *const c_char, _user_data: *mut c_void) {
    let f = logger().clone();
    if let Some(f) = f {
        // SAFETY: message is a NUL-terminated string valid during the call.
        let text = if message.is_null() {
            Default::default()
        } else {
            CStr::from_ptr(message).to_string_lossy()
        };
        if let Err(payload) = panic::catch_unwind(AssertUnwindSafe(|| f(LogLevel::from_code(level), &text))) {
            park_panic(payload);
        }
    }
}

/// Installs `f` as the process-wide log callback for messages up to
/// `max_level` (replacing any previous one). The library never prints;
/// failures are logged at `Debug`, dropped fields at `Warning`. `f` runs on
/// the thread whose asmesh call logs, hence `Send + Sync`. A panic in `f` is
/// caught and resumed when the asmesh call that logged returns.
pub fn set_log_callback<F>(max_level: LogLevel, f: F)
where
    F: Fn(LogLevel, &str) + Send + Sync + 'static,
{
    let mut guard = logger();
    *guard = Some(Arc::new(f));
    // SAFETY: the trampoline stays valid for the life of the process.
    unsafe { sys::asm_set_log_callback(Some(log_trampoline), max_level.code(), std::ptr::null_mut()) };
}

/// Removes the log callback; messages are dropped again.
pub fn clear_log_callback() {
    let mut guard = logger();
    unsafe { sys::asm_set_log_callback(None, 0, std::ptr::null_mut()) };
    *guard = None;
}
