//! Handles are Send but not Sync.
use asmesh::{Mesh, Params, Series, Surface, Velocity};
use std::sync::{Arc, Mutex};

fn assert_send<T: Send>() {}

/// Compiles only if T is not Sync: with T: Sync both impls apply and the
/// call is ambiguous.
trait NotSync<A> {
    fn check() {}
}
impl<T: ?Sized> NotSync<()> for T {}
#[allow(dead_code)]
struct IsSync;
impl<T: ?Sized + Sync> NotSync<IsSync> for T {}

#[test]
fn handles_are_send_not_sync() {
    assert_send::<Mesh>();
    assert_send::<Params>();
    assert_send::<Series>();
    assert_send::<Velocity<'static>>();
    <Mesh as NotSync<_>>::check();
    <Params as NotSync<_>>::check();
    <Series as NotSync<_>>::check();
    <Velocity<'static> as NotSync<_>>::check();
}

#[test]
fn meshes_on_several_threads() {
    // Distinct handles on distinct threads at once.
    let handles: Vec<_> = (0..4)
        .map(|k| {
            std::thread::spawn(move || {
                let m = Mesh::sphere(2, 1.0 + k as f64, None).unwrap();
                (m.volume(Surface::All).unwrap(), m)
            })
        })
        .collect();
    let results: Vec<(f64, Mesh)> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    for w in results.windows(2) {
        assert!(w[1].0 > w[0].0);
    }
    // One handle shared behind a Mutex.
    let shared = Arc::new(Mutex::new(Mesh::sphere(1, 1.0, None).unwrap()));
    let workers: Vec<_> = (0..4)
        .map(|_| {
            let m = Arc::clone(&shared);
            std::thread::spawn(move || {
                let mut m = m.lock().unwrap();
                let xyz: Vec<[f64; 3]> = m.vertices().iter().map(|p| p.map(|x| 1.01 * x)).collect();
                m.set_vertices(&xyz).unwrap();
            })
        })
        .collect();
    for w in workers {
        w.join().unwrap();
    }
    let r = shared.lock().unwrap().vertices()[0];
    assert!(((r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt() - 1.01f64.powi(4)).abs() < 1e-12);
    // Errors are per thread (thread-local last error).
    let t = std::thread::spawn(|| Mesh::sphere(-1, 1.0, None).unwrap_err().message().to_string());
    let other = t.join().unwrap();
    assert!(other.contains("subdivisions"));
}
