//! Data loss and litter (output over input, links, permissions, signals, a
//! closed stdout) and runaway sizes and memory.
//!
//! Each case runs the built tools and asserts the exit code, that the
//! message names the file, that no temporary or output file is left, and
//! that the inputs are unchanged (a snapshot of the whole directory, links
//! and modes included, taken before the run).

use crate::common::{erterm, spawn_in, testdata, Dir, Run};
use std::collections::BTreeMap;
use std::fs;
use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// What a directory holds, recursively: each entry's kind, mode and
/// contents (a link's target text), so that "unchanged" means unchanged.
type Snapshot = BTreeMap<String, String>;

fn snapshot(dir: &Path) -> Snapshot {
    let mut out = BTreeMap::new();
    walk(dir, "", &mut out);
    out
}

fn walk(dir: &Path, prefix: &str, out: &mut Snapshot) {
    for entry in fs::read_dir(dir).unwrap() {
        let entry = entry.unwrap();
        let name = format!("{prefix}{}", entry.file_name().to_string_lossy());
        let meta = fs::symlink_metadata(entry.path()).unwrap();
        let what = if meta.file_type().is_symlink() {
            format!("link -> {}", fs::read_link(entry.path()).unwrap().display())
        } else if meta.is_dir() {
            walk(&entry.path(), &format!("{name}/"), out);
            format!("dir {:o}", meta.mode() & 0o7777)
        } else {
            let bytes = fs::read(entry.path()).unwrap();
            format!(
                "file {:o} {} bytes {:x}",
                meta.mode() & 0o7777,
                bytes.len(),
                fnv(&bytes)
            )
        };
        out.insert(name, what);
    }
}

