//! Every mesh, field, metadata and parameter wrapper, and the free functions.
use asmesh::{FieldFlags, Mesh, Param, ParamType, Params, Status, Surface};
use std::f64::consts::PI;

fn tetrahedron() -> (Vec<[f64; 3]>, Vec<[i32; 3]>) {
    (
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    )
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn version_and_status_names() {
    let v = asmesh::version_string();
    let parts: Vec<u32> = v.split('.').map(|p| p.parse().unwrap()).collect();
    assert_eq!(parts.len(), 3, "{v}");
    assert_eq!(asmesh::version(), parts[0] * 10000 + parts[1] * 100 + parts[2]);
    assert_eq!(asmesh::status_string(0), "ASM_OK");
    assert_eq!(asmesh::status_string(-2), "ASM_E_INVALID_MESH");
    assert_eq!(Status::NotFound.name(), "ASM_E_NOT_FOUND");
    for code in -11..=-1 {
        let s = Status::from_code(code).unwrap();
        assert_eq!(s.code(), code);
        assert!(!matches!(s, Status::Unknown(_)), "{code}");
        assert_eq!(s.to_string(), asmesh::status_string(code));
    }
    assert_eq!(Status::from_code(0), None);
    assert_eq!(Status::from_code(-99), Some(Status::Unknown(-99)));
}

#[test]
fn create_from_arrays() {
    let (xyz, tri) = tetrahedron();
    let mut m = Mesh::new(&xyz, &tri).unwrap();
    assert_eq!(
        (m.vertex_count(), m.triangle_count(), m.surface_count()),
        (4, 4, 1)
    );
    assert!(close(m.volume(Surface::All).unwrap(), 1.0 / 6.0, 1e-14));
    assert!(close(
        m.area(Surface::Index(0)).unwrap(),
        1.5 + 3f64.sqrt() / 2.0,
        1e-14
    ));
    let c = m.centroid(Surface::All).unwrap();
    assert!(c.iter().all(|&x| close(x, 0.25, 1e-14)), "{c:?}");
    assert_eq!(m.vertices(), xyz);
    assert_eq!(m.triangles(), tri);
    assert_eq!(m.surface_ids(), vec![0; 4]);

    // Caller buffers, larger than needed.
    let mut vbuf = [[-1.0; 3]; 6];
    assert_eq!(m.copy_vertices(&mut vbuf).unwrap(), 4);
    assert_eq!(&vbuf[..4], &xyz[..]);
    assert_eq!(vbuf[4], [-1.0; 3]);
    let mut tbuf = [[-1; 3]; 5];
    assert_eq!(m.copy_triangles(&mut tbuf).unwrap(), 4);
    assert_eq!(&tbuf[..4], &tri[..]);
    let mut sbuf = [-1; 5];
    assert_eq!(m.copy_surface_ids(&mut sbuf).unwrap(), 4);
    assert_eq!(sbuf, [0, 0, 0, 0, -1]);
    let e = m.copy_vertices(&mut vbuf[..3]).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
    assert!(e.message().contains("capacity"), "{e}");
    assert_eq!(
        m.copy_triangles(&mut tbuf[..2]).unwrap_err().status(),
        Status::InvalidArgument
    );
    assert_eq!(
        m.copy_surface_ids(&mut sbuf[..1]).unwrap_err().status(),
        Status::InvalidArgument
    );

    let doubled: Vec<[f64; 3]> = xyz.iter().map(|p| p.map(|x| 2.0 * x)).collect();
    m.set_vertices(&doubled).unwrap();
    assert!(close(m.volume(Surface::All).unwrap(), 8.0 / 6.0, 1e-13));

    let flat: Vec<f64> = xyz.iter().flatten().copied().collect();
    let tflat: Vec<i32> = tri.iter().flatten().copied().collect();
    let f = Mesh::from_flat(&flat, &tflat).unwrap();
    assert_eq!(f.vertices(), xyz);
    let dbg = format!("{f:?}");
    assert!(dbg.contains("vertices: 4"), "{dbg}");
}

#[test]
fn generators() {
    let s = Mesh::sphere(3, 1.0, None).unwrap();
    assert_eq!((s.vertex_count(), s.triangle_count()), (642, 1280));
    assert!(close(s.volume(Surface::All).unwrap(), 4.0 * PI / 3.0, 2e-2));
    let s = Mesh::sphere(1, 2.0, Some([1.0, 2.0, 3.0])).unwrap();
    assert_eq!(s.vertex_count(), 42);
    let c = s.centroid(Surface::All).unwrap();
    assert!(close(c[0], 1.0, 1e-12) && close(c[1], 2.0, 1e-12) && close(c[2], 3.0, 1e-12));
    let e = Mesh::ellipsoid(3, [2.0, 1.0, 0.5], None).unwrap();
    assert!(close(e.volume(Surface::All).unwrap(), 4.0 * PI / 3.0, 3e-2));
    let e = Mesh::ellipsoid(2, [1.0, 1.0, 1.0], Some([5.0, 0.0, 0.0])).unwrap();
    assert!(close(e.centroid(Surface::All).unwrap()[0], 5.0, 1e-12));
}

#[test]
fn clone_merge_raw() {
    let a = Mesh::sphere(1, 1.0, None).unwrap();
    let b = Mesh::sphere(0, 0.5, Some([3.0, 0.0, 0.0])).unwrap();
    let c = a.clone();
    assert_ne!(c.as_ptr(), a.as_ptr());
    assert_eq!(c.vertex_count(), 42);
    let c2 = a.try_clone().unwrap();
    assert_eq!(c2.vertices(), a.vertices());
    let d = Mesh::merge(&a, &b).unwrap();
    assert_eq!((d.surface_count(), d.vertex_count()), (2, 54));
    assert!(close(
        d.volume(Surface::Index(1)).unwrap(),
        b.volume(Surface::All).unwrap(),
        1e-12
    ));
    let ids = d.surface_ids();
    assert!(ids[..42].iter().all(|&i| i == 0) && ids[42..].iter().all(|&i| i == 1));
    // into_raw / from_raw hand the handle over without freeing it.
    let raw = d.into_raw();
    let mut d = unsafe { Mesh::from_raw(std::ptr::NonNull::new(raw).unwrap()) };
    assert_eq!(d.surface_count(), 2);
    assert_eq!(d.as_mut_ptr(), raw);
}

#[test]
fn fields() {
    let mut m = Mesh::sphere(1, 1.0, None).unwrap();
    let n = m.vertex_count();
    assert_eq!(m.field_count(), 0);
    m.field_add("velocity", 3, FieldFlags::NONE).unwrap();
    m.field_add("surfactant", 1, FieldFlags::CONSERVED).unwrap();
    assert_eq!(m.field_count(), 2);
    let mut names = m.field_names();
    names.sort();
    assert_eq!(names, ["surfactant", "velocity"]);
    assert!(names.contains(&m.field_name(0).unwrap()));
    assert_eq!(m.field_components("velocity").unwrap(), 3);
    assert_eq!(m.field_flags("velocity").unwrap(), FieldFlags::NONE);
    assert!(m
        .field_flags("surfactant")
        .unwrap()
        .contains(FieldFlags::CONSERVED));
    assert_eq!(FieldFlags::NONE | FieldFlags::CONSERVED, FieldFlags::CONSERVED);
    assert_eq!(m.field_get("velocity").unwrap(), vec![0.0; 3 * n]);
    let v: Vec<f64> = (0..3 * n).map(|i| i as f64 * 0.5).collect();
    m.field_set("velocity", &v).unwrap();
    assert_eq!(m.field_get("velocity").unwrap(), v);
    let c = m.clone();
    assert_eq!(c.field_get("velocity").unwrap(), v);
    m.field_remove("velocity").unwrap();
    assert_eq!(m.field_count(), 1);
    assert_eq!(m.field_remove("velocity").unwrap_err().status(), Status::NotFound);
    assert_eq!(m.field_get("velocity").unwrap_err().status(), Status::NotFound);
    assert_eq!(m.field_name(5).unwrap_err().status(), Status::InvalidArgument);
    let e = m.field_set("surfactant", &[1.0; 3]).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
}

#[test]
fn metadata() {
    let mut m = Mesh::sphere(0, 1.0, None).unwrap();
    assert_eq!(m.metadata_count(), 0);
    m.set_metadata("time", "0.125").unwrap();
    m.set_metadata("case", "drop breakup, Ca = 0.4").unwrap();
    assert_eq!(m.metadata_count(), 2);
    assert_eq!(m.get_metadata("time").unwrap(), "0.125");
    assert_eq!(m.metadata_key(0).unwrap(), "case");
    assert_eq!(
        m.metadata().unwrap(),
        vec![
            ("case".to_string(), "drop breakup, Ca = 0.4".to_string()),
            ("time".to_string(), "0.125".to_string())
        ]
    );
    m.remove_metadata("case").unwrap();
    assert_eq!(m.get_metadata("case").unwrap_err().status(), Status::NotFound);
    assert_eq!(m.metadata_key(3).unwrap_err().status(), Status::InvalidArgument);
}

#[test]
fn params() {
    let mut p = Params::new().unwrap();
    assert_eq!(p.get_double(Param::ALPHA).unwrap(), 0.2);
    assert_eq!(p.get_int(Param::MAX_PASSES).unwrap(), 100);
    p.set_double(Param::ALPHA, 0.3).unwrap();
    p.set_int(Param::MAX_PASSES, 50).unwrap();
    assert_eq!(p.get_double(Param::ALPHA).unwrap(), 0.3);
    assert_eq!(p.get_int(Param::MAX_PASSES).unwrap(), 50);
    let q = p.try_clone().unwrap();
    let r = p.clone();
    p.set_double(Param::ALPHA, 0.4).unwrap();
    assert_eq!(q.get_double(Param::ALPHA).unwrap(), 0.3);
    assert_eq!(r.get_double(Param::ALPHA).unwrap(), 0.3);
    assert_eq!(Param::ALPHA.name(), Some("alpha"));
    assert_eq!(Param(999).name(), None);
    assert_eq!(Param::ALPHA.kind().unwrap(), ParamType::Double);
    assert_eq!(Param::PLY_ASCII.kind().unwrap(), ParamType::Int);
    let (lo, hi) = Param::EPSILON.bounds().unwrap();
    assert!(lo <= 0.05 && 0.05 <= hi);
    assert_eq!(Param::EPSILON.default_double().unwrap(), 0.05);
    assert_eq!(Param::DRACO_SPEED.default_int().unwrap(), 5);
    let dbg = format!("{p:?}");
    assert!(dbg.contains("alpha: Some(0.4)"), "{dbg}");
    let raw = p.into_raw();
    let mut p = unsafe { Params::from_raw(std::ptr::NonNull::new(raw).unwrap()) };
    assert_eq!(p.as_mut_ptr(), raw);
    for key in [Param::MAX_LENGTH, Param::RELAX_STEP, Param::GAP_COEFFICIENT] {
        assert_eq!(key.kind().unwrap(), ParamType::Double);
    }
    for key in [Param::MAX_THREADS, Param::MAX_VERTICES, Param::DRACO_BITS] {
        assert_eq!(key.kind().unwrap(), ParamType::Int);
    }
}
