//! headsteer: steer a humanoid robot by its head (Sreenivasa et al., IROS 2009).
//!
//! The root package composes the workspace crates into the controller.

pub use jerk_filter;
pub use wbik;
pub use zmp_preview;
