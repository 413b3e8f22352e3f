//! A small reader of pkg-config `.pc` files (no pkg-config crate, no
//! pkg-config program): variables `name=value` with `${var}` expansion
//! (`${pcfiledir}` is the file's directory), fields `Name: value`, and the
//! `-L`/`-I` directories of `Libs:`/`Cflags:`. Shared by build.rs and the
//! test tests/pkg_config.rs.
#![allow(dead_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

#[derive(Debug, Default)]
pub struct PcFile {
    pub path: PathBuf,
    pub variables: HashMap<String, String>,
    pub fields: HashMap<String, String>,
}

impl PcFile {
    /// Parses `text`, the contents of the file at `path`.
    pub fn parse(path: &Path, text: &str) -> Result<PcFile, String> {
        let mut pc = PcFile {
            path: path.to_path_buf(),
            ..PcFile::default()
        };
        let dir = path
            .parent()
            .unwrap_or(Path::new("."))
            .to_string_lossy()
            .into_owned();
        pc.variables.insert("pcfiledir".to_string(), dir);
        // Lines may be continued with a trailing backslash.
        let joined = text.replace("\\\n", " ");
        for (lineno, raw) in joined.lines().enumerate() {
            let line = match raw.find('#') {
                Some(i) => &raw[..i],
                None => raw,
            }
            .trim();
            if line.is_empty() {
                continue;
            }
            let eq = line.find('=');
            let colon = line.find(':');
            let is_variable = match (eq, colon) {
                (Some(e), Some(c)) => e < c,
                (Some(_), None) => true,
                _ => false,
            };
            if is_variable {
                let e = eq.unwrap();
                let name = line[..e].trim().to_string();
                let value = pc.expand(line[e + 1..].trim(), 0)?;
                pc.variables.insert(name, value);
            } else if let Some(c) = colon {
                let name = line[..c].trim().to_string();
                let value = pc.expand(line[c + 1..].trim(), 0)?;
                pc.fields.insert(name, value);
            } else {
                return Err(format!(
                    "{}:{}: neither a variable nor a field",
                    path.display(),
                    lineno + 1
                ));
            }
        }
        Ok(pc)
    }

    pub fn read(path: &Path) -> Result<PcFile, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {}", path.display(), e))?;
        PcFile::parse(path, &text)
    }

    fn expand(&self, value: &str, depth: usize) -> Result<String, String> {
        if depth > 32 {
            return Err(format!("{}: variables nest too deeply", self.path.display()));
        }
        let mut out = String::new();
        let mut rest = value;
        while let Some(start) = rest.find("${") {
            out.push_str(&rest[..start]);
            let after = &rest[start + 2..];
            let end = after
                .find('}')
                .ok_or_else(|| format!("{}: unterminated ${{ in '{}'", self.path.display(), value))?;
            let name = &after[..end];
            let v = self
                .variables
                .get(name)
                .ok_or_else(|| format!("{}: undefined variable '{}'", self.path.display(), name))?;
            out.push_str(&self.expand(v, depth + 1)?);
            rest = &after[end + 1..];
        }
        out.push_str(rest);
        Ok(out)
    }

    /// Directories of the `-L` flags of `Libs:`, else the `libdir` variable.
    pub fn lib_dirs(&self) -> Vec<PathBuf> {
        let mut dirs = flag_values(self.fields.get("Libs").map(String::as_str).unwrap_or(""), "-L");
        if dirs.is_empty() {
            if let Some(d) = self.variables.get("libdir") {
                dirs.push(PathBuf::from(d));
            }
        }
        dirs
    }

    /// Directories of the `-I` flags of `Cflags:`, else the `includedir` variable.
    pub fn include_dirs(&self) -> Vec<PathBuf> {
        let mut dirs = flag_values(self.fields.get("Cflags").map(String::as_str).unwrap_or(""), "-I");
        if dirs.is_empty() {
            if let Some(d) = self.variables.get("includedir") {
                dirs.push(PathBuf::from(d));
            }
        }
        dirs
    }
}

fn flag_values(flags: &str, prefix: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut words = flags.split_whitespace();
    while let Some(w) = words.next() {
        if w == prefix {
            if let Some(v) = words.next() {
                out.push(PathBuf::from(v));
            }
        } else if let Some(v) = w.strip_prefix(prefix) {
            out.push(PathBuf::from(v));
        }
    }
    out
}

/// Where pkg-config itself would look: `PKG_CONFIG_PATH`, then
/// `PKG_CONFIG_LIBDIR` if set, else the usual system directories.
pub fn search_dirs(
    pkg_config_path: Option<&str>,
    pkg_config_libdir: Option<&str>,
    target: &str,
) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = Vec::new();
    let split = |s: &str| -> Vec<PathBuf> {
        std::env::split_paths(s)
            .filter(|p| !p.as_os_str().is_empty())
            .collect()
    };
    if let Some(p) = pkg_config_path {
        dirs.extend(split(p));
    }
    if let Some(p) = pkg_config_libdir {
        dirs.extend(split(p));
        return dirs;
    }
    // x86_64-unknown-linux-gnu -> x86_64-linux-gnu (Debian multiarch)
    let parts: Vec<&str> = target.split('-').collect();
    let multiarch = if parts.len() >= 4 {
        format!("{}-{}-{}", parts[0], parts[2], parts[3])
    } else {
        target.to_string()
    };
    for prefix in ["/usr/local", "/usr"] {
        dirs.push(PathBuf::from(format!("{prefix}/lib/{multiarch}/pkgconfig")));
        dirs.push(PathBuf::from(format!("{prefix}/lib64/pkgconfig")));
        dirs.push(PathBuf::from(format!("{prefix}/lib/pkgconfig")));
        dirs.push(PathBuf::from(format!("{prefix}/share/pkgconfig")));
    }
    dirs
}

/// The first `name.pc` in `dirs`.
pub fn find(name: &str, dirs: &[PathBuf]) -> Option<PathBuf> {
    dirs.iter()
        .map(|d| d.join(format!("{name}.pc")))
        .find(|p| p.is_file())
}
