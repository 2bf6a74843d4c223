//! The whirl force balance (`analysis::whirl`, docs/MODEL.md §9.13) against simulated
//! samples of the paper study's case 2, and the regime rule on a one-directional drive.

use wearwork::analysis::whirl::{Sense, predicted_whirl_normal_force};
use wearwork::dynamics::{self, NoHistory, Options, Params, Regime};
use wearwork::study::{self, parse_sets};

/// Case 2 of the paper study with `sets`, at inputs spread over Table 2's ranges (a
/// deterministic pattern: μ and g on a grid, f, β, x, y alternating between their ends).
fn case2_samples(sets: &[&str], n: usize) -> Vec<Params> {
    // The reading the force balance was verified on (docs/MODEL.md §9.13): the phi_contact
    // = 1 hybrid basis of studies/rig_hybrid.yaml, elastic impacts. On the paper study's
    // present reading (max |phi|, support at 320 mm) the balance misses by up to 12 %
    // (r = 20 mm, C_c = 0), and the report then says nothing of it.
    let text = std::fs::read_to_string("studies/rig_hybrid.yaml").unwrap();
    let s = study::load_str(&text, "rig_hybrid.yaml").unwrap();
    // with the paper study's whirl criterion (regimes.whirl_above, a stated assumption)
    let sets: Vec<String> = sets
        .iter()
        .copied()
        .chain([
            "regimes.whirl_above=0.98",
            "regimes.whirl_contact_above=0.25",
        ])
        .map(|x| x.to_string())
        .collect();
    let rc = s.case("case2", &parse_sets(&sets).unwrap()).unwrap();
    let names: Vec<&str> = rc.vars.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["f", "beta", "mu", "x", "y", "g"]);
    (0..n)
        .map(|i| {
            let u = |k: usize| ((i * k) % n) as f64 / (n - 1).max(1) as f64;
            let side = |k: usize| if (i / k).is_multiple_of(2) { -1.0 } else { 1.0 };
            rc.params(&[
                14.9 + 0.25 * side(1),
                10.0 * side(2),
                0.15 + 0.15 * u(1),
                0.045e-3 * side(3) * u(5),
                0.045e-3 * side(4) * u(7),
                0.85e-3 + 0.15e-3 * u(3),
            ])
            .unwrap()
        })
        .collect()
}

/// The predicted mean normal force of a whirl against the simulated mean normal force
/// over all time (`fn_mean_all_n`) of every rubbing and impact-sliding sample, at four
/// gyration radii. Tolerance 5 % per sample: the balance keeps only the first harmonic
/// (it drops the 2ω modulation of F_n that the other-sense drive component causes, the
/// support offset's second-order effect and the losses of contact); over 1600 samples of
/// case 2 at r = 20, 30, 40, 60 mm (400 each, the paper's 16 s) the largest deviation
/// was 3.3 % among rubbing samples and 4.8 % among impact-sliding ones, the median
/// under 3.5 %; the median deviation of the rubbing samples was −1.8 % at 20 mm and
/// within ±1.2 % at the others. The median over the rubbing samples here must be within
/// 3 %.
#[test]
fn whirl_force_balance_predicts_the_simulated_mean_normal_force() {
    let mut rubbing = 0;
    for r in ["0.02", "0.03", "0.04", "0.06"] {
        let ps = case2_samples(&[&format!("drive.r={r}")], 24);
        let refs: Vec<&Params> = ps.iter().collect();
        let runs = dynamics::simulate_batch(&refs);
        let mut devs = Vec::new();
        for (p, run) in ps.iter().zip(runs) {
            let o = run.unwrap().outputs;
            if !matches!(o.regime, Regime::Rubbing | Regime::ImpactSliding) {
                continue;
            }
            let sense = Sense::of_turns(o.orbit_turns_per_cycle);
            let w = predicted_whirl_normal_force(
                &p.basis,
                &p.drive,
                &p.contact,
                p.friction.mu_d,
                sense,
            )
            .expect("a whirl exists");
            let dev = (o.fn_mean_all_n - w.total_n) / w.total_n;
            assert!(
                dev.abs() < 0.05,
                "r = {r} m, {:?}, μ {:.3}: simulated {:.3} N, predicted {:.3} N ({:+.1} %)",
                o.regime,
                p.friction.mu_d,
                o.fn_mean_all_n,
                w.total_n,
                100.0 * dev
            );
            // the terms add up, and θ is a real angle
            assert!((w.structure_n + w.drive_n - w.total_n).abs() < 1e-12 * w.total_n);
            assert!(w.cos_theta > 0.0 && w.cos_theta <= 1.0);
            if o.regime == Regime::Rubbing {
                devs.push(dev);
                // case 2's drive turns backward (m2 > m1): so does its whirl
                assert_eq!(sense, Sense::Backward);
            }
        }
        rubbing += devs.len();
        if !devs.is_empty() {
            devs.sort_by(|a, b| a.total_cmp(b));
            let med = devs[devs.len() / 2];
            assert!(
                med.abs() < 0.03,
                "r = {r} m: median deviation {:+.2} %",
                100.0 * med
            );
        }
    }
    assert!(rubbing >= 30, "only {rubbing} rubbing samples");
}

/// A one-directional drive (m1 = m2, β = 0, support centred) shakes the tube along x:
/// it strikes the ring square on and rebounds without sliding, so its short contacts
/// stick throughout (stick fraction 1). That is impacting, not sticking (docs/MODEL.md
/// §4.5: sticking needs a lasting contact).
#[test]
fn a_one_directional_drive_is_impacting_not_sticking() {
    // The reading the force balance was verified on (docs/MODEL.md §9.13): the phi_contact
    // = 1 hybrid basis of studies/rig_hybrid.yaml, elastic impacts. On the paper study's
    // present reading (max |phi|, support at 320 mm) the balance misses by up to 12 %
    // (r = 20 mm, C_c = 0), and the report then says nothing of it.
    let text = std::fs::read_to_string("studies/rig_hybrid.yaml").unwrap();
    let s = study::load_str(&text, "rig_hybrid.yaml").unwrap();
    let sets: Vec<String> = ["drive.m1=0.0075", "drive.m2=0.0075", "beta=0", "x=0", "y=0"]
        .iter()
        .map(|x| x.to_string())
        .collect();
    let mut p = s
        .case("case2", &parse_sets(&sets).unwrap())
        .unwrap()
        .nominal_params();
    assert_eq!(p.drive.eccentric().unwrap().beta_rad, 0.0);
    p.time.t_end = 4.0;
    p.time.t_avg = 2.0;
    let o = dynamics::simulate(&p, &Options::default(), &mut NoHistory)
        .unwrap()
        .outputs;
    let r = &p.regimes;
    assert!(o.impacts_per_cycle >= 1.0, "{o:?}");
    assert!(o.contact_fraction > r.no_contact_below && o.contact_fraction < r.rubbing_above);
    // the case the old order (sticking first) misnamed
    assert!(o.stick_fraction >= r.sticking_above, "{o:?}");
    assert!(o.orbit_turns_per_cycle.abs() < 0.1, "{o:?}");
    assert_eq!(o.regime, Regime::Impacting, "{o:?}");
}
