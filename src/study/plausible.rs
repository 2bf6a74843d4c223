//! Plausibility checks: values that are valid (the kernel runs them) but unlikely for an
//! impact–sliding wear rig, most often a unit slip (a gap of `1.2` meant in mm, a radius
//! of `25` meant in mm, a damping ratio of `0.37` meant in %). Each rule has a stable name;
//! `check` and `run` print one located warning per value outside its rule's plausible
//! range, never an error (the exit code does not change), and a study silences a rule by
//! name:
//!
//! ```yaml
//! plausibility:
//!   silence: [gap_above_10mm]   # and why, in a comment or in `assumptions:`
//! ```
//!
//! A random variable counts with every value its distribution can take (the ends of its
//! range, as validation reads them): the warning is then at the variable's key. Only the
//! cases written in the file are checked (not the points of a sweep), and only a rig
//! study (an analytic model does not read the rig's values).

pub use super::schema::Plausibility;

mod supports;

use super::error::{Diagnostic, Loc, number};
use super::loaded::LoadedStudy;
use super::resolve::{RandomVar, ResolvedCase};
use super::schema::{Basis, Scalar, Study, canonical_path};
use super::validate_cases::range_ends;

/// One plausibility rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rule {
    /// Stable name, used to silence it.
    pub name: &'static str,
    /// The study keys it reads.
    pub keys: &'static str,
    /// What the value is, in words.
    pub what: &'static str,
    /// The plausible range, in words (SI, as the study writes it).
    pub plausible: &'static str,
    /// Why that range.
    pub why: &'static str,
}

/// Every rule, in the order the warnings are given.
pub const RULES: &[Rule] = &[
    Rule {
        name: "gap_above_10mm",
        keys: "support.gap",
        what: "the diametral gap g",
        plausible: "at most 0.01 m = 10 mm",
        why: "tube–support clearances of wear rigs and steam generators are tenths of a millimetre to a few millimetres (e.g. 0.85–1 mm on a published steam-generator tube wear rig); a gap written in mm instead of m is 1000 times too large",
    },
    Rule {
        name: "radius_above_0.2m",
        keys: "drive.r",
        what: "the gyration radius r of the eccentric masses",
        plausible: "at most 0.2 m",
        why: "the masses turn inside the generator body (about 0.1 m across on a typical rig); a radius written in mm instead of m is 1000 times too large",
    },
    Rule {
        name: "mass_above_1kg",
        keys: "drive.m1, drive.m2",
        what: "an eccentric mass",
        plausible: "at most 1 kg",
        why: "the eccentric masses of a wear-rig generator are grams (e.g. 5–16 g on a published rig); a mass written in g instead of kg is 1000 times too large",
    },
    Rule {
        name: "damping_above_0.2",
        keys: "the modes' xi",
        what: "a modal damping ratio ξ",
        plausible: "at most 0.2 (20 %)",
        why: "structural damping of a tube in water is a few per cent at most (e.g. 0.37–1.5 % measured on a published rig); ξ is a fraction, so a ratio written in per cent is 100 times too large",
    },
    Rule {
        name: "kc_outside_1e4_1e9",
        keys: "support.kc",
        what: "the impact stiffness K_c",
        plausible: "1e4 to 1e9 N/m",
        why: "a support ring with its ovalisation is 1e5–1e8 N/m (e.g. 2.4e6 N/m on a published rig); outside the range the impacts are either far too soft or need a time step far below the usual",
    },
    Rule {
        name: "mu_above_1",
        keys: "friction.mu, friction.mu_static",
        what: "a friction coefficient",
        plausible: "at most 1",
        why: "metal-on-metal friction in water is 0.1–0.8 (e.g. 0.15–0.3 on a published rig)",
    },
    Rule {
        name: "t_end_below_20_periods",
        keys: "time.t_end",
        what: "the simulated time t_end",
        plausible: "at least 20 drive periods (20 / f)",
        why: "the transient from rest lasts several periods: a shorter run averages the start-up, not the established motion (a published study: 16 s, about 250 periods)",
    },
    Rule {
        name: "window_below_10_periods",
        keys: "time.t_avg",
        what: "the averaging window t_end − t_avg",
        plausible: "at least 10 drive periods (10 / f)",
        why: "a mean over fewer periods depends on where the window starts in the cycle and in slow beats (a published study: the last 9 s, about 140 periods)",
    },
    Rule {
        name: "drive_near_resonance",
        keys: "drive.f_hz (its range over the samples), the modes' f_hz and xi",
        what: "the drive frequency range",
        plausible: "farther from every natural frequency f_n of the case's nominal modal basis than 3 half-power bandwidths (3 · 2ξ f_n) or 10 % of f_n, whichever is larger",
        why: "near a resonance the tube's amplitude, and with it the contact and the wear work rate, changes steeply with f, f_n and ξ, all uncertain: the motion then rests on the modal basis more than on the settings under test (a published study drives 40 % above its first mode)",
    },
    Rule {
        name: "beam_f_off_measured_10pct",
        keys: "rig.basis.hybrid.measured[].f_hz of a mode without m_kg",
        what: "the measured frequency of a mode whose modal mass and shape the beam model gives",
        plausible: "within 10 % of the beam model's frequency of that mode",
        why: "without a measured m_kg a hybrid mode takes the beam's modal mass and shape with the measured frequency, which only corrects the mode's stiffness; a beam mode far from the measured one may be another mode (one the model misses or adds) or a model far off the rig, and its mass then does not belong to the measurement: update the model with `wearwork modes --fit` (a `fit:` block) or give the measured m_kg",
    },
    Rule {
        name: "supports_closer_than_diameter",
        keys: "supports[].at (their ranges), the beam's d_outer there",
        what: "the distance along the tube between two supports",
        plausible: "at least the tube's outer diameter",
        why: "a support is as wide as a tube diameter or more, and the model's supports are points: two supports nearer than that touch the same length of tube, act as one support with two clearances that the model does not describe, and a position meant in mm reads 1000 times too close",
    },
    Rule {
        name: "tube_rests_on_supports",
        keys: "support.x, support.y, support.gap (or each support's), their ranges together",
        what: "a support's offset against its radial clearance, with the offsets at the ends of their ranges and the gap at its smallest together",
        plausible: "smaller than half the gap (the tube at rest clear of every support)",
        why: "the tube starts at rest on its straight line; a support whose face reaches it there presses it before any vibration (on two supports the tube rests on both), so the samples that combine a large offset with a small gap test a preloaded tube, not the settings under test; validation checks each range's end with the other values nominal, not their combination",
    },
    Rule {
        name: "short_name_not_used",
        keys: "cases[].names",
        what: "a short name the case declares",
        plausible: "used in the case's `random:` or `set:`, or as an axis of a sweep of the case",
        why: "a name declared and never used is most often a slip of the name written in `random:` or `set:` (which then names another value, or none); a name kept only for `--set` may be silenced",
    },
];

