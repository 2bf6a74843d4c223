//! Study files: schema, loading, validation, and resolution of a case (+ sample) into the
//! parameters of one simulation.

pub mod calibration;
pub mod diff;
pub mod drift;
pub mod error;
pub mod expect;
pub mod names;
pub mod overrides;
pub mod planning;
pub mod plausible;
pub mod schema;
pub mod shape;
pub mod signoff;
pub mod template;

pub mod limits;
mod tree;
mod validate;
mod validate_blocks;
pub mod yaml;

pub use error::{Diagnostic, StudyError, number};
pub use limits::{
    MAX_MODES, MAX_SAMPLES, MAX_STEPS, MAX_STUDY_SAMPLES, MAX_STUDY_STEPS, study_totals,
};
pub use overrides::parse_sets;
pub use schema::Study;
pub use validate::RESERVED_CASE_NAMES;

use crate::dynamics::FrictionModel;
use crate::dynamics::params::{ContactParams, DriveParams, FrictionParams, Params, TimeParams};
use crate::rig::{ModalBasis, Mode};
use crate::sampling::Distribution;
use schema::{Basis, Scalar};
use std::path::Path;
use yaml::Locations;

/// The paper study, embedded in the binary.
pub const DELAUNE2000: &str = include_str!("../../studies/delaune2000.yaml");

/// Random-variable short names and the study value each one sets (unit as in the study).
pub const VARIABLES: &[(&str, &str, &str)] = &[
    ("f", "drive.f_hz", "Hz"),
    ("beta", "drive.beta_deg", "°"),
    ("mu", "friction.mu", "-"),
    ("x", "support.x", "m"),
    ("y", "support.y", "m"),
    ("g", "support.gap", "m"),
    ("m1", "drive.m1", "kg"),
    ("m2", "drive.m2", "kg"),
];

/// The study path a random-variable name stands for (short name or dotted path).
pub fn variable_path(name: &str) -> String {
    VARIABLES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, p, _)| p.to_string())
        .unwrap_or_else(|| tree::normalise_path(name))
}

/// A parsed study with its source text and location index.
#[derive(Debug, Clone)]
pub struct LoadedStudy {
    /// File name as given (for messages).
    pub file: String,
    /// The exact bytes of the study, as text.
    pub text: String,
    /// The study; its `cases` end with the grid points of its sweeps
    /// ([`planning::sweep_cases`]).
    pub study: Study,
    /// Key path → line and column in `text`, for locating diagnostics.
    pub locations: Locations,
    /// How many of `study.cases` are written in the file (the rest are sweep points).
    pub file_cases: usize,
}

/// Largest study file read (16 MiB; the paper study is 8 KiB).
pub const MAX_STUDY_BYTES: u64 = 16 << 20;

/// Read and parse a study file (not yet validated physically).
pub fn load_file(path: &Path) -> Result<LoadedStudy, StudyError> {
    let file = path.display().to_string();
    let read = |source| StudyError::Read {
        file: file.clone(),
        source,
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| {
            use std::io::Read;
            f.take(MAX_STUDY_BYTES + 1).read_to_end(&mut bytes)
        })
        .map_err(read)?;
    if bytes.len() as u64 > MAX_STUDY_BYTES {
        return Err(StudyError::TooLarge {
            file,
            limit: MAX_STUDY_BYTES,
        });
    }
    load_bytes(&bytes, &file)
}

/// Parse a study from the bytes of a file named `file` (not yet validated physically).
pub fn load_bytes(bytes: &[u8], file: &str) -> Result<LoadedStudy, StudyError> {
    let text = text_of(bytes).map_err(|(loc, detail)| StudyError::NotText {
        file: file.to_string(),
        loc,
        detail,
    })?;
    load_str(text, file)
}

/// Line and column (1-based, in characters) of byte `at` of `bytes`, whose first `at`
/// bytes are UTF-8.
fn position(bytes: &[u8], at: usize) -> yaml::Loc {
    let head = &bytes[..at];
    let line_start = head.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let col =
        std::str::from_utf8(&head[line_start..]).map_or(at - line_start, |s| s.chars().count());
    yaml::Loc {
        line: head.iter().filter(|&&b| b == b'\n').count() + 1,
        col: col + 1,
    }
}

/// The bytes of a study as text, or where and why they are not UTF-8 text.
fn text_of(bytes: &[u8]) -> Result<&str, (Option<yaml::Loc>, String)> {
    if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
        return Err((
            Some(yaml::Loc { line: 1, col: 1 }),
            "it starts with a UTF-16 byte-order mark (save the study as UTF-8)".into(),
        ));
    }
    match std::str::from_utf8(bytes) {
        Ok(t) => Ok(t),
        Err(e) => {
            let at = e.valid_up_to();
            Err((
                Some(position(bytes, at)),
                format!(
                    "byte 0x{:02X} is not UTF-8 (a study is a YAML text file in UTF-8)",
                    bytes[at]
                ),
            ))
        }
    }
}

