//! What a SLURM job array tells a task through its environment: which shard it is
//! (`--shard auto`: `SLURM_ARRAY_TASK_ID` − `SLURM_ARRAY_TASK_MIN` of
//! `SLURM_ARRAY_TASK_COUNT`) and how many CPUs it was given (`SLURM_CPUS_PER_TASK`, the
//! default of `--threads`). Read here, in the application layer; the runner takes plain
//! values.

use super::AppError;
use crate::runner::Shard;

/// One variable of the environment, through `get` (the process environment in use, a map
/// in tests).
fn number(get: &dyn Fn(&str) -> Option<String>, name: &str) -> Result<Option<u64>, AppError> {
    match get(name) {
        None => Ok(None),
        Some(v) => v.trim().parse::<u64>().map(Some).map_err(|_| {
            AppError::Usage(format!(
                "{name}={v}: expected a whole number (SLURM sets it; is the environment edited?)"
            ))
        }),
    }
}

/// The shard of `--shard VALUE`: `I/N`, or `auto` for the SLURM array task.
pub fn shard(value: &str, get: &dyn Fn(&str) -> Option<String>) -> Result<Shard, AppError> {
    if value.trim() != "auto" {
        return Shard::parse(value).map_err(AppError::Usage);
    }
    let (Some(id), Some(count)) = (
        number(get, "SLURM_ARRAY_TASK_ID")?,
        number(get, "SLURM_ARRAY_TASK_COUNT")?,
    ) else {
        return Err(AppError::Usage(
            "--shard auto: SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT are not set: this is not a task of a SLURM job array (sbatch --array=0-N); outside an array give --shard I/N".into(),
        ));
    };
    let min = number(get, "SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
    if id < min || id - min >= count {
        return Err(AppError::Usage(format!(
            "--shard auto: task {id} is not one of the {count} tasks of the array starting at {min}; an array for wearwork runs consecutive tasks (sbatch --array=0-{}), without a step",
            count.saturating_sub(1)
        )));
    }
    Shard::parse(&format!("{}/{count}", id - min)).map_err(AppError::Usage)
}

/// The default worker count: `SLURM_CPUS_PER_TASK` when SLURM set it (None otherwise: the
/// runner then uses the CPUs this process may run on).
pub fn threads(get: &dyn Fn(&str) -> Option<String>) -> Result<Option<usize>, AppError> {
    match number(get, "SLURM_CPUS_PER_TASK")? {
        Some(0) => Err(AppError::Usage(
            "SLURM_CPUS_PER_TASK=0: at least one CPU is needed".into(),
        )),
        Some(n) => Ok(Some(n as usize)),
        None => Ok(None),
    }
}

/// The CPUs the operating system lets this process run on (its affinity mask and CPU
/// quota; 1 when it cannot say).
fn os_cpus() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The CPUs this process may use: `SLURM_CPUS_PER_TASK` when SLURM set it, at most the
/// operating system's count for this process (its affinity mask and CPU quota: a variable
/// that says more than the process may run on is not trusted), else that count.
pub fn cpus(get: &dyn Fn(&str) -> Option<String>) -> Result<usize, AppError> {
    let os = os_cpus();
    Ok(threads(get)?.map_or(os, |n| n.min(os)))
}

/// The worker threads of `run`, `regress` and `calibrate`: `--threads` (None: the default,
/// [`threads`]) capped at the [`cpus`] available. More threads than CPUs would not make a
/// run faster (the samples are CPU-bound, and the results are the same for any count),
/// and tens of thousands of them exhaust the machine; so a larger `--threads`, or a
/// `SLURM_CPUS_PER_TASK` above the CPUs this process may run on, is clamped, and the
/// notice saying so (for standard error, naming where the number came from) is returned
/// with the count.
pub fn worker_threads(
    asked: Option<usize>,
    get: &dyn Fn(&str) -> Option<String>,
) -> Result<(Option<usize>, Option<String>), AppError> {
    worker_threads_on(asked, get, os_cpus())
}

/// [`worker_threads`] on a machine where this process may run on `os` CPUs.
fn worker_threads_on(
    asked: Option<usize>,
    get: &dyn Fn(&str) -> Option<String>,
    os: usize,
) -> Result<(Option<usize>, Option<String>), AppError> {
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    let slurm = threads(get)?;
    let Some(n) = asked else {
        return Ok(match slurm {
            Some(s) if s > os => (
                Some(os),
                Some(format!(
                    "note: SLURM_CPUS_PER_TASK={s} is more than the {os} CPU{} this process may run on: using {os} thread{} (the results do not depend on the thread count)",
                    plural(os),
                    plural(os)
                )),
            ),
            s => (s, None),
        });
    };
    let cpus = slurm.map_or(os, |s| s.min(os));
    if n <= cpus {
        return Ok((Some(n), None));
    }
    let source = match slurm {
        Some(s) if s <= os => "SLURM_CPUS_PER_TASK",
        _ => "the CPUs this process may run on",
    };
    Ok((
        Some(cpus),
        Some(format!(
            "note: --threads {n} is more than the {cpus} CPU{} available ({source}): using {cpus} thread{} (the results do not depend on the thread count)",
            plural(cpus),
            plural(cpus)
        )),
    ))
}

/// [`worker_threads`] in the process environment, its notice printed on standard error.
pub fn run_threads(asked: Option<usize>) -> Result<Option<usize>, AppError> {
    let (n, note) = worker_threads(asked, &env)?;
    if let Some(note) = note {
        eprintln!("{note}");
    }
    Ok(n)
}

/// The process environment, for [`shard`] and [`threads`].
pub fn env(name: &str) -> Option<String> {
    std::env::var(name).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vars(list: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let list: Vec<(String, String)> = list
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |name| list.iter().find(|(k, _)| k == name).map(|(_, v)| v.clone())
    }

    #[test]
    fn auto_is_the_array_task() {
        let s = shard(
            "auto",
            &vars(&[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ]),
        )
        .unwrap();
        assert_eq!((s.index, s.count), (3, 4));
        // an array that starts at 1
        let s = shard(
            "auto",
            &vars(&[
                ("SLURM_ARRAY_TASK_ID", "1"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ]),
        )
        .unwrap();
        assert_eq!((s.index, s.count), (0, 4));
        // I/N as before, whatever the environment
        let s = shard("2/5", &vars(&[])).unwrap();
        assert_eq!((s.index, s.count), (2, 5));
    }

    #[test]
    fn auto_outside_an_array_or_with_a_bad_task_is_an_error() {
        let e = shard("auto", &vars(&[])).unwrap_err().to_string();
        assert!(e.contains("not a task of a SLURM job array"), "{e}");
        let e = shard(
            "auto",
            &vars(&[
                ("SLURM_ARRAY_TASK_ID", "7"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ]),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("task 7 is not one of the 4 tasks"), "{e}");
        let e = shard(
            "auto",
            &vars(&[
                ("SLURM_ARRAY_TASK_ID", "x"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ]),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("SLURM_ARRAY_TASK_ID=x"), "{e}");
    }

    #[test]
    fn threads_follow_slurm_cpus_per_task() {
        assert_eq!(
            threads(&vars(&[("SLURM_CPUS_PER_TASK", "1")])).unwrap(),
            Some(1)
        );
        assert_eq!(threads(&vars(&[])).unwrap(), None);
        assert!(threads(&vars(&[("SLURM_CPUS_PER_TASK", "0")])).is_err());
        assert!(threads(&vars(&[("SLURM_CPUS_PER_TASK", "two")])).is_err());
    }

    /// `--threads` above the CPUs available is clamped to them, with a notice; at or
    /// below, it is kept; without it, SLURM's count is the default — at most the CPUs the
    /// process may run on, the notice naming the variable (finding 10 of the review of
    /// issue 28: SLURM_CPUS_PER_TASK=4096 on two cores started thousands of threads).
    #[test]
    fn threads_are_capped_at_the_cpus() {
        let slurm = vars(&[("SLURM_CPUS_PER_TASK", "3")]);
        let on = |asked, get: &dyn Fn(&str) -> Option<String>, os| {
            worker_threads_on(asked, get, os).unwrap()
        };
        assert_eq!(on(Some(2), &slurm, 8), (Some(2), None));
        assert_eq!(on(Some(3), &slurm, 8), (Some(3), None));
        let (n, note) = on(Some(100_000), &slurm, 8);
        assert_eq!(n, Some(3));
        let note = note.unwrap();
        assert!(
            note.contains("--threads 100000 is more than the 3 CPUs available (SLURM_CPUS_PER_TASK): using 3 threads"),
            "{note}"
        );
        assert_eq!(on(None, &slurm, 8), (Some(3), None));
        // SLURM saying more than the process may run on
        let (n, note) = on(None, &vars(&[("SLURM_CPUS_PER_TASK", "4096")]), 2);
        assert_eq!(n, Some(2));
        let note = note.unwrap();
        assert!(
            note.contains("SLURM_CPUS_PER_TASK=4096 is more than the 2 CPUs this process may run on: using 2 threads") && !note.contains("--threads"),
            "{note}"
        );
        let (n, note) = on(Some(100_000), &vars(&[("SLURM_CPUS_PER_TASK", "4096")]), 2);
        assert_eq!(n, Some(2));
        assert!(note.unwrap().contains("the CPUs this process may run on"));
        // without SLURM: the operating system's count
        let (n, note) = on(Some(5), &vars(&[]), 4);
        assert_eq!(n, Some(4));
        assert!(note.unwrap().contains("the CPUs this process may run on"));
        assert_eq!(on(None, &vars(&[]), 4), (None, None));
    }
}