/// The rule of that name.
pub fn rule(name: &str) -> Option<&'static Rule> {
    RULES.iter().find(|r| r.name == name)
}

/// The rules a study silences (known names only; validation refuses the others).
pub fn silenced(study: &Study) -> Vec<&'static Rule> {
    study
        .plausibility
        .silence
        .iter()
        .filter_map(|n| rule(n))
        .collect()
}

/// An unknown name in `plausibility.silence` is an error, with the known names.
pub(crate) fn validate(study: &Study) -> Vec<Diagnostic> {
    let known: Vec<&str> = RULES.iter().map(|r| r.name).collect();
    study
        .plausibility
        .silence
        .iter()
        .enumerate()
        .filter(|(_, n)| rule(n).is_none())
        .map(|(i, n)| {
            Diagnostic::new(
                &format!("plausibility.silence[{i}]"),
                &format!("no plausibility warning is named `{n}`"),
            )
            .expected(&format!("one of {}", known.join(", ")))
        })
        .collect()
}

/// One plausibility warning, located.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// The rule's name.
    pub rule: &'static str,
    /// Key path of the value (as validation errors name it).
    pub path: String,
    /// Where it is written in the study file (None for a value from `--set`).
    pub loc: Option<Loc>,
    /// The `--set NAME=VALUE` argument that gave the value, if the command line did.
    pub cli: Option<String>,
    /// What is implausible, and the plausible range.
    pub message: String,
}

impl Warning {
    /// The line printed on standard error:
    /// `warning: FILE:LINE:COLUMN: `key.path`: value … is outside the plausible range …`.
    pub fn line(&self, file: &str) -> String {
        let at = match (&self.cli, self.loc) {
            (Some(arg), _) => arg.clone(),
            (None, Some(l)) => format!("{file}:{}:{}", l.line, l.col),
            (None, None) => file.to_string(),
        };
        format!("warning: {at}: `{}`: {}", self.path, self.message)
    }
}

