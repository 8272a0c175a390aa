//! Real MuJoCo physics and rendering of the tool library: every tool settles on the table,
//! and the depth camera sees each tool's specified thickness.
use graspsim::robot::camera::Renderer;
use graspsim::mujoco::ObjKind;
use graspsim::scenes::{Generated, table_penetration, Placement, World, SceneSpec, TOP_CAMERA};
use graspsim::tools::{self, Split, ToolKind};

fn gen(w: &World) -> &Generated {
    w.generated.as_ref().expect("a generated scene")
}

/// Drop 12 tools (alternately face up and face down) from 2 cm onto the table in a 3 x 4
/// grid, simulate 2 s with no help (no speed caps), check every one is at rest on the table.
fn settle_chunk(chunk: usize) {
    let cat = tools::builtin_catalog();
    let tools: Vec<_> = cat.iter().skip(12 * chunk).take(12).collect();
    let mut objects = Vec::new();
    for (i, t) in tools.iter().enumerate() {
        let xy = [0.27 + 0.29 * (i % 3) as f64, -0.3 + 0.2 * (i / 3) as f64];
        objects.push(Placement::flat(&format!("t{i}_{}", t.name), t, xy, 0.1 * i as f64, i % 2 == 1, 0.02));
    }
    // The clutter kind's contact buffers (nconmax 2000): flat tools touch the table with
    // many box faces.
    let spec = SceneSpec { scene: "clutter".into(), seed: 0, split: Split::Seen, objects, randomise: None };
    let mut s = World::build(spec).unwrap();
    let steps = (2.0 / s.model.timestep()).round() as usize;
    for _ in 0..steps {
        s.step_held().unwrap_or_else(|e| panic!("chunk {chunk}: {e}"));
    }
    let pen = table_penetration(&s);
    for (i, o) in s.objects.iter().enumerate() {
        let v = &s.data.qvel()[o.dof_adr..o.dof_adr + 3];
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        assert!(speed < 1e-3, "{}: still moving at {:.2} mm/s after 2 s", o.kind, speed * 1e3);
        assert!(pen[i] < 1e-3, "{}: penetrates the table by {:.3} mm", o.kind, pen[i] * 1e3);
        assert!(pen[i] > 0.0, "{}: not touching the table", o.kind);
        let p = s.object_pos(i);
        // Resting on the table, nothing fell through: face up, the body frame (the flat
        // underside) lies on z = 0; face down it is no higher than the tool's thickness.
        let t = tools::find(&o.kind).unwrap();
        if i % 2 == 0 {
            assert!(p[2].abs() < 1e-3, "{}: body at z = {:.4}", o.kind, p[2]);
        } else {
            assert!(p[2] > -1e-3 && p[2] < t.thickness_mm() * 1e-3 + 1e-3, "{}: body at z = {:.4}", o.kind, p[2]);
        }
        let start = &gen(&s).spec.objects[i].pos;
        assert!((p[0] - start[0]).hypot(p[1] - start[1]) < 0.02, "{} slid away", o.kind);
    }
}

#[test]
fn every_tool_settles_on_the_table_chunk0() {
    settle_chunk(0);
}
#[test]
fn every_tool_settles_on_the_table_chunk1() {
    settle_chunk(1);
}
#[test]
fn every_tool_settles_on_the_table_chunk2() {
    settle_chunk(2);
}

/// One tool of each type lying face up under the scene's top camera: the depth difference
/// between the table and the tool's highest point equals its specified thickness.
#[test]
fn depth_camera_sees_thickness_of_every_type() {
    let mut checked = Vec::new();
    for kind in ToolKind::ALL {
        let t = tools::builtin_catalog().into_iter().find(|t| t.kind == kind && t.split == Split::Seen).unwrap();
        let spec = SceneSpec {
            scene: "single".into(),
            seed: 0,
            split: Split::Seen,
            objects: vec![Placement::flat("tool", &t, [0.5, 0.0], 0.3, false, 0.001)],
            randomise: None,
        };
        let mut s = World::build(spec).unwrap();
        assert!(s.settle().unwrap().settled, "{} did not settle", t.name);
        // One renderer per model (it holds a copy of the model).
        let mut r = Renderer::new(&s.model, 480, 480).unwrap();
        let frame = r.render(&mut s.data, TOP_CAMERA).unwrap();
        let ids = r.render_geom_ids(&mut s.data, TOP_CAMERA).unwrap();
        let table = s.model.id(ObjKind::Geom, "table").unwrap() as i32;
        let body = s.objects[0].body;
        let mut table_d = Vec::new();
        let mut tool_min = f32::MAX;
        let mut n_tool = 0;
        for (k, &g) in ids.iter().enumerate() {
            let z = frame.depth[k];
            if z <= 0.0 {
                continue;
            }
            if g == table {
                table_d.push(z);
            } else if g >= 0 && s.model.geom_body(g as usize) == body {
                tool_min = tool_min.min(z);
                n_tool += 1;
            }
        }
        assert!(n_tool > 200, "{}: only {n_tool} tool pixels", t.name);
        table_d.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let table_z = table_d[table_d.len() / 2] as f64;
        let seen_mm = (table_z - tool_min as f64) * 1e3;
        let spec_mm = t.thickness_mm();
        assert!((seen_mm - spec_mm).abs() < 0.5, "{}: camera sees {seen_mm:.3} mm, spec {spec_mm:.3} mm", t.name);
        checked.push((t.name.clone(), seen_mm, spec_mm));
    }
    eprintln!("thickness seen vs spec (mm): {checked:?}");
    assert!(checked.len() >= 5);
}
