//! The corpus of bad studies, `tests/bad_studies/`: each file is a copy of
//! `tests/fixtures/small.yaml` with one defect (or, for the files that are not YAML at all,
//! bytes that are not a study), listed in [`BAD_STUDIES`] with the key path, line and
//! message fragment its error must give. `check`, `run` (and, for a selection, `simulate`
//! and `modes`) must exit with 2 and that message, never panic, print nothing on stdout,
//! write nothing, and answer within a second (asserted at 5 s against a loaded machine;
//! the largest time is printed).

use crate::support::{Out, Scratch, bad_input, close, number_after, ok, small, wearwork};
use std::time::{Duration, Instant};

const BAD_STUDIES_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/bad_studies");

/// The bound asserted on one invocation (the target is 1 s; see the module comment).
const TIME_LIMIT: Duration = Duration::from_secs(5);

fn bad(name: &str) -> String {
    format!("{BAD_STUDIES_DIR}/{name}")
}

struct BadStudy {
    file: &'static str,
    /// Fragment of the key path as printed, with its backticks ("" for a file that has no
    /// key to name: empty, not text, a second document).
    key: &'static str,
    /// 1-based line of the offending text (None: the file has no line to point at).
    line: Option<usize>,
    /// Fragment of the message.
    message: &'static str,
}

const fn b(
    file: &'static str,
    key: &'static str,
    line: Option<usize>,
    message: &'static str,
) -> BadStudy {
    BadStudy {
        file,
        key,
        line,
        message,
    }
}