/// Parse a study from text (not yet validated physically).
pub fn load_str(text: &str, file: &str) -> Result<LoadedStudy, StudyError> {
    if let Some(at) = text.find('\0') {
        // UTF-16 text of ASCII characters has every other byte 0
        let head = &text.as_bytes()[..text.len().min(128)];
        let utf16 = head.len() >= 8 && 3 * head.iter().filter(|&&b| b == 0).count() > head.len();
        return Err(StudyError::NotText {
            file: file.to_string(),
            loc: Some(position(text.as_bytes(), at)),
            detail: if utf16 {
                "NUL bytes between the characters: UTF-16 text? (save the study as UTF-8)".into()
            } else {
                "a NUL byte (a study is a YAML text file)".into()
            },
        });
    }
    let (mut study, locations) = yaml::parse::<Study>(text).map_err(|d| StudyError::Invalid {
        file: file.to_string(),
        diagnostics: vec![d],
    })?;
    // the rig's sections are required unless the model is an analytic function
    if study.model.inputs().is_none()
        && let Some(d) = yaml::missing_rig_section(&locations)
    {
        return Err(StudyError::Invalid {
            file: file.to_string(),
            diagnostics: vec![d],
        });
    }
    let file_cases = study.cases.len();
    let generated = planning::sweep_cases(&study);
    study.cases.extend(generated);
    Ok(LoadedStudy {
        file: file.to_string(),
        text: text.to_string(),
        study,
        locations,
        file_cases,
    })
}

/// A random variable of a case, resolved to the study value it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomVar {
    /// Name of the variable as written in the case (`f`, `mu`, … or a dotted path).
    pub name: String,
    /// Dotted study path, e.g. `drive.f_hz`.
    pub path: String,
    /// Its distribution.
    pub dist: Distribution,
}

/// One case of a study, overrides applied and validated.
#[derive(Debug, Clone)]
pub struct ResolvedCase {
    /// Case name.
    pub name: String,
    /// Free text describing the case.
    pub description: String,
    /// The study with the case's (and the command line's) overrides applied; its `cases`
    /// are this case alone and its `sweeps` none ([`tree::shell`]: what a case resolves to
    /// does not depend on the others, and a sample's parameters need not copy them).
    pub study: Study,
    /// The case's random variables, in the file's order.
    pub vars: Vec<RandomVar>,
    tree: serde_json::Value,
    /// Modal basis of the nominal configuration (reused unless a variable touches `rig`).
    pub basis: ModalBasis,
}

/// What `check` prints for one case.
#[derive(Debug, Clone)]
pub struct CaseSummary {
    /// Case name.
    pub name: String,
    /// Number of modes in the case's modal basis.
    pub n_modes: usize,
    /// Time step (s).
    pub dt: f64,
    /// Stability limit of the time step (s) for this case's basis and contact.
    pub dt_limit: f64,
    /// Number of time steps to the end of the simulation.
    pub steps: usize,
    /// Samples of the case (`sampling.samples` with the case's overrides).
    pub samples: u64,
    /// Names of the case's random variables.
    pub vars: Vec<String>,
    /// Friction law used by the case.
    pub friction: FrictionModel,
}

impl LoadedStudy {
    fn invalid(&self, diagnostics: Vec<Diagnostic>) -> StudyError {
        StudyError::Invalid {
            file: self.file.clone(),
            diagnostics,
        }
    }

    /// Attach file positions to diagnostics that lack one.
    fn locate(&self, mut d: Diagnostic) -> Diagnostic {
        if d.loc.is_none()
            && let Some(l) = self.locations.find(&d.path)
        {
            d.loc = Some(l);
        }
        d
    }

