//! The Cornell grasp dataset's layout, read and written.
//!
//! Per image `<prefix>`: `<prefix>d.tiff` (32-bit float depth in metres, as GG-CNN's conversion
//! script writes it) or the original `<prefix>.txt` point cloud, `<prefix>r.png` (colour,
//! optional) and `<prefix>cpos.txt` (positive rectangles: four lines of `x y` per rectangle,
//! x the column). Images are 300×300, or 640×480 as in the real Cornell set, which is cropped to
//! the 300×300 window centred on its rectangles, as GG-CNN does.
use std::path::{Path, PathBuf};

use super::error::{file_err, line_err, DataError};
use super::rect::GraspRect;

/// Side of the images the nets take.
pub const SIDE: usize = 300;
/// The real Cornell set's image size (width, height).
pub const CORNELL_SIZE: (usize, usize) = (640, 480);

/// One labelled image, 300×300, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// File prefix relative to the dataset root (e.g. `pcd0003`, `01/pcd0100`).
    pub id: String,
    /// Metres from the camera; 0 where invalid.
    pub depth: Vec<f32>,
    pub rgb: Option<Vec<u8>>,
    pub rects: Vec<GraspRect>,
    /// The quality map's target per rectangle (`Dataset::quality_from_checks`); empty: 1 each.
    pub rect_quality: Vec<f32>,
}

impl Sample {
    /// The quality map's target for rectangle `i`.
    pub fn quality_of(&self, i: usize) -> f32 {
        self.rect_quality.get(i).copied().unwrap_or(1.0)
    }
}

pub fn depth_path(root: &Path, id: &str) -> PathBuf {
    root.join(format!("{id}d.tiff"))
}
pub fn rgb_path(root: &Path, id: &str) -> PathBuf {
    root.join(format!("{id}r.png"))
}
pub fn cpos_path(root: &Path, id: &str) -> PathBuf {
    root.join(format!("{id}cpos.txt"))
}
pub fn pcd_path(root: &Path, id: &str) -> PathBuf {
    root.join(format!("{id}.txt"))
}

/// Writes one sample (depth, colour if present, rectangles).
pub fn write_sample(root: &Path, s: &Sample) -> Result<(), DataError> {
    write_depth_tiff(&depth_path(root, &s.id), &s.depth, SIDE, SIDE)?;
    if let Some(rgb) = &s.rgb {
        let p = rgb_path(root, &s.id);
        image::save_buffer(&p, rgb, SIDE as u32, SIDE as u32, image::ExtendedColorType::Rgb8).map_err(|e| file_err(&p, e))?;
    }
    write_cpos(&cpos_path(root, &s.id), &s.rects)
}

pub fn write_cpos(path: &Path, rects: &[GraspRect]) -> Result<(), DataError> {
    let mut text = String::new();
    for r in rects {
        for (row, col) in r.corners() {
            text.push_str(&format!("{col:.3} {row:.3}\n"));
        }
    }
    std::fs::write(path, text).map_err(|e| file_err(path, e))
}

pub fn write_depth_tiff(path: &Path, depth: &[f32], w: usize, h: usize) -> Result<(), DataError> {
    let f = std::fs::File::create(path).map_err(|e| file_err(path, e))?;
    let mut enc = tiff::encoder::TiffEncoder::new(std::io::BufWriter::new(f)).map_err(|e| file_err(path, e))?;
    enc.write_image::<tiff::encoder::colortype::Gray32Float>(w as u32, h as u32, depth).map_err(|e| file_err(path, e))
}

