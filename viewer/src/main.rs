//! `viewer FILE.rrd`: checks the recording, then serves the rerun web viewer
//! and the file on localhost (the file to the viewer's page only) and
//! prints the address to open. `--native`
//! hands the file to a `rerun` executable on PATH instead.

#![forbid(unsafe_code)]

mod serve;

use std::io::Write;
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;
use rerun::external::re_log_encoding::{Decodable, DecoderApp, StreamFooter};

#[derive(Parser)]
#[command(
    version,
    about = "Show a suspension-diagnostics recording in the rerun viewer"
)]
struct Cli {
    /// The recording, for example target/paper/recording.rrd.
    recording: PathBuf,
    /// Open it in the native `rerun` viewer on PATH instead of the web viewer.
    #[arg(long)]
    native: bool,
    /// Address the servers listen on; only this machine by default.
    #[arg(long, default_value = "127.0.0.1")]
    bind: String,
    /// Port of the web viewer (0: any free port).
    #[arg(long, default_value_t = 9090)]
    port: u16,
}

/// Reads the whole file as rerun log messages and checks its footer: a
/// missing, foreign, cut or damaged file is an error here, not a blank page
/// later. Gives the file's bytes.
fn check_recording(path: &Path) -> Result<Vec<u8>> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot open {}", path.display()))?;
    let size = bytes.len();
    let mut messages = 0;
    let mut decoder = DecoderApp::decode_eager(&bytes[..])
        .with_context(|| format!("{} is not a rerun recording", path.display()))?;
    for message in decoder.by_ref() {
        let _message = message.with_context(|| format!("{} is damaged", path.display()))?;
        messages += 1;
    }
    if messages == 0 {
        bail!(
            "{} is not a rerun recording ({size} bytes, no messages)",
            path.display()
        );
    }
    check_footer(&bytes).map_err(|why| {
        anyhow::anyhow!(
            "{} is not a complete rerun recording ({size} bytes, {messages} messages): {why}",
            path.display()
        )
    })?;
    Ok(bytes)
}

/// The file's own integrity check: it ends with a stream footer whose one
/// manifest lies inside the file, with the xxh32 checksum the footer holds.
/// The messages themselves carry no checksum; the decoder is their check.
fn check_footer(bytes: &[u8]) -> std::result::Result<(), String> {
    let n = StreamFooter::ENCODED_SIZE_BYTES;
    let body = bytes.len().checked_sub(n).ok_or("too short for a footer")?;
    let footer = StreamFooter::from_rrd_bytes(&bytes[body..])
        .map_err(|_| "it does not end with a footer: was it cut short, or added to?")?;
    let [entry] = footer.entries[..] else {
        return Err(format!(
            "its footer points to {} manifests, not one",
            footer.entries.len()
        ));
    };
    let span = entry.rrd_footer_byte_span_from_start_excluding_header;
    let manifest = usize::try_from(span.start)
        .ok()
        .zip(usize::try_from(span.len).ok())
        .and_then(|(start, len)| bytes[..body].get(start..start.checked_add(len)?))
        .ok_or("its footer points outside the file")?;
    if StreamFooter::compute_crc(manifest) != entry.crc_excluding_header {
        return Err("its manifest does not match the footer's checksum".into());
    }
    Ok(())
}

fn native(path: &Path, bind: &str) -> Result<()> {
    let status = std::process::Command::new("rerun")
        .arg("--bind")
        .arg(bind)
        .arg(path)
        .status();
    match status {
        Ok(s) if s.success() => Ok(()),
        Ok(s) => bail!("the rerun viewer exited with {s}"),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => bail!(
            "no `rerun` executable on PATH: `pip install rerun-sdk==0.36.3` provides one \
             (or run without --native for the web viewer)"
        ),
        Err(e) => bail!("cannot start rerun: {e}"),
    }
}

fn web(bytes: Vec<u8>, bind: &str, port: u16) -> Result<()> {
    let files = TcpListener::bind((bind, 0)).with_context(|| format!("cannot listen on {bind}"))?;
    let file_url = format!("http://{}/recording.rrd", files.local_addr()?);
    let server = rerun::web_viewer::WebViewerConfig {
        bind_ip: bind.to_string(),
        web_port: port.into(),
        open_browser: false,
        ..Default::default()
    }
    .host_web_viewer()
    .context("cannot start the web viewer")?;
    let origin = server.server_url();
    std::thread::spawn(move || {
        if let Err(e) = serve::run(files, bytes, &origin, serve::Limits::default()) {
            eprintln!("viewer: the file server stopped: {e:#}");
            std::process::exit(1);
        }
    });
    let encoded: String = file_url
        .bytes()
        .map(|b| match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' | b'~' => {
                (b as char).to_string()
            }
            _ => format!("%{b:02X}"),
        })
        .collect();
    println!("viewer: open {}?url={encoded}", server.server_url());
    std::io::stdout().flush()?;
    loop {
        std::thread::park();
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = check_recording(&cli.recording).and_then(|bytes| {
        if cli.native {
            native(&cli.recording, &cli.bind)
        } else {
            web(bytes, &cli.bind, cli.port)
        }
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("viewer: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
