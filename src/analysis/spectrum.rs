//! Power spectral density estimates of a sampled signal: Welch's method (P. D. Welch
//! 1967, "The use of fast Fourier transform for the estimation of power spectra", IEEE
//! Trans. Audio Electroacoust. 15(2)) — Hann-windowed segments overlapping by half, each
//! segment's periodogram, averaged — and the power in a band of the estimate. Used to
//! hold a random drive's generated force to its target PSD (docs/MODEL.md §2.2a).
//!
//! One-sided density in units² per Hz: for segment x_0…x_{L−1} at sampling rate f_s with
//! window w, P_k = 2 |Σ w_n x_n e^{−2πikn/L}|² / (f_s Σ w_n²) for 0 < k < L/2 (the
//! factor 2 folding the negative frequencies; 1 at k = 0 and k = L/2), so that
//! Σ_k P_k f_s/L is the signal's mean square. The transform is the kernel density
//! estimate's ([`super::pdf::fft`]).

use super::pdf::fft;

/// Welch's estimate of the one-sided PSD of `x` sampled at `fs` (Hz), segments of `seg`
/// points (a power of 2, at most `x.len()`): the frequencies k f_s/seg (Hz) and the
/// density at each (units²/Hz). None when `seg` is not a power of 2 of at least 4 or
/// the signal is shorter than one segment.
pub fn welch(x: &[f64], fs: f64, seg: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    if seg < 4 || !seg.is_power_of_two() || x.len() < seg {
        return None;
    }
    let w: Vec<f64> = (0..seg)
        .map(|n| {
            let s = (std::f64::consts::PI * n as f64 / seg as f64).sin();
            s * s
        })
        .collect();
    let wss: f64 = w.iter().map(|v| v * v).sum();
    let half = seg / 2;
    let mut acc = vec![0.0; half + 1];
    let mut count = 0usize;
    let mut start = 0;
    let (mut re, mut im) = (vec![0.0; seg], vec![0.0; seg]);
    while start + seg <= x.len() {
        for n in 0..seg {
            re[n] = w[n] * x[start + n];
            im[n] = 0.0;
        }
        fft(&mut re, &mut im);
        for (k, a) in acc.iter_mut().enumerate() {
            let fold = if k == 0 || k == half { 1.0 } else { 2.0 };
            *a += fold * (re[k] * re[k] + im[k] * im[k]) / (fs * wss);
        }
        count += 1;
        start += half;
    }
    let f = (0..=half).map(|k| k as f64 * fs / seg as f64).collect();
    Some((f, acc.into_iter().map(|a| a / count as f64).collect()))
}

/// The power of a PSD estimate (`f`, `p` from [`welch`]) in [lo, hi): Σ p_k Δf over the
/// bins whose frequency lies in it (units²).
pub fn band_power(f: &[f64], p: &[f64], lo: f64, hi: f64) -> f64 {
    let df = if f.len() > 1 { f[1] - f[0] } else { 0.0 };
    f.iter()
        .zip(p)
        .filter(|(fk, _)| **fk >= lo && **fk < hi)
        .map(|(_, pk)| pk * df)
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The FFT against the direct sum (1e-9), and a sine's Welch power is its mean square
    /// A²/2 (1e-3 with the Hann window's leakage summed over the band around it); white
    /// noise of variance σ² has density 2σ²/f_s.
    #[test]
    fn welch_gives_known_powers() {
        let n = 64;
        let x: Vec<f64> = (0..n).map(|i| ((i * i) % 17) as f64 - 8.0).collect();
        let (mut re, mut im) = (x.clone(), vec![0.0; n]);
        fft(&mut re, &mut im);
        for k in 0..n {
            let (mut a, mut b) = (0.0, 0.0);
            for (m, xm) in x.iter().enumerate() {
                let t = -std::f64::consts::TAU * (k * m) as f64 / n as f64;
                a += xm * t.cos();
                b += xm * t.sin();
            }
            assert!(
                (re[k] - a).abs() < 1e-9 && (im[k] - b).abs() < 1e-9,
                "bin {k}"
            );
        }
        let fs = 1000.0;
        let x: Vec<f64> = (0..65536)
            .map(|i| 3.0 * (std::f64::consts::TAU * 101.3 * i as f64 / fs).cos())
            .collect();
        let (f, p) = welch(&x, fs, 1024).unwrap();
        let pw = band_power(&f, &p, 90.0, 110.0);
        assert!((pw - 4.5).abs() < 4.5e-3, "{pw}");
        let mut r = crate::rng::stream(3, "welch-test", 0);
        let noise: Vec<f64> = (0..1 << 17)
            .map(|_| crate::rng::open01(&mut r) - 0.5)
            .collect();
        let (f, p) = welch(&noise, fs, 256).unwrap();
        let var = 1.0 / 12.0;
        let mean_density = band_power(&f, &p, 50.0, 450.0) / 400.0;
        assert!(
            (mean_density / (2.0 * var / fs) - 1.0).abs() < 0.02,
            "{mean_density}"
        );
        assert!(welch(&x, fs, 1000).is_none());
    }
}
