//! The junction and the motion through it: the paper's four-arm intersection — arms, lanes,
//! routes, the subsections and their conflicts (Sec. III-A, [`geometry`]) — and a car's
//! kinematics along its route (Sec. III-C, [`kinematics`]). The bottom layer: it imports nothing
//! of the crate but the parameters.

pub mod geometry;
pub mod kinematics;
