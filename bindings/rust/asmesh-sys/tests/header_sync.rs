//! asmesh-sys must declare exactly what include/asmesh/asmesh.h declares:
//! every function with the same parameter names and types (C types
//! normalised to Rust), every callback typedef, the opaque handles, the
//! status typedef and every integer ASM_* macro with its value.
mod common;
use common::cheader::{header_path, parse_c_header, parse_rust_sys, read, Api};
use std::path::Path;

fn apis() -> (Api, Api) {
    let header = header_path();
    let c = parse_c_header(&read(&header));
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs");
    let r = parse_rust_sys(&read(&lib));
    assert!(
        c.functions.len() >= 40,
        "only {} functions parsed from {}",
        c.functions.len(),
        header.display()
    );
    (c, r)
}

#[test]
fn every_function_has_the_same_signature() {
    let (c, r) = apis();
    let mut problems = Vec::new();
    for (name, sig) in &c.functions {
        match r.functions.get(name) {
            None => problems.push(format!(
                "{name}: in the header, not declared in asmesh-sys ({sig})"
            )),
            Some(rs) if rs != sig => problems.push(format!("{name}:\n    C    {sig}\n    Rust {rs}")),
            _ => {}
        }
    }
    for name in r.functions.keys() {
        if !c.functions.contains_key(name) {
            problems.push(format!("{name}: declared in asmesh-sys, not in the header"));
        }
    }
    assert!(
        problems.is_empty(),
        "asmesh-sys differs from {}:\n  {}",
        header_path().display(),
        problems.join("\n  ")
    );
}

#[test]
fn callback_typedefs_match() {
    let (c, r) = apis();
    assert!(!c.fn_types.is_empty(), "no function-pointer typedefs parsed");
    let mut problems = Vec::new();
    for (name, sig) in &c.fn_types {
        match r.fn_types.get(name) {
            None => problems.push(format!(
                "{name}: typedef in the header, no `pub type {name} = Option<unsafe extern \"C\" fn ...>`"
            )),
            Some(rs) if rs != sig => problems.push(format!("{name}:\n    C    {sig}\n    Rust {rs}")),
            _ => {}
        }
    }
    for name in r.fn_types.keys() {
        if !c.fn_types.contains_key(name) {
            problems.push(format!("{name}: callback type in asmesh-sys, not in the header"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn handles_and_typedefs_match() {
    let (c, r) = apis();
    let mut co = c.opaque.clone();
    let mut ro = r.opaque.clone();
    co.sort();
    ro.sort();
    assert_eq!(co, ro, "opaque handle types differ");
    for (name, ty) in &c.aliases {
        assert_eq!(r.aliases.get(name), Some(ty), "typedef {name}: C says {ty}");
    }
}

#[test]
fn every_constant_has_the_same_value() {
    let (c, r) = apis();
    let mut problems = Vec::new();
    for (name, v) in &c.constants {
        match r.constants.get(name) {
            None => problems.push(format!("{name} = {v}: in the header, not in asmesh-sys")),
            Some(rv) if rv != v => problems.push(format!("{name}: {v} in the header, {rv} in asmesh-sys")),
            _ => {}
        }
    }
    for name in r.constants.keys() {
        if !c.constants.contains_key(name) {
            problems.push(format!("{name}: constant in asmesh-sys, not in the header"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The parsers themselves, on a header that exercises every rule.
#[test]
fn parsers_normalise_types() {
    let c = parse_c_header(
        "typedef int32_t asm_st;\ntypedef struct asm_h asm_h;\n#define ASM_X (-3)\n\
         typedef int (*cb)(double *out, const double *in, size_t n, void *u);\n\
         ASM_API asm_st f(asm_h **out, const asm_h *x, const char **s, void **p, const void *d, int64_t k);\n\
         ASM_API void g(void);\nASM_API const char *s(uint32_t v);",
    );
    assert_eq!(c.constants["ASM_X"], -3);
    assert_eq!(c.aliases["asm_st"], "i32");
    assert_eq!(c.opaque, vec!["asm_h".to_string()]);
    let f = &c.functions["f"];
    let types: Vec<&str> = f.params.iter().map(|(_, t)| t.as_str()).collect();
    assert_eq!(
        types,
        [
            "*mut *mut asm_h",
            "*const asm_h",
            "*mut *const c_char",
            "*mut *mut c_void",
            "*const c_void",
            "i64"
        ]
    );
    assert_eq!(f.ret, "asm_st");
    assert_eq!(c.functions["g"].params.len(), 0);
    assert_eq!(c.functions["g"].ret, "()");
    assert_eq!(c.functions["s"].ret, "*const c_char");
    assert_eq!(c.fn_types["cb"].ret, "c_int");
    let r = parse_rust_sys(
        "pub type cb = Option<unsafe extern \"C\" fn(out: *mut f64, r#in: *const f64, n: usize, u: *mut core::ffi::c_void) -> c_int>;\n\
         extern \"C\" { pub fn g(); pub fn s(v: u32) -> *const std::os::raw::c_char; }",
    );
    assert_eq!(r.fn_types["cb"], c.fn_types["cb"]);
    assert_eq!(r.functions["g"], c.functions["g"]);
    assert_eq!(r.functions["s"], c.functions["s"]);
}
