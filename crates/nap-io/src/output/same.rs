//! The refusal of an output that would overwrite an input or another
//! output: `creatmat f.dat -o f.dat` would read the file and then replace
//! it, `napcal fit ... -o F --report F` would write the report over the
//! coefficients. A tool lists the files of its run in a [`RunFiles`] and
//! checks them before it reads anything.
//!
//! Files are compared by what they are, not by how they are named: an
//! existing file by its device and inode (so `./f.dat`, a symbolic link to
//! it and a hard link of it are all `f.dat`), an output that does not exist
//! yet by its directory's device and inode and its name, after following
//! symbolic links as the output will ([`super::final_target`]). `-` is
//! stdin or stdout: compared by what it is when that is a regular file
//! (`tool - < f.dat -o f.dat`, `tool f.dat >> f.dat`), and two outputs to
//! stdout are refused. Devices and FIFOs (`/dev/null`, a pipe) are never
//! the same file as anything: reading one does not change it.

use super::{display_name, final_target};
use std::ffi::OsString;
use std::path::Path;
use thiserror::Error;

/// An output that is the same file as an input or as another output.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum SameFileError {
    /// Writing the output would replace an input.
    #[error(
        "the output {output} is the same file as the input {input}: writing it would destroy \
         the input (choose another output)"
    )]
    Input {
        /// The output, as given (`<stdout>` for `-`).
        output: String,
        /// The input, as given (`<stdin>` for `-`).
        input: String,
    },
    /// Two outputs are one file: the second would replace the first.
    #[error("the outputs {first} and {second} are the same file: one would overwrite the other")]
    Outputs {
        /// The first output, as given.
        first: String,
        /// The second.
        second: String,
    },
}

/// What a file is, for comparing names.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Identity {
    /// An existing regular file: device and inode.
    File(u64, u64),
    /// An output still to be created: its directory's device and inode,
    /// and its name in it.
    New(u64, u64, OsString),
    /// Stdout, whatever it is.
    Stdout,
}

/// The input and output files of one run, to be checked before anything is
/// read: `RunFiles::new().input(&errfile).output(out).check()?`.
#[derive(Debug, Default, Clone)]
pub struct RunFiles {
    inputs: Vec<String>,
    outputs: Vec<String>,
}

impl RunFiles {
    /// No files yet.
    pub fn new() -> RunFiles {
        RunFiles::default()
    }

    /// An input (`-` is stdin).
    pub fn input(mut self, path: &str) -> RunFiles {
        self.inputs.push(path.to_string());
        self
    }

    /// Several inputs; an `Option` is an input given or not.
    pub fn inputs<S: AsRef<str>>(mut self, paths: impl IntoIterator<Item = S>) -> RunFiles {
        self.inputs
            .extend(paths.into_iter().map(|p| p.as_ref().to_string()));
        self
    }

    /// A tool's output: `None` and `-` are stdout.
    pub fn output(mut self, path: Option<&str>) -> RunFiles {
        self.outputs.push(path.unwrap_or("-").to_string());
        self
    }

    /// Outputs that are files when given (an `Option` not given is none).
    pub fn outputs<S: AsRef<str>>(mut self, paths: impl IntoIterator<Item = S>) -> RunFiles {
        self.outputs
            .extend(paths.into_iter().map(|p| p.as_ref().to_string()));
        self
    }

    /// Refuses an output that is an input, or that another output is. A
    /// file that cannot be looked at (missing, unreadable) is not refused
    /// here: opening it gives the error that says why.
    pub fn check(&self) -> Result<(), SameFileError> {
        let names: Vec<String> = self.inputs.iter().map(|p| display_name(p, true)).collect();
        super::temporaries::set_run_inputs(names.join(", "));
        let outputs: Vec<(String, Vec<Identity>)> = self
            .outputs
            .iter()
            .map(|p| (display_name(p, false), output_identity(p)))
            .collect();
        for input in &self.inputs {
            let Some(id) = input_identity(input) else {
                continue;
            };
            if let Some((output, _)) = outputs.iter().find(|(_, ids)| ids.contains(&id)) {
                return Err(SameFileError::Input {
                    output: output.clone(),
                    input: display_name(input, true),
                });
            }
        }
        for (i, (first, a)) in outputs.iter().enumerate() {
            for (second, b) in &outputs[i + 1..] {
                if a.iter().any(|x| b.contains(x)) {
                    return Err(SameFileError::Outputs {
                        first: first.clone(),
                        second: second.clone(),
                    });
                }
            }
        }
        Ok(())
    }
}

