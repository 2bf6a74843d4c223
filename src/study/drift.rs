//! Wear drift over a planned test (`drift:`): the planned duration split into stages,
//! each sample's wear volume turned into a scar depth on the tube and on the support, and
//! the depths widening that sample's gap for the next stage (issue 18, point 1; the
//! paper's §3.7: "the increase of gap due to wear may in some cases alter both the mean
//! wear work rate and the vibratory regime").
//!
//! ```yaml
//! wear: {k: {fixed: 3.0e-14}, duration_h: 300}   # k per sample, stream `wear-k`
//! drift:
//!   duration_h: 300          # planned test duration (h), split into `stages` equal stages
//!   stages: 4                # stage 0 runs at the new-specimen gap (the ordinary case)
//!   cases: [case1, case2]    # default: every case written in the file
//!   # k: {fixed: 3.0e-14}    # default: wear.k (the forecast's draw, so both agree)
//!   scar:
//!     shape: ring            # ring (default) or flat
//!     tube_radius: 6.9e-3    # tube outer radius R_t (m)
//!     contact_width: 5.0e-3  # axial contact width w of the support (m)
//!     tube_share: 0.5        # fraction of V lost by the tube (default 0.5)
//! ```
//!
//! The model (SI inside; the report and summary.json give mm, mm³, h, mW):
//! - Stage s (s = 0 … S−1) lasts Δt = duration / S and starts at s·Δt. Sample i runs stage
//!   s with its own inputs and the diametral gap g_i + Δg_i(s).
//! - Its wear volume over the stages before s is V_i(s) = Σ_{s' < s} k_i · W̄_i(s') · Δt
//!   (Archard / Frick, the paper's eq. 1: W̄ in W, Δt in s, k in Pa⁻¹ = m³/J → m³); k_i
//!   is the `wear:` block's draw for sample i ([`super::planning::wear_k`]).
//! - The tube loses ρ·V, the support (1 − ρ)·V (ρ = `tube_share`).
//! - `ring` (the default): each loss is a uniform ring of the support's contact width w,
//!   on the tube's outer surface (radius R_t → R_t − h_t, V_t = π w (R_t² − (R_t − h_t)²))
//!   and in the support's bore (radius R_b = R_t + g_i/2 → R_b + h_s,
//!   V_s = π w ((R_b + h_s)² − R_b²)); the radial clearance grows by h_t + h_s all round,
//!   so Δg = 2 (h_t + h_s). Default because the model has one axisymmetric gap (a ring
//!   keeps the support annular, which the kernel represents exactly) and because the
//!   paper's regimes (impact-sliding around the support, whirl) move the contact around
//!   the circumference; it is the slow-widening bound (the volume is spread over the
//!   largest area).
//! - `flat`: each loss is a flat scar (a circular segment of depth h across the contact
//!   width: V = w (R² acos(1 − h/R) − (R − h) √(2 R h − h²)), R = R_t for the tube, R_b
//!   for the support's bore, taken as the same segment shape), all on one side of the
//!   diameter: Δg = h_t + h_s. The fast-widening bound of wear concentrated where the tube
//!   strikes (the gap of the kernel stays circular: the widening is applied to the
//!   diameter, an approximation stated in the report).
//! - A sample whose simulation failed in a stage has no W̄ there: it adds no wear in that
//!   stage (it keeps its gap for the next one) and is counted as failed in that stage.

pub use super::schema::drift::{Drift, MAX_STAGES, Scar, ScarShape};

use super::error::Diagnostic;
use super::schema::Study;
use crate::sampling::Distribution;

