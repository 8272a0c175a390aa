//! The depth half of the sensor model: exact rendered depth in, what the sensor reports out.
//! Order: range limits, shadows and edges, reflective holes, random holes, axial noise,
//! quantisation (each from the exact depth, so effects do not feed on each other's output).
use super::draw::{Draws, Stream};
use super::spec::{Edges, SensorSpec, Side};
use crate::robot::camera::Intrinsics;

/// What the depth model needs besides the spec: the exact depth and, for reflective holes,
/// each pixel's surface reflectance (0 for matte).
pub struct DepthInput<'a> {
    pub intrinsics: &'a Intrinsics,
    pub exact: &'a [f32],
    pub reflectance: Option<&'a [f32]>,
}

pub fn observe(spec: &SensorSpec, input: &DepthInput, draws: &Draws) -> Vec<f32> {
    let k = input.intrinsics;
    let (w, h) = (k.width, k.height);
    let (lo, hi) = (spec.min_range_m as f32, spec.max_range_m as f32);
    let z0: Vec<f32> = input.exact.iter().map(|&z| if z >= lo && z <= hi { z } else { 0.0 }).collect();
    let mut out = z0.clone();
    if spec.is_ideal() {
        return out;
    }
    match &spec.edges {
        Edges::None => {}
        Edges::StereoShadow { baseline_m, second_imager, jump_m, edge_dropout } => {
            stereo_shadow(&z0, &mut out, w, h, k.fx * baseline_m, *second_imager);
            let edge = draws.stream(Stream::Edge);
            for (i, jump) in jumps(&z0, w, h, *jump_m as f32).into_iter().enumerate() {
                if jump.is_some() && edge.uniform(i) < *edge_dropout {
                    out[i] = 0.0;
                }
            }
        }
        Edges::FlyingPixels { jump_m, probability } => {
            let (edge, mixing) = (draws.stream(Stream::Edge), draws.stream(Stream::Flying));
            for (i, jump) in jumps(&z0, w, h, *jump_m as f32).into_iter().enumerate() {
                if let Some(other) = jump {
                    if edge.uniform(i) < *probability {
                        let t = mixing.uniform(i) as f32;
                        out[i] = z0[i] + t * (other - z0[i]);
                    }
                }
            }
        }
    }
    if let (Some(refl), true) = (input.reflectance, spec.needs_materials()) {
        let s = &spec.specular;
        let b = s.block_px;
        let blocks_per_row = w.div_ceil(b);
        let glints = draws.stream(Stream::Specular);
        for i in 0..w * h {
            if out[i] <= 0.0 || refl[i] <= 0.0 {
                continue;
            }
            let theta = incidence_cos(&z0, k, i).clamp(0.0, 1.0).acos().to_degrees();
            let glint = s.peak * (-0.5 * (theta / s.cone_deg).powi(2)).exp();
            let dark = if theta >= s.grazing_deg { s.grazing * (theta - s.grazing_deg) / (90.0 - s.grazing_deg).max(1e-9) } else { 0.0 };
            let p = (glint + dark).min(1.0) * (refl[i] as f64 / s.reference_reflectance).min(1.0);
            let block = (i / w / b) * blocks_per_row + (i % w) / b;
            if glints.uniform(block) < p {
                out[i] = 0.0;
            }
        }
    }
    if spec.random_dropout > 0.0 {
        let holes = draws.stream(Stream::Dropout);
        for (i, z) in out.iter_mut().enumerate() {
            if holes.uniform(i) < spec.random_dropout {
                *z = 0.0;
            }
        }
    }
    let unit = spec.depth_unit_m;
    let by_angle = matches!(spec.noise, super::spec::Noise::Tof { .. });
    let noise = draws.stream(Stream::Noise);
    for (i, z) in out.iter_mut().enumerate() {
        if *z <= 0.0 {
            continue;
        }
        let theta = if by_angle { incidence_cos(&z0, k, i).clamp(0.0, 1.0).acos() } else { 0.0 };
        let sigma = spec.axial_sigma(*z as f64, theta);
        let mut v = *z as f64 + sigma * noise.normal(i);
        if unit > 0.0 {
            v = (v / unit).round() * unit;
        }
        *z = if v >= spec.min_range_m && v <= spec.max_range_m { v as f32 } else { 0.0 };
    }
    out
}