/// What an input is: a regular file's device and inode (`-`: stdin's).
fn input_identity(path: &str) -> Option<Identity> {
    let p = if path == "-" { STDIN } else { path };
    existing(Path::new(p))
}

/// What an output is, in every way it can be met: stdout (and, when stdout
/// is a regular file, that file); an existing regular file; or a new name
/// in an existing directory.
fn output_identity(path: &str) -> Vec<Identity> {
    if path == "-" {
        return std::iter::once(Identity::Stdout)
            .chain(existing(Path::new(STDOUT)))
            .collect();
    }
    let Ok(target) = final_target(Path::new(path)) else {
        return Vec::new();
    };
    match std::fs::metadata(&target) {
        Ok(_) => existing(&target).into_iter().collect(),
        Err(_) => {
            let dir = match target.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            match (std::fs::metadata(dir), target.file_name()) {
                (Ok(meta), Some(name)) if meta.is_dir() => {
                    let (dev, ino) = dev_ino(&meta);
                    vec![Identity::New(dev, ino, name.to_os_string())]
                }
                _ => Vec::new(),
            }
        }
    }
}

/// Where stdin and stdout can be looked at as files.
const STDIN: &str = "/dev/stdin";
const STDOUT: &str = "/dev/stdout";

/// An existing regular file's identity (links followed).
fn existing(path: &Path) -> Option<Identity> {
    let meta = std::fs::metadata(path).ok()?;
    if !meta.is_file() {
        return None;
    }
    let (dev, ino) = dev_ino(&meta);
    Some(Identity::File(dev, ino))
}

/// A file's device and inode: two names with the same pair are one file.
#[cfg(unix)]
pub fn dev_ino(meta: &std::fs::Metadata) -> (u64, u64) {
    use std::os::unix::fs::MetadataExt;
    (meta.dev(), meta.ino())
}

/// Without inodes, no two files are known to be one (the check passes).
#[cfg(not(unix))]
pub fn dev_ino(_meta: &std::fs::Metadata) -> (u64, u64) {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    (
        u64::MAX,
        NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
    )
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::fs;

    fn s(p: &Path) -> String {
        p.to_str().unwrap().to_string()
    }

    #[test]
    fn an_input_given_again_as_output_is_refused_by_inode_not_name() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("f.dat");
        fs::write(&f, b"input").unwrap();
        let link = dir.path().join("link");
        std::os::unix::fs::symlink("f.dat", &link).unwrap();
        let hard = dir.path().join("hard");
        fs::hard_link(&f, &hard).unwrap();
        let dotted = format!("{}/./f.dat", dir.path().display());
        for out in [s(&f), dotted, s(&link), s(&hard)] {
            let e = RunFiles::new()
                .input(&s(&f))
                .output(Some(&out))
                .check()
                .unwrap_err();
            assert_eq!(
                e,
                SameFileError::Input {
                    output: out.clone(),
                    input: s(&f)
                }
            );
        }
        // A dangling link's target is the output's file.
        let new = dir.path().join("new.csv");
        let dangling = dir.path().join("dangling");
        std::os::unix::fs::symlink("new.csv", &dangling).unwrap();
        let e = RunFiles::new()
            .output(Some(&s(&new)))
            .outputs([s(&dangling)])
            .check()
            .unwrap_err();
        assert!(matches!(e, SameFileError::Outputs { .. }), "{e}");
        // Different files, devices and absent inputs pass.
        let other = dir.path().join("other.dat");
        RunFiles::new()
            .input(&s(&f))
            .inputs(Some("/dev/null"))
            .inputs(None::<&str>)
            .input(&s(&dir.path().join("missing")))
            .output(Some(&s(&other)))
            .outputs(["/dev/null"])
            .check()
            .unwrap();
        assert!(!other.exists(), "checking creates nothing");
    }

    #[test]
    fn two_outputs_of_one_name_or_both_stdout_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let a = s(&dir.path().join("F"));
        let b = format!("{}/../{}/F", dir.path().display(), {
            dir.path().file_name().unwrap().to_str().unwrap()
        });
        let e = RunFiles::new()
            .output(Some(&a))
            .outputs([&b])
            .check()
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("the outputs {a} and {b} are the same file: one would overwrite the other")
        );
        let e = RunFiles::new()
            .output(None)
            .outputs(["-"])
            .check()
            .unwrap_err();
        assert_eq!(
            e,
            SameFileError::Outputs {
                first: "<stdout>".into(),
                second: "<stdout>".into()
            }
        );
    }
}
