//! Physical validation of a study: every value that makes no sense is reported with its
//! key path and what was expected.

use super::error::{Diagnostic, number};
use super::schema::{Basis, NormalisationSpec, Study};
use super::validate_blocks::{fit, masses_match_normalisation, measured, reference};
use super::{VARIABLES, build_basis, params_from, tree, variable_path};
use crate::rig::ModalBasis;
use crate::sampling::{Design, Distribution};

pub use super::limits::{MAX_MODES, MAX_SAMPLES, MAX_STEPS, mode_count};
/// Largest magnitude of an angle in degrees (one turn, either way).
pub const MAX_ANGLE_DEG: f64 = 360.0;

/// The sampling of case `ci`, with its `set: {sampling.…}` overrides.
pub fn case_sampling(s: &Study, ci: usize) -> crate::study::schema::Sampling {
    let mut t = tree::to_tree(&tree::shell(s));
    for (k, v) in s.cases[ci].set.iter() {
        let path = tree::normalise_path(k);
        if path.starts_with("sampling.") {
            let _ = tree::set(&mut t, &path, v);
        }
    }
    tree::from_tree(&t)
        .map(|st| st.sampling)
        .unwrap_or_else(|_| s.sampling.clone())
}

/// The diagnostics found so far, with the checks of one value each (also used by
/// [`super::validate_blocks`]).
pub(super) struct Check {
    pub(super) out: Vec<Diagnostic>,
}

impl Check {
    pub(super) fn err(&mut self, path: &str, msg: String, expected: &str) {
        self.out
            .push(Diagnostic::new(path, &msg).expected(expected));
    }
    /// finite and > 0
    pub(super) fn positive(&mut self, path: &str, x: f64) {
        if !(x.is_finite() && x > 0.0) {
            self.err(
                path,
                format!("must be a positive number, got {}", number(x)),
                "a finite number > 0",
            );
        }
    }
    /// finite and ≥ 0
    pub(super) fn non_negative(&mut self, path: &str, x: f64) {
        if !(x.is_finite() && x >= 0.0) {
            self.err(
                path,
                format!("must be zero or positive, got {}", number(x)),
                "a finite number ≥ 0",
            );
        }
    }
    pub(super) fn finite(&mut self, path: &str, x: f64) {
        if !x.is_finite() {
            self.err(
                path,
                format!("must be a finite number, got {}", number(x)),
                "a finite number",
            );
        }
    }
    /// an angle in degrees: finite and from −[`MAX_ANGLE_DEG`] to +[`MAX_ANGLE_DEG`] (any
    /// direction once round, either way; 1e300° is a typo, not an angle)
    pub(super) fn angle(&mut self, path: &str, x: f64) {
        if !(x.is_finite() && x.abs() <= MAX_ANGLE_DEG) {
            self.err(
                path,
                format!(
                    "must be an angle from −{} to {} degrees, got {}",
                    number(MAX_ANGLE_DEG),
                    number(MAX_ANGLE_DEG),
                    number(x)
                ),
                "an angle in degrees, e.g. 45 (at most one turn either way)",
            );
        }
    }
    /// damping ratio in [0, 1)
    pub(super) fn ratio(&mut self, path: &str, x: f64) {
        if !(x.is_finite() && (0.0..1.0).contains(&x)) {
            self.err(
                path,
                format!("damping ratio must be in [0, 1), got {}", number(x)),
                "a fraction such as 0.015 (1.5 %), at least 0 and below 1",
            );
        }
    }
    pub(super) fn fraction(&mut self, path: &str, x: f64) {
        if !(x.is_finite() && (0.0..=1.0).contains(&x)) {
            self.err(
                path,
                format!("must be a fraction in [0, 1], got {}", number(x)),
                "a number from 0 to 1",
            );
        }
    }
}

/// The names at a run folder's top level that are wearwork's own (its files and the
/// folders that are not cases): a case of one of these names would share its folder with
/// them. Compared without regard to case (a case-insensitive file system).
pub const RESERVED_CASE_NAMES: [&str; 9] = [
    "templates",
    "drift",
    "study.yaml",
    "study-original.yaml",
    "summary.json",
    "provenance.json",
    "columns.json",
    "index.html",
    "signoff.json",
];

