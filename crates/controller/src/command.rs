//! The 6D mouse command.

/// Names of the six axes, in order.
pub const AXES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

/// One reading of a 6D mouse after scaling: each axis in [−1, 1].
///
/// Axes are expressed in the head's own frame, as if the user sat inside the head: `x`
/// forward, `y` left, `z` up, and rotations about those axes (`roll` about x, `pitch` about y,
/// positive pitching the nose down, `yaw` about z, positive to the left).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// x, y, z, roll, pitch, yaw, each in [−1, 1].
    pub axes: [f64; 6],
    /// Button flags (bit 0: left button, bit 1: right button); reserved, logged.
    pub buttons: u32,
}

/// Why a command is not a valid 6D mouse reading.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum CommandError {
    /// An axis is NaN or infinite.
    #[error("axis {axis} is {value}")]
    NonFinite {
        /// The axis name ([`AXES`]).
        axis: &'static str,
        /// Its value.
        value: f64,
    },
    /// An axis lies outside [−1, 1].
    #[error("axis {axis} = {value} is outside [-1, 1]")]
    OutOfRange {
        /// The axis name ([`AXES`]).
        axis: &'static str,
        /// Its value.
        value: f64,
    },
}

impl Command {
    /// A command from its six axes.
    pub const fn new(axes: [f64; 6]) -> Command {
        Command { axes, buttons: 0 }
    }

    /// No input.
    pub const ZERO: Command = Command { axes: [0.0; 6], buttons: 0 };

    /// Checks that every axis is finite and within [−1, 1] (a 1e-9 tolerance for rounding).
    pub fn validate(&self) -> Result<(), CommandError> {
        for (axis, value) in AXES.iter().copied().zip(self.axes) {
            if !value.is_finite() {
                return Err(CommandError::NonFinite { axis, value });
            }
            if value.abs() > 1.0 + 1e-9 {
                return Err(CommandError::OutOfRange { axis, value });
            }
        }
        Ok(())
    }
}
