//! The summary as files: CSV tables, a markdown report and a PNG chart of success per tool
//! type per net (with Wilson 95% whiskers), drawn with the `image` crate.
use std::fmt::Write;
use std::path::{Path, PathBuf};

use image::{Rgb, RgbImage};

use crate::images::font::{draw_text, text_width};
use crate::trial::latency::STAGES;
use super::summary::{Key, Summary};

/// Where the report files of `prefix` go: PREFIX.csv (success), PREFIX_clutter.csv,
/// PREFIX_failures.csv, PREFIX_timing.csv, PREFIX.md, PREFIX.png.
pub struct ReportPaths {
    pub success_csv: PathBuf,
    pub clutter_csv: PathBuf,
    pub failures_csv: PathBuf,
    pub timing_csv: PathBuf,
    pub markdown: PathBuf,
    pub chart: PathBuf,
}

impl ReportPaths {
    /// Next to a results file: `results.jsonl` → `results.csv`, `results.md`, ...
    pub fn beside(results: &Path) -> ReportPaths {
        let stem = results.file_stem().map_or("results".into(), |s| s.to_string_lossy().into_owned());
        let dir = results.parent().unwrap_or(Path::new(""));
        ReportPaths::with_prefix(&dir.join(stem))
    }

    pub fn with_prefix(prefix: &Path) -> ReportPaths {
        let p = |suffix: &str| {
            let mut s = prefix.as_os_str().to_owned();
            s.push(suffix);
            PathBuf::from(s)
        };
        ReportPaths {
            success_csv: p(".csv"),
            clutter_csv: p("_clutter.csv"),
            failures_csv: p("_failures.csv"),
            timing_csv: p("_timing.csv"),
            markdown: p(".md"),
            chart: p(".png"),
        }
    }

