//! Parsers for the drift tests: the C header (functions, typedefs, integer
//! macros) with C types normalised to Rust spellings, and the Rust
//! declarations of asmesh-sys/src/lib.rs in the same spelling. Used by
//! asmesh-sys/tests/header_sync.rs and asmesh/tests/coverage.rs.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A function or function-pointer type: parameter (name, type) pairs and
/// the return type, all in Rust spelling ("()" for void).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Signature {
    pub params: Vec<(String, String)>,
    pub ret: String,
}

impl std::fmt::Display for Signature {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let p: Vec<String> = self.params.iter().map(|(n, t)| format!("{n}: {t}")).collect();
        write!(f, "fn({}) -> {}", p.join(", "), self.ret)
    }
}

#[derive(Debug, Default)]
pub struct Api {
    pub functions: BTreeMap<String, Signature>,
    pub fn_types: BTreeMap<String, Signature>,
    pub aliases: BTreeMap<String, String>,
    pub opaque: Vec<String>,
    pub constants: BTreeMap<String, i64>,
    /// Structs with fields: (field name, type) in declaration order, arrays
    /// as "[T; N]" with N resolved to a number.
    pub structs: BTreeMap<String, Vec<(String, String)>>,
}

/// The header: $ASMESH_HEADER, else $ASMESH_INCLUDE_DIR/asmesh/asmesh.h,
/// else include/asmesh/asmesh.h of the source tree this crate sits in.
pub fn header_path() -> PathBuf {
    if let Some(p) = std::env::var_os("ASMESH_HEADER") {
        return PathBuf::from(p);
    }
    if let Some(d) = std::env::var_os("ASMESH_INCLUDE_DIR") {
        let p = PathBuf::from(d).join("asmesh/asmesh.h");
        if p.is_file() {
            return p;
        }
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../include/asmesh/asmesh.h")
}

pub fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| {
        panic!(
            "cannot read {}: {e} (set ASMESH_HEADER or ASMESH_INCLUDE_DIR)",
            path.display()
        )
    })
}

fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'/' && i + 1 < b.len() && b[i + 1] == b'*' {
            i += 2;
            while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                if b[i] == b'\n' {
                    out.push('\n');
                }
                i += 1;
            }
            i += 2;
        } else if b[i] == b'/' && i + 1 < b.len() && b[i + 1] == b'/' {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

fn collapse(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn parse_int(s: &str) -> Option<i64> {
    let t = s.trim().trim_start_matches('(').trim_end_matches(')').trim();
    t.parse().ok()
}

/// C base type -> Rust; `None` for an unknown type.
fn c_base(t: &str, in_pointer: bool) -> Option<String> {
    Some(
        match t {
            "void" if in_pointer => "c_void",
            "void" => "()",
            "char" => "c_char",
            "int" => "c_int",
            "double" => "f64",
            "float" => "f32",
            "int8_t" => "i8",
            "uint8_t" => "u8",
            "int32_t" => "i32",
            "uint32_t" => "u32",
            "int64_t" => "i64",
            "uint64_t" => "u64",
            "size_t" => "usize",
            other if other.starts_with("asm_") => other,
            _ => return None,
        }
        .to_string(),
    )
}

/// "const char **" (or with a trailing name removed) -> "*mut *const c_char".
pub fn c_type_to_rust(c: &str) -> String {
    let spaced = c.replace('*', " * ");
    let tokens: Vec<&str> = spaced.split_whitespace().collect();
    let mut base_const = false;
    let mut base: Vec<&str> = Vec::new();
    let mut star_const: Vec<bool> = Vec::new(); // const after the k-th star
    for tok in tokens {
        match tok {
            "*" => star_const.push(false),
            "const" if star_const.is_empty() => base_const = true,
            "const" => *star_const.last_mut().unwrap() = true,
            "struct" | "unsigned" | "signed" => base.push(tok),
            t => base.push(t),
        }
    }
    let base_name = base.join(" ");
    let mut t = c_base(&base_name, !star_const.is_empty())
        .unwrap_or_else(|| panic!("unknown C type '{base_name}' in '{c}': teach cheader.rs"));
    for level in 0..star_const.len() {
        let pointee_const = if level == 0 {
            base_const
        } else {
            star_const[level - 1]
        };
        t = format!("{} {t}", if pointee_const { "*const" } else { "*mut" });
    }
    t
}

/// "const double *xyz" -> ("xyz", "*const f64").
fn c_param(p: &str) -> (String, String) {
    let p = p.trim();
    let name_start = p
        .rfind(|c: char| !(c.is_alphanumeric() || c == '_'))
        .map_or(0, |i| i + 1);
    let (ty, name) = p.split_at(name_start);
    if ty.trim().is_empty() {
        panic!("C parameter without a name: '{p}'");
    }
    (name.to_string(), c_type_to_rust(ty))
}

fn split_params(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut depth = 0;
    let mut cur = String::new();
    for ch in s.chars() {
        match ch {
            '(' | '<' => {
                depth += 1;
                cur.push(ch)
            }
            ')' | '>' => {
                depth -= 1;
                cur.push(ch)
            }
            ',' if depth == 0 => out.push(std::mem::take(&mut cur)),
            _ => cur.push(ch),
        }
    }
    if !cur.trim().is_empty() {
        out.push(cur);
    }
    out.into_iter()
        .map(|p| p.trim().to_string())
        .filter(|p| !p.is_empty())
        .collect()
}

fn c_params(inner: &str) -> Vec<(String, String)> {
    let inner = inner.trim();
    if inner == "void" || inner.is_empty() {
        return Vec::new();
    }
    split_params(inner).iter().map(|p| c_param(p)).collect()
}

/// "ASM_VALENCE_BINS" or "16" -> 16, through the constants parsed so far.
fn array_length(len: &str, constants: &BTreeMap<String, i64>) -> i64 {
    let len = len.trim();
    len.parse()
        .ok()
        .or_else(|| constants.get(len).copied())
        .unwrap_or_else(|| panic!("array length '{len}' is neither a number nor a known constant"))
}

/// Removes every `typedef struct T { fields } T;` from `body` into
/// api.structs (field types in Rust spelling) and returns the rest.
fn extract_c_structs(body: &str, api: &mut Api) -> String {
    let mut rest = String::new();
    let mut s = body;
    while let Some(start) = s.find("typedef struct") {
        let (before, from) = s.split_at(start);
        let semi = from.find(';').unwrap_or(from.len());
        let brace = from.find('{');
        match brace {
            Some(b) if b < semi => {
                rest.push_str(before);
                let tag = collapse(&from["typedef struct".len()..b]);
                let close = from.find('}').expect("struct without '}'");
                let end = from[close..].find(';').expect("struct without ';'") + close;
                let name = collapse(&from[close + 1..end]);
                assert_eq!(
                    tag, name,
                    "typedef struct {tag} {{...}} {name}: tag and name differ"
                );
                let mut fields = Vec::new();
                for decl in from[b + 1..close].split(';') {
                    let decl = collapse(decl);
                    if decl.is_empty() {
                        continue;
                    }
                    if let Some(open) = decl.find('[') {
                        let close_b = decl.find(']').expect("array field without ']'");
                        let n = array_length(&decl[open + 1..close_b], &api.constants);
                        let (fname, ty) = c_param(&decl[..open]);
                        fields.push((fname, format!("[{ty}; {n}]")));
                    } else {
                        fields.push(c_param(&decl));
                    }
                }
                api.structs.insert(name, fields);
                s = &from[end + 1..];
            }
            _ => {
                rest.push_str(before);
                rest.push_str(&from[..semi.min(from.len())]);
                s = &from[semi.min(from.len())..];
                if s.is_empty() {
                    break;
                }
                rest.push(';');
                s = &s[1..];
            }
        }
    }
    rest.push_str(s);
    rest
}

/// Parses the public header.
pub fn parse_c_header(text: &str) -> Api {
    let mut api = Api::default();
    let text = strip_comments(text);
    let mut body = String::new();
    for line in text.lines() {
        let l = line.trim();
        if let Some(rest) = l.strip_prefix('#') {
            let rest = rest.trim();
            if let Some(def) = rest.strip_prefix("define") {
                let def = def.trim();
                let (name, value) = def.split_once(char::is_whitespace).unwrap_or((def, ""));
                if name.starts_with("ASM_") {
                    if let Some(v) = parse_int(value) {
                        api.constants.insert(name.to_string(), v);
                    }
                }
            }
            continue;
        }
        body.push_str(line);
        body.push('\n');
    }
    let body = extract_c_structs(&body, &mut api);
    let body = body.replace("extern \"C\" {", " ").replace('}', " ");
    for stmt in body.split(';') {
        let s = collapse(stmt);
        if s.is_empty() {
            continue;
        }
        if let Some(t) = s.strip_prefix("typedef ") {
            if let Some(rest) = t.strip_prefix("struct ") {
                let mut w = rest.split_whitespace();
                let (tag, name) = (w.next().unwrap(), w.next().unwrap_or(""));
                assert_eq!(tag, name, "typedef struct {tag} {name}: tag and name differ");
                api.opaque.push(name.to_string());
            } else if let Some(open) = t.find("(*") {
                let close = t[open..].find(')').unwrap() + open;
                let name = t[open + 2..close].trim().to_string();
                let ret = c_type_to_rust(&t[..open]);
                let pstart = t[close..].find('(').unwrap() + close;
                let pend = t.rfind(')').unwrap();
                api.fn_types.insert(
                    name,
                    Signature {
                        params: c_params(&t[pstart + 1..pend]),
                        ret,
                    },
                );
            } else {
                let (name, ty) = c_param(t);
                api.aliases.insert(name, ty);
            }
            continue;
        }
        if let Some(decl) = s.strip_prefix("ASM_API ") {
            let open = decl.find('(').unwrap_or_else(|| panic!("not a function: {decl}"));
            let (ret_name, rest) = decl.split_at(open);
            let (name, ret) = c_param(ret_name);
            let pend = rest.rfind(')').unwrap();
            api.functions.insert(
                name,
                Signature {
                    params: c_params(&rest[1..pend]),
                    ret,
                },
            );
            continue;
        }
        panic!("unexpected statement in the header: '{s}' (teach cheader.rs)");
    }
    api
}

// --------------------------------------------------------------- Rust side --

/// Normalises a Rust type: paths of the C types dropped, spacing unified.
pub fn normalise_rust_type(t: &str) -> String {
    let mut s = t.to_string();
    for p in [
        "::std::os::raw::",
        "std::os::raw::",
        "::core::ffi::",
        "core::ffi::",
        "std::ffi::",
        "libc::",
    ] {
        s = s.replace(p, "");
    }
    let s = s
        .replace('*', " *")
        .replace('<', " < ")
        .replace('>', " > ")
        .replace('(', " ( ")
        .replace(')', " ) ");
    let s = collapse(&s);
    s.replace("< ", "<")
        .replace(" >", ">")
        .replace("( ", "(")
        .replace(" )", ")")
        .replace(" (", "(")
}

fn rust_params(inner: &str) -> Vec<(String, String)> {
    split_params(inner)
        .iter()
        .map(|p| {
            let (n, t) = p
                .split_once(':')
                .unwrap_or_else(|| panic!("Rust parameter without a type: '{p}'"));
            (
                n.trim().trim_start_matches("r#").to_string(),
                normalise_rust_type(t),
            )
        })
        .collect()
}

fn rust_signature(after_name: &str) -> Signature {
    // after_name: "(params) -> ret" or "(params)"
    let s = after_name.trim();
    assert!(s.starts_with('('), "expected '(' in '{s}'");
    let mut depth = 0;
    let mut end = 0;
    for (i, ch) in s.char_indices() {
        match ch {
            '(' => depth += 1,
            ')' => {
                depth -= 1;
                if depth == 0 {
                    end = i;
                    break;
                }
            }
            _ => {}
        }
    }
    let params = rust_params(&s[1..end]);
    let rest = s[end + 1..].trim();
    let ret = match rest.strip_prefix("->") {
        Some(r) => normalise_rust_type(r),
        None => "()".to_string(),
    };
    Signature { params, ret }
}

/// Parses asmesh-sys/src/lib.rs: `pub fn` in extern blocks, `pub type`,
/// `pub struct`, `pub const`.
pub fn parse_rust_sys(text: &str) -> Api {
    let mut api = Api::default();
    let text = strip_comments(text);
    let (text, struct_texts) = extract_rust_structs(&text);
    // Drop attributes.
    let mut clean = String::new();
    for line in text.lines() {
        let l = line.trim_start();
        if l.starts_with("#[") || l.starts_with("#![") {
            continue;
        }
        clean.push_str(line);
        clean.push('\n');
    }
    let flat = collapse(&clean);
    for stmt in flat.split(';') {
        let mut s = stmt.trim();
        // A statement may start with the tail of a block: cut to the item.
        for kw in ["pub fn ", "pub type ", "pub const ", "pub struct "] {
            if let Some(i) = s.find(kw) {
                s = &s[i..];
                break;
            }
        }
        if let Some(rest) = s.strip_prefix("pub fn ") {
            let open = rest.find('(').unwrap();
            api.functions
                .insert(rest[..open].trim().to_string(), rust_signature(&rest[open..]));
        } else if let Some(rest) = s.strip_prefix("pub type ") {
            let (name, value) = rest.split_once('=').unwrap();
            let value = value.trim();
            if let Some(inner) = value.strip_prefix("Option<").and_then(|v| v.strip_suffix('>')) {
                let inner = inner.trim().trim_end_matches(",").trim();
                let f = inner
                    .find("fn")
                    .unwrap_or_else(|| panic!("not a fn type: {value}"));
                api.fn_types
                    .insert(name.trim().to_string(), rust_signature(&inner[f + 2..]));
            } else {
                api.aliases
                    .insert(name.trim().to_string(), normalise_rust_type(value));
            }
        } else if let Some(rest) = s.strip_prefix("pub const ") {
            let (name, value) = rest.split_once('=').unwrap();
            let name = name.split(':').next().unwrap().trim().to_string();
            let v: i64 = value
                .trim()
                .parse()
                .unwrap_or_else(|_| panic!("constant {name} = {value}: not an integer"));
            api.constants.insert(name, v);
        } else if let Some(rest) = s.strip_prefix("pub struct ") {
            let name = rest
                .split(|c: char| c == '{' || c.is_whitespace())
                .next()
                .unwrap();
            api.opaque.push(name.to_string());
        }
    }
    for (name, inner) in struct_texts {
        let mut fields = Vec::new();
        for f in split_params(&collapse(&inner)) {
            let (n, t) = f
                .split_once(':')
                .unwrap_or_else(|| panic!("struct {name}: field without a type: '{f}'"));
            let n = n.trim().trim_start_matches("pub ").trim().to_string();
            let t = t.trim();
            let t = match t.strip_prefix('[').and_then(|a| a.strip_suffix(']')) {
                Some(arr) => {
                    let (elem, len) = arr.split_once(';').expect("array type without ';'");
                    format!(
                        "[{}; {}]",
                        normalise_rust_type(elem),
                        array_length(len, &api.constants)
                    )
                }
                None => normalise_rust_type(t),
            };
            fields.push((n, t));
        }
        api.structs.insert(name, fields);
    }
    api
}

/// Cuts every `pub struct T { pub a: .., }` with named fields (not the
/// opaque `_private` ones) out of `text`: (rest, [(T, field text)]).
fn extract_rust_structs(text: &str) -> (String, Vec<(String, String)>) {
    let mut rest = String::new();
    let mut found = Vec::new();
    let mut s = text;
    while let Some(start) = s.find("pub struct ") {
        let (before, from) = s.split_at(start);
        rest.push_str(before);
        // A struct with named fields: its '{' comes before any ';' (a tuple
        // or unit struct) and its body has no `_private` (an opaque handle).
        let fields = match (from.find('{'), from.find('}')) {
            (Some(o), Some(c)) => {
                let braced = match from.find(';') {
                    Some(semi) => o < semi,
                    None => true,
                };
                let opaque = from[o..c].contains("_private");
                if braced && !opaque {
                    Some((o, c))
                } else {
                    None
                }
            }
            _ => None,
        };
        match fields {
            Some((o, c)) => {
                let name = from["pub struct ".len()..o].trim().to_string();
                found.push((name, from[o + 1..c].to_string()));
                s = &from[c + 1..];
            }
            None => {
                rest.push_str(&from[.."pub struct ".len()]);
                s = &from["pub struct ".len()..];
            }
        }
    }
    rest.push_str(s);
    (rest, found)
}
