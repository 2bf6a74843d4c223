//! The distributions of random variables (`random:` of a study case) and their inverse
//! cumulative distribution functions: a design point u ∈ (0, 1) becomes a value.
//!
//! Normal quantile: Acklam's rational approximation (relative error 1.15e-9) refined by one
//! Halley step on Φ(x) − p with Φ from `libm::erfc` (musl's, < 1 ulp), which brings it to
//! double precision. Truncated normal by inversion between Φ(a) and Φ(b); lognormal as
//! exp of a normal; triangular and discrete in closed form.

use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, SQRT_2};

/// A probability distribution of one random variable, in the variable's own unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// Uniform on [min, max] (the paper's choice).
    Uniform(Bounds),
    /// Normal with mean and standard deviation.
    Normal(NormalSpec),
    /// Normal restricted to [min, max].
    TruncatedNormal(TruncatedNormalSpec),
    /// exp(N(mu, sigma²)): mu and sigma are those of the logarithm.
    Lognormal(LognormalSpec),
    /// Triangular on [min, max] with its peak at mode.
    Triangular(TriangularSpec),
    /// Equally likely values.
    Discrete(DiscreteSpec),
    /// A fixed value.
    Fixed(f64),
}

/// Bounds of a uniform distribution (variable's unit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// Parameters of a normal distribution (variable's unit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormalSpec {
    /// Mean μ.
    pub mean: f64,
    /// Standard deviation σ.
    pub sd: f64,
}

/// Parameters of a normal distribution truncated to [min, max] (variable's unit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TruncatedNormalSpec {
    /// Mean μ of the untruncated normal.
    pub mean: f64,
    /// Standard deviation σ of the untruncated normal.
    pub sd: f64,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// Parameters of a lognormal distribution: those of the logarithm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LognormalSpec {
    /// Mean μ of the logarithm.
    pub mu: f64,
    /// Standard deviation σ of the logarithm.
    pub sigma: f64,
}

/// Parameters of a triangular distribution (variable's unit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TriangularSpec {
    /// Lower bound.
    pub min: f64,
    /// Most likely value (the peak).
    pub mode: f64,
    /// Upper bound.
    pub max: f64,
}

/// Values of a discrete distribution, each equally likely.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiscreteSpec {
    /// The values (variable's unit).
    pub values: Vec<f64>,
}

impl Distribution {
    /// The value a variable takes when not sampled: its median (the mid-range for uniform).
    pub fn nominal(&self) -> f64 {
        match self {
            Distribution::Uniform(b) => 0.5 * (b.min + b.max),
            _ => self.quantile(0.5),
        }
    }

    /// Short description, e.g. `uniform [0.15, 0.3]` (very small or large numbers in
    /// exponent form: `fixed 2e-15`).
    pub fn describe(&self) -> String {
        let n = |x: f64| {
            if x != 0.0 && !(1e-3..1e6).contains(&x.abs()) {
                format!("{x:e}")
            } else {
                format!("{x}")
            }
        };
        match self {
            Distribution::Uniform(b) => format!("uniform [{}, {}]", n(b.min), n(b.max)),
            Distribution::Normal(d) => format!("normal (mean {}, sd {})", n(d.mean), n(d.sd)),
            Distribution::TruncatedNormal(t) => {
                format!(
                    "truncated normal (mean {}, sd {}) on [{}, {}]",
                    n(t.mean),
                    n(t.sd),
                    n(t.min),
                    n(t.max)
                )
            }
            Distribution::Lognormal(l) => {
                format!("lognormal (mu {}, sigma {} of the log)", l.mu, l.sigma)
            }
            Distribution::Triangular(t) => {
                format!("triangular [{}, {}] peak {}", n(t.min), n(t.max), n(t.mode))
            }
            Distribution::Discrete(d) => format!(
                "one of [{}]",
                d.values
                    .iter()
                    .map(|x| n(*x))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Distribution::Fixed(v) => format!("fixed {}", n(*v)),
        }
    }
}

/// Standard normal CDF Φ(x) = ½ erfc(−x/√2).
pub fn norm_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / SQRT_2)
}

/// Standard normal density.
pub fn norm_pdf(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * PI).sqrt()
}

