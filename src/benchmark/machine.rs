//! What a report says about where it was made: the commit and the CPU.
use std::path::Path;
use std::process::Command;

/// `git rev-parse HEAD` of the source tree, with ` (uncommitted changes)` when tracked files
/// other than results and markdown differ from it; `unknown` without git.
pub fn commit(root: &Path) -> String {
    let git = |args: &[&str]| {
        Command::new("git")
            .arg("-C")
            .arg(root)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    match git(&["rev-parse", "HEAD"]) {
        // Results and prose being rewritten (a report, `sim tables`) change no trial.
        Some(hash) if !hash.is_empty() => match git(&["status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)results", ":(exclude)*.md"]) {
            Some(s) if !s.is_empty() => format!("{hash} (uncommitted changes)"),
            _ => hash,
        },
        _ => "unknown".into(),
    }
}

/// The CPU model and the number of logical CPUs, from /proc/cpuinfo; `unknown` elsewhere.
pub fn cpu() -> String {
    let Ok(info) = std::fs::read_to_string("/proc/cpuinfo") else { return "unknown".into() };
    let model = info
        .lines()
        .find_map(|l| l.strip_prefix("model name").and_then(|r| r.split_once(':')).map(|(_, m)| m.trim().to_string()))
        .unwrap_or_else(|| "unknown".into());
    let cpus = info.lines().filter(|l| l.starts_with("processor")).count();
    format!("{model}, {cpus} logical CPUs")
}