/// A number as a study writes it (`0.0012`, `2400000`, `1e-9`): [`number`].
fn num(x: f64) -> String {
    number(x)
}

/// The rest of a warning after the value: the range and the rule.
fn tail(r: &Rule) -> String {
    format!(
        "outside the plausible range of {} (plausible: {}; {}) [rule `{}`: silence it with `plausibility: {{silence: [{}]}}`]",
        r.what, r.plausible, r.why, r.name, r.name
    )
}

/// The paths of a support key (`gap`, `kc`) of every support: `support.KEY`, or
/// `supports[i].KEY` of each support of a `supports:` list.
fn support_keys(st: &Study, key: &str) -> Vec<String> {
    if st.supports.is_empty() {
        vec![format!("support.{key}")]
    } else {
        (0..st.supports.len())
            .map(|i| format!("supports[{i}].{key}"))
            .collect()
    }
}

/// The checks of one case.
struct CaseCheck<'a> {
    s: &'a LoadedStudy,
    rc: &'a ResolvedCase,
    ci: usize,
    sets: &'a [(String, Scalar)],
    out: &'a mut Vec<Warning>,
}

impl<'a> CaseCheck<'a> {
    /// Where a value at study path `path` comes from: a `--set` argument, the case's
    /// `set:` override, or the study's own key.
    fn at(&self, path: &str) -> (String, Option<String>) {
        let key = self.key(path);
        let case = &self.s.study.cases[self.ci];
        if let Some((k, v)) = self.sets.iter().find(|(k, _)| {
            let p = if case.names.get(k).is_some() {
                case.path_of(k)
            } else {
                self.s.study.set_path(k)
            };
            self.key(&p) == key
        }) {
            return (path.to_string(), Some(format!("--set {k}={}", v.text())));
        }
        if let Some((k, _)) = case
            .set
            .iter()
            .find(|(k, _)| self.key(&case.path_of(k)) == key)
        {
            return (format!("cases[{}].set.{k}", self.ci), None);
        }
        (path.to_string(), None)
    }

    fn push(&mut self, r: &'static Rule, path: String, cli: Option<String>, message: String) {
        let loc = if cli.is_some() {
            None
        } else {
            self.s.locations.find_key(&path)
        };
        self.out.push(Warning {
            rule: r.name,
            path,
            loc,
            cli,
            message,
        });
    }

    /// The one spelling of a study path ([`canonical_path`]): a support by its name or
    /// its index, a supports study's `support.KEY` as its wear specimen's, are one value.
    fn key(&self, path: &str) -> String {
        canonical_path(&self.rc.study, path)
    }

