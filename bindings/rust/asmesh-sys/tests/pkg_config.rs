//! The .pc reader of build.rs.
#[path = "../pkg_config.rs"]
mod pkg_config;

use pkg_config::{find, search_dirs, PcFile};
use std::path::{Path, PathBuf};

/// The file CMake installs (cmake/asmesh.pc.in, configured).
const INSTALLED: &str = "prefix=${pcfiledir}/../..\n\
libdir=${prefix}/lib\n\
includedir=${prefix}/include\n\
\n\
Name: asmesh\n\
Description: Adaptive meshes\n\
Version: 0.1.0\n\
Libs: -L${libdir} -lasmesh\n\
Cflags: -I${includedir}\n";

#[test]
fn expands_pcfiledir_and_variables() {
    let pc = PcFile::parse(Path::new("/opt/asmesh/lib/pkgconfig/asmesh.pc"), INSTALLED).unwrap();
    assert_eq!(pc.fields["Version"], "0.1.0");
    assert_eq!(
        pc.lib_dirs(),
        vec![PathBuf::from("/opt/asmesh/lib/pkgconfig/../../lib")]
    );
    assert_eq!(
        pc.include_dirs(),
        vec![PathBuf::from("/opt/asmesh/lib/pkgconfig/../../include")]
    );
}

#[test]
fn separate_flags_comments_and_libdir_fallback() {
    let text = "# comment\nlibdir=/x/lib # trailing\nLibs: -L /y/lib -lasmesh\nCflags:\n";
    let pc = PcFile::parse(Path::new("a.pc"), text).unwrap();
    assert_eq!(pc.lib_dirs(), vec![PathBuf::from("/y/lib")]);
    let pc = PcFile::parse(
        Path::new("a.pc"),
        "libdir=/x/lib\nincludedir=/x/inc\nLibs: -lasmesh\n",
    )
    .unwrap();
    assert_eq!(pc.lib_dirs(), vec![PathBuf::from("/x/lib")]);
    assert_eq!(pc.include_dirs(), vec![PathBuf::from("/x/inc")]);
}

#[test]
fn errors_are_reported() {
    assert!(PcFile::parse(Path::new("a.pc"), "Libs: -L${nope}\n")
        .unwrap_err()
        .contains("nope"));
    assert!(PcFile::parse(Path::new("a.pc"), "a=${a}\n").is_err());
    assert!(PcFile::parse(Path::new("a.pc"), "just words\n")
        .unwrap_err()
        .contains("a.pc:1"));
}

#[test]
fn search_order() {
    let d = search_dirs(Some("/a:/b"), None, "x86_64-unknown-linux-gnu");
    assert_eq!(&d[..2], &[PathBuf::from("/a"), PathBuf::from("/b")]);
    assert!(d.contains(&PathBuf::from("/usr/lib/x86_64-linux-gnu/pkgconfig")));
    let d = search_dirs(None, Some("/only"), "x86_64-unknown-linux-gnu");
    assert_eq!(d, vec![PathBuf::from("/only")]);
}

#[test]
fn finds_a_file() {
    let dir = std::env::temp_dir().join(format!("asmesh-sys-pc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("asmesh.pc"), INSTALLED).unwrap();
    let found = find("asmesh", &[PathBuf::from("/nonexistent"), dir.clone()]).unwrap();
    let pc = PcFile::read(&found).unwrap();
    assert_eq!(pc.fields["Name"], "asmesh");
    std::fs::remove_dir_all(&dir).unwrap();
}
