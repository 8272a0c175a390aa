//! The models, scenes, benchmark suites and shipped weights built into the binary, so that an
//! installed `sim` runs after its clone is gone. MuJoCo reads models (and their includes)
//! from files, so the copy is unpacked once into a folder named by its content hash.
use std::path::{Path, PathBuf};

mod table {
    include!(concat!(env!("OUT_DIR"), "/embedded_assets.rs"));
}

/// Every embedded file: its path relative to the project root, and its bytes.
pub fn files() -> &'static [(&'static str, &'static [u8])] {
    table::FILES
}

/// Where the embedded copy is unpacked: `$XDG_CACHE_HOME/graspsim/assets-HASH`, else
/// `~/.cache/graspsim/assets-HASH`, else under the system's temporary folder.
pub fn unpack_dir() -> PathBuf {
    let cache = std::env::var_os("XDG_CACHE_HOME")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").filter(|v| !v.is_empty()).map(|h| PathBuf::from(h).join(".cache")))
        .unwrap_or_else(std::env::temp_dir);
    cache.join("graspsim").join(format!("assets-{}", table::HASH))
}

/// Unpack the embedded files into `dir` unless a complete copy is there already. Processes
/// racing to unpack each write a private folder and rename it into place; the first wins.
pub fn unpack(dir: &Path) -> std::io::Result<()> {
    let done = dir.join(".complete");
    if done.is_file() {
        return Ok(());
    }
    let parent = dir.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)?;
    // Unique among processes that share the folder, even across PID namespaces.
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
    let tmp = parent.join(format!(".unpacking-{}-{nanos}", std::process::id()));
    for (rel, bytes) in files() {
        crate::files::write(&tmp.join(rel), bytes)?;
    }
    std::fs::write(tmp.join(".complete"), table::HASH)?;
    let mut result = std::fs::rename(&tmp, dir);
    if result.is_err() && !done.is_file() && dir.is_dir() {
        // A copy left half-made (no `.complete`): replace it.
        let _ = std::fs::remove_dir_all(dir);
        result = std::fs::rename(&tmp, dir);
    }
    match result {
        Ok(()) => Ok(()),
        Err(_) if done.is_file() => std::fs::remove_dir_all(&tmp),
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            Err(e)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_copy_is_the_checkouts_files() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let names: Vec<&str> = files().iter().map(|(n, _)| *n).collect();
        for needed in ["models/ur5_2f85.xml", "models/sensors/d435.json", "scenes/clutter.json", "benchmarks/standard.json", "weights/hggcnn-s.bpk"] {
            assert!(names.contains(&needed), "{needed} is not embedded");
        }
        for (rel, bytes) in files() {
            assert_eq!(std::fs::read(root.join(rel)).unwrap(), *bytes, "{rel} differs from the checkout");
        }
    }

    #[test]
    fn unpacks_once_and_whole() {
        let dir = std::env::temp_dir().join(format!("graspsim-unpack-{}", std::process::id())).join("assets");
        // A copy left half-made by an interrupted unpack is replaced.
        crate::files::write(&dir.join("models/stray.xml"), "half").unwrap();
        unpack(&dir).unwrap();
        assert!(!dir.join("models/stray.xml").exists());
        for (rel, bytes) in files() {
            assert_eq!(std::fs::read(dir.join(rel)).unwrap(), *bytes, "{rel}");
        }
        unpack(&dir).unwrap();
        std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
    }
}
