//! The study's own report template rendered in a child process of this binary (finding 8
//! of the review of issue 28): `wearwork __render-template` (hidden) reads the template
//! and its context as JSON on standard input and writes the page's body on standard
//! output, rendered with the fuel and output bounds of [`crate::report::bounded`]; the
//! parent ([`render_in_child`], set at the program's start) gives it at most
//! [`MEMORY`] bytes of address space (`RLIMIT_AS`: a `replace` that doubles a string 34
//! times stops at the limit instead of asking for 2 GB) and [`CPU_SECONDS`] of CPU time
//! (`RLIMIT_CPU`), waits at most [`WALL`], and reads at most the output cap. Each bound
//! reached is bad input (exit code 2), naming the template and the bound; a child that
//! cannot be started is the machine's failure (exit code 1).

use super::AppError;
use crate::report::ReportError;
use crate::report::bounded::{MAX_OUTPUT, render_bounded};
use std::io::{Read, Write};
use std::process::{Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

/// The hidden subcommand of the child.
pub const SUBCOMMAND: &str = "__render-template";

/// Most address space of the child (1 GiB).
pub const MEMORY: u64 = 1 << 30;

/// Most CPU seconds of the child.
pub const CPU_SECONDS: u64 = 30;

/// Longest wait for the child.
pub const WALL: Duration = Duration::from_secs(60);

/// Largest request the child reads (the context of a large report is tens of MB).
const MAX_REQUEST: u64 = 1 << 30;

#[derive(serde::Serialize, serde::Deserialize)]
struct Request {
    what: String,
    name: String,
    template: String,
    ctx: serde_json::Value,
}

/// The child's side: the request from standard input, the body to `out`; a template
/// that fails is said on standard error (exit code 2).
pub fn serve(out: &mut impl Write) -> Result<ExitCode, AppError> {
    let mut text = Vec::new();
    std::io::stdin().take(MAX_REQUEST).read_to_end(&mut text)?;
    let req: Request = serde_json::from_slice(&text)
        .map_err(|e| AppError::Unusable(format!("{SUBCOMMAND}: not a request: {e}")))?;
    let body = render_bounded(&req.what, &req.name, &req.template, &req.ctx)?;
    out.write_all(body.as_bytes())?;
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}

fn machine(what: &str, e: impl std::fmt::Display) -> ReportError {
    ReportError::Machine(format!("{what}: {e}"))
}

/// The parent's side ([`crate::report::bounded::OwnRenderer`]): render in a child with
/// the limits; the body, or why not.
pub fn render_in_child(
    what: &str,
    name: &str,
    template: &str,
    ctx: &serde_json::Value,
) -> Result<String, ReportError> {
    let req = serde_json::to_vec(&Request {
        what: what.into(),
        name: name.into(),
        template: template.into(),
        ctx: ctx.clone(),
    })
    .map_err(|e| machine(what, e))?;
    let exe = std::env::current_exe().map_err(|e| machine("the program's own path", e))?;
    let mut cmd = Command::new(exe);
    cmd.arg(SUBCOMMAND)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        // SAFETY: setrlimit(2) only, between fork and exec (async-signal-safe).
        unsafe {
            cmd.pre_exec(|| {
                for (res, v) in [(libc::RLIMIT_AS, MEMORY), (libc::RLIMIT_CPU, CPU_SECONDS)] {
                    let l = libc::rlimit {
                        rlim_cur: v as libc::rlim_t,
                        rlim_max: v as libc::rlim_t,
                    };
                    if libc::setrlimit(res, &l) != 0 {
                        return Err(std::io::Error::last_os_error());
                    }
                }
                Ok(())
            });
        }
    }
    let mut child = cmd
        .spawn()
        .map_err(|e| machine("cannot start the template's renderer", e))?;
    let mut stdin = child.stdin.take().expect("piped");
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&req);
    });
    let mut stdout = child.stdout.take().expect("piped");
    let reader = std::thread::spawn(move || {
        let mut b = Vec::new();
        let _ = (&mut stdout)
            .take(MAX_OUTPUT as u64 + 1)
            .read_to_end(&mut b);
        b
    });
    let mut stderr = child.stderr.take().expect("piped");
    let errors = std::thread::spawn(move || {
        let mut b = Vec::new();
        let _ = (&mut stderr).take(64 << 10).read_to_end(&mut b);
        b
    });
    let start = Instant::now();
    let status = loop {
        match child.try_wait().map_err(|e| machine(what, e))? {
            Some(s) => break Some(s),
            None if start.elapsed() >= WALL => {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            None => std::thread::sleep(Duration::from_millis(10)),
        }
    };
    let _ = writer.join();
    let body = reader.join().unwrap_or_default();
    let said = String::from_utf8_lossy(&errors.join().unwrap_or_default()).into_owned();
    let bad = |why: String| Err(ReportError::Template(format!("{what}: {why}")));
    let Some(status) = status else {
        return bad(format!(
            "it did not render within {} s (the longest a report may take) and was stopped",
            WALL.as_secs()
        ));
    };
    if status.success() {
        if body.len() > MAX_OUTPUT {
            return bad(format!(
                "it writes more than {} MiB of HTML (the most a report may have)",
                MAX_OUTPUT >> 20
            ));
        }
        return String::from_utf8(body).or_else(|_| bad("it wrote text that is not UTF-8".into()));
    }
    if status.code() == Some(2) {
        // the child's own message (`error: WHAT: why`)
        let m = said.trim().trim_start_matches("error: ");
        return Err(ReportError::Template(m.to_string()));
    }
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        match status.signal() {
            Some(libc::SIGXCPU) | Some(libc::SIGKILL) => {
                return bad(format!(
                    "it took more than {CPU_SECONDS} s of CPU time (the most a report may take) and was stopped"
                ));
            }
            Some(libc::SIGABRT) | Some(libc::SIGSEGV) | Some(libc::SIGBUS) => {
                return bad(format!(
                    "it needed more than {} MiB of memory (the most a report's template may use; a filter that doubles a text again and again?) and was stopped",
                    MEMORY >> 20
                ));
            }
            _ => {}
        }
    }
    Err(ReportError::Machine(format!(
        "{what}: its renderer failed ({status}): {}",
        said.trim()
    )))
}
