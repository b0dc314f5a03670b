//! The platforms every FMU carries a binary for, and how each is built
//! from a Linux x86-64 machine: Linux x86-64 natively, Windows x86-64 with
//! mingw-w64, Linux ARM64 with Debian's aarch64 cross gcc. Elsewhere (a
//! Mac, say) the machine's own platform is built, and the others where
//! their toolchains are.
//!
//! FMI 2.0 names six `binaries/` folders (win32, win64, linux32, linux64,
//! darwin32, darwin64), none of them ARM. fmpy and FMI Library look in
//! `linux64` on an ARM Linux machine too, so one folder cannot hold both
//! architectures. The ARM64 library goes in `aarch64-linux`, FMI 3.0's
//! name for that platform, in both versions.

use std::path::{Path, PathBuf};
use std::process::Command;

/// A platform an FMU carries a binary for.
pub struct Platform {
    /// Rust's target triple; none for this machine's own.
    pub triple: Option<&'static str>,
    /// The folder of `binaries/` in FMI 2.0 and in FMI 3.0.
    pub fmi2: &'static str,
    pub fmi3: &'static str,
    /// What the folder holds, for the FMU's documentation.
    pub name: &'static str,
    /// The shared library's extension.
    pub extension: &'static str,
    /// The C compiler that links the library, and the Debian packages that
    /// bring it.
    pub cc: &'static str,
    pub packages: &'static str,
}

/// This machine's own platform, which every bundle carries. On a Mac,
/// `cargo xtask bundle` builds the FMUs for that Mac.
const HOST: Platform = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
    Platform {
        triple: None,
        fmi2: "linux64",
        fmi3: "x86_64-linux",
        name: "Linux x86-64",
        extension: "so",
        cc: "cc",
        packages: "gcc",
    }
} else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
    Platform {
        name: "Linux ARM64",
        ..ARM64
    }
} else if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
    Platform {
        triple: None,
        fmi2: "aarch64-darwin",
        fmi3: "aarch64-darwin",
        name: "macOS ARM64",
        extension: "dylib",
        cc: "cc",
        packages: "Xcode's command line tools",
    }
} else if cfg!(all(target_os = "macos", target_arch = "x86_64")) {
    Platform {
        triple: None,
        fmi2: "darwin64",
        fmi3: "x86_64-darwin",
        name: "macOS x86-64",
        extension: "dylib",
        cc: "cc",
        packages: "Xcode's command line tools",
    }
} else {
    panic!("no FMI platform is known for this machine")
};

const WINDOWS: Platform = Platform {
    triple: Some("x86_64-pc-windows-gnu"),
    fmi2: "win64",
    fmi3: "x86_64-windows",
    name: "Windows x86-64",
    extension: "dll",
    cc: "x86_64-w64-mingw32-gcc",
    packages: "gcc-mingw-w64-x86-64",
};

const ARM64: Platform = Platform {
    triple: Some("aarch64-unknown-linux-gnu"),
    fmi2: "aarch64-linux",
    fmi3: "aarch64-linux",
    name: "Linux ARM64",
    extension: "so",
    cc: "aarch64-linux-gnu-gcc",
    packages: "gcc-aarch64-linux-gnu libc6-dev-arm64-cross",
};

/// The platforms a bundle builds: this machine's, then Windows x86-64 and
/// Linux ARM64 unless this machine is one of them.
pub fn all() -> Vec<Platform> {
    let cross = [WINDOWS, ARM64].into_iter().filter(|p| p.fmi3 != HOST.fmi3);
    std::iter::once(HOST).chain(cross).collect()
}

/// A platform this machine can build, with the environment of its cargo
/// build.
pub struct Buildable {
    pub platform: Platform,
    pub env: Vec<(String, String)>,
}

/// The platforms this machine can build, each with its build environment,
/// probed once for a whole bundle. A platform whose toolchain is missing is
/// skipped with one line naming what to install; in CI (`CI` set) that is
/// an error, since there every platform is built.
pub fn buildable() -> Result<Vec<Buildable>, String> {
    let mut found = Vec::new();
    for platform in all() {
        match platform.missing() {
            Some(missing) if std::env::var_os("CI").is_some() => return Err(missing),
            Some(missing) => println!("xtask: {missing}"),
            None => {
                let env = platform.build_env()?;
                found.push(Buildable { platform, env });
            }
        }
    }
    Ok(found)
}

/// The ARM64 sysroot of Debian's libc6-dev-arm64-cross.
const ARM64_SYSROOT: &str = "/usr/aarch64-linux-gnu";

impl Platform {
    /// The shared library's file name for a crate whose library is `lib`.
    pub fn library(&self, lib: &str) -> String {
        match self.is_windows() {
            true => format!("{lib}.dll"),
            false => format!("lib{lib}.{}", self.extension),
        }
    }

    fn is_windows(&self) -> bool {
        self.extension == "dll"
    }

    /// The folder of `binaries/` for FMI `version` (2 or 3).
    pub fn folder(&self, version: u8) -> &'static str {
        if version == 2 { self.fmi2 } else { self.fmi3 }
    }

    /// Where a release build in `build_dir` leaves the library `lib`.
    pub fn built(&self, build_dir: &Path, lib: &str) -> PathBuf {
        let dir = match self.triple {
            Some(triple) => build_dir.join(triple).join("release"),
            None => build_dir.join("release"),
        };
        dir.join(self.library(lib))
    }

    /// What is missing to build for this platform, as one line naming what
    /// to install; none when it can be built.
    fn missing(&self) -> Option<String> {
        let triple = self.triple?;
        let sysroot = Command::new("rustc")
            .args(["--print", "sysroot"])
            .output()
            .ok()
            .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
        let std_there =
            sysroot.is_some_and(|root| root.join("lib/rustlib").join(triple).join("lib").is_dir());
        let cc_there = Command::new(self.cc).arg("--version").output().is_ok();
        let libc_there = self.is_windows() || Path::new(ARM64_SYSROOT).join("include").is_dir();
        (!(std_there && cc_there && libc_there)).then(|| {
            format!(
                "{} ({}) is not built: install it with `rustup target add {triple}` and Debian's {}",
                self.name, self.fmi2, self.packages
            )
        })
    }

    /// The environment of a cargo build for this platform: its linker, and
    /// the headers fmi-sys's bindgen needs to parse for it.
    fn build_env(&self) -> Result<Vec<(String, String)>, String> {
        let Some(triple) = self.triple else {
            return Ok(Vec::new());
        };
        let upper = triple.to_uppercase().replace('-', "_");
        let lower = triple.replace('-', "_");
        let clang_args = if self.is_windows() {
            // Else clang misses mingw's own gcc headers (mm_malloc.h).
            let include = Command::new(self.cc)
                .arg("-print-file-name=include")
                .output()
                .map_err(|e| format!("{}: {e}", self.cc))?;
            format!("-I{}", String::from_utf8_lossy(&include.stdout).trim())
        } else {
            format!("--sysroot={ARM64_SYSROOT}")
        };
        Ok(vec![
            (format!("CARGO_TARGET_{upper}_LINKER"), self.cc.to_string()),
            (format!("BINDGEN_EXTRA_CLANG_ARGS_{lower}"), clang_args),
        ])
    }
}
