//! Recent projects: the last [`RECENT_MAX`] project files opened or saved, newest first, kept in
//! `recent.json` in the editor's configuration folder ([`default_config_dir`]) and offered under
//! File > Open recent.
//!
//! The list is a convenience: a missing or damaged file is an empty list, a path that no longer
//! exists is dropped when the list is read, and the file is written atomically (a temporary file
//! renamed over it) so two editors closing at once leave one list or the other.

use std::path::{Path, PathBuf};

/// How many projects the list keeps.
pub const RECENT_MAX: usize = 8;
/// The list's size limit when read, bytes (a larger file is ignored).
const MAX_BYTES: u64 = 1 << 20;

/// The editor's configuration folder: `TENSION_EDITOR_CONFIG_DIR`, else `$XDG_CONFIG_HOME/tension`,
/// else `$HOME/.config/tension`, else the temporary folder's `tension`.
pub fn default_config_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("TENSION_EDITOR_CONFIG_DIR") {
        return PathBuf::from(d);
    }
    if let Some(d) = std::env::var_os("XDG_CONFIG_HOME").filter(|d| !d.is_empty()) {
        return PathBuf::from(d).join("tension");
    }
    if let Some(h) = std::env::var_os("HOME").filter(|h| !h.is_empty()) {
        return PathBuf::from(h).join(".config").join("tension");
    }
    std::env::temp_dir().join("tension")
}

/// The recent projects in `dir`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RecentFiles {
    dir: PathBuf,
    paths: Vec<PathBuf>,
}

impl RecentFiles {
    /// The list kept in `dir` (empty where there is none or it does not read), without the
    /// projects that are gone.
    pub fn load(dir: &Path) -> RecentFiles {
        let file = dir.join("recent.json");
        let paths = std::fs::metadata(&file)
            .ok()
            .filter(|m| m.is_file() && m.len() <= MAX_BYTES)
            .and_then(|_| std::fs::read_to_string(&file).ok())
            .and_then(|t| serde_json::from_str::<Vec<PathBuf>>(&t).ok())
            .unwrap_or_default()
            .into_iter()
            .filter(|p| p.is_file())
            .take(RECENT_MAX)
            .collect();
        RecentFiles {
            dir: dir.to_path_buf(),
            paths,
        }
    }

    /// The projects, newest first.
    pub fn paths(&self) -> &[PathBuf] {
        &self.paths
    }

    /// Puts `path` first (once) and writes the list; an error writing it is returned (the list in
    /// memory is updated anyway).
    pub fn add(&mut self, path: &Path) -> std::io::Result<()> {
        let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        self.paths.retain(|p| *p != path);
        self.paths.insert(0, path);
        self.paths.truncate(RECENT_MAX);
        std::fs::create_dir_all(&self.dir)?;
        let text = serde_json::to_string_pretty(&self.paths).map_err(std::io::Error::other)?;
        animate::pipeline::write_atomic(&self.dir.join("recent.json"), text.as_bytes()).map_err(std::io::Error::other)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_list_keeps_the_newest_first_once_and_drops_what_is_gone() {
        let dir = tempfile::tempdir().unwrap();
        let files: Vec<PathBuf> = (0..10)
            .map(|k| {
                let p = dir.path().join(format!("p{k}.tension.json"));
                std::fs::write(&p, "{}").unwrap();
                p
            })
            .collect();
        let mut r = RecentFiles::load(dir.path());
        assert!(r.paths().is_empty());
        for f in &files {
            r.add(f).unwrap();
        }
        r.add(&files[3]).unwrap();
        let read = RecentFiles::load(dir.path());
        assert_eq!(read.paths().len(), RECENT_MAX);
        assert_eq!(read.paths()[0], files[3].canonicalize().unwrap(), "the last one first");
        assert_eq!(read.paths()[1], files[9].canonicalize().unwrap());
        assert_eq!(
            read.paths().iter().filter(|p| p.ends_with("p3.tension.json")).count(),
            1
        );
        std::fs::remove_file(&files[9]).unwrap();
        assert!(
            !RecentFiles::load(dir.path())
                .paths()
                .iter()
                .any(|p| p.ends_with("p9.tension.json"))
        );
        // A damaged list is an empty one.
        std::fs::write(dir.path().join("recent.json"), "[1, 2").unwrap();
        assert!(RecentFiles::load(dir.path()).paths().is_empty());
    }
}
