//! Times one 16-s paper sample (case 1 nominal) without history or energy bookkeeping:
//! `cargo run --release --example time_sample`.
use std::time::Instant;
use wearwork::dynamics::{self, NoHistory, Options};
use wearwork::study::{self, DELAUNE2000};

fn main() {
    let s = study::load_str(DELAUNE2000, "delaune2000.yaml").expect("embedded study parses");
    let p = s
        .case("case1", &[])
        .expect("case1 resolves")
        .nominal_params();
    let (steps, _) = p.time.steps();
    let mut best = f64::INFINITY;
    let mut w = 0.0;
    for _ in 0..10 {
        let t0 = Instant::now();
        let r = dynamics::simulate(&p, &Options::default(), &mut NoHistory).expect("sample runs");
        best = best.min(t0.elapsed().as_secs_f64());
        w = r.outputs.wbar_w;
    }
    println!(
        "one 16-s sample: {:.1} ms (best of 10), {:.1} ns per step, {steps} steps, W̄ = {:.4} mW",
        best * 1e3,
        best * 1e9 / steps as f64,
        w * 1e3
    );
}
