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

#[test]
fn report_structs_match_field_for_field() {
    let (c, r) = apis();
    assert!(
        c.structs.len() >= 3,
        "struct definitions not parsed: {:?}",
        c.structs.keys()
    );
    let mut problems = Vec::new();
    for (name, fields) in &c.structs {
        match r.structs.get(name) {
            None => problems.push(format!(
                "struct {name}: in the header, no #[repr(C)] pub struct in asmesh-sys"
            )),
            Some(rf) if rf != fields => {
                problems.push(format!("struct {name}:\n    C    {fields:?}\n    Rust {rf:?}"))
            }
            _ => {}
        }
    }
    for name in r.structs.keys() {
        if !c.structs.contains_key(name) {
            problems.push(format!("struct {name}: in asmesh-sys, not in the header"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // struct_size first: the library fills at most that many bytes.
    for (name, fields) in &c.structs {
        assert_eq!(
            fields[0],
            ("struct_size".to_string(), "usize".to_string()),
            "{name}"
        );
    }
}

/// The layouts the C compiler gives these structs on LP64 (x86-64, aarch64):
/// a wrong field type or order in asmesh-sys would change size or offsets.
#[test]
fn report_struct_sizes() {
    use asmesh_sys::*;
    use std::mem::{size_of, MaybeUninit};
    // offset_of! needs Rust 1.77; this works from 1.51.
    macro_rules! offset_of {
        ($t:ty, $f:ident) => {{
            let u = MaybeUninit::<$t>::uninit();
            let base = u.as_ptr();
            // SAFETY: only the address of the field is taken.
            unsafe { std::ptr::addr_of!((*base).$f) as usize - base as usize }
        }};
    }
    assert_eq!(size_of::<asm_restructure_report>(), 8 + 6 * 8 + 2 * 4 + 6 * 8 + 8);
    assert_eq!(offset_of!(asm_restructure_report, passes), 56);
    assert_eq!(offset_of!(asm_restructure_report, energy_before), 64);
    assert_eq!(size_of::<asm_quality>(), 8 + 2 * 8 + 8 * 8 + ASM_VALENCE_BINS * 8);
    assert_eq!(offset_of!(asm_quality, valence), 88);
    assert_eq!(
        size_of::<asm_step_report>(),
        8 + 2 * 8 + 3 * 8 + 3 * 8 + 3 * 8 + 2 * 4 + 2 * 8
    );
    assert_eq!(offset_of!(asm_step_report, restructure_converged), 96);
    assert_eq!(offset_of!(asm_step_report, seconds_velocity), 104);
}

/// The parsers themselves, on a header that exercises every rule.
#[test]
fn parsers_normalise_types() {
    let c = parse_c_header(
        "typedef int32_t asm_st;\ntypedef struct asm_h asm_h;\n#define ASM_X (-3)\n\
         typedef int (*cb)(double *out, const double *in, size_t n, void *u);\n\
         ASM_API asm_st f(asm_h **out, const asm_h *x, const char **s, void **p, const void *d, int64_t k);\n\
         ASM_API void g(void);\nASM_API const char *s(uint32_t v);\n\
         #define ASM_BINS 4\ntypedef struct rep {\n  size_t struct_size;\n  int32_t a; /* x */\n  double v[ASM_BINS];\n} rep;",
    );
    assert_eq!(
        c.structs["rep"],
        [
            ("struct_size".to_string(), "usize".to_string()),
            ("a".to_string(), "i32".to_string()),
            ("v".to_string(), "[f64; 4]".to_string())
        ]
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
         extern \"C\" { pub fn g(); pub fn s(v: u32) -> *const std::os::raw::c_char; }\n\
         pub const ASM_BINS: usize = 4;\n#[repr(C)]\npub struct rep {\n    pub struct_size: usize,\n    pub a: i32,\n    pub v: [f64; ASM_BINS],\n}\n\
         #[repr(C)]\npub struct opaque_h { _private: [u8; 0], _marker: PhantomData<(*mut u8, PhantomPinned)>, }",
    );
    assert_eq!(r.structs["rep"], c.structs["rep"]);
    assert_eq!(r.opaque, vec!["opaque_h".to_string()]);
    assert_eq!(r.fn_types["cb"], c.fn_types["cb"]);
    assert_eq!(r.functions["g"], c.functions["g"]);
    assert_eq!(r.functions["s"], c.functions["s"]);
}
