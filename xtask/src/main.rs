//! Project tasks, run as `cargo xtask <task>`:
//!
//! - `bundle`: build the release library and write `target/fmu/suspension.fmu`;
//! - `model-description`: rewrite `modelDescription.xml` from the variable table;
//! - `paper`: bundle, then the whole paper pipeline through the FMU into
//!   `target/paper` (report, dataset, model);
//! - `screenshot`: `docs/viewer-*.png`, each tab of the paper recording in
//!   the web viewer, in headless Chromium;
//! - `test`: format and lint checks, bundle, then every test: Rust
//!   (`cargo test`) and the Python clients in `tests/python` (fmpy,
//!   libcosimpy, ecospy) from the `.venv` that `.ci/setup` makes.

#![forbid(unsafe_code)]

use std::io::Write;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use suspension::fmi2::{Model, description};

type Fmu = suspension::Exported;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
}

fn run(cmd: &mut Command) -> Result<(), String> {
    let status = cmd
        .current_dir(root())
        .status()
        .map_err(|e| format!("cannot start {cmd:?}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{cmd:?} failed ({status})"))
    }
}

/// A program of the `.venv` that `.ci/setup` makes.
fn venv(tool: &str) -> Result<PathBuf, String> {
    let path = root().join(".venv/bin").join(tool);
    if path.exists() {
        Ok(path)
    } else {
        Err(format!(
            "{} is missing: run `bash .ci/setup` first",
            path.display()
        ))
    }
}

fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

/// The committed model description must be what the code generates.
fn check_model_description() -> Result<String, String> {
    let generated = description::model_description::<Fmu>();
    let path = root().join("modelDescription.xml");
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != generated {
        return Err(format!(
            "{} is out of date with the variable table: run `cargo xtask model-description`",
            path.display()
        ));
    }
    Ok(generated)
}

fn bundle() -> Result<PathBuf, String> {
    let xml = check_model_description()?;
    run(cargo().args(["build", "--release", "--package", "suspension-fmu", "--lib"]))?;
    let id = Fmu::INFO.model_identifier;
    let library = target_dir().join("release").join("libsuspension.so");
    let binary = std::fs::read(&library).map_err(|e| format!("{}: {e}", library.display()))?;
    let out_dir = target_dir().join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let fmu = out_dir.join(format!("{id}.fmu"));
    // Written beside and renamed, so a failed bundle never looks complete;
    // the partial file goes when `partial` drops.
    let partial = tempfile::Builder::new()
        .prefix(&format!(".{id}.fmu."))
        .suffix(".partial")
        .permissions(std::fs::Permissions::from_mode(0o666))
        .tempfile_in(&out_dir)
        .map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let html = description::documentation_html::<Fmu>();
    let write = || -> zip::result::ZipResult<()> {
        let mut zip = zip::ZipWriter::new(partial.as_file());
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        let entries: [(String, &[u8]); 3] = [
            ("modelDescription.xml".into(), xml.as_bytes()),
            (format!("binaries/linux64/{id}.so"), &binary),
            ("documentation/index.html".into(), html.as_bytes()),
        ];
        for (name, bytes) in entries {
            zip.start_file(name, options)?;
            zip.write_all(bytes)?;
        }
        zip.finish()?.sync_all()?;
        Ok(())
    };
    write().map_err(|e| format!("writing {}: {e}", partial.path().display()))?;
    partial
        .persist(&fmu)
        .map_err(|e| format!("{}: {e}", fmu.display()))?;
    Ok(fmu)
}

/// The paper pipeline through the bundled FMU, into `out`, by the
/// `diagnostics` binary of `profile` ("release" or "debug").
fn paper(fmu: &Path, out: &Path, profile: &str) -> Result<(), String> {
    let mut build = cargo();
    if profile == "release" {
        build.args(["build", "--release", "--package", "diagnostics"]);
    } else {
        // Every target of the workspace, so that the dev-dependencies'
        // features unify as in `cargo test` and its builds are reused; the
        // viewer comes with it. Without `--all-targets`, serde and rerun's
        // tree were built a second time (90 s in CI).
        build.args(["build", "--workspace", "--all-targets"]);
    }
    run(&mut build)?;
    run(Command::new(target_dir().join(profile).join("diagnostics"))
        .arg("paper")
        .arg("--fmu")
        .arg(fmu)
        .arg("--out")
        .arg(out))
}

/// `docs/viewer-*.png`: each tab of the paper recording's layout in the web
/// viewer, in headless Chromium (Debian's, from `.ci/setup`), from one
/// recording per tab laid out with that tab alone.
fn screenshot() -> Result<(), String> {
    let fmu = bundle()?;
    let recordings = target_dir().join("screenshots");
    run(cargo()
        .args([
            "run",
            "--release",
            "--package",
            "diagnostics",
            "--example",
            "tab_recordings",
            "--",
        ])
        .arg(&fmu)
        .arg(&recordings))?;
    run(cargo().args(["build", "--release", "--package", "viewer"]))?;
    run(Command::new(venv("python")?)
        .arg("tests/python/screenshots.py")
        .arg(target_dir().join("release/viewer"))
        .arg(&recordings)
        .arg(root().join("docs")))
}

fn test() -> Result<(), String> {
    run(cargo().args(["fmt", "--all", "--check"]))?;
    run(cargo().args([
        "clippy",
        "--workspace",
        "--all-targets",
        "--quiet",
        "--",
        "-D",
        "warnings",
    ]))?;
    let fmu = bundle()?;
    run(cargo()
        .args(["test", "--workspace"])
        .env("SUSPENSION_FMU", &fmu))?;
    let python = venv("python")?;
    // The debug build the tests made: a release build of rerun would cost
    // CI another ten minutes.
    let paper_dir = target_dir().join("paper-test");
    paper(&fmu, &paper_dir, "debug")?;
    run(Command::new(python)
        .args(["-m", "pytest", "-q", "tests/python"])
        .env("SUSPENSION_FMU", &fmu)
        .env("PAPER_DIR", &paper_dir)
        .env("DIAGNOSTICS", target_dir().join("debug/diagnostics"))
        .env("VIEWER", target_dir().join("debug/viewer")))
}

fn main() -> ExitCode {
    let task = std::env::args().nth(1).unwrap_or_default();
    let result = match task.as_str() {
        "bundle" => bundle().map(|fmu| println!("wrote {}", fmu.display())),
        "model-description" => {
            let path = root().join("modelDescription.xml");
            std::fs::write(&path, description::model_description::<Fmu>())
                .map(|()| println!("wrote {}", path.display()))
                .map_err(|e| format!("{}: {e}", path.display()))
        }
        "paper" => bundle().and_then(|fmu| paper(&fmu, &target_dir().join("paper"), "release")),
        "screenshot" => screenshot(),
        "test" => test(),
        _ => Err(
            "usage: cargo xtask <bundle | model-description | paper | screenshot | test>".into(),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