    /// Validate the whole study: the base values, then every case. Returns one summary per
    /// case, or every problem found.
    pub fn validate(&self) -> Result<Vec<CaseSummary>, StudyError> {
        self.refuse_counts()?;
        let mut diags: Vec<Diagnostic> = validate::study(&self.study)
            .into_iter()
            .map(|d| self.locate(d))
            .collect();
        if !diags.is_empty() {
            return Err(self.invalid(diags));
        }
        self.report_template()?;
        diags.extend(
            calibration::validate(&self.study)
                .into_iter()
                .map(|d| self.locate(d)),
        );
        diags.extend(
            planning::validate(&self.study, self.file_cases)
                .into_iter()
                .map(|d| self.locate(d)),
        );
        diags.extend(
            drift::validate(&self.study, self.file_cases)
                .into_iter()
                .map(|d| self.locate(d)),
        );
        diags.extend(
            plausible::validate(&self.study)
                .into_iter()
                .map(|d| self.locate(d)),
        );
        diags.extend(
            expect::validate(&self.study)
                .into_iter()
                .map(|d| self.locate(d)),
        );
        diags.extend(
            signoff::validate(&self.study)
                .into_iter()
                .map(|d| self.locate(d)),
        );
        diags.extend(
            validate::cases(&self.study)
                .into_iter()
                .map(|d| self.locate(d)),
        );
        if !diags.is_empty() {
            return Err(self.invalid(diags));
        }
        let mut out = Vec::new();
        for (i, case) in self.study.cases.iter().enumerate() {
            match self.case(&case.name, &[]) {
                Ok(rc) => {
                    let p = rc.nominal_params();
                    out.push(CaseSummary {
                        name: rc.name.clone(),
                        n_modes: p.basis.modes.len(),
                        dt: p.time.dt,
                        dt_limit: p.stability_limit(),
                        steps: p.time.steps().0,
                        samples: rc.study.sampling.samples,
                        vars: rc.vars.iter().map(|v| v.name.clone()).collect(),
                        friction: p.friction.model,
                    });
                }
                Err(StudyError::Invalid { diagnostics, .. }) => diags.extend(diagnostics),
                Err(e) => return Err(e),
            }
            let _ = i;
        }
        if diags.is_empty() {
            diags.extend(self.totals_problem(&out));
        }
        if diags.is_empty() {
            Ok(out)
        } else {
            Err(self.invalid(diags))
        }
    }

    /// The study's own report template (`report.templates`, checked by
    /// [`validate`](Self::validate)), read: the folder resolved against the study file's
    /// folder, its `report.html` read by [`template::read_inside`] (canonicalised and
    /// inside the study's folder even through symbolic links, a regular file, bounded,
    /// UTF-8, no element a page's policy cannot make inert). None when not given.
    pub fn report_template(&self) -> Result<Option<template::OwnTemplate>, StudyError> {
        let Some(t) = &self.study.report.templates else {
            return Ok(None);
        };
        let base = Path::new(&self.file).parent().unwrap_or(Path::new("."));
        let base = if base.as_os_str().is_empty() {
            Path::new(".")
        } else {
            base
        };
        let folder = base.join(t);
        let fail = |message: String, expected: &str| {
            self.invalid(vec![self.locate(
                Diagnostic::new("report.templates", &message).expected(expected),
            )])
        };
        let expected = "a folder holding report.html, next to the study file";
        let resolved = folder.canonicalize().map_err(|e| {
            fail(
                format!("`{t}`: cannot open {}: {e}", folder.display()),
                expected,
            )
        })?;
        let inside = base.canonicalize().is_ok_and(|b| resolved.starts_with(&b));
        if !inside {
            return Err(fail(
                format!(
                    "`{t}` leads to {}, outside the study's folder {}",
                    resolved.display(),
                    base.display()
                ),
                "a folder inside the study's own folder (not a link out of it)",
            ));
        }
        let file = folder.join(template::TEMPLATE_FILE);
        if !resolved.is_dir() {
            return Err(fail(format!("`{t}` is not a folder"), expected));
        }
        if std::fs::symlink_metadata(resolved.join(template::TEMPLATE_FILE)).is_err() {
            return Err(fail(format!("`{t}` holds no report.html"), expected));
        }
        let text = template::read_inside(&file, base, "the study's folder").map_err(|m| {
            fail(
                m,
                "a regular file report.html (UTF-8, at most 1 MiB) inside the study's own folder",
            )
        })?;
        Ok(Some(template::OwnTemplate {
            named: format!("{}/{}", t.trim_end_matches('/'), template::TEMPLATE_FILE),
            text,
        }))
    }

