//! A case resolved: the study with the case's `set:` and the command line's `--set`
//! applied, its random variables at their nominal values, validated there and at each end
//! of every variable's range, with its modal basis; and the parameters of one sample.

use super::error::{Diagnostic, StudyError};
use super::loaded::LoadedStudy;
use super::params::{build_basis, params_from};
#[cfg(doc)]
use super::schema::VARIABLES;
use super::schema::{Scalar, Study, canonical_path, variable_path};
use super::tree;
use super::validate;
use super::validate_cases::{case_structure, range_ends};
use crate::dynamics::params::Params;
use crate::rig::ModalBasis;
use crate::sampling::Distribution;
use serde_json::Value;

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
    /// are this case alone and its `sweeps` none (the study's shell: what a case resolves to
    /// does not depend on the others, and a sample's parameters need not copy them).
    pub study: Study,
    /// The case's random variables, in the file's order (a variable fixed on the command
    /// line keeps its place, `fixed`).
    pub vars: Vec<RandomVar>,
    tree: Value,
    /// Modal basis of the nominal configuration (reused unless a variable touches `rig`).
    pub basis: ModalBasis,
    /// A measured drive's force history, read when the case was resolved (None for
    /// another drive).
    pub record: Option<super::measured::Record>,
}

impl LoadedStudy {
    /// Resolve a case by name, with extra overrides from the command line
    /// (`NAME=VALUE`, NAME a random-variable name or a dotted path). The study's base
    /// values are validated first (a whole study is validated once by
    /// [`LoadedStudy::validate`], which resolves every case).
    pub fn case(&self, name: &str, sets: &[(String, Scalar)]) -> Result<ResolvedCase, StudyError> {
        let base = validate::study(&self.study);
        if !base.is_empty() {
            return Err(self.invalid(base.into_iter().map(|d| self.locate(d)).collect()));
        }
        let ci = self.case_index(name)?;
        let structure = case_structure(&self.study, ci);
        if !structure.is_empty() {
            return Err(self.invalid(structure.into_iter().map(|d| self.locate(d)).collect()));
        }
        resolve(self, ci, sets, None)
    }

    /// The index of the case named `name`, or a usage error that lists the cases.
    pub(crate) fn case_index(&self, name: &str) -> Result<usize, StudyError> {
        self.study
            .cases
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.study.cases.iter().map(|c| c.name.as_str()).collect();
                StudyError::Usage(format!(
                    "{}: no case named `{name}`; the cases are: {}",
                    self.file,
                    names.join(", ")
                ))
            })
    }
}

/// Resolve case `ci` of a study whose base values and this case's structure are valid,
/// with the command line's `sets`. `rig_basis`: the modal basis of the study's `rig` (the
/// base values with `sets`), reused when nothing of the case touches `rig` (else the
/// case's own is built, once).
pub(crate) fn resolve(
    s: &LoadedStudy,
    ci: usize,
    sets: &[(String, Scalar)],
    rig_basis: Option<&ModalBasis>,
) -> Result<ResolvedCase, StudyError> {
    let r = Resolution {
        s,
        ci,
        sets,
        prefix: format!("cases[{ci}]"),
    };
    let (tree, vars, nominal, study) = r.values()?;
    let reuse = rig_basis.filter(|_| !r.touches_rig(&vars));
    let basis = r.check_nominal(&study, reuse)?;
    r.check_range_ends(&nominal, &vars, &basis)?;
    let record = r.record(&study)?;
    Ok(r.resolved(study, vars, tree, basis, record))
}

/// Case `ci` as [`resolve`] gives it, its values not validated and its modal basis
/// `basis` given, not built: for a case whose values were validated already, with this
/// basis (the study as run of a validated study, checked value by value against the case
/// that was run: [`super::ValidStudy::as_run`]), and a measured drive's record `record`
/// (the case run's: the text as run is not next to the file).
pub(crate) fn resolve_validated(
    s: &LoadedStudy,
    ci: usize,
    sets: &[(String, Scalar)],
    basis: ModalBasis,
    record: Option<super::measured::Record>,
) -> Result<ResolvedCase, StudyError> {
    let r = Resolution {
        s,
        ci,
        sets,
        prefix: format!("cases[{ci}]"),
    };
    let (tree, vars, _, study) = r.values()?;
    Ok(r.resolved(study, vars, tree, basis, record))
}

/// One case being resolved: the study, the case's index and the command line's values.
struct Resolution<'a> {
    s: &'a LoadedStudy,
    ci: usize,
    sets: &'a [(String, Scalar)],
    /// `cases[ci]`: where the case's own keys are.
    prefix: String,
}

