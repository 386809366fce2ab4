//! A run's outputs as one set: every path is checked before any work, everything is written
//! into staging folders and temporary files, and only a run that succeeded swaps them in whole.
//!
//! A second run into the same folder replaces the first run's set (no stale frames beside a
//! shorter `landmarks2d.json`); a run that fails late, or is killed, leaves the old set as it
//! was; stale staging folders and temporary files of killed runs are removed by the next run
//! that writes the same output; an output that is also an input is refused.

use std::path::{Path, PathBuf};

use crate::error::AnimateError;

/// Names of the files animate writes into an output folder: a folder holding anything else is
/// not replaced (it is the user's, not a previous run's).
fn written_by_animate(name: &str) -> bool {
    let numbered = |stem: &str, ext: &str| {
        name.strip_prefix(stem)
            .and_then(|rest| rest.strip_suffix(ext))
            .is_some_and(|digits| digits.len() >= 4 && digits.bytes().all(|b| b.is_ascii_digit()))
    };
    numbered("frame_", ".png")
        || numbered("frame_", ".obj")
        || name == "landmarks2d.json"
        || (name.starts_with("fig4") && (name.ends_with(".png") || name.ends_with(".json")))
        || is_temp_name(name)
}

/// A temporary file of an atomic save (this version's and earlier ones'): `.NAME.tmpPID`,
/// `.NAME.PID.tmp`, `.NAME.animate-PID.EXT`.
fn is_temp_name(name: &str) -> bool {
    name.starts_with('.') && (name.contains(".tmp") || name.contains(".animate-"))
}

/// Whether the process `pid` still runs (Linux: `/proc/PID`; elsewhere assumed gone, since a
/// second animate writing the same output at the same time is a mistake anyway).
fn alive(pid: u32) -> bool {
    pid == std::process::id() || (cfg!(target_os = "linux") && Path::new(&format!("/proc/{pid}")).exists())
}

/// The pid at the end of a staging or temporary name (`...-PID` or `...-PID.EXT`), if any.
fn pid_in(name: &str) -> Option<u32> {
    let tail = name.rsplit('-').next()?;
    let digits: String = tail.chars().take_while(char::is_ascii_digit).collect();
    digits.parse().ok()
}

/// A folder that the run fills: written as `staging`, swapped in for `target` on commit.
#[derive(Debug)]
struct StagedDir {
    target: PathBuf,
    staging: PathBuf,
    flag: String,
}

/// A file the run writes: written as `temp`, renamed to `target` on commit.
#[derive(Debug)]
struct StagedFile {
    target: PathBuf,
    temp: PathBuf,
    /// Inside a staged folder: it moves with the folder.
    in_dir: bool,
}

/// The outputs of one run; see the module docs. Dropped without [`OutputSet::commit`], it
/// removes everything it staged and leaves the targets as they were.
#[derive(Debug)]
pub struct OutputSet {
    inputs: Vec<(String, PathBuf)>,
    dirs: Vec<StagedDir>,
    files: Vec<StagedFile>,
    created: bool,
}

/// The absolute form of `path`: `.` and `..` resolved lexically, then the longest existing
/// prefix canonicalised (links followed) and the rest appended.
fn resolve(path: &Path) -> PathBuf {
    use std::path::Component;
    let absolute = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(path)
    };
    let mut norm = PathBuf::new();
    for c in absolute.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                norm.pop();
            }
            other => norm.push(other.as_os_str()),
        }
    }
    let mut existing = norm.clone();
    let mut rest = Vec::new();
    let mut canonical = existing.canonicalize();
    while canonical.is_err() {
        match existing.file_name() {
            Some(n) => {
                rest.push(n.to_os_string());
                existing.pop();
                canonical = existing.canonicalize();
            }
            None => return norm,
        }
    }
    let mut out = canonical.unwrap_or(existing);
    for n in rest.iter().rev() {
        out.push(n);
    }
    out
}

fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    false
}

impl OutputSet {
    /// A set that refuses to write over any of `inputs` (flag and path, e.g. `("--face", head)`).
    pub fn new(inputs: &[(&str, &Path)]) -> OutputSet {
        OutputSet {
            inputs: inputs.iter().map(|(f, p)| (f.to_string(), resolve(p))).collect(),
            dirs: Vec::new(),
            files: Vec::new(),
            created: false,
        }
    }

    fn refuse(why: String) -> AnimateError {
        AnimateError::Output(why)
    }

