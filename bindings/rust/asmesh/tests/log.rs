//! The process-wide log callback. One test function, since the callback is
//! global and the harness runs tests of a file on parallel threads.
use asmesh::{FieldFlags, LogLevel, Mesh, Status};
use std::panic;
use std::sync::{Arc, Mutex};

#[test]
fn log_callback() {
    let seen: Arc<Mutex<Vec<(LogLevel, String)>>> = Arc::default();
    let sink = Arc::clone(&seen);
    asmesh::set_log_callback(LogLevel::Debug, move |level, msg| {
        sink.lock().unwrap().push((level, msg.to_string()))
    });

    // Failures are logged at Debug.
    assert_eq!(
        Mesh::sphere(-2, 1.0, None).unwrap_err().status(),
        Status::InvalidArgument
    );
    {
        let seen = seen.lock().unwrap();
        let last = seen.last().expect("the failure was logged");
        assert_eq!(last.0, LogLevel::Debug);
        assert!(last.1.contains("subdivisions"), "{last:?}");
    }

    // Merging meshes whose fields differ logs a warning.
    let mut a = Mesh::sphere(1, 1.0, None).unwrap();
    let b = Mesh::sphere(0, 1.0, Some([4.0, 0.0, 0.0])).unwrap();
    a.field_add("only_in_a", 1, FieldFlags::NONE).unwrap();
    asmesh::set_log_callback(LogLevel::Warning, {
        let sink = Arc::clone(&seen);
        move |level, msg| sink.lock().unwrap().push((level, msg.to_string()))
    });
    let before = seen.lock().unwrap().len();
    let c = Mesh::merge(&a, &b).unwrap();
    assert_eq!(c.field_count(), 0);
    {
        let seen = seen.lock().unwrap();
        assert_eq!(seen.len(), before + 1, "{seen:?}");
        assert_eq!(seen[before].0, LogLevel::Warning);
        assert!(seen[before].1.contains("only_in_a"));
    }
    // Above max_level: nothing arrives.
    let _ = Mesh::sphere(-2, 1.0, None);
    assert_eq!(seen.lock().unwrap().len(), before + 1);

    // A panicking log callback: resumed when the call that logged returns.
    asmesh::set_log_callback(LogLevel::Warning, |_, msg| {
        panic::panic_any(format!("log panic: {msg}"))
    });
    let r = panic::catch_unwind(|| Mesh::merge(&a, &b));
    let payload = r.unwrap_err();
    let text = payload.downcast_ref::<String>().unwrap();
    assert!(
        text.starts_with("log panic: ") && text.contains("only_in_a"),
        "{text}"
    );
    // Nothing left pending afterwards.
    asmesh::clear_log_callback();
    let d = Mesh::merge(&a, &b).unwrap();
    assert_eq!(d.surface_count(), 2);
    let before = seen.lock().unwrap().len();
    let _ = Mesh::sphere(-2, 1.0, None);
    assert_eq!(
        seen.lock().unwrap().len(),
        before,
        "no messages after clear_log_callback"
    );
    assert_eq!(LogLevel::from_code(9), LogLevel::Debug);
    assert_eq!(LogLevel::Info.code(), asmesh::sys::ASM_LOG_INFO);
    assert!(LogLevel::Error < LogLevel::Debug);
}