impl Resolution<'_> {
    fn case(&self) -> &super::schema::Case {
        &self.s.study.cases[self.ci]
    }

    /// The study path a `--set` name stands for in this case: the case's own short
    /// name, else the study's ([`Study::set_path`]).
    fn set_path(&self, k: &str) -> String {
        match self.case().names.get(k) {
            Some(_) => self.case().path_of(k),
            None => self.s.study.set_path(k),
        }
    }

    /// The one spelling of a path ([`canonical_path`]), to compare two names of a value.
    fn canonical(&self, path: &str) -> String {
        canonical_path(&self.s.study, path)
    }

    /// The case's values: its tree (the study with the case's and the command line's
    /// overrides), its random variables, the nominal tree (every variable at its nominal
    /// value) and the nominal study.
    fn values(&self) -> Result<(Value, Vec<RandomVar>, Value, Study), StudyError> {
        let tree = self.tree()?;
        let vars = self.vars();
        let nominal = self.nominal(&tree, &vars)?;
        let study = tree::from_tree(&nominal).map_err(|(p, m)| match self.cli_arg(&p) {
            Some(arg) => StudyError::Usage(format!("{arg}: `{p}`: {m}")),
            None => self
                .s
                .invalid(vec![self.s.locate(Diagnostic::new(&self.at(&p), &m))]),
        })?;
        Ok((tree, vars, nominal, study))
    }

    /// The resolved case of these values and basis.
    fn resolved(
        &self,
        study: Study,
        vars: Vec<RandomVar>,
        tree: Value,
        basis: ModalBasis,
        record: Option<super::measured::Record>,
    ) -> ResolvedCase {
        let case = self.case();
        ResolvedCase {
            name: case.name.clone(),
            description: case.description.clone(),
            study,
            vars,
            tree,
            basis,
            record,
        }
    }

    /// The case's measured drive's force history, read next to the study file and
    /// checked against the case's run ([`super::measured::load`]); None for another drive.
    fn record(&self, study: &Study) -> Result<Option<super::measured::Record>, StudyError> {
        let Some(m) = &study.drive.measured else {
            return Ok(None);
        };
        super::measured::load(&self.s.file, m, study.time.t_end)
            .map(Some)
            .map_err(|e| {
                self.invalid(vec![
                    Diagnostic::new(e.path, &e.message).expected(&e.expected),
                ])
            })
    }

    fn invalid(&self, d: Vec<Diagnostic>) -> StudyError {
        self.s
            .invalid(d.into_iter().map(|d| self.s.locate(d)).collect())
    }

    /// The study's tree with the case alone, its overrides, then the command line's.
    fn tree(&self) -> Result<Value, StudyError> {
        let mut shell = tree::shell(&self.s.study);
        shell.cases.push(self.case().clone());
        let mut t = tree::to_tree(&shell);
        for (k, v) in self.case().set.iter() {
            tree::set(&mut t, &self.case().path_of(k), v).map_err(|m| {
                self.invalid(vec![Diagnostic::new(
                    &format!("{}.set.{k}", self.prefix),
                    &m,
                )])
            })?;
        }
        for (k, v) in self.sets {
            tree::set(&mut t, &self.set_path(k), v)
                .map_err(|m| StudyError::Usage(format!("--set {k}={}: {m}", v.text())))?;
        }
        Ok(t)
    }

    /// The case's random variables. Command-line values of random variables fix them:
    /// each keeps its place (its design dimension), so the other variables draw the same
    /// values as without the override and the two runs compare sample by sample.
    fn vars(&self) -> Vec<RandomVar> {
        self.case()
            .random
            .iter()
            .map(|(n, d)| {
                let path = tree::canonical(&self.case().path_of(n));
                let key = self.canonical(&path);
                let fixed = self
                    .sets
                    .iter()
                    .rev()
                    .find(|(k, _)| self.canonical(&self.set_path(k)) == key);
                let dist = match fixed {
                    Some((_, Scalar::Number(x))) => Distribution::Fixed(*x),
                    _ => d.clone(),
                };
                RandomVar {
                    name: n.clone(),
                    path,
                    dist,
                }
            })
            .collect()
    }

    /// Whether the case's values of the rig are not the study's: a `set:`, a `--set` or
    /// a random variable (at its nominal value) under `rig`.
    fn touches_rig(&self, vars: &[RandomVar]) -> bool {
        let rig = |p: &str| p.starts_with("rig.");
        self.case()
            .set
            .iter()
            .any(|(k, _)| rig(&self.case().path_of(k)))
            || self.sets.iter().any(|(k, _)| rig(&self.set_path(k)))
            || vars.iter().any(|v| rig(&v.path))
    }

    /// Where an overridden value is reported: at its override, other values where they
    /// stand.
    fn at(&self, path: &str) -> String {
        let key = self.canonical(path);
        match self
            .case()
            .set
            .iter()
            .find(|(k, _)| self.canonical(&self.case().path_of(k)) == key)
        {
            Some((k, _)) => format!("{}.set.{k}", self.prefix),
            None => path.to_string(),
        }
    }

    /// The `--set` argument of a value given on the command line (a problem with it is
    /// blamed on `--set`, not the file).
    fn cli_arg(&self, path: &str) -> Option<String> {
        let key = self.canonical(path);
        self.sets
            .iter()
            .find(|(k, _)| self.canonical(&self.set_path(k)) == key)
            .map(|(k, v)| format!("--set {k}={}", v.text()))
    }

    fn analytic(&self) -> bool {
        self.s.study.model.inputs().is_some()
    }

    /// The nominal configuration: every random variable at its nominal value (the inputs
    /// of an analytic model are not study values).
    fn nominal(&self, t: &Value, vars: &[RandomVar]) -> Result<Value, StudyError> {
        let mut nominal = t.clone();
        for rv in vars.iter().filter(|_| !self.analytic()) {
            tree::set(&mut nominal, &rv.path, &Scalar::Number(rv.dist.nominal())).map_err(|m| {
                self.invalid(vec![Diagnostic::new(
                    &format!("{}.random.{}", self.prefix, rv.name),
                    &m,
                )])
            })?;
        }
        Ok(nominal)
    }

    /// The nominal study validated; its modal basis (`reuse` when given, else built).
    fn check_nominal(
        &self,
        study: &Study,
        reuse: Option<&ModalBasis>,
    ) -> Result<ModalBasis, StudyError> {
        let (problems, built) = match reuse {
            Some(b) => (validate::study_with_basis(study, Some(b)), None),
            None => validate::study_and_basis(study),
        };
        if let Some(d) = problems.iter().find(|d| self.cli_arg(&d.path).is_some()) {
            let arg = self.cli_arg(&d.path).unwrap_or_default();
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
        if !problems.is_empty() {
            let name = &self.case().name;
            return Err(self.invalid(
                problems
                    .into_iter()
                    .map(|mut d| {
                        d.path = self.at(&d.path);
                        d.message = format!("case `{name}`: {}", d.message);
                        d
                    })
                    .collect(),
            ));
        }
        match (reuse, built) {
            (Some(b), _) => Ok(b.clone()),
            (None, Some(b)) => Ok(b),
            (None, None) => {
                build_basis(study).map_err(|(p, m)| self.invalid(vec![Diagnostic::new(&p, &m)]))
            }
        }
    }

    /// Every random variable at each end of its range, the others nominal: each such
    /// study must be valid too (a variable that leaves `rig` alone is checked on the
    /// case's basis).
    fn check_range_ends(
        &self,
        nominal: &Value,
        vars: &[RandomVar],
        basis: &ModalBasis,
    ) -> Result<(), StudyError> {
        let mut diags = Vec::new();
        let name = &self.case().name;
        for rv in vars.iter().filter(|_| !self.analytic()) {
            let own = (!rv.path.starts_with("rig.")).then_some(basis);
            for (end, value) in range_ends(&rv.dist) {
                let mut t = nominal.clone();
                tree::set(&mut t, &rv.path, &Scalar::Number(value)).ok();
                let problems = match tree::from_tree(&t) {
                    Ok(s) => validate::study_with_basis(&s, own),
                    Err((p, m)) => vec![Diagnostic::new(&p, &m)],
                };
                for d in problems {
                    diags.push(Diagnostic {
                        path: format!("{}.random.{}.{end}", self.prefix, rv.name),
                        loc: None,
                        message: format!(
                            "case `{name}`: with {} = {value} ({end} of its range): `{}` {}",
                            rv.name, d.path, d.message
                        ),
                        expected: d.expected,
                    });
                }
            }
        }
        if diags.is_empty() {
            Ok(())
        } else {
            Err(self.invalid(diags))
        }
    }
}