/// A count of steps in words: 4 significant digits, "more than 1e308" when it overflows.
fn steps_text(n: f64) -> String {
    if n.is_finite() {
        number(format!("{n:.3e}").parse().unwrap_or(n))
    } else {
        "more than 1e308".into()
    }
}

/// A folder-safe name: letters, digits, `-`, `_`, `.`, not starting with `.`.
pub fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 100
        && !s.starts_with('.')
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_' || b == b'.')
}

/// Physical validation of a study's values (cases not included).
pub fn study(s: &Study) -> Vec<Diagnostic> {
    study_with_basis(s, None)
}

/// [`study`], with the stability check on `basis` when given instead of the basis built from
/// `s.rig` (the same basis when `s.rig` is the one `basis` was built from: a sample whose
/// variables leave `rig` alone need not solve the beam again).
pub fn study_with_basis(s: &Study, basis: Option<&ModalBasis>) -> Vec<Diagnostic> {
    let mut c = Check { out: Vec::new() };
    if !valid_name(&s.name) {
        c.err(
            "name",
            format!("`{}` cannot be used as a folder name", s.name),
            "letters, digits, `-`, `_` or `.` (not first), at most 100 characters",
        );
    }
    // --- rig
    let norm = s.rig.normalisation;
    match &s.rig.basis {
        Basis::Tabulated(t) => {
            if t.modes.is_empty() {
                c.err(
                    "rig.basis.tabulated.modes",
                    "no modes given".into(),
                    "at least one mode",
                );
            }
            c.out.extend(mode_count(s));
            for (i, m) in t.modes.iter().enumerate() {
                let p = format!("rig.basis.tabulated.modes[{i}]");
                c.positive(&format!("{p}.f_hz"), m.f_hz);
                c.positive(&format!("{p}.m_kg"), m.m_kg);
                c.ratio(&format!("{p}.xi"), m.xi);
                c.finite(&format!("{p}.phi_contact"), m.phi_contact);
                c.finite(&format!("{p}.phi_drive"), m.phi_drive);
                if let Some(k) = m.k_n_per_m {
                    c.positive(&format!("{p}.k_n_per_m"), k);
                    let w = 2.0 * std::f64::consts::PI * m.f_hz;
                    let kd = m.m_kg * w * w;
                    if k.is_finite() && kd.is_finite() && kd > 0.0 && ((k - kd) / kd).abs() > 0.01 {
                        c.err(
                            &format!("{p}.k_n_per_m"),
                            format!(
                                "k = {k:.4e} N/m disagrees with m (2π f)² = {kd:.4e} N/m by {:.1} %",
                                100.0 * (k - kd) / kd
                            ),
                            "k_n_per_m within 1 % of m_kg·(2π·f_hz)², or leave it out to derive it",
                        );
                    }
                }
                match norm {
                    NormalisationSpec::Contact if (m.phi_contact - 1.0).abs() > 1e-9 => c.err(
                        &format!("{p}.phi_contact"),
                        format!(
                            "is {} but the normalisation is `contact`",
                            number(m.phi_contact)
                        ),
                        "phi_contact: 1 for every mode (or another rig.normalisation)",
                    ),
                    NormalisationSpec::UnitMass if (m.m_kg - 1.0).abs() > 1e-9 => c.err(
                        &format!("{p}.m_kg"),
                        format!("is {} but the normalisation is `unit_mass`", number(m.m_kg)),
                        "m_kg: 1 for every mode (or another rig.normalisation)",
                    ),
                    _ => {}
                }
            }
            if !t.modes.is_empty() && t.modes.iter().all(|m| m.phi_contact == 0.0) {
                c.err(
                    "rig.basis.tabulated.modes",
                    "no mode moves the contact point (every phi_contact is 0)".into(),
                    "at least one non-zero phi_contact",
                );
            }
        }
        Basis::Beam(b) => {
            let p = "rig.basis.beam";
            if let Err(e) = b.model.validate() {
                c.err(&format!("{p}.model"), e.to_string(), "a valid beam model");
            }
            if b.n_modes == 0 || b.n_modes > MAX_MODES {
                c.err(
                    &format!("{p}.n_modes"),
                    format!("must be 1 to {MAX_MODES}, got {}", b.n_modes),
                    &format!("1 to {MAX_MODES} modes"),
                );
            }
            if b.xi.is_empty() {
                c.err(
                    &format!("{p}.xi"),
                    "no damping ratio given".into(),
                    "a list of at least one damping ratio",
                );
            }
            for (i, x) in b.xi.iter().enumerate() {
                c.ratio(&format!("{p}.xi[{i}]"), *x);
            }
            measured(&mut c, &format!("{p}.measured"), &b.measured, false);
            masses_match_normalisation(&mut c, p, &b.measured, norm);
            if let Some(f) = &b.fit {
                fit(&mut c, p, &b.model, &b.measured, f);
            }
        }
        Basis::Hybrid(h) => {
            let p = "rig.basis.hybrid";
            if let Err(e) = h.model.validate() {
                c.err(&format!("{p}.model"), e.to_string(), "a valid beam model");
            }
            if h.measured.is_empty() || h.measured.len() > MAX_MODES {
                c.err(
                    &format!("{p}.measured"),
                    format!("{} measured modes given", h.measured.len()),
                    &format!("1 to {MAX_MODES} measured modes"),
                );
            }
            measured(&mut c, &format!("{p}.measured"), &h.measured, true);
            if norm == NormalisationSpec::AsGiven {
                c.err(
                    "rig.normalisation",
                    "is `as_given`, but a hybrid basis scales the beam's shapes to go with its measured masses, so it must say how".into(),
                    "contact, max_abs or unit_mass: the normalisation the measured masses are in",
                );
            }
            masses_match_normalisation(&mut c, p, &h.measured, norm);
            if let Some(f) = &h.fit {
                fit(&mut c, p, &h.model, &h.measured, f);
            }
        }
    }
    // --- support
    c.positive("support.kc", s.support.kc);
    c.non_negative("support.cc", s.support.cc);
    c.positive("support.gap", s.support.gap);
    c.finite("support.x", s.support.x);
    c.finite("support.y", s.support.y);
    let e = s.support.x.hypot(s.support.y);
    if s.support.gap > 0.0 && e.is_finite() && e >= 0.5 * s.support.gap {
        // blamed on the larger of the two offsets
        let key = if s.support.y.abs() > s.support.x.abs() {
            "support.y"
        } else {
            "support.x"
        };
        c.err(
            key,
            format!(
                "the support offset sqrt(x² + y²) = {e:.3e} m is not inside the radial clearance g/2 = {:.3e} m: the tube would rest pressed on the support",
                0.5 * s.support.gap
            ),
            "an offset smaller than half the diametral gap",
        );
    }
    // --- friction
    let f = &s.friction;
    c.non_negative("friction.mu", f.mu);
    if let Some(ms) = f.mu_static {
        c.non_negative("friction.mu_static", ms);
    }
    if let Some(k) = f.k_t {
        c.positive("friction.k_t", k);
    }
    if let Some(ct) = f.c_t {
        c.non_negative("friction.c_t", ct);
    }
    c.positive("friction.v_stick", f.v_stick);
    c.positive("friction.v_reg", f.v_reg);
    // --- drive
    c.positive("drive.m1", s.drive.m1);
    c.positive("drive.m2", s.drive.m2);
    c.positive("drive.r", s.drive.r);
    c.positive("drive.alpha", s.drive.alpha);
    c.angle("drive.beta_deg", s.drive.beta_deg);
    c.positive("drive.f_hz", s.drive.f_hz);
    // --- time
    let t = &s.time;
    c.positive("time.dt", t.dt);
    c.positive("time.t_end", t.t_end);
    c.non_negative("time.t_avg", t.t_avg);
    if t.t_avg.is_finite() && t.t_end.is_finite() && t.t_avg >= t.t_end {
        c.err(
            "time.t_avg",
            format!(
                "the averaging window starts at {} s, not before the end t_end = {} s",
                number(t.t_avg),
                number(t.t_end)
            ),
            "t_avg < t_end",
        );
    }
    if t.dt.is_finite() && t.dt > 0.0 && t.t_end.is_finite() && t.t_end / t.dt > MAX_STEPS {
        c.err(
            "time.t_end",
            format!(
                "t_end / dt = {} steps per sample is beyond the limit of {}",
                steps_text(t.t_end / t.dt),
                number(MAX_STEPS)
            ),
            "a duration of seconds to minutes (the paper: 16 s at dt = 3e-5 s)",
        );
    }
    // --- sampling
    if s.sampling.samples == 0 || s.sampling.samples > MAX_SAMPLES {
        c.err(
            "sampling.samples",
            format!(
                "{} samples per case is outside 1 to {MAX_SAMPLES}",
                s.sampling.samples
            ),
            "the paper used 400; 1 to 10 000 000",
        );
    } else if matches!(s.sampling.design, Design::Sobol | Design::Saltelli)
        && s.sampling.samples > crate::sampling::SOBOL_MAX_POINTS
    {
        c.err(
            "sampling.samples",
            format!(
                "{} Sobol points; sobol_burley gives at most 2^16 = 65536 per seed",
                s.sampling.samples
            ),
            "at most 65536 samples with design sobol or saltelli (or design mc / lhs)",
        );
    }
    // --- report
    if let Some(t) = &s.report.templates {
        let p = std::path::Path::new(t);
        let escapes = p.is_absolute()
            || p.components().any(|c| {
                !matches!(
                    c,
                    std::path::Component::Normal(_) | std::path::Component::CurDir
                )
            });
        if t.is_empty() || escapes {
            c.err(
                "report.templates",
                format!("`{t}` is not a folder inside the study's own folder"),
                "a relative path without `..`, e.g. `my_templates`",
            );
        }
    }
    // --- reference
    if let Some(r) = &s.reference {
        reference(&mut c, r);
    }
    // --- analysis (its counts are among the Limits: the same checks read a run.json back)
    super::limits::analysis(&mut c, &s.analysis);
    if let crate::study::schema::Model::SobolG(g) = &s.model {
        if g.a.is_empty() {
            c.err(
                "model.sobol_g.a",
                "no coefficients".into(),
                "a list of coefficients a_i ≥ 0",
            );
        }
        for (i, x) in g.a.iter().enumerate() {
            c.non_negative(&format!("model.sobol_g.a[{i}]"), *x);
        }
    }
    if let crate::study::schema::Model::Ishigami(m) = &s.model {
        c.finite("model.ishigami.a", m.a);
        c.finite("model.ishigami.b", m.b);
    }
    // --- regimes
    c.fraction("regimes.no_contact_below", s.regimes.no_contact_below);
    c.fraction("regimes.sticking_above", s.regimes.sticking_above);
    c.fraction("regimes.rubbing_above", s.regimes.rubbing_above);
    c.non_negative("regimes.impacting_below", s.regimes.impacting_below);

    // --- stability of the time step (needs a valid basis and contact)
    if c.out.is_empty() {
        let built = match basis {
            Some(b) => Ok(b.clone()),
            None => build_basis(s),
        };
        match built {
            Err((p, m)) => c.err(&p, m, "a modal basis that can be built"),
            Ok(basis) => {
                let p = params_from(s, basis);
                let limit = p.stability_limit();
                let stable = p.time.dt <= limit;
                if !stable {
                    c.err(
                        "time.dt",
                        format!(
                            "dt = {:.3e} s is above the stability limit {limit:.3e} s of the explicit scheme for this modal basis with K_c = {:.3e} N/m and K_t = {:.3e} N/m",
                            p.time.dt, p.contact.kc, p.friction.k_t
                        ),
                        &format!("dt ≤ {limit:.3e} s"),
                    );
                }
            }
        }
    }
    c.out
}

