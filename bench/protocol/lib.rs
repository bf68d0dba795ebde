//! `ftic-bench`: the criterion benchmarks of the core and the simulator live in `protocol.rs`
//! (`cargo bench -p ftic-bench`); figures and method in docs/PERFORMANCE.md. This library is
//! empty: cargo wants one target besides the benchmark.
