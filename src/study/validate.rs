//! Physical validation of a study: every value that makes no sense is reported with its
//! key path and what was expected. One function per section of the study ([`rig`] and
//! the other blocks in [`super::validate_blocks`], the cases' structure in
//! [`super::validate_cases`]).
//!
//! [`rig`]: super::validate_blocks::rig

use super::checks::Check;
use super::error::{Diagnostic, number};
use super::limits::{MAX_SAMPLES, MAX_STEPS};
use super::names::valid_name;
use super::params::{build_basis, params_from};
use super::schema::{Model, Study};
use super::validate_blocks::{reference, rig};
use crate::rig::ModalBasis;
use crate::sampling::Design;

/// A count of steps in words: 4 significant digits, "more than 1e308" when it overflows.
fn steps_text(n: f64) -> String {
    if n.is_finite() {
        number(format!("{n:.3e}").parse().unwrap_or(n))
    } else {
        "more than 1e308".into()
    }
}

/// Physical validation of a study's values (cases not included).
pub fn study(s: &Study) -> Vec<Diagnostic> {
    study_with_basis(s, None)
}

/// [`study`], with the stability check on `basis` when given instead of the basis built from
/// `s.rig` (the same basis when `s.rig` is the one `basis` was built from: a sample whose
/// variables leave `rig` alone need not solve the beam again).
pub fn study_with_basis(s: &Study, basis: Option<&ModalBasis>) -> Vec<Diagnostic> {
    let mut c = values(s);
    if c.out.is_empty() {
        match basis {
            Some(b) => stability(&mut c, s, b),
            None => {
                built(&mut c, s);
            }
        }
    }
    c.out
}

/// [`study`], and the modal basis built from `s.rig` for its stability check (None when
/// the check was not reached: an earlier problem, or a basis that cannot be built).
pub fn study_and_basis(s: &Study) -> (Vec<Diagnostic>, Option<ModalBasis>) {
    let mut c = values(s);
    let basis = if c.out.is_empty() {
        built(&mut c, s)
    } else {
        None
    };
    (c.out, basis)
}

/// Every section's values, before the stability of the time step.
fn values(s: &Study) -> Check {
    let mut c = Check::new();
    if !valid_name(&s.name) {
        c.err(
            "name",
            format!("`{}` cannot be used as a folder name", s.name),
            "letters, digits, `-`, `_` or `.` (not first), at most 100 characters",
        );
    }
    rig(&mut c, s);
    super::validate_supports::supports(&mut c, s);
    friction(&mut c, s);
    super::validate_drive::drive(&mut c, s);
    time(&mut c, s);
    sampling(&mut c, s);
    report(&mut c, s);
    if let Some(r) = &s.reference {
        reference(&mut c, r);
    }
    analysis(&mut c, s);
    model(&mut c, s);
    regimes(&mut c, s);
    c
}

/// The basis of `s.rig` built, and the stability check on it (the basis, None when it
/// cannot be built: the problem is said).
fn built(c: &mut Check, s: &Study) -> Option<ModalBasis> {
    match build_basis(s) {
        Err((p, m)) => {
            c.err(&p, m, "a modal basis that can be built");
            None
        }
        Ok(b) => {
            stability(c, s, &b);
            Some(b)
        }
    }
}

/// The stability of the time step on `basis` with the study's contact (needs a valid
/// basis and contact: checked after every other value).
fn stability(c: &mut Check, s: &Study, basis: &ModalBasis) {
    let p = params_from(s, basis.clone());
    let limit = p.stability_limit();
    super::dt_auto::dt0_stable(c, s, limit);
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

/// The friction law (`friction:`).
fn friction(c: &mut Check, s: &Study) {
    super::validate_supports::friction_block(c, "friction", &s.friction);
}

/// Time step, duration and averaging window (`time:`), and the steps per sample.
fn time(c: &mut Check, s: &Study) {
    let t = &s.time;
    super::dt_auto::check(c, s);
    if !(t.auto && t.dt == 0.0) {
        c.positive("time.dt", t.dt);
    }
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
}

/// Samples per case and the design (`sampling:`).
fn sampling(c: &mut Check, s: &Study) {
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
}

/// Report settings (`report:`): a template folder inside the study's own.
fn report(c: &mut Check, s: &Study) {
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
}

/// Statistics settings (`analysis:`): grid, bins, prominence, bootstrap, verdict rules
/// (its counts are among the Limits: the same checks read a run.json back).
fn analysis(c: &mut Check, s: &Study) {
    super::limits::analysis(c, &s.analysis);
}

/// An analytic test model's coefficients (`model:`).
fn model(c: &mut Check, s: &Study) {
    if let Model::SobolG(g) = &s.model {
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
    if let Model::Ishigami(m) = &s.model {
        c.finite("model.ishigami.a", m.a);
        c.finite("model.ishigami.b", m.b);
    }
}

/// Regime classification thresholds (`regimes:`).
fn regimes(c: &mut Check, s: &Study) {
    c.fraction("regimes.no_contact_below", s.regimes.no_contact_below);
    c.fraction("regimes.sticking_above", s.regimes.sticking_above);
    c.fraction("regimes.rubbing_above", s.regimes.rubbing_above);
    c.non_negative("regimes.impacting_below", s.regimes.impacting_below);
}

#[cfg(test)]
mod fit_tests {
    use crate::study::{StudyError, load_str};

    const HYBRID: &str = include_str!("../../studies/rig_hybrid.yaml");

    /// The first diagnostic of a study text: (key path, line, message).
    fn first(text: &str) -> (String, Option<usize>, String) {
        let l = load_str(text, "t.yaml").unwrap();
        match l.validate(&crate::study::Overrides::none()) {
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
        load_str(&ones, "t.yaml")
            .unwrap()
            .validate(&crate::study::Overrides::none())
            .unwrap();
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
        load_str(&good, "t.yaml")
            .unwrap()
            .validate(&crate::study::Overrides::none())
            .unwrap();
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
