//! The supports' plausibility rules (issue 31): supports closer than a tube diameter
//! along the beam, and offsets and gaps under which the tube at rest is not clear of a
//! support (with the worst combination of the case's ranges; on two or more supports
//! the tube rests on them).

use super::{CaseCheck, Rule, num, tail};
use crate::study::schema::{Basis, ShapeKind};
use crate::study::validate_supports::support_positions;

/// A support's keys in the study's tree: `support`, or `supports.NAME` (the name form,
/// as a case's random variable names it).
fn support_paths(st: &crate::study::schema::Study) -> Vec<(String, String)> {
    if st.supports.is_empty() {
        return vec![("support".into(), "the support".into())];
    }
    st.supports
        .iter()
        .map(|s| (format!("supports.{}", s.name), format!("`{}`", s.name)))
        .collect()
}

impl CaseCheck<'_> {
    /// The smallest and largest values a study path takes in this case (its range's
    /// ends when random, however the case names the variable: the wear specimen's x, y,
    /// g, a support's path by name or by index, a short name; its value otherwise).
    fn span(&self, path: &str) -> Option<(f64, f64)> {
        let nominal = self.rc.value(path)?;
        let xs = self.values(path, nominal);
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Some((lo, hi))
    }

    /// Rule `supports_closer_than_diameter`: two supports along a beam or hybrid basis
    /// nearer each other than the tube's outer diameter there (a support's `at` at the
    /// ends of its range when random).
    pub(super) fn supports_apart(&mut self, r: &'static Rule) {
        let st = &self.rc.study;
        let model = match &st.rig.basis {
            Basis::Beam(b) => &b.model,
            Basis::Hybrid(h) => &h.model,
            Basis::Tabulated(_) => return,
        };
        let Some(at) = support_positions(st) else {
            return;
        };
        let diameter = |x: f64| {
            let mut end = 0.0;
            for s in &model.segments {
                end += s.length;
                if x <= end + 1e-12 {
                    return s.d_outer;
                }
            }
            model.segments.last().map_or(0.0, |s| s.d_outer)
        };
        let spans: Vec<(f64, f64)> = st
            .supports
            .iter()
            .zip(&at)
            .map(|(s, &x)| {
                self.span(&format!("supports.{}.at", s.name))
                    .unwrap_or((x, x))
            })
            .collect();
        for j in 0..spans.len() {
            for i in 0..j {
                let (a, b) = (spans[i], spans[j]);
                // the least distance between the two ranges
                let gap = (b.0 - a.1).max(a.0 - b.1).max(0.0);
                let d = diameter(at[i]).max(diameter(at[j]));
                if gap < d {
                    let (name_i, name_j) = (&st.supports[i].name, &st.supports[j].name);
                    let message = format!(
                        "case `{}`: supports `{name_i}` and `{name_j}` come within {} m of each other along the tube, less than its outer diameter {} m, {}",
                        self.rc.name,
                        num(gap),
                        num(d),
                        tail(r)
                    );
                    let (path, cli) = self.at(&format!("supports[{j}].at"));
                    self.push(r, path, cli, message);
                }
            }
        }
    }

    /// Rule `tube_rests_on_supports`: with the case's offsets at the ends of their
    /// ranges and its gap at its smallest together, a support's face reaches the tube at
    /// rest (validation checks each range end with the others nominal, not together).
    pub(super) fn rests_clear(&mut self, r: &'static Rule) {
        let st = &self.rc.study;
        let mut touching: Vec<String> = Vec::new();
        let mut first: Option<String> = None;
        for (k, (prefix, label)) in support_paths(st).into_iter().enumerate() {
            let (Some(x), Some(y), Some(g)) = (
                self.span(&format!("{prefix}.x")),
                self.span(&format!("{prefix}.y")),
                self.span(&format!("{prefix}.gap")),
            ) else {
                continue;
            };
            let block = if st.supports.is_empty() {
                st.specimen()
            } else {
                st.supports[k].contact()
            };
            let shape = crate::study::params::shape_of(&block);
            let corners = [(x.0, y.0), (x.0, y.1), (x.1, y.0), (x.1, y.1)];
            let reach = corners
                .iter()
                .map(|&(cx, cy)| match block.shape {
                    ShapeKind::Ring => cx.hypot(cy),
                    _ => shape
                        .normals()
                        .iter()
                        .map(|(nx, ny)| cx * nx + cy * ny)
                        .fold(f64::NEG_INFINITY, f64::max),
                })
                .fold(f64::NEG_INFINITY, f64::max);
            if reach >= 0.5 * g.0 {
                touching.push(format!(
                    "{label} (offset {reach:.3e} m, clearance {:.3e} m)",
                    0.5 * g.0
                ));
                // located at the support's own gap key
                first.get_or_insert_with(|| {
                    if st.supports.is_empty() {
                        "support.gap".to_string()
                    } else {
                        format!("supports[{k}].gap")
                    }
                });
            }
        }
        let Some(path) = first else {
            return;
        };
        let on = if touching.len() > 1 {
            "the tube at rest rests on several supports"
        } else {
            "the tube at rest touches the support"
        };
        let message = format!(
            "case `{}`: with its offsets at the ends of their ranges and its gap at its smallest together, {on}: {}, {}",
            self.rc.name,
            touching.join("; "),
            tail(r)
        );
        let (path, cli) = self.at(&path);
        self.push(r, path, cli, message);
    }
}

#[cfg(test)]
mod tests {
    use crate::study::{Overrides, load_str};

