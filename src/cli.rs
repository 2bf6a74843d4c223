//! What the commands print: pure functions from results to text (file I/O stays in main).

use crate::dynamics::{self, HistoryRow, NoHistory, Options, Params, Run, VecHistory};
use crate::rig::ModalBasis;
use crate::study::schema::{Basis, MeasuredMode, Scalar};
use crate::study::{
    CaseSummary, Diagnostic, LoadedStudy, ResolvedCase, StudyError, build_basis, yaml,
};
use serde_json::json;
use std::fmt::Write;

/// `NAME=VALUE` arguments of `--set`.
pub fn parse_sets(args: &[String]) -> Result<Vec<(String, Scalar)>, StudyError> {
    args.iter()
        .map(|a| {
            let (k, v) = a.split_once('=').ok_or_else(|| {
                StudyError::Usage(format!("--set {a}: expected NAME=VALUE, e.g. --set mu=0.2 or --set friction.model=regularized"))
            })?;
            let k = k.trim();
            if k.is_empty() {
                return Err(StudyError::Usage(format!("--set {a}: the name before `=` is empty")));
            }
            let v = yaml::parse_scalar(v.trim()).map_err(|m| StudyError::Usage(format!("--set {a}: {m}")))?;
            Ok((k.to_string(), v))
        })
        .collect()
}

/// A friction law as written in studies.
pub fn friction_name(m: crate::study::schema::FrictionModel) -> &'static str {
    match m {
        crate::study::schema::FrictionModel::StickSlip => "stick_slip",
        crate::study::schema::FrictionModel::Regularized => "regularized",
    }
}

/// `check`: one line per case.
pub fn check_report(s: &LoadedStudy, cases: &[CaseSummary]) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{}: study `{}` is valid, {} case(s)",
        s.file,
        s.study.name,
        cases.len()
    );
    for c in cases {
        let _ = writeln!(
            o,
            "  {}: {} modes ({} coordinates), {} friction, dt {:.2e} s (stability limit {:.2e} s), {} steps per sample, random: {}",
            c.name,
            c.n_modes,
            2 * c.n_modes,
            friction_name(c.friction),
            c.dt,
            c.dt_limit,
            c.steps,
            if c.vars.is_empty() {
                "none".to_string()
            } else {
                c.vars.join(", ")
            }
        );
    }
    o
}

/// `modes`: the modal basis as a table (or JSON), with measured values for a beam source.
pub fn modes_report(
    s: &LoadedStudy,
    case: Option<&str>,
    as_json: bool,
) -> Result<String, StudyError> {
    let study = match case {
        Some(name) => s.case(name, &[])?.study,
        None => s.study.clone(),
    };
    let basis: ModalBasis = build_basis(&study).map_err(|(p, m)| StudyError::Invalid {
        file: s.file.clone(),
        diagnostics: vec![Diagnostic::new(&p, &m)],
    })?;
    if as_json {
        let arr: Vec<_> = basis
            .modes
            .iter()
            .map(|m| {
                json!({"f_hz": m.f_hz, "m_kg": m.m_kg, "k_n_per_m": m.k_n_per_m, "xi": m.xi,
                       "phi_contact": m.phi_contact, "phi_drive": m.phi_drive})
            })
            .collect();
        return Ok(serde_json::to_string_pretty(&arr).unwrap_or_default() + "\n");
    }
    let (source, measured): (&str, &[MeasuredMode]) = match &study.rig.basis {
        Basis::Tabulated(_) => ("tabulated", &[]),
        Basis::Beam(b) => ("beam finite elements", &b.measured),
        Basis::Hybrid(h) => ("hybrid (beam shapes, measured f, m, ξ)", &h.measured),
    };
    let mut o = String::new();
    let _ = writeln!(
        o,
        "modal basis of `{}`{}: {source}, normalisation {:?}",
        study.name,
        case.map(|c| format!(" case `{c}`")).unwrap_or_default(),
        study.rig.normalisation
    );
    let beam = matches!(study.rig.basis, Basis::Beam(_));
    let _ = write!(
        o,
        "{:>4} {:>10} {:>10} {:>12} {:>8} {:>12} {:>12}",
        "mode", "f (Hz)", "m (kg)", "k (N/m)", "ξ (%)", "φ contact", "φ drive"
    );
    if beam && !measured.is_empty() {
        let _ = write!(
            o,
            " {:>14} {:>8} {:>14}",
            "measured f", "Δf (%)", "measured m"
        );
    }
    o.push('\n');
    for (i, m) in basis.modes.iter().enumerate() {
        let _ = write!(
            o,
            "{:>4} {:>10.2} {:>10.4} {:>12.4e} {:>8.3} {:>12.5} {:>12.5}",
            i + 1,
            m.f_hz,
            m.m_kg,
            m.k_n_per_m,
            100.0 * m.xi,
            m.phi_contact,
            m.phi_drive
        );
        if beam && let Some(me) = measured.get(i) {
            let _ = write!(
                o,
                " {:>14.2} {:>+8.1} {:>14}",
                me.f_hz,
                100.0 * (m.f_hz - me.f_hz) / me.f_hz,
                me.m_kg
                    .map(|x| format!("{x:.4}"))
                    .unwrap_or_else(|| "-".into())
            );
        }
        o.push('\n');
    }
    Ok(o)
}

