//! Reports over many runs and of one run: sweeps and their CSVs, the paper's Sec. V (analysis,
//! Monte Carlo, `ftic-sim paper`), time diagrams and time–space diagrams, and progress.

pub mod analysis;
pub mod diagram;
pub mod montecarlo;
pub mod paper;
pub mod progress;
pub mod sweep;
pub mod time_space;
pub mod vector_diff;