    const TWO: &str = include_str!("../../../studies/two_supports.yaml");
    const TREFOIL: &str = include_str!("../../../studies/trefoil.yaml");

    fn rules(text: &str) -> Vec<(&'static str, String)> {
        let s = load_str(text, "s.yaml").unwrap();
        let w = s.validate(&Overrides::none()).unwrap().warnings(None);
        w.into_iter().map(|w| (w.rule, w.path)).collect()
    }

    /// A guide 9 mm from the specimen on a 13.8 mm tube warns (at the second's `at`);
    /// 14 mm does not; the shipped study (204 mm) does not.
    #[test]
    fn supports_closer_than_a_tube_diameter_warn() {
        assert_eq!(rules(TWO), vec![]);
        assert_eq!(
            rules(&TWO.replace("at: 0.200", "at: 0.395")),
            vec![(
                "supports_closer_than_diameter",
                "supports[1].at".to_string()
            )]
        );
        assert_eq!(rules(&TWO.replace("at: 0.200", "at: 0.390")), vec![]);
        // a random `at` counts with its range, however the case names it: by the
        // support's name, by its index, by a short name of the case
        for (name, declared) in [
            ("supports.guide.at", ""),
            ("supports[0].at", ""),
            ("supports.0.at", ""),
            ("ga", "      ga: supports.guide.at\n"),
            ("ga", "      ga: supports[0].at\n"),
        ] {
            let random = TWO
                .replace(
                    "      gg:   {uniform:",
                    &format!("      {name}: {{uniform: {{min: 0.2, max: 0.395}}}}\n      gg:   {{uniform:"),
                )
                .replace(
                    "      gg: supports.guide.gap",
                    &format!("{declared}      gg: supports.guide.gap"),
                );
            assert_eq!(
                rules(&random),
                vec![(
                    "supports_closer_than_diameter",
                    "supports[1].at".to_string()
                )],
                "{name} {declared}"
            );
        }
    }

    /// Offsets of ±0.35 mm with a gap down to 0.85 mm: each alone is inside the
    /// clearance (0.425 mm), together the trefoil's land at 210° reaches 0.478 mm; ±0.3
    /// mm reach 0.41 mm and do not warn. A guide whose offsets (±0.4 mm each) and gap
    /// (down to 1 mm) press the tube only together (0.57 mm against 0.5 mm) warns at its
    /// gap.
    #[test]
    fn offsets_and_gaps_that_press_the_tube_at_rest_warn() {
        let at = |m: &str| {
            TREFOIL.replace(
                "{uniform: {min: -0.045e-3, max: 0.045e-3}}",
                &format!("{{uniform: {{min: -{m}, max: {m}}}}}"),
            )
        };
        assert_eq!(rules(&at("0.3e-3")), vec![]);
        assert_eq!(
            rules(&at("0.35e-3")),
            vec![("tube_rests_on_supports", "support.gap".to_string())]
        );
        // the guide's gap, x and y by name, by index and by the case's short names
        for (gap, x, y) in [
            ("gg", "supports.guide.x", "supports.guide.y"),
            ("supports[0].gap", "supports[0].x", "supports.0.y"),
            ("gg", "gx", "gy"),
        ] {
            let guide = TWO
                .replace(
                    "      gg:   {uniform: {min: 0.25e-3, max: 0.32e-3}}",
                    &format!(
                        "      {gap}: {{uniform: {{min: 1.0e-3, max: 1.5e-3}}}}\n      \
                         {x}: {{uniform: {{min: -0.4e-3, max: 0.4e-3}}}}\n      \
                         {y}: {{uniform: {{min: -0.4e-3, max: 0.4e-3}}}}"
                    ),
                )
                .replace(
                    "      gg: supports.guide.gap",
                    "      gg: supports.guide.gap\n      gx: supports[0].x\n      gy: supports.guide.y",
                );
            let silenced = guide.replace(
                "sampling:\n",
                "plausibility: {silence: [short_name_not_used]}\nsampling:\n",
            );
            assert_eq!(
                rules(&silenced),
                vec![("tube_rests_on_supports", "supports[0].gap".to_string())],
                "{gap} {x} {y}"
            );
        }
    }

    /// A guide's gap above 10 mm warns at its variable's key, whether the case draws it
    /// by name, by index or by a short name (the rule read the wear specimen's alone);
    /// a short name no key of the case uses warns too.
    #[test]
    fn a_supports_gap_warns_however_it_is_named() {
        let wide = "{uniform: {min: 0.25e-3, max: 12.0e-3}}";
        for name in [
            "gg",
            "supports.guide.gap",
            "supports[0].gap",
            "supports.0.gap",
        ] {
            let text = TWO.replace(
                "      gg:   {uniform: {min: 0.25e-3, max: 0.32e-3}}",
                &format!("      {name}: {wide}"),
            );
            let text = if name == "gg" {
                text.replace("      gg: supports.guide.gap", "      gg: supports[0].gap")
            } else {
                // no short name declared (it would be unused)
                let names = text.find("    names:\n").unwrap();
                let end = names + text[names..].find("    random:").unwrap();
                format!("{}{}", &text[..names], &text[end..])
            };
            assert_eq!(
                rules(&text),
                vec![("gap_above_10mm", format!("cases[0].random.{name}"))],
                "{name}"
            );
        }
        let unused = TWO.replace(
            "      gg: supports.guide.gap",
            "      gg: supports.guide.gap\n      kk: supports.guide.kc",
        );
        assert_eq!(
            rules(&unused),
            vec![("short_name_not_used", "cases[0].names.kk".to_string())]
        );
    }
}
