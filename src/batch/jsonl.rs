//! The results file: one JSON object per finished trial, appended and flushed as each trial
//! finishes, so a kill loses nothing already written. Reading checks every line belongs to the
//! expected sweep and detects a half-written last line.
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::sweep::Sweep;
use crate::trial::latency::Latency;
use crate::trial::{StepTimes, TrialResult};

/// A line as written: the sweep, the trial index, `sim run --json`'s fields, the weights used,
/// the trial's wall-clock time and, for a trial that could not run, the error.
#[derive(Debug, Serialize)]
pub struct LineOut<'a> {
    pub sweep: &'a Sweep,
    pub trial: usize,
    #[serde(flatten)]
    pub result: &'a TrialResult,
    pub weights: Option<String>,
    pub wall_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// A line as read back: what resume, merge and the summary need.
#[derive(Debug, Clone, Deserialize)]
pub struct Record {
    pub sweep: Sweep,
    pub trial: usize,
    pub scene: String,
    pub seed: u64,
    pub grasp: String,
    #[serde(default)]
    pub split: Option<String>,
    pub objects: usize,
    pub cleared: usize,
    pub attempts: Vec<AttemptRecord>,
    #[serde(default)]
    pub weights: Option<String>,
    #[serde(default)]
    pub wall_s: f64,
    #[serde(default)]
    pub error: Option<String>,
    /// The simulation failed between attempts and ended the trial early.
    #[serde(default)]
    pub stopped: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct AttemptRecord {
    pub tool: String,
    #[serde(default)]
    pub tool_type: String,
    pub success: bool,
    pub reason: Option<String>,
    pub control_steps: usize,
    pub step_times: StepTimes,
    /// What stopped an unreachable attempt's arm (lines before it have none).
    #[serde(default)]
    pub cause: Option<String>,
    /// Per-step time histograms (lines before them have none).
    #[serde(default)]
    pub latency: Option<Latency>,
}

/// A parsed line with where it came from and its exact text.
#[derive(Debug, Clone)]
pub struct Line {
    pub record: Record,
    pub text: String,
    pub line_no: usize,
}

/// The readable contents of a results file.
#[derive(Debug, Default)]
pub struct Contents {
    pub lines: Vec<Line>,
    /// Byte length of the complete, valid lines (where appending resumes).
    pub valid_len: u64,
    /// Line number of a half-written last line, if there was one.
    pub half_written: Option<usize>,
}

fn at(path: &Path, line_no: usize, msg: impl std::fmt::Display) -> String {
    format!("{}:{line_no}: {msg}", path.display())
}

/// Read `path`. A last line that does not parse (a write cut short) is reported in
/// `half_written`, not an error; any other unreadable line is. With `sweep`, every line must
/// belong to it; trial indices must be in range and appear once.
pub fn read(path: &Path, sweep: Option<&Sweep>) -> Result<Contents, String> {
    if !std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?.is_file() {
        return Err(format!("{}: not a regular file (results go to a file that can be read back and resumed)", path.display()));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut out = Contents::default();
    let mut offset = 0usize;
    let mut seen: BTreeMap<usize, usize> = BTreeMap::new();
    let mut first_sweep: Option<Sweep> = None;
    let chunks: Vec<&[u8]> = bytes.split_inclusive(|&b| b == b'\n').collect();
    for (i, chunk) in chunks.iter().enumerate() {
        let line_no = i + 1;
        let is_last = i + 1 == chunks.len();
        let terminated = chunk.ends_with(b"\n");
        let text = std::str::from_utf8(chunk).map(|s| s.trim_end_matches(['\n', '\r'])).unwrap_or("");
        if text.trim().is_empty() && terminated {
            offset += chunk.len();
            out.valid_len = offset as u64;
            continue;
        }
        let parsed: Result<Record, String> = std::str::from_utf8(chunk)
            .map_err(|e| e.to_string())
            .and_then(|_| serde_json::from_str(text).map_err(|e| e.to_string()));
        let record = match parsed {
            Ok(r) if terminated => r,
            // The last line, cut short (unterminated even if what is there parses) or garbled.
            _ if is_last => {
                out.half_written = Some(line_no);
                break;
            }
            Ok(r) => r,
            Err(e) => return Err(at(path, line_no, format!("not a results line ({e})"))),
        };
        if first_sweep.is_none() {
            first_sweep = Some(sweep.cloned().unwrap_or_else(|| record.sweep.clone()));
        }
        if let Some(s) = &first_sweep {
            if *s != record.sweep {
                let diff = s.difference(&record.sweep).unwrap_or_default();
                return Err(at(path, line_no, format!("line from another sweep ({diff})")));
            }
        }
        if record.trial >= record.sweep.len() {
            return Err(at(path, line_no, format!("trial {} out of range (the sweep has {})", record.trial, record.sweep.len())));
        }
        if let Some(prev) = seen.insert(record.trial, line_no) {
            return Err(at(path, line_no, format!("trial {} already on line {prev}", record.trial)));
        }
        offset += chunk.len();
        out.valid_len = offset as u64;
        out.lines.push(Line { record, text: text.to_string(), line_no });
    }
    Ok(out)
}

/// Appends lines to a results file, one `write` and flush per line. It holds an exclusive lock
/// on the file, so a second process cannot interleave its lines; a write that fails (disk
/// full, file-size limit) is cut back off, leaving only whole lines; SIGINT/SIGTERM wait for a
/// line under way (see `os::signals`).
pub struct Appender {
    file: Mutex<File>,
    pub path: PathBuf,
}

impl Appender {
    /// Open (or create) `path` for appending and lock it.
    pub fn open(path: &Path) -> Result<Appender, String> {
        let err = |e: std::io::Error| format!("{}: {e}", path.display());
        crate::files::create_parent(path).map_err(err)?;
        let file = OpenOptions::new().create(true).read(true).append(true).open(path).map_err(err)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(format!("{}: another sim process is writing these results (the file is locked); wait for it, or pick another --out", path.display()))
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(err(e)),
        }
        Ok(Appender { file: Mutex::new(file), path: path.to_path_buf() })
    }

    /// Cut the file to `len` bytes (dropping a half-written last line).
    pub fn cut_to(&self, len: u64) -> Result<(), String> {
        let f = self.file.lock().unwrap_or_else(|e| e.into_inner());
        let err = |e: std::io::Error| format!("{}: {e}", self.path.display());
        if f.metadata().map_err(err)?.len() != len {
            f.set_len(len).map_err(err)?;
        }
        Ok(())
    }

    pub fn append(&self, line: &str) -> Result<(), String> {
        let mut buf = String::with_capacity(line.len() + 1);
        buf.push_str(line);
        buf.push('\n');
        let _writing = crate::os::signals::Write::begin();
        let mut f = self.file.lock().unwrap_or_else(|e| e.into_inner());
        let err = |e: std::io::Error| format!("{}: {e}", self.path.display());
        let before = f.metadata().map_err(err)?.len();
        match f.write_all(buf.as_bytes()).and_then(|_| f.flush()) {
            Ok(()) => Ok(()),
            Err(e) => {
                // Take back whatever part of the line got written, so the file ends on a whole line.
                let _ = f.set_len(before);
                Err(format!("{}: {e} (the {} trial lines before it are kept; rerun the same command to resume)", self.path.display(), count_lines(&f, before)))
            }
        }
    }
}

/// Newlines in the first `len` bytes of `f`.
fn count_lines(f: &File, len: u64) -> usize {
    use std::io::{Read, Seek};
    let mut f = match f.try_clone() {
        Ok(f) => f,
        Err(_) => return 0,
    };
    let mut buf = Vec::new();
    if f.seek(std::io::SeekFrom::Start(0)).is_err() || f.take(len).read_to_end(&mut buf).is_err() {
        return 0;
    }
    buf.iter().filter(|&&b| b == b'\n').count()
}
