//! Grasp datasets: the Cornell layout written and read back, GG-CNN targets, the rectangle
//! metric on hand-computed cases, and bad data reported with file and line.
use std::f32::consts::PI;
use std::path::Path;

use graspsim::dataset::cornell::{read_sample, write_sample, Sample, SIDE};
use graspsim::dataset::generate::{generate, GenSpec};
use graspsim::dataset::loader::Dataset;
use graspsim::dataset::rect::GraspRect;
use graspsim::dataset::targets::{targets, targets_of_quality};
use graspsim::tools::Split;

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("graspsim-dataset-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn rect(row: f32, col: f32, angle_deg: f32, length: f32, breadth: f32) -> GraspRect {
    GraspRect { row, col, angle: angle_deg.to_radians(), length, breadth }
}

#[test]
fn generated_dataset_round_trips() {
    let out = tmp("roundtrip");
    let spec = GenSpec { scene: "single".into(), count: 6, seed: 77, split: Split::Seen, objects: None, rgb: true, views: 3, check_every: 1, sensor: graspsim::sensor::SensorSpec::resolve("d435").unwrap(), randomise: false, verify: None, layout: graspsim::dataset::loader::Layout::Cornell };
    let index = generate(&spec, &out, &|_| {}).unwrap();
    assert_eq!(index.images.len(), 6);
    assert_eq!(index.check.checked, 2, "one check per scene");
    let with_rects = index.images.iter().filter(|e| !e.rect_tools.is_empty()).count();
    assert!(with_rects >= 4, "most views see a graspable tool ({with_rects}/6)");
    for e in &index.images {
        assert_eq!(e.split, "seen");
        assert_eq!(e.tools.len(), 1);
        assert!(!e.tools[0].kind.is_empty());
    }
    // Reading back gives the same images and, to the 3 decimals cpos.txt keeps, the same rectangles.
    let back = Dataset::load(&out).unwrap();
    assert_eq!(back.len(), 6);
    assert_eq!(back.index.as_ref().unwrap(), &index);
    let again = tmp("roundtrip2");
    std::fs::create_dir_all(&again).unwrap();
    for s in &back.samples {
        let raw = read_sample(&out, &s.id).unwrap();
        assert_eq!(raw.depth.len(), SIDE * SIDE);
        assert_eq!(raw.rgb.as_ref().map(|v| v.len()), Some(3 * SIDE * SIDE));
        assert_eq!(raw.rects.len(), index.entry(&s.id).unwrap().rect_tools.len());
        write_sample(&again, &raw).unwrap();
        let twice = read_sample(&again, &s.id).unwrap();
        assert_eq!(twice.depth, raw.depth, "depth is stored losslessly");
        assert_eq!(twice.rgb, raw.rgb);
        for (a, b) in raw.rects.iter().zip(&twice.rects) {
            assert!((a.row - b.row).abs() < 2e-3 && (a.col - b.col).abs() < 2e-3, "{a:?} vs {b:?}");
            assert!((a.length - b.length).abs() < 3e-3 && (a.breadth - b.breadth).abs() < 3e-3);
            assert!(graspsim::dataset::rect::angle_diff(a.angle, b.angle) < 1e-3);
        }
    }
    // Generation is deterministic.
    let out2 = tmp("roundtrip3");
    let index2 = generate(&spec, &out2, &|_| {}).unwrap();
    assert_eq!(index2, index);
    let (a, b) = (Dataset::load(&out).unwrap(), Dataset::load(&out2).unwrap());
    assert_eq!(a.samples, b.samples);
}

#[test]
fn the_arm_check_starts_from_the_settled_scene_whatever_the_views() {
    // Each extra view moves the arm and commands its servos to hold the camera pose; the check
    // must start from the settled scene's pose and commands again. Seed 1000270's best label
    // succeeds from there, and stalled ("unreachable") when the servos still held the last view.
    let check = |views: usize| {
        let out = tmp(&format!("check-views-{views}"));
        let spec = GenSpec { scene: "single".into(), count: views, seed: 1_000_270, split: Split::Seen, objects: None, rgb: false, views, check_every: 1, sensor: graspsim::sensor::SensorSpec::resolve("d435").unwrap(), randomise: false, verify: None, layout: graspsim::dataset::loader::Layout::Cornell };
        let index = generate(&spec, &out, &|_| {}).unwrap();
        assert_eq!(index.check.checked, 1);
        index.images.iter().find(|e| e.checked).and_then(|e| e.check.clone()).unwrap()
    };
    assert_eq!(check(1), "success");
    assert_eq!(check(4), "success");
}

