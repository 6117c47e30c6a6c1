//! The project's HRP-2-class humanoid (`models/hrp2c`), embedded in the library.

use crate::config::{Robot, RobotConfig};
use crate::error::ModelError;

/// URDF text of the built-in humanoid.
pub const HRP2C_URDF: &str = include_str!("../../../models/hrp2c/hrp2c.urdf");
/// Config text of the built-in humanoid.
pub const HRP2C_CONFIG: &str = include_str!("../../../models/hrp2c/hrp2c.toml");

/// Loads the built-in HRP-2-class humanoid.
pub fn hrp2c() -> Result<Robot, ModelError> {
    let mut config = RobotConfig::from_toml_str(HRP2C_CONFIG, None)?;
    config.urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/hrp2c/hrp2c.urdf").into();
    Robot::from_parts(HRP2C_URDF, config)
}