    /// Resolve a case by name, with extra overrides from the command line
    /// (`NAME=VALUE`, NAME a random-variable name or a dotted path).
    pub fn case(&self, name: &str, sets: &[(String, Scalar)]) -> Result<ResolvedCase, StudyError> {
        let base = validate::study(&self.study);
        if !base.is_empty() {
            return Err(self.invalid(base.into_iter().map(|d| self.locate(d)).collect()));
        }
        let Some((ci, case)) = self
            .study
            .cases
            .iter()
            .enumerate()
            .find(|(_, c)| c.name == name)
        else {
            let names: Vec<&str> = self.study.cases.iter().map(|c| c.name.as_str()).collect();
            return Err(StudyError::Usage(format!(
                "{}: no case named `{name}`; the cases are: {}",
                self.file,
                names.join(", ")
            )));
        };
        let case_diags = validate::case_structure(&self.study, ci);
        if !case_diags.is_empty() {
            return Err(self.invalid(case_diags.into_iter().map(|d| self.locate(d)).collect()));
        }
        let prefix = format!("cases[{ci}]");
        let mut shell = tree::shell(&self.study);
        shell.cases.push(case.clone());
        let mut tree = tree::to_tree(&shell);
        // the case's overrides, then the command line's
        for (k, v) in case.set.iter() {
            tree::set(&mut tree, &tree::normalise_path(k), v).map_err(|m| {
                self.invalid(vec![
                    self.locate(Diagnostic::new(&format!("{prefix}.set.{k}"), &m)),
                ])
            })?;
        }
        let vars: Vec<RandomVar> = case
            .random
            .iter()
            .map(|(n, d)| RandomVar {
                name: n.clone(),
                path: variable_path(n),
                dist: d.clone(),
            })
            .collect();
        for (k, v) in sets {
            let path = variable_path(k);
            tree::set(&mut tree, &path, v)
                .map_err(|m| StudyError::Usage(format!("--set {k}={}: {m}", v.text())))?;
        }
        // command-line values of random variables fix them: each keeps its place (its
        // design dimension), so the other variables draw the same values as without the
        // override and the two runs compare sample by sample
        let vars: Vec<RandomVar> = vars
            .into_iter()
            .map(|mut rv| {
                if let Some((_, Scalar::Number(x))) =
                    sets.iter().rev().find(|(k, _)| variable_path(k) == rv.path)
                {
                    rv.dist = Distribution::Fixed(*x);
                }
                rv
            })
            .collect();
        let at = |path: &str| -> String {
            // report an overridden value at its override, other values where they stand
            if let Some((k, _)) = case
                .set
                .iter()
                .find(|(k, _)| tree::normalise_path(k) == path)
            {
                format!("{prefix}.set.{k}")
            } else {
                path.to_string()
            }
        };
        // nominal configuration: every random variable at its nominal value (the inputs of
        // an analytic model are not study values)
        let analytic = self.study.model.inputs().is_some();
        let mut nominal = tree.clone();
        for rv in vars.iter().filter(|_| !analytic) {
            tree::set(&mut nominal, &rv.path, &Scalar::Number(rv.dist.nominal())).map_err(|m| {
                self.invalid(vec![self.locate(Diagnostic::new(
                    &format!("{prefix}.random.{}", rv.name),
                    &m,
                ))])
            })?;
        }
        // a problem with a value given on the command line is blamed on `--set`, not the file
        let from_cli = |path: &str| -> Option<String> {
            sets.iter()
                .find(|(k, _)| variable_path(k) == path)
                .map(|(k, v)| format!("--set {k}={}", v.text()))
        };
        let study = tree::from_tree(&nominal).map_err(|(p, m)| match from_cli(&p) {
            Some(arg) => StudyError::Usage(format!("{arg}: `{p}`: {m}")),
            None => self.invalid(vec![self.locate(Diagnostic::new(&at(&p), &m))]),
        })?;
        let problems = validate::study(&study);
        if let Some(d) = problems.iter().find(|d| from_cli(&d.path).is_some()) {
            let arg = from_cli(&d.path).unwrap_or_default();
            let exp = d
                .expected
                .as_ref()
                .map(|e| format!(" (expected {e})"))
                .unwrap_or_default();
            return Err(StudyError::Usage(format!(
                "{arg}: `{}` {}{exp}",
                d.path, d.message
            )));
        }
        let mut diags: Vec<Diagnostic> = problems
            .into_iter()
            .map(|mut d| {
                d.path = at(&d.path);
                d.message = format!("case `{name}`: {}", d.message);
                self.locate(d)
            })
            .collect();
        if !diags.is_empty() {
            return Err(self.invalid(diags));
        }
        // every random variable at each end of its range, the others nominal
        for rv in vars.iter().filter(|_| !analytic) {
            for (end, value) in validate::range_ends(&rv.dist) {
                let mut t = nominal.clone();
                tree::set(&mut t, &rv.path, &Scalar::Number(value)).ok();
                let problems = match tree::from_tree(&t) {
                    Ok(s) => validate::study(&s),
                    Err((p, m)) => vec![Diagnostic::new(&p, &m)],
                };
                for d in problems {
                    let path = format!("{prefix}.random.{}.{end}", rv.name);
                    diags.push(self.locate(Diagnostic {
                        path,
                        loc: None,
                        message: format!(
                            "case `{name}`: with {} = {value} ({end} of its range): `{}` {}",
                            rv.name, d.path, d.message
                        ),
                        expected: d.expected,
                    }));
                }
            }
        }
        if !diags.is_empty() {
            return Err(self.invalid(diags));
        }
        let basis = build_basis(&study)
            .map_err(|(p, m)| self.invalid(vec![self.locate(Diagnostic::new(&p, &m))]))?;
        Ok(ResolvedCase {
            name: case.name.clone(),
            description: case.description.clone(),
            study,
            vars,
            tree,
            basis,
        })
    }
}

