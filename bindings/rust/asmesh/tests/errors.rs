//! Error propagation: bad meshes name the element, bad parameters name the
//! parameter and its bounds, errors detected in Rust, unchanged handles.
use asmesh::{Error, FieldFlags, Mesh, Param, Params, Status, Surface};

fn tetrahedron() -> (Vec<[f64; 3]>, Vec<[i32; 3]>) {
    (
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    )
}

fn expect(r: Result<impl std::fmt::Debug, Error>, status: Status, needles: &[&str]) -> Error {
    let e = r.expect_err("expected an error");
    assert_eq!(e.status(), status, "{e}");
    for n in needles {
        assert!(e.message().contains(n), "message {:?} lacks {n:?}", e.message());
    }
    e
}

#[test]
fn bad_meshes_name_the_element() {
    let (xyz, tri) = tetrahedron();
    let mut bad = tri.clone();
    bad[2][1] = 4;
    let e = expect(
        Mesh::new(&xyz, &bad),
        Status::InvalidMesh,
        &["asm_mesh_create", "triangle 2", "vertex 4"],
    );
    assert_eq!(e.code(), asmesh::sys::ASM_E_INVALID_MESH);
    assert_eq!(e.message(), asmesh::last_error_message());
    assert_eq!(e.to_string(), format!("ASM_E_INVALID_MESH: {}", e.message()));
    let _: &dyn std::error::Error = &e;

    let mut bad = tri.clone();
    bad[3] = [1, 1, 3];
    expect(
        Mesh::new(&xyz, &bad),
        Status::InvalidMesh,
        &["triangle 3", "degenerate"],
    );
    let inside_out: Vec<[i32; 3]> = tri.iter().map(|t| [t[0], t[2], t[1]]).collect();
    expect(Mesh::new(&xyz, &inside_out), Status::InvalidMesh, &["volume"]);
    let mut nan = xyz.clone();
    nan[2][1] = f64::NAN;
    expect(Mesh::new(&nan, &tri), Status::InvalidMesh, &["vertex 2", "y"]);
    let mut extra = xyz.clone();
    extra.push([5.0, 5.0, 5.0]);
    expect(Mesh::new(&extra, &tri), Status::InvalidMesh, &["vertex 4"]);
    expect(Mesh::new(&[], &[]), Status::InvalidMesh, &[]);
    expect(
        Mesh::from_flat(&[0.0; 10], &[0; 12]),
        Status::InvalidArgument,
        &["multiples of 3"],
    );
}

#[test]
fn failed_calls_leave_the_mesh() {
    let (xyz, tri) = tetrahedron();
    let mut m = Mesh::new(&xyz, &tri).unwrap();
    let mut flat = xyz.clone();
    flat[1] = [0.0, 0.0, 0.0];
    expect(m.set_vertices(&flat), Status::InvalidMesh, &["triangle"]);
    assert_eq!(m.vertices(), xyz);
    expect(m.set_vertices(&xyz[..3]), Status::InvalidArgument, &[]);
    expect(m.area(Surface::Index(1)), Status::InvalidArgument, &["surface 1"]);
    expect(
        m.volume(Surface::Index(usize::MAX)),
        Status::InvalidArgument,
        &["surface"],
    );
    expect(
        m.centroid(Surface::Index(7)),
        Status::InvalidArgument,
        &["surface 7"],
    );
}

#[test]
fn bad_arguments() {
    expect(
        Mesh::sphere(-1, 1.0, None),
        Status::InvalidArgument,
        &["subdivisions"],
    );
    expect(Mesh::sphere(2, -1.0, None), Status::InvalidArgument, &["radius"]);
    assert!(Mesh::sphere(40, 1.0, None).is_err());
    expect(
        Mesh::ellipsoid(-3, [1.0; 3], None),
        Status::InvalidArgument,
        &["subdivisions"],
    );
    let mut m = Mesh::sphere(1, 1.0, None).unwrap();
    expect(
        m.field_add("bad name!", 1, FieldFlags::NONE),
        Status::InvalidArgument,
        &["bad name!"],
    );
    expect(
        m.field_add("asm_reserved", 1, FieldFlags::NONE),
        Status::InvalidArgument,
        &["asm_reserved"],
    );
    expect(
        m.field_add("f", 17, FieldFlags::NONE),
        Status::InvalidArgument,
        &["17"],
    );
    // Interior NUL bytes are caught before the C call.
    expect(
        m.field_add("a\0b", 1, FieldFlags::NONE),
        Status::InvalidArgument,
        &["NUL"],
    );
    expect(m.set_metadata("k", "v\0"), Status::InvalidArgument, &["NUL"]);
    expect(m.field_components("none"), Status::NotFound, &["none"]);
    expect(m.field_flags("none"), Status::NotFound, &["none"]);
    expect(m.set_metadata("bad key", "x"), Status::InvalidArgument, &[]);
}

#[test]
fn bad_parameters() {
    let mut p = Params::new().unwrap();
    expect(
        p.set_double(Param::ALPHA, 50.0),
        Status::InvalidArgument,
        &["alpha", "bounds"],
    );
    assert_eq!(
        p.get_double(Param::ALPHA).unwrap(),
        0.2,
        "a rejected value leaves the old one"
    );
    expect(
        p.set_double(Param::ALPHA, f64::NAN),
        Status::InvalidArgument,
        &["alpha"],
    );
    expect(
        p.set_int(Param::MAX_PASSES, -3),
        Status::InvalidArgument,
        &["max_passes"],
    );
    expect(
        p.set_double(Param::MAX_PASSES, 1.0),
        Status::InvalidArgument,
        &["max_passes"],
    );
    expect(p.set_double(Param(999), 1.0), Status::InvalidArgument, &["999"]);
    expect(
        p.get_double(Param::MAX_PASSES),
        Status::InvalidArgument,
        &["get_int"],
    );
    expect(p.get_int(Param::ALPHA), Status::InvalidArgument, &["get_double"]);
    expect(Param(0).bounds(), Status::InvalidArgument, &[]);
    let unknown = Param(asmesh::sys::ASM_PARAM_COUNT_); // one past the last key
    let count = asmesh::sys::ASM_PARAM_COUNT_.to_string();
    expect(unknown.kind(), Status::InvalidArgument, &[&count]);
    expect(unknown.default_double(), Status::InvalidArgument, &[]);
    expect(unknown.default_int(), Status::InvalidArgument, &[]);
}
