//! Physics-verified datasets (issue 19): `sim dataset --verify` keeps only candidates the
//! 2F-85 held; replayed from the written files (pixel rectangles placed again from the home
//! view's exact depth, tried once more, unperturbed) they hold; the Jacquard-format files read
//! back through the Jacquard loader with the grasps that were written; the arm executes the
//! checked ones.
use graspsim::dataset::generate::{generate, GenSpec};
use graspsim::dataset::loader::{Dataset, Layout};
use graspsim::dataset::verify::{place, project, verify_scene, VerifyConfig};
use graspsim::grasp::maps::GraspCandidate;
use graspsim::grasp::placement::{DepthNoise, DepthView};
use graspsim::robot::arm::Arm;
use graspsim::scenes::cli::SceneSource;
use graspsim::scenes::World;
use graspsim::sensor::SensorSpec;
use graspsim::tools::Split;
use graspsim::trial::label_check::{check, CheckConfig};
use graspsim::trial::sensing::WristSensing;

fn tmp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("graspsim-verified-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn verified_labels_hold_when_replayed_and_read_back_in_jacquard_format() {
    let dir = tmp_dir("single");
    // Training-range seeds (datasets' own), two scenes, the home view and one more each.
    let spec = GenSpec {
        scene: "single".into(),
        count: 4,
        seed: 7_100_000,
        split: Split::Seen,
        objects: None,
        rgb: false,
        views: 2,
        check_every: 1,
        sensor: SensorSpec::resolve("d435").unwrap(),
        randomise: false,
        verify: Some(VerifyConfig::default()),
        layout: Layout::Jacquard,
    };
    let index = generate(&spec, &dir, &|_| {}).unwrap();
    let stats = index.verify.expect("verified datasets record their checking");
    assert!(stats.kept > 0 && stats.kept <= stats.placed && stats.placed <= stats.candidates, "{stats:?}");
    for e in &index.images {
        assert_eq!(e.rect_quality.len(), e.rect_tools.len(), "{}", e.id);
        assert!(e.rect_quality.iter().all(|&q| q >= VerifyConfig::default().min_quality), "{}: {:?}", e.id, e.rect_quality);
    }

    // The real arm executed each home view's best label as the grasp that was verified
    // (measured 20 of 20 held on scenes 1,000,000..1,000,020).
    let checked: Vec<_> = index.images.iter().filter(|e| e.checked).collect();
    assert_eq!(checked.len(), 2, "both home views checked");
    let held = checked.iter().filter(|e| e.check.as_deref() == Some("success")).count();
    assert!(held >= 1, "{:?}", checked.iter().map(|e| &e.check).collect::<Vec<_>>());

    let data = Dataset::load(&dir).unwrap();
    assert_eq!(data.layout, Layout::Jacquard);
    assert_eq!(data.len(), 4);
    for (i, s) in data.samples.iter().enumerate() {
        assert_eq!(s.rects.len(), data.entry(i).unwrap().rect_tools.len(), "{}", s.id);
    }
    // Training on the labels that held in every try keeps exactly those the index says did.
    let mut strict = Dataset::load(&dir).unwrap();
    let all: usize = index.images.iter().map(|e| e.rect_quality.len()).sum();
    let whole = index.images.iter().flat_map(|e| &e.rect_quality).filter(|&&q| q >= 1.0).count();
    assert_eq!(strict.keep_labels_held(1.0).unwrap(), (whole, all - whole));
    // The d435's depth, with its holes, as written (not the exact depth).
    assert!(std::fs::read_dir(&dir).unwrap().any(|f| f.unwrap().file_name().to_string_lossy().ends_with("_stereo_depth.tiff")));

    let ideal = SensorSpec::resolve("ideal").unwrap();
    let noise = DepthNoise::of(&ideal);
    let once = CheckConfig { tries: 1, ..Default::default() };
    let mut replayed = 0;
    for (i, s) in data.samples.iter().enumerate() {
        let e = data.entry(i).unwrap();
        if e.view != 0 {
            continue;
        }
        let src = SceneSource { scene: "single".into(), seed: e.scene_seed, split: Some(Split::Seen), ..Default::default() };
        let mut world = World::open(&src).unwrap();
        let mut camera = WristSensing::new(&world, &ideal, 300, e.scene_seed).unwrap();
        let capture = camera.capture(&mut world, false, false).unwrap();
        let hand = world.with_arm(&Arm::Hand).unwrap();
        for (k, r) in s.rects.iter().enumerate() {
            let g = GraspCandidate { row: r.row.round() as usize, col: r.col.round() as usize, angle: r.angle, width_px: r.length, quality: 1.0 };
            let wg = place(&DepthView::exact(&capture.exact), &g, &noise).unwrap_or_else(|| panic!("{} label {k}: no placement", s.id));
            let v = check(&hand, &wg, e.rect_tools[k], 99, &once).unwrap();
            assert!(v.held[0], "{} label {k} {r:?}: {:?}", s.id, v.outcomes);
            replayed += 1;
        }
    }
    assert!(replayed >= 2, "{replayed} labels replayed");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_verified_rectangle_placed_again_is_the_grasp_that_was_verified() {
    // A rectangle is the candidate that held (its chord's midpoint and length), so the pad fit run
    // from it finds the verified grasp again, to the micrometre (here exactly). Centred on the
    // placed grasp and as long as its opening, as labels were until session 28, they were placed
    // up to 0.5 mm off on this scene, and 12 of 100 in piles not at all (README, label precision).
    let seed = 7_100_000;
    let ideal = SensorSpec::resolve("ideal").unwrap();
    let src = SceneSource { scene: "single".into(), seed, split: Some(Split::Seen), ..Default::default() };
    let mut world = World::open(&src).unwrap();
    let mut camera = WristSensing::new(&world, &ideal, 300, seed).unwrap();
    let capture = camera.capture(&mut world, true, true).unwrap();
    let labels = capture.labels.as_deref().unwrap();
    let (grasps, _) = verify_scene(&world, &capture.exact, labels, &VerifyConfig::default(), seed).unwrap();
    let seen = project(&grasps, &capture.exact, labels);
    assert!(seen.len() >= 3, "{} labels seen", seen.len());
    let noise = DepthNoise::of(&ideal);
    for (k, l) in seen.iter().enumerate() {
        let again = place(&DepthView::exact(&capture.exact), &l.rect.pixel_grasp(300), &noise).unwrap_or_else(|| panic!("label {k}: no placement"));
        let (a, b) = (again.position, l.grasp.position);
        let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        assert!(d < 1e-6, "label {k}: placed {d} m from the verified grasp");
        assert!((again.opening - l.grasp.opening).abs() < 1e-6, "label {k}: opening {} against {}", again.opening, l.grasp.opening);
        assert!((again.yaw - l.grasp.yaw).sin().abs() < 0.02, "label {k}: yaw {} against {}", again.yaw, l.grasp.yaw);
    }
}