impl ResolvedCase {
    /// The value of a study path (or random-variable name) in this case, as resolved
    /// (random variables at their nominal value).
    pub fn value(&self, name_or_path: &str) -> Option<f64> {
        tree::get_number(&tree::to_tree(&self.study), &variable_path(name_or_path))
    }

    /// Parameters with every random variable at its nominal value.
    pub fn nominal_params(&self) -> Params {
        params_from(&self.study, self.basis.clone())
    }

    /// Parameters for one sample: `values[i]` is the value of `vars[i]` (its own unit).
    ///
    /// The study with the sample's values is validated as a whole (a value the study file
    /// could not hold is an error, as in the file), and the beam is solved again only when
    /// a variable sets a `rig` value: the stability check of a sample that leaves `rig`
    /// alone uses the case's basis, which is the one that `rig` gives. A variable of
    /// [`VARIABLES`] is set on the typed study directly; any other path through the study's
    /// tree (the same study either way: `typed_and_tree_paths_agree`).
    pub fn params(&self, values: &[f64]) -> Result<Params, String> {
        if values.len() != self.vars.len() {
            return Err(format!(
                "{} values for {} random variables",
                values.len(),
                self.vars.len()
            ));
        }
        let touches_rig = self.vars.iter().any(|rv| rv.path.starts_with("rig."));
        let typed = self.vars.iter().all(|rv| typed_field(&rv.path).is_some());
        let study = if typed {
            let mut study = self.study.clone();
            for (rv, &x) in self.vars.iter().zip(values) {
                if let Some(set) = typed_field(&rv.path) {
                    set(&mut study, x);
                }
            }
            study
        } else {
            self.study_through_tree(values)?
        };
        let problems = validate::study_with_basis(&study, (!touches_rig).then_some(&self.basis));
        if let Some(d) = problems.first() {
            return Err(format!("`{}`: {}", d.path, d.message));
        }
        let basis = if touches_rig {
            build_basis(&study).map_err(|(p, m)| format!("`{p}`: {m}"))?
        } else {
            self.basis.clone()
        };
        Ok(params_from(&study, basis))
    }

    /// The study with the sample's values set through the study's tree (any path).
    fn study_through_tree(&self, values: &[f64]) -> Result<Study, String> {
        let mut t = self.tree.clone();
        for (rv, &x) in self.vars.iter().zip(values) {
            tree::set(&mut t, &rv.path, &Scalar::Number(x))?;
        }
        tree::from_tree(&t).map_err(|(p, m)| format!("`{p}`: {m}"))
    }
}

/// The setter of a [`VARIABLES`] path on the typed study (None: another path).
fn typed_field(path: &str) -> Option<fn(&mut Study, f64)> {
    Some(match path {
        "drive.f_hz" => |s, x| s.drive.f_hz = x,
        "drive.beta_deg" => |s, x| s.drive.beta_deg = x,
        "friction.mu" => |s, x| s.friction.mu = x,
        "support.x" => |s, x| s.support.x = x,
        "support.y" => |s, x| s.support.y = x,
        "support.gap" => |s, x| s.support.gap = x,
        "drive.m1" => |s, x| s.drive.m1 = x,
        "drive.m2" => |s, x| s.drive.m2 = x,
        _ => return None,
    })
}

