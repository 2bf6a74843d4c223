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

/// Ctrl-C while the statistics run (after the last sample; at 400 000 samples they took
/// 33 s, during which the first Ctrl-C was ignored): the run stops within a second or two,
/// exit 130, every sample kept in the finished `samples.csv`, and the message says that
/// `--resume` computes the statistics; it then does, without simulating again, to the
/// summary an uninterrupted run gives. The statistics are held at the start by the pause
/// hook (`WEARWORK_TEST_PAUSE_AT=analysis`), as if they took very long.
#[cfg(unix)]
#[test]
fn ctrl_c_during_the_statistics_stops_at_once_and_keeps_the_samples() {
    use crate::support::{PAUSE, wearwork};
    use std::io::BufRead;
    let t = Scratch::new("interrupt-stats");
    let out = t.join("out");
    let study = small();
    let args = [
        "run",
        study.as_str(),
        "--samples",
        "40",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ];
    let mut child = command(&args)
        .env(PAUSE, "analysis")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(stderr).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    // wait for the statistics to start (the case's file is finished by then)
    let t0 = Instant::now();
    loop {
        match rx.recv_timeout(Duration::from_secs(1)) {
            Ok(l) if l.contains("paused at analysis") => break,
            Ok(_) => {}
            Err(_) => {
                assert!(
                    t0.elapsed() < Duration::from_secs(60),
                    "the statistics did not start in 60 s"
                );
                assert!(child.try_wait().unwrap().is_none(), "the run ended early");
            }
        }
    }
    let csv = out.join("c1").join("samples.csv");
    let rows = read(&csv);
    assert_eq!(rows.lines().count(), 41, "the case's file is not finished");
    // SAFETY: kill(2) on our own child's pid
    assert_eq!(
        unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) },
        0
    );
    let sent = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        if sent.elapsed() > Duration::from_secs(10) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("Ctrl-C during the statistics was ignored for 10 s");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let took = sent.elapsed();
    assert_eq!(status.code(), Some(130), "{status}");
    assert!(
        took < Duration::from_secs(2),
        "stopped {took:?} after Ctrl-C"
    );
    // the rest of stderr, to its end (the reader thread may not have passed the last
    // line on yet when the child's exit is seen)
    let mut rest: Vec<String> = Vec::new();
    while let Ok(l) = rx.recv_timeout(Duration::from_secs(10)) {
        rest.push(l);
    }
    let line = rest
        .iter()
        .find(|l| l.starts_with("error: interrupted"))
        .unwrap_or_else(|| panic!("no interruption message: {rest:?}"));
    assert_eq!(
        line,
        &format!(
            "error: interrupted after the last sample, during the statistics: all 40 samples are saved in {}, the statistics and the report are not computed; run the same command with --resume to compute them from the saved samples (no sample is simulated again)",
            out.display()
        )
    );
    // the samples are kept as they were; no summary, and `report` says how to complete it
    assert_eq!(read(&csv), rows);
    assert!(!out.join("summary.json").exists());
    let o = output(&mut command(&["report", out.to_str().unwrap()]));
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr
            .contains("holds an unfinished run (40 of 40 samples saved, no summary yet)"),
        "{}",
        o.stderr
    );
    // --resume computes the statistics from them, nothing simulated again
    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = output(&mut command(&resume));
    assert!(o.status.success(), "{}", o.describe());
    assert!(o.stdout.contains("0 samples computed"), "{}", o.stdout);
    assert_eq!(read(&csv), rows);
    // as an uninterrupted run
    let fresh = t.join("fresh");
    let o = wearwork(&[
        "run",
        &study,
        "--samples",
        "40",
        "--threads",
        "1",
        "--out",
        fresh.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.describe());
    assert_eq!(
        read(out.join("summary.json")),
        read(fresh.join("summary.json"))
    );
}
