//! `wearwork modes --fit` as a table: the measured modes beside the model as written and
//! each fit, the fitted unknowns with their bounds, and what the fit leaves open (pure
//! text of the runner's [`FitReport`]).

use crate::rig::beam::fit::{self as beamfit, Evaluation};
use crate::runner::fit::FitReport;
use crate::study::schema::Study;
use std::fmt::Write as _;

fn norm_name(n: crate::rig::beam::Normalisation) -> &'static str {
    match n {
        crate::rig::beam::Normalisation::Contact => "contact",
        crate::rig::beam::Normalisation::MaxAbs => "max_abs",
        crate::rig::beam::Normalisation::UnitMass => "unit_mass",
    }
}

fn pct(e: Option<f64>) -> String {
    e.map(|e| format!("{:+.1}", 100.0 * e))
        .unwrap_or_else(|| "-".into())
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "-".into())
}

/// Per-mode comparison of several evaluations side by side (one column group each).
fn side_by_side(o: &mut String, evals: &[&Evaluation]) {
    let Some(first) = evals.first() else {
        return;
    };
    let _ = write!(o, "{:>4} {:>9} {:>8}", "mode", "f meas", "m meas");
    for e in evals {
        let _ = write!(
            o,
            " | {:<9} {:>9} {:>7} {:>8} {:>7}",
            norm_name(e.normalisation),
            "f (Hz)",
            "Δf (%)",
            "m (kg)",
            "Δm (%)"
        );
    }
    o.push('\n');
    for (i, r) in first.rows.iter().enumerate() {
        let _ = write!(
            o,
            "{:>4} {:>9.2} {:>8}",
            r.mode,
            r.f_measured,
            opt(r.m_measured, 3)
        );
        for e in evals {
            let x = &e.rows[i];
            let _ = write!(
                o,
                " | {:<9} {:>9.2} {:>7} {:>8.3} {:>7}",
                "",
                x.f_model,
                pct(Some(x.f_error)),
                x.m_model,
                pct(x.m_error)
            );
        }
        o.push('\n');
    }
    let _ = write!(o, "{:>4} {:>9} {:>8}", "RMS", "", "");
    for e in evals {
        let _ = write!(
            o,
            " | {:<9} {:>9} {:>7.1} {:>8} {:>7.1}",
            format!("{:.1} %", 100.0 * e.rms),
            "",
            100.0 * e.rms_f,
            "",
            100.0 * e.rms_m
        );
    }
    o.push('\n');
}

/// `modes --fit`: the comparisons and the fits as text.
pub fn fit_table(study: &Study, case: Option<&str>, r: &FitReport) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "model updating of `{}`{} ({}): the beam model's lowest {} modes against the measured table, by relative error; RMS over frequencies and masses together",
        study.name,
        case.map(|c| format!(" case `{c}`")).unwrap_or_default(),
        r.block,
        r.current.first().map(|e| e.rows.len()).unwrap_or(0)
    );
    let _ = writeln!(
        o,
        "the simulation uses the study's values and rig.normalisation `{}`; the fit is a diagnostic only\n",
        r.study_normalisation
    );
    let _ = writeln!(o, "the study's model as written:");
    side_by_side(&mut o, &r.current.iter().collect::<Vec<_>>());
    let _ = writeln!(o, "\nbest fit under each normalisation:");
    side_by_side(
        &mut o,
        &r.fits.iter().map(|f| &f.evaluation).collect::<Vec<_>>(),
    );
    fit_shapes(&mut o, r);
    fit_unknowns(&mut o, r);
    fit_notes(&mut o, r);
    o
}

