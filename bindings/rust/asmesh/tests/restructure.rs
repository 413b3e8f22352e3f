//! Length-scale closures, restructuring, geometry and quality: errors in
//! the Rust idiom, closures kept alive across clones and merges, and the
//! safe wrapper against the same calls made through the raw C API.
use asmesh::{sys, Geometry, Mesh, Param, Params, Status, Surface};
use std::panic::{self, AssertUnwindSafe};
use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

fn params_alpha(alpha: f64) -> Params {
    let mut p = Params::new().unwrap();
    p.set_double(Param::ALPHA, alpha).unwrap();
    // One thread: the comparisons with raw C calls below are bit for bit.
    p.set_int(Param::MAX_THREADS, 1).unwrap();
    p
}

#[test]
fn length_scale_closure_bounds_the_geometry() {
    let mut m = Mesh::sphere(2, 1.0, None).unwrap();
    let calls = Arc::new(AtomicUsize::new(0));
    let c = calls.clone();
    m.add_length_scale(move |input, out| {
        c.fetch_add(1, Ordering::SeqCst);
        assert_eq!(input.xyz.len(), input.mesh.vertex_count());
        assert_eq!(input.normals.len(), out.len());
        assert_eq!(input.curvatures.len(), out.len());
        for (i, x) in input.xyz.iter().enumerate() {
            assert!(out[i].is_infinite(), "lengths arrive as +inf");
            if x[2] > 0.0 {
                out[i] = 0.05;
            }
        }
        Ok(())
    })
    .unwrap();
    assert_eq!(m.length_scale_count(), 1);
    let l = m.geometry(Geometry::LengthScale, None).unwrap();
    assert_eq!(calls.load(Ordering::SeqCst), 1);
    let xyz = m.vertices();
    assert_eq!(l.len(), xyz.len());
    for (x, li) in xyz.iter().zip(&l) {
        if x[2] > 0.0 {
            assert!(*li <= 0.05, "L = {li} at z = {}", x[2]);
        } else {
            assert!(*li > 0.05, "L = {li} at z = {}", x[2]);
        }
    }
    // Components of each quantity; normals of the unit sphere.
    assert_eq!(Geometry::Normals.components(), 3);
    assert_eq!(Geometry::Curvatures.components(), 2);
    assert_eq!(Geometry::Gap.components(), 1);
    let n = m.geometry(Geometry::Normals, None).unwrap();
    for (x, nv) in xyz.iter().zip(n.chunks(3)) {
        let dot = x[0] * nv[0] + x[1] * nv[1] + x[2] * nv[2];
        assert!((dot - 1.0).abs() < 1e-2, "normal . x = {dot}");
    }
    let gap = m.geometry(Geometry::Gap, None).unwrap();
    assert!(gap.iter().all(|g| g.is_infinite()), "one surface: no gap");
    // Quality calls the closure too.
    let q = m.quality(None).unwrap();
    assert_eq!(calls.load(Ordering::SeqCst), 2);
    assert_eq!(q.vertices, 162);
    assert_eq!(q.valence.iter().sum::<usize>(), 162);
    assert_eq!(q.valence[5] + q.valence[6], 162);
}

#[test]
fn bad_arguments_are_errors() {
    let e = asmesh::geometry_components(99).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
    let mut m = Mesh::sphere(1, 1.0, None).unwrap();
    let mut p = Params::new().unwrap();
    let e = p.set_double(Param::TIME_STEP_FACTOR, -1.0).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
    assert!(e.message().contains("time_step_factor"), "{e}");
    // The node cap is checked before refining: ASM_E_LIMIT, mesh unchanged.
    let before = m.vertices();
    p.set_int(Param::MAX_VERTICES, 20).unwrap();
    let e = m.restructure(Some(&p)).unwrap_err();
    assert_eq!(e.status(), Status::Limit, "{e}");
    assert_eq!(m.vertices(), before);
    // At most ASM_MAX_LENGTH_SCALES closures.
    for _ in 0..sys::ASM_MAX_LENGTH_SCALES {
        m.add_length_scale(|_, _| Ok(())).unwrap();
    }
    let e = m.add_length_scale(|_, _| Ok(())).unwrap_err();
    assert_eq!(e.status(), Status::Limit);
    assert_eq!(m.length_scale_count(), sys::ASM_MAX_LENGTH_SCALES);
    m.clear_length_scales().unwrap();
    assert_eq!(m.length_scale_count(), 0);
}

