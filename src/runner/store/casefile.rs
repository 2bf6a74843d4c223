//! The files of one case's folder: its samples.csv (appended sample by sample through a
//! [`Journal`], rewritten sorted when the case is done) and the files beside it.

use super::csv::{Row, csv_bytes, parse_rows_checked};
use super::{CaseIdentity, StoreError, io, write_atomic};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The files of one case's folder.
pub struct CaseFile {
    dir: PathBuf,
}

/// An open `samples.csv` that rows are appended to.
pub struct Journal {
    out: Box<dyn Write + Send>,
    path: PathBuf,
}

impl Journal {
    /// A journal that appends to `out` (the file, or in tests a writer that fails like a
    /// full disk); `path` names it in messages.
    pub fn new(out: Box<dyn Write + Send>, path: &Path) -> Journal {
        Journal {
            out,
            path: path.to_path_buf(),
        }
    }

    /// Append one row and flush it to the operating system (one write call per row).
    pub fn append(&mut self, row: &Row) -> Result<(), StoreError> {
        let mut line = row.line.clone();
        line.push('\n');
        super::hooks::write_all(&mut self.out, line.as_bytes())
            .map_err(io("cannot append to", &self.path))?;
        self.out.flush().map_err(io("cannot flush", &self.path))
    }
}

impl CaseFile {
    /// The files of the case folder `dir`.
    pub fn new(dir: &Path) -> CaseFile {
        CaseFile {
            dir: dir.to_path_buf(),
        }
    }
    /// Path of the samples file, `samples.csv`.
    pub fn csv(&self) -> PathBuf {
        self.dir.join(super::names::SAMPLES)
    }
    /// Path of the case's identity file, `run.json`.
    pub fn run_json(&self) -> PathBuf {
        self.dir.join(super::names::RUN_JSON)
    }

    /// What the folder's saved samples are (its run.json), if it has any.
    pub fn read_identity(&self) -> Result<Option<CaseIdentity>, StoreError> {
        let p = self.run_json();
        if !p.exists() {
            return Ok(None);
        }
        let text = super::read::text(&p)?;
        let id: CaseIdentity = serde_json::from_str(&text).map_err(|e| StoreError::NotOurs {
            path: p.display().to_string(),
            what: "not a wearwork run description".into(),
            detail: e.to_string(),
        })?;
        super::read::check_identity(&p, &id)?;
        Ok(Some(id))
    }

    /// Whether the folder holds saved rows of a run (an identity and at least one row).
    pub fn has_rows(&self) -> Result<bool, StoreError> {
        if self.read_identity()?.is_none() {
            return Ok(false);
        }
        let p = self.csv();
        if !p.exists() {
            return Ok(false);
        }
        let bytes = super::read::bytes(&p)?;
        Ok(String::from_utf8_lossy(&bytes)
            .lines()
            .skip(1)
            .any(|l| !l.trim().is_empty()))
    }

    /// Whether the folder holds an interrupted run (rows fewer than planned, or unsorted).
    pub fn has_unfinished(&self) -> Result<bool, StoreError> {
        let Some(id) = self.read_identity()? else {
            return Ok(false);
        };
        let p = self.csv();
        if !p.exists() {
            return Ok(true);
        }
        // (damaged text is reported by the resume that reads it line by line)
        let bytes = super::read::bytes(&p)?;
        let text = String::from_utf8_lossy(&bytes);
        let expected = (0..id.samples)
            .filter(|i| id.shard.is_none_or(|s| s.contains(*i)))
            .count();
        let rows = text.lines().count().saturating_sub(1);
        let sorted = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().and_then(|s| s.parse::<u64>().ok()))
            .collect::<Option<Vec<u64>>>()
            .is_some_and(|v| v.windows(2).all(|w| w[0] < w[1]));
        Ok(rows != expected || !sorted || !text.ends_with('\n'))
    }

    /// Start afresh: an empty CSV with its header, then the identity. In this order, a crash
    /// between the two writes cannot leave old rows under a new identity (they would be
    /// taken as samples of the new run on resume): it leaves an empty CSV instead.
    pub fn start(&self, id: &CaseIdentity) -> Result<(), StoreError> {
        write_atomic(&self.csv(), (id.columns.join(",") + "\n").as_bytes())?;
        write_atomic(&self.run_json(), &id.json()?)
    }

    /// Saved rows for a resume, after checking they come from the same study and design.
    /// A last line cut short by an interruption is dropped (its sample runs again); any
    /// other bad line is refused with its line number. The file is rewritten without the
    /// cut line so that appending can go on.
    /// `check` is asked about every row; its Err is reported with the row's line.
    pub fn load(
        &self,
        id: &CaseIdentity,
        check: impl FnMut(&Row) -> Result<(), String>,
    ) -> Result<Vec<Row>, StoreError> {
        let Some(saved) = self.read_identity()? else {
            self.start(id)?;
            return Ok(Vec::new());
        };
        // a folder of another format holds its numbers in other units: never mixed in
        super::check_format(saved.format, &self.run_json())?;
        if let Some(m) = id.mismatch_labelled(&saved, "in this run", "in the saved samples") {
            return Err(StoreError::Mismatch(format!(
                "cannot resume {}: the saved samples come from another run: {m}",
                self.dir.display()
            )));
        }
        if saved.shard != id.shard {
            return Err(StoreError::Mismatch(format!(
                "cannot resume {}: it holds the samples of {}, this run is {}",
                self.dir.display(),
                super::Shard::words(saved.shard),
                super::Shard::words(id.shard)
            )));
        }
        let p = self.csv();
        if !p.exists() {
            self.start(id)?;
            return Ok(Vec::new());
        }
        let text = super::read::text(&p)?;
        // resumed rows are appended to this file: refused before any sample is computed
        super::manifest::refuse_hard_linked(&p, &super::manifest::open_regular(&p)?.0)?;
        let rows = parse_rows_checked(&text, id, &p, check)?;
        let mut out = id.columns.join(",") + "\n";
        for r in &rows {
            out.push_str(&r.line);
            out.push('\n');
        }
        if out != text {
            write_atomic(&p, out.as_bytes())?;
        }
        Ok(rows)
    }

    /// Open the CSV for appending.
    pub fn append(&self) -> Result<Journal, StoreError> {
        let p = self.csv();
        let file = fs::OpenOptions::new()
            .append(true)
            .open(&p)
            .map_err(io("cannot open", &p))?;
        super::manifest::refuse_hard_linked(&p, &file)?;
        Ok(Journal::new(Box::new(file), &p))
    }

    /// The case is done: rewrite the CSV sorted by index.
    pub fn finish(&self, id: &CaseIdentity, rows: &[Row]) -> Result<(), StoreError> {
        // through the one atomic-write path (its fault seam included); the CSV's bytes are
        // one copy of the rows' text, a few hundred bytes per sample
        write_atomic(&self.csv(), &csv_bytes(id, rows))
    }
}
