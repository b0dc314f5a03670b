//! Where the tests find the bundled FMU.

#![forbid(unsafe_code)]

use std::path::PathBuf;

/// `$SUSPENSION_FMU`, or the workspace's `target/fmu/suspension.fmu`.
pub fn fmu_path() -> PathBuf {
    let path = std::env::var_os("SUSPENSION_FMU")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target/fmu/suspension.fmu")
        });
    assert!(
        path.exists(),
        "{} is missing: run `cargo xtask bundle` first",
        path.display()
    );
    path
}
