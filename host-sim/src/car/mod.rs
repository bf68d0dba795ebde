//! The car as a body: its true kinematics, its motion within a slot, its footprint in the plane,
//! its slot clock, and the human who drives a car without V2V. Nothing here knows the radio, the
//! sensors or the world around the car.

pub mod clock;
pub mod footprint;
pub mod human;
pub mod motion;
pub mod vehicle;
pub mod way;