/// The two ends of a distribution's range, with the key they come from (for unbounded
/// distributions, the 1e-9 and 1 − 1e-9 quantiles).
pub fn range_ends(d: &Distribution) -> Vec<(&'static str, f64)> {
    match d {
        Distribution::Uniform(b) => vec![("uniform.min", b.min), ("uniform.max", b.max)],
        Distribution::TruncatedNormal(t) => vec![
            ("truncated_normal.min", t.min),
            ("truncated_normal.max", t.max),
        ],
        Distribution::Triangular(t) => vec![("triangular.min", t.min), ("triangular.max", t.max)],
        Distribution::Normal(_) => vec![
            ("normal", d.quantile(1e-9)),
            ("normal", d.quantile(1.0 - 1e-9)),
        ],
        Distribution::Lognormal(_) => vec![
            ("lognormal", d.quantile(1e-9)),
            ("lognormal", d.quantile(1.0 - 1e-9)),
        ],
        Distribution::Discrete(v) => vec![
            (
                "discrete.values",
                v.values.iter().cloned().fold(f64::INFINITY, f64::min),
            ),
            (
                "discrete.values",
                v.values.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            ),
        ],
        Distribution::Fixed(_) => vec![],
    }
}

/// A distribution's own parameters.
fn distribution(c: &mut Check, vp: &str, d: &Distribution) {
    let inverted = |c: &mut Check, path: &str, lo: f64, hi: f64| {
        if lo.is_finite() && hi.is_finite() && lo >= hi {
            c.err(
                path,
                format!(
                    "the bounds are inverted or empty: min = {} ≥ max = {}",
                    number(lo),
                    number(hi)
                ),
                "min < max (use `fixed: VALUE` for a constant)",
            );
        }
    };
    match d {
        Distribution::Uniform(b) => {
            c.finite(&format!("{vp}.uniform.min"), b.min);
            c.finite(&format!("{vp}.uniform.max"), b.max);
            inverted(c, &format!("{vp}.uniform.max"), b.min, b.max);
        }
        Distribution::Normal(n) => {
            c.finite(&format!("{vp}.normal.mean"), n.mean);
            c.positive(&format!("{vp}.normal.sd"), n.sd);
        }
        Distribution::TruncatedNormal(t) => {
            let p = format!("{vp}.truncated_normal");
            c.finite(&format!("{p}.mean"), t.mean);
            c.positive(&format!("{p}.sd"), t.sd);
            c.finite(&format!("{p}.min"), t.min);
            c.finite(&format!("{p}.max"), t.max);
            inverted(c, &format!("{p}.max"), t.min, t.max);
        }
        Distribution::Lognormal(l) => {
            c.finite(&format!("{vp}.lognormal.mu"), l.mu);
            c.positive(&format!("{vp}.lognormal.sigma"), l.sigma);
        }
        Distribution::Triangular(t) => {
            let p = format!("{vp}.triangular");
            c.finite(&format!("{p}.min"), t.min);
            c.finite(&format!("{p}.mode"), t.mode);
            c.finite(&format!("{p}.max"), t.max);
            inverted(c, &format!("{p}.max"), t.min, t.max);
            if t.min.is_finite() && t.max.is_finite() && !(t.min..=t.max).contains(&t.mode) {
                c.err(
                    &format!("{p}.mode"),
                    format!("mode {} is outside [{}, {}]", t.mode, t.min, t.max),
                    "min ≤ mode ≤ max",
                );
            }
        }
        Distribution::Discrete(v) => {
            if v.values.is_empty() {
                c.err(
                    &format!("{vp}.discrete.values"),
                    "no values given".into(),
                    "a list of at least one value",
                );
            }
            for (i, x) in v.values.iter().enumerate() {
                c.finite(&format!("{vp}.discrete.values[{i}]"), *x);
            }
        }
        Distribution::Fixed(x) => c.finite(&format!("{vp}.fixed"), *x),
    }
}