    /// Adds the folder `path` (named by `flag` in messages) that the run fills; returns where
    /// to write its files until the commit. Refused: a path that exists and is not a folder, a
    /// folder holding an input, a folder inside (or around) another output folder (and, by
    /// [`OutputSet::check_contents`], a folder holding files animate does not write). The same
    /// folder given twice is one folder.
    pub fn dir(&mut self, flag: &str, path: &Path) -> Result<PathBuf, AnimateError> {
        let target = resolve(path);
        let shown = path.display();
        if let Some(d) = self.dirs.iter().find(|d| d.target == target) {
            return Ok(d.staging.clone());
        }
        let (Some(parent), Some(name)) = (target.parent(), target.file_name()) else {
            return Err(Self::refuse(format!("{flag} {shown}: cannot replace the root folder")));
        };
        if let Some(d) = self
            .dirs
            .iter()
            .find(|d| d.target.starts_with(&target) || target.starts_with(&d.target))
        {
            return Err(Self::refuse(format!(
                "{flag} {shown}: it is inside (or holds) {} {}: give folders side by side",
                d.flag,
                d.target.display()
            )));
        }
        if let Some((f, p)) = self.inputs.iter().find(|(_, p)| p.starts_with(&target)) {
            return Err(Self::refuse(format!(
                "{flag} {shown} holds the input {f} {}: the folder is replaced whole, choose another",
                p.display()
            )));
        }
        match std::fs::symlink_metadata(&target) {
            Ok(meta) if !meta.is_dir() => {
                return Err(Self::refuse(format!("{flag} {shown} exists and is not a folder")));
            }
            _ => {}
        }
        let name = name.to_string_lossy();
        remove_stale(parent, &format!(".{name}.animate-"));
        let staging = parent.join(format!(".{name}.animate-staging-{}", std::process::id()));
        self.dirs.push(StagedDir {
            target,
            staging: staging.clone(),
            flag: flag.to_string(),
        });
        Ok(staging)
    }

    /// Adds the file `path` (named by `flag`); returns where to write it until the commit (its
    /// extension kept, so writers that choose a format by extension still do). Refused: a
    /// folder or special file, a missing parent folder, an input, a file another flag writes.
    /// Inside a folder added with [`OutputSet::dir`] it is written into that folder's staging.
    pub fn file(&mut self, flag: &str, path: &Path) -> Result<PathBuf, AnimateError> {
        let target = resolve(path);
        let shown = path.display();
        if let Some(f) = self.files.iter().find(|f| f.target == target) {
            return Err(Self::refuse(format!(
                "{flag} {shown}: another output writes the same file ({})",
                f.target.display()
            )));
        }
        if let Some((f, _)) = self.inputs.iter().find(|(_, p)| *p == target || same_file(p, &target)) {
            return Err(Self::refuse(format!(
                "{flag} {shown} is the input {f}: refusing to overwrite an input"
            )));
        }
        match std::fs::metadata(&target) {
            Ok(meta) if meta.is_dir() => {
                return Err(Self::refuse(format!("{flag} {shown} is a folder: give a file name")));
            }
            Ok(meta) if !meta.is_file() => {
                return Err(Self::refuse(format!("{flag} {shown} exists and is not a regular file")));
            }
            _ => {}
        }
        let (Some(parent), Some(name)) = (target.parent(), target.file_name()) else {
            return Err(Self::refuse(format!("{flag} {shown}: not a file name")));
        };
        let name = name.to_string_lossy().into_owned();
        let ext = target
            .extension()
            .map(|e| format!(".{}", e.to_string_lossy()))
            .unwrap_or_default();
        let temp_name = format!(".{name}.animate-{}{ext}", std::process::id());
        if let Some(d) = self.dirs.iter().find(|d| parent.starts_with(&d.target)) {
            let inside = parent.strip_prefix(&d.target).unwrap_or(Path::new(""));
            if !inside.as_os_str().is_empty() {
                return Err(Self::refuse(format!(
                    "{flag} {shown}: inside a sub-folder of {} {}: put it in the folder itself or elsewhere",
                    d.flag,
                    d.target.display()
                )));
            }
            let temp = d.staging.join(&name);
            self.files.push(StagedFile {
                target,
                temp: temp.clone(),
                in_dir: true,
            });
            return Ok(temp);
        }
        if !parent.is_dir() {
            return Err(Self::refuse(format!(
                "{flag} {shown}: the folder {} does not exist",
                parent.display()
            )));
        }
        remove_stale(parent, &format!(".{name}.animate-"));
        let temp = parent.join(temp_name);
        self.files.push(StagedFile {
            target,
            temp: temp.clone(),
            in_dir: false,
        });
        Ok(temp)
    }

