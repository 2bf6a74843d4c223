//! `wearwork simulate`: one deterministic sample of a case (nominal values after
//! `--set`), with its energy balance and, if asked, its decimated history.
//!
//! [`simulate_case`] (the runner's [`crate::runner::nominal`]) runs the kernel; the
//! text, JSON and CSV below are pure functions of its result.

use super::AppError;
use super::args::SimulateArgs;
use super::error::{json_text, json_value};
use crate::dynamics::HistoryRow;
use crate::dynamics::params::DriveParams;
pub use crate::runner::nominal::{HistoryWindow, NominalError, Simulated, simulate_case};
use crate::study::ResolvedCase;
use crate::study::parse_sets;
use crate::units::{G, MM, MS, MW};
use serde_json::json;
use std::fmt::Write as _;
use std::io::Write;
use std::process::ExitCode;

/// `wearwork simulate`: simulate one case's nominal sample, print it (text or JSON) to
/// `out`, and write the history CSV if asked.
pub fn execute(args: &SimulateArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let inputs: Vec<&std::path::Path> = args.study.iter().map(|p| p.as_path()).collect();
    let history_target = args.history.as_deref().map(|path| super::outfile::Target {
        flag: "--history",
        path,
        // an existing history CSV (its header) is replaced; any other file is refused
        kind: super::outfile::Kind::History(HISTORY_FIRST_COLUMNS),
        force: false,
        inputs: &inputs,
    });
    if let Some(t) = &history_target {
        // before the sample is simulated
        super::outfile::check(t)?;
    }
    let s = super::load(&args.study)?;
    s.validate(&crate::study::Overrides::none())?;
    let sets = parse_sets(&args.sets.sets)?;
    let rc = s.case(&args.case, &sets)?;
    let want = args.history.as_ref().map(|_| HistoryWindow {
        from: args.history_from,
        to: args.history_to,
        rows: args.history_rows as usize,
    });
    let sim = simulate_case(&rc, want).map_err(|e| match e {
        NominalError::EmptyWindow(m) => AppError::Usage(m),
        NominalError::Simulation(e) => AppError::Simulation(e),
    })?;
    if let (Some(t), Some(rows)) = (&history_target, &sim.history) {
        super::outfile::write(t, history_csv(rows).as_bytes())?;
    }
    let text = if args.json {
        json_text("the sample", &sim_json(&rc, &sim)?)?
    } else {
        text(&rc, &sim)
    };
    out.write_all(text.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

/// The header line of the history CSV.
pub const HISTORY_HEADER: &str = "t_s,u_x_m,u_y_m,f_n_n,f_t_n,v_t_m_s,state,fd_x_n,fd_y_n\n";

/// The columns every history CSV wearwork wrote starts with (before issue 32 it ended
/// there): what an existing history file must start with to be replaced.
pub const HISTORY_FIRST_COLUMNS: &str = "t_s,u_x_m,u_y_m,f_n_n,f_t_n,v_t_m_s,state";

/// History as CSV (SI units), with the drive force (F_x, F_y) the kernel applied at each
/// row's time ([`HistoryRow::fd`]: a harmonic drive's rotation on the time grid, within
/// 1e-13 of [`crate::dynamics::drive::Drive::force`]'s closed form; a random drive's
/// generated force).
pub fn history_csv(rows: &[HistoryRow]) -> String {
    let mut o = String::from(HISTORY_HEADER);
    for r in rows {
        let (fx, fy) = r.fd;
        let _ = writeln!(
            o,
            "{:.6},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{:.6e},{:.6e}",
            r.t, r.ux, r.uy, r.f_n, r.f_t, r.v_t, r.state, fx, fy
        );
    }
    o
}

/// `simulate --json`: the outputs, with W̄ in mW, the case, the inputs, the stability
/// limit and the energy balance.
pub fn sim_json(rc: &ResolvedCase, sim: &Simulated) -> Result<serde_json::Value, AppError> {
    let o = &sim.run.outputs;
    let mut v = json_value("the outputs", o)?;
    if let Some(map) = v.as_object_mut() {
        // the other supports' outputs are in `supports`, with the wear specimen's
        map.remove("others");
        map.insert("supports".into(), supports_json(rc, o));
        map.insert("wbar_mw".into(), json!(MW.display(o.wbar_w)));
        // the batch-means standard error of W̄ in % of W̄, as samples.csv has it (beside
        // `wbar_batch_se_rel`, the same as a fraction)
        map.insert(
            "wbar_se_pct".into(),
            json!(crate::units::PCT.display(o.wbar_batch_se_rel)),
        );
        map.insert("case".into(), json!(rc.name));
        map.insert("inputs".into(), json_value("the inputs", &sim.params)?);
        map.insert(
            "stability_limit_s".into(),
            json!(sim.params.stability_limit()),
        );
        if let Some(e) = &sim.run.energy {
            let mut ev = json_value("the energy balance", e)?;
            if let Some(m) = ev.as_object_mut() {
                m.insert("relative_residual".into(), json!(e.relative_residual()));
            }
            map.insert("energy_j".into(), ev);
        }
    }
    Ok(v)
}

/// `simulate --json`'s `supports`: every support, the wear specimen first (`wbar_w` at the
/// top level is its W̄) then the others in the study's order; always present, one element
/// for a one-support rig (a stable schema).
fn supports_json(rc: &ResolvedCase, o: &crate::dynamics::Outputs) -> serde_json::Value {
    crate::runner::nominal::each_support(rc, o)
        .into_iter()
        .enumerate()
        .map(|(j, (name, s))| {
            json!({
                "name": name,
                "wear_specimen": j == 0,
                "wbar_w": s.wbar_w,
                "wbar_mw": MW.display(s.wbar_w),
                "contact_fraction": s.contact_fraction,
                "impacts_per_cycle": s.impacts_per_cycle,
                "regime": s.regime.as_str(),
            })
        })
        .collect()
}

/// The text lines of every support of a rig with several (none for one support): name,
/// W̄, contact fraction and motion regime, the wear specimen first and said to be.
pub fn supports_text(rc: &ResolvedCase, o: &crate::dynamics::Outputs, indent: &str) -> String {
    use crate::analysis::words::num;
    let mut s = String::new();
    if o.others.is_empty() {
        return s;
    }
    for (j, (name, x)) in crate::runner::nominal::each_support(rc, o)
        .into_iter()
        .enumerate()
    {
        let _ = writeln!(
            s,
            "{indent}support `{name}`{}: W̄ {} mW, contact {} % of the time, {} impacts per drive cycle, {}",
            if j == 0 { " (the wear specimen)" } else { "" },
            num(MW.display(x.wbar_w)),
            num(100.0 * x.contact_fraction),
            num(x.impacts_per_cycle),
            x.regime.as_str().replace('_', "-")
        );
    }
    s
}

/// The sample's inputs in words: f (for the generator and a harmonic force), the drive's
/// values, μ, the support's offsets and gap.
fn inputs(p: &crate::dynamics::Params) -> String {
    use crate::analysis::words::{as_written, num};
    let contact = format!(
        "mu = {}, x = {} mm, y = {} mm, g = {} mm",
        num(p.friction.mu_d),
        num(MM.display(p.contact.x0)),
        num(MM.display(p.contact.y0)),
        num(MM.display(p.contact.gap))
    );
    let f = format!("f = {} Hz, ", num(p.drive.f_hz()));
    match &p.drive {
        DriveParams::Eccentric(d) => format!(
            "{f}beta = {}°, {contact}, m1 = {} g, m2 = {} g, r = {} mm",
            num(crate::units::degrees(d.beta_rad)),
            as_written(G.display(d.m1)),
            as_written(G.display(d.m2)),
            as_written(MM.display(d.r))
        ),
        DriveParams::Harmonic(h) => format!(
            "{f}{contact}, a prescribed force F_x = {} N, F_y = {} N at f{}",
            num(h.fx.amplitude_n),
            num(h.fy.amplitude_n),
            further_harmonics(h)
        ),
        DriveParams::Measured(m) => format!(
            "{contact}, the measured force `{}` × {}",
            m.file,
            num(m.scale)
        ),
        DriveParams::Random(r) => format!(
            "{contact}, a random force: {} (its mean zero up-crossing rate {} Hz counts the cycles)",
            crate::analysis::words::random_drive(&r.spec),
            num(p.drive.f_hz())
        ),
    }
}

/// " and N further harmonics" of a harmonic drive that has some (empty otherwise).
pub(crate) fn further_harmonics(h: &crate::dynamics::params::HarmonicParams) -> String {
    if h.harmonics.is_empty() {
        String::new()
    } else {
        format!(" and {} further harmonics", h.harmonics.len())
    }
}

/// `simulate` for people.
pub fn text(rc: &ResolvedCase, sim: &Simulated) -> String {
    let o = &sim.run.outputs;
    let p = &sim.params;
    // the report's number policy: four significant digits (analysis::words::num), the
    // study's own numbers as written, "–" for what a sample without contact has not
    use crate::analysis::words::num;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "case `{}`: one sample, {} s at dt = {:.2e} s, averaged over the last {} s",
        rc.name,
        p.time.t_end,
        p.time.dt,
        p.time.t_end - p.time.t_avg
    );
    let _ = writeln!(s, "  inputs: {}", inputs(p));
    let _ = writeln!(
        s,
        "  mean wear work rate W̄   {} mW",
        num(MW.display(o.wbar_w))
    );
    let _ = writeln!(
        s,
        "  its batch-means SE       {} % of W̄ (10 batches of the window)",
        num(crate::units::PCT.display(o.wbar_batch_se_rel))
    );
    let _ = writeln!(s, "  motion regime            {}", o.regime.as_str());
    let _ = writeln!(s, "  contact time fraction    {}", num(o.contact_fraction));
    let touched = o.contact_fraction > 0.0;
    let in_contact = |x: f64, unit: &str| {
        if touched {
            format!("{}{unit}", num(x))
        } else {
            "– (no contact)".to_string()
        }
    };
    let _ = writeln!(
        s,
        "  impacts                  {} /s, {} per drive cycle",
        num(o.impacts_per_second),
        num(o.impacts_per_cycle)
    );
    let _ = writeln!(
        s,
        "  mean impact duration     {}",
        in_contact(MS.display(o.impact_duration_s), " ms")
    );
    let _ = writeln!(
        s,
        "  F_n in contact           mean {} N, RMS {} N, max {} N",
        num(o.fn_mean_n),
        num(o.fn_rms_n),
        num(o.fn_max_n)
    );
    let _ = writeln!(
        s,
        "  F_n over all time        mean {} N",
        num(o.fn_mean_all_n)
    );
    let _ = writeln!(
        s,
        "  sticking                 {}",
        in_contact(100.0 * o.stick_fraction, " % of contact time")
    );
    let _ = writeln!(
        s,
        "  mean sliding speed       {}",
        if touched {
            format!(
                "{} m/s (impact speed {} m/s)",
                num(o.sliding_speed_m_s),
                num(o.impact_speed_m_s)
            )
        } else {
            "– (no contact)".to_string()
        }
    );
    let _ = writeln!(
        s,
        "  orbit                    {}",
        in_contact(
            o.orbit_turns_per_cycle,
            " turns round the support per drive cycle"
        )
    );
    if !o.others.is_empty() {
        let _ = writeln!(s, "  at each support (W̄ above: the wear specimen's):");
        s.push_str(&supports_text(rc, o, "    "));
    }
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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::dynamics::Regime;
    use crate::dynamics::stats::SupportOutputs;

    /// The paper's case 1, resolved.
    pub(crate) fn case1() -> ResolvedCase {
        crate::study::load_str(crate::study::DELAUNE2000, "delaune2000.yaml")
            .expect("the embedded study")
            .case("case1", &[])
            .expect("case 1 resolves")
    }

    /// Outputs at the wear specimen and at one other support, `guide`, never touched.
    pub(crate) fn two_supports(o: &crate::dynamics::Outputs) -> crate::dynamics::Outputs {
        let mut guide = o.clone();
        guide.wbar_w = 0.0;
        guide.contact_fraction = 0.0;
        guide.impacts_per_cycle = 0.0;
        guide.regime = Regime::NoContact;
        let mut o = o.clone();
        o.wbar_w = 0.004_25;
        o.contact_fraction = 0.375;
        o.regime = Regime::Rubbing;
        o.others = vec![SupportOutputs {
            name: "guide".into(),
            outputs: guide,
        }];
        o
    }

    /// `supports` is always there: one element (the wear specimen, `support`) for one
    /// support; the wear specimen then the other for two, with their own numbers; the
    /// kernel's `others` is not printed as it is.
    #[test]
    fn the_json_lists_every_support_the_wear_specimen_first() {
        let rc = case1();
        let mut params = rc.nominal_params();
        params.time.t_end = 0.05;
        params.time.t_avg = 0.025;
        let run = crate::dynamics::simulate(
            &params,
            &crate::dynamics::Options::default(),
            &mut crate::dynamics::NoHistory,
        )
        .unwrap();
        let mut sim = Simulated {
            params,
            run,
            history: None,
        };
        let v = sim_json(&rc, &sim).unwrap();
        let s = v["supports"].as_array().unwrap();
        assert_eq!(s.len(), 1);
        assert_eq!(s[0]["name"], "support");
        assert_eq!(s[0]["wear_specimen"], true);
        assert_eq!(s[0]["wbar_w"], v["wbar_w"]);
        sim.run.outputs = two_supports(&sim.run.outputs);
        let v = sim_json(&rc, &sim).unwrap();
        assert!(v.get("others").is_none(), "{v}");
        let s = v["supports"].as_array().unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(
            (s[0]["wbar_w"].as_f64(), s[0]["regime"].as_str()),
            (Some(0.004_25), Some("rubbing"))
        );
        assert_eq!(s[0]["contact_fraction"].as_f64(), Some(0.375));
        assert_eq!(
            (s[1]["name"].as_str(), s[1]["wear_specimen"].as_bool()),
            (Some("guide"), Some(false))
        );
        assert_eq!(
            (s[1]["wbar_w"].as_f64(), s[1]["regime"].as_str()),
            (Some(0.0), Some("no_contact"))
        );
        let t = text(&rc, &sim);
        assert!(
            t.contains(
                "support `support` (the wear specimen): W̄ 4.25 mW, contact 37.5 % of the time"
            ),
            "{t}"
        );
        assert!(t.contains("support `guide`: W̄ 0 mW, contact 0 %"), "{t}");
    }
}
