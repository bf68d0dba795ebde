//! The controller's tuning constants that the paper leaves open. They are constants rather than
//! [`crate::params::Params`] fields because the golden vectors carry `Params` and these are not protocol
//! parameters: changing one changes a car's driving, not what it agrees with others.

/// Car following (COND2): standstill gap kept to the car ahead, metres.
pub const FOLLOW_GAP_M: f32 = 2.0;
/// Car following: time gap kept to the car ahead, seconds.
pub const FOLLOW_TIME_GAP_S: f32 = 1.0;
/// Car following: gain on the gap error, 1/s².
pub const FOLLOW_GAP_GAIN: f32 = 0.25;
/// Car following: gain on the speed difference, 1/s.
pub const FOLLOW_SPEED_GAIN: f32 = 0.6;
/// Car following: below this gap the car brakes fully, metres.
pub const FOLLOW_MIN_GAP_M: f32 = 1.0;
/// Standard deviations of the own-position estimate taken as its worst case (≈ 99.87 %).
pub const POSITION_SIGMAS: f32 = 3.0;
/// Slack on the stopping distance at the decision point, metres.
pub const DECISION_MARGIN_M: f32 = 0.1;
/// Initial velocity standard deviation when the first fix has no velocity, m/s.
pub const INIT_SIGMA_VEL: f32 = 30.0;
/// Initial acceleration standard deviation when the first fix has no acceleration, m/s².
pub const INIT_SIGMA_ACC: f32 = 5.0;
/// `τ_MTI` look-ahead, in multiples of `t_j` slots, of the cruise-law integration.
pub const MTI_HORIZON_FACTOR: u32 = 4;
/// Largest `τ_MTI` sent, seconds (a car that would stop first is sent with its restart time).
pub const TAU_CAP_S: f32 = 3600.0;
