//! The study as a controlled document (`signoff:`; the checks: [`crate::study::signoff`]).

use serde::{Deserialize, Serialize};

/// The `signoff:` block of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Signoff {
    /// The document number (e.g. `WW-DELAUNE2000-01`), printed on every page.
    pub document: String,
    /// The document's title (default: the report's own title).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub title: String,
    /// The revision being signed (e.g. `A`, `B`, `1.2`).
    pub revision: String,
    /// What the document is for: the decision the signatures commit to.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub purpose: String,
    /// The printed page size (`a4`, the default, or `letter`).
    #[serde(default)]
    pub paper: Paper,
    /// The roles that sign, in the order they sign (prepared before checked before
    /// approved).
    pub roles: Vec<Role>,
    /// The revision history, oldest first; when given, its last entry is this revision.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub history: Vec<RevisionEntry>,
}

/// One role that signs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Role {
    /// The key given to `wearwork sign --role` (e.g. `prepared`).
    pub role: String,
    /// The words of the approval table (default: the key, e.g. `prepared`).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub label: String,
    /// The person named for the role; empty: named at signing (`--name`). When given,
    /// only that name may sign the role.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    /// The signer's function (e.g. `Test engineer`).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub function: String,
}

impl Role {
    /// The words of the approval table: the label, else the key.
    pub fn label(&self) -> &str {
        if self.label.is_empty() {
            &self.role
        } else {
            &self.label
        }
    }
}

/// One revision of the document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RevisionEntry {
    /// The revision (e.g. `A`).
    pub revision: String,
    /// Its date, `YYYY-MM-DD`.
    pub date: String,
    /// What changed.
    pub description: String,
}

/// A printed page size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Paper {
    /// ISO A4, 210 × 297 mm.
    #[default]
    A4,
    /// US Letter, 8.5 × 11 in.
    Letter,
}

impl Paper {
    /// The CSS `@page { size }` value.
    pub fn css(self) -> &'static str {
        match self {
            Paper::A4 => "A4",
            Paper::Letter => "letter",
        }
    }
    /// As written in a study or on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Paper::A4 => "a4",
            Paper::Letter => "letter",
        }
    }
}
