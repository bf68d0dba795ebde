//! Progress of long library operations (sweeps, the Sec. V reproduction), reported through a
//! callback so that the library owns no terminal: the CLI draws a bar, tests and scripts pass
//! [`Silent`].

/// Receives progress; called from worker threads, so it must be `Sync`.
pub trait Progress: Sync {
    /// The operation will take `total` units.
    fn start(&self, _total: u64) {}
    /// `n` more units are done.
    fn advance(&self, _n: u64) {}
    /// The operation ended.
    fn finish(&self) {}
}

/// Reports nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct Silent;

impl Progress for Silent {}
