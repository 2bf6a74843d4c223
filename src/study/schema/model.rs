//! What a sample computes (`model:`): the rig, or an analytic test function.

use serde::{Deserialize, Serialize};

/// The model evaluated for each sample.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Model {
    /// The tube–support dynamics of the study's rig.
    #[default]
    Rig,
    /// Ishigami function sin x1 + a sin² x2 + b x3⁴ sin x1 of three variables (their
    /// values are used as given: declare them uniform on [−π, π]). The rig sections of the
    /// study are then not used.
    Ishigami(IshigamiSpec),
    /// Sobol' G function Π (|4 x_i − 2| + a_i) / (1 + a_i) of len(a) variables in (0, 1).
    SobolG(SobolGSpec),
    /// VERIFICATION MODEL for the wear drift, not physics: W̄ (mW) = `wbar_mw` + `per_mm` ·
    /// g, g the sample's diametral gap in mm (its one input, the random variable `g` in m,
    /// widened by the drift). Its gap growth after N stages is known in closed form.
    DriftCheck(DriftCheckSpec),
}

/// Parameters of the drift verification model (`model.drift_check`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriftCheckSpec {
    /// W̄ at a zero gap (mW).
    pub wbar_mw: f64,
    /// Growth of W̄ per mm of gap (mW/mm); default 0 (a constant W̄).
    #[serde(default)]
    pub per_mm: f64,
}

/// Parameters of the Ishigami test function (`model.ishigami`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IshigamiSpec {
    /// Coefficient a of the sin² x2 term.
    pub a: f64,
    /// Coefficient b of the x3⁴ sin x1 term.
    pub b: f64,
}

/// Parameters of the Sobol' G test function (`model.sobol_g`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SobolGSpec {
    /// One coefficient a_i per variable; larger a_i makes variable i less important.
    pub a: Vec<f64>,
}

impl Model {
    /// Number of inputs an analytic model takes (None for the rig).
    pub fn inputs(&self) -> Option<usize> {
        match self {
            Model::Rig => None,
            Model::Ishigami(_) => Some(3),
            Model::SobolG(g) => Some(g.a.len()),
            Model::DriftCheck(_) => Some(1),
        }
    }

    /// Evaluate an analytic model (None for the rig).
    pub fn evaluate(&self, x: &[f64]) -> Option<f64> {
        use crate::analysis::sensitivity::{ishigami, sobol_g};
        match self {
            Model::Rig => None,
            Model::Ishigami(m) => Some(ishigami(&[x[0], x[1], x[2]], m.a, m.b)),
            Model::SobolG(g) => Some(sobol_g(x, &g.a)),
            // the gap from m to mm
            Model::DriftCheck(d) => Some(d.wbar_mw + crate::units::MM.display(d.per_mm * x[0])),
        }
    }
}
