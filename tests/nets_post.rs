//! Pre- and post-processing.

use graspsim::nets::postprocess::{find_grasps, gaussian_blur, postprocess, GraspCandidate, PeakParams};
use graspsim::nets::preprocess::{inpaint, prepare};

#[test]
fn inpaint_fills_nan_and_zero_from_neighbours() {
    let mut d = vec![0.5f32; 25];
    d[12] = f32::NAN;
    d[0] = 0.0;
    let out = inpaint(&d, 5, 5);
    assert!(out.iter().all(|v| (v - 0.5).abs() < 1e-6), "{out:?}");
    assert_eq!(inpaint(&[f32::NAN; 4], 2, 2), vec![0.0; 4]);
}

#[test]
fn prepare_subtracts_the_mean_and_clips() {
    let mut d = vec![0.6f32; 300 * 300];
    d[0] = 10.0;
    let x = prepare(&d, 300);
    assert!(x.iter().all(|v| (-1.0..=1.0).contains(v)));
    assert_eq!(x[0], 1.0);
    assert!(x[1].abs() < 1e-3);
}

#[test]
fn blur_keeps_constants_and_mass() {
    let c = vec![2.0f32; 40 * 30];
    assert!(gaussian_blur(&c, 30, 40, 2.0).iter().all(|v| (v - 2.0).abs() < 1e-5));
    let mut imp = vec![0.0f32; 41 * 41];
    imp[20 * 41 + 20] = 1.0;
    let b = gaussian_blur(&imp, 41, 41, 1.0);
    assert!((b.iter().sum::<f32>() - 1.0).abs() < 1e-4);
    assert!(b[20 * 41 + 20] > b[20 * 41 + 21]);
}

fn raw_with_peaks(peaks: &[(usize, usize, f32)], angle: f32, width: f32) -> Vec<f32> {
    let s = 300;
    let mut raw = vec![0.0f32; 4 * s * s];
    for &(r, c, q) in peaks {
        for dy in -3i32..=3 {
            for dx in -3i32..=3 {
                let (y, x) = ((r as i32 + dy) as usize, (c as i32 + dx) as usize);
                let v = q * (-((dy * dy + dx * dx) as f32) / 8.0).exp();
                raw[y * s + x] = raw[y * s + x].max(v);
            }
        }
    }
    for i in 0..s * s {
        raw[s * s + i] = (2.0 * angle).cos();
        raw[2 * s * s + i] = (2.0 * angle).sin();
        raw[3 * s * s + i] = width / 150.0;
    }
    raw
}

#[test]
fn postprocess_recovers_angle_and_width() {
    let maps = postprocess(&raw_with_peaks(&[], 0.3, 60.0), 300);
    assert!((maps.angle[150 * 300 + 150] - 0.3).abs() < 1e-4);
    assert!((maps.width_px[150 * 300 + 150] - 60.0).abs() < 1e-3);
}

#[test]
fn peaks_are_ranked_thresholded_and_spaced() {
    let raw = raw_with_peaks(&[(100, 100, 0.9), (110, 105, 0.8), (200, 220, 0.6), (250, 60, 0.1)], -0.5, 40.0);
    let maps = postprocess(&raw, 300);
    let g = find_grasps(&maps, &PeakParams::default());
    assert_eq!(g.len(), 2, "{g:?}");
    assert_eq!((g[0].row, g[0].col), (100, 100));
    assert_eq!((g[1].row, g[1].col), (200, 220));
    assert!(g[0].quality > g[1].quality);
    assert!((g[0].angle + 0.5).abs() < 1e-3);
}

#[test]
fn rectangle_has_the_grasp_width_and_half_breadth() {
    let g = GraspCandidate { row: 50, col: 80, angle: 0.0, width_px: 40.0, quality: 1.0 };
    let r = g.rectangle();
    let d = |a: (f32, f32), b: (f32, f32)| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
    assert!((d(r[0], r[1]) - 40.0).abs() < 1e-4);
    assert!((d(r[1], r[2]) - 20.0).abs() < 1e-4);
    // angle 0: the grasp axis runs along the columns.
    assert!((r[0].0 - r[1].0).abs() < 1e-4);
}
