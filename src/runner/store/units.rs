//! The one table of display units of a run folder's outputs (samples.csv, summary.json,
//! columns.json and the report): W̄ in mW, lengths in mm, angles in degrees, frequencies
//! in Hz, forces in N, times in s, speeds in m/s, masses in kg, stiffnesses in N/m; a
//! dimensionless quantity as it is. The study file stays SI (its schema's units); a value
//! is converted from SI to its display unit once, when its row is built, so the numbers
//! of a row are the file's numbers.
//!
//! A column or key name carries its unit's suffix (`g_mm`, `f_hz`, `wbar_mw`); a
//! dimensionless one has none (`mu`).
//!
//! The units themselves (symbol, suffix, factor from SI) are [`crate::units`], at the
//! bottom of the layers so that every layer converts through them (re-exported here);
//! this module says which output is in which.

use crate::study::ResolvedCase;

pub use crate::units::*;

/// The unit written in columns.json for a study path the table below does not know: its
/// value is as the study declares it (SI, the schema's unit), unconverted.
pub const AS_DECLARED: &str = "as declared in the study (SI, unconverted)";

/// The numeric study paths a random variable (or a sweep axis) can set, with the display
/// unit of their value (the study holds them in SI: a length in m is shown in mm).
pub const PATH_UNITS: &[(&str, Unit)] = &[
    ("drive.f_hz", HZ),
    ("drive.beta_deg", DEG),
    ("drive.m1", KG),
    ("drive.m2", KG),
    ("drive.r", MM),
    ("drive.alpha", ONE),
    ("support.x", MM),
    ("support.y", MM),
    ("support.gap", MM),
    ("support.kc", N_M),
    ("support.cc", N_S_M),
    ("friction.mu", ONE),
    ("friction.mu_static", ONE),
    ("friction.k_t", N_M),
    ("friction.c_t", N_S_M),
    ("friction.v_stick", M_S),
    ("friction.v_reg", M_S),
    ("time.dt", S),
    ("time.t_end", S),
    ("time.t_avg", S),
];

/// The display unit of a study path (None: not in [`PATH_UNITS`], shown as declared). A
/// value of one support of a `supports:` list (`supports.guide.gap`, `supports[1].x`,
/// `supports.guide.friction.mu`) has the unit of the same key of `support:` (or of
/// `friction:`).
pub fn of_path(path: &str) -> Option<Unit> {
    let find = |path: &str| PATH_UNITS.iter().find(|(p, _)| *p == path).map(|(_, u)| *u);
    if let Some(u) = find(path) {
        return Some(u);
    }
    if let Some(rest) = path.strip_prefix("drive.") {
        // the generator written `eccentric:` has the flat form's units; a harmonic
        // force's amplitudes are in N, its phases in degrees, its point in mm
        if let Some(key) = rest.strip_prefix("eccentric.") {
            return find(&format!("drive.{key}"));
        }
        return if rest == "harmonic.f_hz" {
            Some(HZ)
        } else if rest.ends_with(".amplitude_n") {
            Some(N)
        } else if rest.ends_with(".phase_deg") {
            Some(DEG)
        } else if rest == "at" {
            Some(MM)
        } else {
            None
        };
    }
    let rest = path.strip_prefix("supports")?;
    // past the support's name (`.guide`) or index (`[1]`)
    let key = if let Some(r) = rest.strip_prefix('[') {
        r.split_once("].")?.1
    } else {
        rest.strip_prefix('.')?.split_once('.')?.1
    };
    if key.starts_with("friction.") {
        find(key)
    } else {
        find(&format!("support.{key}"))
    }
}

/// `name` with the unit's suffix (`g` → `g_mm`), unless it is dimensionless or the name
/// already ends with it (`drive.f_hz` stays).
pub fn suffixed(name: &str, unit: &Unit) -> String {
    if unit.suffix.is_empty() || name.ends_with(&format!("_{}", unit.suffix)) {
        name.to_string()
    } else {
        format!("{name}_{}", unit.suffix)
    }
}

/// One input column of a case's samples.csv: a random variable in its display unit.
#[derive(Debug, Clone, PartialEq)]
pub struct InputColumn {
    /// The variable's name as the study writes it (`g`, `drive.r`, `x1`).
    pub variable: String,
    /// The study path it sets (`support.gap`).
    pub path: String,
    /// The column's name (`g_mm`).
    pub column: String,
    /// Its unit's symbol (`mm`), or [`AS_DECLARED`].
    pub unit: &'static str,
    /// Display value = factor × the study's (SI) value.
    pub factor: f64,
}

impl InputColumn {
    /// The value shown (and saved) for the study's value `si`.
    pub fn display(&self, si: f64) -> f64 {
        if self.factor == 1.0 {
            si
        } else {
            si * self.factor
        }
    }
}

/// The input column of a random variable `name` setting `path`; `analytic`: an analytic
/// test model, whose inputs are dimensionless (named as written, unconverted).
pub fn input_column(name: &str, path: &str, analytic: bool) -> InputColumn {
    let unit = if analytic { Some(ONE) } else { of_path(path) };
    match unit {
        Some(u) => InputColumn {
            variable: name.to_string(),
            path: path.to_string(),
            column: suffixed(name, &u),
            unit: u.symbol,
            factor: u.factor,
        },
        None => InputColumn {
            variable: name.to_string(),
            path: path.to_string(),
            column: name.to_string(),
            unit: AS_DECLARED,
            factor: 1.0,
        },
    }
}

/// The input columns of a case, in the order of its random variables.
pub fn input_columns(rc: &ResolvedCase) -> Vec<InputColumn> {
    let analytic = rc.study.model.inputs().is_some();
    rc.vars
        .iter()
        .map(|v| input_column(&v.name, &v.path, analytic))
        .collect()
}

/// The column of a random variable (or sweep axis) named `name` in a study of the rig
/// (`analytic` false) or of an analytic model.
pub fn variable_column(name: &str, analytic: bool) -> InputColumn {
    input_column(name, &crate::study::variable_path(name), analytic)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_carry_their_unit() {
        let c = |n| variable_column(n, false).column;
        assert_eq!(c("f"), "f_hz");
        assert_eq!(c("beta"), "beta_deg");
        assert_eq!(c("mu"), "mu");
        assert_eq!(c("x"), "x_mm");
        assert_eq!(c("g"), "g_mm");
        assert_eq!(c("m1"), "m1_kg");
        assert_eq!(c("drive.r"), "drive.r_mm");
        assert_eq!(c("drive.f_hz"), "drive.f_hz");
        // a support of a `supports:` list: the unit of the same key of `support:`
        assert_eq!(c("supports.guide.gap"), "supports.guide.gap_mm");
        assert_eq!(c("supports[1].x"), "supports[1].x_mm");
        assert_eq!(c("supports.guide.kc"), "supports.guide.kc_n_per_m");
        assert_eq!(
            c("supports.guide.friction.mu"),
            "supports.guide.friction.mu"
        );
        assert_eq!(
            variable_column("supports.guide.shape_x", false).unit,
            AS_DECLARED
        );
        let g = variable_column("g", false);
        assert_eq!((g.unit, g.display(1e-3)), ("mm", 1.0));
        // an analytic model's x is not the support's offset
        let x = variable_column("x", true);
        assert_eq!((x.column.as_str(), x.unit, x.factor), ("x", "1", 1.0));
        // a path without a known unit: as declared
        let k = input_column("rig.foo", "rig.foo", false);
        assert_eq!(
            (k.column.as_str(), k.unit, k.factor),
            ("rig.foo", AS_DECLARED, 1.0)
        );
    }
}
