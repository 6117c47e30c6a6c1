//! The cockpit page's HTTP server: the files of `web/` (embedded by `build.rs`) and
//! `/cockpit.json`, served by a small synchronous HTTP/1.1 server of our own (std::net, a
//! thread a connection, one request a connection, GET and HEAD only).
//!
//! Our own because tiny_http 0.12, tried first, stops accepting for good on the first error
//! of `accept` (a browser's cancelled speculative connection gives one): the page then lost a
//! module, and every later request was refused (measured: 1 page load in 3). Here an accept
//! error is skipped.
//!
//! Requests whose `Host` is not this server's own address are refused (403), so a web site
//! that rebinds its name to 127.0.0.1 (DNS rebinding) cannot read the page's data; so are
//! requests whose `Origin`, when the browser sends one, is another site's. The run's token is
//! never served: only the printed URL holds it.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use super::WebError;

/// The embedded files of `web/`: (name, contents), sorted by name.
pub static FILES: &[(&str, &[u8])] = include!(concat!(env!("OUT_DIR"), "/web_files.rs"));

/// Connections served at once; more wait in the kernel's backlog (a page loads about ten
/// files).
const MAX_CONNECTIONS: usize = 32;
/// Largest request head read (request line and headers).
const MAX_HEAD: u64 = 16 * 1024;
/// A client that sends or reads nothing for this long is dropped.
const IO_TIMEOUT: Duration = Duration::from_secs(5);

/// The page's server.
pub struct PageServer {
    addr: SocketAddr,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl PageServer {
    /// Serves the page and `cockpit` (the body of `/cockpit.json`) on `addr` (port 0: any free
    /// port).
    pub fn start(addr: SocketAddr, cockpit: String) -> Result<PageServer, WebError> {
        let bind = |reason: String| WebError::Bind { what: "cockpit page server", addr, reason };
        let listener = TcpListener::bind(addr).map_err(|e| bind(e.to_string()))?;
        let local = listener.local_addr().map_err(|e| bind(e.to_string()))?;
        let site = Arc::new(Site { hosts: allowed_hosts(local), cockpit });
        let stop = Arc::new(AtomicBool::new(false));
        let stopping = stop.clone();
        let open = Arc::new(AtomicUsize::new(0));
        let thread = std::thread::Builder::new()
            .name("headsteer-page".into())
            .spawn(move || {
                for stream in listener.incoming() {
                    if stopping.load(Ordering::Acquire) {
                        break;
                    }
                    // An error here belongs to one connection (reset before it was taken, a
                    // descriptor limit): skip it, keep serving.
                    let Ok(stream) = stream else {
                        std::thread::sleep(Duration::from_millis(1));
                        continue;
                    };
                    // At the limit, wait for a slot (the kernel's backlog holds the others):
                    // a connection dropped here would reach the browser as a reset.
                    while open.load(Ordering::Acquire) >= MAX_CONNECTIONS {
                        std::thread::sleep(Duration::from_millis(1));
                    }
                    open.fetch_add(1, Ordering::AcqRel);
                    let (site, open) = (site.clone(), open.clone());
                    let spawned = std::thread::Builder::new()
                        .name("headsteer-page-conn".into())
                        .spawn(move || {
                            let _ = serve(stream, &site);
                            open.fetch_sub(1, Ordering::AcqRel);
                        });
                    if spawned.is_err() {
                        std::thread::sleep(Duration::from_millis(1));
                    }
                }
            })
            .map_err(|e| bind(e.to_string()))?;
        Ok(PageServer { addr: local, stop, thread: Some(thread) })
    }

    /// The address it listens on.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The page's URL with the run's token (`http://ADDR/?token=…`).
    pub fn url(&self, token: &str) -> String {
        format!("http://{}/?token={token}", self.addr)
    }
}

impl Drop for PageServer {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Release);
        // Wake the accept loop so it sees the flag.
        let _ = TcpStream::connect_timeout(&self.addr, Duration::from_millis(200));
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// What the server serves and to whom.
struct Site {
    /// `Host` values answered; `None`: any (bound to every interface, asked for).
    hosts: Option<Vec<String>>,
    cockpit: String,
}

/// The `Host` values this server answers to: its own address, and `localhost:PORT` when it
/// listens on the loopback. A server bound to every interface (`0.0.0.0`, asked for) answers
/// to any host name.
fn allowed_hosts(addr: SocketAddr) -> Option<Vec<String>> {
    if addr.ip().is_unspecified() {
        return None;
    }
    let mut hosts = vec![addr.to_string()];
    if addr.ip().is_loopback() {
        hosts.push(format!("localhost:{}", addr.port()));
    }
    Some(hosts)
}

/// A request, as far as this server reads one.
struct Request {
    method: String,
    path: String,
    headers: Vec<(String, String)>,
}

impl Request {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers.iter().find(|(k, _)| k.eq_ignore_ascii_case(name)).map(|(_, v)| v.as_str())
    }
}

