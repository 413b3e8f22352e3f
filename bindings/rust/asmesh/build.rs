//! Passes the rpath found by asmesh-sys (links metadata DEP_ASMESH_RPATH) on
//! to this crate's tests and examples, so they run without LD_LIBRARY_PATH.
//! A program using the `asmesh` crate does the same in its own build.rs, with
//! `asmesh-sys` as a direct dependency so that it sees DEP_ASMESH_RPATH (see
//! the README).
fn main() {
    println!("cargo:rerun-if-env-changed=DEP_ASMESH_RPATH");
    if let Ok(dir) = std::env::var("DEP_ASMESH_RPATH") {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
    }
}
