//! The supports' validation (`support:` or `supports:`): each support's values and
//! shape keys, and a list's names, wear specimen, positions along the beam and the
//! tabulated basis's shape values at each support.

use super::checks::Check;
use super::error::number;
use super::schema::{Basis, MAX_SUPPORTS, ShapeKind, Study, Support};

/// Fewest lands of a broached hole (a trefoil).
pub const MIN_LANDS: u32 = 3;
/// Most lands of a broached hole (64 lands are a ring to under 0.2 % of the clearance).
pub const MAX_LANDS: u32 = 64;
/// Two supports closer than this along the beam (m) stand at one point.
pub const SAME_POINT_M: f64 = 1e-9;
/// The wear specimen's `at` and the beam's `contact_at` agree within this (m).
pub const AT_TOLERANCE_M: f64 = 1e-9;

/// Every support of the study, its shape and, for a list, the list's own rules.
pub(super) fn supports(c: &mut Check, s: &Study) {
    if s.model.inputs().is_some() && s.support.is_none() && s.supports.is_empty() {
        return; // an analytic model reads no support
    }
    match (&s.support, s.supports.is_empty()) {
        (Some(_), false) => c.err(
            "supports",
            "both `support:` and `supports:` are given".into(),
            "either `support:` (one support) or `supports:` (a list), not both",
        ),
        (None, true) => c.err(
            "supports",
            "no support: `support:` or `supports:` is required".into(),
            "`support:` (one support) or `supports:` (a list of 1 to 4)",
        ),
        (Some(one), true) => support(c, "support", one),
        (None, false) => list(c, s),
    }
    let one = s.support.is_some() || s.supports.len() == 1;
    if let Basis::Tabulated(t) = &s.rig.basis {
        for (n, m) in t.modes.iter().enumerate() {
            if one && !m.phi_at.is_empty() {
                c.err(
                    &format!("rig.basis.tabulated.modes[{n}].phi_at"),
                    "`phi_at` gives the shape at the supports of a `supports:` list with more than one support".into(),
                    "no `phi_at` for a one-support rig (its shape there is `phi_contact`)",
                );
            }
        }
    }
}

