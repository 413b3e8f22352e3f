//! The README's examples are examples/hello.rs and examples/drop.rs (built
//! and run by CTest via `cargo test`, and runnable with `cargo run
//! --example hello`).

/// The n-th (0-based) ```rust block of README.md.
fn readme_block(n: usize) -> String {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("../README.md")).unwrap();
    let mut rest = readme.as_str();
    for _ in 0..n {
        let start = rest.find("```rust\n").expect("README.md lacks a ```rust block") + 8;
        rest = &rest[start..];
    }
    let start = rest.find("```rust\n").expect("README.md lacks a ```rust block") + "```rust\n".len();
    let end = rest[start..].find("```").unwrap() + start;
    rest[start..end].to_string()
}

fn example_source(name: &str) -> String {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(root.join("examples").join(format!("{name}.rs"))).unwrap()
}

#[test]
fn readme_example_is_examples_hello() {
    assert_eq!(
        readme_block(0),
        example_source("hello"),
        "copy examples/hello.rs into the first ```rust block of README.md"
    );
}

#[test]
fn readme_second_example_is_examples_drop() {
    assert_eq!(
        readme_block(1),
        example_source("drop"),
        "copy examples/drop.rs into the second ```rust block of README.md"
    );
}

/// Runs a built example; its stdout.
fn run_example(name: &str) -> String {
    // The example binaries are built by `cargo test` (examples are compiled).
    // target/<profile>/deps/readme-<hash> -> target/<profile>/examples/NAME
    let exe = std::env::current_exe().unwrap();
    let bin = exe
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("examples")
        .join(name);
    assert!(
        bin.exists(),
        "{} not built (cargo test builds the examples)",
        bin.display()
    );
    let out = std::process::Command::new(&bin).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// Runs of digits replaced by '#': node counts and passes depend on the
/// remesher's details, the rest of the output does not.
fn mask(text: &str) -> String {
    let mut out = String::new();
    for c in text.chars() {
        if c.is_ascii_digit() {
            if !out.ends_with('#') {
                out.push('#');
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// The indented block after "It prints" that follows the n-th ```rust block.
fn readme_output(n: usize) -> String {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("../README.md")).unwrap();
    let mut rest = readme.as_str();
    for _ in 0..=n {
        rest = &rest[rest.find("```rust\n").unwrap() + 8..];
    }
    rest = &rest[rest.find("It prints").expect("no \"It prints\" after the block")..];
    let start = rest.find("\n\n    ").unwrap() + 2;
    rest[start..]
        .lines()
        .take_while(|l| l.starts_with("    "))
        .map(|l| format!("{}\n", &l[4..]))
        .collect()
}

#[test]
fn drop_example_runs_as_shown() {
    let text = run_example("drop");
    assert!(text.starts_with("restructured: 642 -> "), "{text}");
    assert_eq!(
        mask(&text),
        mask(&readme_output(1)),
        "README.md shows another output than\n{text}"
    );
}

#[test]
fn example_runs() {
    let text = run_example("hello");
    assert!(text.starts_with("642 vertices, 1280 triangles\n"), "{text}");
    assert!(
        text.contains("ASM_E_INVALID_MESH: asm_mesh_create: triangle 0 is degenerate"),
        "{text}"
    );
}
