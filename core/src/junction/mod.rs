//! The junction and the motion through it: the paper's four-arm intersection — arms, lanes,
//! routes, the subsections and their conflicts (Sec. III-A, [`geometry`]) — and a car's
//! kinematics along its route (Sec. III-C, [`kinematics`]); and the junction model that holds any
//! junction — lanes, movements, conflict zones ([`model`], built and validated by [`build`]) — of
//! which the paper's intersection is one ([`cross`]); and one car's view of a junction, what its
//! rules read ([`view`]). The bottom layer: it imports nothing of the crate but the parameters.

pub mod build;
pub mod cross;
pub mod geometry;
pub mod kinematics;
pub mod model;
pub mod view;
