//! The graded set's grid (paper 003's EGAD figure as a table): first-attempt success per
//! object, rows grasp difficulty A–G, columns shape complexity 0–6, with each level's total
//! and its Wilson 95 % interval. Trials that ended in an error are left out and counted; a
//! trial that found nothing to aim at counts for the object its seed put on the table.
use std::collections::BTreeMap;
use std::fmt::Write;

use crate::batch::jsonl::Record;
use crate::batch::summary::Rate;
use crate::scenes::{layout, SceneOptions};
use crate::tools::graded::{levels, LEVELS};
use crate::tools::Split;

/// (successes, tries) per difficulty × complexity cell.
type Cells = [[(usize, usize); LEVELS]; LEVELS];

/// One table per grasp source among `records` of single objects from the graded split (the
/// `graded` scene, or `single --split graded`); None when there are none.
pub fn graded_grid(name: &str, records: &[Record]) -> Option<String> {
    let graded = Some(Split::Graded.as_str());
    let mut by_source: BTreeMap<&str, (Cells, usize)> = BTreeMap::new();
    for r in records.iter().filter(|r| r.split.as_deref() == graded && r.objects == 1) {
        let (cells, errors) = by_source.entry(&r.grasp).or_insert(([[(0, 0); LEVELS]; LEVELS], 0));
        let Some(first) = r.attempts.first().filter(|_| r.error.is_none()) else {
            *errors += 1;
            continue;
        };
        if let Some((d, c)) = object_of(r, &first.tool).as_deref().and_then(levels) {
            cells[d][c].0 += first.success as usize;
            cells[d][c].1 += 1;
        }
    }
    if by_source.is_empty() {
        return None;
    }
    let mut o = String::new();
    for (source, (cells, errors)) in by_source {
        let total = |f: &dyn Fn(usize, usize) -> bool| {
            let mut k = (0, 0);
            for (d, row) in cells.iter().enumerate() {
                for (c, cell) in row.iter().enumerate() {
                    if f(d, c) {
                        k = (k.0 + cell.0, k.1 + cell.1);
                    }
                }
            }
            Rate::new(k.0, k.1)
        };
        let errs = if errors > 0 { format!(", {errors} trials ended in an error (left out)") } else { String::new() };
        writeln!(o, "\n`{name}`, `{source}`: first-attempt success per object (difficulty × complexity){errs}:\n").unwrap();
        o.push_str("| difficulty \\ complexity |");
        for c in 0..LEVELS {
            write!(o, " {c} |").unwrap();
        }
        o.push_str(" all | 95 % CI |\n|---|");
        o.push_str(&"---|".repeat(LEVELS + 2));
        o.push('\n');
        for (d, row) in cells.iter().enumerate() {
            write!(o, "| {} |", (b'A' + d as u8) as char).unwrap();
            for (k, n) in row {
                write!(o, " {k}/{n} |").unwrap();
            }
            let r = total(&|dd, _| dd == d);
            writeln!(o, " {} | {} |", percent(&r), interval(&r)).unwrap();
        }
        o.push_str("| all |");
        for c in 0..LEVELS {
            write!(o, " {} |", percent(&total(&|_, cc| cc == c))).unwrap();
        }
        let all = total(&|_, _| true);
        writeln!(o, " {} | {} |", percent(&all), interval(&all)).unwrap();
    }
    Some(o)
}

/// The object a trial tried: the attempt's target, or, where it found none to aim at
/// (`no_grasp`), the scene's one object, which its seed decides.
fn object_of(r: &Record, tool: &str) -> Option<String> {
    if !tool.is_empty() {
        return Some(tool.to_string());
    }
    let split: Option<Split> = r.split.as_deref().and_then(|s| serde_json::from_value(serde_json::Value::String(s.into())).ok());
    let opts = SceneOptions { split, ..Default::default() };
    layout(&r.scene, r.seed, &opts).ok().and_then(|s| s.objects.first().map(|o| o.tool.clone()))
}

fn percent(r: &Rate) -> String {
    if r.n == 0 {
        "—".into()
    } else {
        format!("{:.0} %", 100.0 * r.rate)
    }
}

fn interval(r: &Rate) -> String {
    if r.n == 0 {
        "—".into()
    } else {
        format!("[{:.2}, {:.2}]", r.lo, r.hi)
    }
}
