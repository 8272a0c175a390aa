//! Trial videos: recording leaves the trial's outcome unchanged, the GIF decodes to the trial's
//! length at the video's frame rate, and `--video-failures` writes only the trials that failed.
use graspsim::cli::run::{trial, RunArgs};
use graspsim::trial::video::{FPS, HEIGHT, WIDTH};
use graspsim::trial::TrialResult;

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("graspsim-video-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Everything about a trial but its wall-clock timings.
fn outcome(r: &TrialResult) -> Vec<String> {
    let mut v = vec![format!("cleared {} of {}", r.cleared, r.objects)];
    for a in &r.attempts {
        v.push(format!("{} {:?} {:?} {} {:.9} {:?} {}", a.tool, a.success, a.reason, a.control_steps, a.sim_time_s, a.grasp.map(|g| g.position), a.detail));
    }
    v
}

/// (frames, width, height, total delay in centiseconds)
fn decode(path: &std::path::Path) -> (usize, u16, u16, u32) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut d = opts.read_info(file).expect("a GIF header");
    let (w, h) = (d.width(), d.height());
    let (mut n, mut cs) = (0, 0u32);
    while let Some(f) = d.read_next_frame().expect("a whole frame") {
        n += 1;
        cs += f.delay as u32;
    }
    (n, w, h, cs)
}

#[test]
fn a_recorded_trial_ends_as_an_unrecorded_one_and_its_video_spans_it() {
    let dir = scratch("run");
    let mut args = RunArgs::new("single", 7, "oracle");
    let plain = trial(&args).unwrap();
    args.video = Some(dir.join("sub/trial.gif"));
    let recorded = trial(&args).unwrap();
    assert_eq!(outcome(&plain), outcome(&recorded));

    let (frames, w, h, _) = decode(&dir.join("sub/trial.gif"));
    assert_eq!((w as usize, h as usize), (WIDTH, HEIGHT));
    let sim_s: f64 = recorded.attempts.iter().map(|a| a.sim_time_s).sum();
    let expected = sim_s * FPS;
    assert!((frames as f64) >= expected && (frames as f64) <= expected + 3.0, "{frames} frames for {sim_s:.2} s at {FPS} fps");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn batch_writes_videos_of_failed_trials_only() {
    let dir = scratch("batch");
    // Seeded random weights fail (no grasp above threshold, or a miss); the oracle lifts
    // seed 7's tool (as the test above checks).
    let success = |grasp: &str, random: bool| {
        let out = dir.join(format!("{grasp}.jsonl"));
        let mut cfg = graspsim::batch::BatchConfig::new("single", 1, 7, &[grasp], &out);
        cfg.random_weights = random;
        cfg.progress = false;
        cfg.video_failures = Some(dir.join("failures"));
        graspsim::batch::run_batch(&cfg).unwrap();
        let text = std::fs::read_to_string(&out).unwrap();
        let line: serde_json::Value = serde_json::from_str(text.lines().last().unwrap()).unwrap();
        line["attempts"][0]["success"].as_bool().unwrap()
    };
    assert!(!success("ggcnn", true), "random weights should fail");
    assert!(success("oracle", false), "the oracle should lift seed 7's tool");
    let (frames, ..) = decode(&dir.join("failures/single-7-ggcnn.gif"));
    assert!(frames >= 1);
    assert!(!dir.join("failures/single-7-oracle.gif").exists(), "a successful trial got a video");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_video_that_is_not_a_gif_is_a_one_line_error() {
    let mut args = RunArgs::new("single", 7, "oracle");
    args.video = Some("out/trial.mp4".into());
    let e = trial(&args).unwrap_err().to_string();
    assert!(e.contains("trial.mp4") && e.contains("GIF") && !e.contains('\n'), "{e}");
}
