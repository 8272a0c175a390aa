//! Seeded scenes: determinism, variety, 12-tool clutter without warnings, exact state
//! save/restore, the single scene's options, and one-line errors for bad input.
use graspsim::scenes::cli::{open, SceneSource};
use graspsim::scenes::{Generated, layout, World, SceneOptions, ScenesError};
use graspsim::tools::{self, Split};

fn gen(w: &World) -> &Generated {
    w.generated.as_ref().expect("a generated scene")
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn clutter(seed: u64, n: usize) -> World {
    World::generate("clutter", seed, &SceneOptions { objects: Some(n), ..Default::default() })
        .unwrap_or_else(|e| panic!("seed {seed}, {n} tools: {e}"))
}

#[test]
fn clutter_same_seed_is_bit_identical_and_seeds_differ() {
    let a = clutter(3, 6);
    let b = clutter(3, 6);
    assert_eq!(gen(&a).xml, gen(&b).xml);
    assert_eq!(bits(a.data.qpos()), bits(b.data.qpos()), "settled poses differ for the same seed");
    assert_eq!(bits(a.data.qvel()), bits(b.data.qvel()));
    assert_eq!(a.data.time().to_bits(), b.data.time().to_bits());
    let c = clutter(4, 6);
    assert_ne!(gen(&a).spec.objects, gen(&c).spec.objects);
    let tools_a: Vec<_> = gen(&a).spec.objects.iter().map(|o| &o.tool).collect();
    let tools_c: Vec<_> = gen(&c).spec.objects.iter().map(|o| &o.tool).collect();
    let poses_differ = a.objects.iter().zip(&c.objects).enumerate().any(|(i, _)| {
        let (p, q) = (a.object_pos(i), c.object_pos(i));
        (p[0] - q[0]).hypot(p[1] - q[1]) > 0.005
    });
    assert!(tools_a != tools_c || poses_differ, "seeds 3 and 4 gave the same scene");
    // The default is 6 tools from the seen split, settled inside the drop region.
    let d = World::generate("clutter", 5, &SceneOptions::default()).unwrap();
    assert_eq!(d.objects.len(), 6);
    for (i, o) in d.objects.iter().enumerate() {
        assert_eq!(tools::find(&o.kind).unwrap().split, Split::Seen);
        let p = d.object_pos(i);
        assert!((p[0] - 0.5).abs() < 0.25 && p[1].abs() < 0.25 && p[2] > -1e-3, "{} at {p:?}", o.name);
    }
}

#[test]
fn twelve_tools_settle_without_overflow_or_instability() {
    for seed in [1, 2] {
        // generate() fails on any MuJoCo warning (instability, contact/constraint buffer
        // full) and if the pile does not settle.
        let s = clutter(seed, 12);
        let r = gen(&s).settle.clone().unwrap();
        assert!(r.settled);
        assert!(r.ncon < s.model.nconmax());
        let (lin, _) = s.max_speeds();
        assert!(lin < 1e-3);
        let pen = graspsim::scenes::table_penetration(&s);
        for (i, o) in s.objects.iter().enumerate() {
            assert!(pen[i] < 1e-3, "{} penetrates the table {:.3} mm", o.name, pen[i] * 1e3);
            let p = s.object_pos(i);
            assert!(p[2] > -1e-3 && p[2] < 0.08, "{} at z = {}", o.name, p[2]);
        }
        eprintln!("seed {seed}: 12 tools settled in {:.3} s ({} contacts)", r.sim_time_s, r.ncon);
    }
}

#[test]
fn save_and_load_restore_the_exact_state() {
    let a = clutter(7, 4);
    let path = std::env::temp_dir().join(format!("graspsim_state_{}.json", std::process::id()));
    a.save(&path).unwrap();
    let mut b = World::load(&path).unwrap();
    std::fs::remove_file(&path).ok();
    assert_eq!(gen(&a).xml, gen(&b).xml);
    assert_eq!(gen(&a).spec, gen(&b).spec);
    assert_eq!(bits(a.data.qpos()), bits(b.data.qpos()));
    assert_eq!(bits(a.data.qvel()), bits(b.data.qvel()));
    assert_eq!(bits(a.data.ctrl()), bits(b.data.ctrl()));
    assert_eq!(a.data.time().to_bits(), b.data.time().to_bits());
    assert_eq!(bits(a.data.xpos()), bits(b.data.xpos()));
    // Simulating on from the restored state reproduces the original run bit for bit.
    let mut a = a;
    for _ in 0..200 {
        a.step_held().unwrap();
        b.step_held().unwrap();
    }
    assert_eq!(bits(a.data.qpos()), bits(b.data.qpos()));
}

#[test]
fn single_scene_options() {
    let s = World::generate("single", 11, &SceneOptions::default()).unwrap();
    assert_eq!(s.objects.len(), 1);
    assert_eq!(tools::find(&s.objects[0].kind).unwrap().split, Split::Seen);
    let t = World::generate("single", 11, &SceneOptions { tool: Some("hemostat_u01".into()), ..Default::default() }).unwrap();
    assert_eq!(t.objects[0].kind, "hemostat_u01");
    assert_eq!(gen(&t).spec.split, Split::Unseen);
    // Face up and flat: body frame on the table.
    assert!(t.object_pos(0)[2].abs() < 1e-3);
    let names: std::collections::BTreeSet<String> = (0..20)
        .map(|seed| layout("single", seed, &SceneOptions { split: Some(Split::Unseen), ..Default::default() }).unwrap())
        .map(|sp| sp.objects[0].tool.clone())
        .collect();
    assert!(names.len() > 3 && names.iter().all(|n| n.contains("_u")), "{names:?}");
    // The unseen split also feeds clutter.
    let u = layout("clutter", 1, &SceneOptions { objects: Some(9), split: Some(Split::Unseen), ..Default::default() }).unwrap();
    assert!(u.objects.iter().all(|o| tools::find(&o.tool).unwrap().split == Split::Unseen));
}

fn one_line(e: &ScenesError) -> String {
    let s = e.to_string();
    assert!(!s.contains('\n') && !s.is_empty(), "not one line: {s:?}");
    s
}

fn src(scene: &str) -> SceneSource {
    SceneSource { scene: scene.into(), seed: 1, objects: None, tool: None, split: None, load: None, randomise: false, robot: Default::default() }
}

#[test]
fn bad_input_gives_one_line_errors() {
    let e = open(&SceneSource { objects: Some(0), ..src("clutter") }).err().unwrap();
    assert_eq!(one_line(&e), "--objects 0: must be 1..=12");
    let e = open(&SceneSource { objects: Some(100), ..src("clutter") }).err().unwrap();
    assert_eq!(one_line(&e), "--objects 100: must be 1..=12");
    let e = open(&SceneSource { tool: Some("x".into()), ..src("single") }).err().unwrap();
    assert_eq!(one_line(&e), "unknown tool 'x' (see sim tools list)");
    let e = open(&src("pile")).err().unwrap();
    assert!(one_line(&e).starts_with("unknown scene 'pile'"));
    let e = open(&SceneSource { tool: Some("probe_u01".into()), split: Some(Split::Seen), ..src("single") }).err().unwrap();
    assert!(one_line(&e).contains("probe_u01"));

    let dir = std::env::temp_dir().join(format!("graspsim_bad_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.json");
    let e = open(&SceneSource { load: Some(missing.clone()), ..src("clutter") }).err().unwrap();
    let m = one_line(&e);
    assert!(m.starts_with(&format!("{}: ", missing.display())), "{m}");
    let garbage = dir.join("garbage.json");
    std::fs::write(&garbage, "{ not json\n\n").unwrap();
    let e = open(&SceneSource { load: Some(garbage.clone()), ..src("clutter") }).err().unwrap();
    assert!(one_line(&e).starts_with(&format!("{}: ", garbage.display())));
    // Valid JSON naming a tool that does not exist.
    let good = clutter(2, 1);
    let mut st = good.state().unwrap();
    st.spec.objects[0].tool = "no_such_tool".into();
    let forged = dir.join("forged.json");
    std::fs::write(&forged, serde_json::to_string(&st).unwrap()).unwrap();
    let e = open(&SceneSource { load: Some(forged.clone()), ..src("clutter") }).err().unwrap();
    let m = one_line(&e);
    assert!(m.starts_with(&format!("{}: ", forged.display())) && m.contains("no_such_tool"), "{m}");
    // A state whose arrays do not fit the scene.
    let mut st = good.state().unwrap();
    st.qpos.pop();
    std::fs::write(&forged, serde_json::to_string(&st).unwrap()).unwrap();
    let e = open(&SceneSource { load: Some(forged.clone()), ..src("clutter") }).err().unwrap();
    assert!(one_line(&e).contains("qpos"));
    std::fs::remove_dir_all(&dir).ok();
}

/// The bin scene: its tools settle inside the tray, and it tells trials where grasps may be
/// (the tray's interior less 10 mm); table scenes do not crop.
#[test]
fn bin_tools_settle_inside_the_tray_and_the_scene_crops_grasps_to_it() {
    for seed in [12, 13] {
        let w = World::generate("bin", seed, &SceneOptions::default()).unwrap_or_else(|e| panic!("bin seed {seed}: {e}"));
        assert_eq!(w.objects.len(), 6);
        for i in 0..w.objects.len() {
            let p = w.object_com(i);
            assert!((p.x - 0.5).abs() < 0.15 && p.y.abs() < 0.15 && p.z > 0.0015 && p.z < 0.04, "seed {seed}, tool {i} at {p:?}");
        }
        let ws = w.workspace().expect("the bin scene has a workspace");
        assert_eq!((ws.center, ws.size), ([0.5, 0.0], [0.28, 0.28]));
    }
    assert!(clutter(3, 6).workspace().is_none());
}
