//! The random drive's force (issue 32 point 4): its rms and its Welch PSD per octave
//! band against the target PSD it was generated from.

use wearwork::analysis::spectrum::{band_power, welch};
use wearwork::dynamics::random_force::{Psd, RandomForce, RandomSpec};

/// The generated force over 200 s: rms within 2 % of √∫S df, and the Welch PSD's power
/// in every octave band inside the target's range within 10 % of ∫ S df over the band;
/// for a flat band and for a falling table, in x and y (independent: their correlation
/// below 0.05). Prints the measured errors.
#[test]
fn generated_force_has_its_target_rms_and_psd() {
    let dt = 1e-4;
    let flat = Psd::Band {
        lo_hz: 4.0,
        hi_hz: 64.0,
        rms_n: 1.5,
    };
    let table = Psd::Table(vec![(4.0, 0.2), (16.0, 0.2), (64.0, 0.002)]);
    let spec = RandomSpec {
        x: Some(flat.clone()),
        y: Some(table.clone()),
        lines: 256,
        coherence: 0.0,
    };
    let f = RandomForce::new(&spec, dt, 11, 0);
    let n = (200.0 / dt) as usize;
    let h = f.history(n);
    let fs = 1.0 / dt;
    for (dir, psd) in [(0usize, &flat), (1, &table)] {
        let x: Vec<f64> = h.iter().map(|p| if dir == 0 { p.0 } else { p.1 }).collect();
        let ms = x.iter().map(|v| v * v).sum::<f64>() / n as f64;
        let rms_err = ms.sqrt() / psd.variance().sqrt() - 1.0;
        println!("direction {dir}: rms error {:+.3} %", 100.0 * rms_err);
        assert!(rms_err.abs() < 0.02, "direction {dir}: rms error {rms_err}");
        // (the force as the kernel sees it, on the fine grid: segments of 6.6 s)
        let (fr, p) = welch(&x, fs, 1 << 16).unwrap();
        let mut lo = 4.0;
        while lo * 2.0 <= 64.0 + 1e-9 {
            let got = band_power(&fr, &p, lo, 2.0 * lo);
            let want = psd.band_variance(lo, 2.0 * lo);
            let err = got / want - 1.0;
            println!(
                "direction {dir}: octave {lo}–{} Hz: PSD power error {:+.2} %",
                2.0 * lo,
                100.0 * err
            );
            assert!(err.abs() < 0.10, "direction {dir} octave {lo}: {err}");
            lo *= 2.0;
        }
    }
    let (sx, sy, sxy) = h.iter().fold((0.0, 0.0, 0.0), |(a, b, c), p| {
        (a + p.0 * p.0, b + p.1 * p.1, c + p.0 * p.1)
    });
    let rho = sxy / (sx * sy).sqrt();
    println!("x–y correlation {rho:+.4}");
    assert!(rho.abs() < 0.05, "{rho}");
}

/// A narrow band at the top of the range, where the linear interpolation between coarse
/// times loses most (gain sinc²(f h), about 0.95 at f h = 0.12): the fine force's rms
/// within 0.5 % of the target (without the gain divided out it is about 5 % low).
#[test]
fn interpolation_gain_is_divided_out() {
    let dt = 1e-4;
    let spec = RandomSpec {
        x: Some(Psd::Band {
            lo_hz: 60.0,
            hi_hz: 64.0,
            rms_n: 1.0,
        }),
        y: None,
        lines: 4,
        coherence: 0.0,
    };
    let f = RandomForce::new(&spec, dt, 5, 2);
    let h = f.every as f64 * dt;
    assert!(
        64.0 * h > 0.1,
        "coarse step {h} s: the test needs f h near 1/8"
    );
    let n = (100.0 / dt) as usize;
    let ms = f.history(n).iter().map(|p| p.0 * p.0).sum::<f64>() / n as f64;
    let err = ms.sqrt() - 1.0;
    println!(
        "narrow band at f h = {:.3}: rms error {:+.3} %",
        62.0 * h,
        100.0 * err
    );
    assert!(err.abs() < 0.005, "{err}");
}
