//! Your own instruments (issue 18): `sim tools import` on the shipped example mesh
//! (models/tools/examples/ring_elevator.stl, written by scripts/make_example_mesh.py) — the
//! committed record is what the import writes, the decomposition keeps the ring open, the mass
//! comes from the mesh and reaches MuJoCo, STL and OBJ agree, the tool is graspable and runs
//! in closed-loop trials and clutter, and bad input fails in one line.
mod common;

use std::path::{Path, PathBuf};

use graspsim::assets::asset_root;
use graspsim::mujoco::Model;
use graspsim::tools::import::{import, write, ImportOptions};
use graspsim::tools::mesh::decompose::DecomposeOptions;
use graspsim::tools::mesh::frame::Orient;
use graspsim::tools::mesh::{load, Unit};
use graspsim::tools::prim::Shape;
use graspsim::tools::{Split, ToolKind};

const NAME: &str = "ring_elevator";

fn example() -> PathBuf {
    asset_root().join("models/tools/examples/ring_elevator.stl")
}

fn options(file: &Path) -> ImportOptions {
    ImportOptions {
        file: file.to_path_buf(),
        name: NAME.into(),
        kind: ToolKind::Other,
        split: Split::Imported,
        density_kg_m3: 7900.0,
        unit: Unit::Mm,
        orient: Orient::Principal,
        decompose: DecomposeOptions::default(),
    }
}

