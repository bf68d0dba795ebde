//! Monte Carlo of the paper's Sec. V with the real `ftic-core` controllers: two cars at V2V
//! distance `d`, one of them suffering one burst of receive omissions from the round's first
//! slot, drawn from the channel (independent slots with `PDR(d)`, or correlated with ξ), and the
//! round's `t_EN` and outcome (V2V or SD) measured. Seeded and split into fixed chunks, so the
//! result does not depend on the number of threads.

use crate::report::analysis::Model;
use crate::world::lockstep::two_car_round;
use ftic_core::Params;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Aggregate of many rounds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct McResult {
    /// Rounds run.
    pub runs: u64,
    /// Rounds that ended in V2V (MAINCTRL at both cars).
    pub v2v: u64,
    /// Sum of `t_EN` over the V2V rounds.
    pub t_en_sum: u64,
}

impl McResult {
    /// Mean `t_EN` over the V2V rounds.
    pub fn mean_t_en(&self) -> f64 {
        if self.v2v == 0 {
            f64::NAN
        } else {
            self.t_en_sum as f64 / self.v2v as f64
        }
    }

    /// Fraction of rounds that ended in V2V.
    pub fn p_v2v(&self) -> f64 {
        if self.runs == 0 {
            f64::NAN
        } else {
            self.v2v as f64 / self.runs as f64
        }
    }

    fn add(mut self, o: McResult) -> McResult {
        self.runs += o.runs;
        self.v2v += o.v2v;
        self.t_en_sum += o.t_en_sum;
        self
    }
}

/// Draws a burst length from the channel: slots are lost until the first delivered one.
pub fn draw_burst<R: Rng>(pdr: f64, model: Model, cap: u32, rng: &mut R) -> u32 {
    let mut f = 0;
    let mut p_loss = 1.0 - pdr;
    while f < cap && rng.random::<f64>() < p_loss {
        f += 1;
        if let Model::Correlated(xi) = model {
            p_loss = xi;
        }
    }
    f
}

/// One ENTER round of two real controllers on the ideal approach ([`crate::world::lockstep`]); car 2
/// loses slots `1..=f`. Returns `Some(t_EN)` if both cars initiate MAINCTRL, `None` if the round
/// falls back to SD.
pub fn round(f: u32, params: Params) -> Option<u32> {
    let limit = f + 4 * u32::from(params.paper.max_failures) + 12;
    // car 1 receives car 2's frame always; car 2 receives car 1's unless in its burst
    two_car_round::<2>(params, limit, |slot, r| r == 1 && slot <= f)
}

/// `runs` rounds at delivery ratio `pdr` under `model`, seeded by `seed`, over all cores.
///
/// A round is a function of its burst length alone ([`round`]: exact sensors, a fixed loss
/// pattern, controllers without randomness), and a drawn burst is at most `F + 2` slots long; so
/// the `F + 3` possible rounds are run once, through the real controllers, and each draw takes
/// its burst's outcome: the figures of [`run_every_round`], in a fraction of its time.
pub fn run(pdr: f64, model: Model, params: Params, runs: u64, seed: u64) -> McResult {
    let cap = u32::from(params.paper.max_failures) + 2;
    let outcomes: Vec<Option<u32>> = (0..=cap)
        .into_par_iter()
        .map(|f| round(f, params))
        .collect();
    draw(pdr, model, cap, runs, seed, |f| {
        match outcomes.get(f as usize) {
            Some(o) => *o,
            None => round(f, params),
        }
    })
}

/// [`run`] with every drawn round run through the controllers (what the benchmark of ENTER
/// rounds per second measures).
pub fn run_every_round(pdr: f64, model: Model, params: Params, runs: u64, seed: u64) -> McResult {
    let cap = u32::from(params.paper.max_failures) + 2;
    draw(pdr, model, cap, runs, seed, |f| round(f, params))
}

/// `runs` bursts drawn in fixed seeded chunks over all cores, each taking `outcome(f)`.
fn draw(
    pdr: f64,
    model: Model,
    cap: u32,
    runs: u64,
    seed: u64,
    outcome: impl Fn(u32) -> Option<u32> + Sync,
) -> McResult {
    const CHUNK: u64 = 4096;
    let chunks = runs.div_ceil(CHUNK);
    (0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ c.wrapping_mul(0x9E37_79B9_7F4A_7C15));
            let n = CHUNK.min(runs - c * CHUNK);
            let mut r = McResult::default();
            for _ in 0..n {
                let f = draw_burst(pdr, model, cap, &mut rng);
                r.runs += 1;
                if let Some(t) = outcome(f) {
                    r.v2v += 1;
                    r.t_en_sum += u64::from(t);
                }
            }
            r
        })
        .reduce(McResult::default, McResult::add)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::analysis;

    fn f_(max_failures: u16) -> Params {
        Params::unsigned().with_max_failures(max_failures)
    }

    /// The table of rounds by burst length gives what running every drawn round gives.
    #[test]
    fn the_table_of_rounds_is_every_round() {
        for (pdr, model, f) in [
            (0.6, Model::Independent, 4u16),
            (0.5, Model::Correlated(0.9), 6),
        ] {
            let every = run_every_round(pdr, model, f_(f), 5_000, 3);
            assert_eq!(run(pdr, model, f_(f), 5_000, 3), every);
            assert!(every.v2v > 0 && every.v2v < every.runs, "{every:?}");
        }
    }

    #[test]
    fn rounds_match_the_state_machine() {
        assert_eq!(round(0, f_(10)), Some(3));
        assert_eq!(round(1, f_(10)), Some(5));
        assert_eq!(round(3, f_(10)), Some(7));
        assert_eq!(round(10, f_(10)), Some(13));
        assert_eq!(round(11, f_(10)), None);
        assert_eq!(round(3, f_(3)), None);
    }

    /// Monte Carlo within 5 standard errors of the exact model.
    #[test]
    fn monte_carlo_agrees_with_the_exact_model() {
        for (pdr, model, f) in [
            (0.6, Model::Independent, 4u16),
            (0.7, Model::Correlated(0.7), 5),
            (0.5, Model::Correlated(0.9), 6),
        ] {
            let r = run(pdr, model, f_(f), 60_000, 11);
            let p = analysis::p_v2v_exact(pdr, u32::from(f), model);
            let se = (p * (1.0 - p) / r.runs as f64).sqrt().max(1e-9);
            assert!(
                (r.p_v2v() - p).abs() < 5.0 * se,
                "{model:?}: {} vs {p}",
                r.p_v2v()
            );
            let d = analysis::expected_delay_exact(pdr, u32::from(f), model);
            // standard error of the mean t_EN, bounded by the spread of t_EN (3 .. 2F+3)
            let spread = 2.0 * f64::from(f);
            assert!(
                (r.mean_t_en() - d).abs() < 5.0 * spread / (r.v2v as f64).sqrt(),
                "{model:?}: {} vs {d}",
                r.mean_t_en()
            );
        }
    }
}
