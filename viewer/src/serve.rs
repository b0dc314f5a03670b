//! The recording's file server, on hyper: `/recording.rrd` for the web
//! viewer's page and no other, every connection on its own task, and a
//! client that sends too much or too slowly cut off.

use std::convert::Infallible;
use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use bytes::Bytes;
use http_body_util::Full;
use hyper::header::{
    ACCESS_CONTROL_ALLOW_HEADERS, ACCESS_CONTROL_ALLOW_ORIGIN, CONNECTION, CONTENT_TYPE,
    HeaderValue, ORIGIN, VARY,
};
use hyper::server::conn::http1;
use hyper::service::service_fn;
use hyper::{Method, Request, Response, StatusCode};
use hyper_util::rt::{TokioIo, TokioTimer};

/// What a client may take: a request head read within `header_timeout`
/// and at most `max_header_bytes` long, and the whole connection done
/// within `connection_timeout` (a 50 MB recording takes well under a
/// second on localhost).
pub struct Limits {
    pub header_timeout: Duration,
    pub connection_timeout: Duration,
    pub max_header_bytes: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            header_timeout: Duration::from_secs(5),
            connection_timeout: Duration::from_secs(120),
            // hyper's least; a browser's request head is well under 2 KiB.
            max_header_bytes: 8192,
        }
    }
}

/// The file and who may read it.
struct Recording {
    bytes: Bytes,
    /// The web viewer's origin, `http://HOST:PORT`: the only page whose
    /// scripts may read the file.
    origin: HeaderValue,
}

/// Serves `bytes` on `listener` until the process ends, and says on stdout
/// each time the file has been sent whole.
pub fn run(
    listener: std::net::TcpListener,
    bytes: Vec<u8>,
    origin: &str,
    limits: Limits,
) -> anyhow::Result<()> {
    let recording = Arc::new(Recording {
        bytes: Bytes::from(bytes),
        origin: HeaderValue::from_str(origin)?,
    });
    listener.set_nonblocking(true)?;
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_io()
        .enable_time()
        .build()?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::from_std(listener)?;
        let limits = Arc::new(limits);
        loop {
            let (stream, peer) = match listener.accept().await {
                Ok(accepted) => accepted,
                Err(e) => {
                    eprintln!("viewer: cannot accept a connection: {e}");
                    continue;
                }
            };
            tokio::spawn(connection(stream, peer, recording.clone(), limits.clone()));
        }
    })
}

async fn connection(
    stream: tokio::net::TcpStream,
    peer: SocketAddr,
    recording: Arc<Recording>,
    limits: Arc<Limits>,
) {
    let sent = Arc::new(AtomicBool::new(false));
    let size = recording.bytes.len();
    let service = {
        let sent = sent.clone();
        service_fn(move |request| {
            let (recording, sent) = (recording.clone(), sent.clone());
            async move { Ok::<_, Infallible>(answer(&request, &recording, &sent)) }
        })
    };
    let serving = http1::Builder::new()
        .timer(TokioTimer::new())
        .header_read_timeout(limits.header_timeout)
        .max_buf_size(limits.max_header_bytes)
        .serve_connection(TokioIo::new(stream), service);
    match tokio::time::timeout(limits.connection_timeout, serving).await {
        // The file's response closes the connection, so here it has been
        // written out whole.
        Ok(Ok(())) if sent.load(Ordering::Relaxed) => {
            println!("viewer: served recording.rrd ({size} bytes) to {peer}")
        }
        Ok(Ok(())) => {}
        Ok(Err(e)) => eprintln!("viewer: a request from {peer} failed: {e}"),
        Err(_) => eprintln!(
            "viewer: cut off {peer} after {} s",
            limits.connection_timeout.as_secs()
        ),
    }
}

/// The response to `request`: the file to the viewer's page, 403 to any
/// other page, 404 for any other path.
fn answer<B>(
    request: &Request<B>,
    recording: &Recording,
    sent: &AtomicBool,
) -> Response<Full<Bytes>> {
    let empty = |status| {
        let mut r = Response::new(Full::new(Bytes::new()));
        *r.status_mut() = status;
        r
    };
    // A page's script always sends its origin; a client without one (curl,
    // the native viewer) is no page that could leak the file.
    let foreign = request
        .headers()
        .get(ORIGIN)
        .is_some_and(|o| o != recording.origin);
    let mut response = if foreign {
        empty(StatusCode::FORBIDDEN)
    } else {
        match (request.method(), request.uri().path()) {
            (&Method::OPTIONS, _) => empty(StatusCode::NO_CONTENT),
            (&Method::GET, "/recording.rrd") => {
                sent.store(true, Ordering::Relaxed);
                let mut r = Response::new(Full::new(recording.bytes.clone()));
                let h = r.headers_mut();
                h.insert(
                    CONTENT_TYPE,
                    HeaderValue::from_static("application/octet-stream"),
                );
                h.insert(CONNECTION, HeaderValue::from_static("close"));
                r
            }
            _ => empty(StatusCode::NOT_FOUND),
        }
    };
    let h = response.headers_mut();
    h.insert(VARY, HeaderValue::from_static("Origin"));
    if !foreign {
        h.insert(ACCESS_CONTROL_ALLOW_ORIGIN, recording.origin.clone());
        h.insert(ACCESS_CONTROL_ALLOW_HEADERS, HeaderValue::from_static("*"));
    }
    response
}
