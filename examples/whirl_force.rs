//! The whirl force balance (`analysis::whirl`) against the samples of a run folder:
//! `cargo run --release --example whirl_force -- DIR CASE [-v]` prints, per regime, the
//! simulated mean normal force over all time and over contact time against the
//! prediction, and the sliding speeds.

use wearwork::analysis::whirl::{Sense, predicted_whirl_normal_force};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (dir, case) = (&args[1], &args[2]);
    let verbose = args.iter().any(|a| a == "-v");
    let dir = std::path::Path::new(dir);
    let s = wearwork::study::load_file(&dir.join("study.yaml")).expect("study");
    let rc = s.case(case, &[]).expect("case");
    let text = std::fs::read_to_string(dir.join(case).join("samples.csv")).expect("samples");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    // each variable's column (display unit) and the factor back to its study unit
    let cols: Vec<(usize, f64)> = rc
        .vars
        .iter()
        .map(|v| {
            head.iter()
                .position(|h| *h == v.name || h.starts_with(&format!("{}_", v.name)))
                .map(|i| (i, if head[i].ends_with("_mm") { 1e-3 } else { 1.0 }))
                .unwrap()
        })
        .collect();
    let mut by: std::collections::BTreeMap<String, Vec<[f64; 7]>> = Default::default();
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        if !f[col("error")].is_empty() {
            continue;
        }
        let v: Vec<f64> = cols
            .iter()
            .map(|(i, k)| f[*i].parse::<f64>().unwrap() * k)
            .collect();
        let p = rc.params(&v).unwrap();
        let num = |n: &str| f[col(n)].parse::<f64>().unwrap();
        let turns = num("orbit_turns_per_cycle");
        let sense = if turns.abs() > 0.5 {
            Sense::of_turns(turns)
        } else {
            Sense::Backward
        };
        let pred =
            predicted_whirl_normal_force(&p.basis, &p.drive, &p.contact, p.friction.mu_d, sense);
        let pr = pred.map(|w| w.total_n).unwrap_or(f64::NAN);
        let row = [
            pr,
            num("fn_mean_all_n"),
            num("fn_mean_n"),
            num("sliding_speed_m_s"),
            num("wbar_mw"),
            num("contact_fraction"),
            pred.map(|w| w.cos_theta).unwrap_or(f64::NAN),
        ];
        if verbose {
            println!(
                "{} {} turns {:+.3} mu {:.3} pred {:.3} (struct {:.3} drive {:.3} cos {:.3}) all {:.3} contact {:.3} cf {:.2}",
                f[0],
                f[col("regime")],
                turns,
                p.friction.mu_d,
                pr,
                pred.map(|w| w.structure_n).unwrap_or(f64::NAN),
                pred.map(|w| w.drive_n).unwrap_or(f64::NAN),
                row[6],
                row[1],
                row[2],
                row[5]
            );
        }
        by.entry(f[col("regime")].to_string())
            .or_default()
            .push(row);
    }
    let med = |mut x: Vec<f64>| {
        x.sort_by(|a, b| a.total_cmp(b));
        if x.is_empty() {
            f64::NAN
        } else {
            x[x.len() / 2]
        }
    };
    for (regime, rows) in &by {
        let r = |j: usize| rows.iter().map(|x| x[j]).collect::<Vec<f64>>();
        let dev = |j: usize| {
            rows.iter()
                .map(|x| (x[j] - x[0]) / x[0])
                .collect::<Vec<f64>>()
        };
        let mx = |v: Vec<f64>| v.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        println!(
            "{case} {regime}: n {} | pred median {:.3} N | sim all-time median {:.3} N (max |dev| {:.1} %, median dev {:+.2} %) | contact-time median {:.3} N (median dev {:+.1} %) | slide {:.4} m/s | W {:.1} mW | contact {:.2} | cos θ {:.3}",
            rows.len(),
            med(r(0)),
            med(r(1)),
            100.0 * mx(dev(1)),
            100.0 * med(dev(1)),
            med(r(2)),
            100.0 * med(dev(2)),
            med(r(3)),
            med(r(4)),
            med(r(5)),
            med(r(6))
        );
    }
}
