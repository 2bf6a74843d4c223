//! The study as run (a run folder's `study.yaml`): the file with the command line's
//! overrides written in, every key written out, checked to resolve with no override to
//! exactly the cases that were run.

use super::error::StudyError;
use super::loaded::{LoadedStudy, load_str};
use super::overrides::Overrides;
use super::schema::{RIG_SECTIONS, Scalar, Study, canonical_path};
use super::tree;
use super::valid::ValidStudy;
use super::yaml;
use crate::sampling::Distribution;
use std::path::Path;

/// What [`ValidStudy::as_run`] returns: the text of the study as run and how it was made.
#[derive(Debug, Clone)]
pub struct AsRun {
    /// The YAML text: the study with every command-line override applied, every key written
    /// out (defaults included), preceded by a comment saying what it is.
    pub text: String,
    /// Whether any override was applied (when none, the text says the same as the file).
    pub overridden: bool,
    /// The text loaded again and validated, its cases not resolved again (each the values
    /// it resolves to, checked equal to the case run, with that case's modal basis): what
    /// a run folder's `study.yaml` gives its reader.
    pub study: ValidStudy,
}

impl ValidStudy {
    /// The study as run: the file with the command line's `--set` overrides applied, as a
    /// study file that resolves, with no overrides, to exactly the cases that this study
    /// resolves to with them (checked here, case by case, sweep grid points included,
    /// against the cases resolved by validation).
    ///
    /// A study value set on the command line is written where the study keeps it; a case's
    /// own `set:` of the same value is dropped (the command line wins over a case, as in
    /// [`LoadedStudy::case`]); a random variable fixed on the command line is written
    /// `fixed: VALUE` in every case's `random:` (it keeps its design dimension). Comments
    /// of the file are not kept; the original file is saved beside the study as run.
    pub fn as_run(&self) -> Result<AsRun, StudyError> {
        let study = self.overridden_study()?;
        // an analytic model's stand-in rig sections are not the study's
        let absent: Vec<&str> = RIG_SECTIONS
            .iter()
            .copied()
            .filter(|k| !self.locations.has_key(k))
            .collect();
        let body = yaml::to_text(&study, &absent)
            .map_err(|m| StudyError::Usage(format!("cannot write the study as run: {m}")))?;
        let text = format!(
            "# The study as run: {} {}, every key written out (defaults included).\n\
             # Written by wearwork {}; the file as given is study-original.yaml, beside this one.\n{body}",
            self.file_name(),
            self.how(),
            env!("CARGO_PKG_VERSION")
        );
        // the study as run must resolve, with no override, to the cases that were run
        // (compared value by value, not validated again)
        let again = load_str(&text, "study.yaml")?.validate_as_run_of(self)?;
        self.same_cases(&again)?;
        Ok(AsRun {
            text,
            overridden: !self.overrides.is_empty(),
            study: again,
        })
    }

