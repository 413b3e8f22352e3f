use asmesh::{Mesh, Status, Surface};

fn main() -> Result<(), asmesh::Error> {
    let drop = Mesh::sphere(3, 1.0, None)?;
    println!(
        "{} vertices, {} triangles",
        drop.vertex_count(),
        drop.triangle_count()
    );
    println!(
        "area {:.4}, volume {:.4}",
        drop.area(Surface::All)?,
        drop.volume(Surface::All)?
    );

    // Vertices are [f64; 3], triangles [i32; 3] with 0-based vertex indices.
    let xyz = drop.vertices();
    let mut tri = drop.triangles();
    println!("triangle 0: {:?}", tri[0]);

    // Errors carry the status and the library's message.
    tri[0][2] = tri[0][0];
    let err = Mesh::new(&xyz, &tri).unwrap_err();
    assert_eq!(err.status(), Status::InvalidMesh);
    println!("{err}");
    Ok(())
}
