//! Closures behind C callbacks. A trampoline (`extern "C"`) runs the closure
//! through [`run`], which catches a panic and parks it in a thread-local slot
//! (callbacks always run on the thread that called the library), so that
//! nothing unwinds into C. Every wrapper passes its status to
//! `error::check`, which resumes a parked panic once the C call has returned.
use std::any::Any;
use std::cell::RefCell;
use std::os::raw::c_int;
use std::panic::{self, AssertUnwindSafe};

/// What a fallible callback closure returns; `Err` aborts the call with
/// [`Status::Callback`](crate::Status::Callback) and its message.
pub type CallbackResult = std::result::Result<(), Box<dyn std::error::Error + Send + Sync>>;

thread_local! {
    static PENDING_PANIC: RefCell<Option<Box<dyn Any + Send + 'static>>> = const { RefCell::new(None) };
    static PENDING_DETAIL: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Parks a panic payload (the first one wins until it is resumed).
pub(crate) fn park_panic(payload: Box<dyn Any + Send + 'static>) {
    PENDING_PANIC.with(|slot| {
        let mut slot = slot.borrow_mut();
        if slot.is_none() {
            *slot = Some(payload);
        }
    });
}

/// Resumes a panic parked by a callback on this thread, if any.
pub(crate) fn resume_pending_panic() {
    if let Some(payload) = PENDING_PANIC.with(|slot| slot.borrow_mut().take()) {
        panic::resume_unwind(payload);
    }
}

/// Runs a callback body: 0 on `Ok`, 1 on `Err` (message kept in `error`)
/// or on a panic (payload parked).
pub(crate) fn run(error: &mut Option<String>, body: impl FnOnce() -> CallbackResult) -> c_int {
    match panic::catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => 0,
        Ok(Err(e)) => {
            *error = Some(e.to_string());
            1
        }
        Err(payload) => {
            park_panic(payload);
            1
        }
    }
}

/// Runs the body of a callback whose context is shared (length scales,
/// velocity sources): as [`run`], but the message of an `Err` is parked in
/// a thread-local slot, for [`check_callbacks`] to append to the error.
pub(crate) fn run_shared(body: impl FnOnce() -> CallbackResult) -> c_int {
    let mut error = None;
    let rc = run(&mut error, body);
    if let Some(message) = error {
        PENDING_DETAIL.with(|slot| {
            let mut slot = slot.borrow_mut();
            if slot.is_none() {
                *slot = Some(message);
            }
        });
    }
    rc
}

/// Status of a C call that may have run shared callbacks -> Result: resumes
/// a parked panic, and appends a parked callback message to an
/// ASM_E_CALLBACK error. Clears both slots either way.
pub(crate) fn check_callbacks(code: crate::sys::asm_status) -> crate::Result<()> {
    let detail = PENDING_DETAIL.with(|slot| slot.borrow_mut().take());
    match (crate::error::check(code), detail) {
        (Err(e), Some(d)) if e.status() == crate::Status::Callback => Err(e.with_detail(&d)),
        (r, _) => r,
    }
}
