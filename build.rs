//! Build-time provenance for the report: git commit and dirty flag, rustc version, and the
//! versions of the key crates from Cargo.lock. Every value falls back to "unknown".

use std::process::Command;

fn run(cmd: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(cmd).args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let commit = run("git", &["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let dirty = match run("git", &["status", "--porcelain", "--untracked-files=no"]) {
        Some(s) if s.is_empty() => "clean",
        Some(_) => "dirty",
        None => "unknown",
    };
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let rustc_version = run(&rustc, &["--version"]).unwrap_or_else(|| "unknown".into());
    let lock = std::fs::read_to_string("Cargo.lock").unwrap_or_default();
    let key = [
        "nalgebra",
        "plotters",
        "minijinja",
        "rayon",
        "rand_chacha",
        "sobol_burley",
        "serde_yaml",
        "pulldown-cmark",
    ];
    let mut crates = Vec::new();
    let mut name: Option<&str> = None;
    for line in lock.lines() {
        if let Some(n) = line.strip_prefix("name = \"") {
            name = n.strip_suffix('"');
        } else if let (Some(v), Some(n)) = (line.strip_prefix("version = \""), name)
            && key.contains(&n)
        {
            crates.push(format!("{n} {}", v.trim_end_matches('"')));
            name = None;
        }
    }
    println!("cargo:rustc-env=WEARWORK_GIT_COMMIT={commit}");
    println!("cargo:rustc-env=WEARWORK_GIT_STATE={dirty}");
    println!("cargo:rustc-env=WEARWORK_RUSTC={rustc_version}");
    println!("cargo:rustc-env=WEARWORK_CRATES={}", crates.join(", "));
    println!("cargo:rerun-if-changed=.git/HEAD");
    println!("cargo:rerun-if-changed=.git/index");
    println!("cargo:rerun-if-changed=Cargo.lock");
}
