//! Shared helpers of the CLI tests: run a built tool in a fresh temporary
//! directory, write fixtures, feed stdin on a thread (so a tool that writes
//! a lot before it reads all its input cannot deadlock the test), and check
//! exit codes, stderr and what a failed run left behind. A module of the
//! test binary (`tests/tests.rs`), which every other module uses.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The built tool called `tool`.
pub fn exe(tool: &str) -> &'static str {
    match tool {
        "creatmat" => env!("CARGO_BIN_EXE_creatmat"),
        "naplab" => env!("CARGO_BIN_EXE_naplab"),
        "napfld" => env!("CARGO_BIN_EXE_napfld"),
        "conv" => env!("CARGO_BIN_EXE_conv"),
        "expfile" => env!("CARGO_BIN_EXE_expfile"),
        "uds2ascii" => env!("CARGO_BIN_EXE_uds2ascii"),
        "nap9" => env!("CARGO_BIN_EXE_nap9"),
        "napcal" => env!("CARGO_BIN_EXE_napcal"),
        "naptol" => env!("CARGO_BIN_EXE_naptol"),
        "napplot" => env!("CARGO_BIN_EXE_napplot"),
        "napcfc" => env!("CARGO_BIN_EXE_napcfc"),
        "napinj" => env!("CARGO_BIN_EXE_napinj"),
        "naprun" => env!("CARGO_BIN_EXE_naprun"),
        other => panic!("no tool {other}"),
    }
}

/// The directory of the built tools (to put on PATH for shell pipelines).
pub fn bin_dir() -> PathBuf {
    Path::new(exe("conv")).parent().unwrap().to_path_buf()
}

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A shipped error-term matrix, e.g. `erterm("ERTERM009.DAT")`.
pub fn erterm(name: &str) -> PathBuf {
    root().join("testdata/erterm").join(name)
}

/// What a finished run gave.
#[derive(Debug)]
pub struct Run {
    /// Exit code (-1 if killed by a signal).
    pub code: i32,
    /// Everything written to stdout.
    pub stdout: Vec<u8>,
    /// Everything written to stderr, as text.
    pub stderr: String,
}

impl Run {
    /// What a finished process gave.
    fn of(out: std::process::Output) -> Run {
        Run {
            code: out.status.code().unwrap_or(-1),
            stdout: out.stdout,
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        }
    }

    /// stdout as text.
    pub fn out(&self) -> &str {
        std::str::from_utf8(&self.stdout).expect("stdout is UTF-8")
    }

    /// Asserts exit 0 and returns self.
    #[track_caller]
    pub fn ok(&self) -> &Run {
        assert_eq!(self.code, 0, "expected success; stderr:\n{}", self.stderr);
        self
    }

    /// Asserts exit 0 and an empty stderr.
    #[track_caller]
    pub fn quiet_ok(&self) -> &Run {
        self.ok();
        assert_eq!(self.stderr, "", "expected nothing on stderr");
        self
    }

    /// Asserts a data failure (exit 1) whose stderr is exactly one line that
    /// starts with `<tool>: <prefix>`, and no panic.
    #[track_caller]
    pub fn fails(&self, tool: &str, prefix: &str) -> &Run {
        assert_no_panic(&self.stderr);
        assert_eq!(self.code, 1, "expected exit 1; stderr:\n{}", self.stderr);
        let msg = self.stderr.strip_suffix('\n').unwrap_or(&self.stderr);
        assert!(
            !msg.contains('\n'),
            "expected one line on stderr, found:\n{}",
            self.stderr
        );
        let want = format!("{tool}: {prefix}");
        assert!(
            msg.starts_with(&want),
            "expected stderr to start with {want:?}, found:\n{msg}"
        );
        self
    }

    /// Asserts a usage failure: clap's exit 2, its `error: ` message that
    /// mentions `token`, and no panic.
    #[track_caller]
    pub fn usage(&self, token: &str) -> &Run {
        assert_no_panic(&self.stderr);
        assert_eq!(self.code, 2, "expected exit 2; stderr:\n{}", self.stderr);
        assert!(
            self.stderr.starts_with("error: ") && self.stderr.contains(token),
            "expected a usage error about {token:?}, found:\n{}",
            self.stderr
        );
        self
    }
}

/// Asserts that stderr shows no panic.
#[track_caller]
pub fn assert_no_panic(stderr: &str) {
    assert!(!stderr.contains("panicked"), "the tool panicked:\n{stderr}");
}

/// A fresh temporary working directory, removed when dropped.
pub struct Dir {
    tmp: tempfile::TempDir,
}

impl Dir {
    /// A new empty directory.
    pub fn new() -> Dir {
        Dir {
            tmp: tempfile::tempdir().unwrap(),
        }
    }

    /// Its path.
    pub fn path(&self) -> &Path {
        self.tmp.path()
    }

    /// The path of `name` in it.
    pub fn join(&self, name: &str) -> PathBuf {
        self.path().join(name)
    }

