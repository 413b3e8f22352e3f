//! Flows, velocity sources (linear, closures, drops), the mesh's time and
//! time steps: errors in the Rust idiom, panics resumed after the call, and
//! a drop step against the same calls made through the raw C API.
use asmesh::{sys, Flow, Mesh, Param, Params, Status, Surface, Velocity};
use std::panic::{self, AssertUnwindSafe};
use std::ptr;

#[test]
fn flow_gradients() {
    assert_eq!(Flow::Shear.gradient(), [[0.0, 1.0, 0.0], [0.0; 3], [0.0; 3]]);
    assert_eq!(Flow::None.gradient(), [[0.0; 3]; 3]);
    assert_eq!(
        Flow::PlanarExtension.gradient(),
        [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0; 3]]
    );
    let g = Flow::AxisymmetricStrain.gradient();
    assert_eq!((g[0][0], g[1][1], g[2][2]), (-0.5, -0.5, 1.0));
    assert_eq!(
        asmesh::flow_gradient(sys::ASM_FLOW_SHEAR).unwrap(),
        Flow::Shear.gradient()
    );
    assert_eq!(
        asmesh::flow_gradient(42).unwrap_err().status(),
        Status::InvalidArgument
    );
}

#[test]
fn linear_and_closure_velocities_at_the_nodes() {
    let m = Mesh::sphere(1, 1.0, None).unwrap();
    let u0 = [0.5, -1.0, 2.0];
    let lin = Velocity::linear(Flow::Shear.gradient(), Some(u0)).unwrap();
    let u = m.velocities(&lin, None).unwrap();
    for (x, ui) in m.vertices().iter().zip(&u) {
        assert_eq!(*ui, [u0[0] + x[1], u0[1], u0[2]]);
    }
    // A closure borrowing a local table; it sees the mesh's time.
    let scale = [3.0f64];
    let mut seen = Vec::new();
    {
        let cb = Velocity::callback(|x, t, u| {
            seen.push(t);
            for (xi, ui) in x.iter().zip(u.iter_mut()) {
                *ui = [scale[0] * xi[2], 0.0, 0.0];
            }
            Ok(())
        })
        .unwrap();
        let mut m2 = m.clone();
        m2.set_time(1.25).unwrap();
        assert_eq!(m2.time(), 1.25);
        let u = m2.velocities(&cb, None).unwrap();
        for (x, ui) in m2.vertices().iter().zip(&u) {
            assert_eq!(*ui, [3.0 * x[2], 0.0, 0.0]);
        }
    }
    assert_eq!(seen, [1.25]);
    assert_eq!(m.time(), 0.0);
}

#[test]
fn bad_arguments_are_errors() {
    assert_eq!(
        Velocity::drops(None, 0.1, -1.0).unwrap_err().status(),
        Status::InvalidArgument
    );
    let bad = [[f64::NAN, 0.0, 0.0], [0.0; 3], [0.0; 3]];
    assert_eq!(
        Velocity::linear(bad, None).unwrap_err().status(),
        Status::InvalidArgument
    );
    let mut m = Mesh::sphere(1, 1.0, None).unwrap();
    assert_eq!(
        m.set_time(f64::INFINITY).unwrap_err().status(),
        Status::InvalidArgument
    );
    let v = Velocity::linear(Flow::None.gradient(), None).unwrap();
    let before = m.vertices();
    let e = m.step(&v, -0.1, None).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
    assert!(e.message().contains("dt"), "{e}");
    assert_eq!(m.vertices(), before);
    assert_eq!(m.time(), 0.0);
    let e = m.advance(&v, 1.0, u64::MAX, None).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
}

#[test]
fn failing_and_panicking_velocity_closures() {
    let mut m = Mesh::sphere(2, 1.0, None).unwrap();
    let (v, t) = (m.vertices(), m.triangles());
    let failing = Velocity::callback(|_, _, _| Err("no flow field loaded".into())).unwrap();
    let e = m.step(&failing, 0.01, None).unwrap_err();
    assert_eq!(e.status(), Status::Callback);
    assert!(e.message().contains("no flow field loaded"), "{e}");
    assert_eq!(
        (m.vertices(), m.triangles(), m.time()),
        (v.clone(), t.clone(), 0.0)
    );
    // Non-finite velocities are the library's check.
    let nan = Velocity::callback(|_, _, u| {
        u[3] = [f64::NAN, 0.0, 0.0];
        Ok(())
    })
    .unwrap();
    assert_eq!(m.step(&nan, 0.01, None).unwrap_err().status(), Status::Callback);
    // A panic is resumed once asm_step has returned; the mesh is unchanged.
    let boom = Velocity::callback(|_, _, _| panic!("velocity table out of range")).unwrap();
    let result = panic::catch_unwind(AssertUnwindSafe(|| {
        let _ = m.step(&boom, 0.01, None);
        unreachable!("the panic must be resumed by step");
    }));
    let payload = result.unwrap_err();
    assert_eq!(
        payload.downcast_ref::<&str>(),
        Some(&"velocity table out of range")
    );
    assert_eq!((m.vertices(), m.triangles(), m.time()), (v, t, 0.0));
    // A failing length scale fails the step the same way.
    m.add_length_scale(|_, _| Err("no strain".into())).unwrap();
    let calm = Velocity::linear(Flow::None.gradient(), None).unwrap();
    let e = m.step(&calm, 0.01, None).unwrap_err();
    assert_eq!(e.status(), Status::Callback);
    assert!(e.message().contains("no strain"), "{e}");
    assert_eq!(m.time(), 0.0);
}