/// Build the modal basis of a (valid) study. Errors: (path, message).
pub fn build_basis(study: &Study) -> Result<ModalBasis, (String, String)> {
    let norm = study.rig.normalisation;
    match &study.rig.basis {
        Basis::Tabulated(t) => Ok(ModalBasis {
            modes: t
                .modes
                .iter()
                .map(|m| {
                    let w = 2.0 * std::f64::consts::PI * m.f_hz;
                    Mode {
                        f_hz: m.f_hz,
                        m_kg: m.m_kg,
                        k_n_per_m: m.k_n_per_m.unwrap_or(m.m_kg * w * w),
                        xi: m.xi,
                        phi_contact: m.phi_contact,
                        phi_drive: m.phi_drive,
                    }
                })
                .collect(),
        }),
        Basis::Beam(b) => {
            let modes = crate::rig::beam::solve(&b.model, b.n_modes, norm.for_beam())
                .map_err(|e| ("rig.basis.beam.model".to_string(), e.to_string()))?;
            Ok(ModalBasis {
                modes: modes
                    .iter()
                    .enumerate()
                    .map(|(i, m)| Mode {
                        f_hz: m.f_hz,
                        m_kg: m.m_kg,
                        k_n_per_m: m.k_n_per_m,
                        xi: b.xi[i.min(b.xi.len() - 1)],
                        phi_contact: m.phi_contact,
                        phi_drive: m.phi_drive,
                    })
                    .collect(),
            })
        }
        Basis::Hybrid(h) => {
            let modes = crate::rig::beam::solve(&h.model, h.measured.len(), norm.for_beam())
                .map_err(|e| ("rig.basis.hybrid.model".to_string(), e.to_string()))?;
            Ok(ModalBasis {
                modes: modes
                    .iter()
                    .zip(&h.measured)
                    .map(|(m, meas)| {
                        let w = 2.0 * std::f64::consts::PI * meas.f_hz;
                        let mass = meas.m_kg.unwrap_or(m.m_kg);
                        Mode {
                            f_hz: meas.f_hz,
                            m_kg: mass,
                            k_n_per_m: mass * w * w,
                            xi: meas.xi.unwrap_or(0.0),
                            phi_contact: m.phi_contact,
                            phi_drive: m.phi_drive,
                        }
                    })
                    .collect(),
            })
        }
    }
}

/// Kernel parameters of a (valid) study and its modal basis; study defaults applied.
pub fn params_from(study: &Study, basis: ModalBasis) -> Params {
    let fr = &study.friction;
    let mc = basis.contact_effective_mass();
    let k_t = fr.k_t.unwrap_or(schema::DEFAULT_K_T);
    Params {
        contact: ContactParams {
            kc: study.support.kc,
            cc: study.support.cc,
            gap: study.support.gap,
            x0: study.support.x,
            y0: study.support.y,
        },
        friction: FrictionParams {
            model: fr.model,
            mu_d: fr.mu,
            mu_s: fr.mu_static.unwrap_or(fr.mu),
            k_t,
            // default: critical damping of the contact effective mass on the stick spring
            c_t: fr.c_t.unwrap_or(2.0 * (k_t * mc).sqrt()),
            v_stick: fr.v_stick,
            v_reg: fr.v_reg,
        },
        drive: DriveParams {
            m1: study.drive.m1,
            m2: study.drive.m2,
            r: study.drive.r,
            alpha: study.drive.alpha,
            beta_rad: study.drive.beta_deg.to_radians(),
            f_hz: study.drive.f_hz,
        },
        time: TimeParams {
            dt: study.time.dt,
            t_end: study.time.t_end,
            t_avg: study.time.t_avg,
        },
        regimes: study.regimes.clone(),
        basis,
    }
}

/// What [`LoadedStudy::as_run`] returns: the text of the study as run and how it was made.
#[derive(Debug, Clone)]
pub struct AsRun {
    /// The YAML text: the study with every command-line override applied, every key written
    /// out (defaults included), preceded by a comment saying what it is.
    pub text: String,
    /// Whether any override was applied (when none, the text says the same as the file).
    pub overridden: bool,
    /// The text loaded again: what a run folder's `study.yaml` gives its reader.
    pub study: LoadedStudy,
}

