//! `wearwork init`: write a commented starting study for one kind of modal basis. The
//! study is assembled from the text files under `src/app/init/` (a header, the `rig:`
//! section of the basis, the rest of the study), so that each comment is written once.
//! Its numbers are an example rig's; the comments say what each key is, its unit, what to
//! measure, and mark with ASSUMPTION what the laboratory must decide. The study written
//! passes `wearwork check`, runs, and its nominal sample touches the support (tested for
//! every basis).

use super::AppError;
use super::args::{InitArgs, InitBasis, InitDrive, InitSupport};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const HEAD: &str = include_str!("init/head.yaml");
const BODY: &str = include_str!("init/body.yaml");
const BEAM_MODEL: &str = include_str!("init/beam_model.yaml");
const RIG_TABULATED: &str = include_str!("init/rig_tabulated.yaml");
const RIG_BEAM: &str = include_str!("init/rig_beam.yaml");
const RIG_HYBRID: &str = include_str!("init/rig_hybrid.yaml");
const SUPPORT_FLAT_BARS: &str = include_str!("init/support_flat_bars.yaml");
const SUPPORT_LANDS: &str = include_str!("init/support_lands.yaml");
const SUPPORTS_TWO: &str = include_str!("init/supports_two.yaml");
const DRIVE_HARMONIC: &str = include_str!("init/drive_harmonic.yaml");
const DRIVE_RANDOM: &str = include_str!("init/drive_random.yaml");
const DRIVE_MEASURED: &str = include_str!("init/drive_measured.yaml");

/// The example force record `init --drive measured` writes beside the study.
pub const RECORD_FILE: &str = "drive_force.csv";

/// Rows per period of the example record.
const RECORD_ROWS: usize = 200;

/// The example beam's first six modes at 0.2 m from the clamp (the guide of `--support
/// two`), contact-normalised: `wearwork modes` of studies/two_supports.yaml, whose beam is
/// the examples' (rounded as the tabulated `phi_drive` are).
const GUIDE_PHI: [&str; 6] = ["0.317", "0.643", "1.358", "-0.935", "-0.0431", "-3.761"];

/// The file `init` writes without `--out`.
pub const DEFAULT_FILE: &str = "study.yaml";

/// The starting study for a basis and a support, as text.
pub fn template_with(basis: InitBasis, support: InitSupport) -> String {
    let text = template(basis);
    match support {
        InitSupport::Ring => text,
        InitSupport::FlatBars => {
            text.replacen("support:\n", &format!("support:\n{SUPPORT_FLAT_BARS}"), 1)
        }
        InitSupport::Lands => text.replacen("support:\n", &format!("support:\n{SUPPORT_LANDS}"), 1),
        InitSupport::Two => two_supports(&text, basis),
    }
}

/// `--drive harmonic`: the generator's `drive:` block replaced by a prescribed force at
/// the same frequency (on a beam or hybrid basis placed by `at` on the tube), and the
/// generator's angle `beta` no longer drawn; `--drive random`: by a random force (placed
/// likewise), its x rms drawn instead of the frequency; `--drive measured`: by the replay
/// of [`RECORD_FILE`] (placed likewise; [`example_record`] writes it), its scale drawn
/// instead of the frequency.
pub fn with_drive(text: String, basis: InitBasis, drive: InitDrive) -> String {
    const GENERATOR_ASSUMPTION: &str = "  - what: gyration radius r of the eccentric masses\n    value: 30 mm\n    why: replace with the value from the exciter's drawing.\n";
    if drive == InitDrive::Eccentric {
        return text;
    }
    let (start, end) = match (text.find("\ndrive:\n"), text.find("\ntime:\n")) {
        (Some(a), Some(b)) => (a + 1, b),
        _ => return text,
    };
    let f = drive_f(&text[start..end]).unwrap_or("15.9").to_string();
    let at = if basis == InitBasis::Tabulated {
        String::new()
    } else {
        "  # ASSUMPTION: where the shaker's stinger acts, m from the clamp.\n  at: 0.500\n"
            .to_string()
    };
    let block = match drive {
        InitDrive::Random => DRIVE_RANDOM.replace("{{DRIVE_AT}}\n", &at),
        InitDrive::Measured => DRIVE_MEASURED
            .replace("{{F_HZ}}", &f)
            .replace("{{RECORD}}", RECORD_FILE)
            .replace("{{DRIVE_AT}}\n", &at),
        _ => DRIVE_HARMONIC
            .replace("{{F_HZ}}", &f)
            .replace("{{DRIVE_AT}}\n", &at),
    };
    let out = format!("{}{block}{}", &text[..start], &text[end..]);
    // the assumption about the generator's gyration radius becomes one about this drive
    let assumed = match drive {
        InitDrive::Random => {
            "  - what: the random force's spectrum\n    value: flat from 4 to 40 Hz, 2 N rms per direction, x and y independent\n    why: replace with the spectrum of the shaker's controller or one measured on your rig.\n"
        }
        InitDrive::Measured => {
            "  - what: the measured force record\n    value: the EXAMPLE record init wrote (one period of an elliptic force)\n    why: replace the file with the force measured on your rig.\n"
        }
        _ => {
            "  - what: the shaker's force amplitudes and phases\n    value: F_x 4 N at 0°, F_y 2 N at 90°\n    why: replace with what the shaker's controller holds on your rig.\n"
        }
    };
    let out = out.replacen(GENERATOR_ASSUMPTION, assumed, 1);
    out.lines()
        .filter(|l| !l.trim_start().starts_with("beta: {uniform"))
        .map(|l| match l.trim_start().strip_prefix("f:    {uniform") {
            // a random force has no frequency: its x rms is drawn instead
            Some(_) if drive == InitDrive::Random => {
                "      drive.random.x.rms_n: {uniform: {min: 1.5, max: 2.5}}\n".to_string()
            }
            // a record has its own frequency: its scale is drawn instead
            Some(_) if drive == InitDrive::Measured => {
                "      drive.measured.scale: {uniform: {min: 0.8, max: 1.2}}\n".to_string()
            }
            _ => format!("{l}\n"),
        })
        .collect()
}

