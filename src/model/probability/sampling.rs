//! The samples of the spreads: a seeded design on the unit cube, and each spread's quantile.
//!
//! The design comes in batches of [`BATCH`] points. In a Latin hypercube (McKay, Beckman &
//! Conover 1979) each batch cuts every dimension into [`BATCH`] equal strata and puts one point
//! in each, the strata paired at random between dimensions; [`Design::Random`] is plain Monte
//! Carlo. Every batch has its own generator, seeded from the seed and the batch number, so a
//! sample's numbers depend on the seed and its index only: the first 64 samples of a run of
//! 500 are the 64 samples of a run of 64, natively and in wasm alike (all arithmetic here is
//! IEEE and `libm`'s, the same on both), and a map refined batch by batch ends where one
//! computed at once does. Each point of a Latin hypercube is uniform on the cube, so a batch
//! cut short is still unbiased.
//!
//! The normal is truncated to the field's valid range by inverting its distribution function
//! within it: x = μ + σ·Φ⁻¹(Φ(a) + u·(Φ(b) − Φ(a))), a = (min − μ)/σ, b = (max − μ)/σ.

use crate::scenario::spread::{Spread, Target};
use serde::Serialize;

/// Points per batch of the design.
pub const BATCH: usize = 64;

/// How the unit cube is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Design {
    /// Latin hypercube in batches of [`BATCH`] (the default: it converges faster here,
    /// `examples/convergence.rs`).
    #[default]
    LatinHypercube,
    /// Independent uniform points.
    Random,
}

impl Design {
    pub fn as_str(self) -> &'static str {
        match self {
            Design::LatinHypercube => "latin_hypercube",
            Design::Random => "random",
        }
    }

    pub fn parse(s: &str) -> Option<Design> {
        [Design::LatinHypercube, Design::Random]
            .into_iter()
            .find(|d| d.as_str() == s.trim())
    }
}

/// SplitMix64's finaliser (Steele, Lea & Flood 2014): a batch's seed from the run's seed.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The points of batch `batch` of the design, `BATCH` rows of `dims` coordinates in [0, 1).
pub fn batch_points(design: Design, seed: u64, batch: usize, dims: usize) -> Vec<Vec<f64>> {
    let mut rng = fastrand::Rng::with_seed(mix(seed ^ mix(batch as u64)));
    let mut points = vec![vec![0.0; dims]; BATCH];
    match design {
        Design::LatinHypercube => {
            let mut strata: Vec<usize> = (0..BATCH).collect();
            for d in 0..dims {
                // Fisher–Yates with `u32` draws: `Rng::shuffle` draws `usize`, 32 bits in wasm
                // and 64 natively, which would give the two different designs.
                for i in (1..BATCH).rev() {
                    strata.swap(i, rng.u32(..=i as u32) as usize);
                }
                for (row, &k) in points.iter_mut().zip(&strata) {
                    row[d] = (k as f64 + rng.f64()) / BATCH as f64;
                }
            }
        }
        Design::Random => {
            for row in &mut points {
                for x in row.iter_mut() {
                    *x = rng.f64();
                }
            }
        }
    }
    points
}

/// The standard normal distribution function Φ(z) = ½·erfc(−z/√2).
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// The standard normal quantile Φ⁻¹(p): Acklam's rational approximation (relative error
/// 1.15·10⁻⁹), then one Halley step on Φ, which takes it to about machine precision.
/// Φ⁻¹(0) = −∞ and Φ⁻¹(1) = +∞.
pub fn normal_quantile(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const LOW: f64 = 0.02425;
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    let x = if p < LOW {
        tail(libm::sqrt(-2.0 * libm::log(p)))
    } else if p <= 1.0 - LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail(libm::sqrt(-2.0 * libm::log(1.0 - p)))
    };
    // Halley's step: e = Φ(x) − p, u = e·√(2π)·exp(x²/2), x ← x − u/(1 + x·u/2).
    let e = normal_cdf(x) - p;
    let u = e * libm::sqrt(2.0 * std::f64::consts::PI) * libm::exp(0.5 * x * x);
    x - u / (1.0 + 0.5 * x * u)
}

/// The value of a spread at unit coordinate `u`, about `value` (a field's value; 0 for the
/// strength scatter), within the target's range.
pub fn quantile(spread: &Spread, target: Target, value: f64, u: f64) -> f64 {
    let (lo, hi) = target.range();
    let x = match spread {
        Spread::Normal(n) if n.sd == 0.0 => value,
        Spread::Normal(n) => {
            let (pa, pb) = (normal_cdf((lo - value) / n.sd), normal_cdf((hi - value) / n.sd));
            value + n.sd * normal_quantile(pa + u * (pb - pa))
        }
        Spread::Uniform(r) => r.low + u * (r.high - r.low),
    };
    x.clamp(lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::fields;

    #[test]
    fn quantile_inverts_the_distribution_function() {
        for &p in &[
            1e-12,
            1e-6,
            0.001,
            0.02,
            0.1,
            0.3,
            0.5,
            0.7,
            0.9,
            0.975,
            0.999,
            1.0 - 1e-9,
        ] {
            let x = normal_quantile(p);
            let back = normal_cdf(x);
            assert!((back - p).abs() <= 1e-13 + 1e-9 * p, "p {p}: Φ(Φ⁻¹(p)) = {back}");
        }
        // The textbook points.
        assert!((normal_quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-12);
        assert!((normal_cdf(1.0) - 0.841_344_746_068_542_9).abs() < 1e-14);
    }

    #[test]
    fn latin_hypercube_puts_one_point_in_each_stratum() {
        let pts = batch_points(Design::LatinHypercube, 7, 3, 4);
        for d in 0..4 {
            let mut strata: Vec<usize> = pts.iter().map(|r| (r[d] * BATCH as f64) as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..BATCH).collect::<Vec<_>>(), "dimension {d}");
        }
        // Reproducible, and the batches differ.
        assert_eq!(pts, batch_points(Design::LatinHypercube, 7, 3, 4));
        assert_ne!(pts, batch_points(Design::LatinHypercube, 7, 4, 4));
        assert_ne!(pts, batch_points(Design::LatinHypercube, 8, 3, 4));
    }

    #[test]
    fn truncated_normal_stays_in_range_and_keeps_its_median() {
        let t = Target::Field(fields::find("sensitivity").expect("a field"));
        let n = Spread::normal(2.0);
        let (lo, hi) = t.range();
        // Near the bottom of the range the truncation shows: the median is above the value.
        for u in [0.0, 1e-9, 0.25, 0.5, 0.75, 1.0 - 1e-12, 1.0] {
            let x = quantile(&n, t, 1.5, u);
            assert!((lo..=hi).contains(&x), "{x}");
        }
        assert!(quantile(&n, t, 1.5, 0.5) > 1.5);
        // Far from the bounds the median is the value.
        assert!((quantile(&n, t, 50.0, 0.5) - 50.0).abs() < 1e-9);
        assert_eq!(quantile(&Spread::normal(0.0), t, 4.0, 0.3), 4.0);
        assert_eq!(quantile(&Spread::uniform(2.0, 6.0), t, 4.0, 0.25), 3.0);
    }
}