#[test]
fn failing_length_scale_is_asm_e_callback_and_leaves_the_mesh() {
    let mut m = Mesh::sphere(2, 1.0, None).unwrap();
    let (v, t) = (m.vertices(), m.triangles());
    m.add_length_scale(|_, _| Err("the strain table is empty".into()))
        .unwrap();
    let e = m.restructure(Some(&params_alpha(0.3))).unwrap_err();
    assert_eq!(e.status(), Status::Callback);
    assert!(e.message().contains("the strain table is empty"), "{e}");
    assert_eq!(
        (m.vertices(), m.triangles()),
        (v.clone(), t.clone()),
        "mesh unchanged"
    );
    let e = m.geometry(Geometry::LengthScale, None).unwrap_err();
    assert_eq!(e.status(), Status::Callback);
    let e = m.quality(None).unwrap_err();
    assert_eq!(e.status(), Status::Callback);
    // A length <= 0 is the library's check, naming the vertex.
    m.clear_length_scales().unwrap();
    m.add_length_scale(|_, out| {
        out[7] = -1.0;
        Ok(())
    })
    .unwrap();
    let e = m.restructure(None).unwrap_err();
    assert_eq!(e.status(), Status::Callback);
    assert!(e.message().contains('7'), "{e}");
    assert_eq!((m.vertices(), m.triangles()), (v, t));
    // Geometry that needs no length scale does not call it.
    assert!(m.geometry(Geometry::MeanCurvature, None).is_ok());
}

#[derive(Debug, PartialEq)]
struct Marker(u32);

#[test]
fn panicking_length_scale_is_resumed_after_the_call() {
    let mut m = Mesh::sphere(2, 1.0, None).unwrap();
    let v = m.vertices();
    m.add_length_scale(|_, _| panic::panic_any(Marker(5))).unwrap();
    let result = panic::catch_unwind(AssertUnwindSafe(|| {
        let _ = m.restructure(None);
        unreachable!("the panic must be resumed by restructure");
    }));
    assert_eq!(result.unwrap_err().downcast_ref::<Marker>(), Some(&Marker(5)));
    assert_eq!(m.vertices(), v, "mesh unchanged");
    m.clear_length_scales().unwrap();
    // Nothing is left behind for the next call.
    assert!(m.restructure(Some(&params_alpha(0.3))).is_ok());
}

#[test]
fn clones_and_merges_keep_the_closures_alive() {
    let calls = Arc::new(AtomicUsize::new(0));
    let (b, c) = {
        let mut a = Mesh::sphere(2, 1.0, None).unwrap();
        let counter = calls.clone();
        let scale = vec![0.2; a.vertex_count()]; // owned by the closure
        a.add_length_scale(move |input, out| {
            counter.fetch_add(1, Ordering::SeqCst);
            out.copy_from_slice(&scale[..input.xyz.len()]);
            Ok(())
        })
        .unwrap();
        let b = a.clone();
        let c = Mesh::merge(&a, &Mesh::sphere(1, 0.5, Some([3.0, 0.0, 0.0])).unwrap()).unwrap();
        (b, c) // a is dropped here
    };
    assert_eq!(b.length_scale_count(), 1);
    let l = b.geometry(Geometry::LengthScale, None).unwrap();
    assert!(l.iter().all(|&x| x <= 0.2));
    assert_eq!(
        calls.load(Ordering::SeqCst),
        1,
        "the clone calls the closure of the original"
    );
    assert_eq!(c.surface_count(), 2);
    assert!(c.length_scale_count() >= 1);
    // A clone may move to another thread with its closures.
    let mut moved = std::thread::spawn(move || {
        let _ = b.geometry(Geometry::LengthScale, None).unwrap();
        b
    })
    .join()
    .unwrap();
    assert_eq!(calls.load(Ordering::SeqCst), 2);
    moved.clear_length_scales().unwrap();
    let _ = moved.geometry(Geometry::LengthScale, None).unwrap();
    assert_eq!(calls.load(Ordering::SeqCst), 2, "cleared: not called any more");
    // into_raw leaks the closures, so the raw mesh may still call them.
    let raw = c.into_raw();
    unsafe { sys::asm_mesh_destroy(raw) };
}

