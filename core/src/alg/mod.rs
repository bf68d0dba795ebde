//! The paper's algorithms and ours, each a pure function of what the car knows: Alg. 1's SD
//! conditions ([`sd`]), Alg. 2a's ENTER round ([`enter`]), MAINCTRL ([`mainctrl`]), Alg. 2b's
//! EXIT ([`exit`]), the own-state estimator ([`estimator`]); ours: the V2V guards ([`guard`]),
//! mixed traffic ([`mixed`]) and holding ([`holding`]), car following along the path
//! ([`own_path`]), timed clearance ([`timed_clearance`]), the `τ_MTI` plausibility check
//! ([`plausibility`]), and the tuning constants the paper leaves open ([`tuning`]). Imports the
//! junction, the wire and perception; the controller above sequences them.

pub mod enter;
pub mod estimator;
pub mod exit;
pub mod guard;
pub mod holding;
pub mod mainctrl;
pub mod mixed;
pub mod own_path;
pub mod plausibility;
pub mod sd;
pub mod timed_clearance;
pub mod tuning;
