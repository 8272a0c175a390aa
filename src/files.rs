//! Output paths a user names: their folders are made on first write, as `--out` folders are.
use std::path::Path;

/// Create the folder `path` will be written into, if it does not exist yet.
pub fn create_parent(path: &Path) -> std::io::Result<()> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => std::fs::create_dir_all(dir),
        _ => Ok(()),
    }
}

/// `std::fs::write`, creating the file's folder first.
pub fn write(path: &Path, contents: impl AsRef<[u8]>) -> std::io::Result<()> {
    create_parent(path)?;
    std::fs::write(path, contents)
}

#[cfg(test)]
mod tests {
    #[test]
    fn writes_into_folders_that_do_not_exist_yet() {
        let dir = std::env::temp_dir().join(format!("graspsim-files-{}", std::process::id()));
        let path = dir.join("a/b/c.txt");
        super::write(&path, "x").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "x");
        super::write(std::path::Path::new(&dir.join("d.txt")), "y").unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
