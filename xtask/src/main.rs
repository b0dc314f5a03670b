//! Project tasks, run as `cargo xtask <task>`:
//!
//! - `bundle`: build the release libraries for every platform that can be
//!   built here (see `platforms.rs`) and write the FMUs to `target/fmu`:
//!   `suspension.fmu` (the car), `road.fmu`, `controller.fmu`;
//!   then the systems of `systems/` with them as SSP archives to
//!   `target/systems`;
//! - `model-description`: rewrite the car's `modelDescription.xml` from its
//!   variable table;
//! - `paper`: bundle, then the whole paper pipeline through the FMU into
//!   `target/paper` (report, dataset, model);
//! - `toolchain`: bundle, then the tool-chain study of `systems/` into
//!   `target/toolchain` (the paper model first, if `target/paper` has none);
//! - `screenshot`: `docs/viewer-*.png`, each tab of the paper, field and
//!   tool-chain recordings in the web viewer, in headless Chromium, and
//!   `docs/screenshots.json`, what they show;
//! - `book`: the book of `docs/` into `target/book`, its links checked;
//! - `figures`: `docs/figures.md`, every figure the book gives, from the
//!   runs' reports and the benchmarks' `target/figures/*.json` (see
//!   `figures.rs`);
//! - `time-library`: the library's tests from no build artifacts, timed
//!   into `target/figures/library-tests.json`;
//! - `layout`: every crate's import circles and its functions over 80
//!   lines (see `layout.rs`);
//! - `test`: format and lint checks, bundle, then every test: Rust
//!   (`cargo test`) and the Python clients in `tests/python` (fmpy,
//!   libcosimpy, ecospy) from the `.venv` that `.ci/setup` makes; each
//!   step's time into `target/figures/tests.json`.

#![forbid(unsafe_code)]

mod figures;
mod layout;
mod platforms;

use std::io::Write;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use fmu_export::fmi2::description;
use fmu_export::{Model, fmi3};

type Car = suspension::suspension::Suspension;

/// An FMU the workspace builds: its package, the feature that exports its
/// C symbols, and the description and documentation its variable table
/// makes.
struct Package {
    name: &'static str,
    /// The crate's library name (`suspension` builds `libsuspension.so`
    /// and `suspension.dll`).
    lib: &'static str,
    identifier: &'static str,
    /// The archive's file name in `target/fmu`.
    file: String,
    feature: &'static str,
    /// The FMI version, 2 or 3, which names the `binaries/` folders.
    version: u8,
    description: fn() -> Result<String, String>,
    /// The documentation, given the folders of `binaries/` and what each
    /// holds.
    documentation: fn(&[(&str, &str)]) -> String,
    /// The environment variable that writes the description's token into
    /// the library, and the token.
    token: (&'static str, fn() -> &'static str),
}

impl Package {
    /// The FMI 2.0 FMU of model `M`.
    fn of<M: Model>(name: &'static str, lib: &'static str) -> Package {
        Package {
            name,
            lib,
            identifier: M::INFO.model_identifier,
            file: format!("{}.fmu", M::INFO.model_identifier),
            feature: "export",
            version: 2,
            description: description::model_description::<M>,
            documentation: description::documentation_html::<M>,
            token: ("FMU_GUID", description::guid::<M>),
        }
    }

    /// The FMI 3.0 FMU of model `M`, `<identifier>-fmi3.fmu`.
    fn fmi3<M: Model>(name: &'static str, lib: &'static str) -> Package {
        Package {
            file: format!("{}-fmi3.fmu", M::INFO.model_identifier),
            feature: "export-fmi3",
            version: 3,
            description: fmi3::description::model_description::<M>,
            documentation: fmi3::description::documentation_html::<M>,
            token: (
                "FMU_INSTANTIATION_TOKEN",
                fmi3::description::instantiation_token::<M>,
            ),
            ..Package::of::<M>(name, lib)
        }
    }
}

fn packages() -> [Package; 4] {
    [
        Package::of::<Car>("suspension-fmu", "suspension"),
        Package::fmi3::<Car>("suspension-fmu", "suspension"),
        Package::of::<road::fmu::RoadFmu>("road-fmu", "road"),
        Package::of::<controller::fmu::Controller>("controller-fmu", "controller"),
    ]
}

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
    let generated = description::model_description::<Car>()?;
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