/// Standard normal quantile Φ⁻¹(p), p ∈ (0, 1).
// Coefficients as published by Acklam (trailing zeros kept).
#[allow(clippy::excessive_precision)]
pub fn norm_quantile(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    const A: [f64; 6] = [
        -3.969683028665376e+01,
        2.209460984245205e+02,
        -2.759285104469687e+02,
        1.383577518672690e+02,
        -3.066479806614716e+01,
        2.506628277459239e+00,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e+01,
        1.615858368580409e+02,
        -1.556989798598866e+02,
        6.680131188771972e+01,
        -1.328068155288572e+01,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-03,
        -3.223964580411365e-01,
        -2.400758277161838e+00,
        -2.549732539343734e+00,
        4.374664141464968e+00,
        2.938163982698783e+00,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-03,
        3.224671290700398e-01,
        2.445134137142996e+00,
        3.754408661907416e+00,
    ];
    const P_LOW: f64 = 0.02425;
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    let x = if p < P_LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p <= 1.0 - P_LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    };
    // one Halley step: e = Φ(x) − p (computed in the smaller tail for accuracy)
    let e = if x < 0.0 {
        0.5 * libm::erfc(-x / SQRT_2) - p
    } else {
        (1.0 - p) - 0.5 * libm::erfc(x / SQRT_2)
    };
    let u = e * (2.0 * PI).sqrt() * (0.5 * x * x).exp();
    x - u / (1.0 + 0.5 * x * u)
}

impl Distribution {
    /// The value at design point u ∈ (0, 1): the inverse CDF.
    pub fn quantile(&self, u: f64) -> f64 {
        match self {
            Distribution::Uniform(b) => b.min + u * (b.max - b.min),
            Distribution::Normal(n) => n.mean + n.sd * norm_quantile(u),
            Distribution::TruncatedNormal(t) => {
                let (a, b) = ((t.min - t.mean) / t.sd, (t.max - t.mean) / t.sd);
                let (fa, fb) = (norm_cdf(a), norm_cdf(b));
                let z = if fb - fa > 1e-300 {
                    norm_quantile(fa + u * (fb - fa))
                } else {
                    a + u * (b - a)
                };
                (t.mean + t.sd * z).clamp(t.min, t.max)
            }
            Distribution::Lognormal(l) => (l.mu + l.sigma * norm_quantile(u)).exp(),
            Distribution::Triangular(t) => {
                let (a, c, b) = (t.min, t.mode, t.max);
                let fc = (c - a) / (b - a);
                if u < fc {
                    a + (u * (b - a) * (c - a)).sqrt()
                } else {
                    b - ((1.0 - u) * (b - a) * (b - c)).sqrt()
                }
            }
            Distribution::Discrete(d) => {
                let n = d.values.len();
                let i = ((u * n as f64) as usize).min(n.saturating_sub(1));
                d.values.get(i).copied().unwrap_or(f64::NAN)
            }
            Distribution::Fixed(v) => *v,
        }
    }

    /// Analytic mean and variance (for tests and the report).
    pub fn mean_variance(&self) -> (f64, f64) {
        match self {
            Distribution::Uniform(b) => (0.5 * (b.min + b.max), (b.max - b.min).powi(2) / 12.0),
            Distribution::Normal(n) => (n.mean, n.sd * n.sd),
            Distribution::TruncatedNormal(t) => {
                let (a, b) = ((t.min - t.mean) / t.sd, (t.max - t.mean) / t.sd);
                let z = norm_cdf(b) - norm_cdf(a);
                let (pa, pb) = (norm_pdf(a), norm_pdf(b));
                let m = t.mean + t.sd * (pa - pb) / z;
                let v = t.sd * t.sd * (1.0 + (a * pa - b * pb) / z - ((pa - pb) / z).powi(2));
                (m, v)
            }
            Distribution::Lognormal(l) => {
                let s2 = l.sigma * l.sigma;
                (
                    (l.mu + 0.5 * s2).exp(),
                    (s2.exp() - 1.0) * (2.0 * l.mu + s2).exp(),
                )
            }
            Distribution::Triangular(t) => {
                let (a, c, b) = (t.min, t.mode, t.max);
                (
                    (a + b + c) / 3.0,
                    (a * a + b * b + c * c - a * b - a * c - b * c) / 18.0,
                )
            }
            Distribution::Discrete(d) => {
                let n = d.values.len() as f64;
                let m = d.values.iter().sum::<f64>() / n;
                (m, d.values.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n)
            }
            Distribution::Fixed(v) => (*v, 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantile_is_double_precision() {
        // reference values (R: qnorm)
        for (p, x) in [
            (0.975, 1.959963984540054),
            (0.5, 0.0),
            (0.841344746068543, 1.0),
            (1e-10, -6.361340902404056),
            (0.999, 3.090232306167814),
        ] {
            assert!(
                (norm_quantile(p) - x).abs() < 1e-12,
                "p = {p}: {} vs {x}",
                norm_quantile(p)
            );
        }
        for i in 1..1000 {
            let p = i as f64 / 1000.0;
            assert!(
                (norm_cdf(norm_quantile(p)) - p).abs() < 1e-15,
                "round trip at {p}"
            );
        }
    }
}