#[test]
fn unseen_datasets_cannot_train() {
    let out = tmp("unseen");
    let spec = GenSpec { scene: "single".into(), count: 2, seed: 5, split: Split::Unseen, objects: None, rgb: false, views: 2, check_every: 0, sensor: graspsim::sensor::SensorSpec::resolve("d435").unwrap(), randomise: false, verify: None, layout: graspsim::dataset::loader::Layout::Cornell };
    generate(&spec, &out, &|_| {}).unwrap();
    let d = Dataset::load(&out).unwrap();
    let all: Vec<usize> = (0..d.len()).collect();
    let e = graspsim::dataset::split::check_trainable(&d, &all).unwrap_err().to_string();
    assert!(e.contains("index.json") && e.contains("unseen"), "{e}");
    // Object-wise, every image of unseen tools is test.
    let test = graspsim::dataset::split::select(&d, graspsim::dataset::split::SplitKind::Object, true).unwrap();
    assert_eq!(test, all);
}

#[test]
fn corners_follow_cornells_convention() {
    // A horizontal grasp: the first edge runs along the closing axis (columns).
    let r = rect(100.0, 120.0, 0.0, 40.0, 20.0);
    let c = r.corners();
    assert!((c[1].1 - c[0].1 - 40.0).abs() < 1e-4 && (c[1].0 - c[0].0).abs() < 1e-4);
    assert!((c[2].0 - c[1].0).abs() - 20.0 < 1e-4);
    let back = GraspRect::from_corners(&c);
    assert!((back.angle - r.angle).abs() < 1e-5 && (back.length - 40.0).abs() < 1e-4 && (back.breadth - 20.0).abs() < 1e-4);
    // 90°: closing along the rows; angles count counter-clockwise with rows pointing up.
    let v = rect(100.0, 120.0, 60.0, 30.0, 10.0);
    let back = GraspRect::from_corners(&v.corners());
    assert!((back.angle - v.angle).abs() < 1e-5, "{} vs {}", back.angle, v.angle);
    let c = v.corners();
    // Going along +60° means up (smaller row) and right.
    assert!(c[1].0 < c[0].0 && c[1].1 > c[0].1);
}

#[test]
fn targets_fill_the_central_third() {
    let (h, w) = (60, 80);
    // Horizontal rectangle 30 px long (closing axis) and 12 px across, centred at (30, 40).
    let r = rect(30.0, 40.0, 0.0, 30.0, 12.0);
    let t = targets(&[r], h, w);
    let n = h * w;
    let px = |m: usize, row: usize, col: usize| t[m * n + row * w + col];
    // Centre third along the axis: columns 35..=45; full breadth: rows 24..=36.
    assert_eq!(px(0, 30, 40), 1.0);
    assert_eq!(px(0, 30, 35), 1.0);
    assert_eq!(px(0, 30, 45), 1.0);
    assert_eq!(px(0, 30, 46), 0.0, "beyond the central third");
    assert_eq!(px(0, 30, 33), 0.0);
    assert_eq!(px(0, 24, 40), 1.0);
    assert_eq!(px(0, 23, 40), 0.0, "beyond the breadth");
    assert_eq!(px(3, 30, 40), 30.0 / 150.0);
    assert_eq!(px(1, 30, 40), 1.0);
    assert_eq!(px(2, 30, 40), 0.0);
    // A 45° grasp: cos 2φ = 0, sin 2φ = 1; a 200 px opening clips to 1.
    let t = targets(&[rect(30.0, 40.0, 45.0, 200.0, 10.0)], h, w);
    assert!(px_of(&t, n, w, 1, 30, 40).abs() < 1e-6);
    assert!((px_of(&t, n, w, 2, 30, 40) - 1.0).abs() < 1e-6);
    assert_eq!(px_of(&t, n, w, 3, 30, 40), 1.0);
    // Outside every rectangle: quality, width 0; angle 0 (cos 1, sin 0), as GG-CNN trains.
    assert_eq!(px_of(&t, n, w, 0, 2, 2), 0.0);
    assert_eq!(px_of(&t, n, w, 1, 2, 2), 1.0);
    assert_eq!(px_of(&t, n, w, 3, 2, 2), 0.0);
}