    /// The random variable of this case that sets `path` (named in any of its ways: by
    /// path, by index, by a short name), if any.
    fn var(&self, path: &str) -> Option<&'a RandomVar> {
        let key = self.key(&self.rc.path_of(path));
        self.rc.vars.iter().find(|v| self.key(&v.path) == key)
    }

    /// Every value a study path takes in this case: its range's ends when it is random.
    fn values(&self, path: &str, nominal: f64) -> Vec<f64> {
        match self.var(path) {
            Some(v) => {
                let mut xs: Vec<f64> = range_ends(&v.dist).into_iter().map(|(_, x)| x).collect();
                xs.push(v.dist.nominal());
                xs
            }
            None => vec![nominal],
        }
    }

    /// One value at `path` (unit `unit`) against `bad`.
    fn scalar(&mut self, r: &'static Rule, path: &str, unit: &str, bad: impl Fn(f64) -> bool) {
        let Some(nominal) = self.rc.value(path) else {
            return;
        };
        self.scalar_value(r, path, nominal, unit, bad);
    }

    fn scalar_value(
        &mut self,
        r: &'static Rule,
        path: &str,
        nominal: f64,
        unit: &str,
        bad: impl Fn(f64) -> bool,
    ) {
        if let Some(v) = self.var(path) {
            let xs = self.values(path, nominal);
            if let Some(x) = xs.iter().copied().find(|x| bad(*x)) {
                let message = format!(
                    "case `{}`: the range of `{}`, {}, reaches {} {unit}, {}",
                    self.rc.name,
                    v.name,
                    v.dist.describe(),
                    num(x),
                    tail(r)
                );
                let path = format!("cases[{}].random.{}", self.ci, v.name);
                self.push(r, path, None, message);
            }
        } else if bad(nominal) {
            let (path, cli) = self.at(path);
            let message = format!("value {} {unit} is {}", num(nominal), tail(r));
            self.push(r, path, cli, message);
        }
    }

    /// The lowest drive frequency of the case (its longest period), with the name of the
    /// random variable that gives it, if any.
    fn lowest_f(&self) -> (f64, Option<String>) {
        let f = self.rc.study.drive.f_hz();
        match self.var("drive.f_hz") {
            Some(v) => (
                self.values("drive.f_hz", f)
                    .into_iter()
                    .fold(f64::INFINITY, f64::min),
                Some(v.name.clone()),
            ),
            None => (f, None),
        }
    }

    /// A duration `t` (s) at `path` against `periods` periods of the lowest drive frequency.
    fn periods(&mut self, r: &'static Rule, path: &str, t: f64, periods: f64, what: &str) {
        let (f, var) = self.lowest_f();
        if !(f.is_finite() && f > 0.0 && t.is_finite()) || t * f >= periods {
            return;
        }
        let at_f = match var {
            Some(name) => format!("f = {} Hz, the low end of `{name}`", num(f)),
            None => format!("f = {} Hz", num(f)),
        };
        let (path, cli) = self.at(path);
        let message = format!(
            "case `{}`: {what} {} s is {:.1} drive periods at {at_f}, {}",
            self.rc.name,
            num(t),
            t * f,
            tail(r)
        );
        self.push(r, path, cli, message);
    }

    /// The drive frequency range against each natural frequency of the case's nominal
    /// modal basis: a warning per mode within max(3 · 2ξ f_n, 0.1 f_n) of the range
    /// (3 half-power bandwidths Δf = 2ξ f_n of a lightly damped mode, or 10 %).
    fn resonance(&mut self, r: &'static Rule) {
        let f = self.rc.study.drive.f_hz();
        let fs = self.values("drive.f_hz", f);
        let lo = fs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = fs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0) {
            return;
        }
        let (path, cli) = match self.var("drive.f_hz") {
            Some(v) => (format!("cases[{}].random.{}", self.ci, v.name), None),
            None => self.at(self.rc.study.drive.f_path()),
        };
        let drive = if hi > lo {
            format!("drive {}–{} Hz", sig3(lo), sig3(hi))
        } else {
            format!("drive {} Hz", sig3(lo))
        };
        let near: Vec<(usize, f64, f64)> = self
            .rc
            .basis
            .modes
            .iter()
            .enumerate()
            .map(|(i, m)| (i + 1, m.f_hz, m.xi))
            .filter(|&(_, fnat, xi)| {
                let d = resonance_distance(lo, hi, fnat);
                fnat > 0.0 && d <= resonance_limit(fnat, xi)
            })
            .collect();
        for (n, fnat, xi) in near {
            let span = |a: f64, b: f64| {
                if (a - b).abs() < 0.5e-2 * fnat {
                    format!("{} %", pct(a / fnat))
                } else {
                    format!("{}–{} %", pct(a / fnat), pct(b / fnat))
                }
            };
            let where_ = if hi < fnat {
                format!("is {} below", span(fnat - hi, fnat - lo))
            } else if lo > fnat {
                format!("is {} above", span(lo - fnat, hi - fnat))
            } else {
                "spans".to_string()
            };
            let limit = resonance_limit(fnat, xi);
            let message = format!(
                "case `{}`: {drive} {where_} mode {n} ({} Hz, ξ = {} %), within {} Hz = max(3 half-power bandwidths 3 · 2ξ f_n = {} Hz, 10 % of f_n = {} Hz), {}",
                self.rc.name,
                sig3(fnat),
                sig3(xi * 100.0),
                sig3(limit),
                sig3(6.0 * xi * fnat),
                sig3(0.1 * fnat),
                tail(r)
            );
            self.push(r, path.clone(), cli.clone(), message);
        }
    }

    fn run(&mut self) {
        let rc = self.rc;
        let st = &rc.study;
        let rule = |n: &str| rule(n).unwrap_or_else(|| unreachable!("rule {n}"));
        for p in support_keys(st, "gap") {
            self.scalar(rule("gap_above_10mm"), &p, "m", |x| x > 0.01);
        }
        self.scalar(rule("radius_above_0.2m"), "drive.r", "m", |x| x > 0.2);
        for p in ["drive.m1", "drive.m2"] {
            self.scalar(rule("mass_above_1kg"), p, "kg", |x| x > 1.0);
        }
        let xis: Vec<(String, f64)> = match &st.rig.basis {
            Basis::Tabulated(t) => t
                .modes
                .iter()
                .enumerate()
                .map(|(i, m)| (format!("rig.basis.tabulated.modes[{i}].xi"), m.xi))
                .collect(),
            Basis::Beam(b) => {
                b.xi.iter()
                    .enumerate()
                    .map(|(i, x)| (format!("rig.basis.beam.xi[{i}]"), *x))
                    .collect()
            }
            Basis::Hybrid(h) => h
                .measured
                .iter()
                .enumerate()
                .filter_map(|(i, m)| Some((format!("rig.basis.hybrid.measured[{i}].xi"), m.xi?)))
                .collect(),
        };
        for (p, x) in xis {
            self.scalar_value(rule("damping_above_0.2"), &p, x, "", |x| x > 0.2);
        }
        for p in support_keys(st, "kc") {
            self.scalar(rule("kc_outside_1e4_1e9"), &p, "N/m", |x| {
                !(1e4..=1e9).contains(&x)
            });
        }
        self.scalar(rule("mu_above_1"), "friction.mu", "", |x| x > 1.0);
        if st.friction.mu_static.is_some() {
            self.scalar(rule("mu_above_1"), "friction.mu_static", "", |x| x > 1.0);
        }
        let t = &st.time;
        self.periods(
            rule("t_end_below_20_periods"),
            "time.t_end",
            t.t_end,
            20.0,
            "t_end",
        );
        self.periods(
            rule("window_below_10_periods"),
            "time.t_avg",
            t.t_end - t.t_avg,
            10.0,
            "the averaging window t_end − t_avg",
        );
        self.resonance(rule("drive_near_resonance"));
        self.beam_frequencies(rule("beam_f_off_measured_10pct"));
        self.supports_apart(rule("supports_closer_than_diameter"));
        self.rests_clear(rule("tube_rests_on_supports"));
        self.unused_names(rule("short_name_not_used"));
    }

    /// Rule `short_name_not_used`: a name of the case's `names:` that neither its
    /// `random:` nor its `set:` nor a sweep of the case uses.
    fn unused_names(&mut self, r: &'static Rule) {
        let st = &self.s.study;
        let case = &st.cases[self.ci];
        for (name, target) in case.names.iter() {
            let used = case.random.iter().any(|(k, _)| k == name)
                || case.set.iter().any(|(k, _)| k == name)
                || st
                    .sweeps
                    .iter()
                    .filter(|sw| sw.case == case.name)
                    .any(|sw| sw.grid.iter().any(|(k, _)| k == name));
            if !used {
                let message = format!(
                    "case `{}`: the short name `{name}` (for `{target}`) is declared but not used in the case's `random:` or `set:` or a sweep's grid [rule `{}`: silence it with `plausibility: {{silence: [{}]}}`]",
                    case.name, r.name, r.name
                );
                let path = format!("cases[{}].names.{name}", self.ci);
                self.push(r, path, None, message);
            }
        }
    }

    /// A hybrid basis' modes without a measured mass whose beam frequency is more than
    /// 10 % from the measured one (`crate::rig::hybrid::F_MISMATCH`). The beam is solved
    /// for the first case, and again only for a case that changes a `rig.` value (the
    /// others have the first's rig, and their warning the same key); not at all when every
    /// mode has its mass.
    fn beam_frequencies(&mut self, r: &'static Rule) {
        let st = &self.rc.study;
        let Basis::Hybrid(h) = &st.rig.basis else {
            return;
        };
        if h.measured.iter().all(|m| m.m_kg.is_some()) {
            return;
        }
        let case = &self.s.study.cases[self.ci];
        let own_rig = case
            .set
            .iter()
            .any(|(k, _)| case.path_of(k).starts_with("rig."))
            || self.rc.vars.iter().any(|v| v.path.starts_with("rig."));
        if self.ci > 0 && !own_rig {
            return;
        }
        let Some(Ok(modes)) = super::params::hybrid_modes(st) else {
            return;
        };
        for (i, m) in modes.iter().enumerate() {
            if !m.beam_mass_off_frequency() {
                continue;
            }
            let (path, cli) = self.at(&format!("rig.basis.hybrid.measured[{i}].f_hz"));
            let message = format!(
                "case `{}`: mode {}: measured {} Hz, the beam model gives {} Hz ({:+.0} %, more than 10 %), and the mode has no m_kg, so its modal mass and shape are the beam model's: check the model with `wearwork modes --fit`; {}",
                self.rc.name,
                i + 1,
                sig3(m.mode.f_hz),
                sig3(m.beam_f_hz),
                100.0 * m.f_mismatch(),
                tail(r)
            );
            self.push(r, path, cli, message);
        }
    }
}