    /// The file's study with the overrides written where the study keeps each value, and
    /// into the cases: a case's own `set:` of an overridden value dropped, a random
    /// variable fixed on the command line written `fixed` in its place.
    fn overridden_study(&self) -> Result<Study, StudyError> {
        let sets = self.overrides.sets();
        let paths: Vec<String> = sets.iter().map(|(k, _)| self.study.set_path(k)).collect();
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
            // the overridden values of this case, one spelling each (its own short names
            // first: `canonical_path`)
            let keys: Vec<String> = sets
                .iter()
                .map(|(k, _)| {
                    let path = if c.names.get(k).is_some() {
                        c.path_of(k)
                    } else {
                        self.study.set_path(k)
                    };
                    canonical_path(&self.study, &path)
                })
                .collect();
            let own = c.clone();
            c.set
                .0
                .retain(|(k, _)| !keys.contains(&self.study.canonical_in(&own, k)));
            // a random variable fixed on the command line keeps its place, fixed
            for (n, d) in c.random.0.iter_mut() {
                let key = self.study.canonical_in(&own, n);
                if let Some((_, Scalar::Number(x))) = sets
                    .iter()
                    .zip(&keys)
                    .rev()
                    .find(|(_, p)| **p == key)
                    .map(|(s, _)| s)
                {
                    *d = Distribution::Fixed(*x);
                }
            }
        }
        study.cases = cases;
        study.sweeps = sweeps;
        Ok(study)
    }

    /// The study file's name, without its folder.
    fn file_name(&self) -> String {
        Path::new(&self.file)
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_else(|| self.file.clone())
    }

    /// How the study was run, in the words of the as-run file's first line.
    fn how(&self) -> String {
        let args = self.overrides.args();
        if args.is_empty() {
            "with no command-line override".to_string()
        } else {
            let list: Vec<String> = args.iter().map(|a| format!("--set {a}")).collect();
            format!("with {}", list.join(" "))
        }
    }

    /// Every case of `again` (the study as run, validated) resolves as this one's did.
    fn same_cases(&self, again: &ValidStudy) -> Result<(), StudyError> {
        if again.cases.len() != self.cases.len() {
            return Err(StudyError::Usage(
                "cannot write the study as run: it has a different number of cases (please report this)"
                    .into(),
            ));
        }
        // the values the case runs with (its `set:` is in them; the case list is not)
        let values = |s: &Study| {
            let mut t = tree::to_tree(s);
            if let Some(m) = t.as_object_mut() {
                m.remove("cases");
                m.remove("sweeps");
            }
            t
        };
        for (ran, saved) in self.cases.iter().zip(&again.cases) {
            let differs = tree::first_difference(&values(&ran.study), &values(&saved.study), "")
                .or_else(|| {
                    (ran.name != saved.name || ran.vars != saved.vars)
                        .then(|| format!("cases.{}.random", ran.name))
                });
            if let Some(at) = differs {
                return Err(StudyError::Usage(format!(
                    "cannot write the study as run: case `{}` resolves differently at `{at}` from the file with its overrides (please report this)",
                    ran.name
                )));
            }
        }
        Ok(())
    }
}

impl LoadedStudy {
    /// Validate the study as run of a run folder (its `study.yaml`, or the text
    /// [`ValidStudy::as_run`] writes): as [`LoadedStudy::validate`] with no override, its
    /// own report template not looked for beside the file (a run folder keeps its copy).
    pub fn validate_as_run(&self) -> Result<ValidStudy, StudyError> {
        self.validate_with(&Overrides::none(), false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::load_file;
    use crate::study::variable_path;
    use std::sync::Arc;

    /// The study as run takes each case's modal basis from the case that was run: no case
    /// is resolved (its basis built) again. A basis marked in the validated study comes
    /// back marked; a case resolved again would bring the beam's own.
    #[test]
    fn the_study_as_run_resolves_no_case_again() {
        let mut v = crate::study::load_str(crate::study::DELAUNE2000, "p.yaml")
            .unwrap()
            .validate(&Overrides::none())
            .unwrap();
        let marked = 12345.678;
        for rc in &mut v.cases {
            let mut c = (**rc).clone();
            c.basis.modes[0].f_hz = marked;
            *rc = Arc::new(c);
        }
        let a = v.as_run().unwrap();
        assert_eq!(a.study.cases.len(), v.cases.len());
        for rc in &a.study.cases {
            assert_eq!(rc.basis.modes[0].f_hz, marked, "{}", rc.name);
        }
        // and a case that resolves differently from the one run is refused
        let mut c = (*v.cases[0]).clone();
        let f = c.study.drive.f_hz();
        c.study.drive.set("f_hz", f + 1.0);
        v.cases[0] = Arc::new(c);
        let e = v.as_run().unwrap_err().to_string();
        assert!(e.contains("resolves differently"), "{e}");
    }

    /// Every shipped study, as run with no override and with a random variable of its
    /// first case fixed, passes the self-check of [`ValidStudy::as_run`] (each case of the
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
            let plain = l.validate(&Overrides::none()).unwrap().as_run().unwrap();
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
                let sets = Overrides::new(
                    vec![(name.clone(), Scalar::Number(d.nominal()))],
                    vec![format!("{name}={}", d.nominal())],
                );
                let fixed = l.validate(&sets).unwrap().as_run().unwrap();
                assert!(fixed.overridden);
                let c = fixed.study.resolved(&l.study.cases[0].name).unwrap();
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
        let plain = l.validate(&Overrides::none()).unwrap().as_run().unwrap();
        assert!(!plain.text.contains("\nrig:") && !plain.text.contains("\ndrive:"));
    }
}
