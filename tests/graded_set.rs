//! The graded object set (paper 003's EGAD grid): 49 objects in their own split, a scene whose
//! consecutive seeds sweep them evenly, every one settling flat on the table, and the batch
//! defaulting to the scene's split.
use std::collections::BTreeMap;

use graspsim::scenes::{layout, SceneOptions, World};
use graspsim::tools::{self, graded, Split};

#[test]
fn the_set_is_its_own_split_of_49_named_by_level() {
    let set: Vec<_> = tools::catalog().into_iter().filter(|t| t.split == Split::Graded).collect();
    assert_eq!(set.len(), 49);
    assert_eq!(set[0].name, "graded_A0");
    assert_eq!(set[48].name, "graded_G6");
    // Built-in splits are untouched: the surgical scenes never draw a graded object.
    assert_eq!(tools::builtin_catalog().len(), 36);
    assert!(tools::builtin_catalog().iter().all(|t| t.split != Split::Graded));
    // Lighter than steel: printed plastic, as EGAD's objects are.
    let (a0, g6) = (&set[0], &set[48]);
    assert!(a0.mass_kg() < g6.mass_kg() && g6.mass_kg() < 0.5, "{} kg, {} kg", a0.mass_kg(), g6.mass_kg());
    let xml = a0.body_xml("o", [0.0; 3], [1.0, 0.0, 0.0, 0.0], "");
    assert!(xml.contains(r#"material="plastic" density="1240""#), "{xml}");
}

#[test]
fn consecutive_seeds_sweep_the_set_evenly() {
    let mut count: BTreeMap<String, usize> = BTreeMap::new();
    for seed in 1000..1000 + 98 {
        let s = layout("graded", seed, &SceneOptions::default()).unwrap();
        assert_eq!(s.split, Split::Graded);
        assert_eq!(s.objects.len(), 1);
        *count.entry(s.objects[0].tool.clone()).or_default() += 1;
    }
    assert_eq!(count.len(), 49);
    assert!(count.values().all(|&n| n == 2), "{count:?}");
    // The same seed, the same object and pose.
    assert_eq!(layout("graded", 7, &SceneOptions::default()).unwrap(), layout("graded", 7, &SceneOptions::default()).unwrap());
}

#[test]
fn every_object_settles_flat_without_warnings() {
    for (i, t) in graded::set().iter().enumerate() {
        // generate() fails on any MuJoCo warning and if the object does not settle.
        let w = World::generate("graded", i as u64, &SceneOptions::default()).unwrap_or_else(|e| panic!("{}: {e}", t.name));
        assert_eq!(w.objects[0].kind, t.name);
        let p = w.object_pos(0);
        assert!(p[2].abs() < 1e-3, "{} rests at z = {} m", t.name, p[2]);
        assert!(graspsim::scenes::object_up(&w, 0).z > 0.999, "{} tipped over", t.name);
    }
}
