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
    // the commit moves when HEAD names another ref or commit, and when the branch HEAD
    // names moves (a commit, a reset): its loose ref file, or packed-refs once it is
    // packed (the loose file then goes, which reruns this too). In a worktree `.git` is a
    // file, so the paths are git's own. A path that does not exist is not named (cargo
    // would rerun the script at every build).
    for p in rerun_paths() {
        println!("cargo:rerun-if-changed={p}");
    }
    println!("cargo:rerun-if-changed=Cargo.lock");
}

/// The files whose change moves the commit or the dirty state: the worktree's HEAD and
/// index, the ref HEAD points to (loose) and packed-refs, those that exist.
fn rerun_paths() -> Vec<String> {
    let git_dir = run("git", &["rev-parse", "--git-dir"]);
    let common = run("git", &["rev-parse", "--git-common-dir"]);
    let head_ref = run("git", &["symbolic-ref", "-q", "HEAD"]);
    let mut paths = Vec::new();
    if let Some(g) = &git_dir {
        paths.push(format!("{g}/HEAD"));
        paths.push(format!("{g}/index"));
    }
    if let Some(c) = common.as_ref().or(git_dir.as_ref()) {
        if let Some(r) = &head_ref {
            paths.push(format!("{c}/{r}"));
        }
        paths.push(format!("{c}/packed-refs"));
    }
    paths
        .into_iter()
        .filter(|p| std::path::Path::new(p).exists())
        .collect()
}
