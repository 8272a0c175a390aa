//! Generates the MuJoCo 2.2 / OSMesa bindings with bindgen from the system headers that
//! `libmujoco-dev` and `libosmesa6-dev` install, and compiles the small C error-trap shim.
use std::env;
use std::path::PathBuf;

fn main() {
    let c_dir = PathBuf::from("src/mujoco/c");
    for f in ["wrapper.h", "shim.h", "shim.c"] {
        println!("cargo:rerun-if-changed={}", c_dir.join(f).display());
    }
    // Checkouts that share one build directory (the Makefile's, for warm dependency builds) give
    // graspsim's artifacts the same names, and cargo thinks another checkout's newer build is
    // fresh here; `sim` would then run that checkout's code and read its models. The Makefile
    // exports the checkout's path, and a new value rebuilds graspsim.
    println!("cargo:rerun-if-env-changed=GRASPSIM_CHECKOUT");
    if !std::path::Path::new("/usr/include/mujoco/mujoco.h").exists() {
        println!(
            "cargo:warning=<mujoco/mujoco.h> not found: run `make deps` (installs libmujoco-dev, libosmesa6-dev, libclang-dev)"
        );
    }

    println!("cargo:rustc-env=GRASPSIM_BURN_VERSION={}", locked_version("burn"));

    embed_assets();

    cc::Build::new().file(c_dir.join("shim.c")).warnings(true).compile("graspsim_shim");

    let bindings = bindgen::Builder::default()
        .header(c_dir.join("wrapper.h").to_string_lossy())
        .clang_arg(format!("-I{}", c_dir.display()))
        .allowlist_function("mj.*")
        .allowlist_function("mju_.*")
        .allowlist_function("OSMesa.*")
        .allowlist_function("gs_.*")
        .allowlist_type("mj.*")
        .allowlist_var("mj.*")
        .allowlist_var("OSMESA_.*")
        .derive_default(true)
        .prepend_enum_name(false)
        .layout_tests(false)
        .generate()
        .expect("bindgen failed on <mujoco/mujoco.h>; is libmujoco-dev 2.2.2 installed?");
    let out = PathBuf::from(env::var("OUT_DIR").unwrap()).join("mujoco_sys.rs");
    bindings.write_to_file(&out).expect("could not write bindings");

    println!("cargo:rustc-link-lib=mujoco");
    println!("cargo:rustc-link-lib=OSMesa");
}

/// The version of `package` that Cargo.lock pins, for `sim --version`; "unknown" without a lock file.
fn locked_version(package: &str) -> String {
    println!("cargo:rerun-if-changed=Cargo.lock");
    let lock = std::fs::read_to_string("Cargo.lock").unwrap_or_default();
    let name = format!("name = \"{package}\"");
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line.trim() == name {
            if let Some(v) = lines.next().and_then(|l| l.trim().strip_prefix("version = ")) {
                return v.trim_matches('"').to_string();
            }
        }
    }
    "unknown".to_string()
}

/// The folders `sim` reads at run time, embedded so an installed binary works once its clone is
/// gone (src/assets/embedded.rs unpacks them). Writes `embedded_assets.rs`: a table of
/// (relative path, bytes) and the table's content hash.
fn embed_assets() {
    let mut files = Vec::new();
    for dir in ["models", "scenes", "benchmarks"] {
        println!("cargo:rerun-if-changed={dir}");
        collect(std::path::Path::new(dir), &mut files);
    }
    files.retain(|p| !p.ends_with("README.md"));
    // The shipped weights only: not training checkpoints (weights/NET.bpk.ckpt/) or half-written
    // files, and no rebuild each time a checkpoint is written.
    let shipped = std::fs::read_dir("weights").into_iter().flatten().flatten().map(|e| e.path());
    for p in shipped.filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "bpk")) {
        println!("cargo:rerun-if-changed={}", p.display());
        files.push(p);
    }
    files.sort();
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap());
    let mut hash: u64 = 0xcbf29ce484222325;
    let mut table = String::from("pub const FILES: &[(&str, &[u8])] = &[\n");
    for f in &files {
        let rel = f.to_string_lossy().replace('\\', "/");
        for b in rel.bytes().chain(std::fs::read(f).expect("asset readable")) {
            hash = (hash ^ b as u64).wrapping_mul(0x100000001b3);
        }
        table.push_str(&format!("    ({rel:?}, include_bytes!({:?})),\n", manifest.join(f)));
    }
    table.push_str("];\n");
    table.push_str(&format!("pub const HASH: &str = \"{hash:016x}\";\n"));
    let out = PathBuf::from(env::var("OUT_DIR").unwrap()).join("embedded_assets.rs");
    std::fs::write(out, table).expect("could not write the asset table");
}

fn collect(dir: &std::path::Path, files: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            collect(&p, files);
        } else if !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')) {
            files.push(p);
        }
    }
}
