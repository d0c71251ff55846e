//! What a signal removes (`nap_io::output::temporaries`): every registered
//! path, folders after the files in them, as the ISO-MME writer registers
//! the test folder it is building. A test binary of its own: removing the
//! live temporaries would take other tests' files with them.

use nap_io::output::temporaries::{register, remove_temporaries};
use std::fs;

#[test]
fn a_folder_being_built_is_removed_whole_and_nothing_else() {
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
