//! The paper's Sec. V model, analytic and exact: `PDR(d) = e^(−λd)`, the burst-length
//! distributions, the expected ENTER delay of eq. (8) and the V2V probability, each as the paper
//! writes it and as the exact counterpart for our state machine (see `docs/REPRODUCTION.md`).
//!
//! The model: two cars at V2V distance `d`; one of them suffers one burst of `f` consecutive
//! receive omissions from the round's first slot, the other none.

/// `t_EN(f) = min(F, 2⌈f/2⌉) + 3` (paper Sec. IV-C).
pub fn t_en_paper(f: u32, max_failures: u32) -> f64 {
    f64::from(max_failures.min(2 * f.div_ceil(2)) + 3)
}

/// The smallest burst our state machine does not survive: `t_EN − 3 = 2⌈f/2⌉ > F`, i.e.
/// `F + 1` for even `F` and `F` for odd `F` (docs/PROTOCOL.md §2.1).
pub fn fallback_burst(max_failures: u32) -> u32 {
    if max_failures % 2 == 0 {
        max_failures + 1
    } else {
        max_failures
    }
}

/// `t_EN(f)` of our state machine for a burst at one car that it survives.
pub fn t_en_exact(f: u32) -> f64 {
    f64::from(2 * f.div_ceil(2) + 3)
}

/// Loss model of the failing car's slots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Model {
    /// Independent slots, each lost with probability `1 − P`.
    Independent,
    /// After a lost slot the next is lost with probability `ξ` (a two-state Markov chain whose
    /// good state loses with probability `1 − P`).
    Correlated(f64),
}

impl Model {
    /// `"independent"` or `"correlated"`.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Independent => "independent",
            Model::Correlated(_) => "correlated",
        }
    }

    /// ξ, if correlated.
    pub fn xi(&self) -> Option<f64> {
        match self {
            Model::Independent => None,
            Model::Correlated(x) => Some(*x),
        }
    }
}

/// The paper's burst distribution: `(1−P)^m·P` for independent slots and `(1−P)·P·ξ^(m−1)` for
/// correlated ones (Sec. V). The correlated formula is read for `m ≥ 1` with `p(0) = P`: taken
/// literally at `m = 0` too, its factor `(1−P)·P` cancels in eq. (8) and the delay would not
/// depend on the distance at all, against the paper's Fig. 8 (docs/REPRODUCTION.md).
pub fn p_paper(m: u32, pdr: f64, model: Model) -> f64 {
    match model {
        Model::Independent => (1.0 - pdr).powi(m as i32) * pdr,
        Model::Correlated(_) if m == 0 => pdr,
        Model::Correlated(xi) => (1.0 - pdr) * pdr * xi.powi(m as i32 - 1),
    }
}

/// The exact distribution of the burst length `f` (the number of lost slots before the first
/// delivered one): independent `(1−P)^m·P`; Markov `P` for `m = 0` and `(1−P)·ξ^(m−1)·(1−ξ)`.
pub fn p_exact(m: u32, pdr: f64, model: Model) -> f64 {
    match model {
        Model::Independent => (1.0 - pdr).powi(m as i32) * pdr,
        Model::Correlated(xi) => {
            if m == 0 {
                pdr
            } else {
                (1.0 - pdr) * xi.powi(m as i32 - 1) * (1.0 - xi)
            }
        }
    }
}

/// `Prob{f ≥ m}` exactly.
pub fn p_at_least(m: u32, pdr: f64, model: Model) -> f64 {
    match model {
        Model::Independent => (1.0 - pdr).powi(m as i32),
        Model::Correlated(xi) => {
            if m == 0 {
                1.0
            } else {
                (1.0 - pdr) * xi.powi(m as i32 - 1)
            }
        }
    }
}

/// Eq. (8) as the paper writes it: `Σ_{m=0}^{F} p(m)·t_EN(m) / Σ_{m=0}^{F} p(m)` with the paper's
/// `p` and `t_EN`.
pub fn expected_delay_paper(pdr: f64, max_failures: u32, model: Model) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for m in 0..=max_failures {
        let p = p_paper(m, pdr, model);
        num += p * t_en_paper(m, max_failures);
        den += p;
    }
    if den > 0.0 {
        num / den
    } else {
        f64::NAN
    }
}

/// The exact counterpart: `E[t_EN | the round ends in V2V]` for our state machine, with the
/// exact burst distribution: the sum runs over the bursts it survives (`f < fallback_burst(F)`).
pub fn expected_delay_exact(pdr: f64, max_failures: u32, model: Model) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for m in 0..fallback_burst(max_failures) {
        let p = p_exact(m, pdr, model);
        num += p * t_en_exact(m);
        den += p;
    }
    if den > 0.0 {
        num / den
    } else {
        f64::NAN
    }
}

/// `P_V2V = 1 − p(f = F + 1)` as the paper defines it (its own `p`).
pub fn p_v2v_paper(pdr: f64, max_failures: u32, model: Model) -> f64 {
    1.0 - p_paper(max_failures + 1, pdr, model)
}

/// The exact V2V probability of our state machine: `1 − Prob{f ≥ fallback_burst(F)}`.
pub fn p_v2v_exact(pdr: f64, max_failures: u32, model: Model) -> f64 {
    1.0 - p_at_least(fallback_burst(max_failures), pdr, model)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn hand_computed_values() {
        // PDR at 200 m, open field: e^-0.126
        let p = (-0.126f64).exp(); // 0.881615...
        assert!(close(p, 0.881_615_8, 1e-6));
        // paper's P_V2V at F = 1: 1 - (1-p)^2 p
        assert!(close(
            p_v2v_paper(p, 1, Model::Independent),
            1.0 - (1.0 - p).powi(2) * p,
            1e-15
        ));
        // exact at F = 1 (odd): fallback from f = 1: 1 - (1-p)
        assert!(close(p_v2v_exact(p, 1, Model::Independent), p, 1e-15));
        // eq. (8), F = 2, independent: t = 3, 5, 5 for m = 0, 1, 2
        let q = 1.0 - p;
        let want = (3.0 * p + 5.0 * q * p + 5.0 * q * q * p) / (p + q * p + q * q * p);
        assert!(close(
            expected_delay_paper(p, 2, Model::Independent),
            want,
            1e-12
        ));
        assert!(
            close(expected_delay_exact(p, 2, Model::Independent), want, 1e-12),
            "F even: the models agree"
        );
        // correlated, xi = 0.5, exact: p(0) = p, p(1) = q * 0.5, p(2) = q * 0.25
        let want = (3.0 * p + 5.0 * q * 0.5 + 5.0 * q * 0.25) / (p + q * 0.5 + q * 0.25);
        assert!(close(
            expected_delay_exact(p, 2, Model::Correlated(0.5)),
            want,
            1e-12
        ));
        assert_eq!(fallback_burst(30), 31);
        assert_eq!(fallback_burst(15), 15);
    }

    #[test]
    fn exact_distributions_sum_to_one() {
        for model in [
            Model::Independent,
            Model::Correlated(0.5),
            Model::Correlated(0.9),
        ] {
            let s: f64 = (0..2000).map(|m| p_exact(m, 0.7, model)).sum();
            assert!(close(s, 1.0, 1e-9), "{model:?}: {s}");
            assert!(close(
                p_at_least(5, 0.7, model),
                (5..3000).map(|m| p_exact(m, 0.7, model)).sum::<f64>(),
                1e-9
            ));
        }
    }
}