#[test]
fn overlapping_targets_take_the_last_rectangle() {
    let (h, w) = (60, 80);
    let n = h * w;
    // The rule the shipped weights were trained under (a first-wins rule was tried in session 28
    // and scored lower: README, the label study): a later rectangle sets the pixels it shares
    // with an earlier one, and the earlier one keeps the rest.
    let first = rect(30.0, 40.0, 0.0, 30.0, 12.0);
    let last = rect(30.0, 40.0, 90.0, 60.0, 4.0);
    let t = targets(&[first, last], h, w);
    assert_eq!(px_of(&t, n, w, 3, 30, 40), 60.0 / 150.0);
    assert!((px_of(&t, n, w, 1, 30, 40) + 1.0).abs() < 1e-6, "cos 2φ of the vertical one");
    // (row 30, col 36): inside the horizontal one's central third, outside the vertical one's breadth.
    assert_eq!(px_of(&t, n, w, 0, 30, 36), 1.0);
    assert_eq!(px_of(&t, n, w, 3, 30, 36), 30.0 / 150.0);
    assert_eq!(px_of(&t, n, w, 1, 30, 36), 1.0);
}

#[test]
fn quality_targets_carry_each_rectangles_own_quality() {
    let (h, w) = (60, 80);
    let n = h * w;
    let first = rect(30.0, 40.0, 0.0, 30.0, 12.0);
    let last = rect(30.0, 40.0, 90.0, 60.0, 4.0);
    let t = targets_of_quality(&[first, last], &[0.6, 0.8], h, w);
    assert_eq!(px_of(&t, n, w, 0, 30, 40), 0.8, "the last one's, where they overlap");
    assert_eq!(px_of(&t, n, w, 0, 30, 36), 0.6);
    assert_eq!(px_of(&t, n, w, 0, 2, 2), 0.0);
    // The other maps are those of quality 1.
    let ones = targets(&[first, last], h, w);
    assert_eq!(t[n..], ones[n..]);
}

fn px_of(t: &[f32], n: usize, w: usize, m: usize, row: usize, col: usize) -> f32 {
    t[m * n + row * w + col]
}

