//! A study validated once: the base values, every block, every case's structure, then
//! every case resolved with the command line's overrides (its nominal configuration and
//! the ends of its variables' ranges), the study's totals, its modal basis and its
//! plausibility warnings. What a run, its report and `check` read: nothing of it is
//! resolved again.

use super::error::{Diagnostic, StudyError};
use super::limits::{mode_count, study_totals};
use super::loaded::LoadedStudy;
use super::overrides::Overrides;
use super::params::build_basis;
use super::plausible::{self, Warning};
use super::resolve::{ResolvedCase, resolve, resolve_validated};
use super::schema::canonical_path;
use super::tree;
use super::validate;
use super::{calibration, drift, expect, planning, signoff};
use crate::dynamics::FrictionModel;
use crate::dynamics::params::TimeParams;
use crate::rig::ModalBasis;
use std::sync::Arc;

/// A study validated with its overrides ([`LoadedStudy::validate`]). It reads as the
/// [`LoadedStudy`] it was made from (`Deref`), whose every case is resolved here.
#[derive(Debug, Clone)]
pub struct ValidStudy {
    /// The study as loaded.
    pub loaded: LoadedStudy,
    /// The command line's overrides it was validated with.
    pub overrides: Overrides,
    /// Every case resolved with the overrides, in the study's order (the cases written in
    /// the file, then the sweeps' grid points).
    pub cases: Vec<Arc<ResolvedCase>>,
    /// The modal basis of the study's rig with the overrides (not a case's `set:`); None
    /// for an analytic model.
    pub basis: Option<ModalBasis>,
    /// Each written case's plausibility warnings (before the study's silences and the
    /// removal of repeats: [`ValidStudy::warnings`]).
    warnings: Vec<Vec<Warning>>,
}

impl std::ops::Deref for ValidStudy {
    type Target = LoadedStudy;
    fn deref(&self) -> &LoadedStudy {
        &self.loaded
    }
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
    /// Names of the case's random variables (a declared short name as `gg = its.path`).
    pub vars: Vec<String>,
    /// Friction law used by the case.
    pub friction: FrictionModel,
}

impl LoadedStudy {
    /// Validate the whole study with the command line's `overrides`: the counts that bound
    /// the work first, the base values, the study's own report template, every block and
    /// every case's structure, then every case resolved with the overrides, the study's
    /// totals. Returns the study with its cases resolved, or every problem found (a
    /// problem with an override is a usage error naming its `--set`).
    pub fn validate(&self, overrides: &Overrides) -> Result<ValidStudy, StudyError> {
        self.validate_with(overrides, true)
    }

    /// [`LoadedStudy::validate`]; `template`: the study's own report template is read
    /// (and checked) beside the study file.
    pub(crate) fn validate_with(
        &self,
        overrides: &Overrides,
        template: bool,
    ) -> Result<ValidStudy, StudyError> {
        let basis = self.checked_base(None, template)?;
        self.refuse_ambiguous(overrides)?;
        self.refuse_swept(overrides)?;
        let cases = self.resolve_cases(overrides, basis.as_ref())?;
        if let Some(d) = self.totals_problem(&cases) {
            return Err(self.invalid(vec![d]));
        }
        let warnings = self.case_warnings(&cases, overrides);
        let basis = self.rig_basis(overrides, basis)?;
        Ok(ValidStudy {
            loaded: self.clone(),
            overrides: overrides.clone(),
            cases,
            basis,
            warnings,
        })
    }