/// Every file in tests/bad_studies, with where and what its defect is, by category.
/// Line numbers are those of the fixture files (1-based).
const BAD_STUDIES: &[BadStudy] = &[
    // --- drift (wear drift over the planned test)
    b(
        "drift_share_above_one.yaml",
        "`drift.scar.tube_share`",
        Some(32),
        "got 1.5",
    ),
    b(
        "drift_unknown_case.yaml",
        "`drift.cases[0]`",
        Some(32),
        "no case \"c2\"",
    ),
    // --- calibration.joint (a joint design: seeds, points, ranges, values, paper values)
    b(
        "joint_bad_path.yaml",
        "`calibration.joint.unknowns[0].path`",
        Some(34),
        "`drive` has no key `radius`",
    ),
    b(
        "joint_analytic_rig_path.yaml",
        "`calibration.joint.unknowns[0].path`",
        Some(26),
        "the study's analytic model does not read `support`",
    ),
    b(
        "joint_bad_value.yaml",
        "`calibration.joint.unknowns[0].values[1]`",
        Some(34),
        "unknown variant `sticky`",
    ),
    b(
        "joint_inverted_range.yaml",
        "`calibration.joint.unknowns[0].max`",
        Some(34),
        "max 0.02 is not above min 0.04",
    ),
    b(
        "joint_one_point.yaml",
        "`calibration.joint.points`",
        Some(34),
        "1 points (expected 2 to 4096)",
    ),
    b(
        "joint_one_seed.yaml",
        "`calibration.joint.seeds`",
        Some(34),
        "1 seed(s) (expected a list of 2 to 16 different seeds",
    ),
    b(
        "joint_paper_not_listed.yaml",
        "`calibration.joint.unknowns[0].paper`",
        Some(34),
        "coulomb is not one of the values",
    ),
    b(
        "joint_paper_outside.yaml",
        "`calibration.joint.unknowns[0].paper`",
        Some(34),
        "got 0.05 (expected a number from 0.02 to 0.04)",
    ),
    b(
        "joint_range_and_values.yaml",
        "`calibration.joint.unknowns[0].values`",
        Some(34),
        "both a range (`min`, `max`) and `values`",
    ),
    b(
        "joint_seed_twice.yaml",
        "`calibration.joint.seeds[1]`",
        Some(34),
        "seed 1 is listed twice",
    ),
    b(
        "joint_unknown_key.yaml",
        "`calibration.joint.unknowns[0].step`",
        Some(34),
        "unknown field `step`",
    ),
    // --- YAML syntax, tabs, duplicate keys
    b(
        "syntax_unclosed_flow.yaml",
        "`rig.basis.tabulated.modes`",
        Some(9),
        "did not find expected ',' or '}', while parsing a flow mapping that starts at line 8, column 11",
    ),
    b(
        "syntax_unclosed_quote.yaml",
        "`name`",
        Some(32),
        "found unexpected end of stream, while scanning a quoted scalar that starts at line 2, column 7",
    ),
    b(
        "syntax_bad_indent.yaml",
        "`support.kc`",
        Some(12),
        "mapping values are not allowed in this context",
    ),
    b(
        "syntax_dedent.yaml",
        "`support.kc`",
        Some(12),
        "did not find expected key, while parsing a block mapping that starts at line 2, column 1",
    ),
    b(
        "syntax_two_colons.yaml",
        "`friction.mu`",
        Some(15),
        "mapping values are not allowed in this context",
    ),
    b(
        "tab_indent.yaml",
        "`support.kc`",
        Some(12),
        "found a tab character that violates indentation",
    ),
    b(
        "tab_indent_case.yaml",
        "`cases[0].name`",
        Some(29),
        "found a tab character that violates indentation",
    ),
    b(
        "duplicate_key.yaml",
        "`support.gap`",
        Some(13),
        "duplicate key `gap` (first given on line 12)",
    ),
    b(
        "duplicate_key_top.yaml",
        "`name`",
        Some(3),
        "duplicate key `name` (first given on line 2)",
    ),
    b(
        "duplicate_key_in_flow.yaml",
        "`rig.basis.tabulated.modes[0].f_hz`",
        Some(8),
        "duplicate key `f_hz` (first given on line 8)",
    ),
    b(
        "duplicate_random_var.yaml",
        "`cases[0].random.f`",
        Some(32),
        "duplicate key `f` (first given on line 30)",
    ),
    b(
        "multi_document.yaml",
        "",
        Some(32),
        "a second YAML document starts here",
    ),
    // --- empty, not text
    b(
        "empty.yaml",
        "",
        None,
        "the study file is empty (nothing but blanks or comments)",
    ),
    b(
        "comments_only.yaml",
        "",
        None,
        "the study file is empty (nothing but blanks or comments)",
    ),
    b(
        "binary_garbage.yaml",
        "",
        Some(2),
        "not a text file: byte 0x89 is not UTF-8",
    ),
    b("nul_byte.yaml", "", Some(12), "not a text file: a NUL byte"),
    b(
        "control_char.yaml",
        "`friction.mu`",
        Some(15),
        "control character U+0007 is not allowed in a YAML file",
    ),
    b(
        "utf16.yaml",
        "",
        Some(1),
        "not a text file: it starts with a UTF-16 byte-order mark (save the study as UTF-8)",
    ),
    // --- unknown keys at every level
    b(
        "unknown_top_key.yaml",
        "`colour`",
        Some(3),
        "unknown field `colour`",
    ),
    b(
        "unknown_key_rig.yaml",
        "`rig.colour`",
        Some(5),
        "unknown field `colour`",
    ),
    b(
        "unknown_basis.yaml",
        "`rig.basis.tabular`",
        Some(6),
        "unknown variant `tabular`",
    ),
    b(
        "unknown_key_mode.yaml",
        "`rig.basis.tabulated.modes[0].fhz`",
        Some(8),
        "unknown field `fhz`",
    ),
    b(
        "unknown_nested_key.yaml",
        "`support.kcc`",
        Some(11),
        "unknown field `kcc`, expected one of `kc`, `cc`, `gap`, `x`, `y`",
    ),
    b(
        "unknown_key_time.yaml",
        "`time.t_start`",
        Some(27),
        "unknown field `t_start`",
    ),
    b(
        "unknown_key_sampling.yaml",
        "`sampling.n`",
        Some(28),
        "unknown field `n`",
    ),
    b(
        "unknown_key_analysis.yaml",
        "`analysis.kde_points`",
        Some(28),
        "unknown field `kde_points`",
    ),
    b(
        "unknown_key_report.yaml",
        "`report.template`",
        Some(28),
        "unknown field `template`",
    ),
    b(
        "unknown_key_case.yaml",
        "`cases[0].seed`",
        Some(29),
        "unknown field `seed`",
    ),
    b(
        "unknown_key_bounds.yaml",
        "`cases[0].random.f.uniform.mean`",
        Some(30),
        "unknown field `mean`",
    ),
    b(
        "unknown_random_var.yaml",
        "`cases[0].random.zeta`",
        Some(32),
        "unknown random variable `zeta`: the study has no key `zeta`",
    ),
    b(
        "unknown_distribution.yaml",
        "`cases[0].random.g.weibull`",
        Some(31),
        "unknown variant `weibull`",
    ),
    b(
        "unknown_friction_model.yaml",
        "`friction.model`",
        Some(14),
        "unknown variant `viscous`",
    ),
    b(
        "unknown_design.yaml",
        "`sampling.design`",
        Some(28),
        "unknown variant `montecarlo`",
    ),
    // refused while the text is scanned, at the alias that takes the expansion past
    // 16 MiB (before, serde stopped at the unknown key `anchors` by chance)
    b(
        "alias_bomb.yaml",
        "`anchors[6][0]`",
        Some(10),
        "alias `*a5` expands the study to",
    ),
    b(
        "unknown_key_reference.yaml",
        "`reference.figures.histogram`",
        Some(27),
        "unknown field `histogram`",
    ),
    // --- wrong types
    b(
        "wrong_type_gap.yaml",
        "`support.gap`",
        Some(12),
        "invalid type: string \"wide\"",
    ),
    b(
        "wrong_type_mu_bool.yaml",
        "`friction.mu`",
        Some(15),
        "invalid type: boolean `true`",
    ),
    b(
        "wrong_type_name_list.yaml",
        "`name`",
        Some(2),
        "invalid type: a list (sequence) (expected text)",
    ),
    b(
        "wrong_type_modes.yaml",
        "`rig.basis.tabulated.modes`",
        Some(7),
        "invalid type: integer `2`",
    ),
    b(
        "wrong_type_cases.yaml",
        "`cases`",
        Some(27),
        "invalid type: string \"c1\"",
    ),
    b(
        "wrong_type_samples.yaml",
        "`sampling.samples`",
        Some(28),
        "invalid type: string \"many\" (expected a whole number (0 or more))",
    ),
    b(
        "wrong_type_samples_float.yaml",
        "`sampling.samples`",
        Some(28),
        "invalid type: floating point `1e12`",
    ),
    b(
        "negative_samples.yaml",
        "`sampling.samples`",
        Some(28),
        "invalid type: integer `-5`",
    ),
    b(
        "huge_seed.yaml",
        "`sampling.seed`",
        Some(28),
        "invalid type: integer `123456789012345678901234567890` as u128",
    ),
    b(
        "deep_nesting.yaml",
        "`description`",
        Some(3),
        "nested too deeply",
    ),
    b(
        "deep_block_nesting.yaml",
        "`description.k.k.k",
        Some(35),
        "nested too deeply",
    ),
    b(
        "wrong_type_reference_modes.yaml",
        "`reference.modal_table.modes`",
        Some(29),
        "invalid type: integer `3`",
    ),
    // --- an offset outside the clearance is blamed on the larger of x and y
    b(
        "offset_y_outside.yaml",
        "`support.y`",
        Some(13),
        "is not inside the radial clearance g/2",
    ),
    // --- the verdict's own settings
    b(
        "verdict_flip.yaml",
        "`analysis.verdict.max_flip_share`",
        Some(34),
        "must be a fraction in [0, 1], got 1.5",
    ),
    b(
        "verdict_min.yaml",
        "`analysis.verdict.min_samples`",
        Some(34),
        "must be at least 1",
    ),
    // --- wrong types of sections and enums: what was expected, with its keys or variants
    b(
        "struct_got_sequence.yaml",
        "`rig.basis.tabulated`",
        Some(7),
        "invalid type: a list (sequence) (expected a mapping with the keys `modes` (required))",
    ),
    b(
        "struct_got_scalar.yaml",
        "`support`",
        Some(10),
        "invalid type: integer `5` (expected a mapping with the keys `kc` (required), `cc`, `gap` (required), `x`, `y`, `shape`, `angle_deg`, `lands`)",
    ),
    b(
        "enum_got_sequence.yaml",
        "`friction.model`",
        Some(14),
        "invalid type: a list (sequence) (expected one of `stick_slip`, `regularized`)",
    ),
    b(
        "distribution_got_number.yaml",
        "`cases[0].random.f`",
        Some(30),
        "invalid type: floating point `15.9` (expected a mapping with one key, one of `uniform: {min, max}`, `normal: {mean, sd}`, `truncated_normal: {mean, sd, min, max}`, `lognormal: {mu, sigma}`, `triangular: {min, mode, max}`, `discrete: {values}`, `fixed: a number`)",
    ),
    b(
        "variant_without_settings.yaml",
        "`rig.basis`",
        Some(5),
        "`tabulated` is written alone, without its settings (expected a mapping with one key, one of `tabulated: {modes}`, `beam: {model, n_modes, xi; optional measured, fit}`, `hybrid: {model, measured; optional fit}`)",
    ),
    b(
        "two_variants.yaml",
        "`rig.basis`",
        Some(6),
        "a mapping with several keys where one variant is chosen (expected a mapping with one key, one of `tabulated: {modes}`, `beam: {model, n_modes, xi; optional measured, fit}`, `hybrid: {model, measured; optional fit}`: exactly one of them)",
    ),
    b(
        "list_got_mapping.yaml",
        "`cases`",
        Some(28),
        "invalid type: a mapping (expected a list (one `- ` entry per item), each a mapping with the keys `name` (required), `description`, `names`, `set`, `random`, `measured`)",
    ),
    b(
        "unknown_normalisation.yaml",
        "`rig.normalisation`",
        Some(4),
        "unknown variant `contacts`, expected one of `contact`, `unit_mass`, `max_abs`, `as_given`",
    ),
    // --- missing required keys
    b(
        "missing_drive_r.yaml",
        "`drive.r`",
        Some(16),
        "missing field `r`",
    ),
    b(
        "missing_time.yaml",
        "`time`",
        Some(2),
        "missing field `time`",
    ),
    b(
        "missing_cases.yaml",
        "`cases`",
        Some(2),
        "missing field `cases`",
    ),
    b(
        "missing_mode_f_hz.yaml",
        "`rig.basis.tabulated.modes[0].f_hz`",
        Some(8),
        "missing field `f_hz`",
    ),
    b(
        "missing_case_name.yaml",
        "`cases[0].name`",
        Some(28),
        "missing field `name`",
    ),
    b(
        "missing_bound_max.yaml",
        "`cases[0].random.f.uniform.max`",
        Some(30),
        "missing field `max`",
    ),
    b(
        "no_cases.yaml",
        "`cases`",
        Some(27),
        "the study has no case",
    ),
    // --- zero, negative, NaN, infinite
    b(
        "negative_gap.yaml",
        "`support.gap`",
        Some(12),
        "must be a positive number, got -0.000925",
    ),
    b(
        "negative_kc.yaml",
        "`support.kc`",
        Some(11),
        "must be a positive number, got -2400000",
    ),
    b(
        "negative_mu.yaml",
        "`friction.mu`",
        Some(15),
        "must be zero or positive, got -0.2",
    ),
    b(
        "zero_modal_mass.yaml",
        "`rig.basis.tabulated.modes[1].m_kg`",
        Some(9),
        "must be a positive number, got 0",
    ),
    b(
        "zero_dt.yaml",
        "`time.dt`",
        Some(24),
        "must be a positive number, got 0",
    ),
    b(
        "zero_drive_frequency.yaml",
        "`drive.f_hz`",
        Some(22),
        "must be a positive number, got 0",
    ),
    b(
        "zero_samples.yaml",
        "`sampling.samples`",
        Some(28),
        "0 samples per case is outside 1 to 10000000",
    ),
    b(
        "xi_too_large.yaml",
        "`rig.basis.tabulated.modes[0].xi`",
        Some(8),
        "damping ratio must be in [0, 1), got 1.2",
    ),
    b(
        "nan_mu.yaml",
        "`friction.mu`",
        Some(15),
        "must be zero or positive, got NaN",
    ),
    b(
        "nan_bound.yaml",
        "`cases[0].random.g.uniform.min`",
        Some(31),
        "must be a finite number, got NaN",
    ),
    b(
        "inf_kc.yaml",
        "`support.kc`",
        Some(11),
        "must be a positive number, got inf",
    ),
    b(
        "inf_t_end.yaml",
        "`time.t_end`",
        Some(25),
        "must be a positive number, got inf",
    ),
    b(
        "neg_inf_beta.yaml",
        "`drive.beta_deg`",
        Some(21),
        "must be an angle from −360 to 360 degrees, got -inf",
    ),
    b(
        "normal_negative_sd.yaml",
        "`cases[0].random.f.normal.sd`",
        Some(30),
        "must be a positive number, got -0.1",
    ),
    b(
        "k_inconsistent.yaml",
        "`rig.basis.tabulated.modes[0].k_n_per_m`",
        Some(8),
        "k = 4.2000e3 N/m disagrees with m (2π f)² = 4.0372e3 N/m by 4.0 %",
    ),
    b(
        "fit_unit_mass_table.yaml",
        "`rig.basis.hybrid.fit.normalisations[1]`",
        Some(6),
        "is `unit_mass`, under which every modal mass is 1 kg, but measured[0].m_kg is not 1 kg",
    ),
    b(
        "phi_contact_half.yaml",
        "`rig.basis.tabulated.modes[1].phi_contact`",
        Some(9),
        "is 0.5 but the normalisation is `contact`",
    ),
    b(
        "reference_mode_negative.yaml",
        "`reference.modal_table.modes[0].f_hz`",
        Some(28),
        "must be a positive number, got -5",
    ),
    b(
        "reference_source_empty.yaml",
        "`reference.source`",
        Some(27),
        "is empty",
    ),
    // --- inverted bounds, distributions
    b(
        "inverted_bounds.yaml",
        "`cases[0].random.f.uniform.max`",
        Some(30),
        "the bounds are inverted or empty: min = 16.15 ≥ max = 15.65",
    ),
    b(
        "equal_bounds.yaml",
        "`cases[0].random.f.uniform.max`",
        Some(30),
        "the bounds are inverted or empty: min = 15.9 ≥ max = 15.9",
    ),
    b(
        "truncnorm_inverted.yaml",
        "`cases[0].random.g.truncated_normal.max`",
        Some(31),
        "the bounds are inverted or empty: min = 0.001 ≥ max = 0.00085",
    ),
    b(
        "triangular_mode_outside.yaml",
        "`cases[0].random.f.triangular.mode`",
        Some(30),
        "mode 17 is outside [15.65, 16.15]",
    ),
    b(
        "gap_min_negative.yaml",
        "`cases[0].random.g.uniform.min`",
        Some(31),
        "case `c1`: with g = -0.0001 (uniform.min of its range): `support.gap`",
    ),
    // --- cases and their overrides
    b(
        "duplicate_case_names.yaml",
        "`cases[1].name`",
        Some(32),
        "case name `c1` is already used by cases[0]",
    ),
    b(
        "bad_set_path.yaml",
        "`cases[0].set.drive.mass1`",
        Some(30),
        "cannot override: `drive` has no key `mass1`",
    ),
    b(
        "set_section.yaml",
        "`cases[0].set.drive`",
        Some(30),
        "cannot override: `drive` is a section, not a single value",
    ),
    b(
        "set_wrong_type.yaml",
        "`cases[0].set.drive.m1`",
        Some(30),
        "cannot override: `drive.m1` takes a number, not `heavy`",
    ),
    b(
        "set_cases.yaml",
        "`cases[0].set.cases.name`",
        Some(30),
        "a case cannot override the cases",
    ),
    b(
        "set_unknown_design.yaml",
        "`cases[0].set.sampling.design`",
        Some(30),
        "unknown variant `quasi`",
    ),
    b(
        "set_negative_kc.yaml",
        "`cases[0].set.support.kc`",
        Some(30),
        "case `c1`: must be a positive number, got -2400000",
    ),
    b(
        "set_and_random.yaml",
        "`cases[0].set.support.gap`",
        Some(30),
        "`support.gap` is set here and also drawn by random variable `g`",
    ),
    b(
        "random_var_twice.yaml",
        "`cases[0].random.drive.f_hz`",
        Some(32),
        "`drive.f_hz` is already drawn by random variable `f`",
    ),
    // --- time step and averaging window
    // --- time.dt: auto (the pilot that chooses the step)
    b(
        "dt_auto_samples_one.yaml",
        "`time.dt_auto.samples`",
        Some(25),
        "1 pilot samples per case",
    ),
    b(
        "dt_auto_dt0_negative.yaml",
        "`time.dt_auto.dt0`",
        Some(25),
        "must be a positive number, got -1e-5",
    ),
    b(
        "dt_auto_dt0_zero.yaml",
        "`time.dt_auto.dt0`",
        Some(25),
        "must be a positive number, got 0",
    ),
    b(
        "dt_auto_dt0_above_limit.yaml",
        "`time.dt_auto.dt0`",
        Some(25),
        "the smallest candidate step 2.000e-4 s is above 0.5 of the stability limit 3.072e-4 s",
    ),
    b(
        "dt_auto_share_zero.yaml",
        "`time.dt_auto.max_share_of_limit`",
        Some(25),
        "got 0",
    ),
    b(
        "dt_auto_tolerance_negative.yaml",
        "`time.dt_auto.tolerance_pct`",
        Some(25),
        "must be zero or positive, got -1",
    ),
    b(
        "dt_auto_without_auto.yaml",
        "`time.dt_auto`",
        Some(25),
        "the pilot's settings of an automatic time step, but `time.dt` is a number",
    ),
    b(
        "dt_auto_unknown_key.yaml",
        "`time.dt_auto.sample`",
        Some(25),
        "unknown field `sample`",
    ),
    b(
        "dt_not_a_number.yaml",
        "`time.dt`",
        Some(24),
        "string \"fast\"",
    ),
    b(
        "dt_unstable.yaml",
        "`time.dt`",
        Some(24),
        "dt = 1.000e-3 s is above the stability limit",
    ),
    b(
        "dt_unstable_via_set.yaml",
        "`cases[0].set.time.dt`",
        Some(30),
        "case `c1`: dt = 1.000e-3 s is above the stability limit 3.072e-4 s",
    ),
    b(
        "kc_range_unstable.yaml",
        "`cases[0].random.support.kc.uniform.max`",
        Some(32),
        "with support.kc = 2000000000 (uniform.max of its range): `time.dt` dt = 3.000e-5 s is above the stability limit",
    ),
    b(
        "t_avg_after_end.yaml",
        "`time.t_avg`",
        Some(26),
        "the averaging window starts at 2 s, not before the end t_end = 2 s",
    ),
    b(
        "t_avg_negative.yaml",
        "`time.t_avg`",
        Some(26),
        "must be zero or positive, got -1",
    ),
    // --- absurd sizes
    b(
        "samples_1e12.yaml",
        "`sampling.samples`",
        Some(28),
        "1000000000000 samples per case is outside 1 to 10000000",
    ),
    b(
        "set_samples_1e12.yaml",
        "`cases[0].set.sampling.samples`",
        Some(30),
        "case `c1`: 1000000000000 samples per case is outside 1 to 10000000",
    ),
    b(
        "t_end_year.yaml",
        "`time.t_end`",
        Some(25),
        "t_end / dt = 1.052e12 steps per sample is beyond the limit of 1e9",
    ),
    // --- paths that escape their folder
    b(
        "name_escapes.yaml",
        "`name`",
        Some(2),
        "`../../etc` cannot be used as a folder name",
    ),
    b(
        "case_name_escapes.yaml",
        "`cases[0].name`",
        Some(28),
        "`../c1` cannot be used as a folder name",
    ),
    // --- a case name that is one of wearwork's own names in a run folder (issue 28)
    b(
        "case_name_templates.yaml",
        "`cases[0].name`",
        Some(28),
        "`templates` is the name of wearwork's own `templates` in a run folder",
    ),
    b(
        "case_name_drift.yaml",
        "`cases[0].name`",
        Some(28),
        "`Drift` is the name of wearwork's own `drift` in a run folder",
    ),
    // --- an angle is finite and at most one turn either way (issue 28)
    b(
        "beta_huge.yaml",
        "`drive.beta_deg`",
        Some(21),
        "must be an angle from −360 to 360 degrees, got 1e300",
    ),
    // --- an unknown top-level key is named as written, not a value inside it (issue 28)
    b(
        "unknown_top_key_list.yaml",
        "`a`:",
        Some(32),
        "unknown field `a`, expected one of",
    ),
    b(
        "templates_parent.yaml",
        "`report.templates`",
        Some(28),
        "`../templates` is not a folder inside the study's own folder",
    ),
    b(
        "templates_missing.yaml",
        "`report.templates`",
        Some(28),
        "`no_such_templates`: cannot open",
    ),
    b(
        "templates_without_report.yaml",
        "`report.templates`",
        Some(28),
        "`.` holds no report.html",
    ),
    b(
        "plausibility_unknown_name.yaml",
        "`plausibility.silence[0]`",
        Some(33),
        "no plausibility warning is named `gap_above_1mm` (expected one of gap_above_10mm, radius_above_0.2m,",
    ),
    b(
        "templates_absolute.yaml",
        "`report.templates`",
        Some(28),
        "`/etc` is not a folder inside the study's own folder",
    ),
    // --- the signoff block (a controlled document's title block)
    b(
        "signoff_unknown_key.yaml",
        "`signoff.approver`",
        Some(27),
        "unknown field `approver`",
    ),
    b(
        "signoff_history_not_last.yaml",
        "`signoff.history[0].revision`",
        Some(27),
        "the last revision of the history is `A`, but the document is revision `B`",
    ),
    b(
        "signoff_same_person.yaml",
        "`signoff.roles[1].name`",
        Some(27),
        "one person does not sign two roles",
    ),
    b(
        "signoff_bad_date.yaml",
        "`signoff.history[0].date`",
        Some(27),
        "`02/11/2026` is not a date",
    ),
    b(
        "signoff_no_roles.yaml",
        "`signoff.roles`",
        Some(27),
        "declares no role",
    ),
    b(
        "signoff_bad_paper.yaml",
        "`signoff.paper`",
        Some(27),
        "unknown variant `a5`, expected `a4` or `letter`",
    ),
];

