//! What `humos eval PATH...` scores: the PATHs expanded into a sorted,
//! deterministic list of inputs, each tagged with the PATH (group) it came
//! from.
//!
//! Folders are walked with `walkdir`, not `ignore`: a folder of generated
//! motions is a user's data, not a git checkout, so nothing in it is
//! skipped for being hidden or listed in a `.gitignore`. Symbolic links are
//! followed (a results folder often links to the real data); walkdir
//! detects link loops and reports them as errors.
//!
//! In a folder only files that would be read are taken: a supported
//! extension ([`humos_io::SUPPORTED_EXTENSIONS`], any case), or, with
//! `--glob`, a path relative to the folder that matches one of the
//! patterns. Other files are counted as skipped. A dangling link that would
//! have been taken becomes an error entry naming the link. A file named on
//! the command line is always taken: an unknown extension is its error.

use std::path::{Path, PathBuf};

use anyhow::Context;
use globset::{Glob, GlobSet, GlobSetBuilder};
use walkdir::WalkDir;

/// The expanded command line.
#[derive(Debug, Default)]
pub struct Inputs {
    /// One label per PATH, as the user wrote it, in command-line order.
    pub groups: Vec<String>,
    /// Every input, grouped by PATH in command-line order, sorted by file
    /// name within a folder.
    pub items: Vec<Input>,
    /// Files in folders that were not taken (no supported extension, or
    /// not matching `--glob`).
    pub skipped: usize,
}

/// One thing to score.
#[derive(Debug, Clone)]
pub struct Input {
    /// Index into [`Inputs::groups`].
    pub group: usize,
    /// The file as reported (the folder joined with the path inside it).
    pub file: String,
    /// Where to read it from, or why it cannot be read.
    pub source: Source,
}

/// Where an input comes from.
#[derive(Debug, Clone)]
pub enum Source {
    /// A file on disk.
    File(PathBuf),
    /// One of the motions built into the binary ([`crate::bundled`]).
    Bundled(usize),
    /// Found while walking but unreadable (a dangling link, a loop, a
    /// folder that cannot be listed): the error message.
    Invalid(String),
}

/// The bundled example motions, as one group `bundled`.
pub fn bundled() -> Inputs {
    Inputs {
        groups: vec!["bundled".into()],
        items: crate::bundled::NAMES
            .iter()
            .enumerate()
            .map(|(i, name)| Input {
                group: 0,
                file: (*name).to_string(),
                source: Source::Bundled(i),
            })
            .collect(),
        skipped: 0,
    }
}

/// Expands `paths` (files and folders) with the `--glob` patterns.
///
/// # Errors
/// A malformed glob pattern (a usage error). Unreadable paths are not
/// errors here: they become [`Source::Invalid`] entries.
pub fn collect(paths: &[PathBuf], globs: &[String]) -> anyhow::Result<Inputs> {
    let glob = glob_set(globs)?;
    let mut inputs = Inputs::default();
    for (group, path) in paths.iter().enumerate() {
        inputs.groups.push(path.display().to_string());
        if path.is_dir() {
            walk(group, path, glob.as_ref(), &mut inputs);
        } else {
            let source = match dangling(path) {
                Some(message) => Source::Invalid(message),
                None => Source::File(path.clone()),
            };
            inputs.items.push(Input {
                group,
                file: path.display().to_string(),
                source,
            });
        }
    }
    Ok(inputs)
}

/// The `--glob` patterns as one set (`None`: no pattern given).
fn glob_set(globs: &[String]) -> anyhow::Result<Option<GlobSet>> {
    if globs.is_empty() {
        return Ok(None);
    }
    let mut builder = GlobSetBuilder::new();
    for pattern in globs {
        builder.add(Glob::new(pattern).with_context(|| format!("--glob {pattern:?}"))?);
    }
    Ok(Some(builder.build().context("--glob")?))
}

/// Walks one folder into `inputs`.
fn walk(group: usize, root: &Path, glob: Option<&GlobSet>, inputs: &mut Inputs) {
    let walker = WalkDir::new(root)
        .follow_links(true)
        .sort_by_file_name()
        .into_iter();
    for entry in walker {
        match entry {
            Ok(entry) => {
                if entry.file_type().is_dir() {
                    continue;
                }
                let path = entry.path();
                if wanted(root, path, glob) {
                    inputs.items.push(Input {
                        group,
                        file: path.display().to_string(),
                        source: Source::File(path.to_path_buf()),
                    });
                } else {
                    inputs.skipped += 1;
                }
            }
            Err(err) => {
                let Some(path) = err.path().map(Path::to_path_buf) else {
                    continue;
                };
                // A dangling link that would not have been taken is as
                // irrelevant as any other file we skip.
                let is_link = path.is_symlink();
                if is_link && !wanted(root, &path, glob) {
                    inputs.skipped += 1;
                    continue;
                }
                let message = dangling(&path).unwrap_or_else(|| {
                    let cause = err
                        .io_error()
                        .map_or_else(|| err.to_string(), ToString::to_string);
                    if err.loop_ancestor().is_some() {
                        format!("symbolic link loop: {cause}")
                    } else {
                        format!("cannot read: {cause}")
                    }
                });
                inputs.items.push(Input {
                    group,
                    file: path.display().to_string(),
                    source: Source::Invalid(message),
                });
            }
        }
    }
}

/// Whether a file found in `root` is taken.
fn wanted(root: &Path, path: &Path, glob: Option<&GlobSet>) -> bool {
    match glob {
        Some(set) => set.is_match(path.strip_prefix(root).unwrap_or(path)),
        None => path.extension().and_then(|e| e.to_str()).is_some_and(|e| {
            humos_io::SUPPORTED_EXTENSIONS
                .iter()
                .any(|s| s.eq_ignore_ascii_case(e))
        }),
    }
}

/// The error of a symbolic link whose target does not exist, if `path` is
/// one.
fn dangling(path: &Path) -> Option<String> {
    if path.is_symlink() && !path.exists() {
        let target = std::fs::read_link(path)
            .map(|t| t.display().to_string())
            .unwrap_or_else(|_| "?".into());
        Some(format!(
            "dangling symbolic link (its target {target} does not exist)"
        ))
    } else {
        None
    }
}

/// The path of `file` inside its group `group` (what `humos compare`
/// matches sequences by): the part after the folder, or the file name of a
/// file named on the command line.
pub fn relative_to_group<'a>(file: &'a str, group: &str) -> &'a str {
    if file == group {
        return Path::new(file)
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or(file);
    }
    file.strip_prefix(group)
        .map(|rest| rest.trim_start_matches(['/', std::path::MAIN_SEPARATOR]))
        .filter(|rest| !rest.is_empty())
        .unwrap_or(file)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_drop_the_group() {
        assert_eq!(relative_to_group("runs/a/x.npz", "runs/a"), "x.npz");
        assert_eq!(relative_to_group("runs/a/b/x.npz", "runs/a/"), "b/x.npz");
        assert_eq!(relative_to_group("dir/x.npz", "dir/x.npz"), "x.npz");
        assert_eq!(relative_to_group("bundled/walk", "bundled"), "walk");
    }
}