    pub fn all(&self) -> [&Path; 6] {
        [&self.success_csv, &self.clutter_csv, &self.failures_csv, &self.timing_csv, &self.markdown, &self.chart]
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

pub fn success_csv(s: &Summary) -> String {
    let mut o = String::from("net,scene,split,settings,tool_type,successes,attempts,rate,ci95_lo,ci95_hi\n");
    for r in &s.success {
        writeln!(
            o,
            "{},{},{},{},{},{},{},{:.6},{:.6},{:.6}",
            csv_field(&r.key.net),
            csv_field(&r.key.scene),
            csv_field(&r.key.split),
            csv_field(&s.settings_field(&r.key)),
            csv_field(&r.tool_type),
            r.rate.k,
            r.rate.n,
            r.rate.rate,
            r.rate.lo,
            r.rate.hi
        )
        .unwrap();
    }
    o
}

pub fn clutter_csv(s: &Summary) -> String {
    let mut o = String::from("net,scene,split,settings,trials,objects,cleared,clearance,ci95_lo,ci95_hi,attempts,attempts_per_object\n");
    for c in &s.clutter {
        writeln!(
            o,
            "{},{},{},{},{},{},{},{:.6},{:.6},{:.6},{},{:.6}",
            csv_field(&c.key.net),
            csv_field(&c.key.scene),
            csv_field(&c.key.split),
            csv_field(&s.settings_field(&c.key)),
            c.trials,
            c.clearance.n,
            c.clearance.k,
            c.clearance.rate,
            c.clearance.lo,
            c.clearance.hi,
            c.attempts,
            c.attempts_per_object
        )
        .unwrap();
    }
    o
}

pub fn failures_csv(s: &Summary) -> String {
    let mut o = String::from("net,scene,split,settings,reason,count\n");
    for (k, reasons) in &s.failures {
        for (reason, n) in reasons {
            let (net, scene, split, settings) = (csv_field(&k.net), csv_field(&k.scene), csv_field(&k.split), csv_field(&s.settings_field(k)));
            writeln!(o, "{net},{scene},{split},{settings},{},{n}", csv_field(reason)).unwrap();
        }
    }
    o
}

pub fn timing_csv(s: &Summary) -> String {
    let mut o = String::from(
        "net,scene,split,settings,control_steps,step_ms,render_ms,grasp_source_ms,control_ms,physics_ms,\
         approach_steps,step_p50_ms,step_p95_ms,step_max_ms,source_steps,source_p50_ms,source_p95_ms,source_max_ms",
    );
    for stage in STAGES {
        write!(o, ",{stage}_steps,{stage}_p50_ms,{stage}_p95_ms,{stage}_max_ms").unwrap();
    }
    o.push('\n');
    let dist = |p: Option<crate::trial::latency::Percentiles>| match p {
        Some(p) => format!("{},{:.4},{:.4},{:.4}", p.count, p.p50, p.p95, p.max),
        None => ",,,".into(),
    };
    for t in &s.timing {
        write!(
            o,
            "{},{},{},{},{},{:.4},{:.4},{:.4},{:.4},{:.4},{},{}",
            csv_field(&t.key.net),
            csv_field(&t.key.scene),
            csv_field(&t.key.split),
            csv_field(&s.settings_field(&t.key)),
            t.control_steps,
            t.total_ms(),
            t.render_ms,
            t.grasp_source_ms,
            t.control_ms,
            t.physics_ms,
            dist(t.step),
            dist(t.source)
        )
        .unwrap();
        for p in t.stages {
            write!(o, ",{}", dist(p)).unwrap();
        }
        o.push('\n');
    }
    o
}

pub fn markdown(s: &Summary, sources: &[String], chart_name: &str) -> String {
    markdown_with(s, sources, chart_name, "# Batch trial report\n\n")
}

/// The markdown report after `preamble` (a title and whatever the caller adds).
pub fn markdown_with(s: &Summary, sources: &[String], chart_name: &str, preamble: &str) -> String {
    let mut o = String::from(preamble);
    writeln!(o, "Results: {}. {} trials, {} could not run.\n", sources.join(", "), s.trials, s.errors).unwrap();
    let common = s.common_settings();
    if !common.is_empty() {
        writeln!(o, "Settings of every row: {}.\n", common.join(", ")).unwrap();
    }
    writeln!(o, "![success per tool type per net]({chart_name})\n").unwrap();
    o.push_str("## Success per attempt (Wilson 95% interval)\n\n| net | scene | split | tool type | successes / attempts | rate | 95% CI |\n|---|---|---|---|---|---|---|\n");
    for r in &s.success {
        let ty = if r.tool_type == "all" { "**all**".to_string() } else { r.tool_type.clone() };
        writeln!(
            o,
            "| {} | {} | {} | {ty} | {}/{} | {:.3} | [{:.3}, {:.3}] |",
            s.label(&r.key),
            r.key.scene,
            r.key.split,
            r.rate.k,
            r.rate.n,
            r.rate.rate,
            r.rate.lo,
            r.rate.hi
        )
        .unwrap();
    }
    if !s.clutter.is_empty() {
        o.push_str("\n## Clutter\n\n| net | split | trials | cleared / tools | clearance | 95% CI | attempts | attempts per object |\n|---|---|---|---|---|---|---|---|\n");
        for c in &s.clutter {
            writeln!(
                o,
                "| {} | {} | {} | {}/{} | {:.3} | [{:.3}, {:.3}] | {} | {:.2} |",
                s.label(&c.key),
                c.key.split,
                c.trials,
                c.clearance.k,
                c.clearance.n,
                c.clearance.rate,
                c.clearance.lo,
                c.clearance.hi,
                c.attempts,
                c.attempts_per_object
            )
            .unwrap();
        }
    }
    o.push_str("\n## Failure reasons\n\n| net | scene | split | reason | count |\n|---|---|---|---|---|\n");
    for (k, reasons) in &s.failures {
        let net = s.label(k);
        if reasons.is_empty() {
            writeln!(o, "| {net} | {} | {} | none | 0 |", k.scene, k.split).unwrap();
        }
        for (reason, n) in reasons {
            writeln!(o, "| {net} | {} | {} | {reason} | {n} |", k.scene, k.split).unwrap();
        }
    }
    o.push_str(
        "\n## Control step (wall clock, ms)\n\nMean over all control steps and its parts; p50 / p95 / max over the approach \
         steps (which sense, perceive and act), and of the grasp source's time on the steps that ran it.\n\n\
         | net | scene | split | steps | mean | render | grasp source | control | physics | approach step p50 / p95 / max | grasp source p50 / p95 / max |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for t in &s.timing {
        writeln!(
            o,
            "| {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.3} | {:.2} | {} | {} |",
            s.label(&t.key),
            t.key.scene,
            t.key.split,
            t.control_steps,
            t.total_ms(),
            t.render_ms,
            t.grasp_source_ms,
            t.control_ms,
            t.physics_ms,
            super::summary::show_percentiles(t.step),
            super::summary::show_percentiles(t.source)
        )
        .unwrap();
    }
    if s.timing.iter().any(|t| t.stages.iter().any(Option::is_some)) {
        o.push_str(
            "\n## Control step by stage (wall clock, ms, p50 / p95 / max)\n\nOver the approach steps: render (camera and \
             sensor model), net (the grasp source's maps) and placement (peaks, pad fit, selection) on the steps that ran \
             the source, control (the approach's target pose), physics (the resolved-rate controller and MuJoCo's step).\n\n\
             | net | scene | split | render | net | placement | control | physics |\n|---|---|---|---|---|---|---|---|\n",
        );
        for t in &s.timing {
            let [r, n, p, c, ph] = t.stages.map(super::summary::show_percentiles);
            writeln!(o, "| {} | {} | {} | {r} | {n} | {p} | {c} | {ph} |", s.label(&t.key), t.key.scene, t.key.split).unwrap();
        }
    }
    o
}

const PALETTE: [[u8; 3]; 8] =
    [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189], [140, 86, 75], [227, 119, 194], [127, 127, 127]];

fn fill(img: &mut RgbImage, x0: i64, y0: i64, x1: i64, y1: i64, c: [u8; 3]) {
    let (w, h) = (img.width() as i64, img.height() as i64);
    for y in y0.max(0)..y1.min(h) {
        for x in x0.max(0)..x1.min(w) {
            img.put_pixel(x as u32, y as u32, Rgb(c));
        }
    }
}

/// Bars of success per tool type, one colour per series (net, or net scene/split when the
/// results hold several scenes or splits), with Wilson 95% whiskers.
pub fn chart(s: &Summary) -> RgbImage {
    let mut series: Vec<Key> = Vec::new();
    let mut types: Vec<String> = vec!["all".into()];
    for r in &s.success {
        if !series.contains(&r.key) {
            series.push(r.key.clone());
        }
        // Attempts that aimed at no tool are not a tool type: the tables list them, the chart not.
        if !types.contains(&r.tool_type) && r.tool_type != super::summary::NO_TARGET {
            types.push(r.tool_type.clone());
        }
    }
    let multi = series.iter().any(|k| (&k.scene, &k.split) != (&series[0].scene, &series[0].split));
    let label = |k: &Key| if multi { format!("{} {}/{}", s.label(k), k.scene, k.split) } else { s.label(k) };
    let n_series = series.len().max(1) as i64;
    let bar_w = 14i64;
    let group_w = (n_series * bar_w + 16).max(128);
    let (left, right, top, plot_h) = (56i64, 20i64, 40 + 14 * n_series, 300i64);
    let bottom = 40i64;
    let title = if multi {
        "success per tool type".to_string()
    } else {
        format!("success per tool type, {} {}", series.first().map_or("", |k| &k.scene), series.first().map_or("", |k| &k.split))
    };
    let width = (left + group_w * types.len() as i64 + right).max(left + text_width(&title, 2) as i64 + right);
    let height = top + plot_h + bottom;
    let mut img = RgbImage::from_pixel(width as u32, height as u32, Rgb([255, 255, 255]));
    draw_text(&mut img, left, 8, &title, 2, [0, 0, 0]);
    for (i, k) in series.iter().enumerate() {
        let y = 30 + 14 * i as i64;
        fill(&mut img, left, y, left + 10, y + 10, PALETTE[i % PALETTE.len()]);
        draw_text(&mut img, left + 16, y + 2, &label(k), 1, [0, 0, 0]);
    }
    let y_of = |v: f64| top + plot_h - (v.clamp(0.0, 1.0) * plot_h as f64).round() as i64;
    for tick in 0..=4 {
        let v = tick as f64 / 4.0;
        let y = y_of(v);
        fill(&mut img, left, y, width - right, y + 1, if tick == 0 { [0, 0, 0] } else { [220, 220, 220] });
        let t = format!("{v:.2}");
        draw_text(&mut img, left - 6 - text_width(&t, 1) as i64, y - 3, &t, 1, [0, 0, 0]);
    }
    fill(&mut img, left, top, left + 1, top + plot_h + 1, [0, 0, 0]);
    for (g, ty) in types.iter().enumerate() {
        let gx = left + group_w * g as i64;
        let x0 = gx + (group_w - n_series * bar_w) / 2;
        for (i, k) in series.iter().enumerate() {
            let Some(r) = s.success.iter().find(|r| &r.key == k && &r.tool_type == ty) else { continue };
            let x = x0 + bar_w * i as i64;
            fill(&mut img, x + 1, y_of(r.rate.rate), x + bar_w - 1, y_of(0.0), PALETTE[i % PALETTE.len()]);
            let cx = x + bar_w / 2;
            let (ylo, yhi) = (y_of(r.rate.lo), y_of(r.rate.hi));
            fill(&mut img, cx, yhi, cx + 1, ylo + 1, [0, 0, 0]);
            fill(&mut img, cx - 3, yhi, cx + 4, yhi + 1, [0, 0, 0]);
            fill(&mut img, cx - 3, ylo, cx + 4, ylo + 1, [0, 0, 0]);
        }
        // Tool type under its group, split at '_' over two lines if long.
        let lines: Vec<String> = if text_width(ty, 1) as i64 > group_w - 4 {
            match ty.split_once('_') {
                Some((a, b)) => vec![a.into(), b.into()],
                None => vec![ty.clone()],
            }
        } else {
            vec![ty.clone()]
        };
        for (l, t) in lines.iter().enumerate() {
            let tx = gx + (group_w - text_width(t, 1) as i64) / 2;
            draw_text(&mut img, tx, top + plot_h + 8 + 10 * l as i64, t, 1, [0, 0, 0]);
        }
    }
    img
}

/// Write the CSV tables, the markdown report and the chart; returns the files written.
pub fn write_all(s: &Summary, sources: &[String], paths: &ReportPaths) -> Result<Vec<PathBuf>, String> {
    write_all_with(s, sources, paths, "# Batch trial report\n\n")
}

/// `write_all` with the markdown report starting with `preamble`.
pub fn write_all_with(s: &Summary, sources: &[String], paths: &ReportPaths, preamble: &str) -> Result<Vec<PathBuf>, String> {
    let chart_name = paths.chart.file_name().map_or("chart.png".into(), |n| n.to_string_lossy().into_owned());
    let write = |p: &Path, text: String| crate::files::write(p, text).map_err(|e| format!("{}: {e}", p.display()));
    write(&paths.success_csv, success_csv(s))?;
    write(&paths.clutter_csv, clutter_csv(s))?;
    write(&paths.failures_csv, failures_csv(s))?;
    write(&paths.timing_csv, timing_csv(s))?;
    write(&paths.markdown, markdown_with(s, sources, &chart_name, preamble))?;
    chart(s).save(&paths.chart).map_err(|e| format!("{}: {e}", paths.chart.display()))?;
    Ok(paths.all().iter().map(|p| p.to_path_buf()).collect())
}
