//! Per-command flags (issue 29, point 6): each command takes only its own flags (no
//! global ones), clap refuses any other (exit 2) and a command's help lists exactly the
//! flags of its definition (`wearwork::app::args::Command`), so a flag that becomes
//! global again, or a command that lists a flag it refuses, fails here.

use crate::support::{bad_input, ok};
use clap::Subcommand;
use std::collections::BTreeSet;
use wearwork::app::args::Command;

/// Each command of the definition a user sees (not the hidden internal ones, such as the
/// template renderer's child process), with the long flags its own arguments declare.
fn definitions() -> Vec<(String, BTreeSet<String>, clap::Command)> {
    let root = Command::augment_subcommands(clap::Command::new("wearwork"));
    root.get_subcommands()
        .filter(|c| !c.is_hide_set())
        .map(|c| {
            let flags = c
                .get_arguments()
                .filter_map(|a| a.get_long().map(|l| format!("--{l}")))
                .collect();
            (c.get_name().to_string(), flags, c.clone())
        })
        .collect()
}

/// The long flags a help text lists in its `Options:` section (`--help` and `--version`
/// left out: clap adds them to every command).
fn listed(help: &str) -> BTreeSet<String> {
    let mut flags = BTreeSet::new();
    let mut inside = false;
    for line in help.lines() {
        if line == "Options:" {
            inside = true;
            continue;
        }
        if !line.starts_with(' ') && !line.is_empty() {
            inside = false;
        }
        let entry = line.trim_start();
        if !inside || line.len() - entry.len() > 6 || !entry.starts_with('-') {
            continue;
        }
        let long = entry
            .split_whitespace()
            .find(|w| w.starts_with("--"))
            .map(|w| {
                w.trim_end_matches(',')
                    .split(['=', '[', '<'])
                    .next()
                    .unwrap()
            });
        if let Some(l) = long
            && l != "--help"
            && l != "--version"
        {
            flags.insert(l.to_string());
        }
    }
    flags
}

#[test]
fn help_check_lists_only_the_options_check_takes() {
    for args in [&["help", "check"][..], &["check", "--help"][..]] {
        let flags = listed(&ok(args).stdout);
        assert!(flags.contains("--dt-check"), "{args:?}: {flags:?}");
        // --set: the study checked as `run --set` would run it
        assert!(flags.contains("--set"), "{args:?}: {flags:?}");
        for refused in ["--samples", "--threads", "--out", "--resume"] {
            assert!(
                !flags.contains(refused),
                "{args:?} lists {refused}: {flags:?}"
            );
        }
    }
    // the parser itself finds a flag and stops at the next section
    let help =
        "Options:\n      --samples <N>\n          Samples\n  -h, --help  Print\nAfter:\n  --no\n";
    assert_eq!(listed(help), BTreeSet::from(["--samples".to_string()]));
}

#[test]
fn a_flag_the_command_does_not_take_is_a_clap_error() {
    for args in [
        &["check", "--samples", "5"][..],
        &["report", "somewhere", "--threads", "2"],
        &["simulate", "--case", "case1", "--out", "x"],
        &["init", "--set", "mu=0.2"],
        &["keygen", "--threads", "2"],
    ] {
        let o = bad_input(args);
        assert!(
            o.stderr.contains("error: unexpected argument '--"),
            "{args:?}: {}",
            o.describe()
        );
        assert!(o.stderr.contains("Usage: wearwork"), "{}", o.describe());
    }
}

#[test]
fn every_commands_help_lists_exactly_the_flags_of_its_definition() {
    let defs = definitions();
    // the definition is the binary's: the same commands
    let top = ok(&["help"]).stdout;
    for (name, _, _) in &defs {
        assert!(
            top.lines()
                .any(|l| l.trim_start().starts_with(&format!("{name} "))),
            "`{name}` not in `wearwork help`:\n{top}"
        );
    }
    let every: BTreeSet<String> = defs.iter().flat_map(|d| d.1.iter().cloned()).collect();
    for (name, own, _) in &defs {
        let refused: BTreeSet<&String> = every.difference(own).collect();
        for args in [vec!["help", name.as_str()], vec![name.as_str(), "--help"]] {
            let flags = listed(&ok(&args).stdout);
            let foreign: Vec<&String> = flags.difference(own).collect();
            assert!(
                foreign.is_empty(),
                "{args:?} lists {foreign:?}, not {name}'s"
            );
            assert!(
                !flags.iter().any(|f| refused.contains(f)),
                "{args:?}: {flags:?}"
            );
            assert_eq!(&flags, own, "{args:?}");
        }
    }
    // the groups really are per command: some command refuses each of these
    for f in ["--samples", "--threads", "--out", "--set", "--resume"] {
        assert!(
            defs.iter().any(|(_, own, _)| !own.contains(f)),
            "every command takes {f}"
        );
    }
}

#[test]
fn every_command_has_a_one_line_about_and_a_long_about() {
    for (name, _, c) in definitions() {
        let about = c.get_about().map(|a| a.to_string()).unwrap_or_default();
        let long = c
            .get_long_about()
            .map(|a| a.to_string())
            .unwrap_or_default();
        assert!(
            !about.is_empty() && !about.contains('\n') && about.len() < 100,
            "`{name}`: about `{about}`"
        );
        assert!(
            long.len() > about.len() + 20,
            "`{name}`: long_about `{long}`"
        );
        let text = ok(&["help", &name]).stdout;
        assert!(
            text.contains(long.lines().last().unwrap()),
            "{name}: {text}"
        );
    }
}
