//! Running the built binaries in a fresh temporary directory (for the
//! creatmat, naplab and napfld tests).
#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// A temporary working directory, removed when dropped.
pub struct Dir {
    pub dir: tempfile::TempDir,
}

impl Dir {
    pub fn new() -> Dir {
        Dir {
            dir: tempfile::tempdir().expect("temporary directory"),
        }
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.path(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    pub fn read(&self, name: &str) -> String {
        std::fs::read_to_string(self.path(name)).unwrap()
    }

    /// Names of the files in the directory, sorted.
    pub fn files(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(self.dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// Runs `tool` with `args` in this directory, feeding `stdin`.
    pub fn run(&self, tool: &str, args: &[&str], stdin: Option<&[u8]>) -> Output {
        run_in(self.dir.path(), tool, args, stdin)
    }
}

/// Path of a built binary of this package.
pub fn bin(tool: &str) -> PathBuf {
    let exe = match tool {
        "creatmat" => env!("CARGO_BIN_EXE_creatmat"),
        "naplab" => env!("CARGO_BIN_EXE_naplab"),
        "napfld" => env!("CARGO_BIN_EXE_napfld"),
        other => panic!("unknown tool {other}"),
    };
    PathBuf::from(exe)
}

/// The repository's testdata file `rel`.
pub fn testdata(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("testdata")
        .join(rel)
        .to_string_lossy()
        .into_owned()
}

pub fn run_in(dir: &Path, tool: &str, args: &[&str], stdin: Option<&[u8]>) -> Output {
    let mut child = Command::new(bin(tool))
        .args(args)
        .current_dir(dir)
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    if let Some(data) = stdin {
        // Feed stdin on a thread so a large input cannot deadlock against
        // a full stdout pipe.
        let mut sin = child.stdin.take().unwrap();
        let data = data.to_vec();
        std::thread::spawn(move || {
            let _ignored = sin.write_all(&data);
        });
    }
    child.wait_with_output().expect("wait")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

/// Asserts a failed run: exit 1, one line on stderr starting with `tool: `
/// and containing `needle`, no panic.
pub fn assert_fails(o: &Output, tool: &str, needle: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "stderr: {err}");
    assert!(err.starts_with(&format!("{tool}: ")), "stderr: {err}");
    assert!(err.contains(needle), "expected '{needle}' in: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// Parses a csv trace (header + rows) into rows of f64.
pub fn csv_rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}
