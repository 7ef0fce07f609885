//! Set-ups shared by the unit tests of the stance maps.

use crate::model::PolarState;

/// A touchdown state of a leg of rest length 1 m (that of [`crate::SlipParams::paper`]): leg
/// angle `angle` (rad), leg length rate `length_rate` (m/s), leg angle rate `angle_rate`
/// (rad/s), in [`PolarState`]'s field order.
pub(crate) fn touchdown(angle: f64, length_rate: f64, angle_rate: f64) -> PolarState {
    PolarState {
        length: 1.0,
        angle,
        length_rate,
        angle_rate,
    }
}