/// Problems with one bad study's diagnostics (empty: as expected).
fn bad_study_problems(case: &BadStudy, o: &Out, command: &str) -> Vec<String> {
    let file = bad(case.file);
    let mut p = Vec::new();
    let who = format!("{command} {}", case.file);
    if o.code != Some(2) {
        p.push(format!("{who}: exit code {:?}, expected 2", o.code));
    }
    if o.stderr.contains("panicked") {
        p.push(format!("{who}: panicked"));
    }
    if !o.stdout.is_empty() {
        p.push(format!("{who}: printed on stdout: {}", o.stdout));
    }
    let located = match case.line {
        Some(l) => format!("error: {file}:{l}:"),
        None => format!("error: {file}: "),
    };
    if !o.stderr.starts_with(&located) {
        p.push(format!("{who}: stderr does not start with `{located}`"));
    }
    if !o.stderr.contains(case.key) {
        p.push(format!("{who}: stderr lacks the key path {}", case.key));
    }
    if !o.stderr.contains(case.message) {
        p.push(format!("{who}: stderr lacks `{}`", case.message));
    }
    if !p.is_empty() {
        p.push(format!("  stderr was: {}", o.stderr.trim_end()));
    }
    p
}

/// Run the binary and time it.
fn timed(args: &[&str]) -> (Out, Duration) {
    let t0 = Instant::now();
    let o = wearwork(args);
    (o, t0.elapsed())
}

