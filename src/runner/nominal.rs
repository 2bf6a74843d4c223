//! A case's nominal sample (every random variable at its nominal value, after `--set`)
//! simulated alone: `wearwork simulate`'s sample, with its energy balance and, if asked,
//! its decimated history ([`simulate_case`]), and `check`'s preview of each case
//! ([`preview`]). The app prints them.

use crate::dynamics::{
    self, HistoryRow, NoHistory, Options, Outputs, Params, Run, SimError, VecHistory,
};
use crate::study::ResolvedCase;

/// Why a nominal sample was not simulated.
#[derive(Debug, thiserror::Error)]
pub enum NominalError {
    /// The history window asked for is empty (a bad command line).
    #[error("{0}")]
    EmptyWindow(String),
    /// The sample's simulation failed (it diverged).
    #[error(transparent)]
    Simulation(#[from] SimError),
}

/// Which part of the run to keep as history.
#[derive(Debug, Clone, Copy)]
pub struct HistoryWindow {
    /// History start (s); None: the start of the averaging window.
    pub from: Option<f64>,
    /// History end (s); None: t_end.
    pub to: Option<f64>,
    /// Most rows kept.
    pub rows: usize,
}

/// One simulated sample with what was asked for.
pub struct Simulated {
    /// The sample's parameters (overrides applied, nominal values).
    pub params: Params,
    /// The kernel's result, with its energy balance.
    pub run: Run,
    /// The decimated history, when a window was asked for.
    pub history: Option<Vec<HistoryRow>>,
}

/// Simulate a case at its nominal values (after `--set`), with the energy balance.
pub fn simulate_case(
    rc: &ResolvedCase,
    history: Option<HistoryWindow>,
) -> Result<Simulated, NominalError> {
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
                return Err(NominalError::EmptyWindow(format!(
                    "history window from {from} s to {to} s is empty"
                )));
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

/// Every support's outputs with its name, the wear specimen first (named by
/// [`crate::runner::store::supports::wear_specimen_name`]), then the others in the
/// study's order: one element for a one-support rig.
pub fn each_support<'a>(rc: &ResolvedCase, o: &'a Outputs) -> Vec<(String, &'a Outputs)> {
    let first = crate::runner::store::supports::wear_specimen_name(&rc.study);
    std::iter::once((first, o))
        .chain(o.others.iter().map(|s| (s.name.clone(), &s.outputs)))
        .collect()
}

/// Most time steps the preview simulates (about 0.1 s of one core); a longer study is
/// previewed over its first `PREVIEW_MAX_STEPS` steps, and the line says so.
pub const PREVIEW_MAX_STEPS: usize = 2_000_000;

/// `check`'s preview of one case's nominal sample.
pub struct Preview {
    /// When the study is longer than [`PREVIEW_MAX_STEPS`]: the time simulated (s), the
    /// start of its averaging window (s) and the study's own end time (s).
    pub shortened: Option<(f64, f64, f64)>,
    /// The sample's outputs, or why it could not be simulated.
    pub outcome: Result<PreviewRun, String>,
}

/// A previewed sample that simulated.
pub struct PreviewRun {
    /// Its outputs.
    pub outputs: Outputs,
    /// The radial clearance of the support, g/2 (m).
    pub half_gap: f64,
    /// A sample that never touches: how far the tube goes from the support's centre in
    /// the averaging window (m; None when that second simulation failed).
    pub reach: Option<f64>,
}

/// Simulate the nominal sample of `rc` (its first [`PREVIEW_MAX_STEPS`] steps at most)
/// and, when it never touches the support, again with a history for its reach.
pub fn preview(rc: &ResolvedCase) -> Preview {
    let mut p = rc.nominal_params();
    let (steps, _) = p.time.steps();
    let mut shortened = None;
    if steps > PREVIEW_MAX_STEPS {
        let t_end = PREVIEW_MAX_STEPS as f64 * p.time.dt;
        let t_avg = p.time.t_avg * t_end / p.time.t_end;
        shortened = Some((t_end, t_avg, p.time.t_end));
        p.time.t_end = t_end;
        p.time.t_avg = t_avg;
    }
    let outputs = match dynamics::simulate(&p, &Options::default(), &mut NoHistory) {
        Ok(r) => r.outputs,
        Err(e) => {
            return Preview {
                shortened,
                outcome: Err(e.to_string()),
            };
        }
    };
    let mut reach = None;
    if outputs.contact_fraction == 0.0 {
        // how far the tube goes in the averaging window, from the support's centre
        let mut h = VecHistory::new(&p, p.time.t_avg, p.time.t_end, 20_000);
        reach = dynamics::simulate(&p, &Options::default(), &mut h)
            .ok()
            .map(|_| {
                h.rows
                    .iter()
                    .map(|r| (r.ux - p.contact.x0).hypot(r.uy - p.contact.y0))
                    .fold(0.0, f64::max)
            });
    }
    Preview {
        shortened,
        outcome: Ok(PreviewRun {
            outputs,
            half_gap: 0.5 * p.contact.gap,
            reach,
        }),
    }
}