    /// Writes a fixture and returns its name (relative to the directory, as
    /// the tools run there and messages then carry the short name).
    pub fn write(&self, name: &str, content: impl AsRef<[u8]>) -> String {
        fs::write(self.join(name), content).unwrap();
        name.to_string()
    }

    /// Reads a file of the directory as text.
    pub fn read(&self, name: &str) -> String {
        fs::read_to_string(self.join(name)).unwrap()
    }

    /// The names in the directory, sorted (hidden files included, so a
    /// stray `.nap-*.tmp` shows).
    pub fn listing(&self) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(self.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// Runs `tool` here with `args`.
    pub fn run(&self, tool: &str, args: &[&str]) -> Run {
        self.run_stdin(tool, args, None)
    }

    /// Runs `tool` here with `args`, feeding `stdin` (if any) on a thread.
    pub fn run_stdin(&self, tool: &str, args: &[&str], stdin: Option<&[u8]>) -> Run {
        run_in(tool, self.path(), args, stdin)
    }

    /// Runs `script` through `sh -c` here, with the built tools first on
    /// PATH, `testdata` reachable as in the repository root and `NAP` the
    /// repository root (as the README sets it).
    pub fn sh(&self, script: &str) -> Run {
        let testdata = self.join("testdata");
        if !testdata.exists() {
            symlink_dir(&root().join("testdata"), &testdata);
        }
        let path = std::env::var_os("PATH").unwrap_or_default();
        let mut paths = vec![bin_dir()];
        paths.extend(std::env::split_paths(&path));
        let mut cmd = Command::new("sh");
        cmd.arg("-c")
            .arg(script)
            .env("PATH", std::env::join_paths(paths).unwrap())
            .env("NAP", root());
        self.spawn(cmd, None)
    }

    fn spawn(&self, cmd: Command, stdin: Option<&[u8]>) -> Run {
        Run::of(spawn_in(cmd, self.path(), stdin))
    }
}

/// Runs `tool` in `dir` with `args`, feeding `stdin` (if any) on a thread.
pub fn run_in(tool: &str, dir: &Path, args: &[&str], stdin: Option<&[u8]>) -> Run {
    let mut cmd = Command::new(exe(tool));
    cmd.args(args);
    Run::of(spawn_in(cmd, dir, stdin))
}

/// Runs `tool` in `dir` with `args`; it must succeed (the message shows the
/// command and its stderr).
#[track_caller]
pub fn ok_in(tool: &str, dir: &Path, args: &[&str]) -> Run {
    let r = run_in(tool, dir, args, None);
    assert!(r.code == 0, "{tool} {args:?}: {}", r.stderr);
    r
}

/// Runs `tool` in `dir` with `args`; it must exit with `code`, writing
/// nothing on stdout. Returns its stderr.
#[track_caller]
pub fn fails_in(tool: &str, dir: &Path, args: &[&str], code: i32) -> String {
    let r = run_in(tool, dir, args, None);
    assert_eq!(r.code, code, "{tool} {args:?}: {}", r.stderr);
    assert!(r.stdout.is_empty(), "{tool} {args:?} wrote to stdout");
    r.stderr
}

/// Runs `cmd` in `dir`, feeding `stdin` (if any) on a thread so that a tool
/// writing much before it reads all its input cannot deadlock the test.
pub fn spawn_in(mut cmd: Command, dir: &Path, stdin: Option<&[u8]>) -> std::process::Output {
    cap_file_size(&mut cmd);
    let mut child = cmd
        .current_dir(dir)
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let feeder = stdin.map(|bytes| {
        let bytes = bytes.to_vec();
        let mut pipe = child.stdin.take().unwrap();
        // A tool may fail and close stdin before reading it all; that
        // broken pipe is the tool's answer, not the test's failure.
        std::thread::spawn(move || pipe.write_all(&bytes).ok())
    });
    let out = child.wait_with_output().unwrap();
    if let Some(f) = feeder {
        f.join().unwrap();
    }
    out
}

/// The most any file a tool writes in a test may take: far above what any
/// test writes (the largest are tens of MB), far below a full disk.
pub const FILE_SIZE_CAP: u64 = 2 << 30;

/// Caps the size of every file the child (and what it starts) writes at
/// [`FILE_SIZE_CAP`], as `ulimit -f` does: a run that does not stop (a
/// test that failed before stopping it, a tool that loops) is ended by
/// SIGXFSZ instead of filling the disk. Only the soft limit is set, so a
/// test's own `ulimit -f` still works below it.
#[cfg(unix)]
pub fn cap_file_size(cmd: &mut Command) {
    // SAFETY: `getrlimit` and `setrlimit` are async-signal-safe, as
    // `pre_exec` requires, and only touch the child.
    unsafe {
        std::os::unix::process::CommandExt::pre_exec(cmd, || {
            let mut lim: libc::rlimit = std::mem::zeroed();
            if libc::getrlimit(libc::RLIMIT_FSIZE, &mut lim) == 0 && lim.rlim_cur > FILE_SIZE_CAP {
                lim.rlim_cur = FILE_SIZE_CAP;
                libc::setrlimit(libc::RLIMIT_FSIZE, &lim);
            }
            Ok(())
        });
    }
}

#[cfg(not(unix))]
pub fn cap_file_size(_cmd: &mut Command) {}

#[cfg(unix)]
fn symlink_dir(src: &Path, dst: &Path) {
    std::os::unix::fs::symlink(src, dst).unwrap();
}

#[cfg(not(unix))]
fn symlink_dir(src: &Path, dst: &Path) {
    std::os::windows::fs::symlink_dir(src, dst).unwrap();
}

/// The pulses of the report's Test 6: 20,000 rad/s^2 half-sines about all
/// three axes for 0.1 s, no linear input.
pub const TEST6_PULSES: [&str; 6] = [
    "--wdot-x",
    "halfsine:20000,0.1",
    "--wdot-y",
    "halfsine:20000,0.1",
    "--wdot-z",
    "halfsine:20000,0.1",
];

/// The naplab run of the report's Test 6 (ERTERM009 as `E.DAT`, the
/// [`TEST6_PULSES`]), as the args after `naplab`.
pub const TEST6: [&str; 8] = [
    TEST6_PULSES[0],
    TEST6_PULSES[1],
    TEST6_PULSES[2],
    TEST6_PULSES[3],
    TEST6_PULSES[4],
    TEST6_PULSES[5],
    "--errors",
    "E.DAT",
];

/// A one-channel UDS-1992 file: `y` (rounded to single precision) from
/// point `nfp`, every `del` s of time, in `yunits`, numbers in `form`.
pub fn uds_channel(
    y: &[f64],
    nfp: i32,
    del: f32,
    yunits: &str,
    form: nap_io::uds::NumForm,
) -> Vec<u8> {
    let mut f = nap_io::uds::UdsFile::default();
    f.header.filever = "UDS-1992".into();
    f.header.nchan = 1;
    f.header.fileform = "Y".into();
    f.header.numform = form;
    f.curve.chanform = "Y".into();
    f.curve.yunits = yunits.into();
    f.curve.xtyp = "TIME".into();
    f.curve.xunits = "SECONDS".into();
    f.curve.nfp = nfp;
    f.curve.nlp = nfp + y.len() as i32 - 1;
    f.curve.del = del;
    f.curve.sclfac = 1.0;
    f.y = y.to_vec();
    nap_io::uds::write_uds(&f).unwrap()
}

/// Writes `E.DAT` (ERTERM009) and `lab.csv`, the naplab run of Test 6, in
/// `dir` (plus `lab.rep` in the report layout when `report`).
pub fn test6_lab(dir: &Dir, report: bool) {
    dir.write("E.DAT", fs::read(erterm("ERTERM009.DAT")).unwrap());
    let mut args = TEST6.to_vec();
    args.extend(["-o", "lab.csv"]);
    dir.run("naplab", &args).quiet_ok();
    if report {
        let mut args = TEST6.to_vec();
        args.extend(["--format", "report", "-o", "lab.rep"]);
        dir.run("naplab", &args).quiet_ok();
    }
}

/// The columns of a CSV with a header row: (names, rows of f64).
pub fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let names = lines
        .next()
        .expect("a header row")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
        .collect();
    (names, rows)
}