    /// Checks that every output folder that exists holds only what animate writes (a previous
    /// run's set, or files this run writes there): a folder of the user's is never replaced.
    /// Call after every output is added; [`OutputSet::create`] calls it again.
    pub fn check_contents(&self) -> Result<(), AnimateError> {
        for d in &self.dirs {
            let Ok(entries) = std::fs::read_dir(&d.target) else {
                continue;
            };
            for entry in entries.flatten() {
                let n = entry.file_name();
                let n = n.to_string_lossy();
                let is_file = entry.file_type().is_ok_and(|t| t.is_file());
                let ours =
                    written_by_animate(&n) || self.files.iter().any(|f| f.in_dir && f.target == d.target.join(&*n));
                if !is_file || !ours {
                    return Err(Self::refuse(format!(
                        "{} {} holds `{}`, which animate did not write: give an empty or new folder \
                         (a previous run's set is replaced whole)",
                        d.flag,
                        d.target.display(),
                        face::error::clip(&n)
                    )));
                }
            }
        }
        Ok(())
    }

    /// Creates the staging folders (and the targets' parent folders). Call once the inputs are
    /// read and checked: a run refused before this leaves nothing behind.
    pub fn create(&mut self) -> Result<(), AnimateError> {
        self.check_contents()?;
        for d in &self.dirs {
            std::fs::create_dir_all(&d.staging).map_err(|source| AnimateError::Staging {
                path: d.target.clone(),
                source,
            })?;
        }
        self.created = true;
        Ok(())
    }

    /// The path a staged path will have after the commit (for messages).
    pub fn final_path(&self, staged: &Path) -> PathBuf {
        for f in &self.files {
            if f.temp == staged {
                return f.target.clone();
            }
        }
        for d in &self.dirs {
            if let Ok(rest) = staged.strip_prefix(&d.staging) {
                return d.target.join(rest);
            }
        }
        staged.to_path_buf()
    }

    /// Swaps every staged folder in for its target (the old one moved aside, then removed) and
    /// renames every temporary file over its target.
    pub fn commit(mut self) -> Result<(), AnimateError> {
        let dirs = std::mem::take(&mut self.dirs);
        for d in &dirs {
            let write = |e: std::io::Error| AnimateError::Write {
                path: d.target.clone(),
                source: e.into(),
            };
            let old = d.target.with_file_name(format!(
                ".{}.animate-old-{}",
                d.target.file_name().unwrap_or_default().to_string_lossy(),
                std::process::id()
            ));
            let had_old = d.target.exists();
            if had_old {
                std::fs::rename(&d.target, &old).map_err(write)?;
            }
            if let Err(e) = std::fs::rename(&d.staging, &d.target) {
                if had_old {
                    let _ = std::fs::rename(&old, &d.target);
                }
                let _ = std::fs::remove_dir_all(&d.staging);
                return Err(write(e));
            }
            if had_old {
                let _ = std::fs::remove_dir_all(&old);
            }
        }
        let files = std::mem::take(&mut self.files);
        for f in files.iter().filter(|f| !f.in_dir) {
            std::fs::rename(&f.temp, &f.target).map_err(|e| AnimateError::Write {
                path: f.target.clone(),
                source: e.into(),
            })?;
        }
        Ok(())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        for d in &self.dirs {
            let _ = std::fs::remove_dir_all(&d.staging);
        }
        for f in self.files.iter().filter(|f| !f.in_dir) {
            let _ = std::fs::remove_file(&f.temp);
        }
    }
}

/// Removes entries of `folder` named `PREFIX...PID...` whose process is gone: the staging
/// folders, old sets and temporary files of killed runs.
fn remove_stale(folder: &Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        // Also the writers' own temporary files of a temporary file (`..NAME.animate-PID...`).
        if !(name.starts_with(prefix) || name.strip_prefix('.').is_some_and(|n| n.starts_with(prefix))) {
            continue;
        }
        if pid_in(&name).is_some_and(alive) {
            continue;
        }
        let path = entry.path();
        if entry.file_type().is_ok_and(|t| t.is_dir()) {
            let _ = std::fs::remove_dir_all(&path);
        } else {
            let _ = std::fs::remove_file(&path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_of_a_previous_run_are_recognised_and_others_are_not() {
        for ours in [
            "frame_0000.png",
            "frame_12345.obj",
            "landmarks2d.json",
            "fig4.png",
            "fig4_landmarks2d.json",
            ".frame_0102.png.tmp4077",
        ] {
            assert!(written_by_animate(ours), "{ours}");
        }
        for theirs in ["notes.txt", "frame_1.png", "head.obj", "frame_0000.png.bak"] {
            assert!(!written_by_animate(theirs), "{theirs}");
        }
    }

    #[test]
    fn pids_are_read_from_staging_and_temp_names() {
        assert_eq!(pid_in(".out.animate-staging-4077"), Some(4077));
        assert_eq!(pid_in(".face.glb.animate-31.glb"), Some(31));
        assert_eq!(pid_in(".out.animate-x"), None);
    }
}