/// The slowest invocation so far, and a problem if it took longer than [`TIME_LIMIT`].
fn note_time(
    slowest: &mut (Duration, String),
    problems: &mut Vec<String>,
    what: String,
    t: Duration,
) {
    if t > TIME_LIMIT {
        problems.push(format!("{what}: took {t:?}"));
    }
    if t > slowest.0 {
        *slowest = (t, what);
    }
}

#[test]
fn bad_studies_table_covers_the_folder() {
    let mut on_disk: Vec<String> = std::fs::read_dir(BAD_STUDIES_DIR)
        .expect("tests/bad_studies")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    on_disk.sort();
    let mut in_table: Vec<String> = BAD_STUDIES.iter().map(|c| c.file.to_string()).collect();
    in_table.sort();
    assert_eq!(on_disk, in_table);
    assert!(in_table.len() >= 45, "{} bad studies", in_table.len());
}

#[test]
fn bad_studies_fail_check_with_location() {
    let mut problems = Vec::new();
    let mut slowest = (Duration::ZERO, String::new());
    for case in BAD_STUDIES {
        let (o, t) = timed(&["check", &bad(case.file)]);
        problems.extend(bad_study_problems(case, &o, "check"));
        note_time(
            &mut slowest,
            &mut problems,
            format!("check {}", case.file),
            t,
        );
    }
    eprintln!(
        "{} bad studies: slowest check {:?} ({})",
        BAD_STUDIES.len(),
        slowest.0,
        slowest.1
    );
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

/// `run` gives the same error as `check`, before it creates the output folder.
#[test]
fn bad_studies_fail_run_and_write_nothing() {
    let t = Scratch::new("bad_studies_run");
    let mut problems = Vec::new();
    let mut slowest = (Duration::ZERO, String::new());
    for case in BAD_STUDIES {
        let out = t.path().join(case.file.trim_end_matches(".yaml"));
        let out_s = out.display().to_string();
        let (o, time) = timed(&["run", &bad(case.file), "--out", &out_s, "--threads", "1"]);
        problems.extend(bad_study_problems(case, &o, "run"));
        note_time(
            &mut slowest,
            &mut problems,
            format!("run {}", case.file),
            time,
        );
        if out.exists() {
            problems.push(format!("run {}: created {out_s}", case.file));
        }
    }
    eprintln!(
        "{} bad studies: slowest run {:?} ({})",
        BAD_STUDIES.len(),
        slowest.0,
        slowest.1
    );
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

#[test]
fn bad_studies_fail_simulate_and_modes_too() {
    let names = [
        "unknown_nested_key.yaml",
        "empty.yaml",
        "binary_garbage.yaml",
        "syntax_unclosed_flow.yaml",
        "missing_drive_r.yaml",
        "negative_gap.yaml",
        "nan_mu.yaml",
        "dt_unstable.yaml",
        "bad_set_path.yaml",
        "set_and_random.yaml",
        "gap_min_negative.yaml",
        "phi_contact_half.yaml",
        "t_end_year.yaml",
    ];
    let mut problems = Vec::new();
    for name in names {
        let case = BAD_STUDIES.iter().find(|c| c.file == name).unwrap();
        let o = wearwork(&["simulate", &bad(name), "--case", "c1"]);
        problems.extend(bad_study_problems(case, &o, "simulate"));
        let o = wearwork(&["modes", &bad(name)]);
        problems.extend(bad_study_problems(case, &o, "modes"));
    }
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

#[test]
fn unstable_dt_message_gives_the_limit() {
    let o = bad_input(&["check", &bad("dt_unstable.yaml")]);
    let limit = number_after(&o.stderr, "stability limit ")
        .unwrap_or_else(|| panic!("no number after `stability limit`: {}", o.describe()));
    assert!(o.stderr.contains("dt = 1.000e-3 s"), "{}", o.describe());
    // the same limit as `check` prints for the valid study (dt does not enter it)
    let valid = ok(&["check", &small()]);
    let printed = number_after(&valid.stdout, "stability limit ").unwrap();
    assert!(
        limit < 1.0e-3 && close(limit, printed, 0.01 * printed),
        "limit {limit} in the error, {printed} from check"
    );
}

/// Every bad study except the ones that are not text is one defect away from small.yaml:
/// the fixture is right, and the error really comes from that defect.
#[test]
fn bad_studies_are_small_yaml_with_one_defect() {
    let good = std::fs::read_to_string(small()).unwrap();
    let good: Vec<&str> = good.lines().skip(1).collect(); // line 1 is the comment
    let whole_files = [
        "empty.yaml",
        "comments_only.yaml",
        "binary_garbage.yaml",
        "utf16.yaml",
        "deep_nesting.yaml",
        "deep_block_nesting.yaml",
        "alias_bomb.yaml",
        // an analytic model's study (small.yaml is a rig's): its one defect is the joint path
        "joint_analytic_rig_path.yaml",
    ];
    for case in BAD_STUDIES
        .iter()
        .filter(|c| !whole_files.contains(&c.file))
    {
        let bytes = std::fs::read(bad(case.file)).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        let lines: Vec<&str> = text.lines().skip(1).collect();
        // an edit: lines replaced, inserted or removed in one place
        let same_head = good.iter().zip(&lines).take_while(|(a, b)| a == b).count();
        let same_tail = good
            .iter()
            .rev()
            .zip(lines.iter().rev())
            .take_while(|(a, b)| a == b)
            .count();
        let changed_good = good.len().saturating_sub(same_head + same_tail);
        let changed_bad = lines.len().saturating_sub(same_head + same_tail);
        assert!(
            changed_good <= 5 && changed_bad <= 3 && changed_good + changed_bad > 0,
            "{}: {changed_good} lines of small.yaml changed into {changed_bad} (one defect each)",
            case.file
        );
    }
}

/// A study file larger than the limit is refused before it is read whole.
#[test]
fn huge_study_file_is_refused() {
    let t = Scratch::new("huge_study_file");
    let path = t.path().join("huge.yaml");
    let mut text = std::fs::read_to_string(small()).unwrap();
    let comment = format!("# {}\n", "x".repeat(1000));
    while (text.len() as u64) <= wearwork::study::MAX_STUDY_BYTES {
        text.push_str(&comment);
    }
    std::fs::write(&path, &text).unwrap();
    let p = path.display().to_string();
    let (o, time) = timed(&["check", &p]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr.contains("larger than 16 MiB") && o.stderr.contains(&p),
        "{}",
        o.describe()
    );
    assert!(time < TIME_LIMIT, "{time:?}");
    // just under the limit, the same text is a valid study
    text.truncate(wearwork::study::MAX_STUDY_BYTES as usize - comment.len());
    let end = text.rfind('\n').unwrap() + 1;
    text.truncate(end);
    std::fs::write(&path, &text).unwrap();
    ok(&["check", &p]);
}
