//! Times the analysis pieces on 400 synthetic W̄ values: `cargo run --release --example time_analysis`.
use std::time::Instant;
use wearwork::analysis::{convergence, modes, pdf, sensitivity};
use wearwork::rng::{open01, stream};

fn main() {
    let mut rng = stream(1, "t", 0);
    let y: Vec<f64> = (0..400).map(|_| 100.0 + 50.0 * open01(&mut rng)).collect();
    let x: Vec<f64> = (0..400).map(|_| open01(&mut rng)).collect();
    let t = Instant::now();
    let k = pdf::kde(&y, pdf::Bandwidth::Isj, 512);
    println!("kde isj {:?}", t.elapsed());
    let t = Instant::now();
    let _ = modes::kde_modes(&k, 0.05);
    let _ = modes::dip(&y);
    println!("modes+dip {:?}", t.elapsed());
    let t = Instant::now();
    let _ = modes::dip_p_value(&y, 1000, 0);
    println!("dip p (1000) {:?}", t.elapsed());
    let t = Instant::now();
    let _ = sensitivity::spearman_ci(&x, &y, 500, 0.95, 0);
    println!("spearman ci (500) {:?}", t.elapsed());
    let t = Instant::now();
    let _ = sensitivity::s1_given_data(&x, &y, None);
    let _ = sensitivity::prcc(&[x.clone(), x.clone()], &y);
    println!("s1+prcc {:?}", t.elapsed());
    let t = Instant::now();
    let _ = convergence::convergence(&y, 500, 0);
    println!("convergence (500) {:?}", t.elapsed());
}