/// The example record of `init --drive measured` at drive frequency `f_hz`: one period of
/// F_x = 4 cos(2π f t), F_y = 2 sin(2π f t) (N), [`RECORD_ROWS`] rows, the last one
/// interval before the period (the replay's default period is then exactly 1/f).
pub fn example_record(f_hz: f64) -> String {
    let mut o = format!(
        "# EXAMPLE force record written by `wearwork init --drive measured`: one period of an\n\
         # elliptic force at {f_hz} Hz (F_x = 4 cos 2πft, F_y = 2 sin 2πft). Replace it with the\n\
         # force measured on your rig: t in s, forces in N, times increasing.\n\
         t_s,fx_n,fy_n\n"
    );
    let dt = 1.0 / (f_hz * RECORD_ROWS as f64);
    for i in 0..RECORD_ROWS {
        let t = i as f64 * dt;
        let th = std::f64::consts::TAU * i as f64 / RECORD_ROWS as f64;
        o.push_str(&format!(
            "{t:.9e},{:.9e},{:.9e}\n",
            4.0 * th.cos(),
            2.0 * th.sin()
        ));
    }
    o
}

/// The `f_hz:` of a `drive:` block's text.
fn drive_f(block: &str) -> Option<&str> {
    block.lines().find_map(|l| l.trim().strip_prefix("f_hz: "))
}

/// The drive frequency (Hz) of a starting study's `drive:` block (15.9 without one).
fn drive_frequency(text: &str) -> f64 {
    let block = text
        .split_once("\ndrive:\n")
        .and_then(|(_, r)| r.split_once("\ntime:\n"))
        .map_or("", |(b, _)| b);
    drive_f(block)
        .and_then(|f| f.trim().parse().ok())
        .unwrap_or(15.9)
}

/// `--support two`: the one `support:` block replaced by a guide and the wear specimen;
/// a beam or hybrid basis places them (`at`), a tabulated one gives each mode's shape at
/// the guide (`phi_at`).
fn two_supports(text: &str, basis: InitBasis) -> String {
    let (start, end) = match (text.find("\nsupport:\n"), text.find("\nfriction:\n")) {
        (Some(a), Some(b)) => (a + 1, b),
        _ => return text.to_string(),
    };
    let tabulated = matches!(basis, InitBasis::Tabulated);
    let (guide_at, specimen_at) = if tabulated {
        (String::new(), String::new())
    } else {
        (
            "    at: 0.200\n".to_string(),
            "    # at the beam's contact_at (m from the clamp)\n    at: 0.404\n".to_string(),
        )
    };
    let block = SUPPORTS_TWO
        .replace("{{GUIDE_AT}}", &guide_at)
        .replace("{{SPECIMEN_AT}}", &specimen_at);
    let mut out = format!("{}{block}\n{}", &text[..start], &text[end + 1..]);
    if tabulated {
        // each mode's shape at the guide, after its phi_drive
        let mut lines: Vec<String> = Vec::new();
        let mut n = 0;
        for line in out.lines() {
            if line.trim_start().starts_with("- {f_hz:")
                && line.ends_with('}')
                && n < GUIDE_PHI.len()
            {
                lines.push(format!(
                    "{}, phi_at: {{guide: {}}}}}",
                    &line[..line.len() - 1],
                    GUIDE_PHI[n]
                ));
                n += 1;
            } else {
                lines.push(line.to_string());
            }
        }
        out = lines.join("\n") + "\n";
        out = out.replacen(
            "      #   k_n_per_m ",
            "      #   phi_at       with several supports: the shape at each (the wear\n      #                specimen's is phi_contact)\n      #   k_n_per_m ",
            1,
        );
    }
    out
}