/// Distance (Hz) from the drive range [lo, hi] to the natural frequency `fnat`: zero
/// when the range contains it.
fn resonance_distance(lo: f64, hi: f64, fnat: f64) -> f64 {
    (lo - fnat).max(fnat - hi).max(0.0)
}

/// How close (Hz) a drive may come to mode f_n, ξ before the warning: 3 half-power
/// bandwidths 3 · 2ξ f_n, or 10 % of f_n, whichever is larger.
fn resonance_limit(fnat: f64, xi: f64) -> f64 {
    (6.0 * xi * fnat).max(0.1 * fnat)
}

/// Three significant digits, no trailing zeros (`13.2`, `0.37`, `1420`).
fn sig3(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return num(x);
    }
    let d = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    let t = format!("{x:.d$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// A fraction as whole per cent, or with one decimal below 1 % (`3`, `0.4`).
fn pct(x: f64) -> String {
    let p = 100.0 * x;
    if p >= 1.0 {
        format!("{p:.0}")
    } else {
        sig3((p * 10.0).round() / 10.0)
    }
}

/// The plausibility warnings of case `ci` of a valid study, resolved as `rc` with the
/// command line's `sets` (every warning, before [`retained`]).
pub(crate) fn case_warnings(
    s: &LoadedStudy,
    ci: usize,
    rc: &ResolvedCase,
    sets: &[(String, Scalar)],
) -> Vec<Warning> {
    let mut out = Vec::new();
    CaseCheck {
        s,
        rc,
        ci,
        sets,
        out: &mut out,
    }
    .run();
    out
}

/// The warnings the study does not silence, one per rule and key, in order.
pub(crate) fn retained(study: &Study, warnings: impl Iterator<Item = Warning>) -> Vec<Warning> {
    let silenced = &study.plausibility.silence;
    // one pass with a set (a list searched per warning is quadratic in a study of
    // thousands of cases)
    let mut seen: std::collections::HashSet<(&'static str, String)> =
        std::collections::HashSet::new();
    warnings
        .filter(|w| {
            let fresh = seen.insert((w.rule, w.path.clone()));
            !silenced.iter().any(|n| n == w.rule) && fresh
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::Overrides;

    #[test]
    fn rule_names_are_unique_and_plain() {
        for (i, r) in RULES.iter().enumerate() {
            assert!(
                r.name
                    .bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b"_.".contains(&b)),
                "{}",
                r.name
            );
            assert!(RULES[..i].iter().all(|o| o.name != r.name), "{}", r.name);
        }
    }

    #[test]
    fn the_paper_study_is_plausible() {
        let s = super::super::load_str(super::super::DELAUNE2000, "paper.yaml").unwrap();
        let v = s.validate(&Overrides::none()).unwrap();
        assert_eq!(v.warnings(None), vec![]);
    }

    /// The small fixture's case with its drive range centred at `ratio` · f₁.
    fn driven_at(ratio: f64) -> Vec<Warning> {
        let f1 = 11.1;
        let (lo, hi) = (ratio * f1 - 0.25, ratio * f1 + 0.25);
        let text = include_str!("../../tests/fixtures/small.yaml").replace(
            "f: {uniform: {min: 15.65, max: 16.15}}",
            &format!("f: {{uniform: {{min: {lo}, max: {hi}}}}}"),
        );
        assert!(text.contains(&format!("max: {hi}")));
        let s = super::super::load_str(&text, "r.yaml").unwrap();
        s.validate(&Overrides::none()).unwrap().warnings(None)
    }

    #[test]
    fn a_drive_near_a_natural_frequency_warns_and_names_the_mode() {
        let w = driven_at(0.95);
        let r: Vec<_> = w
            .iter()
            .filter(|w| w.rule == "drive_near_resonance")
            .collect();
        assert_eq!(r.len(), 1, "{w:?}");
        assert_eq!(r[0].path, "cases[0].random.f");
        assert!(r[0].loc.is_some());
        let m = &r[0].message;
        // 10.295–10.795 Hz against 11.1 Hz: 3–7 % below; 10 % of f1 (1.11 Hz) > 6ξf1
        assert!(
            m.contains("drive 10.3–10.8 Hz is 3–7 % below mode 1 (11.1 Hz, ξ = 0.37 %)"),
            "{m}"
        );
        assert!(m.contains("10 % of f_n = 1.11 Hz"), "{m}");
        assert!(m.contains("[rule `drive_near_resonance`"), "{m}");
        assert!(
            driven_at(1.5)
                .iter()
                .all(|w| w.rule != "drive_near_resonance")
        );
        // a fixed drive frequency on the command line, right on mode 2 (96 Hz)
        let s = super::super::load_str(include_str!("../../tests/fixtures/small.yaml"), "r.yaml")
            .unwrap();
        let sets = Overrides::parse(&["f=96".to_string()]).unwrap();
        let w = s.validate(&sets).unwrap().warnings(None);
        let r: Vec<_> = w
            .iter()
            .filter(|w| w.rule == "drive_near_resonance")
            .collect();
        assert_eq!(r.len(), 1, "{w:?}");
        assert!(
            r[0].message
                .contains("drive 96 Hz spans mode 2 (96 Hz, ξ = 1.42 %)"),
            "{}",
            r[0].message
        );
    }

    #[test]
    fn the_resonance_warning_is_silenced_by_name() {
        let text = include_str!("../../tests/fixtures/small.yaml")
            .replace("{min: 15.65, max: 16.15}", "{min: 10.3, max: 10.8}")
            + "plausibility:\n  silence: [drive_near_resonance]\n";
        let s = super::super::load_str(&text, "r.yaml").unwrap();
        let w = s.validate(&Overrides::none()).unwrap().warnings(None);
        assert!(w.iter().all(|w| w.rule != "drive_near_resonance"), "{w:?}");
    }

    #[test]
    fn the_resonance_distance_and_limit() {
        assert_eq!(resonance_distance(10.0, 12.0, 11.0), 0.0);
        assert!((resonance_distance(13.2, 13.8, 14.2) - 0.4).abs() < 1e-12);
        assert!((resonance_distance(15.0, 16.0, 14.2) - 0.8).abs() < 1e-12);
        // 10 % wins at light damping, 3 half-power bandwidths at heavy damping
        assert!((resonance_limit(14.2, 0.005) - 1.42).abs() < 1e-12);
        assert!((resonance_limit(100.0, 0.05) - 30.0).abs() < 1e-12);
        assert_eq!(sig3(13.2), "13.2");
        assert_eq!(sig3(0.0037 * 100.0), "0.37");
        assert_eq!(pct(0.0282), "3");
    }

    #[test]
    fn a_gap_in_mm_warns_where_it_is_written() {
        let text = super::super::DELAUNE2000.replace("gap: 0.925e-3", "gap: 1.2");
        let s = super::super::load_str(&text, "p.yaml").unwrap();
        let w = s.validate(&Overrides::none()).unwrap().warnings(None);
        // every case draws g: the base value is not read, the cases' ranges are plausible
        assert_eq!(w, vec![]);
        let s = super::super::load_str(
            &super::super::DELAUNE2000.replace("max: 1.0e-3}}", "max: 1.2}}"),
            "p.yaml",
        )
        .unwrap();
        let w = s.validate(&Overrides::none()).unwrap().warnings(None);
        assert_eq!(w.len(), 2, "{w:?}");
        assert_eq!(w[0].path, "cases[0].random.g");
        assert!(w[0].line("p.yaml").contains("reaches 1.2 m"), "{w:?}");
        // from the command line
        let sets = Overrides::parse(&["drive.r=25".to_string()]).unwrap();
        let w = s.validate(&sets).unwrap().warnings(Some("case1"));
        assert!(
            w.iter()
                .any(|w| w.cli.as_deref() == Some("--set drive.r=25") && w.path == "drive.r"),
            "{w:?}"
        );
    }
}