/// Depth h (m) of a circular segment of radius `r` (m) whose area is `a` (m²):
/// a = r² acos(1 − h/r) − (r − h) √(2 r h − h²), solved by bisection (the area grows
/// with h; capped at the half disc, h = r).
pub fn segment_depth(r: f64, a: f64) -> f64 {
    let area =
        |h: f64| r * r * (1.0 - h / r).acos() - (r - h) * (2.0 * r * h - h * h).max(0.0).sqrt();
    if a <= 0.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, r);
    if area(hi) <= a {
        return r;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if area(mid) < a {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-15 * r {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Scar depths and gap widening of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Widening {
    /// Depth on the tube h_t (m).
    pub tube_m: f64,
    /// Depth on the support h_s (m).
    pub support_m: f64,
    /// Widening of the diametral gap Δg (m).
    pub gap_m: f64,
}

impl Scar {
    /// The depths and the gap widening when a sample whose new-specimen diametral gap is
    /// `gap0_m` has lost the volume `v_m3` in all (m³), see the module's model.
    pub fn widening(&self, v_m3: f64, gap0_m: f64) -> Widening {
        let v = v_m3.max(0.0);
        let (vt, vs) = (self.tube_share * v, (1.0 - self.tube_share) * v);
        let (rt, w) = (self.tube_radius, self.contact_width);
        let rb = rt + 0.5 * gap0_m;
        let pi = std::f64::consts::PI;
        match self.shape {
            ScarShape::Ring => {
                // π w (R_t² − (R_t − h)²) = V_t, solved as h = x / (R + √(R² − x)) with
                // x = V_t / (π w) (no cancellation for a shallow ring); a ring deeper than
                // the tube is the whole tube
                let xt = vt / (pi * w);
                let ht = if xt >= rt * rt {
                    rt
                } else {
                    xt / (rt + (rt * rt - xt).sqrt())
                };
                // π w ((R_b + h)² − R_b²) = V_s: h = x / (R_b + √(R_b² + x))
                let xs = vs / (pi * w);
                let hs = xs / (rb + (rb * rb + xs).sqrt());
                Widening {
                    tube_m: ht,
                    support_m: hs,
                    gap_m: 2.0 * (ht + hs),
                }
            }
            ScarShape::Flat => {
                let ht = segment_depth(rt, vt / w);
                let hs = segment_depth(rb, vs / w);
                Widening {
                    tube_m: ht,
                    support_m: hs,
                    gap_m: ht + hs,
                }
            }
        }
    }
}

impl Drift {
    /// Duration of one stage (hours).
    pub fn stage_h(&self) -> f64 {
        self.duration_h / self.stages.max(1) as f64
    }

    /// The wear coefficient the drift uses: its own, or the `wear:` block's.
    pub fn k<'a>(&'a self, s: &'a Study) -> Option<&'a Distribution> {
        self.k.as_ref().or(s.wear.as_ref().map(|w| &w.k))
    }

    /// The cases that drift (every case written in the file by default).
    pub fn case_names(&self, s: &Study, written_cases: usize) -> Vec<String> {
        if self.cases.is_empty() {
            s.cases[..written_cases.min(s.cases.len())]
                .iter()
                .map(|c| c.name.clone())
                .collect()
        } else {
            self.cases.clone()
        }
    }

    /// The scar model in words (for `check` and the report).
    pub fn scar_words(&self) -> String {
        let s = &self.scar;
        format!(
            "{} scar: tube outer radius {} mm, support contact width {} mm, tube share of the volume {} % (support {} %); {}",
            s.shape.as_str(),
            trim(crate::units::MM.display(s.tube_radius)),
            trim(crate::units::MM.display(s.contact_width)),
            trim(100.0 * s.tube_share),
            trim(100.0 * (1.0 - s.tube_share)),
            match s.shape {
                ScarShape::Ring =>
                    "each loss a uniform ring of the contact width all round, the diametral gap widening by twice the sum of the depths",
                ScarShape::Flat =>
                    "each loss a flat (circular-segment) scar on one side, the diametral gap widening by the sum of the depths",
            }
        )
    }
}

fn trim(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// Checks of the `drift:` block.
pub fn validate(s: &Study, written_cases: usize) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let Some(d) = &s.drift else {
        return out;
    };
    if !(d.duration_h.is_finite() && d.duration_h > 0.0 && d.duration_h <= 1.0e5) {
        out.push(
            Diagnostic::new("drift.duration_h", &format!("got {}", d.duration_h))
                .expected("the planned test duration in hours, > 0 and at most 1e5"),
        );
    }
    if d.stages == 0 || d.stages > MAX_STAGES {
        out.push(
            Diagnostic::new("drift.stages", &format!("got {}", d.stages)).expected(&format!(
                "the number of stages, 1 to {MAX_STAGES} (stage 0 runs at the new-specimen gap)"
            )),
        );
    }
    match d.k(s) {
        None => out.push(
            Diagnostic::new("drift.k", "no wear coefficient").expected(
                "`drift.k: DISTRIBUTION` or a `wear:` block whose k the drift takes (Pa⁻¹, e.g. {fixed: 3.0e-14})",
            ),
        ),
        Some(k) => {
            let bad = [1e-6, 0.01, 0.5, 0.99, 1.0 - 1e-6]
                .iter()
                .map(|u| k.quantile(*u))
                .find(|k| !(k.is_finite() && *k >= 0.0 && *k < 1e-6));
            if let Some(v) = bad {
                let path = if d.k.is_some() { "drift.k" } else { "wear.k" };
                out.push(
                    Diagnostic::new(path, &format!("takes the value {v}")).expected(
                        "a wear coefficient in Pa⁻¹ (m³/J), every value ≥ 0 and below 1e-6",
                    ),
                );
            }
        }
    }
    let sc = &d.scar;
    if !(sc.tube_radius.is_finite() && sc.tube_radius > 0.0 && sc.tube_radius < 1.0) {
        out.push(
            Diagnostic::new("drift.scar.tube_radius", &format!("got {}", sc.tube_radius))
                .expected("the tube's outer radius in m, > 0 and below 1 (e.g. 6.9e-3)"),
        );
    }
    if !(sc.contact_width.is_finite() && sc.contact_width > 0.0 && sc.contact_width < 1.0) {
        out.push(
            Diagnostic::new(
                "drift.scar.contact_width",
                &format!("got {}", sc.contact_width),
            )
            .expected("the support's axial contact width in m, > 0 and below 1 (e.g. 5e-3)"),
        );
    }
    if !(sc.tube_share.is_finite() && (0.0..=1.0).contains(&sc.tube_share)) {
        out.push(
            Diagnostic::new("drift.scar.tube_share", &format!("got {}", sc.tube_share))
                .expected("the fraction of the volume lost by the tube, 0 to 1"),
        );
    }
    let written: Vec<&str> = s.cases[..written_cases.min(s.cases.len())]
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    for (i, c) in d.cases.iter().enumerate() {
        if !written.contains(&c.as_str()) {
            out.push(
                Diagnostic::new(&format!("drift.cases[{i}]"), &format!("no case {c:?}"))
                    .expected(&format!("one of: {}", written.join(", "))),
            );
        }
    }
    use super::schema::Model;
    match &s.model {
        Model::Rig => {}
        Model::DriftCheck(_) => {
            for (ci, c) in s.cases.iter().enumerate() {
                if c.random.0.first().map(|(k, _)| k.as_str()) != Some("g") {
                    out.push(
                        Diagnostic::new(
                            &format!("cases[{ci}].random"),
                            "the drift_check model reads its one input as the gap",
                        )
                        .expected("one random variable named `g` (diametral gap, m)"),
                    );
                }
            }
        }
        _ => out.push(
            Diagnostic::new(
                "drift",
                "an analytic test model has no wear work rate nor gap",
            )
            .expected("the rig (model omitted) or the verification model `drift_check`"),
        ),
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The segment area formula inverted: the half disc, a shallow scar against the
    /// parabolic approximation a ≈ (4/3) √(2 r) h^{3/2}, and area → depth → area.
    #[test]
    fn segment_depth_inverts_the_area() {
        let r = 7e-3;
        let pi = std::f64::consts::PI;
        assert!((segment_depth(r, 0.5 * pi * r * r) - r).abs() < 1e-12);
        let h: f64 = 1e-6;
        let a = 4.0 / 3.0 * (2.0 * r).sqrt() * h.powf(1.5);
        assert!((segment_depth(r, a) - h).abs() < 1e-3 * h);
        for h in [1e-5, 1e-4, 1e-3, 5e-3] {
            let a = r * r * (1.0 - h / r).acos() - (r - h) * (2.0 * r * h - h * h).sqrt();
            assert!((segment_depth(r, a) - h).abs() < 1e-12, "{h}");
        }
        assert_eq!(segment_depth(r, 0.0), 0.0);
    }

    /// A ring: the thin-ring limit h ≈ V / (2π R w) and the exact annulus; a zero volume
    /// widens nothing; the flat scar is deeper than the ring for the same volume.
    #[test]
    fn ring_and_flat_widening() {
        let sc = Scar {
            shape: ScarShape::Ring,
            tube_radius: 6.9e-3,
            contact_width: 5e-3,
            tube_share: 0.5,
        };
        let v = 1e-10; // 0.1 mm³
        let w = sc.widening(v, 1e-3);
        let pi = std::f64::consts::PI;
        let thin_t = 0.5 * v / (2.0 * pi * 6.9e-3 * 5e-3);
        let thin_s = 0.5 * v / (2.0 * pi * 7.4e-3 * 5e-3);
        // the thin-ring limit, within its error h / (2 R) ≈ 1e-4 here
        assert!((w.tube_m - thin_t).abs() < 2e-4 * thin_t, "{w:?}");
        assert!((w.support_m - thin_s).abs() < 2e-4 * thin_s, "{w:?}");
        // and the exact annuli: the volumes come back to 1e-12
        let vt = pi * 5e-3 * (6.9e-3f64.powi(2) - (6.9e-3 - w.tube_m).powi(2));
        let vs = pi * 5e-3 * ((7.4e-3 + w.support_m).powi(2) - 7.4e-3f64.powi(2));
        assert!((vt - 0.5 * v).abs() < 1e-9 * v, "{vt}");
        assert!((vs - 0.5 * v).abs() < 1e-9 * v, "{vs}");
        assert!((w.gap_m - 2.0 * (w.tube_m + w.support_m)).abs() < 1e-18);
        assert_eq!(sc.widening(0.0, 1e-3).gap_m, 0.0);
        let flat = Scar {
            shape: ScarShape::Flat,
            ..sc.clone()
        };
        let f = flat.widening(v, 1e-3);
        assert!(f.tube_m > 10.0 * w.tube_m, "{f:?} vs {w:?}");
        // all on the tube
        let tube = Scar {
            tube_share: 1.0,
            ..sc
        };
        assert_eq!(tube.widening(v, 1e-3).support_m, 0.0);
    }
}
