//! `wearwork` command line: a thin pipeline over the library.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use wearwork::study::{self, LoadedStudy, StudyError};
use wearwork::{cli, runner};

#[derive(Parser)]
#[command(
    name = "wearwork",
    version,
    about = "Probabilistic dynamics of impact-sliding wear tests (Delaune, de Langre & Phalippou 2000)"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run every sample of every case (or one) and save them (the default command).
    Run(RunArgs),
    /// Merge shard folders of one run into the folder an unsharded run would write.
    Merge {
        /// Shard folders (each written by `run --shard I/N`).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Render DIR/index.html again from a run folder's saved samples (no simulation of
    /// the samples; the motions of A, B, C are simulated again from their saved inputs).
    Report {
        /// A run folder (written by `run` or `merge`).
        dir: PathBuf,
    },
    /// Check a run (DIR) or run a study (STUDY, default: the embedded paper study) against
    /// the study's published expectations; print the scorecard. Exit 0 when every
    /// expectation is reproduced or a declared known failure, 1 otherwise.
    Regress {
        /// A run folder, or a study file (default: the embedded paper study).
        target: Option<PathBuf>,
        /// Samples per case for a study (default: the study's, or more if an expectation
        /// needs more).
        #[arg(long)]
        samples: Option<u64>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Output folder for a study (default: reports/<study name>-regress/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Complete an interrupted regression run instead of starting again.
        #[arg(long)]
        resume: bool,
        /// Print the scorecard as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Show how each expectation of a study moves with each of its unknowns (its
    /// `calibration:` block): the study as written, then one unknown changed at a time.
    Calibrate {
        /// Study file (default: the embedded paper study).
        study: Option<PathBuf>,
        /// Samples per case and variant (default: `calibration.samples`).
        #[arg(long)]
        samples: Option<u64>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Output folder (default: reports/<study name>-calibration/).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Measure the speed: kernel ns per time step per sample (one thread), samples per
    /// second, the study end to end (simulation, statistics, report) with 1 and 2 threads,
    /// parallel efficiency and peak memory. Take the numbers on a quiet machine.
    Bench {
        /// Study file (default: the embedded paper study).
        study: Option<PathBuf>,
        /// Short version: 2-s kernel samples, one repeat, 20 samples per case.
        #[arg(long)]
        quick: bool,
        /// Samples per case of the end-to-end runs (default: the study's; --quick: 20).
        #[arg(long)]
        samples: Option<u64>,
        /// Best of N runs of each measurement (default 3; --quick: 1).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=100))]
        repeat: Option<u64>,
        /// The kernel only (no end-to-end study runs).
        #[arg(long)]
        kernel_only: bool,
        /// Simulated time of the kernel samples (s; default: the study's; --quick: 2).
        #[arg(long, value_name = "S")]
        kernel_seconds: Option<f64>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Validate a study and print one line per case.
    Check {
        /// Study file (default: the embedded paper study).
        study: Option<PathBuf>,
    },
    /// Print the modal basis of a study (or of one case).
    Modes {
        study: Option<PathBuf>,
        #[arg(long)]
        case: Option<String>,
        /// JSON array of {f_hz, m_kg, k_n_per_m, xi, phi_contact, phi_drive}.
        #[arg(long)]
        json: bool,
    },
    /// Simulate one deterministic sample of a case.
    Simulate {
        study: Option<PathBuf>,
        #[arg(long)]
        case: String,
        /// NAME=VALUE: a random variable (f Hz, beta °, mu, x m, y m, g m, m1 kg, m2 kg)
        /// or a dotted study path (friction.model=regularized). Repeatable.
        #[arg(long = "set", value_name = "NAME=VALUE")]
        sets: Vec<String>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Write t, u_x, u_y, F_n, F_t, v_t (decimated) to this CSV file.
        #[arg(long, value_name = "FILE.csv")]
        history: Option<PathBuf>,
        /// History start (s); default: the start of the averaging window.
        #[arg(long)]
        history_from: Option<f64>,
        /// History end (s); default: t_end.
        #[arg(long)]
        history_to: Option<f64>,
        /// Most rows in the history file.
        #[arg(long, default_value_t = 20_000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
        history_rows: u64,
    },
}

#[derive(clap::Args, Default)]
struct RunArgs {
    /// Study file (default: the embedded paper study).
    study: Option<PathBuf>,
    /// Run only this case.
    #[arg(long)]
    case: Option<String>,
    /// Samples per case (default: the study's `sampling.samples`).
    #[arg(long)]
    samples: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Output folder (default: reports/<study name>/, a shard: …/shard-I-of-N/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// NAME=VALUE override for every case (a random variable given here is fixed).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    sets: Vec<String>,
    /// Complete an interrupted run: only the missing samples are computed.
    #[arg(long)]
    resume: bool,
    /// Run only shard I of N (indices i with i mod N = I), into its own folder.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
}

fn load(path: &Option<PathBuf>) -> Result<LoadedStudy, StudyError> {
    match path {
        Some(p) => study::load_file(p),
        None => study::load_str(study::DELAUNE2000, "<embedded studies/delaune2000.yaml>"),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // a closed pipe (`wearwork ... | head`) is not an error
            if e.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            {
                return ExitCode::SUCCESS;
            }
            let code = if let Some(se) = e.downcast_ref::<StudyError>() {
                eprintln!("error: {se}");
                se.exit_code()
            } else if let Some(re) = e.downcast_ref::<runner::RunError>() {
                eprintln!("error: {re}");
                re.exit_code()
            } else {
                eprintln!("error: {e:#}");
                1
            };
            ExitCode::from(code as u8)
        }
    }
}

fn run_study(args: RunArgs, out: &mut impl Write) -> Result<()> {
    let s = load(&args.study)?;
    let sets = cli::parse_sets(&args.sets)?;
    let shard = args
        .shard
        .as_deref()
        .map(runner::Shard::parse)
        .transpose()
        .map_err(runner::RunError::Options)?;
    let opts = runner::RunOptions {
        case: args.case,
        samples: args.samples,
        threads: args.threads,
        out: args.out,
        sets,
        set_args: args.sets,
        resume: args.resume,
        shard,
        progress: true,
    };
    let report = runner::run(&s, &opts)?;
    out.write_all(cli::run_text(&report.summary, &report.out).as_bytes())?;
    if report.summary.shard.is_none() {
        let html = wearwork::calibrate::save_report(&report)?;
        writeln!(out, "report: {}", html.display())?;
    }
    writeln!(
        out,
        "{} samples computed in {:.1} s on {} thread{}",
        report.computed,
        report.wall_s,
        report.threads,
        if report.threads == 1 { "" } else { "s" }
    )?;
    Ok(())
}

fn run(cli: Cli) -> Result<()> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match cli.command {
        None => run_study(RunArgs::default(), &mut out)?,
        Some(Command::Run(args)) => run_study(args, &mut out)?,
        Some(Command::Merge { dirs, out: dest }) => {
            let merged = runner::merge::merge(&dirs, &dest)?;
            out.write_all(cli::run_text(&merged.summary, &dest).as_bytes())?;
            let html = wearwork::calibrate::save_report(&merged)?;
            writeln!(out, "report: {}", html.display())?;
        }
        Some(Command::Report { dir }) => {
            let html = wearwork::calibrate::save_report(&runner::open(&dir)?)?;
            writeln!(out, "report: {}", html.display())?;
        }
        Some(Command::Regress {
            target,
            samples,
            threads,
            out: dest,
            resume,
            json,
        }) => {
            let is_dir = target.as_ref().is_some_and(|t| t.is_dir());
            let dir = if is_dir {
                target.clone().unwrap_or_default()
            } else {
                let s = load(&target)?;
                s.validate()?;
                if s.study.expect.is_empty() {
                    return Err(runner::RunError::Options(format!(
                        "study `{}` has no `expect:` block: nothing to regress",
                        s.study.name
                    ))
                    .into());
                }
                let needed = study::expect::samples_needed(&s.study) as u64;
                let n = samples.unwrap_or(s.study.sampling.samples.max(needed));
                let opts = runner::RunOptions {
                    case: None,
                    samples: Some(n),
                    threads,
                    out: Some(dest.unwrap_or_else(|| {
                        PathBuf::from("reports").join(format!("{}-regress", s.study.name))
                    })),
                    sets: Vec::new(),
                    set_args: Vec::new(),
                    resume,
                    shard: None,
                    progress: true,
                };
                let report = runner::run(&s, &opts)?;
                wearwork::calibrate::save_report(&report)?;
                report.out
            };
            let sc = runner::open(&dir)?.summary.expectations.ok_or_else(|| {
                runner::RunError::Options(format!(
                    "the study of {} has no `expect:` block: nothing to regress",
                    dir.display()
                ))
            })?;
            if json {
                let mut j = serde_json::to_string_pretty(&sc)?;
                j.push('\n');
                out.write_all(j.as_bytes())?;
            } else {
                writeln!(out, "scorecard of {}", dir.display())?;
                out.write_all(wearwork::analysis::expect::text_table(&sc).as_bytes())?;
            }
            out.flush()?;
            if !sc.gate {
                anyhow::bail!(
                    "regression: {} (report: {})",
                    sc.summary_line(),
                    dir.join("index.html").display()
                );
            }
        }
        Some(Command::Calibrate {
            study,
            samples,
            threads,
            out: dest,
        }) => {
            let s = load(&study)?;
            let opts = wearwork::calibrate::CalibrateOptions {
                out: dest.unwrap_or_else(|| wearwork::calibrate::default_out(&s)),
                threads,
                samples,
                progress: true,
            };
            let r = wearwork::calibrate::calibrate(&s, &opts)?;
            for u in &r.unknowns {
                writeln!(
                    out,
                    "{} ({}): study value {} {}",
                    u.what, u.path, u.baseline, u.unit
                )?;
                for (v, var) in u.values.iter().zip(&u.variants) {
                    writeln!(
                        out,
                        "  {v:>10} {}: {}",
                        u.unit,
                        var.scorecard.summary_line()
                    )?;
                }
            }
            writeln!(
                out,
                "calibration: {}",
                opts.out.join("index.html").display()
            )?;
        }
        Some(Command::Bench {
            study,
            quick,
            samples,
            repeat,
            kernel_only,
            kernel_seconds,
            json,
        }) => {
            let s = load(&study)?;
            let opts = wearwork::bench::BenchOptions {
                quick,
                samples,
                repeat: repeat.map(|r| r as usize),
                kernel_only,
                kernel_seconds,
            };
            let b = wearwork::bench::bench(&s, &opts)?;
            let text = if json {
                wearwork::bench::json(&b)
            } else {
                wearwork::bench::text(&b)
            };
            out.write_all(text.as_bytes())?;
        }
        Some(Command::Check { study }) => {
            let s = load(&study)?;
            let cases = s.validate()?;
            out.write_all(cli::check_report(&s, &cases).as_bytes())?;
        }
        Some(Command::Modes { study, case, json }) => {
            let s = load(&study)?;
            s.validate()?;
            let text = cli::modes_report(&s, case.as_deref(), json)?;
            out.write_all(text.as_bytes())?;
        }
        Some(Command::Simulate {
            study,
            case,
            sets,
            json,
            history,
            history_from,
            history_to,
            history_rows,
        }) => {
            let s = load(&study)?;
            s.validate()?;
            let sets = cli::parse_sets(&sets)?;
            let rc = s.case(&case, &sets)?;
            let want = history.as_ref().map(|_| cli::HistoryWindow {
                from: history_from,
                to: history_to,
                rows: history_rows as usize,
            });
            let sim = cli::simulate_case(&rc, want)?;
            if let (Some(path), Some(rows)) = (&history, &sim.history) {
                std::fs::write(path, cli::history_csv(rows))
                    .with_context(|| format!("cannot write history file {}", path.display()))?;
            }
            let text = if json {
                cli::simulate_json(&rc, &sim)
            } else {
                cli::simulate_text(&rc, &sim)
            };
            out.write_all(text.as_bytes())?;
        }
    }
    Ok(())
}
