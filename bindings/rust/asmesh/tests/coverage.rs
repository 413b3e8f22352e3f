//! Every function of the C header is called by this crate (as
//! `sys::asm_...`) or listed in asmesh::DELIBERATELY_UNWRAPPED with a reason.
#[path = "../../asmesh-sys/tests/common/cheader.rs"]
mod cheader;

use std::path::Path;

#[allow(clippy::unnecessary_map_or)] // is_some_and needs Rust 1.70
fn crate_sources() -> String {
    let mut all = String::new();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut stack = vec![dir];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().map_or(false, |e| e == "rs") {
                all.push_str(&std::fs::read_to_string(&p).unwrap());
            }
        }
    }
    all
}

#[test]
fn every_c_function_is_wrapped_or_listed() {
    let api = cheader::parse_c_header(&cheader::read(&cheader::header_path()));
    let src = crate_sources();
    let listed: Vec<&str> = asmesh::DELIBERATELY_UNWRAPPED.iter().map(|(n, _)| *n).collect();
    let mut missing = Vec::new();
    for name in api.functions.keys() {
        let called = src.contains(&format!("sys::{name}("));
        if !called && !listed.contains(&name.as_str()) {
            missing.push(name.clone());
        }
    }
    assert!(
        missing.is_empty(),
        "C functions with no safe wrapper (wrap them, or add them to DELIBERATELY_UNWRAPPED with a reason): {missing:?}"
    );
    for (name, reason) in asmesh::DELIBERATELY_UNWRAPPED {
        assert!(
            api.functions.contains_key(*name),
            "DELIBERATELY_UNWRAPPED lists {name}, which the header lacks"
        );
        assert!(reason.len() > 20, "{name}: give a reason");
    }
}
