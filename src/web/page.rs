//! The cockpit page's HTTP server: the files of `web/` (embedded by `build.rs`) and
//! `/cockpit.json`, on a thread of its own (tiny_http, synchronous).
//!
//! Requests whose `Host` is not this server's own address are refused (403), so a web site
//! that rebinds its name to 127.0.0.1 (DNS rebinding) cannot read the page's data; so are
//! requests whose `Origin`, when the browser sends one, is another site's. The run's token is
//! never served: only the printed URL holds it.

use std::net::SocketAddr;
use std::sync::Arc;
use std::thread::JoinHandle;

use super::WebError;

/// The embedded files of `web/`: (name, contents), sorted by name.
pub static FILES: &[(&str, &[u8])] = include!(concat!(env!("OUT_DIR"), "/web_files.rs"));

/// The page's server.
pub struct PageServer {
    server: Arc<tiny_http::Server>,
    addr: SocketAddr,
    thread: Option<JoinHandle<()>>,
}

impl PageServer {
    /// Serves the page and `cockpit` (the body of `/cockpit.json`) on `addr` (port 0: any free
    /// port).
    pub fn start(addr: SocketAddr, cockpit: String) -> Result<PageServer, WebError> {
        let server = tiny_http::Server::http(addr).map_err(|e| WebError::Bind {
            what: "cockpit page server",
            addr,
            reason: e.to_string(),
        })?;
        let addr = server.server_addr().to_ip().unwrap_or(addr);
        let server = Arc::new(server);
        let hosts = allowed_hosts(addr);
        let s = server.clone();
        let thread = std::thread::Builder::new()
            .name("headsteer-page".into())
            .spawn(move || {
                for request in s.incoming_requests() {
                    let response = respond(&request, &hosts, &cockpit);
                    let _ = request.respond(response);
                }
            })
            .map_err(|e| WebError::Bind {
                what: "cockpit page server",
                addr,
                reason: e.to_string(),
            })?;
        Ok(PageServer { server, addr, thread: Some(thread) })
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
        self.server.unblock();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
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

type Response = tiny_http::Response<std::io::Cursor<Vec<u8>>>;

fn respond(request: &tiny_http::Request, hosts: &Option<Vec<String>>, cockpit: &str) -> Response {
    let header = |name: &str| {
        request
            .headers()
            .iter()
            .find(|h| h.field.as_str().as_str().eq_ignore_ascii_case(name))
            .map(|h| h.value.as_str().to_string())
    };
    let host = header("Host").unwrap_or_default();
    if hosts.as_ref().is_some_and(|h| !h.contains(&host)) {
        return text(403, &format!("refused: Host '{host}' is not this server"));
    }
    if let Some(origin) = header("Origin")
        && origin != format!("http://{host}")
    {
        return text(403, &format!("refused: Origin '{origin}' is not this page"));
    }
    if *request.method() != tiny_http::Method::Get && *request.method() != tiny_http::Method::Head {
        return text(405, "only GET");
    }
    let path = request.url().split(['?', '#']).next().unwrap_or("/");
    let name = match path.trim_start_matches('/') {
        "" => "index.html",
        n => n,
    };
    if name == "favicon.ico" {
        return with_headers(
            tiny_http::Response::from_data(Vec::new()).with_status_code(204),
            "image/x-icon",
        );
    }
    if name == "cockpit.json" {
        return file(cockpit.as_bytes().to_vec(), "application/json");
    }
    match FILES.iter().find(|(n, _)| *n == name) {
        Some((n, bytes)) => file(bytes.to_vec(), mime(n)),
        None => text(404, &format!("no such file: {name}")),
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
        _ => "text/plain; charset=utf-8",
    }
}

fn with_headers(mut r: Response, content_type: &str) -> Response {
    let headers = [
        ("Content-Type", content_type),
        ("Cache-Control", "no-store"),
        ("X-Content-Type-Options", "nosniff"),
        // The URL holds the token: never sent on to anyone.
        ("Referrer-Policy", "no-referrer"),
        ("X-Frame-Options", "DENY"),
        // One request a connection: Chromium reusing a kept-alive connection that tiny_http
        // was closing lost a module now and then (measured: 1 page load in 3).
        ("Connection", "close"),
    ];
    for (k, v) in headers {
        if let Ok(h) = tiny_http::Header::from_bytes(k.as_bytes(), v.as_bytes()) {
            r.add_header(h);
        }
    }
    r
}

fn file(bytes: Vec<u8>, content_type: &str) -> Response {
    with_headers(tiny_http::Response::from_data(bytes), content_type)
}

fn text(status: u16, body: &str) -> Response {
    let r = tiny_http::Response::from_data(body.as_bytes().to_vec()).with_status_code(status);
    with_headers(r, "text/plain; charset=utf-8")
}