impl ResolvedCase {
    /// The value of a study path (or random-variable name) in this case, as resolved
    /// (random variables at their nominal value).
    pub fn value(&self, name_or_path: &str) -> Option<f64> {
        tree::get_number(&tree::to_tree(&self.study), &self.path_of(name_or_path))
    }

    /// The study path a name stands for in this case: one of its declared short names
    /// (`cases[].names`), a built-in short name or a dotted path.
    pub fn path_of(&self, name: &str) -> String {
        match self.study.cases.first() {
            Some(c) => c.path_of(name),
            None => variable_path(name),
        }
    }

    /// The case's declared short names and the paths they stand for, in the file's order.
    pub fn names(&self) -> Vec<(String, String)> {
        self.study
            .cases
            .first()
            .map(|c| {
                c.names
                    .iter()
                    .map(|(n, _)| (n.clone(), c.path_of(n)))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Force realisations per parameter set R (`drive.random.realisations`; 1 for any
    /// other drive): the case runs `sampling.samples` × R simulations.
    pub fn realisations(&self) -> u64 {
        self.study
            .drive
            .random
            .as_ref()
            .map_or(1, |r| r.realisations().max(1))
    }

    /// With one realisation per set, the parameter sets (the first K of `n`) run once more
    /// with realisation 1 to estimate the realisation's share of W̄'s variance
    /// (`drive.random.repeat_sets`); 0 without a random drive or with R > 1.
    pub fn repeat_sets(&self, n: u64) -> u64 {
        self.study
            .drive
            .random
            .as_ref()
            .map_or(0, |r| r.repeat_sets(n))
    }

    /// Parameters with every random variable at its nominal value.
    pub fn nominal_params(&self) -> Params {
        super::measured::attach(
            self.keyed(params_from(&self.study, self.basis.clone())),
            self.record.as_ref(),
        )
    }

    /// A random drive's realisation key given the case (its name's
    /// [`crate::dynamics::random_force::case_key`]); its sample is 0 until the runner sets
    /// the sample's ([`crate::dynamics::params::DriveParams::set_sample`]).
    fn keyed(&self, mut p: Params) -> Params {
        if let crate::dynamics::params::DriveParams::Random(r) = &mut p.drive {
            r.key.case = crate::dynamics::random_force::case_key(&self.name);
        }
        p
    }

    /// Parameters for one sample: `values[i]` is the value of `vars[i]` (its own unit).
    ///
    /// The study with the sample's values is validated as a whole (a value the study file
    /// could not hold is an error, as in the file), and the beam is solved again only when
    /// a variable sets a `rig` value (once: the basis the stability check built is the
    /// sample's): the stability check of a sample that leaves `rig` alone uses the case's
    /// basis, which is the one that `rig` gives. A variable of [`VARIABLES`] is set on the
    /// typed study directly; any other path through the study's tree (the same study
    /// either way: `typed_and_tree_paths_agree`).
    pub fn params(&self, values: &[f64]) -> Result<Params, String> {
        if values.len() != self.vars.len() {
            return Err(format!(
                "{} values for {} random variables",
                values.len(),
                self.vars.len()
            ));
        }
        let touches_rig = self.vars.iter().any(|rv| rv.path.starts_with("rig."));
        let typed = self.vars.iter().all(|rv| {
            typed_field(&rv.path).is_some()
                && (self.study.support.is_some() || !rv.path.starts_with("support."))
        });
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
        let first = |problems: Vec<Diagnostic>| match problems.first() {
            Some(d) => Err(format!("`{}`: {}", d.path, d.message)),
            None => Ok(()),
        };
        let basis = if touches_rig {
            let (problems, built) = validate::study_and_basis(&study);
            first(problems)?;
            match built {
                Some(b) => b,
                None => build_basis(&study).map_err(|(p, m)| format!("`{p}`: {m}"))?,
            }
        } else {
            first(validate::study_with_basis(&study, Some(&self.basis)))?;
            self.basis.clone()
        };
        Ok(super::measured::attach(
            self.keyed(params_from(&study, basis)),
            self.record.as_ref(),
        ))
    }

    /// The study with the sample's values set through the study's tree (any path).
    pub(crate) fn study_through_tree(&self, values: &[f64]) -> Result<Study, String> {
        let mut t = self.tree.clone();
        for (rv, &x) in self.vars.iter().zip(values) {
            tree::set(&mut t, &rv.path, &Scalar::Number(x))?;
        }
        tree::from_tree(&t).map_err(|(p, m)| format!("`{p}`: {m}"))
    }
}

/// The setter of a [`VARIABLES`] path on the typed study (None: another path).
pub(crate) fn typed_field(path: &str) -> Option<fn(&mut Study, f64)> {
    Some(match path {
        "drive.f_hz" => |s, x| {
            s.drive.set("f_hz", x);
        },
        "drive.beta_deg" => |s, x| {
            s.drive.set("beta_deg", x);
        },
        "friction.mu" => |s, x| s.friction.mu = x,
        // a one-support study's (a `supports:` study's go through the tree: `params`)
        "support.x" => |s, x| s.support.iter_mut().for_each(|p| p.x = x),
        "support.y" => |s, x| s.support.iter_mut().for_each(|p| p.y = x),
        "support.gap" => |s, x| s.support.iter_mut().for_each(|p| p.gap = x),
        "drive.m1" => |s, x| {
            s.drive.set("m1", x);
        },
        "drive.m2" => |s, x| {
            s.drive.set("m2", x);
        },
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{DELAUNE2000, load_str};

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
