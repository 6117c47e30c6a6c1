//! Placeholder until the crate's bench lands.
fn main() {}