/// Which part of the run to keep as history.
#[derive(Debug, Clone, Copy)]
pub struct HistoryWindow {
    pub from: Option<f64>,
    pub to: Option<f64>,
    pub rows: usize,
}

/// One simulated sample with what was asked for.
pub struct Simulated {
    pub params: Params,
    pub run: Run,
    pub history: Option<Vec<HistoryRow>>,
}

/// Simulate a case at its nominal values (after `--set`), with the energy balance.
pub fn simulate_case(
    rc: &ResolvedCase,
    history: Option<HistoryWindow>,
) -> anyhow::Result<Simulated> {
    let params = rc.nominal_params();
    let opts = Options {
        energy: true,
        ..Default::default()
    };
    let (run, rows) = match history {
        None => (dynamics::simulate(&params, &opts, &mut NoHistory)?, None),
        Some(w) => {
            let from = w.from.unwrap_or(params.time.t_avg).max(0.0);
            let to = w.to.unwrap_or(params.time.t_end).min(params.time.t_end);
            if to <= from {
                anyhow::bail!("history window from {from} s to {to} s is empty");
            }
            let mut h = VecHistory::new(&params, from, to, w.rows);
            let run = dynamics::simulate(&params, &opts, &mut h)?;
            (run, Some(h.rows))
        }
    };
    Ok(Simulated {
        params,
        run,
        history: rows,
    })
}

/// History as CSV (SI units).
pub fn history_csv(rows: &[HistoryRow]) -> String {
    let mut o = String::from("t_s,u_x_m,u_y_m,f_n_n,f_t_n,v_t_m_s,state\n");
    for r in rows {
        let _ = writeln!(
            o,
            "{:.6},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{}",
            r.t, r.ux, r.uy, r.f_n, r.f_t, r.v_t, r.state
        );
    }
    o
}

/// `simulate --json`.
pub fn simulate_json(rc: &ResolvedCase, sim: &Simulated) -> String {
    let o = &sim.run.outputs;
    let mut v = serde_json::to_value(o).unwrap_or_default();
    if let Some(map) = v.as_object_mut() {
        map.insert("wbar_mw".into(), json!(o.wbar_w * 1e3));
        map.insert("case".into(), json!(rc.name));
        map.insert(
            "inputs".into(),
            serde_json::to_value(&sim.params).unwrap_or_default(),
        );
        map.insert(
            "stability_limit_s".into(),
            json!(sim.params.stability_limit()),
        );
        if let Some(e) = &sim.run.energy {
            let mut ev = serde_json::to_value(e).unwrap_or_default();
            if let Some(m) = ev.as_object_mut() {
                m.insert("relative_residual".into(), json!(e.relative_residual()));
            }
            map.insert("energy_j".into(), ev);
        }
    }
    serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
}

