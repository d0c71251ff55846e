//! What a signal removes (`nap_io::output::temporaries`): every registered
//! path, folders after the files in them, as the ISO-MME writer registers
//! the test folder it is building. In a process of its own: removing the
//! live temporaries would take the other tests' files with them, so the
//! test runs this test binary again on itself alone.

use nap_io::output::temporaries::{register, remove_temporaries};
use std::fs;
use std::process::Command;

/// Set in the process of its own that the test's body runs in.
const ALONE: &str = "NAP_TEMPORARIES_ALONE";

/// Runs the test named `name` (in this module) alone, in a new process of
/// this test binary with [`ALONE`] set; it must pass.
#[track_caller]
fn run_alone(name: &str) {
    // `tests::temporaries` (the crate, then the module): test names leave
    // out the crate.
    let module = module_path!().split_once("::").unwrap().1;
    let full = format!("{module}::{name}");
    let out = Command::new(std::env::current_exe().unwrap())
        .args([full.as_str(), "--exact", "--test-threads=1"])
        .env(ALONE, "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && stdout.contains("test result: ok. 1 passed"),
        "{full} alone: {}\n{stdout}{stderr}",
        out.status
    );
}

#[test]
fn a_folder_being_built_is_removed_whole_and_nothing_else() {
    if std::env::var_os(ALONE).is_none() {
        run_alone("a_folder_being_built_is_removed_whole_and_nothing_else");
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let tmp = d.path().join(".nap-abc123");
    let keep = d.path().join("keep.txt");
    fs::write(&keep, "x").unwrap();
    // Registered in the writer's order: the folder, Channel/, the files.
    let mut live = vec![register(&tmp), register(&tmp.join("Channel"))];
    fs::create_dir_all(tmp.join("Channel")).unwrap();
    for f in ["T.mme", "Channel/T.chn", "Channel/T.001", "Channel/T.002"] {
        live.push(register(&tmp.join(f)));
        fs::write(tmp.join(f), "1\n").unwrap();
    }
    // A registered path that does not exist (not created yet) is harmless.
    live.push(register(&tmp.join("Channel/T.003")));
    // What the signal handler calls.
    remove_temporaries();
    assert!(!tmp.exists(), "the folder being built is left");
    assert!(keep.exists(), "a file that was not registered is removed");
    // A released path is left alone.
    let done = d.path().join("done.csv");
    fs::write(&done, "x").unwrap();
    let mut r = register(&done);
    r.release();
    remove_temporaries();
    assert!(done.exists());
    drop(live);
}