/// The second imager, `baseline_fx` (f·B, px·m) to one side, sees a pixel's surface unless a
/// nearer surface on that side maps over it: a pixel at column u and depth z appears in the
/// second imager at u ∓ f·B/z. Scanning from the second imager's side, a pixel is hidden when
/// a pixel nearer that side already maps beyond it. The band outside the full sensor's field
/// of view (its left edge) is not modelled: the wrist image is a central crop of the
/// sensor's wider view, so the second imager sees all of it.
fn stereo_shadow(z0: &[f32], out: &mut [f32], w: usize, h: usize, baseline_fx: f64, second: Side) {
    for row in 0..h {
        let line = &z0[row * w..(row + 1) * w];
        match second {
            Side::Right => {
                let mut reach = f64::INFINITY;
                for u in (0..w).rev() {
                    if line[u] <= 0.0 {
                        continue;
                    }
                    let x = u as f64 - baseline_fx / line[u] as f64;
                    if x > reach + 1e-9 {
                        out[row * w + u] = 0.0;
                    } else {
                        reach = x;
                    }
                }
            }
            Side::Left => {
                let mut reach = f64::NEG_INFINITY;
                for u in 0..w {
                    if line[u] <= 0.0 {
                        continue;
                    }
                    let x = u as f64 + baseline_fx / line[u] as f64;
                    if x < reach - 1e-9 {
                        out[row * w + u] = 0.0;
                    } else {
                        reach = x;
                    }
                }
            }
        }
    }
}

/// Per pixel: the depth across the largest jump above `jump` to a 4-neighbour, if any.
fn jumps(z0: &[f32], w: usize, h: usize, jump: f32) -> Vec<Option<f32>> {
    let mut out = vec![None; w * h];
    for row in 0..h {
        for col in 0..w {
            let i = row * w + col;
            let z = z0[i];
            if z <= 0.0 {
                continue;
            }
            let mut best: Option<f32> = None;
            let mut consider = |j: usize| {
                let o = z0[j];
                if o > 0.0 && (o - z).abs() > jump && best.is_none_or(|b| (o - z).abs() > (b - z).abs()) {
                    best = Some(o);
                }
            };
            if col > 0 {
                consider(i - 1);
            }
            if col + 1 < w {
                consider(i + 1);
            }
            if row > 0 {
                consider(i - w);
            }
            if row + 1 < h {
                consider(i + w);
            }
            out[i] = best;
        }
    }
    out
}

/// |cos| of the angle between pixel i's surface normal (from the exact depth, using the
/// smoother side at edges) and its view ray; 1 where it cannot be told.
fn incidence_cos(z0: &[f32], k: &Intrinsics, i: usize) -> f64 {
    let (w, h) = (k.width, k.height);
    let (row, col) = (i / w, i % w);
    if row == 0 || col == 0 || row + 1 >= h || col + 1 >= w || z0[i] <= 0.0 {
        return 1.0;
    }
    let point = |j: usize| {
        let z = z0[j] as f64;
        nalgebra::Vector3::new(((j % w) as f64 - k.cx) / k.fx * z, ((j / w) as f64 - k.cy) / k.fy * z, z)
    };
    let side = |a: usize, b: usize| {
        let (za, zb) = (z0[a], z0[b]);
        match (za > 0.0, zb > 0.0) {
            (true, true) => Some(if (za - z0[i]).abs() <= (zb - z0[i]).abs() { a } else { b }),
            (true, false) => Some(a),
            (false, true) => Some(b),
            _ => None,
        }
    };
    let (Some(jx), Some(jy)) = (side(i - 1, i + 1), side(i - w, i + w)) else { return 1.0 };
    let p = point(i);
    let n = (point(jx) - p).cross(&(point(jy) - p));
    let norm = n.norm() * p.norm();
    if norm > 0.0 {
        (n.dot(&p) / norm).abs()
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nearer_block_shadows_the_background_on_the_far_side_from_the_second_imager() {
        let fx = 362.1;
        let mut z0 = vec![0.45f32; 40];
        for z in &mut z0[20..30] {
            *z = 0.40;
        }
        let mut out = z0.clone();
        stereo_shadow(&z0, &mut out, 40, 1, fx * 0.05, Side::Right);
        // Band ≈ f·B·(1/0.40 − 1/0.45) ≈ 4.8 px, just left of the block.
        let holes: Vec<usize> = (0..40).filter(|&u| out[u] == 0.0).collect();
        assert!(!holes.is_empty() && holes.iter().all(|&u| (15..20).contains(&u)), "{holes:?}");
    }
}