impl LoadedStudy {
    /// The study as run: the file with the command line's `--set` overrides applied, as a
    /// study file that resolves, with no overrides, to exactly the cases that this study
    /// resolves to with them (checked here, case by case, sweep grid points included).
    ///
    /// A study value set on the command line is written where the study keeps it; a case's
    /// own `set:` of the same value is dropped (the command line wins over a case, as in
    /// [`LoadedStudy::case`]); a random variable fixed on the command line is written
    /// `fixed: VALUE` in every case's `random:` (it keeps its design dimension). A sweep axis cannot be fixed on the command line (every grid
    /// point would be the same point): that is refused. Comments of the file are not kept;
    /// the original file is saved beside the study as run.
    pub fn as_run(&self, sets: &[(String, Scalar)], args: &[String]) -> Result<AsRun, StudyError> {
        let paths: Vec<String> = sets.iter().map(|(k, _)| variable_path(k)).collect();
        for sw in &self.study.sweeps {
            for (axis, _) in &sw.grid.0 {
                if let Some((k, v)) = sets
                    .iter()
                    .zip(&paths)
                    .find(|(_, p)| **p == variable_path(axis))
                    .map(|(s, _)| s)
                {
                    return Err(StudyError::Usage(format!(
                        "--set {k}={}: `{axis}` is an axis of sweep `{}`; fixing it would make every grid point the same (drop the --set, or the axis from the sweep)",
                        v.text(),
                        sw.name
                    )));
                }
            }
        }
        let mut base = self.study.clone();
        let mut cases = std::mem::take(&mut base.cases);
        cases.truncate(self.file_cases);
        let sweeps = std::mem::take(&mut base.sweeps);
        let mut t = tree::to_tree(&base);
        for ((k, v), path) in sets.iter().zip(&paths) {
            tree::set(&mut t, path, v)
                .map_err(|m| StudyError::Usage(format!("--set {k}={}: {m}", v.text())))?;
        }
        let mut study = tree::from_tree(&t).map_err(|(p, m)| {
            StudyError::Usage(format!("the command line's overrides: `{p}`: {m}"))
        })?;
        for c in &mut cases {
            c.set
                .0
                .retain(|(k, _)| !paths.contains(&tree::normalise_path(k)));
            // a random variable fixed on the command line keeps its place, fixed
            for (n, d) in c.random.0.iter_mut() {
                if let Some((_, Scalar::Number(x))) = sets
                    .iter()
                    .zip(&paths)
                    .rev()
                    .find(|(_, p)| **p == variable_path(n))
                    .map(|(s, _)| s)
                {
                    *d = Distribution::Fixed(*x);
                }
            }
        }
        study.cases = cases;
        study.sweeps = sweeps;
        // an analytic model's stand-in rig sections are not the study's
        let absent: Vec<&str> = yaml::RIG_SECTIONS
            .iter()
            .copied()
            .filter(|k| !self.locations.has_key(k))
            .collect();
        let body = yaml::to_text(&study, &absent)
            .map_err(|m| StudyError::Usage(format!("cannot write the study as run: {m}")))?;
        let file = Path::new(&self.file)
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_else(|| self.file.clone());
        let how = if args.is_empty() {
            "with no command-line override".to_string()
        } else {
            let list: Vec<String> = args.iter().map(|a| format!("--set {a}")).collect();
            format!("with {}", list.join(" "))
        };
        let text = format!(
            "# The study as run: {file} {how}, every key written out (defaults included).\n\
             # Written by wearwork {}; the file as given is study-original.yaml, beside this one.\n{body}",
            env!("CARGO_PKG_VERSION")
        );
        // the study as run must resolve, with no override, to the cases that were run
        let again = load_str(&text, "study.yaml")?;
        for c in &self.study.cases {
            let ran = self.case(&c.name, sets)?;
            let saved = again.case(&c.name, &[])?;
            // the values the case runs with (its `set:` is in them; the case list is not)
            let values = |s: &Study| {
                let mut t = tree::to_tree(s);
                if let Some(m) = t.as_object_mut() {
                    m.remove("cases");
                    m.remove("sweeps");
                }
                t
            };
            let differs = tree::first_difference(&values(&ran.study), &values(&saved.study), "")
                .or_else(|| (ran.vars != saved.vars).then(|| format!("cases.{}.random", c.name)));
            if let Some(at) = differs {
                return Err(StudyError::Usage(format!(
                    "cannot write the study as run: case `{}` resolves differently at `{at}` from the file with its overrides (please report this)",
                    c.name
                )));
            }
        }
        if again.study.cases.len() != self.study.cases.len() {
            return Err(StudyError::Usage(
                "cannot write the study as run: it has a different number of cases (please report this)"
                    .into(),
            ));
        }
        Ok(AsRun {
            text,
            overridden: !sets.is_empty(),
            study: again,
        })
    }
}

/// A dotted path as the study tree spells it (`a.b.2.c` → `a.b[2].c`).
pub fn tree_path(p: &str) -> String {
    tree::normalise_path(p)
}

