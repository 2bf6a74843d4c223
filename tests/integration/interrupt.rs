//! Ctrl-C during `run`: the samples in progress are finished and saved, the run stops
//! with exit code 130 and says how many samples are saved and how to resume; `--resume`
//! then completes the run.

use crate::support::{Scratch, command, output, read, small};
use std::process::Stdio;
use std::time::{Duration, Instant};

#[cfg(unix)]
#[test]
fn ctrl_c_saves_the_finished_samples_and_says_how_to_resume() {
    let t = Scratch::new("interrupt");
    let out = t.join("out");
    let study = small();
    let args = [
        "run",
        study.as_str(),
        "--samples",
        "400",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ];
    let mut child = command(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // wait for a few saved rows (the journal is the case's samples.csv)
    let csv = out.join("c1").join("samples.csv");
    let t0 = Instant::now();
    loop {
        let rows = std::fs::read_to_string(&csv)
            .map(|s| s.lines().count())
            .unwrap_or(0);
        if rows >= 4 {
            break;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no rows were saved in 120 s"
        );
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(Duration::from_millis(20));
    }
    // `report` on the folder while the run writes it: it says so
    let o = output(&mut command(&["report", out.to_str().unwrap()]));
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr.contains("is being written by a run in progress"),
        "{}",
        o.stderr
    );
    // SAFETY: kill(2) on our own child's pid
    let sent = unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) };
    assert_eq!(sent, 0);
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    // "interrupted: N of 400 samples are saved in DIR; … --resume …"
    let line = stderr
        .lines()
        .find(|l| l.starts_with("error: interrupted: "))
        .unwrap_or_else(|| panic!("no interruption message: {stderr}"));
    let saved: usize = line["error: interrupted: ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(line.contains("of 400 samples are saved in") && line.contains("--resume"));
    let rows = read(&csv).lines().count() - 1;
    assert_eq!(rows, saved, "the message and the journal disagree");
    assert!(saved < 400, "{line}");
    assert!(
        !out.join("summary.json").exists(),
        "an interrupted run has no summary"
    );
    // `report` on the interrupted folder: unfinished, how many saved, how to complete it
    let o = output(&mut command(&["report", out.to_str().unwrap()]));
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr.contains(&format!(
            "holds an unfinished run ({saved} of 400 samples saved, no summary yet)"
        )) && o.stderr.contains("--resume"),
        "{}",
        o.stderr
    );
    // the saved work is kept: --resume computes the rest
    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = output(&mut command(&resume));
    assert!(o.status.success(), "{}", o.describe());
    assert_eq!(read(&csv).lines().count(), 401);
    assert!(
        o.stdout
            .contains(&format!("{} samples computed", 400 - saved)),
        "{}",
        o.stdout
    );
}

/// SIGTERM (what SLURM sends on `scancel` or at the time limit, before SIGKILL) is taken
/// like Ctrl-C: the finished samples are saved and the message says how to resume.
#[cfg(unix)]
#[test]
fn sigterm_saves_the_finished_samples_like_ctrl_c() {
    let t = Scratch::new("interrupt-term");
    let out = t.join("out");
    let study = small();
    let mut child = command(&[
        "run",
        study.as_str(),
        "--samples",
        "400",
        "--threads",
        "1",
        "--out",
        out.to_str().unwrap(),
    ])
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    let csv = out.join("c1").join("samples.csv");
    let t0 = Instant::now();
    while std::fs::read_to_string(&csv).map_or(0, |s| s.lines().count()) < 3 {
        assert!(t0.elapsed() < Duration::from_secs(120), "no rows in 120 s");
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(Duration::from_millis(20));
    }
    // SAFETY: kill(2) on our own child's pid
    assert_eq!(
        unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGTERM) },
        0
    );
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    let line = stderr
        .lines()
        .find(|l| l.starts_with("error: interrupted: "))
        .unwrap_or_else(|| panic!("no interruption message: {stderr}"));
    let saved: usize = line["error: interrupted: ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(read(&csv).lines().count() - 1, saved, "{line}");
    assert!(saved < 400 && line.contains("--resume"), "{line}");
}