/// The fit table's shapes section: φ at the contact and at the drive of each mode, one
/// column pair per normalisation's best fit.
fn fit_shapes(o: &mut String, r: &FitReport) {
    let _ = writeln!(o, "\nshapes of the best fits (φ contact, φ drive):");
    let _ = write!(o, "{:>4}", "mode");
    for f in &r.fits {
        let _ = write!(
            o,
            " | {:<9} {:>10} {:>10}",
            norm_name(f.normalisation),
            "φ contact",
            "φ drive"
        );
    }
    o.push('\n');
    if let Some(first) = r.fits.first() {
        for i in 0..first.evaluation.rows.len() {
            let _ = write!(o, "{:>4}", i + 1);
            for f in &r.fits {
                let x = &f.evaluation.rows[i];
                let _ = write!(
                    o,
                    " | {:<9} {:>10.4} {:>10.4}",
                    "", x.phi_contact, x.phi_drive
                );
            }
            o.push('\n');
        }
    }
}

/// The fit table's unknowns section: each unknown's bounds and study value, then its
/// fitted value under each normalisation (`*min` / `*max` at a bound, `?` undetermined).
fn fit_unknowns(o: &mut String, r: &FitReport) {
    let _ = writeln!(
        o,
        "\nunknowns (the study's value, then the fitted value under each normalisation; * = at a bound):"
    );
    let _ = write!(
        o,
        "{:<36} {:>11} {:>11} {:>11}",
        "path", "min", "max", "study"
    );
    for f in &r.fits {
        let _ = write!(o, " {:>12}", norm_name(f.normalisation));
    }
    o.push('\n');
    if let Some(first) = r.fits.first() {
        for (j, u) in first.unknowns.iter().enumerate() {
            let _ = write!(
                o,
                "{:<36} {:>11.4e} {:>11.4e} {:>11.4e}",
                u.path, u.min, u.max, u.start
            );
            for f in &r.fits {
                let v = &f.unknowns[j];
                let flag = match v.at_bound {
                    Some(beamfit::Bound::Min) => "*min",
                    Some(beamfit::Bound::Max) => "*max",
                    None if v.undetermined => "?",
                    None => "",
                };
                let _ = write!(o, " {:>12}", format!("{:.4e}{flag}", v.value));
            }
            o.push('\n');
        }
    }
}

/// The fit table's closing notes: unknowns at a bound, unknowns the table does not
/// determine, how each normalisation's best fit was reached, and why the bounds are
/// what they are.
fn fit_notes(o: &mut String, r: &FitReport) {
    let at_bound: Vec<String> = r
        .fits
        .iter()
        .flat_map(|f| {
            f.unknowns.iter().filter_map(move |u| {
                u.at_bound.map(|b| {
                    format!(
                        "{} at its {} under {}",
                        u.path,
                        if b == beamfit::Bound::Min {
                            "min"
                        } else {
                            "max"
                        },
                        norm_name(f.normalisation)
                    )
                })
            })
        })
        .collect();
    if !at_bound.is_empty() {
        let _ = writeln!(
            o,
            "at a bound (the table asks for more than the bounds allow): {}",
            at_bound.join("; ")
        );
    }
    let loose: Vec<String> = r
        .fits
        .iter()
        .flat_map(|f| {
            f.unknowns
                .iter()
                .filter(|u| u.undetermined)
                .map(move |u| format!("{} under {}", u.path, norm_name(f.normalisation)))
        })
        .collect();
    if !loose.is_empty() {
        let _ = writeln!(
            o,
            "? not determined by the table (a tenth of its range moves the errors by < {:.1} %; choose it by other means): {}",
            100.0 * beamfit::UNDETERMINED,
            loose.join("; ")
        );
    }
    for f in &r.fits {
        let _ = writeln!(
            o,
            "{}: best of {} starts (start {}{}), reached by {} of them; {} beam solves",
            norm_name(f.normalisation),
            f.starts,
            f.best_start,
            if f.best_start == 0 {
                ", the study's values"
            } else {
                ""
            },
            f.starts_at_best,
            f.solves
        );
    }
    let _ = writeln!(o, "\nwhy these bounds:");
    if let Some(first) = r.fits.first() {
        for (u, why) in first.unknowns.iter().zip(&r.why) {
            let _ = writeln!(o, "  {}: {}", u.path, why);
        }
    }
}