/// The value at a dotted path of a study tree (`serde_json::to_value(&study)`).
pub fn tree_get(t: &serde_json::Value, path: &str) -> Option<serde_json::Value> {
    tree::get(t, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every shipped study, as run with no override and with a random variable of its
    /// first case fixed, passes the self-check of [`LoadedStudy::as_run`] (each case of the
    /// study as run resolves to the case run), and the analytic models get no rig sections.
    #[test]
    fn every_shipped_study_has_a_study_as_run() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
        let mut n = 0;
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_none_or(|x| x != "yaml") {
                continue;
            }
            let l = load_file(&p).unwrap();
            let plain = l.as_run(&[], &[]).unwrap();
            assert!(!plain.overridden);
            assert_eq!(plain.study.study.cases.len(), l.study.cases.len());
            if l.study.model.inputs().is_some() {
                // an analytic model's inputs are not study values: nothing to fix
                assert_eq!(
                    plain.text.contains("\nrig:"),
                    l.locations.has_key("rig"),
                    "{}",
                    p.display()
                );
                n += 1;
                continue;
            }
            let swept: Vec<String> = l
                .study
                .sweeps
                .iter()
                .flat_map(|s| s.grid.0.iter().map(|(k, _)| variable_path(k)))
                .collect();
            if let Some((name, d)) = l.study.cases[0]
                .random
                .0
                .iter()
                .find(|(k, _)| !swept.contains(&variable_path(k)))
            {
                let sets = vec![(name.clone(), Scalar::Number(d.nominal()))];
                let fixed = l
                    .as_run(&sets, &[format!("{name}={}", d.nominal())])
                    .unwrap();
                assert!(fixed.overridden);
                let c = fixed.study.case(&l.study.cases[0].name, &[]).unwrap();
                // fixed in its place: the same variables, in the same order
                assert_eq!(c.vars.len(), l.study.cases[0].random.0.len());
                let v = c.vars.iter().find(|v| &v.name == name).unwrap();
                assert_eq!(v.dist, Distribution::Fixed(d.nominal()), "{}", p.display());
            }
            n += 1;
        }
        assert!(n >= 6, "only {n} studies found");
        // a study without rig sections gets none in its study as run
        let bare = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ishigami_bare.yaml");
        let l = load_file(&bare).unwrap();
        assert!(!l.locations.has_key("rig"));
        let plain = l.as_run(&[], &[]).unwrap();
        assert!(!plain.text.contains("\nrig:") && !plain.text.contains("\ndrive:"));
    }

    #[test]
    fn not_text_is_located() {
        let (loc, detail) = text_of(b"a: 1\nb: \xc3\xa9\xff\n").unwrap_err();
        assert_eq!(loc, Some(yaml::Loc { line: 2, col: 5 }));
        assert!(detail.contains("0xFF"), "{detail}");
        let (loc, detail) = text_of(b"\xff\xfea\x00:\x00").unwrap_err();
        assert_eq!(loc, Some(yaml::Loc { line: 1, col: 1 }));
        assert!(detail.contains("UTF-16"), "{detail}");
        assert_eq!(text_of("é".as_bytes()), Ok("é"));
    }

    #[test]
    fn nul_bytes_are_located() {
        let e = load_str("name: x\nrig: \u{0}\n", "f.yaml").unwrap_err();
        assert_eq!(
            e.to_string(),
            "f.yaml:2:6: not a text file: a NUL byte (a study is a YAML text file)"
        );
        let utf16: String = "name: x\n".chars().flat_map(|c| [c, '\u{0}']).collect();
        let e = load_str(&utf16, "f.yaml").unwrap_err();
        assert!(e.to_string().contains("UTF-16"), "{e}");
    }
}

#[cfg(test)]
mod params_tests {
    use super::*;

    /// A sample's parameters set on the typed study equal those set through the study's
    /// tree, for every variable of every case of the paper study, at values across and
    /// outside each variable's range; and a value the study cannot hold is refused both
    /// ways with the same message.
    #[test]
    fn typed_and_tree_paths_agree() {
        let l = load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
        for case in &l.study.cases {
            let rc = l.case(&case.name, &[]).unwrap();
            assert!(rc.vars.iter().all(|v| typed_field(&v.path).is_some()));
            for u in [0.0, 0.3, 0.999] {
                let values: Vec<f64> = rc.vars.iter().map(|v| v.dist.quantile(u)).collect();
                let typed = rc.params(&values).unwrap();
                let study = rc.study_through_tree(&values).unwrap();
                assert!(validate::study(&study).is_empty());
                let tree = params_from(&study, build_basis(&study).unwrap());
                assert_eq!(typed, tree, "case {} at u = {u}", case.name);
            }
            // a negative gap: refused, as the file would be
            let mut values: Vec<f64> = rc.vars.iter().map(|v| v.dist.quantile(0.5)).collect();
            let g = rc
                .vars
                .iter()
                .position(|v| v.path == "support.gap")
                .unwrap();
            values[g] = -1e-3;
            let typed = rc.params(&values).unwrap_err();
            let study = rc.study_through_tree(&values).unwrap();
            let d = validate::study(&study);
            assert_eq!(typed, format!("`{}`: {}", d[0].path, d[0].message));
        }
    }
}