/// The starting study for a basis, as text.
pub fn template(basis: InitBasis) -> String {
    let (name, rig, f) = match basis {
        InitBasis::Tabulated => ("tabulated", RIG_TABULATED, ("15.9", "15.65", "16.15")),
        // the example beam's first mode is at 7.9 Hz, not 11.1 Hz: its drive frequency is
        // set at the same ratio to the first mode as the tabulated example's
        InitBasis::Beam => ("beam", RIG_BEAM, ("11.29", "11.11", "11.47")),
        InitBasis::Hybrid => ("hybrid", RIG_HYBRID, ("15.9", "15.65", "16.15")),
    };
    let text = format!(
        "{HEAD}{}{BODY}",
        rig.replace("{{BEAM_MODEL}}\n", BEAM_MODEL)
    );
    text.replace("{{BASIS}}", name)
        .replace("{{F_HZ}}", f.0)
        .replace("{{F_MIN}}", f.1)
        .replace("{{F_MAX}}", f.2)
}

/// `wearwork init`: write the starting study to `--out` (default `study.yaml`), refusing
/// to replace a file that exists unless `--force`; prints what it wrote and what to do next.
pub fn execute(args: &InitArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let path: PathBuf = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(DEFAULT_FILE));
    refuse_existing(&path, args.force)?;
    let target = super::outfile::Target {
        flag: "--out",
        path: &path,
        kind: super::outfile::Kind::Study,
        force: args.force,
        inputs: &[],
    };
    super::outfile::check(&target)?;
    let base = template_with(args.basis, args.support);
    // a measured drive's example record, beside the study (checked before either is written)
    let record = (args.drive == InitDrive::Measured).then(|| {
        (
            path.with_file_name(RECORD_FILE),
            example_record(drive_frequency(&base)),
        )
    });
    if let Some((file, _)) = &record {
        if !args.force && std::fs::symlink_metadata(file).is_ok() {
            return Err(AppError::Usage(format!(
                "{} exists; `wearwork init --drive measured` writes its example force record \
                 there, beside the study, and does not replace it (give --out in another folder, \
                 or --force to replace it)",
                file.display()
            )));
        }
        super::outfile::check(&super::outfile::Target {
            flag: "--out",
            path: file,
            kind: super::outfile::Kind::Record,
            force: args.force,
            inputs: &[],
        })?;
    }
    let text = with_drive(base, args.basis, args.drive);
    if let Some((file, bytes)) = &record {
        let t = super::outfile::Target {
            flag: "--out",
            path: file,
            kind: super::outfile::Kind::Record,
            force: args.force,
            inputs: &[],
        };
        super::outfile::write(&t, bytes.as_bytes())?;
        writeln!(
            out,
            "wrote {}: an EXAMPLE force record the study replays; replace it with your rig's",
            file.display()
        )?;
    }
    super::outfile::write(&target, text.as_bytes())?;
    let p = path.display();
    writeln!(
        out,
        "wrote {p}: a starting study with a {} basis; replace its example values with your rig's \
         (ASSUMPTION marks the choices to state), then `wearwork check {p}` and \
         `wearwork run {p} --samples 40`",
        args.basis.name()
    )?;
    Ok(ExitCode::SUCCESS)
}

