//! A case's test planning on the page: the measured test against the predicted
//! distribution of W̄, and the wear forecast.

use super::*;
use crate::analysis::planning::{MeasuredPosition, WearPlan};

/// The measured test against the predicted distribution, in words.
pub(super) fn measured_text(p: &MeasuredPosition) -> String {
    let unc = p
        .uncertainty_mw
        .map(|u| format!(" ± {}", g(u)))
        .unwrap_or_default();
    let range = p
        .percentile_range
        .map(|(a, b)| format!(" (percentiles {:.1}–{:.1} % within its uncertainty)", a, b))
        .unwrap_or_default();
    format!(
        "The measured test, W̄ = {}{unc} mW{}, is at the {:.1} % percentile of the predicted distribution{range}; it is {} the predicted range [{}, {}] mW{}.",
        g(p.wbar_mw),
        if p.note.is_empty() {
            String::new()
        } else {
            format!(" ({})", p.note)
        },
        p.percentile,
        if p.inside_range { "inside" } else { "outside" },
        g(p.predicted_min_mw),
        g(p.predicted_max_mw),
        if p.inside_90 {
            " and inside its central 90 %"
        } else {
            ", outside its central 90 %"
        }
    )
}

/// The wear forecast's part of a case: its sentence, table and figure (the volumes'
/// histogram and KDE, computed by the runner, with the 5/50/95 % quantiles marked).
pub(super) fn wear_view(w: &WearPlan, rows: crate::analysis::verdict::Rows) -> WearView {
    let row = rows.word(1);
    let f = &w.forecast;
    let marks = vec![
        figures::Mark {
            label: "5 %".into(),
            x: f.v05_mm3,
        },
        figures::Mark {
            label: "50 %".into(),
            x: f.v50_mm3,
        },
        figures::Mark {
            label: "95 %".into(),
            x: f.v95_mm3,
        },
    ];
    WearView {
        text: format!(
            "Predicted volume loss V = k · W̄ · t of a {} h test with k = {} Pa⁻¹ (m³/J): 5 % {} mm³, median {} mm³, 95 % {} mm³ (mean {} mm³). Each {row}'s W̄ is multiplied by the test duration and by a wear coefficient{}.",
            g(f.duration_h),
            f.k,
            g(f.v05_mm3),
            g(f.v50_mm3),
            g(f.v95_mm3),
            g(f.mean_mm3),
            if w.k_drawn {
                " drawn independently from its distribution"
            } else {
                ""
            }
        ),
        rows: vec![
            ("test duration".into(), format!("{} h", g(f.duration_h))),
            ("wear coefficient k".into(), format!("{} Pa⁻¹", f.k)),
            ("V, 5 % quantile".into(), format!("{} mm³", g(f.v05_mm3))),
            ("V, median".into(), format!("{} mm³", g(f.v50_mm3))),
            ("V, 95 % quantile".into(), format!("{} mm³", g(f.v95_mm3))),
        ],
        svg: figures::pdf_figure_with(
            &figures::PdfData {
                edges: &w.histogram.edges,
                density: &w.histogram.density,
                grid: &w.kde.grid,
                kde: &w.kde.density,
                samples: &f.volumes_mm3,
                rug: &format!("{} (one tick each)", rows.word(2)),
            },
            &marks,
            "quantiles of V",
            "volume loss V (mm³)",
        ),
    }
}