/// Reads the request head (at most [`MAX_HEAD`] bytes), or `None` for anything malformed.
fn read_request(stream: &TcpStream) -> Option<Request> {
    let mut reader = BufReader::new(stream.take(MAX_HEAD));
    let mut line = String::new();
    reader.read_line(&mut line).ok()?;
    let mut parts = line.split_whitespace();
    let (method, target, version) = (parts.next()?, parts.next()?, parts.next()?);
    if !version.starts_with("HTTP/1.") {
        return None;
    }
    let mut headers = Vec::new();
    loop {
        let mut h = String::new();
        if reader.read_line(&mut h).ok()? == 0 {
            return None;
        }
        let h = h.trim_end();
        if h.is_empty() {
            break;
        }
        let (k, v) = h.split_once(':')?;
        headers.push((k.trim().to_string(), v.trim().to_string()));
    }
    let path = target.split(['?', '#']).next().unwrap_or("/").to_string();
    Some(Request { method: method.to_string(), path, headers })
}

fn serve(stream: TcpStream, site: &Site) -> std::io::Result<()> {
    stream.set_read_timeout(Some(IO_TIMEOUT))?;
    stream.set_write_timeout(Some(IO_TIMEOUT))?;
    let (status, content_type, body, head_only) = match read_request(&stream) {
        Some(r) => {
            let (status, content_type, body) = respond(&r, site);
            (status, content_type, body, r.method == "HEAD")
        }
        None => (400, TEXT, b"bad request".to_vec(), false),
    };
    let reason = match status {
        200 => "OK",
        204 => "No Content",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        _ => "Method Not Allowed",
    };
    let mut out = Vec::with_capacity(body.len() + 256);
    write!(
        out,
        "HTTP/1.1 {status} {reason}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\n\
         Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\n\
         Referrer-Policy: no-referrer\r\nX-Frame-Options: DENY\r\nConnection: close\r\n\r\n",
        body.len()
    )?;
    if !head_only {
        out.extend_from_slice(&body);
    }
    let mut stream = stream;
    stream.write_all(&out)?;
    stream.flush()?;
    // A lingering close: closing with request bytes still unread makes the kernel send a
    // reset, which can destroy the answer before the client reads it (seen on a loaded
    // machine). Say we are done, then read what is left until the client closes.
    stream.shutdown(std::net::Shutdown::Write)?;
    stream.set_read_timeout(Some(Duration::from_millis(500)))?;
    let mut rest = [0u8; 4096];
    let mut left = MAX_HEAD;
    while left > 0 {
        match stream.read(&mut rest) {
            Ok(0) | Err(_) => break,
            Ok(n) => left = left.saturating_sub(n as u64),
        }
    }
    Ok(())
}

const TEXT: &str = "text/plain; charset=utf-8";