#[test]
fn step_and_advance_a_translating_drop() {
    let mut m = Mesh::sphere(2, 1.0, None).unwrap();
    let right = Velocity::callback(|_, _, u| {
        u.fill([1.0, 0.0, 0.0]);
        Ok(())
    })
    .unwrap();
    let r = m.step(&right, 0.1, None).unwrap();
    assert_eq!(r.steps, 1);
    assert_eq!(r.dt, 0.1);
    assert!((r.time - 0.1).abs() < 1e-15 && m.time() == r.time);
    assert_eq!(r.vertices, m.vertex_count());
    assert!((m.centroid(Surface::All).unwrap()[0] - 0.1).abs() < 1e-3);
    assert!((r.volume - m.volume(Surface::All).unwrap()).abs() < 1e-12);
    let r = m.advance(&right, 0.3, 1000, None).unwrap();
    assert!(r.steps >= 1);
    assert_eq!(m.time(), 0.3, "the last step lands on t_end");
    assert!((m.centroid(Surface::All).unwrap()[0] - 0.3).abs() < 1e-2);
    // The step cap: ASM_E_LIMIT, the mesh valid at the time reached.
    let mut p = Params::new().unwrap();
    p.set_double(Param::TIME_STEP_FACTOR, 1e-3).unwrap();
    let e = m.advance(&right, 10.0, 2, Some(&p)).unwrap_err();
    assert_eq!(e.status(), Status::Limit);
    assert!(m.time() > 0.3 && m.time() < 10.0);
}

fn drop_params() -> Params {
    let mut p = Params::new().unwrap();
    p.set_int(Param::MAX_THREADS, 1).unwrap();
    p
}

/// One step of a drop (Ca 0.1 in shear, lambda 1, dt 0.01) through the raw
/// C API: (vertices, triangles, time, step report).
fn raw_drop_step() -> (Vec<f64>, Vec<i32>, f64, sys::asm_step_report) {
    unsafe {
        let mut m = ptr::null_mut();
        assert_eq!(
            sys::asm_mesh_create_sphere(&mut m, 2, 1.0, ptr::null()),
            sys::ASM_OK
        );
        let mut p = ptr::null_mut();
        assert_eq!(sys::asm_params_create(&mut p), sys::ASM_OK);
        assert_eq!(
            sys::asm_params_set_int(p, sys::ASM_PARAM_MAX_THREADS, 1),
            sys::ASM_OK
        );
        let mut g = [0.0; 9];
        assert_eq!(
            sys::asm_flow_gradient(g.as_mut_ptr(), sys::ASM_FLOW_SHEAR),
            sys::ASM_OK
        );
        let mut v = ptr::null_mut();
        assert_eq!(
            sys::asm_velocity_create_drops(&mut v, g.as_ptr(), 0.1, 1.0),
            sys::ASM_OK
        );
        let mut report = sys::asm_step_report {
            struct_size: std::mem::size_of::<sys::asm_step_report>(),
            ..Default::default()
        };
        assert_eq!(sys::asm_step(m, p, v, 0.01, &mut report), sys::ASM_OK);
        let (mut n, mut nt, mut t) = (0usize, 0usize, 0.0);
        sys::asm_mesh_vertex_count(&mut n, m);
        sys::asm_mesh_triangle_count(&mut nt, m);
        sys::asm_mesh_time(&mut t, m);
        let mut xyz = vec![0.0; 3 * n];
        let mut tri = vec![0; 3 * nt];
        assert_eq!(sys::asm_mesh_get_vertices(xyz.as_mut_ptr(), n, m), sys::ASM_OK);
        assert_eq!(sys::asm_mesh_get_triangles(tri.as_mut_ptr(), nt, m), sys::ASM_OK);
        sys::asm_velocity_destroy(v);
        sys::asm_params_destroy(p);
        sys::asm_mesh_destroy(m);
        (xyz, tri, t, report)
    }
}

#[test]
fn drop_step_matches_the_c_api_bit_for_bit() {
    let mut m = Mesh::sphere(2, 1.0, None).unwrap();
    let drops = Velocity::drops(Some(Flow::Shear.gradient()), 0.1, 1.0).unwrap();
    let r = m.step(&drops, 0.01, Some(&drop_params())).unwrap();
    let (xyz, tri, t, raw) = raw_drop_step();
    assert_eq!(m.vertex_count(), xyz.len() / 3);
    let safe: Vec<u64> = m.vertices().iter().flatten().map(|x| x.to_bits()).collect();
    let raw_bits: Vec<u64> = xyz.iter().map(|x| x.to_bits()).collect();
    assert!(safe == raw_bits, "coordinates differ from the C API's");
    assert_eq!(m.triangles().concat(), tri);
    assert_eq!(m.time().to_bits(), t.to_bits());
    assert_eq!(r.time.to_bits(), raw.time.to_bits());
    assert_eq!(r.vertices as i64, raw.vertices);
    assert_eq!(r.iterations as i64, raw.iterations);
    assert_eq!(r.max_speed.to_bits(), raw.max_speed.to_bits());
    assert_eq!(r.volume.to_bits(), raw.volume.to_bits());
    assert_eq!(r.restructure_converged, raw.restructure_converged != 0);
    assert_eq!(r.steps, 1);
    assert_eq!(r.time, 0.01);
    // The drop moved: in shear the surface velocity is not zero.
    assert!(r.max_speed > 0.0);
}
