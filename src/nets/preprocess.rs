//! Depth pre-processing as GG-CNN does it: in-paint invalid pixels, subtract the mean, clip.

/// True for pixels a depth camera reports as missing.
fn invalid(v: f32) -> bool {
    !v.is_finite() || v <= 0.0
}

/// Fills invalid pixels (NaN, ±inf, ≤ 0) from their valid neighbours, peeling inwards one
/// ring at a time (each filled pixel gets the mean of its already-valid 8-neighbours). A stand-in
/// for OpenCV's in-painting that needs no native library; an image with no valid pixel becomes 0.
pub fn inpaint(depth: &[f32], h: usize, w: usize) -> Vec<f32> {
    let mut d: Vec<f32> = depth.to_vec();
    let mut valid: Vec<bool> = d.iter().map(|&v| !invalid(v)).collect();
    let mut todo: Vec<usize> = (0..h * w).filter(|&i| !valid[i]).collect();
    if todo.len() == h * w {
        return vec![0.0; h * w];
    }
    while !todo.is_empty() {
        let mut filled = Vec::new();
        let mut rest = Vec::new();
        for &i in &todo {
            let (r, c) = ((i / w) as isize, (i % w) as isize);
            let (mut sum, mut n) = (0.0f32, 0u32);
            for dr in -1..=1isize {
                for dc in -1..=1isize {
                    let (rr, cc) = (r + dr, c + dc);
                    if rr < 0 || cc < 0 || rr >= h as isize || cc >= w as isize {
                        continue;
                    }
                    let j = rr as usize * w + cc as usize;
                    if valid[j] {
                        sum += d[j];
                        n += 1;
                    }
                }
            }
            if n > 0 {
                filled.push((i, sum / n as f32));
            } else {
                rest.push(i);
            }
        }
        for (i, v) in filled {
            d[i] = v;
            valid[i] = true;
        }
        todo = rest;
    }
    d
}

/// Network input from a row-major `side`×`side` depth image in metres: in-painted, mean
/// subtracted, clipped to [-1, 1].
pub fn prepare(depth: &[f32], side: usize) -> Vec<f32> {
    let mut d = inpaint(depth, side, side);
    let mean = d.iter().map(|&v| v as f64).sum::<f64>() / d.len().max(1) as f64;
    for v in &mut d {
        *v = (*v - mean as f32).clamp(-1.0, 1.0);
    }
    d
}
