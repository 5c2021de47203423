//! All-or-nothing output: every file is rendered in memory first, then written beside its
//! final name and renamed; on any failure the files written so far (and a folder this run
//! created) are removed, so a failed run leaves no partial output.

use std::fs;
use std::path::{Path, PathBuf};

/// Files to write into one folder: names and contents.
pub struct Bundle {
    files: Vec<(String, Vec<u8>)>,
}

impl Bundle {
    pub fn new() -> Self {
        Self { files: Vec::new() }
    }

    pub fn add(&mut self, name: &str, contents: impl Into<Vec<u8>>) {
        self.files.push((name.to_string(), contents.into()));
    }

    /// Write every file into `dir`, or none.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, String> {
        let created = !dir.exists();
        fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create output folder {}: {e}", dir.display()))?;
        let mut staged: Vec<PathBuf> = Vec::new();
        let mut done: Vec<PathBuf> = Vec::new();
        let result = (|| {
            for (name, contents) in &self.files {
                let tmp = dir.join(format!(".{name}.partial"));
                staged.push(tmp.clone());
                fs::write(&tmp, contents)
                    .map_err(|e| format!("cannot write {}: {e}", dir.join(name).display()))?;
            }
            for ((name, _), tmp) in self.files.iter().zip(&staged) {
                let target = dir.join(name);
                fs::rename(tmp, &target)
                    .map_err(|e| format!("cannot write {}: {e}", target.display()))?;
                done.push(target);
            }
            Ok(())
        })();
        match result {
            Ok(()) => Ok(done),
            Err(e) => {
                for path in staged.iter().chain(&done) {
                    let _ = fs::remove_file(path);
                }
                if created {
                    let _ = fs::remove_dir(dir);
                }
                Err(e)
            }
        }
    }
}
