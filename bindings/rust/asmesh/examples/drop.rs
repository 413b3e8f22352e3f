use asmesh::{Flow, Geometry, Mesh, Param, Params, Status, Velocity};

fn main() -> Result<(), asmesh::Error> {
    let mut drop = Mesh::sphere(3, 1.0, None)?;
    let mut params = Params::new()?;
    params.set_double(Param::ALPHA, 0.3)?;

    // A user length scale (eq. 5): finer near the poles |z| > 0.8. The
    // closure is kept alive by the mesh (and shared by its clones).
    drop.add_length_scale(|input, out| {
        for (x, l) in input.xyz.iter().zip(out.iter_mut()) {
            if x[2].abs() > 0.8 {
                *l = 0.5;
            }
        }
        Ok(())
    })?;
    let report = drop.restructure(Some(&params))?;
    println!(
        "restructured: {} -> {} vertices in {} passes",
        report.nodes_in, report.nodes_out, report.passes
    );
    let l = drop.geometry(Geometry::LengthScale, Some(&params))?;
    println!("length scale {:.3} .. {:.3}", min(&l), max(&l));

    // A drop of viscosity ratio 1 in shear at Ca = 0.1: three steps.
    let shear = Velocity::drops(Some(Flow::Shear.gradient()), 0.1, 1.0)?;
    for _ in 0..3 {
        let r = drop.step(&shear, 0.01, Some(&params))?;
        println!(
            "t = {:.2}: {} vertices, volume {:.4}",
            r.time, r.vertices, r.volume
        );
    }

    // A closure that fails aborts the call; the mesh stays as it was.
    let broken = Velocity::callback(|_, _, _| Err("no flow data".into()))?;
    let err = drop.step(&broken, 0.01, Some(&params)).unwrap_err();
    assert_eq!(err.status(), Status::Callback);
    println!("{}", err.status());
    Ok(())
}

fn min(v: &[f64]) -> f64 {
    v.iter().cloned().fold(f64::INFINITY, f64::min)
}

fn max(v: &[f64]) -> f64 {
    v.iter().cloned().fold(0.0, f64::max)
}