/// Reads a float (or 16-bit millimetre) depth TIFF: (values in metres, width, height).
pub fn read_depth_tiff(path: &Path) -> Result<(Vec<f32>, usize, usize), DataError> {
    let f = std::fs::File::open(path).map_err(|e| file_err(path, e))?;
    let mut dec = tiff::decoder::Decoder::new(std::io::BufReader::new(f)).map_err(|e| file_err(path, format!("not a TIFF image: {e}")))?;
    let (w, h) = dec.dimensions().map_err(|e| file_err(path, e))?;
    let data = match dec.read_image().map_err(|e| file_err(path, format!("cannot decode: {e}")))? {
        tiff::decoder::DecodingResult::F32(v) => v,
        tiff::decoder::DecodingResult::F64(v) => v.into_iter().map(|x| x as f32).collect(),
        tiff::decoder::DecodingResult::U16(v) => v.into_iter().map(|x| x as f32 / 1000.0).collect(),
        _ => return Err(file_err(path, "depth TIFF must be 32/64-bit float (metres) or 16-bit (mm), single channel")),
    };
    if data.len() != (w * h) as usize {
        return Err(file_err(path, format!("{} values for a {w}x{h} image (not single-channel?)", data.len())));
    }
    Ok((data, w as usize, h as usize))
}

/// Reads Cornell's ASCII point cloud (`x y z rgb index` per point, millimetres, index = row ×
/// 640 + column) into a 640×480 depth image of each point's distance, in metres.
pub fn read_pcd(path: &Path) -> Result<Vec<f32>, DataError> {
    let text = std::fs::read_to_string(path).map_err(|e| file_err(path, e))?;
    let (w, h) = CORNELL_SIZE;
    let mut depth = vec![0.0f32; w * h];
    let mut in_data = false;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if !in_data {
            // The PCD header ends with its DATA line; files without a header start with points.
            if t.starts_with("DATA") {
                in_data = true;
                continue;
            }
            if t.is_empty() || t.starts_with('#') || t.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
                continue;
            }
            in_data = true;
        }
        if t.is_empty() {
            continue;
        }
        let f: Vec<&str> = t.split_whitespace().collect();
        if f.len() != 5 {
            return Err(line_err(path, i + 1, format!("expected 5 fields (x y z rgb index), found {}", f.len())));
        }
        let num = |s: &str| s.parse::<f64>().map_err(|_| line_err(path, i + 1, format!("'{s}' is not a number")));
        let (x, y, z) = (num(f[0])?, num(f[1])?, num(f[2])?);
        let idx = num(f[4])? as usize;
        if idx >= w * h {
            return Err(line_err(path, i + 1, format!("pixel index {idx} outside a 640x480 image")));
        }
        depth[idx] = ((x * x + y * y + z * z).sqrt() / 1000.0) as f32;
    }
    Ok(depth)
}

/// Parses `cpos.txt`: four `x y` lines per rectangle.
pub fn read_cpos(path: &Path) -> Result<Vec<GraspRect>, DataError> {
    let text = std::fs::read_to_string(path).map_err(|e| file_err(path, e))?;
    let mut rects = Vec::new();
    let mut corners: Vec<(f32, f32)> = Vec::new();
    let mut last = 0;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() {
            continue;
        }
        last = i + 1;
        let f: Vec<&str> = t.split_whitespace().collect();
        if f.len() != 2 {
            return Err(line_err(path, i + 1, format!("expected two numbers 'x y', found '{t}'")));
        }
        let num = |s: &str| s.parse::<f32>().ok().filter(|v| v.is_finite());
        let (Some(x), Some(y)) = (num(f[0]), num(f[1])) else {
            return Err(line_err(path, i + 1, format!("not numeric: '{t}'")));
        };
        corners.push((y, x));
        if corners.len() == 4 {
            let c = [corners[0], corners[1], corners[2], corners[3]];
            rects.push(GraspRect::from_corners(&c));
            corners.clear();
        }
    }
    if !corners.is_empty() {
        return Err(line_err(path, last, format!("rectangle with {} corner(s); each needs four lines", corners.len())));
    }
    Ok(rects)
}

/// Every file under `root` (any depth of subdirectories), as paths relative to it, sorted.
pub fn files(root: &Path) -> Result<Vec<PathBuf>, DataError> {
    if !root.is_dir() {
        return Err(file_err(root, "not a directory"));
    }
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).map_err(|e| file_err(&dir, e))? {
            let p = e.map_err(|e| file_err(&dir, e))?.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(root).expect("walked from root").to_path_buf());
            }
        }
    }
    out.sort();
    Ok(out)
}

