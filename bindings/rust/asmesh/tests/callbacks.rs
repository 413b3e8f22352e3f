//! Closures as radius callbacks: context captured by the closure, an `Err`
//! becomes ASM_E_CALLBACK with its message, a panic is resumed after the C
//! call returns (it never unwinds through C), and the library stays usable.
use asmesh::{Mesh, Status, Surface};
use std::f64::consts::PI;
use std::panic;

#[test]
fn star_closure_with_context() {
    let axes = [2.0, 1.0, 0.5];
    let mut calls = 0;
    let mut directions = 0;
    let m = Mesh::star(3, None, |dirs, radii| {
        calls += 1;
        directions += dirs.len();
        for (d, r) in dirs.iter().zip(radii.iter_mut()) {
            *r =
                1.0 / ((d[0] / axes[0]).powi(2) + (d[1] / axes[1]).powi(2) + (d[2] / axes[2]).powi(2)).sqrt();
        }
        Ok(())
    })
    .unwrap();
    assert_eq!(calls, 1, "called once");
    assert_eq!(directions, m.vertex_count(), "with all directions");
    assert!((m.volume(Surface::All).unwrap() / (4.0 * PI / 3.0) - 1.0).abs() < 5e-2);
    let m = Mesh::star(2, Some([1.0, 0.0, -1.0]), |_, r| {
        r.fill(1.5);
        Ok(())
    })
    .unwrap();
    let c = m.centroid(Surface::All).unwrap();
    assert!((c[0] - 1.0).abs() < 1e-12 && (c[2] + 1.0).abs() < 1e-12);
}

#[test]
fn err_from_the_closure_is_asm_e_callback() {
    let e = Mesh::star(2, None, |_, _| Err("the shape table is empty".into())).unwrap_err();
    assert_eq!(e.status(), Status::Callback);
    assert!(e.message().contains("radius callback"), "{e}");
    assert!(e.message().contains("the shape table is empty"), "{e}");
    // Errors of any type convert with `?`.
    let e = Mesh::star(1, None, |_, _| {
        let n: i32 = "x".parse()?;
        let _ = n;
        Ok(())
    })
    .unwrap_err();
    assert_eq!(e.status(), Status::Callback);
    assert!(e.message().contains("invalid digit"), "{e}");
    // Bad radii are the library's check, not a callback failure.
    let e = Mesh::star(1, None, |_, r| {
        r.fill(-1.0);
        Ok(())
    })
    .unwrap_err();
    assert_ne!(e.status(), Status::Callback);
}

#[derive(Debug, PartialEq)]
struct Marker(u32);

#[test]
fn panic_in_the_closure_is_resumed_after_the_call() {
    let result = panic::catch_unwind(|| {
        let _ = Mesh::star(2, None, |_, _| panic::panic_any(Marker(42)));
        unreachable!("the panic must be resumed by Mesh::star");
    });
    let payload = result.unwrap_err();
    assert_eq!(
        payload.downcast_ref::<Marker>(),
        Some(&Marker(42)),
        "the original payload"
    );
    // String panics too; and the library is fine afterwards.
    let n: i32 = "7".parse().unwrap();
    let result = panic::catch_unwind(|| Mesh::star(1, None, |_, _| panic!("boom {n}")));
    let payload = result.unwrap_err();
    let text = payload
        .downcast_ref::<String>()
        .cloned()
        .or(payload.downcast_ref::<&str>().map(|s| s.to_string()));
    assert_eq!(text.as_deref(), Some("boom 7"));
    let m = Mesh::sphere(1, 1.0, None).unwrap();
    assert_eq!(m.vertex_count(), 42);
    // No panic is left behind for the next call.
    assert!(Mesh::star(1, None, |_, r| {
        r.fill(1.0);
        Ok(())
    })
    .is_ok());
}