/// A usage error when `path` exists (a file, a folder or a link) and `force` is not given.
fn refuse_existing(path: &Path, force: bool) -> Result<(), AppError> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_dir() => Err(AppError::Usage(format!(
            "{} is a folder; `wearwork init --out` takes the study file to write",
            path.display()
        ))),
        Ok(_) if !force => Err(AppError::Usage(format!(
            "{} exists; `wearwork init` does not replace it (give another --out FILE, or \
             --force to replace it)",
            path.display()
        ))),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study;

    /// The `regimes:` block names every threshold, each after a comment, with its default
    /// value (the whirl rule written explicitly as null: off).
    #[test]
    fn the_template_writes_every_regime_threshold_with_a_comment() {
        let text = template(InitBasis::Tabulated);
        let block = &text[text.find("\nregimes:\n").expect("a regimes: block")..];
        let block = &block[..block[1..].find("\n\n").map_or(block.len(), |e| e + 1)];
        let lines: Vec<&str> = block.lines().collect();
        let d = crate::dynamics::Regimes::default();
        for st in d.settings() {
            let value = st.default.map_or("null".to_string(), |v| format!("{v}"));
            let at = lines
                .iter()
                .position(|l| l.trim() == format!("{}: {value}", st.key))
                .unwrap_or_else(|| panic!("`{}: {value}` missing in {block}", st.key));
            assert!(
                lines[at - 1].trim_start().starts_with('#'),
                "{}: no comment",
                st.key
            );
        }
        let s = study::load_str(&text, "init").unwrap();
        assert_eq!(s.study.regimes, d);
    }

    #[test]
    fn every_template_is_a_valid_study_without_placeholders() {
        for basis in [InitBasis::Tabulated, InitBasis::Beam, InitBasis::Hybrid] {
            let text = template(basis);
            assert!(!text.contains("{{"), "{basis:?}: a placeholder is left");
            assert!(text.contains(&format!("{}:", basis.name())), "{basis:?}");
            assert!(text.contains("ASSUMPTION"), "{basis:?}");
            let s = study::load_str(&text, "init").unwrap_or_else(|e| panic!("{basis:?}: {e}"));
            s.validate(&study::Overrides::none())
                .unwrap_or_else(|e| panic!("{basis:?}: {e}"));
        }
    }

    /// `--drive harmonic`: for every basis and support a valid study with a prescribed
    /// force (placed by `at` on a beam or hybrid basis) and no generator left, `beta` not
    /// drawn.
    #[test]
    fn every_harmonic_template_is_a_valid_study() {
        for basis in [InitBasis::Tabulated, InitBasis::Beam, InitBasis::Hybrid] {
            for support in [InitSupport::Ring, InitSupport::Two] {
                let text = with_drive(template_with(basis, support), basis, InitDrive::Harmonic);
                assert!(!text.contains("{{"), "{basis:?}: a placeholder is left");
                // no eccentric masses left, in the assumptions either
                assert!(!text.contains("eccentric masses"), "{text}");
                assert!(
                    text.contains("  harmonic:\n") && !text.contains("m1:"),
                    "{text}"
                );
                assert!(!text.contains("beta:"), "{basis:?}");
                assert_eq!(text.contains("  at: 0.500"), basis != InitBasis::Tabulated);
                let s = study::load_str(&text, "init").unwrap_or_else(|e| panic!("{basis:?}: {e}"));
                assert!(s.study.drive.harmonic.is_some());
                s.validate(&study::Overrides::none())
                    .unwrap_or_else(|e| panic!("{basis:?} {support:?}: {e}"));
            }
        }
    }

    /// `--drive random`: for every basis and support a valid study with a random force,
    /// no generator left, its x rms drawn and no frequency.
    #[test]
    fn every_random_template_is_a_valid_study() {
        for basis in [InitBasis::Tabulated, InitBasis::Beam, InitBasis::Hybrid] {
            for support in [InitSupport::Ring, InitSupport::FlatBars, InitSupport::Two] {
                let text = with_drive(template_with(basis, support), basis, InitDrive::Random);
                assert!(!text.contains("{{"), "{basis:?}: a placeholder is left");
                // no eccentric masses left, in the assumptions either
                assert!(!text.contains("eccentric masses"), "{text}");
                assert!(
                    text.contains("  random:\n") && !text.contains("m1:"),
                    "{text}"
                );
                assert!(
                    !text.contains("beta:") && !text.contains("f:    {"),
                    "{basis:?}"
                );
                assert!(text.contains("drive.random.x.rms_n: {uniform"));
                let s = study::load_str(&text, "init").unwrap_or_else(|e| panic!("{basis:?}: {e}"));
                assert!(s.study.drive.random.is_some());
                s.validate(&study::Overrides::none())
                    .unwrap_or_else(|e| panic!("{basis:?} {support:?}: {e}"));
            }
        }
    }
}