/// The same sequence through the raw C API: (vertices, triangles).
fn raw_restructured_sphere(level: i32, alpha: f64) -> (Vec<f64>, Vec<i32>, sys::asm_restructure_report) {
    unsafe {
        let mut m = ptr::null_mut();
        assert_eq!(
            sys::asm_mesh_create_sphere(&mut m, level, 1.0, ptr::null()),
            sys::ASM_OK
        );
        let mut p = ptr::null_mut();
        assert_eq!(sys::asm_params_create(&mut p), sys::ASM_OK);
        assert_eq!(
            sys::asm_params_set_double(p, sys::ASM_PARAM_ALPHA, alpha),
            sys::ASM_OK
        );
        assert_eq!(
            sys::asm_params_set_int(p, sys::ASM_PARAM_MAX_THREADS, 1),
            sys::ASM_OK
        );
        let mut report = sys::asm_restructure_report {
            struct_size: std::mem::size_of::<sys::asm_restructure_report>(),
            ..Default::default()
        };
        assert_eq!(sys::asm_restructure(m, p, &mut report), sys::ASM_OK);
        let (mut n, mut nt) = (0usize, 0usize);
        sys::asm_mesh_vertex_count(&mut n, m);
        sys::asm_mesh_triangle_count(&mut nt, m);
        let mut xyz = vec![0.0; 3 * n];
        let mut tri = vec![0; 3 * nt];
        assert_eq!(sys::asm_mesh_get_vertices(xyz.as_mut_ptr(), n, m), sys::ASM_OK);
        assert_eq!(sys::asm_mesh_get_triangles(tri.as_mut_ptr(), nt, m), sys::ASM_OK);
        sys::asm_params_destroy(p);
        sys::asm_mesh_destroy(m);
        (xyz, tri, report)
    }
}

#[test]
fn restructure_matches_the_c_api_bit_for_bit() {
    let mut m = Mesh::sphere(3, 1.0, None).unwrap();
    let report = m.restructure(Some(&params_alpha(0.3))).unwrap();
    let (xyz, tri, raw_report) = raw_restructured_sphere(3, 0.3);
    assert_eq!(m.vertex_count(), xyz.len() / 3);
    let safe: Vec<u64> = m.vertices().iter().flatten().map(|x| x.to_bits()).collect();
    let raw: Vec<u64> = xyz.iter().map(|x| x.to_bits()).collect();
    assert!(safe == raw, "coordinates differ from the C API's");
    assert_eq!(m.triangles().concat(), tri);
    // The report, through the mirrored struct.
    assert_eq!(report.nodes_in, 642);
    assert_eq!(report.nodes_out, m.vertex_count());
    assert_eq!(report.nodes_out as i64, raw_report.nodes_out);
    assert_eq!(report.nodes_added as i64, raw_report.nodes_added);
    assert_eq!(report.flips as i64, raw_report.flips);
    assert_eq!(report.passes as i32, raw_report.passes);
    assert_eq!(report.converged, raw_report.converged != 0);
    assert_eq!(report.energy_after.to_bits(), raw_report.energy_after.to_bits());
    assert!(report.nodes_out > 12);
    assert!(report.passes >= 1);
    // Quality through the safe API and through the raw struct.
    let q = m.quality(Some(&params_alpha(0.3))).unwrap();
    let mut rq = sys::asm_quality {
        struct_size: std::mem::size_of::<sys::asm_quality>(),
        ..Default::default()
    };
    let p = params_alpha(0.3);
    assert_eq!(
        unsafe { sys::asm_mesh_quality(&mut rq, m.as_ptr(), p.as_ptr()) },
        sys::ASM_OK
    );
    assert_eq!(q.vertices as i64, rq.vertices);
    assert_eq!(q.edge_ratio_mean.to_bits(), rq.edge_ratio_mean.to_bits());
    assert_eq!(q.min_angle_deg.to_bits(), rq.min_angle_deg.to_bits());
    for k in 0..sys::ASM_VALENCE_BINS {
        assert_eq!(q.valence[k] as i64, rq.valence[k], "valence bin {k}");
    }
    assert_eq!(q.valence.iter().sum::<usize>(), m.vertex_count());
    assert!(q.min_angle_deg > 0.0 && q.max_angle_deg < 180.0);
    assert!((m.volume(Surface::All).unwrap() - 4.0 * std::f64::consts::PI / 3.0).abs() < 0.2);
}