/// The cases' structure: names, overrides, random variables.
pub fn cases(s: &Study) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    if s.cases.is_empty() {
        out.push(
            Diagnostic::new("cases", "the study has no case")
                .expected("at least one case with a name"),
        );
    }
    // each name's first case (one pass, not a search of the cases before each)
    let mut first = std::collections::HashMap::new();
    for (i, case) in s.cases.iter().enumerate() {
        let j = *first.entry(case.name.as_str()).or_insert(i);
        if j != i {
            let m = format!("case name `{}` is already used by cases[{j}]", case.name);
            let d = Diagnostic::new(&format!("cases[{i}].name"), &m);
            out.push(d.expected("a unique name per case"));
        }
        out.extend(case_structure(s, i));
    }
    out
}

/// One case's structure (not its physics, which needs the overrides applied).
pub fn case_structure(s: &Study, ci: usize) -> Vec<Diagnostic> {
    let mut c = Check { out: Vec::new() };
    let case = &s.cases[ci];
    let p = format!("cases[{ci}]");
    if !valid_name(&case.name) {
        c.err(
            &format!("{p}.name"),
            format!("`{}` cannot be used as a folder name", case.name),
            "letters, digits, `-`, `_` or `.` (not first)",
        );
    }
    if let Some(r) = RESERVED_CASE_NAMES
        .iter()
        .find(|r| r.eq_ignore_ascii_case(&case.name))
    {
        c.err(
            &format!("{p}.name"),
            format!(
                "`{}` is the name of wearwork's own `{r}` in a run folder: the case's folder would share it",
                case.name
            ),
            &format!(
                "a case name other than {}",
                RESERVED_CASE_NAMES.join(", ")
            ),
        );
    }
    let t = tree::to_tree(&tree::shell(s));
    for (k, v) in case.set.iter() {
        let path = tree::normalise_path(k);
        if path.starts_with("cases") {
            c.err(
                &format!("{p}.set.{k}"),
                "a case cannot override the cases".into(),
                "a path into rig, support, friction, drive, time or regimes",
            );
            continue;
        }
        let mut probe = t.clone();
        if let Err(m) = tree::set(&mut probe, &path, v) {
            c.err(
                &format!("{p}.set.{k}"),
                format!("cannot override: {m}"),
                "an existing value's dotted path, e.g. drive.m1",
            );
        }
    }
    let mut seen: Vec<(String, String)> = Vec::new();
    if let Some(k) = s.model.inputs() {
        // an analytic model: the variables are its inputs, in order, with any names
        if case.random.len() != k {
            c.err(
                &format!("{p}.random"),
                format!(
                    "the analytic model takes {k} inputs, {} random variables are declared",
                    case.random.len()
                ),
                &format!("{k} random variables, in the order of the model's inputs"),
            );
        }
        for (name, d) in case.random.iter() {
            distribution(&mut c, &format!("{p}.random.{name}"), d);
        }
        let sampling = case_sampling(s, ci);
        if let Err(m) =
            crate::sampling::Plan::check(sampling.design, case.random.len(), sampling.samples)
        {
            c.err(&format!("{p}.random"), m, "a design the sampler can make");
        }
        return c.out;
    }
    for (name, d) in case.random.iter() {
        let vp = format!("{p}.random.{name}");
        let path = variable_path(name);
        let known = VARIABLES.iter().any(|(n, _, _)| *n == name);
        if path.starts_with("cases") || path.starts_with("name") || path.starts_with("description")
        {
            c.err(
                &vp,
                format!("`{name}` cannot be a random variable"),
                "a numeric study value",
            );
            continue;
        }
        if let Err(m) = tree::is_number_slot(&t, &path) {
            let names: Vec<&str> = VARIABLES.iter().map(|(n, _, _)| *n).collect();
            c.err(
                &vp,
                if known {
                    m
                } else {
                    format!("unknown random variable `{name}`: {m}")
                },
                &format!(
                    "one of {} or the dotted path of a numeric study value",
                    names.join(", ")
                ),
            );
            continue;
        }
        if let Some((other, _)) = seen.iter().find(|(_, q)| *q == path) {
            c.err(
                &vp,
                if *name == path {
                    format!("`{path}` is already drawn by random variable `{other}`")
                } else {
                    format!("`{name}` sets `{path}`, already set by random variable `{other}`")
                },
                "each study value drawn by one variable",
            );
        }
        seen.push((name.clone(), path));
        distribution(&mut c, &vp, d);
    }
    // a value both set and drawn: the draw would silently replace the set value
    for (k, _) in case.set.iter() {
        let path = tree::normalise_path(k);
        if let Some((name, _)) = seen.iter().find(|(_, q)| *q == path) {
            c.err(
                &format!("{p}.set.{k}"),
                format!(
                    "`{path}` is set here and also drawn by random variable `{name}`, which would replace the set value"
                ),
                "a value either set or drawn, not both",
            );
        }
    }
    let sampling = case_sampling(s, ci);
    if let Err(m) =
        crate::sampling::Plan::check(sampling.design, case.random.len(), sampling.samples)
    {
        c.err(&format!("{p}.random"), m, "a design the sampler can make");
    }
    c.out
}