/// The data lines of a text file (comments `#`/`*` and blank lines out).
pub fn data_lines(text: &str) -> Vec<&str> {
    text.lines()
        .filter(|l| {
            let t = l.trim_start();
            !(t.is_empty() || t.starts_with('#') || t.starts_with('*'))
        })
        .collect()
}

/// The rows of numbers of a blank- and/or comma-separated text file,
/// comments skipped.
pub fn parse_rows(text: &str) -> Vec<Vec<f64>> {
    data_lines(text)
        .iter()
        .map(|l| {
            l.split(|c: char| c == ',' || c.is_whitespace())
                .filter(|x| !x.is_empty())
                .map(|x| x.parse::<f64>().unwrap())
                .collect()
        })
        .collect()
}

/// A file of the repository's testdata, as a path string.
pub fn testdata(rel: &str) -> String {
    root()
        .join("testdata")
        .join(rel)
        .to_string_lossy()
        .into_owned()
}

/// Asserts a data failure (exit 1): one line on stderr starting with
/// `<tool>: ` and containing `needle` somewhere, and no panic (for messages
/// whose start is a path the test does not know exactly).
#[track_caller]
pub fn assert_fails(r: &Run, tool: &str, needle: &str) {
    r.fails(tool, "");
    assert!(
        r.stderr.contains(needle),
        "expected '{needle}' in: {}",
        r.stderr
    );
}

/// The rows of a csv trace (header skipped) as f64.
pub fn csv_rows(text: &str) -> Vec<Vec<f64>> {
    parse_csv(text).1
}
