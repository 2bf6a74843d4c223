//! How a KDE's bandwidth was chosen ([`Method`]: the rule, a fallback, a replacement, a
//! reflection at 0), and its text in summary.json and the report.

use serde::{Deserialize, Serialize};

/// The rule that gave a KDE's bandwidth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// Improved Sheather–Jones.
    Isj,
    /// Silverman's rule (asked for, or a [`Fallback`]).
    Silverman,
    /// Scott's rule.
    Scott,
    /// A fixed bandwidth.
    Fixed,
    /// No finite value: no bandwidth.
    None,
}

/// Why the bandwidth is Silverman's rather than the rule asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fallback {
    /// ISJ's fixed-point equation has no root in its bracket.
    IsjNoRoot,
    /// ISJ needs two distinct values.
    IsjDegenerate,
    /// ISJ's data range (× 1.2) overflows.
    IsjOverflow,
    /// At least [`super::ISJ_MAX_TIE_SHARE`] of the values are one value (a point mass,
    /// such as W̄ = 0 for every sample that never touches): ISJ assumes a smooth density
    /// and its bandwidth collapses onto the point mass.
    IsjTies,
    /// A fixed bandwidth that is not finite and positive.
    InvalidFixed,
}

impl Fallback {
    pub(super) const ALL: [Fallback; 5] = [
        Fallback::IsjNoRoot,
        Fallback::IsjDegenerate,
        Fallback::IsjOverflow,
        Fallback::IsjTies,
        Fallback::InvalidFixed,
    ];

    /// Why, in words ("isj found no root").
    pub const fn words(self) -> &'static str {
        match self {
            Fallback::IsjNoRoot => "isj found no root",
            Fallback::IsjDegenerate => "isj needs two distinct values",
            Fallback::IsjOverflow => "isj: data range overflows",
            Fallback::IsjTies => "isj: 5 % or more of the values are one value",
            Fallback::InvalidFixed => "invalid fixed bandwidth",
        }
    }
}

/// How a KDE's bandwidth was chosen ([`Kde::method`]). summary.json and the report write
/// it as one text: the rule's name (`isj`, `silverman`, `scott`, `fixed`; `none (no
/// finite data)`), a fallback in parentheses (`silverman (isj found no root)`), then
/// `, replaced by 1 (non-finite)` and `, reflected at 0` where they apply; that text
/// reads back.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Method {
    /// The rule that gave h.
    pub rule: Rule,
    /// Why it is Silverman's rather than the rule asked for (None: as asked).
    pub fallback: Option<Fallback>,
    /// The rule's h was not finite and positive, and 1 was used.
    pub replaced: bool,
    /// The KDE was reflected at 0 (a non-negative response whose grid started below 0).
    pub reflected: bool,
}

impl Method {
    /// The rule as asked, nothing else.
    pub const fn of(rule: Rule) -> Method {
        Method {
            rule,
            fallback: None,
            replaced: false,
            reflected: false,
        }
    }

    /// Silverman's rule in place of the one asked for.
    pub(super) const fn fallback(why: Fallback) -> Method {
        Method {
            fallback: Some(why),
            ..Method::of(Rule::Silverman)
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self.rule {
            Rule::Isj => "isj",
            Rule::Silverman => "silverman",
            Rule::Scott => "scott",
            Rule::Fixed => "fixed",
            Rule::None => "none (no finite data)",
        })?;
        if let Some(why) = self.fallback {
            write!(f, " ({})", why.words())?;
        }
        if self.replaced {
            f.write_str(", replaced by 1 (non-finite)")?;
        }
        if self.reflected {
            f.write_str(", reflected at 0")?;
        }
        Ok(())
    }
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Method, String> {
        let bad = || format!("not a KDE bandwidth method: {s:?}");
        let (rest, reflected) = match s.strip_suffix(", reflected at 0") {
            Some(r) => (r, true),
            None => (s, false),
        };
        let (rest, replaced) = match rest.strip_suffix(", replaced by 1 (non-finite)") {
            Some(r) => (r, true),
            None => (rest, false),
        };
        let (rule, fallback) = match rest {
            "isj" => (Rule::Isj, None),
            "silverman" => (Rule::Silverman, None),
            "scott" => (Rule::Scott, None),
            "fixed" => (Rule::Fixed, None),
            "none (no finite data)" => (Rule::None, None),
            other => {
                let why = other
                    .strip_prefix("silverman (")
                    .and_then(|w| w.strip_suffix(')'))
                    .and_then(|w| Fallback::ALL.into_iter().find(|f| f.words() == w))
                    .ok_or_else(bad)?;
                (Rule::Silverman, Some(why))
            }
        };
        Ok(Method {
            rule,
            fallback,
            replaced,
            reflected,
        })
    }
}

impl Serialize for Method {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Method {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Method, D::Error> {
        String::deserialize(d)?
            .parse()
            .map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every method's text reads back as itself (summary.json's `kde.method`), and the
    /// texts are the ones the files have always had.
    #[test]
    fn method_text_round_trips() {
        let mut all = Vec::new();
        for rule in [
            Rule::Isj,
            Rule::Silverman,
            Rule::Scott,
            Rule::Fixed,
            Rule::None,
        ] {
            all.push(Method::of(rule));
        }
        for why in Fallback::ALL {
            all.push(Method::fallback(why));
        }
        for m in all.clone() {
            all.push(Method {
                replaced: true,
                ..m
            });
            all.push(Method {
                reflected: true,
                ..m
            });
            all.push(Method {
                replaced: true,
                reflected: true,
                ..m
            });
        }
        for m in &all {
            assert_eq!(m.to_string().parse::<Method>(), Ok(*m), "{m}");
        }
        let m = Method {
            reflected: true,
            replaced: true,
            ..Method::fallback(Fallback::IsjNoRoot)
        };
        assert_eq!(
            m.to_string(),
            "silverman (isj found no root), replaced by 1 (non-finite), reflected at 0"
        );
        assert!("silverman (why not)".parse::<Method>().is_err());
        assert!("ISJ".parse::<Method>().is_err());
    }
}