fn tempdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("graspsim-import-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_shipped_record_is_what_the_import_writes() {
    let dir = tempdir("record");
    let imported = import(&options(&example())).unwrap();
    write(&imported, &dir).unwrap();
    for ext in ["json", "xml"] {
        let committed = asset_root().join(format!("models/tools/imported/{NAME}.{ext}"));
        let want = std::fs::read_to_string(&committed).unwrap();
        let got = std::fs::read_to_string(dir.join(format!("{NAME}.{ext}"))).unwrap();
        assert!(got == want, "{} is stale: rerun `sim tools import models/tools/examples/ring_elevator.stl --name {NAME}`", committed.display());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Inside a convex hull: on the inner side of every face plane (faces point outwards).
fn inside(h: &graspsim::tools::mesh::TriMesh, p: [f64; 3]) -> bool {
    h.tris.iter().all(|t| {
        let [a, b, c] = t.map(|i| h.verts[i as usize]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
        n[0] * (p[0] - a[0]) + n[1] * (p[1] - a[1]) + n[2] * (p[2] - a[2]) <= 0.0
    })
}

#[test]
fn the_decomposition_keeps_the_ring_open_and_the_mass_is_the_meshes() {
    let tool = graspsim::tools::find(NAME).expect("the example is in the catalogue");
    assert_eq!(tool.split, Split::Imported);
    let hulls: Vec<_> = tool.parts.iter().filter_map(|p| if let Shape::Hull(h) = &p.shape { Some(h.mesh.clone()) } else { None }).collect();
    assert!(hulls.len() >= 4, "{} mesh hulls: a ring needs several", hulls.len());
    // The straight shaft is one box (exact box-box contacts with the pads).
    let boxes: Vec<_> = tool.parts.iter().filter_map(|p| if let Shape::Box { c, half, yaw } = p.shape { Some((c, half, yaw)) } else { None }).collect();
    assert!(boxes.iter().any(|(_, h, _)| h[0].max(h[1]) > 60.0), "no box along the shaft: {boxes:?}");
    let in_box = |(c, h, yaw): &([f64; 3], [f64; 3], f64), p: [f64; 3]| {
        let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
        let (u, v) = (dx * yaw.cos() + dy * yaw.sin(), -dx * yaw.sin() + dy * yaw.cos());
        u.abs() <= h[0] && v.abs() <= h[1] && (p[2] - c[2]).abs() <= h[2]
    };
    // The tool is 162 mm long (12 mm ring radius + 150 mm shaft) and centred, so the ring's
    // centre lies 69 mm from the middle at one end; the shaft is at the same place at the other.
    let b = tool.bbox();
    assert!((b.max[0] - b.min[0] - 162.0).abs() < 0.1, "length {}", b.max[0] - b.min[0]);
    let probes = [[69.0, 0.0, 1.25], [-69.0, 0.0, 1.25]];
    let covered: Vec<bool> =
        probes.iter().map(|&p| hulls.iter().any(|h| inside(h, p)) || boxes.iter().any(|b| in_box(b, p))).collect();
    assert!(covered[0] != covered[1], "the hole must be empty and the shaft solid: {covered:?}");

    // The ideal outline's area: disc (r 12) + the shaft's 150 x 6 mm outside it - hole (r 8).
    let inside_disc = 2.0 * (1.5 * 135f64.sqrt() + 72.0 * 0.25f64.asin());
    let area = std::f64::consts::PI * (144.0 - 64.0) + 900.0 - inside_disc;
    let ideal_g = area * 2.5 * 7900.0 * 1e-6;
    let mass_g = tool.mass_kg() * 1000.0;
    assert!((mass_g / ideal_g - 1.0).abs() < 0.002, "{mass_g} g vs the ideal shape's {ideal_g} g");

    // MuJoCo takes the body's mass and inertia from the record.
    let xml = std::fs::read_to_string(asset_root().join(format!("models/tools/imported/{NAME}.xml"))).unwrap();
    let model = Model::from_xml_str(&xml, NAME).unwrap();
    let body = model.id(graspsim::mujoco::ObjKind::Body, NAME).unwrap();
    assert!((model.body_mass(body) * 1000.0 - mass_g).abs() < 1e-6);
}

#[test]
fn stl_and_obj_give_the_same_tool() {
    let mesh = load(&example(), Unit::Mm).unwrap();
    let dir = tempdir("obj");
    let obj = dir.join("ring_elevator.obj");
    let mut text = String::from("# the example mesh as OBJ, in metres\n");
    for v in &mesh.verts {
        text.push_str(&format!("v {} {} {}\n", v[0] / 1000.0, v[1] / 1000.0, v[2] / 1000.0));
    }
    for t in &mesh.tris {
        text.push_str(&format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1));
    }
    std::fs::write(&obj, text).unwrap();
    let from_stl = import(&options(&example())).unwrap().record;
    let mut o = options(&obj);
    o.unit = Unit::M;
    let from_obj = import(&o).unwrap().record;
    assert_eq!(from_obj.hulls.len(), from_stl.hulls.len());
    assert!((from_obj.inertial.mass_kg / from_stl.inertial.mass_kg - 1.0).abs() < 1e-6);
    for k in 0..6 {
        let (a, b) = (from_obj.inertial.inertia_kg_m2[k], from_stl.inertial.inertia_kg_m2[k]);
        assert!((a - b).abs() <= 1e-6 * from_stl.inertial.inertia_kg_m2[2], "inertia[{k}]: {a} vs {b}");
    }
    assert!((from_obj.grasp_hint.width_mm - from_stl.grasp_hint.width_mm).abs() < 0.05);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_imported_tool_is_graspable_and_works_in_closed_loop_and_clutter() {
    let tool = graspsim::tools::find(NAME).unwrap();
    let found = graspsim::trial::graspable::find_grasp(&tool, 1).unwrap();
    assert!(found.is_some(), "no scripted grasp lifted the example tool");

    // The oracle in closed loop, the default (d435) sensor, development seeds 1-4: measured 4/4
    // (19/20 over seeds 0-19, p 0.95, σ 0.44 on 4 trials), so the floor of 3 is 2.3σ below.
    let mut ok = 0;
    let mut why = Vec::new();
    for seed in 1..=4 {
        let mut args = graspsim::trial::request::RunArgs::new("single", seed, "oracle");
        args.src.tool = Some(NAME.into());
        let r = graspsim::cli::run::trial(&args).unwrap();
        assert_eq!(r.objects, 1);
        if r.attempts[0].success {
            ok += 1;
        } else {
            why.push((seed, r.attempts[0].reason));
        }
    }
    assert!(ok >= 3, "oracle on the imported tool: {ok}/4 (measured 4/4): {why:?}");

    // A clutter scene of the imported pool compiles and settles: every tool is an example.
    let src = graspsim::scenes::cli::SceneSource {
        scene: "clutter".into(),
        seed: 4,
        objects: Some(4),
        tool: None,
        split: Some(Split::Imported),
        load: None,
        randomise: false,
        robot: Default::default(),
    };
    let world = graspsim::scenes::World::open(&src).unwrap();
    assert_eq!(world.objects.len(), 4);
    assert!(world.objects.iter().all(|o| o.kind == NAME && o.tool_type == "other"));
    for i in 0..4 {
        let z = world.object_com(i).z;
        assert!(z > 0.0 && z < 0.05, "tool {i} settled at z {z}");
    }
}

#[test]
fn bad_meshes_and_names_fail_in_one_line() {
    let dir = tempdir("bad");
    std::fs::write(dir.join("junk.stl"), b"solid x\nthis is not an stl\n").unwrap();
    std::fs::write(dir.join("part.ply"), b"ply\n").unwrap();
    let stl = example().display().to_string();
    let out = dir.display().to_string();
    let cases: &[(&[&str], &str)] = &[
        (&["tools", "import", "missing.stl", "--name", "a"], "missing.stl"),
        (&["tools", "import", "junk.stl", "--name", "a"], "junk.stl"),
        (&["tools", "import", "part.ply", "--name", "a"], "part.ply"),
        (&["tools", "import", &stl, "--name", "a", "--unit", "m", "--out", &out], "wrong --unit"),
        (&["tools", "import", &stl, "--name", "scalpel_s01", "--out", &out], "built-in"),
        (&["tools", "import", &stl, "--name", "Bad-Name", "--out", &out], "--name"),
        (&["tools", "import", &stl, "--name", "a", "--density=-3", "--out", &out], "--density"),
    ];
    for (args, needle) in cases {
        let err = common::one_line_error(&common::sim(args, &dir));
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
