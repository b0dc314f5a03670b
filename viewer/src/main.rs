//! `viewer FILE.rrd`: checks the recording, then serves the rerun web viewer
//! and the file on localhost and prints the address to open. `--native`
//! hands the file to a `rerun` executable on PATH instead.

#![forbid(unsafe_code)]

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;
use rerun::external::re_log_encoding::DecoderApp;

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

/// Reads the whole file as rerun log messages: a missing, foreign or
/// truncated file is an error here, not a blank page later.
fn check_recording(path: &Path) -> Result<usize> {
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let size = file.metadata()?.len();
    let mut messages = 0;
    let mut decoder = DecoderApp::decode_eager(BufReader::new(file))
        .with_context(|| format!("{} is not a rerun recording", path.display()))?;
    for message in decoder.by_ref() {
        let _message = message.with_context(|| format!("{} is damaged", path.display()))?;
        messages += 1;
    }
    // A complete file ends with its manifest; a cut one does not.
    let complete = decoder
        .rrd_manifests()
        .map(|m| !m.is_empty())
        .unwrap_or(false);
    if messages == 0 {
        bail!(
            "{} is not a rerun recording ({size} bytes, no messages)",
            path.display()
        );
    }
    if !complete {
        bail!(
            "{} is not a complete rerun recording ({size} bytes, {messages} messages): was it cut short?",
            path.display()
        );
    }
    Ok(messages)
}

/// Serves the recording's bytes at `/recording.rrd` to the web viewer, and
/// says on stdout each time it has been sent whole.
fn serve_file(listener: TcpListener, bytes: Vec<u8>) {
    for stream in listener.incoming().flatten() {
        if let Err(e) = answer(stream, &bytes) {
            eprintln!("viewer: a request failed: {e}");
        }
    }
}

fn answer(mut stream: TcpStream, bytes: &[u8]) -> std::io::Result<()> {
    let peer = stream.peer_addr()?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request = String::new();
    reader.read_line(&mut request)?;
    let mut line = String::new();
    while reader.read_line(&mut line)? > 2 {
        line.clear();
    }
    let cors = "Access-Control-Allow-Origin: *\r\nAccess-Control-Allow-Headers: *\r\n";
    let mut parts = request.split_whitespace();
    match (parts.next(), parts.next()) {
        (Some("OPTIONS"), _) => {
            write!(
                stream,
                "HTTP/1.1 204 No Content\r\n{cors}Content-Length: 0\r\n\r\n"
            )?;
        }
        (Some("GET"), Some("/recording.rrd")) => {
            write!(
                stream,
                "HTTP/1.1 200 OK\r\n{cors}Content-Type: application/octet-stream\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
                bytes.len()
            )?;
            stream.write_all(bytes)?;
            stream.flush()?;
            println!(
                "viewer: served recording.rrd ({} bytes) to {peer}",
                bytes.len()
            );
        }
        _ => {
            write!(
                stream,
                "HTTP/1.1 404 Not Found\r\n{cors}Content-Length: 0\r\n\r\n"
            )?;
        }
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

fn web(path: &Path, bind: &str, port: u16) -> Result<()> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    let files = TcpListener::bind((bind, 0)).with_context(|| format!("cannot listen on {bind}"))?;
    let file_url = format!("http://{}/recording.rrd", files.local_addr()?);
    std::thread::spawn(move || serve_file(files, bytes));
    let server = rerun::web_viewer::WebViewerConfig {
        bind_ip: bind.to_string(),
        web_port: port.into(),
        open_browser: false,
        ..Default::default()
    }
    .host_web_viewer()
    .context("cannot start the web viewer")?;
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
    let result = check_recording(&cli.recording).and_then(|_| {
        if cli.native {
            native(&cli.recording, &cli.bind)
        } else {
            web(&cli.recording, &cli.bind, cli.port)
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