/// Builds every FMU and the SSP archives of `systems/`; returns the car's
/// path.
fn bundle() -> Result<PathBuf, String> {
    check_model_description()?;
    let platforms = platforms::buildable()?;
    let mut car = None;
    for package in packages() {
        let fmu = bundle_one(&package, &platforms)?;
        car.get_or_insert(fmu);
    }
    let car = car.expect("the car is the first package");
    bundle_systems(car.parent().expect("the FMUs have a folder"))?;
    Ok(car)
}

/// Builds one FMU's release library for each of `platforms` (those this
/// machine can build, with their build environments), with its C symbols,
/// and zips them with its model description and documentation into
/// `target/fmu/<id>.fmu`.
///
/// Each FMU builds in a target directory of its own: a cdylib's file name
/// carries no hash of its features, so the car's build (which links the
/// road without its symbols) and the road's would overwrite each other's
/// library and rebuild it on every bundle.
fn bundle_one(package: &Package, platforms: &[platforms::Buildable]) -> Result<PathBuf, String> {
    let xml = (package.description)().map_err(|e| format!("{}: {e}", package.file))?;
    let build_dir = target_dir()
        .join("fmu-build")
        .join(package.file.trim_end_matches(".fmu"));
    let id = package.identifier;
    let mut binaries = Vec::new();
    let mut carried = Vec::new();
    for platforms::Buildable { platform, env } in platforms {
        let library = build_library(package, platform, env, &build_dir)?;
        let folder = platform.folder(package.version);
        binaries.push((
            format!("binaries/{folder}/{id}.{}", platform.extension),
            library,
        ));
        carried.push((folder, platform.name));
    }
    let html = (package.documentation)(&carried);
    let mut entries: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
    entries.extend(
        binaries
            .iter()
            .map(|(name, bytes)| (name.clone(), bytes.as_slice())),
    );
    entries.push(("documentation/index.html".into(), html.as_bytes()));
    let fmu = target_dir().join("fmu").join(&package.file);
    write_zip(&fmu, &entries)?;
    Ok(fmu)
}

/// The release library of `package` for `platform`, built in `build_dir`
/// with the platform's build environment `env`.
fn build_library(
    package: &Package,
    platform: &platforms::Platform,
    env: &[(String, String)],
    build_dir: &Path,
) -> Result<Vec<u8>, String> {
    let mut build = cargo();
    build.args(["build", "--release", "--package", package.name, "--lib"]);
    build.args(["--features", package.feature, "--target-dir"]);
    build.arg(build_dir);
    if let Some(triple) = platform.triple {
        build.args(["--target", triple]);
    }
    build.envs(env.iter().cloned());
    run(build.env(package.token.0, (package.token.1)()))?;
    let library = platform.built(build_dir, package.lib);
    std::fs::read(&library).map_err(|e| format!("{}: {e}", library.display()))
}

/// The SSP archives of `systems/`: each `SystemStructure.ssd` with the FMUs
/// it names, from `fmus`, under `resources/`, into `target/systems`.
fn bundle_systems(fmus: &Path) -> Result<Vec<PathBuf>, String> {
    let mut written = Vec::new();
    let systems = root().join("systems");
    let mut names: Vec<_> = std::fs::read_dir(&systems)
        .map_err(|e| format!("{}: {e}", systems.display()))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| path.join("SystemStructure.ssd").is_file())
        .collect();
    names.sort();
    for dir in names {
        let ssd_path = dir.join("SystemStructure.ssd");
        let ssd = std::fs::read_to_string(&ssd_path)
            .map_err(|e| format!("{}: {e}", ssd_path.display()))?;
        let mut entries = vec![("SystemStructure.ssd".to_string(), ssd.clone().into_bytes())];
        for source in component_sources(&ssd).map_err(|e| format!("{}: {e}", ssd_path.display()))? {
            let file = source.strip_prefix("resources/").ok_or_else(|| {
                format!("{}: {source} is not under resources/", ssd_path.display())
            })?;
            let fmu = fmus.join(file);
            let bytes = std::fs::read(&fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
            if !entries.iter().any(|(name, _)| *name == source) {
                entries.push((source, bytes));
            }
        }
        let name = dir
            .file_name()
            .expect("a folder has a name")
            .to_string_lossy();
        let out = target_dir().join("systems").join(format!("{name}.ssp"));
        let borrowed: Vec<(String, &[u8])> = entries
            .iter()
            .map(|(n, b)| (n.clone(), b.as_slice()))
            .collect();
        write_zip(&out, &borrowed)?;
        written.push(out);
    }
    Ok(written)
}

