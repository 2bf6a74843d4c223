//! A study's reference (`reference:`): what a published source gives that the report
//! shows beside the study's own values.

use serde::{Deserialize, Serialize};

/// A study's reference (`reference:`): what a published source gives that the report
/// shows beside the study's own values. Every label is the source's own wording
/// ("Table 1", "Fig. 10"); the report cites it as "Table 1 of SOURCE".
///
/// ```yaml
/// reference:
///   source: "Delaune, de Langre & Phalippou (2000)"
///   modal_table:
///     name: Table 1
///     caption: modal characteristics in water
///     modes:
///       - {f_hz: 11.1, m_kg: 0.83, k_n_per_m: 4.04e3, xi: 0.0037}
///   variables_table: Table 2
///   figures: {pdf: "Figs. 6–7", measured: Fig. 8, orbits: Fig. 9, scatter: Fig. 10}
///   sample_count: 400 samples were sufficient (§3.4)
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    /// The source, as the report cites it (e.g. "Delaune, de Langre & Phalippou (2000)").
    pub source: String,
    /// A modal table of the source, shown beside the study's modal basis, row by row.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modal_table: Option<ReferenceModalTable>,
    /// The source's table of the random variables whose layout the report's table of
    /// random variables follows (one row per variable, one column per case), e.g. "Table 2".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub variables_table: Option<String>,
    /// The source's figures that the report's figures correspond to.
    #[serde(default)]
    pub figures: ReferenceFigures,
    /// What the source says of the number of samples, shown with the convergence figure
    /// (e.g. "400 samples were sufficient (§3.4)").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_count: Option<String>,
}

/// A source's modal table (`reference.modal_table`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceModalTable {
    /// The table's name in the source, e.g. "Table 1".
    pub name: String,
    /// What the table gives, in the source's words (e.g. "modal characteristics in
    /// water"); optional.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub caption: String,
    /// The published modes, in order (row i is shown beside the basis' mode i).
    pub modes: Vec<ReferenceMode>,
}

/// One published mode (`reference.modal_table.modes[i]`), values as published.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceMode {
    /// Natural frequency (Hz).
    pub f_hz: f64,
    /// Modal mass (kg).
    pub m_kg: f64,
    /// Modal stiffness (N/m), when the source gives it (not checked against m (2π f)²:
    /// these are the source's numbers).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_n_per_m: Option<f64>,
    /// Damping ratio (fraction, e.g. 0.0037 for 0.37 %).
    pub xi: f64,
}

/// The source's figure numbers (`reference.figures`), each optional: the report's figure
/// of the same content says "as in LABEL of SOURCE".
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceFigures {
    /// The pdf of W̄ (histogram and density).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pdf: Option<String>,
    /// A measured test result drawn on the pdf.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured: Option<String>,
    /// W̄ against each variable, coloured by type of motion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scatter: Option<String>,
    /// The orbits of the representative samples at the support.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orbits: Option<String>,
    /// The contact forces of the representative samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub forces: Option<String>,
    /// Statistics against the number of samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convergence: Option<String>,
}

impl ReferenceFigures {
    /// Every label given, with its key (`pdf`, `measured`, …).
    pub fn labels(&self) -> Vec<(&'static str, &str)> {
        [
            ("pdf", &self.pdf),
            ("measured", &self.measured),
            ("scatter", &self.scatter),
            ("orbits", &self.orbits),
            ("forces", &self.forces),
            ("convergence", &self.convergence),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.as_deref().map(|v| (k, v)))
        .collect()
    }
}