/// Status, content type and body for `r`. (`Referrer-Policy: no-referrer` on every answer:
/// the page's URL holds the token and is never sent on.)
fn respond(r: &Request, site: &Site) -> (u16, &'static str, Vec<u8>) {
    let host = r.header("Host").unwrap_or_default();
    if site.hosts.as_ref().is_some_and(|h| !h.iter().any(|a| a == host)) {
        return (403, TEXT, format!("refused: Host '{host}' is not this server").into_bytes());
    }
    if let Some(origin) = r.header("Origin")
        && origin != format!("http://{host}")
    {
        return (403, TEXT, format!("refused: Origin '{origin}' is not this page").into_bytes());
    }
    if r.method != "GET" && r.method != "HEAD" {
        return (405, TEXT, b"only GET".to_vec());
    }
    let name = match r.path.trim_start_matches('/') {
        "" => "index.html",
        n => n,
    };
    match name {
        "favicon.ico" => (204, "image/x-icon", Vec::new()),
        "cockpit.json" => (200, "application/json", site.cockpit.as_bytes().to_vec()),
        _ => match FILES.iter().find(|(n, _)| *n == name) {
            Some((n, bytes)) => (200, mime(n), bytes.to_vec()),
            None => (404, TEXT, format!("no such file: {name}").into_bytes()),
        },
    }
}

fn mime(name: &str) -> &'static str {
    match name.rsplit('.').next() {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript; charset=utf-8",
        Some("css") => "text/css; charset=utf-8",
        Some("json") => "application/json",
        Some("png") => "image/png",
        Some("svg") => "image/svg+xml",
        _ => TEXT,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn get(addr: SocketAddr, raw: &str) -> String {
        let mut s = TcpStream::connect(addr).unwrap();
        s.write_all(raw.as_bytes()).unwrap();
        let mut out = String::new();
        s.read_to_string(&mut out).unwrap();
        out
    }

    #[test]
    fn serves_the_page_refuses_other_hosts_and_origins_and_survives_resets() {
        let server = PageServer::start("127.0.0.1:0".parse().unwrap(), "{\"k\":1}".into()).unwrap();
        let a = server.addr();
        let host = format!("Host: {a}\r\n");
        let ok = get(a, &format!("GET / HTTP/1.1\r\n{host}\r\n"));
        assert!(ok.starts_with("HTTP/1.1 200 OK\r\n") && ok.contains("<html"), "{ok}");
        assert!(ok.contains("Referrer-Policy: no-referrer"));
        let json = get(a, &format!("GET /cockpit.json?x=1 HTTP/1.1\r\n{host}\r\n"));
        assert!(json.ends_with("{\"k\":1}"), "{json}");
        let head = get(a, &format!("HEAD /main.js HTTP/1.1\r\n{host}\r\n"));
        assert!(head.starts_with("HTTP/1.1 200") && head.ends_with("\r\n\r\n"), "{head}");
        let local = get(a, &format!("GET / HTTP/1.1\r\nHost: localhost:{}\r\n\r\n", a.port()));
        assert!(local.starts_with("HTTP/1.1 200"));
        for bad in [
            "GET / HTTP/1.1\r\nHost: evil.example:8080\r\n\r\n".to_string(),
            "GET /cockpit.json HTTP/1.1\r\n\r\n".to_string(),
            format!("GET /cockpit.json HTTP/1.1\r\n{host}Origin: http://evil.example\r\n\r\n"),
        ] {
            assert!(get(a, &bad).starts_with("HTTP/1.1 403"), "{bad}");
        }
        let same = get(a, &format!("GET / HTTP/1.1\r\n{host}Origin: http://{a}\r\n\r\n"));
        assert!(same.starts_with("HTTP/1.1 200"));
        assert!(
            get(a, &format!("GET /nope.js HTTP/1.1\r\n{host}\r\n")).starts_with("HTTP/1.1 404")
        );
        assert!(get(a, &format!("POST / HTTP/1.1\r\n{host}\r\n")).starts_with("HTTP/1.1 405"));
        assert!(get(a, "garbage\r\n\r\n").starts_with("HTTP/1.1 400"));
        // Connections dropped before a request, more than the server serves at once: the
        // server keeps serving, and the next request is answered, not reset.
        for _ in 0..2 * MAX_CONNECTIONS {
            drop(TcpStream::connect(a).unwrap());
        }
        assert!(get(a, &format!("GET / HTTP/1.1\r\n{host}\r\n")).starts_with("HTTP/1.1 200"));
        drop(server);
        assert!(TcpStream::connect(a).is_err(), "still listening after drop");
    }
}