/// One support's values at `at` (`support` or `supports[i]`).
fn support(c: &mut Check, at: &str, s: &Support) {
    let key = |k: &str| format!("{at}.{k}");
    c.positive(&key("kc"), s.kc);
    c.non_negative(&key("cc"), s.cc);
    c.positive(&key("gap"), s.gap);
    c.finite(&key("x"), s.x);
    c.finite(&key("y"), s.y);
    shape_keys(c, at, s);
    let shape = super::params::shape_of(s);
    // the offset along the support's farthest normal (a ring: its length)
    let normals = shape.normals();
    let reach = if normals.is_empty() {
        s.x.hypot(s.y)
    } else {
        normals
            .iter()
            .map(|(nx, ny)| s.x * nx + s.y * ny)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let shape_ok = c.out.iter().all(|d| !d.path.starts_with(at));
    if shape_ok && s.gap > 0.0 && reach.is_finite() && reach >= 0.5 * s.gap {
        // blamed on the larger of the two offsets
        let k = if s.y.abs() > s.x.abs() { "y" } else { "x" };
        let what = match s.shape {
            ShapeKind::Ring => "the support offset sqrt(x² + y²)".to_string(),
            _ => "the support offset along a face's normal".to_string(),
        };
        c.err(
            &key(k),
            format!(
                "{what} = {reach:.3e} m is not inside the radial clearance g/2 = {:.3e} m: the tube would rest pressed on the support",
                0.5 * s.gap
            ),
            "an offset smaller than half the diametral gap",
        );
    }
}

/// The keys a shape needs and the keys foreign to it.
fn shape_keys(c: &mut Check, at: &str, s: &Support) {
    let key = |k: &str| format!("{at}.{k}");
    let name = match s.shape {
        ShapeKind::Ring => "ring",
        ShapeKind::FlatBars => "flat_bars",
        ShapeKind::Lands => "lands",
    };
    match (s.shape, s.angle_deg) {
        (ShapeKind::Ring, Some(_)) => c.err(
            &key("angle_deg"),
            "`angle_deg` is not a key of a ring (a ring has no direction)".into(),
            "`shape: flat_bars` or `shape: lands` for an angle, or no `angle_deg`",
        ),
        (ShapeKind::FlatBars | ShapeKind::Lands, None) => c.err(
            &key("shape"),
            format!("a `{name}` support needs `angle_deg`, the direction of its faces' normal (°)"),
            "`angle_deg: 0` (normal along x) or another angle in degrees",
        ),
        (ShapeKind::FlatBars | ShapeKind::Lands, Some(a)) => c.angle(&key("angle_deg"), a),
        (ShapeKind::Ring, None) => {}
    }
    match (s.shape, s.lands) {
        (ShapeKind::Lands, None) => c.err(
            &key("shape"),
            "a `lands` support needs `lands`, its number of lands".into(),
            "`lands: 3` (a trefoil) or `lands: 4` (a quatrefoil)",
        ),
        (ShapeKind::Lands, Some(n)) if !(MIN_LANDS..=MAX_LANDS).contains(&n) => c.err(
            &key("lands"),
            format!("{n} lands: a broached hole has at least {MIN_LANDS}"),
            &format!("{MIN_LANDS} to {MAX_LANDS} lands"),
        ),
        (ShapeKind::Ring | ShapeKind::FlatBars, Some(_)) => c.err(
            &key("lands"),
            format!("`lands` is not a key of a `{name}` support"),
            "`shape: lands` for a number of lands, or no `lands`",
        ),
        _ => {}
    }
}

/// Whether a support name can stand in a path (`supports.NAME.gap`), a column suffix
/// and a `phi_at` key: a letter, then letters, digits or `_`, at most 32 characters.
pub fn support_name_ok(name: &str) -> bool {
    let mut b = name.bytes();
    matches!(b.next(), Some(c) if c.is_ascii_alphabetic())
        && b.all(|c| c.is_ascii_alphanumeric() || c == b'_')
        && name.len() <= 32
}

/// A `supports:` list: its length, names, wear specimen, positions and shape values.
fn list(c: &mut Check, s: &Study) {
    let l = &s.supports;
    if l.len() > MAX_SUPPORTS {
        c.err(
            "supports",
            format!(
                "{} supports: the simulation holds at most {MAX_SUPPORTS}",
                l.len()
            ),
            &format!("1 to {MAX_SUPPORTS} supports"),
        );
    }
    for (i, sp) in l.iter().enumerate() {
        let at = format!("supports[{i}]");
        if !support_name_ok(&sp.name) {
            c.err(
                &format!("{at}.name"),
                format!("`{}` cannot name a support", sp.name),
                "a letter, then letters, digits or `_` (at most 32 characters), e.g. `guide`",
            );
        } else if let Some(j) = l[..i].iter().position(|o| o.name == sp.name) {
            c.err(
                &format!("{at}.name"),
                format!(
                    "two supports are named `{}` (supports[{j}] and supports[{i}])",
                    sp.name
                ),
                "a name of its own for each support",
            );
        }
        support(c, &at, &sp.contact());
        if let Some(f) = &sp.friction {
            friction_block(c, &format!("{at}.friction"), f);
        }
    }
    let marked: Vec<usize> = (0..l.len())
        .filter(|&i| l[i].wear_specimen == Some(true))
        .collect();
    if marked.len() > 1 {
        c.err(
            &format!("supports[{}].wear_specimen", marked[1]),
            format!(
                "two wear specimens: `{}` and `{}`",
                l[marked[0]].name, l[marked[1]].name
            ),
            "exactly one support with `wear_specimen: true` (or none: the first is)",
        );
    } else if !l.is_empty() && l.iter().all(|sp| sp.wear_specimen == Some(false)) {
        c.err(
            "supports[0].wear_specimen",
            "no wear specimen: every support says `wear_specimen: false`".into(),
            "one support with `wear_specimen: true` (or none marked: the first is)",
        );
    }
    positions(c, s);
    if let Basis::Tabulated(t) = &s.rig.basis {
        let spec = s.specimen_index().unwrap_or(0);
        for (n, m) in t.modes.iter().enumerate() {
            let at = format!("rig.basis.tabulated.modes[{n}].phi_at");
            for (name, v) in m.phi_at.iter() {
                match l.iter().position(|sp| &sp.name == name) {
                    None => c.err(
                        &format!("{at}.{name}"),
                        format!("`{name}` is not a support of `supports:`"),
                        &format!(
                            "the name of a support: {}",
                            l.iter().map(|sp| sp.name.as_str()).collect::<Vec<_>>().join(", ")
                        ),
                    ),
                    Some(i) if i == spec && *v != m.phi_contact => c.err(
                        &format!("{at}.{name}"),
                        format!(
                            "the wear specimen `{name}`'s shape value {} is not the mode's phi_contact {}",
                            number(*v),
                            number(m.phi_contact)
                        ),
                        "the same value as phi_contact, or no phi_at entry for the wear specimen",
                    ),
                    Some(_) => c.finite(&format!("{at}.{name}"), *v),
                }
            }
            for (i, sp) in l.iter().enumerate() {
                if i != spec && m.phi_at.get(&sp.name).is_none() {
                    c.err(
                        &at,
                        format!(
                            "mode {} has no shape value for support `{}`",
                            n + 1,
                            sp.name
                        ),
                        &format!(
                            "`phi_at: {{{}: VALUE}}`: the mode's shape at that support",
                            sp.name
                        ),
                    );
                }
            }
        }
    }
}

/// `at` of each support: refused for a tabulated basis; for a beam or hybrid basis
/// inside the beam, the wear specimen's the beam's `contact_at` (or left out), the
/// others' required, no two at one point.
fn positions(c: &mut Check, s: &Study) {
    let l = &s.supports;
    let model = match &s.rig.basis {
        Basis::Tabulated(_) => {
            for (i, sp) in l.iter().enumerate() {
                if sp.at.is_some() {
                    c.err(
                        &format!("supports[{i}].at"),
                        "`at` is read by a beam or hybrid basis; a tabulated basis gives each mode's shape at each support (`phi_at`)".into(),
                        "no `at`, and `phi_at: {NAME: VALUE}` in each tabulated mode",
                    );
                }
            }
            return;
        }
        Basis::Beam(b) => &b.model,
        Basis::Hybrid(h) => &h.model,
    };
    let spec = s.specimen_index().unwrap_or(0);
    let length = model.total_length();
    let mut placed: Vec<(usize, f64)> = Vec::new();
    for (i, sp) in l.iter().enumerate() {
        let key = format!("supports[{i}].at");
        let x = match (i == spec, sp.at) {
            (true, None) => model.contact_at,
            (true, Some(x)) if (x - model.contact_at).abs() > AT_TOLERANCE_M => {
                c.err(
                    &key,
                    format!(
                        "the wear specimen `{}` is at {} m, but the beam's contact_at is {} m",
                        sp.name,
                        number(x),
                        number(model.contact_at)
                    ),
                    "the wear specimen's `at` equal to the beam's `contact_at` (or left out: it is contact_at)",
                );
                continue;
            }
            (_, Some(x)) => x,
            (false, None) => {
                c.err(
                    &format!("supports[{i}]"),
                    format!(
                        "support `{}` needs `at`, its distance from the clamp (m)",
                        sp.name
                    ),
                    "`at: 0.3`: a distance from the clamp, inside the beam",
                );
                continue;
            }
        };
        if !(x.is_finite() && x > 0.0 && x <= length) {
            c.err(
                &key,
                format!(
                    "support `{}` at {} m is outside the beam (the clamp at 0, the tip at {} m)",
                    sp.name,
                    number(x),
                    number(length)
                ),
                &format!("0 < at ≤ {}", number(length)),
            );
            continue;
        }
        if let Some(&(j, _)) = placed.iter().find(|(_, y)| (x - y).abs() <= SAME_POINT_M) {
            c.err(
                &key,
                format!(
                    "supports `{}` and `{}` stand at one point ({} m from the clamp)",
                    l[j].name,
                    sp.name,
                    number(x)
                ),
                "each support at its own distance from the clamp",
            );
        }
        placed.push((i, x));
    }
}

/// The distance of each support from the clamp (m), in `supports:` order, for a beam
/// or hybrid basis (the wear specimen's the beam's `contact_at` unless given); None for
/// a tabulated basis or a one-support rig.
pub fn support_positions(s: &Study) -> Option<Vec<f64>> {
    let model = match &s.rig.basis {
        Basis::Tabulated(_) => return None,
        Basis::Beam(b) => &b.model,
        Basis::Hybrid(h) => &h.model,
    };
    if s.supports.is_empty() {
        return None;
    }
    let spec = s.specimen_index().unwrap_or(0);
    Some(
        s.supports
            .iter()
            .enumerate()
            .map(|(i, sp)| match sp.at {
                Some(x) => x,
                None if i == spec => model.contact_at,
                None => f64::NAN,
            })
            .collect(),
    )
}

/// A friction block at `at` (`friction`, or a support's own `supports[i].friction`).
pub(super) fn friction_block(c: &mut Check, at: &str, f: &super::schema::Friction) {
    c.non_negative(&format!("{at}.mu"), f.mu);
    if let Some(ms) = f.mu_static {
        c.non_negative(&format!("{at}.mu_static"), ms);
    }
    if let Some(k) = f.k_t {
        c.positive(&format!("{at}.k_t"), k);
    }
    if let Some(ct) = f.c_t {
        c.non_negative(&format!("{at}.c_t"), ct);
    }
    c.positive(&format!("{at}.v_stick"), f.v_stick);
    c.positive(&format!("{at}.v_reg"), f.v_reg);
}
