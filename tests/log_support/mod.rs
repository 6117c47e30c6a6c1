//! Reading a recorded MCAP file's messages in the tests, by topic (shared by `log.rs`,
//! `replay.rs` and `scene_robot.rs`).

use serde_json::Value;

/// Every message on `topic` of the MCAP bytes, in file order: (log time ns, JSON payload).
pub fn messages(bytes: &[u8], topic: &str) -> Vec<(u64, Value)> {
    mcap::MessageStream::new(bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == topic)
        .map(|m| (m.log_time, serde_json::from_slice(&m.data).unwrap()))
        .collect()
}