/// FNV-1a, to compare contents without keeping them.
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Whether a temporary output file is in `dir` (names only: a running
/// tool's temporary file may be large).
fn has_temporary(dir: &Dir) -> bool {
    dir.listing().iter().any(|n| n.starts_with(".nap-"))
}

/// Temporary output files left in a snapshot.
fn temporaries(s: &Snapshot) -> Vec<&String> {
    s.keys()
        .filter(|k| {
            let base = k.rsplit('/').next().unwrap_or(k);
            base.starts_with(".nap-")
        })
        .collect()
}

/// Asserts a refusal: exit 1, one line `tool: ...` holding every `needle`,
/// and the directory exactly as it was.
#[track_caller]
fn refused(r: &Run, tool: &str, needles: &[&str], dir: &Dir, before: &Snapshot) {
    r.fails(tool, "");
    for n in needles {
        assert!(r.stderr.contains(n), "expected {n:?} in: {}", r.stderr);
    }
    assert_eq!(
        &snapshot(dir.path()),
        before,
        "the run changed the directory"
    );
}

/// `E.DAT` (ERTERM009), its coefficients `c.coef` and the Test 6 trace
/// `lab.csv`.
fn fixtures() -> Dir {
    let dir = Dir::new();
    crate::common::test6_lab(&dir, false);
    dir.run("creatmat", &["E.DAT", "-o", "c.coef"]).quiet_ok();
    dir
}

/// The message of an output that is the input.
fn same(output: &str, input: &str) -> String {
    format!("the output {output} is the same file as the input {input}")
}

// ---------------------------------------------------------------------------
// Item 1: an output that is an input, or another output.

#[test]
fn an_output_that_is_the_input_is_refused_by_any_name_before_reading() {
    let dir = fixtures();
    fs::copy(erterm("ERTERM009.DAT"), dir.join("f.dat")).unwrap();
    std::os::unix::fs::symlink("f.dat", dir.join("link.dat")).unwrap();
    fs::hard_link(dir.join("f.dat"), dir.join("hard.dat")).unwrap();
    let before = snapshot(dir.path());
    for out in ["f.dat", "./f.dat", "link.dat", "hard.dat"] {
        let r = dir.run("creatmat", &["f.dat", "-o", out]);
        refused(&r, "creatmat", &[&same(out, "f.dat")], &dir, &before);
    }
    // Nothing is read first: a file that is not an error-term file at all
    // gets the same refusal, not a parse error.
    dir.write("junk.dat", "not an error-term file\n");
    let before = snapshot(dir.path());
    let r = dir.run("creatmat", &["junk.dat", "-o", "junk.dat"]);
    refused(
        &r,
        "creatmat",
        &[&same("junk.dat", "junk.dat")],
        &dir,
        &before,
    );
}

#[test]
fn every_tool_refuses_to_write_over_any_of_its_inputs() {
    let dir = fixtures();
    dir.write("q.txt", "0\n1\n2\n");
    fs::copy(testdata("uds/nap_IEEE.uds"), dir.join("f.uds")).unwrap();
    let exp = "0 0 0 0 0 0 0\n0.001 1 0 0 0 0 0\n0.002 2 0 0 0 0 0\n";
    dir.write("exp.dat", exp);
    dir.run(
        "napcal",
        &[
            "plan",
            "E.DAT",
            "--tests",
            "1",
            "--duration",
            "0.01",
            "--dir",
            "cal",
        ],
    )
    .ok();
    let nine: Vec<String> = [
        "a0x", "a0y", "a0z", "a1y", "a1z", "a2x", "a2z", "a3x", "a3y",
    ]
    .iter()
    .flat_map(|c| [format!("--{c}"), "exp.dat:ax".to_string()])
    .collect();
    let mut nap9: Vec<&str> = nine.iter().map(String::as_str).collect();
    nap9.extend(["--arms", "1", "-o", "exp.dat"]);
    let cases: Vec<(&str, Vec<&str>, &str, &str)> = vec![
        (
            "napfld",
            vec![
                "--coef",
                "c.coef",
                "--wdot-x",
                "halfsine:1,0.1",
                "-o",
                "c.coef",
            ],
            "c.coef",
            "c.coef",
        ),
        (
            "napfld",
            vec!["--coef", "c.coef", "--input", "lab.csv", "-o", "lab.csv"],
            "lab.csv",
            "lab.csv",
        ),
        (
            "napfld",
            vec![
                "--coef",
                "c.coef",
                "--input",
                "exp.dat",
                "--reference",
                "lab.csv",
                "-o",
                "./lab.csv",
            ],
            "./lab.csv",
            "lab.csv",
        ),
        (
            "naplab",
            vec!["--errors", "E.DAT", "-o", "E.DAT"],
            "E.DAT",
            "E.DAT",
        ),
        (
            "naplab",
            vec!["--errors", "E.DAT", "--input", "exp.dat", "-o", "exp.dat"],
            "exp.dat",
            "exp.dat",
        ),
        (
            "conv",
            vec!["-p", "rx", "lab.csv", "-o", "lab.csv"],
            "lab.csv",
            "lab.csv",
        ),
        (
            "expfile",
            vec!["--dt", "0.001", "--qdotx", "q.txt", "-o", "q.txt"],
            "q.txt",
            "q.txt",
        ),
        ("uds2ascii", vec!["f.uds", "-o", "f.uds"], "f.uds", "f.uds"),
        ("nap9", nap9, "exp.dat", "exp.dat"),
        (
            "naptol",
            vec!["--nominal", "E.DAT", "-o", "E.DAT"],
            "E.DAT",
            "E.DAT",
        ),
        (
            "napcal",
            vec!["fit", "lab.csv", "-o", "lab.csv"],
            "lab.csv",
            "lab.csv",
        ),
        (
            "napcal",
            vec!["fit", "lab.csv", "-o", "fit.coef", "--report", "lab.csv"],
            "lab.csv",
            "lab.csv",
        ),
        (
            "napcal",
            vec![
                "fit",
                "--manifest",
                "cal/manifest.txt",
                "-o",
                "cal/manifest.txt",
            ],
            "cal/manifest.txt",
            "cal/manifest.txt",
        ),
        (
            "napcal",
            vec![
                "fit",
                "--manifest",
                "cal/manifest.txt",
                "-o",
                "cal/test1a-plus.csv",
            ],
            "cal/test1a-plus.csv",
            "cal/test1a-plus.csv",
        ),
        (
            "napcal",
            vec!["plan", "cal/test1a-plus.csv", "--dir", "cal"],
            "cal/test1a-plus.csv",
            "cal/test1a-plus.csv",
        ),
        (
            "napcfc",
            vec!["--cfc", "60", "lab.csv", "-o", "lab.csv"],
            "lab.csv",
            "lab.csv",
        ),
        (
            "napcfc",
            vec!["--cfc", "60", "--dt", "0.001", "q.txt", "-o", "./q.txt"],
            "./q.txt",
            "q.txt",
        ),
        (
            "napcfc",
            vec!["--cfc", "60", "f.uds", "-o", "f.uds"],
            "f.uds",
            "f.uds",
        ),
        (
            "napinj",
            vec!["lab.csv", "-o", "lab.csv"],
            "lab.csv",
            "lab.csv",
        ),
        (
            "napinj",
            vec!["exp.dat", "lab.csv", "--json", "-o", "lab.csv"],
            "lab.csv",
            "lab.csv",
        ),
    ];
    let before = snapshot(dir.path());
    for (tool, args, output, input) in cases {
        let r = dir.run(tool, &args);
        refused(&r, tool, &[&same(output, input)], &dir, &before);
    }
}

#[test]
fn stdin_and_stdout_are_compared_by_the_files_they_are() {
    let dir = fixtures();
    let before = snapshot(dir.path());
    // `tool - < f -o f` and `tool f >> f` would replace or grow the input.
    let r = dir.sh("creatmat - -o E.DAT < E.DAT");
    refused(
        &r,
        "creatmat",
        &[&same("E.DAT", "<stdin>")],
        &dir,
        &snapshot_with_testdata(&dir, &before),
    );
    let before = snapshot(dir.path());
    let r = dir.sh("napfld --coef c.coef --input lab.csv >> lab.csv");
    refused(&r, "napfld", &[&same("<stdout>", "lab.csv")], &dir, &before);
    let r = dir.sh("napcfc --cfc 60 - -o lab.csv < lab.csv");
    refused(
        &r,
        "napcfc",
        &[&same("lab.csv", "<stdin>")],
        &dir,
        &snapshot_with_testdata(&dir, &before),
    );
    let r = dir.sh("napinj lab.csv >> lab.csv");
    refused(
        &r,
        "napinj",
        &[&same("<stdout>", "lab.csv")],
        &dir,
        &snapshot_with_testdata(&dir, &before),
    );
}

/// `before` plus the `testdata` link that `Dir::sh` adds.
fn snapshot_with_testdata(dir: &Dir, before: &Snapshot) -> Snapshot {
    let mut s = before.clone();
    s.extend(
        snapshot(dir.path())
            .into_iter()
            .filter(|(k, _)| k == "testdata"),
    );
    s
}

#[test]
fn two_outputs_that_are_one_file_are_refused() {
    let dir = fixtures();
    let before = snapshot(dir.path());
    for report in ["F", "./F"] {
        let r = dir.run("napcal", &["fit", "lab.csv", "-o", "F", "--report", report]);
        let want = format!("the outputs F and {report} are the same file");
        refused(&r, "napcal", &[&want], &dir, &before);
    }
    let r = dir.run("napcal", &["fit", "lab.csv", "--report", "-"]);
    refused(
        &r,
        "napcal",
        &["the outputs <stdout> and <stdout>"],
        &dir,
        &before,
    );
}

// ---------------------------------------------------------------------------
// Items 2 and 3: links and permissions of an existing output.

/// creatmat's coefficients of ERTERM009, as written to stdout.
fn coefficients(dir: &Dir) -> Vec<u8> {
    let r = dir.run("creatmat", &["E.DAT"]);
    r.quiet_ok();
    r.stdout
}

#[test]
fn an_output_through_a_symbolic_link_replaces_its_target_and_keeps_the_link() {
    let dir = fixtures();
    let want = coefficients(&dir);
    fs::create_dir(dir.join("sub")).unwrap();
    dir.write("sub/target.coef", "old\n");
    std::os::unix::fs::symlink("sub/target.coef", dir.join("hop.coef")).unwrap();
    std::os::unix::fs::symlink("hop.coef", dir.join("link.coef")).unwrap();
    dir.run("creatmat", &["E.DAT", "-o", "link.coef"])
        .quiet_ok();
    assert_eq!(
        fs::read_link(dir.join("link.coef")).unwrap(),
        Path::new("hop.coef")
    );
    assert_eq!(
        fs::read_link(dir.join("hop.coef")).unwrap(),
        Path::new("sub/target.coef")
    );
    assert_eq!(fs::read(dir.join("sub/target.coef")).unwrap(), want);
    // A dangling link: its target is created, the link stays a link.
    std::os::unix::fs::symlink("sub/new.coef", dir.join("dangling.coef")).unwrap();
    dir.run("creatmat", &["E.DAT", "-o", "dangling.coef"])
        .quiet_ok();
    assert!(fs::symlink_metadata(dir.join("dangling.coef"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(fs::read(dir.join("sub/new.coef")).unwrap(), want);
    assert!(temporaries(&snapshot(dir.path())).is_empty());
    // A failed run through a link leaves the target as it was.
    let before = snapshot(dir.path());
    let r = dir.run("creatmat", &["lab.csv", "-o", "link.coef"]);
    refused(&r, "creatmat", &["lab.csv:"], &dir, &before);
}

#[test]
fn an_existing_outputs_mode_is_kept() {
    let dir = fixtures();
    let want = coefficients(&dir);
    for mode in [0o600, 0o640, 0o664, 0o444] {
        dir.write("out.coef", "old\n");
        fs::set_permissions(dir.join("out.coef"), fs::Permissions::from_mode(mode)).unwrap();
        dir.run("creatmat", &["E.DAT", "-o", "out.coef"]).quiet_ok();
        let meta = fs::metadata(dir.join("out.coef")).unwrap();
        assert_eq!(meta.mode() & 0o7777, mode, "mode {mode:o} was not kept");
        assert_eq!(fs::read(dir.join("out.coef")).unwrap(), want);
    }
}

#[test]
fn a_hard_linked_output_gets_a_new_file_and_its_other_names_keep_the_old_one() {
    // The documented rule (README "Output files"): the output is renamed
    // into place, so the name given holds the new file and every other
    // hard link still holds the old contents, whole.
    let dir = fixtures();
    let want = coefficients(&dir);
    dir.write("out.coef", "old\n");
    fs::hard_link(dir.join("out.coef"), dir.join("other.coef")).unwrap();
    dir.run("creatmat", &["E.DAT", "-o", "out.coef"]).quiet_ok();
    assert_eq!(fs::read(dir.join("out.coef")).unwrap(), want);
    assert_eq!(dir.read("other.coef"), "old\n");
    assert_eq!(fs::metadata(dir.join("other.coef")).unwrap().nlink(), 1);
}

// ---------------------------------------------------------------------------
// Item 4: signals.

/// A tool run that is killed when dropped (a test that fails midway must
/// not leave it writing gigabytes).
struct Running(Child);

impl Drop for Running {
    fn drop(&mut self) {
        // It may have ended already.
        let _unused = self.0.kill();
        let _unused = self.0.wait();
    }
}

/// How long a run may take to show its temporary file or to end after a
/// signal, far beyond what it needs.
const PATIENCE: Duration = Duration::from_secs(60);

/// Starts `script` in `dir` (through `sh -c ... exec`, so the pid is the
/// tool's) and waits for its temporary file.
fn start_long(dir: &Dir, script: &str) -> Running {
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(format!("exec {script}"))
        .current_dir(dir.path())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    // Started from a background job, these tests would hand the tool
    // SIGINT ignored (and it rightly keeps it so): give it the default.
    // SAFETY: `signal` is async-signal-safe, as `pre_exec` requires.
    unsafe {
        std::os::unix::process::CommandExt::pre_exec(&mut cmd, || {
            for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
                libc::signal(sig, libc::SIG_DFL);
            }
            Ok(())
        });
    }
    // A run the test fails to stop ends at the cap, not at a full disk.
    crate::common::cap_file_size(&mut cmd);
    let child = cmd.spawn().unwrap();
    let run = Running(child);
    let t0 = Instant::now();
    while !has_temporary(dir) {
        assert!(t0.elapsed() < PATIENCE, "no temporary file appeared");
        std::thread::sleep(Duration::from_millis(20));
    }
    run
}

fn kill(run: &Running, signal: &str) {
    let pid = run.0.id().to_string();
    let status = Command::new("kill").args([signal, &pid]).status().unwrap();
    assert!(status.success());
}

/// Waits for the run to end; its stderr.
fn wait(mut run: Running) -> (std::process::ExitStatus, String) {
    let t0 = Instant::now();
    loop {
        if let Some(status) = run.0.try_wait().unwrap() {
            let mut err = String::new();
            if let Some(mut e) = run.0.stderr.take() {
                std::io::Read::read_to_string(&mut e, &mut err).unwrap();
            }
            return (status, err);
        }
        assert!(t0.elapsed() < PATIENCE, "the run did not end");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A napfld run of 10^8 samples (minutes, gigabytes): stopped long before
/// it ends.
fn long_napfld(out: &str) -> String {
    format!(
        "{} --coef c.coef --wdot-x halfsine:100,1 --end 1000 --dt 1e-5 -o {out}",
        crate::common::exe("napfld")
    )
}

#[test]
fn sigint_sigterm_and_sighup_remove_the_temporary_file() {
    let dir = fixtures();
    dir.write("kept.csv", "the previous result\n");
    let cases = [
        ("-INT", 2, "long.csv"),
        ("-TERM", 15, "kept.csv"),
        ("-HUP", 1, "long.csv"),
    ];
    for (signal, number, out) in cases {
        let before = snapshot(dir.path());
        let run = start_long(&dir, &long_napfld(out));
        kill(&run, signal);
        let (status, err) = wait(run);
        // Ended by the signal itself, as without a handler (a shell shows
        // 128 + the signal).
        assert_eq!(status.signal(), Some(number), "{signal}: {status:?} {err}");
        assert_eq!(
            snapshot(dir.path()),
            before,
            "{signal} left the directory changed"
        );
    }
    // naplab too, by SIGTERM.
    let before = snapshot(dir.path());
    let naplab = format!(
        "{} --errors E.DAT --wdot-x halfsine:100,1 --end 1000 --dt 1e-5 -o long.csv",
        crate::common::exe("naplab")
    );
    let run = start_long(&dir, &naplab);
    kill(&run, "-TERM");
    let (status, _) = wait(run);
    assert_eq!(status.signal(), Some(15));
    assert_eq!(snapshot(dir.path()), before);
}

#[test]
fn timeout_removes_the_temporary_file() {
    let dir = fixtures();
    dir.write("kept.csv", "the previous result\n");
    let before = snapshot(dir.path());
    // `timeout` sends SIGTERM after 2 s, long before the run could end.
    let r = dir.sh(&format!("timeout 2 {}", long_napfld("kept.csv")));
    assert_eq!(
        r.code, 124,
        "timeout's status for a run it stopped: {}",
        r.stderr
    );
    assert_eq!(snapshot(dir.path()), snapshot_with_testdata(&dir, &before));
}

#[test]
fn a_signal_the_run_was_told_to_ignore_stays_ignored() {
    // `nohup` (or `trap '' HUP`) hands the tool SIGHUP ignored: it must go
    // on, and still clean up when stopped otherwise.
    let dir = fixtures();
    let before = snapshot(dir.path());
    let run = start_long(
        &dir,
        &format!("sh -c 'trap \"\" HUP; exec {}'", long_napfld("long.csv")),
    );
    kill(&run, "-HUP");
    std::thread::sleep(Duration::from_millis(500));
    let mut run = run;
    assert!(
        run.0.try_wait().unwrap().is_none(),
        "SIGHUP was not ignored"
    );
    assert!(has_temporary(&dir));
    kill(&run, "-TERM");
    let (status, _) = wait(run);
    assert_eq!(status.signal(), Some(15));
    assert_eq!(snapshot(dir.path()), before);
}

// ---------------------------------------------------------------------------
// Item 5 and item 17: a closed stdout, a full disk, the messages of
// missing files and directories.

#[test]
fn a_closed_stdout_is_an_error_not_a_silent_success() {
    let dir = fixtures();
    let cases = [
        ("creatmat", "creatmat testdata/erterm/ERTERM009.DAT >&-"),
        ("conv", "conv -p rx lab.csv >&-"),
        ("uds2ascii", "uds2ascii testdata/uds/nap_IEEE.uds >&-"),
        ("napfld", "napfld --coef c.coef --input lab.csv >&-"),
    ];
    for (tool, script) in cases {
        let r = dir.sh(script);
        assert_eq!(r.code, 1, "{script}: {}", r.stderr);
        // uds2ascii prints the file's summary first; the error is last.
        let last = r.stderr.lines().last().unwrap_or("");
        assert_eq!(
            last,
            format!(
                "{tool}: cannot write <stdout>: the standard output is closed: Bad file \
                 descriptor (os error 9)"
            )
        );
        assert!(temporaries(&snapshot(dir.path())).is_empty());
    }
    // Discarding the output on purpose is not an error.
    dir.sh("creatmat testdata/erterm/ERTERM009.DAT > /dev/null")
        .quiet_ok();
}

#[test]
fn a_full_disk_names_the_output() {
    let dir = fixtures();
    let before = snapshot(dir.path());
    let full = "No space left on device (os error 28)";
    let cases = [
        ("creatmat", "creatmat E.DAT > /dev/full", "<stdout>"),
        (
            "napfld",
            "napfld --coef c.coef --input lab.csv > /dev/full",
            "<stdout>",
        ),
        (
            "napfld",
            "napfld --coef c.coef --input lab.csv -o /dev/full",
            "/dev/full",
        ),
        ("naptol", "naptol --arms 1 > /dev/full", "<stdout>"),
        ("conv", "conv -p rx lab.csv -o /dev/full", "/dev/full"),
    ];
    for (tool, script, name) in cases {
        let r = dir.sh(script);
        r.fails(tool, &format!("cannot write {name}: {full}"));
    }
    assert_eq!(snapshot(dir.path()), snapshot_with_testdata(&dir, &before));
}

#[test]
fn a_missing_file_or_a_directory_is_said_once_with_the_systems_words() {
    let dir = fixtures();
    fs::create_dir(dir.join("d")).unwrap();
    let before = snapshot(dir.path());
    let missing = "No such file or directory (os error 2)";
    let cases: [(&str, &[&str], String); 7] = [
        ("creatmat", &["none.dat"], format!("none.dat: {missing}")),
        ("creatmat", &["d"], "d: is a directory, not a file".into()),
        (
            "naptol",
            &["--nominal", "none.dat"],
            format!("none.dat: {missing}"),
        ),
        (
            "naplab",
            &["--errors", "d"],
            "d: is a directory, not a file".into(),
        ),
        (
            "creatmat",
            &["E.DAT", "-o", "nodir/x.coef"],
            format!("cannot create nodir/x.coef: {missing}"),
        ),
        (
            "creatmat",
            &["E.DAT", "-o", "d"],
            "cannot create d: is a directory, not a file".into(),
        ),
        (
            "napfld",
            &[
                "--coef",
                "c.coef",
                "--wdot-x",
                "halfsine:1,0.1",
                "-o",
                "nodir/x.csv",
            ],
            format!("cannot create nodir/x.csv: {missing}"),
        ),
    ];
    for (tool, args, message) in cases {
        let r = dir.run(tool, args);
        assert_eq!(r.stderr, format!("{tool}: {message}\n"), "{tool} {args:?}");
        assert_eq!(r.code, 1);
        assert_eq!(snapshot(dir.path()), before);
    }
}

#[test]
fn napcal_plan_duration_zero_is_a_duration_not_a_time_step() {
    let dir = fixtures();
    let before = snapshot(dir.path());
    let r = dir.run(
        "napcal",
        &["plan", "E.DAT", "--duration", "0", "--dir", "cal"],
    );
    r.usage("the duration must be > 0 s, found 0");
    assert!(!r.stderr.contains("time step"), "{}", r.stderr);
    assert_eq!(snapshot(dir.path()), before);
}

// ---------------------------------------------------------------------------
// Items 7 and 8: runs that would write without end.

#[test]
fn a_run_of_more_samples_than_the_bound_is_refused_before_it_writes() {
    let dir = fixtures();
    let before = snapshot(dir.path());
    let t0 = Instant::now();
    let pulse = ["--wdot-x", "halfsine:1,0.1"];
    let r = dir.run(
        "napfld",
        &[
            "--coef", "c.coef", pulse[0], pulse[1], "--dt", "1e-15", "-o", "out.csv",
        ],
    );
    refused(
        &r,
        "napfld",
        &[
            "the run (0.0 to 0.1 s every 1e-15 s) would write 100000000000001 samples, more \
             than the limit of 1000000000; give --max-samples 100000000000001 to allow it",
        ],
        &dir,
        &before,
    );
    let r = dir.run(
        "naplab",
        &["--errors", "E.DAT", "--dt", "1e-12", "-o", "out.csv"],
    );
    refused(
        &r,
        "naplab",
        &["would write 100000000001 samples", "--max-samples"],
        &dir,
        &before,
    );
    let r = dir.run(
        "napcal",
        &["plan", "E.DAT", "--duration", "1e9", "--dir", "cal"],
    );
    refused(
        &r,
        "napcal",
        &["the campaign (42 records of 1000000000.0 s every 0.001 s) would write 42000000000042 samples"],
        &dir,
        &before,
    );
    // Refused up front: no time spent writing first.
    assert!(t0.elapsed() < Duration::from_secs(30));
}

#[test]
fn max_samples_moves_the_bound_exactly() {
    let dir = fixtures();
    let before = snapshot(dir.path());
    // ERTERM009's grid: 0 to 0.1 s every 0.001 s, 101 samples.
    let r = dir.run(
        "naplab",
        &[
            "--errors",
            "E.DAT",
            "--max-samples",
            "100",
            "-o",
            "lab2.csv",
        ],
    );
    refused(
        &r,
        "naplab",
        &["would write 101 samples, more than the limit of 100"],
        &dir,
        &before,
    );
    let r = dir.run("naplab", &["--errors", "E.DAT", "--max-samples", "101"]);
    r.quiet_ok();
    assert_eq!(crate::common::csv_rows(r.out()).len(), 101);
    // Exponent form, as the help says.
    let args = [
        "--coef",
        "c.coef",
        "--wdot-x",
        "halfsine:1,0.1",
        "--max-samples",
        "1e2",
        "-o",
        "x.csv",
    ];
    dir.run("napfld", &args).fails(
        "napfld",
        "the run (0.0 to 0.1 s every 0.001 s) would write 101 samples",
    );
    for (tool, args) in [
        ("naplab", &["--help"][..]),
        ("napfld", &["--help"][..]),
        ("napcal", &["plan", "--help"][..]),
    ] {
        let help = dir.run(tool, args);
        help.quiet_ok();
        assert!(
            help.out().contains("--max-samples <N>")
                && help.out().contains("[default: 1000000000]"),
            "{tool} --help does not name the bound"
        );
    }
    assert_eq!(snapshot(dir.path()), before);
}

#[test]
fn an_open_ended_record_whose_last_time_is_far_out_is_refused_as_soon_as_it_is_read() {
    // Without --end the run goes to the record's last sample; a stray time
    // of 1e9 s at 1 ms would be 10^12 rows.
    let dir = fixtures();
    let mut text = String::new();
    for i in 0..2000 {
        text.push_str(&format!("{} 0 0 0 0 0 0\n", f64::from(i) / 1000.0));
    }
    text.push_str("1e9 0 0 0 0 0 0\n");
    dir.write("far.dat", &text);
    let before = snapshot(dir.path());
    for format in ["csv", "report"] {
        let r = dir.run(
            "napfld",
            &[
                "--coef", "c.coef", "--input", "far.dat", "--format", format, "-o", "out.csv",
            ],
        );
        refused(
            &r,
            "napfld",
            &[
                "far.dat: a sample at t = 1000000000.0 s makes the run (from 0.0 s every 0.001 s \
                 to the record's end) write at least 1000000000001 samples, more than the limit \
                 of 1000000000; give --end, or --max-samples N to allow it",
            ],
            &dir,
            &before,
        );
    }
    // With --end the run is bounded, and runs.
    let r = dir.run(
        "napfld",
        &["--coef", "c.coef", "--input", "far.dat", "--end", "0.002"],
    );
    r.quiet_ok();
    assert_eq!(crate::common::csv_rows(r.out()).len(), 3);
}

// ---------------------------------------------------------------------------
// Item 10: no abort under a memory limit.

/// The address space each run may use: `ulimit -v` in KiB (200 MB).
const MEMORY_LIMIT_KIB: u32 = 200_000;

/// Runs `tool args` under the memory limit in `dir`, `stdin` fed on a
/// thread.
fn limited(dir: &Dir, tool: &str, args: &[&str], stdin: Option<&[u8]>) -> Run {
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(format!("ulimit -v {MEMORY_LIMIT_KIB}; exec \"$0\" \"$@\""))
        .arg(crate::common::exe(tool))
        .args(args);
    let out = spawn_in(cmd, dir.path(), stdin);
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: out.stdout,
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A tool, its arguments, its stdin and what its message must name.
type LimitedCase<'a> = (&'a str, Vec<&'a str>, Option<&'a [u8]>, &'a str);

/// `n` lines of a 7-column file at 1 ms, then a line that is no number
/// (so that even a tool that streams it ends with an error).
fn seven_columns(n: usize) -> Vec<u8> {
    let mut v = Vec::with_capacity(n * 24);
    for i in 0..n {
        v.extend_from_slice(format!("{}.{:03} 0 0 0 0 0 0\n", i / 1000, i % 1000).as_bytes());
    }
    v.extend_from_slice(b"x\n");
    v
}

#[test]
fn no_tool_aborts_under_a_memory_limit() {
    let dir = fixtures();
    // Samples enough that holding them whole needs more than the limit.
    let n = 4_000_000;
    let exp = seven_columns(n);
    let mut trace =
        b"time,wx,wy,wz,rx,ry,rz,wdotx,wdoty,wdotz,qdotx,qdoty,qdotz,gdotx,gdoty,gdotz\n".to_vec();
    for i in 0..n / 2 {
        trace.extend_from_slice(
            format!(
                "{}.{:03},0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n",
                i / 1000,
                i % 1000
            )
            .as_bytes(),
        );
    }
    trace.extend_from_slice(b"x\n");
    let mut ones = Vec::with_capacity(2 * 30_000_000);
    for _ in 0..30_000_000 {
        ones.extend_from_slice(b"0\n");
    }
    ones.extend_from_slice(b"x\n");
    let nine: Vec<String> = [
        "a0x", "a0y", "a0z", "a1y", "a1z", "a2x", "a2z", "a3x", "a3y",
    ]
    .iter()
    .flat_map(|c| [format!("--{c}"), "-:ax".to_string()])
    .collect();
    let mut nap9: Vec<&str> = nine.iter().map(String::as_str).collect();
    nap9.extend(["--arms", "1", "-o", "out"]);
    let cases: Vec<LimitedCase> = vec![
        // Held whole by naplab (the record ahead of the run), napfld's
        // report layout (FTIME first), napcal fit, expfile and nap9.
        // (naplab's --end lies past the record: a streaming naplab meets
        // the bad last line before it.)
        (
            "naplab",
            vec![
                "--errors", "E.DAT", "--input", "-", "--dt", "1", "--end", "5000", "-o", "out",
            ],
            Some(&exp),
            "<stdin>",
        ),
        (
            "napfld",
            vec![
                "--coef", "c.coef", "--input", "-", "--format", "report", "-o", "out",
            ],
            Some(&exp),
            "<stdin>",
        ),
        (
            "napcal",
            vec!["fit", "-", "-o", "out"],
            Some(&trace),
            "<stdin>",
        ),
        (
            "expfile",
            vec!["--dt", "0.001", "--qdotx", "-", "-o", "out"],
            Some(&ones),
            "<stdin>",
        ),
        ("nap9", nap9, Some(&exp), "<stdin>"),
        // Endless inputs, and a run that would write without end.
        (
            "uds2ascii",
            vec!["/dev/zero", "-o", "out"],
            None,
            "/dev/zero",
        ),
        (
            "creatmat",
            vec!["/dev/zero", "-o", "out"],
            None,
            "/dev/zero",
        ),
        (
            "conv",
            vec!["-p", "rx", "/dev/zero", "-o", "out"],
            None,
            "/dev/zero",
        ),
        (
            "naptol",
            vec!["--nominal", "/dev/zero", "-o", "out"],
            None,
            "/dev/zero",
        ),
        (
            "napcal",
            vec!["plan", "E.DAT", "--duration", "1e6", "--dir", "cal"],
            None,
            "--max-samples",
        ),
    ];
    let before = snapshot(dir.path());
    for (tool, args, stdin, needle) in cases {
        let r = limited(&dir, tool, &args, stdin);
        assert_ne!(r.code, 134, "{tool} aborted: {}", r.stderr);
        assert_eq!(r.code, 1, "{tool} {args:?}: {}", r.stderr);
        // uds2ascii may print a header summary first; the error is last.
        let last = r.stderr.lines().last().unwrap_or("");
        assert!(
            last.starts_with(&format!("{tool}: ")) && last.contains(needle),
            "{tool}: expected one message naming {needle:?}, found:\n{}",
            r.stderr
        );
        crate::common::assert_no_panic(&r.stderr);
        assert_eq!(snapshot(dir.path()), before, "{tool} left files");
    }
}

#[test]
fn a_write_past_the_file_size_limit_leaves_no_temporary_file() {
    let dir = fixtures();
    let before = snapshot(dir.path());
    // 8 blocks of 1 KiB: the corrected trace of Test 6 is longer.
    let r = dir.sh(
        "ulimit -f 8; napfld --coef c.coef --wdot-x halfsine:2000,0.1 --dt 1e-5 --end 0.1 -o big.csv",
    );
    // Killed by SIGXFSZ (the shell's 128 + 25), its temporary removed.
    assert_eq!(r.code, 128 + 25, "{}", r.stderr);
    assert_eq!(
        snapshot(dir.path()),
        snapshot_with_testdata(&dir, &before),
        "a file was left"
    );
}