#[cfg(test)]
mod fit_tests {
    use crate::study::{StudyError, load_str};

    const HYBRID: &str = include_str!("../../studies/rig_hybrid.yaml");

    /// The first diagnostic of a study text: (key path, line, message).
    fn first(text: &str) -> (String, Option<usize>, String) {
        let l = load_str(text, "t.yaml").unwrap();
        match l.validate() {
            Err(StudyError::Invalid { diagnostics, .. }) => {
                let d = &diagnostics[0];
                (d.path.clone(), d.loc.map(|l| l.line), d.message.clone())
            }
            other => panic!("not refused: {other:?}"),
        }
    }

    fn line_of(text: &str, needle: &str) -> usize {
        text.lines().position(|l| l.contains(needle)).unwrap() + 1
    }

    /// A hybrid basis declaring `unit_mass` while its measured masses are Table 1's (not
    /// 1 kg) contradicts itself: refused at the first such mass, with its line.
    #[test]
    fn hybrid_unit_mass_with_table_masses_is_refused() {
        let text = HYBRID.replacen("normalisation: contact", "normalisation: unit_mass", 1);
        let (path, line, msg) = first(&text);
        assert_eq!(path, "rig.basis.hybrid.measured[0].m_kg");
        assert_eq!(line, Some(line_of(&text, "{f_hz: 11.1, m_kg: 0.83")));
        assert!(
            msg.contains("is 0.83 kg but rig.normalisation is `unit_mass`"),
            "{msg}"
        );
        // with 1 kg masses it is consistent
        let ones = text
            .lines()
            .map(|l| {
                if l.trim_start().starts_with("- {f_hz:") && l.contains("m_kg:") {
                    let a = l.find("m_kg: ").unwrap() + 6;
                    let b = a + l[a..].find(',').unwrap();
                    format!("{}1.0{}", &l[..a], &l[b..])
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        load_str(&ones, "t.yaml").unwrap().validate().unwrap();
    }

    #[test]
    fn hybrid_as_given_is_refused() {
        let text = HYBRID.replacen("normalisation: contact", "normalisation: as_given", 1);
        let (path, line, msg) = first(&text);
        assert_eq!(path, "rig.normalisation");
        assert_eq!(line, Some(line_of(&text, "normalisation: as_given")));
        assert!(msg.contains("must say how"), "{msg}");
    }

    /// The `fit:` block's own checks: an unknown path, bounds outside the model's domain,
    /// an empty reason, a repeated normalisation.
    #[test]
    fn fit_block_is_checked() {
        let block = |unknowns: &str, norms: &str| {
            HYBRID.replacen(
                "      measured:\n",
                &format!(
                    "      fit:\n        normalisations: {norms}\n        unknowns:\n{unknowns}      measured:\n"
                ),
                1,
            )
        };
        let good = block(
            "          - {path: bodies.0.mass, min: 0.3, max: 3.0, why: not weighed}\n",
            "[contact, max_abs]",
        );
        load_str(&good, "t.yaml").unwrap().validate().unwrap();
        for (unknowns, norms, path, frag) in [
            (
                "          - {path: bodies.0.colour, min: 0.3, max: 3.0, why: x}\n",
                "[contact]",
                "rig.basis.hybrid.fit.unknowns[0].path",
                "fittable numbers",
            ),
            (
                "          - {path: bodies.0.mass, min: 0.0, max: 3.0, why: x}\n",
                "[contact]",
                "rig.basis.hybrid.fit.unknowns[0].min",
                "not valid at the bound 0",
            ),
            (
                "          - {path: contact_at, min: 0.3, max: 0.9, why: x}\n",
                "[contact]",
                "rig.basis.hybrid.fit.unknowns[0].max",
                "not valid at the bound 0.9",
            ),
            (
                "          - {path: root_k_rot, min: 1.0e3, max: 1.0e5, why: ' '}\n",
                "[contact]",
                "rig.basis.hybrid.fit.unknowns[0].why",
                "is empty",
            ),
            (
                "          - {path: root_k_rot, min: 1.0e3, max: 1.0e5, why: x}\n",
                "[contact, contact]",
                "rig.basis.hybrid.fit.normalisations[1]",
                "twice",
            ),
        ] {
            let text = block(unknowns, norms);
            let (p, line, msg) = first(&text);
            assert_eq!(p, path, "{msg}");
            assert!(msg.contains(frag), "{path}: {msg}");
            assert!(line.is_some(), "{path}: no line");
        }
    }
}
