//! A scene's settled state depends on its seed only: not on which nets the process loaded and
//! ran before it, nor on what the C heap held when MuJoCo allocated its buffers.
use std::path::Path;

use graspsim::nets::{Backend, NetGraspSource};
use graspsim::scenes::{World, SceneOptions};

const SEEDS: [(u64, usize); 3] = [(200, 6), (201, 6), (202, 12)];
const SHIPPED: [(&str, &str); 3] = [("ggcnn", "weights/ggcnn.bpk"), ("ggcnn2", "weights/ggcnn2.bpk"), ("hggcnn-s", "weights/hggcnn-s.bpk")];

/// Every bit of the settled state that the next trial starts from.
fn settled_bits(seed: u64, objects: usize) -> Vec<u64> {
    let s = World::generate("clutter", seed, &SceneOptions { objects: Some(objects), ..Default::default() })
        .unwrap_or_else(|e| panic!("clutter seed {seed}, {objects} tools: {e}"));
    let d = &s.data;
    [d.qpos(), d.qvel(), d.qacc_warmstart(), d.ctrl(), &[d.time()]].iter().flat_map(|v| v.iter().map(|x| x.to_bits())).collect()
}

fn all_settled() -> Vec<Vec<u64>> {
    SEEDS.iter().map(|&(seed, n)| settled_bits(seed, n)).collect()
}

/// Leave the C heap full of freed, non-zero blocks of many sizes, so that memory MuJoCo
/// allocated and read before writing would hold garbage rather than fresh zero pages.
fn dirty_c_heap(fill: u8) {
    let sizes: Vec<usize> = (6..26).map(|p| 1usize << p).chain([3 << 20, 24_000_000, 40_000_000]).collect();
    let blocks: Vec<*mut libc::c_void> = sizes
        .iter()
        .map(|&n| {
            // SAFETY: plain malloc/memset/free of blocks this function owns.
            unsafe {
                let p = libc::malloc(n);
                assert!(!p.is_null());
                libc::memset(p, fill as i32, n);
                p
            }
        })
        .collect();
    for p in blocks {
        // SAFETY: each pointer came from malloc above and is freed once.
        unsafe { libc::free(p) }
    }
}

#[test]
fn settled_state_is_the_same_whatever_was_loaded_first() {
    let fresh = all_settled();
    let depth = vec![0.45f32; 300 * 300];
    for (name, weights) in SHIPPED {
        let mut net = NetGraspSource::new(name, Some(Path::new(weights)), Backend::Cpu)
            .unwrap_or_else(|e| panic!("{weights}: {e}"));
        net.predict(&depth).unwrap();
        assert_eq!(all_settled(), fresh, "settled states changed after loading and running {name}");
    }
    for fill in [0xff, 0x7f, 0xa5] {
        dirty_c_heap(fill);
        assert_eq!(all_settled(), fresh, "settled states changed after filling the C heap with {fill:#x}");
    }
}

/// A `sim` run from inside another graspsim checkout says that its physics comes from the
/// checkout it was built in, not from the files around the user.
#[test]
fn sim_run_from_another_checkout_warns_which_models_it_reads() {
    let other = std::env::temp_dir().join(format!("graspsim-other-checkout-{}", std::process::id()));
    std::fs::create_dir_all(other.join("models")).unwrap();
    std::fs::create_dir_all(other.join("scenes")).unwrap();
    std::fs::write(other.join("models/ur5_2f85.xml"), "<mujoco/>").unwrap();
    let sim = |dir: &Path| std::process::Command::new(env!("CARGO_BIN_EXE_sim")).args(["tools", "list"]).current_dir(dir).env_remove("GRASPSIM_ROOT").output().unwrap();
    let o = sim(&other);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.starts_with("warning: this sim reads models/ and scenes/ from ") && err.contains(env!("CARGO_MANIFEST_DIR")), "{err}");
    let o = sim(Path::new(env!("CARGO_MANIFEST_DIR")));
    assert!(o.stderr.is_empty(), "{}", String::from_utf8_lossy(&o.stderr));
}
