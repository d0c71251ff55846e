//! Filtering and the criteria (napcfc, napinj, napfld --at): binary and
//! malformed files, a directory, an overlong line, a cut UDS file, an
//! output over a missing directory. Each fails with exit 1, one line naming
//! the file (and line, where the input has lines), no file left behind, the
//! inputs unchanged.

use crate::common::{uds_channel, Dir};
use nap_io::uds::NumForm;

/// Every file of the directory with its bytes.
fn snapshot(d: &Dir) -> Vec<(String, Vec<u8>)> {
    d.listing()
        .into_iter()
        .map(|n| {
            let b = std::fs::read(d.join(&n)).unwrap_or_default();
            (n, b)
        })
        .collect()
}

/// Runs `tool args -o out.x` in `d`: exit 1, stderr one line starting with
/// `tool: prefix`, nothing written, the directory unchanged.
#[track_caller]
fn refused(d: &Dir, tool: &str, args: &[&str], prefix: &str) {
    let before = snapshot(d);
    let mut a = args.to_vec();
    a.extend(["-o", "out.x"]);
    let r = d.run(tool, &a);
    r.fails(tool, prefix);
    assert!(r.stdout.is_empty());
    assert_eq!(before, snapshot(d), "{tool} {args:?} changed the directory");
}

/// Bytes that are no text.
fn garbage() -> Vec<u8> {
    (0..4096u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 24) as u8 | 0x80)
        .collect()
}

#[test]
fn napcfc_refuses_hostile_files() {
    let d = Dir::new();
    d.write("bin.dat", garbage());
    d.write("empty.txt", "");
    d.write(
        "long.txt",
        format!("1\n2\n{}\n", "3".repeat((1 << 20) + 10)),
    );
    let uds = uds_channel(&[1.0; 300], 0, 1e-4, "G'S", NumForm::Ieee);
    d.write("cut.uds", &uds[..uds.len() - 100]);
    std::fs::create_dir(d.join("dir")).unwrap();
    refused(
        &d,
        "napcfc",
        &["--cfc", "60", "--dt", "1e-3", "bin.dat"],
        "bin.dat:1: ",
    );
    refused(
        &d,
        "napcfc",
        &["--cfc", "60", "--dt", "1e-3", "empty.txt"],
        "empty.txt:1: ",
    );
    refused(
        &d,
        "napcfc",
        &["--cfc", "60", "--dt", "1e-3", "long.txt"],
        "long.txt:3: ",
    );
    refused(&d, "napcfc", &["--cfc", "60", "cut.uds"], "cut.uds: ");
    refused(&d, "napcfc", &["--cfc", "60", "dir"], "cannot read dir: ");
    // An output in a directory that does not exist: nothing is created.
    d.write("ok.txt", "1\n2\n3\n");
    let before = snapshot(&d);
    let r = d.run(
        "napcfc",
        &[
            "--cfc",
            "60",
            "--dt",
            "1e-3",
            "ok.txt",
            "-o",
            "no/such/f.txt",
        ],
    );
    r.fails("napcfc", "cannot create no/such/f.txt");
    assert_eq!(before, snapshot(&d));
}

#[test]
fn napinj_refuses_hostile_files() {
    let d = Dir::new();
    d.write("bin.dat", garbage());
    d.write("empty.csv", "");
    let header = nap_io::trace::TRACE_NAMES.join(",");
    d.write("long.csv", format!("{header}\n{}\n", "0,".repeat(600_000)));
    d.write(
        "words.csv",
        format!("{header}\n0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,x\n"),
    );
    std::fs::create_dir(d.join("dir")).unwrap();
    refused(&d, "napinj", &["bin.dat"], "bin.dat:1: ");
    refused(&d, "napinj", &["empty.csv"], "empty.csv:1: ");
    refused(&d, "napinj", &["long.csv"], "long.csv:2: ");
    refused(
        &d,
        "napinj",
        &["words.csv"],
        "words.csv:2: field 16: expected a number",
    );
    refused(&d, "napinj", &["dir"], "dir: ");
}