/// The `source` attributes of an SSD's components.
fn component_sources(ssd: &str) -> Result<Vec<String>, String> {
    const SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
    let doc = roxmltree::Document::parse(ssd).map_err(|e| format!("not well-formed XML: {e}"))?;
    doc.descendants()
        .filter(|n| n.has_tag_name((SSD, "Component")))
        .map(|c| {
            c.attribute("source")
                .map(str::to_string)
                .ok_or_else(|| "a component has no source".to_string())
        })
        .collect()
}

/// Writes a zip archive of `entries` to `path` (by [`write_file`]). An
/// archive already there with the same bytes is left alone, so that a
/// second bundle touches nothing.
fn write_zip(path: &Path, entries: &[(String, &[u8])]) -> Result<(), String> {
    let mut archive = std::io::Cursor::new(Vec::new());
    let mut zip = zip::ZipWriter::new(&mut archive);
    // A fixed time stamp (zip's 1980 epoch), so that the same files make
    // the same bytes whenever they are zipped.
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .and_then(|()| Ok(zip.write_all(bytes)?))
            .map_err(|e| format!("zipping {name} for {}: {e}", path.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("zipping {}: {e}", path.display()))?;
    let archive = archive.into_inner();
    if std::fs::read(path).is_ok_and(|old| old == archive) {
        return Ok(());
    }
    write_file(path, &archive)
}

/// Writes `bytes` to `path`: beside it first, then renamed, so that a
/// failed write never looks complete (the partial file goes when it drops).
fn write_file(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let dir = path.parent().expect("a file has a folder");
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let file_name = path
        .file_name()
        .expect("a file has a name")
        .to_string_lossy();
    let mut partial = tempfile::Builder::new()
        .prefix(&format!(".{file_name}."))
        .suffix(".partial")
        .permissions(std::fs::Permissions::from_mode(0o666))
        .tempfile_in(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?;
    partial
        .write_all(bytes)
        .and_then(|()| partial.as_file().sync_all())
        .map_err(|e| format!("writing {}: {e}", partial.path().display()))?;
    partial
        .persist(path)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(())
}

/// The paper pipeline through the bundled FMU, into `out`, by the
/// `diagnostics` binary of `profile` ("release" or "debug").
fn paper(fmu: &Path, out: &Path, profile: &str) -> Result<(), String> {
    let mut build = cargo();
    if profile == "release" {
        build.args(["build", "--release", "--package", "diagnostics-cli"]);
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

/// The tool-chain study into `target/toolchain`: both systems of
/// `systems/`, judged by the paper model of `target/paper` (made first if
/// it is not there).
fn toolchain() -> Result<(), String> {
    let fmu = bundle()?;
    let paper_dir = target_dir().join("paper");
    let model = paper_dir.join("model.json");
    if !model.exists() {
        paper(&fmu, &paper_dir, "release")?;
    }
    run(cargo().args(["build", "--release", "--package", "diagnostics-cli"]))?;
    let systems = target_dir().join("systems");
    run(Command::new(target_dir().join("release/diagnostics"))
        .arg("toolchain")
        .arg("--passive")
        .arg(systems.join("passive.ssp"))
        .arg("--closed-loop")
        .arg(systems.join("closed-loop.ssp"))
        .arg("--model")
        .arg(&model)
        .arg("--out")
        .arg(target_dir().join("toolchain")))
}

/// The field study into `target/field`: the field model trained and
/// evaluated through the bundled car.
fn field() -> Result<(), String> {
    let fmu = bundle()?;
    run(cargo().args(["build", "--release", "--package", "diagnostics-cli"]))?;
    run(Command::new(target_dir().join("release/diagnostics"))
        .arg("field")
        .arg("--fmu")
        .arg(&fmu)
        .arg("--out")
        .arg(target_dir().join("field")))
}

/// `docs/viewer-*.png` and `docs/screenshots.json`: each tab of the paper,
/// field and tool-chain recordings' layouts in the web viewer, in headless
/// Chromium (Debian's, from `.ci/setup`), from one recording per tab laid
/// out with that tab alone; the field study on the tests' small plan.
fn screenshot() -> Result<(), String> {
    let fmu = bundle()?;
    let recordings = target_dir().join("screenshots");
    run(cargo()
        .args([
            "run",
            "--release",
            "--package",
            "diagnostics-rerun",
            "--example",
            "tab_recordings",
            "--",
        ])
        .arg(&fmu)
        .arg(target_dir().join("systems"))
        .arg(root().join("tests/data/field-small.toml"))
        .arg(&recordings))?;
    run(cargo().args(["build", "--release", "--package", "viewer"]))?;
    run(Command::new(venv("python")?)
        .arg("tests/python/screenshots.py")
        .arg(target_dir().join("release/viewer"))
        .arg(&recordings)
        .arg(root().join("docs")))
}

/// The root file of each crate of the workspace: `src/lib.rs`,
/// `src/main.rs` or `lib.rs` in each folder (or folder of `fmu/`) that holds
/// a `Cargo.toml`.
fn crate_roots() -> Vec<PathBuf> {
    let mut roots = Vec::new();
    for parent in [root(), root().join("fmu")] {
        let Ok(entries) = std::fs::read_dir(&parent) else {
            continue;
        };
        let mut dirs: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
        dirs.sort();
        for dir in dirs.iter().filter(|d| d.join("Cargo.toml").exists()) {
            for file in ["src/lib.rs", "src/main.rs", "lib.rs"] {
                if dir.join(file).exists() {
                    roots.push(dir.join(file));
                }
            }
        }
    }
    roots
}

/// Every crate's import circles and its functions over 80 lines outside
/// tests, and with `--edges` every import between modules; an error if any
/// crate has a circle.
fn layout(edges: bool) -> Result<(), String> {
    let mut circles = 0;
    for file in crate_roots() {
        let graph = layout::graph(&file)?;
        let shown = file
            .strip_prefix(root())
            .unwrap_or(&file)
            .display()
            .to_string();
        for (from, tos) in graph.edges.iter().filter(|_| edges) {
            for to in tos {
                println!("{shown}: {} -> {}", from.join("::"), to.join("::"));
            }
        }
        for c in layout::circles(&graph) {
            println!("{shown}: circle {c}");
            circles += 1;
        }
        for f in layout::long_functions(&graph, 80)? {
            println!(
                "long function {}",
                f.strip_prefix(&format!("{}/", root().display()))
                    .unwrap_or(&f)
            );
        }
    }
    match circles {
        0 => Ok(()),
        n => Err(format!("{n} import circles")),
    }
}

/// The book of `docs/` into `target/book` by mdBook, with
/// mdbook-linkcheck as a second backend: a link to a missing page, file or
/// heading fails the build. Both are installed by `.ci/setup`.
fn book() -> Result<(), String> {
    let mdbook = tool("mdbook")?;
    run(Command::new(mdbook)
        .arg("build")
        .arg(root().join("docs"))
        .env("PATH", tool_path()))
}

/// `~/.cargo/bin`, where `cargo install` puts a tool, before `PATH`.
fn tool_path() -> std::ffi::OsString {
    let home = std::env::var_os("HOME")
        .map(PathBuf::from)
        .unwrap_or_default();
    let mut paths = vec![home.join(".cargo/bin")];
    paths.extend(std::env::split_paths(
        &std::env::var_os("PATH").unwrap_or_default(),
    ));
    std::env::join_paths(paths).unwrap_or_default()
}

/// A program on [`tool_path`].
fn tool(name: &str) -> Result<PathBuf, String> {
    std::env::split_paths(&tool_path())
        .map(|dir| dir.join(name))
        .find(|p| p.exists())
        .ok_or_else(|| format!("{name} is missing: run `bash .ci/setup` first"))
}

/// The seconds from `.ci/run`'s start (`CI_STARTED`, seconds since the
/// epoch) to now: its set-up and the build of this task.
fn before_task() -> Option<f64> {
    let started: u64 = std::env::var("CI_STARTED").ok()?.parse().ok()?;
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .ok()?;
    Some(now.as_secs().saturating_sub(started) as f64)
}

fn test() -> Result<(), String> {
    let before = before_task();
    // `.ci/run` is what CI runs on a fresh clone; elsewhere the build
    // artifacts of earlier runs shorten every step.
    let command = match before {
        Some(_) => "bash .ci/run on a fresh clone",
        None => "cargo xtask test, on the build artifacts there were",
    };
    let mut watch = figures::Stopwatch::new(command);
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
    watch.lap("the format check and clippy, every target built");
    book()?;
    watch.lap("the book");
    let fmu = bundle()?;
    watch.lap("the FMUs' bundle, every platform it can build");
    run(cargo()
        .args(["test", "--workspace"])
        .env("SUSPENSION_FMU", &fmu))?;
    watch.lap("the Rust tests (`cargo test --workspace`)");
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
        .env("VIEWER", target_dir().join("debug/viewer")))?;
    watch.lap("the paper run and the Python clients (`pytest tests/python`)");
    watch.finish(before, &target_dir().join("figures/tests.json"))
}

/// The library's tests from no build artifacts, in a target folder of
/// their own (removed after), timed: what a newcomer waits for.
fn time_library() -> Result<(), String> {
    let cold = target_dir().join("cold-library");
    let _ = std::fs::remove_dir_all(&cold);
    let mut watch = figures::Stopwatch::new("cargo xtask time-library");
    let result = run(cargo()
        .args(["test", "--package", "diagnostics"])
        .env("CARGO_TARGET_DIR", &cold)
        .env("CARGO_INCREMENTAL", "0"));
    watch.lap("`cargo test -p diagnostics` from no build artifacts, the crates downloaded");
    let _ = std::fs::remove_dir_all(&cold);
    result?;
    watch.finish(None, &target_dir().join("figures/library-tests.json"))
}

/// `docs/figures.md` from what `target` holds.
fn write_figures() -> Result<(), String> {
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            let line = info.lines().find(|l| l.starts_with("model name"))?;
            Some(line.split_once(':')?.1.trim().to_string())
        })
        .unwrap_or_else(|| "an unknown CPU".into());
    let page = figures::page(&target_dir(), &format!("{cores} cores of {cpu}"))?;
    let path = root().join("docs/figures.md");
    write_file(&path, page.as_bytes())?;
    println!("wrote {}", path.display());
    Ok(())
}

fn main() -> ExitCode {
    let task = std::env::args().nth(1).unwrap_or_default();
    let result = match task.as_str() {
        "bundle" => bundle().map(|car| {
            let dir = car.parent().expect("the FMUs have a folder");
            println!("wrote {}", dir.display());
        }),
        "model-description" => {
            let path = root().join("modelDescription.xml");
            description::model_description::<Car>().and_then(|xml| {
                std::fs::write(&path, xml)
                    .map(|()| println!("wrote {}", path.display()))
                    .map_err(|e| format!("{}: {e}", path.display()))
            })
        }
        "paper" => bundle().and_then(|fmu| paper(&fmu, &target_dir().join("paper"), "release")),
        "field" => field(),
        "screenshot" => screenshot(),
        "toolchain" => toolchain(),
        "layout" => layout(std::env::args().nth(2).as_deref() == Some("--edges")),
        "book" => book(),
        "test" => test(),
        "figures" => write_figures(),
        "time-library" => time_library(),
        _ => Err(
            "usage: cargo xtask <book | bundle | field | figures | layout | model-description | paper | screenshot | test | time-library | toolchain>"
                .into(),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_archive_is_rewritten_only_when_its_bytes_change() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.fmu");
        let entries = |text: &'static str| vec![("a.txt".to_string(), text.as_bytes())];
        write_zip(&path, &entries("one")).unwrap();
        let first = std::fs::metadata(&path).unwrap().modified().unwrap();
        // Across zip's 2 s time resolution: the same files, the same bytes.
        std::thread::sleep(std::time::Duration::from_millis(2100));
        write_zip(&path, &entries("one")).unwrap();
        let same = std::fs::metadata(&path).unwrap().modified().unwrap();
        assert_eq!(first, same, "the same archive again is left alone");
        write_zip(&path, &entries("two")).unwrap();
        let changed = std::fs::metadata(&path).unwrap().modified().unwrap();
        assert_ne!(first, changed, "another archive replaces it");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "no partial file stays behind");
    }

    #[test]
    fn no_crate_has_an_import_circle() {
        let roots = crate_roots();
        assert!(roots.len() >= 8, "every crate is found: {roots:?}");
        for file in roots {
            let graph = layout::graph(&file).unwrap();
            let circles = layout::circles(&graph);
            assert!(circles.is_empty(), "{}: {circles:#?}", file.display());
        }
    }

    #[test]
    fn the_library_builds_and_tests_without_rerun() {
        let tree = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
            .args([
                "tree",
                "--package",
                "diagnostics",
                "--edges",
                "normal,build,dev",
            ])
            .args(["--prefix", "none", "--format", "{p}"])
            .current_dir(root())
            .output()
            .unwrap();
        assert!(
            tree.status.success(),
            "{}",
            String::from_utf8_lossy(&tree.stderr)
        );
        let tree = String::from_utf8(tree.stdout).unwrap();
        assert!(tree.lines().any(|l| l.starts_with("nalgebra ")), "{tree}");
        let rerun: Vec<&str> = tree
            .lines()
            .filter(|l| l.starts_with("rerun ") || l.starts_with("re_"))
            .collect();
        assert!(rerun.is_empty(), "{rerun:?}");
    }

    #[test]
    fn no_function_outside_tests_runs_past_80_lines() {
        for file in crate_roots() {
            let graph = layout::graph(&file).unwrap();
            let long = layout::long_functions(&graph, 80).unwrap();
            assert!(long.is_empty(), "{long:#?}");
        }
    }

    #[test]
    fn a_function_is_measured_from_its_signature_to_its_closing_brace() {
        let dir = tempfile::tempdir().unwrap();
        let body = |n: usize| "    let _ = 1;\n".repeat(n);
        let text = format!(
            "fn short() {{\n{}}}\nstruct S;\nimpl S {{\n    fn long(&self) {{\n{}    }}\n}}\n\
             #[cfg(test)]\nmod tests {{\n    fn ignored() {{\n{}    }}\n}}\n",
            body(78),
            body(79),
            body(200)
        );
        std::fs::write(dir.path().join("lib.rs"), text).unwrap();
        let graph = layout::graph(&dir.path().join("lib.rs")).unwrap();
        let long = layout::long_functions(&graph, 80).unwrap();
        assert_eq!(long.len(), 1, "{long:?}");
        assert!(long[0].ends_with(":83 long (81 lines)"), "{long:?}");
    }

    /// A crate of `files` (name, text), its circles.
    fn circles_of(files: &[(&str, &str)]) -> Vec<String> {
        let dir = tempfile::tempdir().unwrap();
        for (name, text) in files {
            let path = dir.path().join(name);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, text).unwrap();
        }
        layout::circles(&layout::graph(&dir.path().join("lib.rs")).unwrap())
    }

    #[test]
    fn two_modules_that_import_each_other_are_a_circle() {
        let lib = "mod a;\nmod b;\n";
        let a = "use crate::b::B;\npub struct A;\n";
        let b = "pub struct B;\nfn f() -> super::a::A { todo!() }\n";
        assert_eq!(
            circles_of(&[("lib.rs", lib), ("a.rs", a), ("b.rs", b)]),
            ["a -> b -> a"]
        );
        let b_alone = "pub struct B;\n#[cfg(test)]\nmod tests { use crate::a::A; }\n";
        assert!(circles_of(&[("lib.rs", lib), ("a.rs", a), ("b.rs", b_alone)]).is_empty());
    }

    #[test]
    fn a_module_may_use_its_parent_but_folders_may_not_circle() {
        let lib = "mod kernel;\nmod study;\npub use kernel::signal::S;\npub struct Root;\n";
        let kernel = "pub mod signal;\nuse crate::Root;\n";
        let signal = "use super::super::Root;\npub struct S;\n";
        let study = "mod plan;\nmod run;\n";
        let plan = "use crate::kernel::signal::S;\npub struct P;\n";
        let run = "use super::plan::P;\n";
        let files = [
            ("lib.rs", lib),
            ("kernel/mod.rs", kernel),
            ("kernel/signal.rs", signal),
            ("study/mod.rs", study),
            ("study/plan.rs", plan),
            ("study/run.rs", run),
        ];
        assert!(circles_of(&files).is_empty());
        let signal_names_a_study = "use crate::study::run;\npub struct S;\n";
        let mut files = files;
        files[2] = ("kernel/signal.rs", signal_names_a_study);
        let run_alone = "pub fn run() {}\n";
        files[5] = ("study/run.rs", run_alone);
        assert_eq!(
            circles_of(&files),
            ["kernel -> study -> kernel (folder crate)"]
        );
    }
}