    /// The study as run of `ran` (this study: the text [`ValidStudy::as_run`] wrote,
    /// loaded again), validated with no override and no case resolved again: the counts,
    /// the base values on `ran`'s basis, every block and every case's structure; each case
    /// its values (not validated again) with the modal basis of the case `ran` ran.
    /// [`ValidStudy::as_run`] then checks each case's values against the case run: equal
    /// values are an equal validation and an equal basis (both pure functions of them).
    pub(crate) fn validate_as_run_of(&self, ran: &ValidStudy) -> Result<ValidStudy, StudyError> {
        self.checked_base(ran.basis.as_ref(), false)?;
        let cases = ran
            .cases
            .iter()
            .take(self.study.cases.len())
            .enumerate()
            .map(|(ci, rc)| {
                resolve_validated(self, ci, &[], rc.basis.clone(), rc.record.clone()).map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()?;
        if let Some(d) = self.totals_problem(&cases) {
            return Err(self.invalid(vec![d]));
        }
        let none = Overrides::none();
        let warnings = self.case_warnings(&cases, &none);
        Ok(ValidStudy {
            loaded: self.clone(),
            overrides: none,
            cases,
            basis: ran.basis.clone(),
            warnings,
        })
    }

    /// Everything before the cases are resolved: the counts, the base values (the
    /// stability check on `basis` when given, else on the basis built here, which is
    /// returned), the study's own report template when `template`, every block and the
    /// cases' structure.
    fn checked_base(
        &self,
        basis: Option<&ModalBasis>,
        template: bool,
    ) -> Result<Option<ModalBasis>, StudyError> {
        self.refuse_counts()?;
        let (base, built) = match basis {
            Some(b) => (validate::study_with_basis(&self.study, Some(b)), None),
            None => validate::study_and_basis(&self.study),
        };
        if !base.is_empty() {
            return Err(self.invalid(base.into_iter().map(|d| self.locate(d)).collect()));
        }
        if template {
            self.report_template()?;
        }
        let blocks = self.blocks();
        if !blocks.is_empty() {
            return Err(self.invalid(blocks));
        }
        Ok(built)
    }

    /// Each written case's plausibility warnings with the overrides (none for an analytic
    /// model).
    fn case_warnings(
        &self,
        cases: &[Arc<ResolvedCase>],
        overrides: &Overrides,
    ) -> Vec<Vec<Warning>> {
        if self.study.model.inputs().is_some() {
            return Vec::new();
        }
        cases
            .iter()
            .take(self.file_cases)
            .enumerate()
            .map(|(ci, rc)| plausible::case_warnings(self, ci, rc, overrides.sets()))
            .collect()
    }

    /// The counts that bound the work, refused first and at their keys: a basis's modes
    /// (the stability limit's cost), the sweeps' grid points and the cases.
    fn refuse_counts(&self) -> Result<(), StudyError> {
        let counts: Vec<Diagnostic> = mode_count(&self.study)
            .into_iter()
            .chain(planning::validate_counts(&self.study, self.file_cases))
            .map(|d| self.locate_key(d))
            .collect();
        if counts.is_empty() {
            Ok(())
        } else {
            Err(self.invalid(counts))
        }
    }

    /// Every block's problems (calibration, planning, drift, plausibility, expectations,
    /// sign-off) and the cases' structure, located.
    fn blocks(&self) -> Vec<Diagnostic> {
        let s = &self.study;
        let n = self.file_cases;
        calibration::validate(s)
            .into_iter()
            .chain(planning::validate(s, n))
            .chain(drift::validate(s, n))
            .chain(plausible::validate(s))
            .chain(expect::validate(s))
            .chain(signoff::validate(s))
            .chain(super::validate_cases::cases(s))
            .map(|d| self.locate(d))
            .collect()
    }

    /// A `--set` name that cases declare as a short name for different values (which
    /// one would it set?): refused, naming each case's.
    pub(crate) fn refuse_ambiguous(&self, overrides: &Overrides) -> Result<(), StudyError> {
        let st = &self.study;
        for (k, v) in overrides.sets() {
            let mut meanings: Vec<(&str, String, String)> = Vec::new();
            for c in st.cases.iter().take(self.file_cases) {
                if c.names.get(k).is_some() {
                    let path = c.path_of(k);
                    meanings.push((&c.name, canonical_path(st, &path), path));
                }
            }
            if meanings.iter().any(|(_, key, _)| *key != meanings[0].1) {
                let each: Vec<String> = meanings
                    .iter()
                    .map(|(case, _, path)| format!("`{path}` in case `{case}`"))
                    .collect();
                return Err(StudyError::Usage(format!(
                    "--set {k}={}: `{k}` is a short name the cases declare for different values ({}); give the value's dotted path instead",
                    v.text(),
                    each.join(", ")
                )));
            }
        }
        Ok(())
    }

    /// A sweep axis cannot be fixed on the command line (every grid point would be the
    /// same point): refused.
    fn refuse_swept(&self, overrides: &Overrides) -> Result<(), StudyError> {
        let st = &self.study;
        for sw in &st.sweeps {
            let Some(base) = st.cases.iter().find(|c| c.name == sw.case) else {
                continue;
            };
            for (axis, _) in &sw.grid.0 {
                let key = st.canonical_in(base, axis);
                let fixed = overrides.sets().iter().find(|(k, _)| {
                    let path = if base.names.get(k).is_some() {
                        base.path_of(k)
                    } else {
                        st.set_path(k)
                    };
                    canonical_path(st, &path) == key
                });
                if let Some((k, v)) = fixed {
                    return Err(StudyError::Usage(format!(
                        "--set {k}={}: `{axis}` is an axis of sweep `{}`; fixing it would make every grid point the same (drop the --set, or the axis from the sweep)",
                        v.text(),
                        sw.name
                    )));
                }
            }
        }
        Ok(())
    }

    /// Every case resolved with the overrides (`basis`: the study's rig's, reused by the
    /// cases that leave `rig` alone); every case's problems at once.
    fn resolve_cases(
        &self,
        overrides: &Overrides,
        basis: Option<&ModalBasis>,
    ) -> Result<Vec<Arc<ResolvedCase>>, StudyError> {
        let mut out = Vec::with_capacity(self.study.cases.len());
        let mut diags = Vec::new();
        for ci in 0..self.study.cases.len() {
            match resolve(self, ci, overrides.sets(), basis) {
                Ok(rc) => out.push(Arc::new(rc)),
                Err(StudyError::Invalid { diagnostics, .. }) => diags.extend(diagnostics),
                Err(e) => return Err(e),
            }
        }
        if diags.is_empty() {
            Ok(out)
        } else {
            Err(self.invalid(diags))
        }
    }

    /// The whole study's samples and time steps beyond [`study_totals`]'s caps: the
    /// diagnostic at the `cases` key (an analytic model has no time steps).
    fn totals_problem(&self, cases: &[Arc<ResolvedCase>]) -> Option<Diagnostic> {
        let analytic = self.study.model.inputs().is_some();
        let totals: Vec<(u64, u64)> = cases
            .iter()
            .map(|rc| {
                let t = &rc.study.time;
                let steps = TimeParams {
                    dt: t.dt,
                    t_end: t.t_end,
                    t_avg: t.t_avg,
                }
                .steps()
                .0;
                let steps = if analytic { 0 } else { steps as u64 };
                (
                    rc.study.sampling.samples.saturating_mul(rc.realisations()),
                    steps,
                )
            })
            .collect();
        study_totals(&totals).err().map(|m| {
            self.locate_key(Diagnostic::new("cases", &m).expected(
                "fewer samples per case (`sampling.samples`, a case's `set`, a sweep's `samples`) or fewer cases",
            ))
        })
    }

    /// The modal basis of the study's rig with the overrides: `base` (the file's rig)
    /// unless an override sets a `rig` value; None for an analytic model.
    fn rig_basis(
        &self,
        overrides: &Overrides,
        base: Option<ModalBasis>,
    ) -> Result<Option<ModalBasis>, StudyError> {
        if self.study.model.inputs().is_some() {
            return Ok(None);
        }
        let touches = overrides
            .sets()
            .iter()
            .any(|(k, _)| self.study.set_path(k).starts_with("rig."));
        if let (false, Some(b)) = (touches, base) {
            return Ok(Some(b));
        }
        let mut t = tree::to_tree(&tree::shell(&self.study));
        for (k, v) in overrides.sets() {
            tree::set(&mut t, &self.study.set_path(k), v)
                .map_err(|m| StudyError::Usage(format!("--set {k}={}: {m}", v.text())))?;
        }
        let study = tree::from_tree(&t).map_err(|(p, m)| {
            StudyError::Usage(format!("the command line's overrides: `{p}`: {m}"))
        })?;
        build_basis(&study).map(Some).map_err(|(p, m)| {
            StudyError::Usage(format!("the command line's overrides: `{p}`: {m}"))
        })
    }
}

impl ValidStudy {
    /// The resolved case of that name.
    pub fn resolved(&self, name: &str) -> Option<&Arc<ResolvedCase>> {
        self.case_index(name).ok().map(|i| &self.cases[i])
    }

    /// The plausibility warnings of the cases written in the file (or only `case`), with
    /// the overrides: the rules the study silences left out, one warning per rule and key.
    pub fn warnings(&self, case: Option<&str>) -> Vec<Warning> {
        let raw = self
            .warnings
            .iter()
            .zip(&self.cases)
            .filter(|(_, rc)| case.is_none_or(|n| n == rc.name))
            .flat_map(|(w, _)| w.iter().cloned());
        plausible::retained(&self.study, raw)
    }

    /// What `check` prints for each case: modes, time step and its stability limit,
    /// steps, samples, variables, friction law.
    pub fn summaries(&self) -> Vec<CaseSummary> {
        self.cases
            .iter()
            .map(|rc| {
                let p = rc.nominal_params();
                CaseSummary {
                    name: rc.name.clone(),
                    n_modes: p.basis.modes.len(),
                    dt: p.time.dt,
                    dt_limit: p.stability_limit(),
                    steps: p.time.steps().0,
                    samples: rc.study.sampling.samples,
                    // a case's own short name with what it stands for (`gg =
                    // supports.guide.gap`)
                    vars: rc
                        .vars
                        .iter()
                        .map(
                            |v| match rc.names().into_iter().find(|(n, _)| *n == v.name) {
                                Some((n, path)) => format!("{n} = {path}"),
                                None => v.name.clone(),
                            },
                        )
                        .collect(),
                    friction: p.friction.model,
                }
            })
            .collect()
    }
}

impl ValidStudy {
    /// The study of a `time.dt: auto` study run at the step a pilot chose: `time.dt` the
    /// chosen number, `time.dt_chosen` its record, no `dt_auto` (so the study as run shows
    /// the number), validated again with the same overrides.
    pub fn with_chosen_dt(
        &self,
        chosen: super::schema::DtChosen,
    ) -> Result<ValidStudy, StudyError> {
        let mut l = self.loaded.clone();
        let t = &mut l.study.time;
        t.dt = chosen.dt;
        t.auto = false;
        t.dt_auto = None;
        t.dt_chosen = Some(chosen);
        l.validate(&self.overrides)
    }
}
