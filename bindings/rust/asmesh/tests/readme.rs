//! The README's example is examples/hello.rs (built and run by CTest via
//! `cargo test`, and runnable with `cargo run --example hello`).
#[test]
fn readme_example_is_examples_hello() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("../README.md")).unwrap();
    let example = std::fs::read_to_string(root.join("examples/hello.rs")).unwrap();
    let start = readme.find("```rust\n").expect("README.md has a ```rust block") + "```rust\n".len();
    let end = readme[start..].find("```").unwrap() + start;
    assert_eq!(
        &readme[start..end],
        example,
        "copy examples/hello.rs into the first ```rust block of README.md"
    );
}

#[test]
fn example_runs() {
    // The example binary is built by `cargo test` (examples are compiled);
    // run it and check its output.
    // target/<profile>/deps/readme-<hash> -> target/<profile>/examples/hello
    let exe = std::env::current_exe().unwrap();
    let bin = exe
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("examples")
        .join("hello");
    assert!(
        bin.exists(),
        "{} not built (cargo test builds the examples)",
        bin.display()
    );
    let out = std::process::Command::new(&bin).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("642 vertices, 1280 triangles\n"), "{text}");
    assert!(
        text.contains("ASM_E_INVALID_MESH: asm_mesh_create: triangle 0 is degenerate"),
        "{text}"
    );
}