/// `simulate` for people.
pub fn simulate_text(rc: &ResolvedCase, sim: &Simulated) -> String {
    let o = &sim.run.outputs;
    let p = &sim.params;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "case `{}`: one sample, {} s at dt = {:.2e} s, averaged over the last {} s",
        rc.name,
        p.time.t_end,
        p.time.dt,
        p.time.t_end - p.time.t_avg
    );
    let _ = writeln!(
        s,
        "  inputs: f = {:.4} Hz, beta = {:.2}°, mu = {:.4}, x = {:.4} mm, y = {:.4} mm, g = {:.4} mm, m1 = {} g, m2 = {} g, r = {} mm",
        p.drive.f_hz,
        p.drive.beta_rad.to_degrees(),
        p.friction.mu_d,
        p.contact.x0 * 1e3,
        p.contact.y0 * 1e3,
        p.contact.gap * 1e3,
        p.drive.m1 * 1e3,
        p.drive.m2 * 1e3,
        p.drive.r * 1e3
    );
    let _ = writeln!(s, "  mean wear work rate W̄   {:.4} mW", o.wbar_w * 1e3);
    let _ = writeln!(s, "  motion regime            {}", o.regime.as_str());
    let _ = writeln!(s, "  contact time fraction    {:.4}", o.contact_fraction);
    let _ = writeln!(
        s,
        "  impacts                  {:.2} /s, {:.3} per drive cycle",
        o.impacts_per_second, o.impacts_per_cycle
    );
    let _ = writeln!(
        s,
        "  mean impact duration     {:.3} ms",
        o.impact_duration_s * 1e3
    );
    let _ = writeln!(
        s,
        "  F_n in contact           mean {:.3} N, RMS {:.3} N, max {:.3} N",
        o.fn_mean_n, o.fn_rms_n, o.fn_max_n
    );
    let _ = writeln!(
        s,
        "  F_n over all time        mean {:.3} N",
        o.fn_mean_all_n
    );
    let _ = writeln!(
        s,
        "  sticking                 {:.2} % of contact time",
        100.0 * o.stick_fraction
    );
    let _ = writeln!(
        s,
        "  mean sliding speed       {:.4} m/s (impact speed {:.4} m/s)",
        o.sliding_speed_m_s, o.impact_speed_m_s
    );
    let _ = writeln!(
        s,
        "  orbit                    {:.3} turns round the support per drive cycle",
        o.orbit_turns_per_cycle
    );
    if let Some(e) = &sim.run.energy {
        let _ = writeln!(
            s,
            "  energy over the run      drive {:.4} J = damping {:.4} + friction {:.4} + contact damping {:.4} + Δstored {:.2e} (residual {:.2e})",
            e.drive_work,
            e.modal_damping,
            e.friction,
            e.contact_damping,
            e.stored_final - e.stored_initial,
            e.relative_residual()
        );
    }
    s
}

/// What `run` and `merge` print: one block per case.
pub fn run_text(s: &crate::runner::Summary, out: &std::path::Path) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "study `{}` (SHA-256 {}…) → {}",
        s.study,
        &s.study_sha256[..12.min(s.study_sha256.len())],
        out.display()
    );
    for c in &s.cases {
        let _ = write!(
            o,
            "  {}: {} of {} samples ({} design, seed {}), {} failed",
            c.name, c.done, c.samples, c.design, c.seed, c.failed
        );
        if let Some(w) = &c.wbar_mw {
            let _ = write!(
                o,
                "; W̄ min {:.2} / median {:.2} / mean {:.2} / max {:.2} mW",
                w.min, w.median, w.mean, w.max
            );
        }
        o.push('\n');
        let regimes: Vec<String> = c
            .regimes
            .iter()
            .filter(|(_, f)| **f > 0.0)
            .map(|(r, f)| format!("{r} {:.0} %", 100.0 * f))
            .collect();
        if !regimes.is_empty() {
            let _ = writeln!(o, "    regimes: {}", regimes.join(", "));
        }
        if let Some(v) = c.analysis.get("verdict").and_then(|v| v.as_str()) {
            let _ = writeln!(o, "    verdict: {v}");
        }
    }
    if let Some(sc) = &s.expectations {
        let _ = writeln!(
            o,
            "published results: {} (`wearwork regress {}` for the table)",
            sc.summary_line(),
            out.display()
        );
    }
    o
}
