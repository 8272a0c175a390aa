//! The tool catalogue: counts, split, dimensions, generated files (byte-identical, loadable
//! by stock MuJoCo, masses as MuJoCo computes them), listing.
use std::collections::{BTreeMap, BTreeSet};

use graspsim::mujoco::{Model, ObjKind};
use graspsim::tools::{self, Shape, Split, ToolKind};

#[test]
fn catalogue_has_fixed_split_covering_every_type() {
    let cat = tools::builtin_catalog();
    assert!(cat.len() >= 36);
    let seen: Vec<_> = cat.iter().filter(|t| t.split == Split::Seen).collect();
    let unseen: Vec<_> = cat.iter().filter(|t| t.split == Split::Unseen).collect();
    assert_eq!((seen.len(), unseen.len()), (27, 9));
    let names: BTreeSet<_> = cat.iter().map(|t| t.name.clone()).collect();
    assert_eq!(names.len(), cat.len(), "names are unique");
    let seen_kinds: BTreeSet<ToolKind> = seen.iter().map(|t| t.kind).collect();
    let unseen_kinds: BTreeSet<ToolKind> = unseen.iter().map(|t| t.kind).collect();
    assert!(seen_kinds.len() >= 8);
    assert_eq!(seen_kinds, unseen_kinds, "unseen tools cover every seen type");
    for t in &cat {
        let code = if t.split == Split::Seen { 's' } else { 'u' };
        assert!(t.name.starts_with(&format!("{}_{}", t.kind.as_str(), code)), "{}", t.name);
    }
    assert_eq!(tools::find("scalpel_s01").unwrap().kind, ToolKind::Scalpel);
    assert!(tools::find("nope").is_none());
}

/// Multiset of (part role, primitive type): the "shape" of a tool, independent of scale.
fn signature(t: &tools::Tool) -> BTreeMap<(String, &'static str), usize> {
    let mut m = BTreeMap::new();
    for p in &t.parts {
        let ty = match p.shape {
            Shape::Box { .. } => "box",
            Shape::Capsule { .. } => "capsule",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Ellipsoid { .. } => "ellipsoid",
            Shape::Hull(_) => "mesh",
        };
        *m.entry((p.role.to_string(), ty)).or_insert(0) += 1;
    }
    m
}

#[test]
fn unseen_tools_differ_in_shape_not_only_scale() {
    let cat = tools::builtin_catalog();
    for u in cat.iter().filter(|t| t.split == Split::Unseen) {
        for s in cat.iter().filter(|t| t.split == Split::Seen && t.kind == u.kind) {
            assert_ne!(u.style, s.style, "{} vs {}", u.name, s.name);
            assert_ne!(signature(u), signature(s), "{} has the same parts as {}", u.name, s.name);
        }
    }
}

#[test]
fn dimensions_are_those_of_real_instruments() {
    for t in tools::builtin_catalog() {
        let i = t.info();
        assert!((100.0..=250.0).contains(&i.length_mm), "{} length {}", t.name, i.length_mm);
        assert!((1.5..=8.0).contains(&i.thickness_mm), "{} thickness {}", t.name, i.thickness_mm);
        assert!(i.width_mm < 60.0, "{} width {}", t.name, i.width_mm);
        // Every convex part is at least 1.5 mm in its thinnest dimension.
        for p in &t.parts {
            assert!(p.shape.min_dim() >= 1.5 - 1e-9, "{}: {} is {} mm thin", t.name, p.role, p.shape.min_dim());
        }
        // Underside flat on z = 0; footprint centred.
        assert!(i.bbox_mm.min[2].abs() < 1e-9, "{} underside at {}", t.name, i.bbox_mm.min[2]);
        assert!((i.bbox_mm.min[0] + i.bbox_mm.max[0]).abs() < 0.05);
        // Steel: 5-120 g for instruments of this size.
        assert!((0.005..0.12).contains(&i.mass_kg), "{} mass {}", t.name, i.mass_kg);
        // A grasp the 2F-85 (85 mm stroke, 22 mm pads) can make, on the tool.
        let g = &i.grasp_hint;
        assert!(g.width_mm > 2.0 && g.width_mm < 80.0, "{} grasp width {}", t.name, g.width_mm);
        assert!(g.pos_mm[0] > i.bbox_mm.min[0] && g.pos_mm[0] < i.bbox_mm.max[0]);
        assert!(g.pos_mm[2] >= 0.75, "{} grasp height {}", t.name, g.pos_mm[2]);
    }
}

#[test]
fn committed_files_are_byte_identical_to_generation() {
    let stale = tools::cli::check_generated();
    assert!(stale.is_empty(), "out of date: {stale:?} (run `sim tools generate`)");
    // And a fresh generation into a temporary directory matches too.
    let dir = std::env::temp_dir().join(format!("graspsim_gen_{}", std::process::id()));
    tools::write_all(&dir).unwrap();
    for (name, _) in tools::generated_files() {
        let a = std::fs::read(dir.join(&name)).unwrap();
        let b = std::fs::read(tools::tools_dir().join(&name)).unwrap();
        assert!(a == b, "{name} differs");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_tool_file_loads_in_stock_mujoco_with_its_indexed_mass() {
    let index = tools::load_index().unwrap();
    assert_eq!(index.len(), tools::builtin_catalog().len());
    for i in &index {
        let path = graspsim::assets::asset_root().join(&i.file);
        let m = Model::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
        let b = m.id(ObjKind::Body, &i.name).unwrap();
        assert_eq!(m.ngeom(), i.n_geoms);
        assert_eq!(m.nq(), 7, "one free joint");
        let mass = m.body_mass(b);
        assert!((mass - i.mass_kg).abs() < 2e-6, "{}: MuJoCo {mass} vs index {}", i.name, i.mass_kg);
    }
}

#[test]
fn listing_shows_every_tool() {
    let table = tools::cli::list(false, None);
    // The built-in 36 and the imported example (models/tools/imported/).
    for t in tools::catalog() {
        let line = table.lines().find(|l| l.starts_with(&t.name)).unwrap_or_else(|| panic!("{} missing", t.name));
        assert!(line.contains(t.kind.as_str()) && line.contains(t.split.as_str()));
    }
    assert!(table.lines().any(|l| l.starts_with("ring_elevator") && l.contains("imported")));
    let json: serde_json::Value = serde_json::from_str(&tools::cli::list(true, None)).unwrap();
    let arr = json.as_array().unwrap();
    assert_eq!(arr.len(), tools::catalog().len());
    assert_eq!(tools::builtin_catalog().len(), 36);
    for o in arr {
        for k in ["name", "type", "split", "length_mm", "thickness_mm", "mass_kg", "bbox_mm", "grasp_hint"] {
            assert!(o.get(k).is_some(), "missing {k}");
        }
    }
    let unseen: serde_json::Value = serde_json::from_str(&tools::cli::list(true, Some(Split::Unseen))).unwrap();
    assert_eq!(unseen.as_array().unwrap().len(), 9);
}