#[test]
fn rectangle_metric_hand_cases() {
    let a = rect(100.0, 100.0, 10.0, 40.0, 20.0);
    assert!((a.iou(&a) - 1.0).abs() < 1e-5);
    assert!(a.matches(&a));
    // Turned 31° about its centre: fails on the angle whatever the overlap.
    let turned = GraspRect { angle: a.angle + 31f32.to_radians(), ..a };
    assert!(turned.iou(&a) > 0.25);
    assert!(!turned.matches(&a));
    // 29° passes.
    assert!(GraspRect { angle: a.angle + 29f32.to_radians(), ..a }.matches(&a));
    // Angles wrap by half a turn: 170° is 10° from 0°.
    assert!(rect(0.0, 0.0, 175.0, 40.0, 20.0).matches(&rect(0.0, 0.0, -5.0, 40.0, 20.0)));
    // Shifted along the length by s: IoU = (L - s) / (L + s). For L = 100: s = 61.29 gives 0.24,
    // s = 58.73 gives 0.26.
    let base = rect(50.0, 100.0, 0.0, 100.0, 20.0);
    let low = GraspRect { col: 100.0 + 61.290_32, ..base };
    let high = GraspRect { col: 100.0 + 58.730_16, ..base };
    assert!((low.iou(&base) - 0.24).abs() < 1e-4, "{}", low.iou(&base));
    assert!((high.iou(&base) - 0.26).abs() < 1e-4, "{}", high.iou(&base));
    assert!(!low.matches(&base));
    assert!(high.matches(&base));
    // Rotated rectangles: a square and the same square turned 45° (a regular octagon overlap).
    let sq = rect(0.0, 0.0, 0.0, 2.0, 2.0);
    let diamond = rect(0.0, 0.0, 45.0, 2.0, 2.0);
    let octagon = 8.0 * (2f32.sqrt() - 1.0);
    let expected = octagon / (8.0 - octagon);
    assert!((sq.iou(&diamond) - expected).abs() < 1e-4, "{} vs {expected}", sq.iou(&diamond));
    assert!((PI / 4.0 - diamond.angle).abs() < 1e-6);
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

fn good_depth(dir: &Path, id: &str) {
    graspsim::dataset::cornell::write_depth_tiff(&dir.join(format!("{id}d.tiff")), &vec![0.5; SIDE * SIDE], SIDE, SIDE).unwrap();
}

#[test]
fn bad_data_names_file_and_line() {
    let d = tmp("bad");
    std::fs::create_dir_all(&d).unwrap();
    // Missing cpos.txt.
    good_depth(&d, "pcd0001");
    let e = Dataset::load(&d).unwrap_err().to_string();
    assert!(e.contains("pcd0001cpos.txt") && e.contains("missing"), "{e}");
    // A rectangle with three corners.
    write(&d, "pcd0001cpos.txt", "10 10\n20 10\n20 20\n10 20\n1 1\n2 2\n3 3\n");
    let e = Dataset::load(&d).unwrap_err().to_string();
    assert!(e.contains("pcd0001cpos.txt:7") && e.contains("3 corner"), "{e}");
    // A non-numeric line.
    write(&d, "pcd0001cpos.txt", "10 10\n20 10\n20 x\n10 20\n");
    let e = Dataset::load(&d).unwrap_err().to_string();
    assert!(e.contains("pcd0001cpos.txt:3") && e.contains("not numeric"), "{e}");
    write(&d, "pcd0001cpos.txt", "10 10\n20 10\n20 20\n10 20\n");
    assert_eq!(Dataset::load(&d).unwrap().len(), 1);
    // An image of the wrong size.
    graspsim::dataset::cornell::write_depth_tiff(&d.join("pcd0002d.tiff"), &vec![0.5; 200 * 100], 200, 100).unwrap();
    write(&d, "pcd0002cpos.txt", "10 10\n20 10\n20 20\n10 20\n");
    let e = Dataset::load(&d).unwrap_err().to_string();
    assert!(e.contains("pcd0002d.tiff") && e.contains("200x100"), "{e}");
}

#[test]
fn cornell_point_clouds_load_cropped() {
    // A Cornell-style sample: a 640×480 point cloud (mm) and a rectangle far from the centre.
    let d = tmp("pcd");
    std::fs::create_dir_all(&d).unwrap();
    let mut pcd = String::from("# .PCD v.7 - Point Cloud Data file format\nFIELDS x y z rgb index\nSIZE 4 4 4 4 4\nPOINTS 3\nDATA ascii\n");
    for (row, col, z) in [(300usize, 500usize, 600.0f32), (301, 500, 610.0), (10, 10, 700.0)] {
        pcd.push_str(&format!("0 0 {z} 4.2e+06 {}\n", row * 640 + col));
    }
    write(&d, "pcd0100.txt", &pcd);
    // Rectangle centred at column 500, row 300 (cpos lists x y).
    write(&d, "pcd0100cpos.txt", "490 295\n510 295\n510 305\n490 305\n");
    let s: Sample = read_sample(&d, "pcd0100").unwrap();
    // Window centred on the rectangle: rows 150..450, columns 340..640 clamps to 340.
    assert_eq!(s.rects.len(), 1);
    assert!((s.rects[0].row - 150.0).abs() < 1e-4 && (s.rects[0].col - 160.0).abs() < 1e-4, "{:?}", s.rects[0]);
    assert!((s.depth[150 * SIDE + 160] - 0.6).abs() < 1e-6);
    assert!((s.depth[151 * SIDE + 160] - 0.61).abs() < 1e-6);
    let bad = "# header\nDATA ascii\n0 0 abc 1 5\n";
    write(&d, "pcd0100.txt", bad);
    let e = read_sample(&d, "pcd0100").unwrap_err().to_string();
    assert!(e.contains("pcd0100.txt:3") && e.contains("abc"), "{e}");
}

#[test]
fn jacquard_layout_loads_resized_with_its_grasps() {
    let root = tmp("jacquard");
    let obj = root.join("1a2b");
    std::fs::create_dir_all(&obj).unwrap();
    let n = 1024;
    // Table at 0.6 m, a 40-px-wide bar at 0.58 m down the middle columns, one hole of no depth.
    let mut depth = vec![0.6f32; n * n];
    for r in 0..n {
        for c in 492..532 {
            depth[r * n + c] = 0.58;
        }
    }
    depth[10 * n + 10] = 0.0;
    graspsim::dataset::cornell::write_depth_tiff(&obj.join("0_1a2b_perfect_depth.tiff"), &depth, n, n).unwrap();
    let rgb: Vec<u8> = (0..n * n).flat_map(|i| [200u8, (i % 256) as u8, 10]).collect();
    image::save_buffer(obj.join("0_1a2b_RGB.png"), &rgb, n as u32, n as u32, image::ExtendedColorType::Rgb8).unwrap();
    write(&obj, "0_1a2b_grasps.txt", "511.5;299.5;30;80;20\n100;900;-90;40.96;10\n");

    let data = Dataset::load(&root).unwrap();
    assert_eq!(data.layout, graspsim::dataset::loader::Layout::Jacquard);
    assert_eq!(data.len(), 1);
    let s = &data.samples[0];
    assert_eq!(s.id, "1a2b/0_1a2b");
    assert_eq!(s.depth.len(), SIDE * SIDE);
    assert!((s.depth[150 * SIDE + 150] - 0.58).abs() < 1e-6 && (s.depth[150 * SIDE + 20] - 0.6).abs() < 1e-6);
    assert!(s.depth.iter().all(|&v| v > 0.0), "the hole is in-painted");
    assert_eq!(s.rgb.as_ref().unwrap().len(), 3 * SIDE * SIDE);
    let k = 300.0 / 1024.0;
    let g = s.rects[0];
    assert!((g.col - (512.0 * k - 0.5)).abs() < 1e-4 && (g.row - (300.0 * k - 0.5)).abs() < 1e-4, "{g:?}");
    assert!((g.angle + 30f32.to_radians()).abs() < 1e-6, "Jacquard's angles count the other way: {}", g.angle);
    assert!((g.length - 80.0 * k).abs() < 1e-4 && (g.breadth - 20.0 * k).abs() < 1e-4);
    assert!((s.rects[1].length - 12.0).abs() < 1e-4);

    // Bad lines name the file and line.
    write(&obj, "0_1a2b_grasps.txt", "511.5;299.5;30;80;20\n1;2;3\n");
    let e = Dataset::load(&root).unwrap_err().to_string();
    assert!(e.contains("0_1a2b_grasps.txt:2") && e.contains("5 fields"), "{e}");
    write(&obj, "0_1a2b_grasps.txt", "511.5;abc;30;80;20\n");
    let e = Dataset::load(&root).unwrap_err().to_string();
    assert!(e.contains("0_1a2b_grasps.txt:1") && e.contains("'abc'"), "{e}");
}

/// The d435's minimum range (0.195 m) lies above the lowest extra view (0.18 m): such a view
/// was a blank image with labels. Scene 2,000,041's second view was drawn at that height.
#[test]
fn every_view_is_in_the_sensors_range() {
    let out = tmp("in-range");
    let sensor = graspsim::sensor::SensorSpec::resolve("d435").unwrap();
    let lowest = sensor.min_range_m + graspsim::dataset::generate::RANGE_CLEARANCE;
    let spec = GenSpec { scene: "single".into(), count: 2, seed: 2_000_041, split: Split::Unseen, objects: None, rgb: false, views: 2, check_every: 0, sensor, randomise: false, verify: None, layout: graspsim::dataset::loader::Layout::Cornell };
    let index = generate(&spec, &out, &|_| {}).unwrap();
    assert_eq!(index.images.len(), 2);
    assert!((index.images[1].camera_height - lowest).abs() < 2e-3, "the low draw is raised to {lowest} m: {}", index.images[1].camera_height);
    for s in &Dataset::load(&out).unwrap().samples {
        let valid = s.depth.iter().filter(|&&z| z > 0.0).count();
        assert!(valid > s.depth.len() / 2, "{}: {valid} of {} pixels have depth", s.id, s.depth.len());
    }
}
