//! Finds libasmesh for the linker, in this order:
//!
//! 1. `ASMESH_LIB_DIR` (the directory holding libasmesh.so), with
//!    `ASMESH_INCLUDE_DIR` (holding asmesh/asmesh.h) if the header is wanted;
//! 2. the pkg-config file `asmesh.pc`, looked up like pkg-config does
//!    (`PKG_CONFIG_PATH`, `PKG_CONFIG_LIBDIR`, system directories) and parsed
//!    here (no pkg-config crate, no pkg-config program);
//! 3. otherwise the linker's default paths, with a warning.
//!
//! It emits `cargo:rustc-link-search`, `cargo:rustc-link-lib=dylib=asmesh`, an
//! rpath for this crate's own tests (`cargo:rustc-link-arg`), and the links
//! metadata `DEP_ASMESH_LIB_DIR` / `DEP_ASMESH_INCLUDE` / `DEP_ASMESH_RPATH`
//! so that dependants' build scripts can emit the rpath for their own
//! binaries (cargo does not pass link args on to dependants). Set
//! `ASMESH_NO_RPATH=1` to leave the rpath out (e.g. for system packages).

#[path = "pkg_config.rs"]
mod pkg_config;

use std::env;
use std::path::{Path, PathBuf};

fn library_file_in(dir: &Path) -> Option<PathBuf> {
    ["libasmesh.so", "libasmesh.dylib", "asmesh.lib", "libasmesh.a"]
        .iter()
        .map(|f| dir.join(f))
        .find(|p| p.exists())
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=pkg_config.rs");
    for v in [
        "ASMESH_LIB_DIR",
        "ASMESH_INCLUDE_DIR",
        "ASMESH_NO_RPATH",
        "PKG_CONFIG_PATH",
        "PKG_CONFIG_LIBDIR",
    ] {
        println!("cargo:rerun-if-env-changed={v}");
    }

    let mut lib_dir: Option<PathBuf> = None;
    let mut include_dir: Option<PathBuf> = env::var_os("ASMESH_INCLUDE_DIR").map(PathBuf::from);

    if let Some(dir) = env::var_os("ASMESH_LIB_DIR") {
        let dir = PathBuf::from(dir);
        if library_file_in(&dir).is_none() {
            panic!(
                "asmesh-sys: ASMESH_LIB_DIR = {} holds no libasmesh (build the C library first, \
                 e.g. cmake --build build --target asmesh, and point ASMESH_LIB_DIR at its directory)",
                dir.display()
            );
        }
        lib_dir = Some(dir);
    } else {
        let target = env::var("TARGET").unwrap_or_default();
        let dirs = pkg_config::search_dirs(
            env::var("PKG_CONFIG_PATH").ok().as_deref(),
            env::var("PKG_CONFIG_LIBDIR").ok().as_deref(),
            &target,
        );
        if let Some(pc_path) = pkg_config::find("asmesh", &dirs) {
            println!("cargo:rerun-if-changed={}", pc_path.display());
            match pkg_config::PcFile::read(&pc_path) {
                Ok(pc) => {
                    lib_dir = pc
                        .lib_dirs()
                        .into_iter()
                        .find(|d| library_file_in(d).is_some())
                        .map(|d| d.canonicalize().unwrap_or(d));
                    if lib_dir.is_none() {
                        println!(
                            "cargo:warning=asmesh-sys: {} names no directory holding libasmesh; \
                             trying the linker's default paths",
                            pc_path.display()
                        );
                    }
                    if include_dir.is_none() {
                        include_dir = pc
                            .include_dirs()
                            .into_iter()
                            .find(|d| d.join("asmesh/asmesh.h").is_file());
                    }
                }
                Err(e) => println!("cargo:warning=asmesh-sys: cannot use {}: {e}", pc_path.display()),
            }
        } else {
            println!(
                "cargo:warning=asmesh-sys: neither ASMESH_LIB_DIR nor asmesh.pc found; \
                 linking -lasmesh from the linker's default paths"
            );
        }
    }

    if let Some(dir) = &lib_dir {
        println!("cargo:rustc-link-search=native={}", dir.display());
        println!("cargo:lib_dir={}", dir.display());
        if env::var_os("ASMESH_NO_RPATH").is_none() {
            println!("cargo:rpath={}", dir.display());
            println!("cargo:rustc-link-arg=-Wl,-rpath,{}", dir.display());
        }
    }
    if let Some(dir) = &include_dir {
        println!("cargo:include={}", dir.display());
    }
    println!("cargo:rustc-link-lib=dylib=asmesh");
}