/// The sample prefixes among `files` (relative paths) whose names end in one of `suffixes`,
/// sorted and unique: `a/pcd0001cpos.txt` with suffix `cpos.txt` gives `a/pcd0001`.
pub fn prefixes(files: &[PathBuf], suffixes: &[&str]) -> Vec<String> {
    let mut ids: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let name = f.file_name()?.to_str()?;
            let prefix = suffixes.iter().find_map(|s| name.strip_suffix(s))?;
            Some(f.with_file_name(prefix).to_string_lossy().into_owned())
        })
        .collect();
    ids.sort();
    ids.dedup();
    ids
}

/// Sample prefixes of the Cornell layout among `files`.
pub fn list(files: &[PathBuf]) -> Vec<String> {
    prefixes(files, &["d.tiff", "cpos.txt"])
}

/// Reads one sample, cropping Cornell-sized images to 300×300 around their rectangles.
pub fn read_sample(root: &Path, id: &str) -> Result<Sample, DataError> {
    let cpos = cpos_path(root, id);
    if !cpos.exists() {
        return Err(file_err(&cpos, "missing (every image needs its positive rectangles)"));
    }
    let rects = read_cpos(&cpos)?;
    let dp = depth_path(root, id);
    let (depth, w, h, src) = if dp.exists() {
        let (d, w, h) = read_depth_tiff(&dp)?;
        (d, w, h, dp)
    } else {
        let pp = pcd_path(root, id);
        if !pp.exists() {
            return Err(file_err(&dp, "missing (and no point cloud at the same prefix)"));
        }
        let (w, h) = CORNELL_SIZE;
        (read_pcd(&pp)?, w, h, pp)
    };
    if (w, h) != (SIDE, SIDE) && (w, h) != CORNELL_SIZE {
        return Err(file_err(&src, format!("image is {w}x{h}; expected {SIDE}x{SIDE} or Cornell's 640x480")));
    }
    let rp = rgb_path(root, id);
    let rgb = if rp.exists() {
        let img = image::open(&rp).map_err(|e| file_err(&rp, e))?.to_rgb8();
        if (img.width() as usize, img.height() as usize) != (w, h) {
            return Err(file_err(&rp, format!("colour image is {}x{}, depth is {w}x{h}", img.width(), img.height())));
        }
        Some(img.into_raw())
    } else {
        None
    };
    let (r0, c0) = crop_origin(&rects, w, h);
    let mut sample = Sample { id: id.to_string(), depth: crop(&depth, w, r0, c0, 1), rgb: rgb.map(|v| crop(&v, w, r0, c0, 3)), rects, rect_quality: Vec::new() };
    for r in &mut sample.rects {
        r.row -= r0 as f32;
        r.col -= c0 as f32;
    }
    Ok(sample)
}

/// Top-left of the 300×300 window centred on the rectangles (GG-CNN's Cornell crop).
fn crop_origin(rects: &[GraspRect], w: usize, h: usize) -> (usize, usize) {
    if (w, h) == (SIDE, SIDE) || rects.is_empty() {
        return ((h - SIDE) / 2, (w - SIDE) / 2);
    }
    let n = rects.len() as f32;
    let cr = rects.iter().map(|r| r.row).sum::<f32>() / n;
    let cc = rects.iter().map(|r| r.col).sum::<f32>() / n;
    let r0 = (cr - SIDE as f32 / 2.0).round().clamp(0.0, (h - SIDE) as f32) as usize;
    let c0 = (cc - SIDE as f32 / 2.0).round().clamp(0.0, (w - SIDE) as f32) as usize;
    (r0, c0)
}

fn crop<T: Copy>(img: &[T], w: usize, r0: usize, c0: usize, ch: usize) -> Vec<T> {
    let mut out = Vec::with_capacity(SIDE * SIDE * ch);
    for r in r0..r0 + SIDE {
        out.extend_from_slice(&img[(r * w + c0) * ch..(r * w + c0 + SIDE) * ch]);
    }
    out
}
