//! I/O round trips in a temporary directory, Draco buffers, VTK series,
//! I/O and format errors.
use asmesh::{FieldFlags, Format, Mesh, Param, Params, Series, Status};
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("asmesh-io");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn sample() -> Mesh {
    let mut m = Mesh::ellipsoid(2, [1.5, 1.0, 0.75], None).unwrap();
    m.field_add("temperature", 1, FieldFlags::CONSERVED).unwrap();
    let t: Vec<f64> = (0..m.vertex_count()).map(|i| 0.5 * i as f64).collect();
    m.field_set("temperature", &t).unwrap();
    m.set_metadata("time", "1.5").unwrap();
    m
}

fn same_geometry(a: &Mesh, b: &Mesh) {
    assert_eq!(a.vertices(), b.vertices());
    assert_eq!(a.triangles(), b.triangles());
}

#[test]
fn file_round_trips() {
    let m = sample();
    for (name, format) in [
        ("m.obj", Format::Auto),
        ("m.off", Format::Off),
        ("m.ply", Format::Auto),
        ("m.drc", Format::Draco),
    ] {
        m.write(tmp(name), format, None).unwrap();
        let r = Mesh::read(tmp(name), format, None).unwrap();
        same_geometry(&m, &r);
    }
    let r = Mesh::read(tmp("m.ply"), Format::Ply, None).unwrap();
    assert_eq!(
        r.field_get("temperature").unwrap(),
        m.field_get("temperature").unwrap()
    );
    let r = Mesh::read(tmp("m.drc"), Format::Auto, None).unwrap();
    assert_eq!(
        r.field_get("temperature").unwrap(),
        m.field_get("temperature").unwrap()
    );
    assert_eq!(r.field_flags("temperature").unwrap(), FieldFlags::CONSERVED);
    assert_eq!(r.get_metadata("time").unwrap(), "1.5");

    let mut p = Params::new().unwrap();
    p.set_int(Param::PLY_ASCII, 1).unwrap();
    m.write(tmp("ascii.ply"), Format::Ply, Some(&p)).unwrap();
    assert!(std::fs::read(tmp("ascii.ply"))
        .unwrap()
        .starts_with(b"ply\nformat ascii"));
    same_geometry(&m, &Mesh::read(tmp("ascii.ply"), Format::Auto, Some(&p)).unwrap());

    m.write(tmp("m.vtp"), Format::Vtp, None).unwrap();
    assert!(tmp("m.vtp").is_file());
    assert_eq!(Format::Obj.code(), asmesh::sys::ASM_FORMAT_OBJ);
}

#[test]
fn draco_buffers() {
    let m = sample();
    let buf = m.encode(None).unwrap();
    assert!(buf.len() > 100);
    let r = Mesh::decode(&buf, None).unwrap();
    same_geometry(&m, &r);
    assert_eq!(r.get_metadata("time").unwrap(), "1.5");
    let mut p = Params::new().unwrap();
    p.set_int(Param::DRACO_BITS, 14).unwrap();
    let small = m.encode(Some(&p)).unwrap();
    assert!(small.len() < buf.len());
    assert_eq!(
        Mesh::decode(&small, Some(&p)).unwrap().vertex_count(),
        m.vertex_count()
    );
    let mut garbage = buf[..40].to_vec();
    garbage[..8].fill(0);
    assert_eq!(Mesh::decode(&garbage, None).unwrap_err().status(), Status::Format);
    assert_eq!(Mesh::decode(&[], None).unwrap_err().status(), Status::Format);
}

#[test]
fn series() {
    let dir = tmp("series");
    std::fs::create_dir_all(&dir).unwrap();
    let mut s = Series::create(&dir, "drop").unwrap();
    let mut m = Mesh::sphere(1, 1.0, None).unwrap();
    for k in 0..3 {
        let xyz: Vec<[f64; 3]> = m.vertices().iter().map(|p| [1.1 * p[0], p[1], p[2]]).collect();
        m.set_vertices(&xyz).unwrap();
        s.write(&m, 0.5 * k as f64).unwrap();
    }
    assert!(dir.join("drop.pvd").is_file());
    assert!(dir.join("drop_000002.vtp").is_file());
    let e = s.write(&m, 0.1).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
    assert!(e.message().contains("time"));
    assert!(!s.as_mut_ptr().is_null());
    // A series moves to another thread (Send).
    std::thread::spawn(move || s.write(&m, 5.0).unwrap())
        .join()
        .unwrap();
    assert!(dir.join("drop_000003.vtp").is_file());
    let e = Series::create(dir.join("no/such/dir"), "x").unwrap_err();
    assert_eq!(e.status(), Status::Io);
    assert!(e.message().contains("no/such/dir"));
    assert!(format!("{:?}", Series::create(&dir, "y").unwrap()).starts_with("Series"));
}

#[test]
fn io_errors() {
    let e = Mesh::read(tmp("does_not_exist.obj"), Format::Auto, None).unwrap_err();
    assert_eq!(e.status(), Status::Io);
    assert!(e.message().contains("does_not_exist.obj"), "{e}");
    std::fs::write(
        tmp("bad.off"),
        "OFF\n4 4 0\n0 0 0\n1 0 zero\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    )
    .unwrap();
    let e = Mesh::read(tmp("bad.off"), Format::Auto, None).unwrap_err();
    assert_eq!(e.status(), Status::Format);
    assert!(e.message().contains("bad.off:4"), "{e}");
    assert_eq!(
        Mesh::read(tmp("m.xyz"), Format::Auto, None).unwrap_err().status(),
        Status::Unsupported
    );
    let m = Mesh::sphere(0, 1.0, None).unwrap();
    assert_eq!(
        m.write(tmp("no/such/dir/m.obj"), Format::Auto, None)
            .unwrap_err()
            .status(),
        Status::Io
    );
    let e = Mesh::read("a\0b.obj", Format::Auto, None).unwrap_err();
    assert_eq!(e.status(), Status::InvalidArgument);
}
