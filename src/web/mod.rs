//! The live run's servers for people: a Foxglove WebSocket server ([`server`]) that carries the
//! run log's channels live, and the cockpit page ([`page`], the files of `web/`) that connects
//! to it, shows the robot through its head camera and steers it.
//!
//! Who may steer: the page publishes its command with the run's token, 128 random bits printed
//! in the page's URL on the controller's terminal (as Jupyter does). Another web site open in
//! the same browser can reach the local ports but cannot know the token, so its messages are
//! refused and counted; view-only clients (Foxglove) need no token. Both servers listen on
//! 127.0.0.1 unless another address is asked for. `docs/live.md` documents it.

pub mod camera;
pub mod cockpit;
pub mod page;
pub mod server;
pub mod view;

use std::net::SocketAddr;

pub use cockpit::{CockpitInfo, Mode, cockpit_json};
pub use page::PageServer;
pub use server::{FoxgloveTap, Health, LiveServer, PageMessage, ServerCounters};

/// Default address of the Foxglove WebSocket server (Foxglove's own default port).
pub const DEFAULT_FOXGLOVE: &str = "127.0.0.1:8765";
/// Default address of the cockpit page.
pub const DEFAULT_PAGE: &str = "127.0.0.1:8080";

/// Errors of the servers. Every message is one line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WebError {
    /// A server could not listen.
    #[error("{what}: cannot listen on {addr}: {reason} (choose another address)")]
    Bind {
        /// Which server.
        what: &'static str,
        /// The address asked for.
        addr: SocketAddr,
        /// The system's reason.
        reason: String,
    },
    /// A channel or the page's data could not be built.
    #[error("live server: {0}")]
    Channel(String),
    /// No random token could be drawn.
    #[error("live server: no random token: {0}")]
    Token(String),
}

/// A fresh token: 128 bits from the system's random source, as 32 hex digits.
pub fn new_token() -> Result<String, WebError> {
    use std::io::Read;
    let mut bytes = [0u8; 16];
    std::fs::File::open("/dev/urandom")
        .and_then(|mut f| f.read_exact(&mut bytes))
        .map_err(|e| WebError::Token(e.to_string()))?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}

/// Whether `given` is `token`, in time independent of where they differ.
pub fn token_matches(given: &str, token: &str) -> bool {
    let (a, b) = (given.as_bytes(), token.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_are_random_hex_and_compared_exactly() {
        let (a, b) = (new_token().unwrap(), new_token().unwrap());
        assert_eq!(a.len(), 32);
        assert!(a.bytes().all(|c| c.is_ascii_hexdigit()));
        assert_ne!(a, b);
        assert!(token_matches(&a, &a.clone()));
        assert!(!token_matches(&a, &b));
        assert!(!token_matches(&a[..31], &a));
        assert!(!token_matches("", &a));
    }
}
