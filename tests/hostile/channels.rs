//! Channel readers: bounded reads of hostile files, streaming channels, and
//! the slips of nine-channel and channel-file inputs (ISO-MME and CSV
//! channels among them: docs/FORMATS.md, "Channel specs"). Each case: exit
//! 1, one line naming the file (and line, where the input has lines),
//! nothing left behind, the inputs unchanged; and for the streaming tools,
//! nothing on stdout (every file is checked before the first output line).

use crate::common::{exe, spawn_in, Dir};
use std::collections::BTreeMap;
use std::fs;
use std::process::Command;

const NINE: [&str; 9] = [
    "a0x", "a0y", "a0z", "a1y", "a1z", "a2x", "a2z", "a3x", "a3y",
];

/// Every file of the directory and its bytes.
fn snapshot(dir: &Dir) -> BTreeMap<String, Vec<u8>> {
    dir.listing()
        .into_iter()
        .filter(|n| dir.join(n).is_file())
        .map(|n| {
            let b = fs::read(dir.join(&n)).unwrap();
            (n, b)
        })
        .collect()
}

/// Runs `tool args` in `dir` (stdin `stdin`): it must fail with exit 1 and
/// one line `tool: <want>...` on stderr, write nothing on stdout, and leave
/// the directory as it was.
#[track_caller]
fn refused(dir: &Dir, tool: &str, args: &[&str], stdin: Option<&[u8]>, want: &str) {
    let before = snapshot(dir);
    let r = dir.run_stdin(tool, args, stdin);
    r.fails(tool, want);
    assert!(r.stdout.is_empty(), "{tool} wrote to stdout before failing");
    assert_eq!(snapshot(dir), before, "{tool} changed or left files");
}

/// Nine small ASCII channels `<name>.txt` of `n` samples.
fn nine_files(dir: &Dir, n: usize) {
    for (i, name) in NINE.iter().enumerate() {
        let text: String = (0..n)
            .map(|k| format!("{}\n", (i + k) as f64 * 0.5))
            .collect();
        dir.write(&format!("{name}.txt"), text);
    }
}

/// nap9's arguments for the nine files, channel `name` replaced by `spec`.
fn nine_args(name: &str, spec: &str) -> Vec<String> {
    let mut v = Vec::new();
    for n in NINE {
        v.push(format!("--{n}"));
        v.push(if n == name {
            spec.to_string()
        } else {
            format!("{n}.txt")
        });
    }
    v.extend(["--arms", "1.5", "--dt", "0.0001"].map(String::from));
    v
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn nap9_on_dev_zero_is_refused_at_its_first_line() {
    let dir = Dir::new();
    nine_files(&dir, 3);
    let mut args = Vec::new();
    for n in NINE {
        args.extend([format!("--{n}"), "/dev/zero".to_string()]);
    }
    args.extend(["--arms", "1.5", "--dt", "0.0001"].map(String::from));
    refused(
        &dir,
        "nap9",
        &strs(&args),
        None,
        "--a0x: /dev/zero:1: expected a line of at most 1048576 bytes",
    );
}

#[test]
fn a_bad_line_at_the_end_of_a_long_channel_is_found_before_any_output() {
    let dir = Dir::new();
    nine_files(&dir, 50_000);
    let mut text = dir.read("a2z.txt");
    text.push_str("x\n");
    dir.write("a2z.txt", text);
    let args = nine_args("a3y", "a3y.txt");
    refused(
        &dir,
        "nap9",
        &strs(&args),
        None,
        "--a2z: a2z.txt:50001: field 1: expected a number, found \"x\"",
    );
    // The same through expfile, to a named output: none appears.
    let before = snapshot(&dir);
    let r = dir.run(
        "expfile",
        &["--dt", "0.0001", "--qdotx", "a2z.txt", "-o", "out.dat"],
    );
    r.fails("expfile", "--qdotx: a2z.txt:50001: field 1");
    assert_eq!(snapshot(&dir), before);
}

#[test]
fn a_uds_header_over_junk_is_refused_naming_its_record() {
    let dir = Dir::new();
    nine_files(&dir, 3);
    let real = fs::read(crate::common::root().join("testdata/uds/nap_IEEE.uds")).unwrap();
    let mut junk = real[..1024].to_vec();
    junk.extend(std::iter::repeat_n(0u8, 512 * 16));
    dir.write("junk.uds", &junk);
    refused(
        &dir,
        "nap9",
        &strs(&nine_args("a1y", "junk.uds")),
        None,
        "--a1y: junk.uds: record 2 (byte 1024): expected tag `Y DATA`, found ``",
    );
    // On stdin, where its length is not known: the same record.
    let mut cmd = Command::new("sh");
    cmd.arg("-c").arg(format!(
        "head -c 1024 junk.uds | cat - /dev/zero | '{}' --qdotx -",
        exe("expfile")
    ));
    let out = spawn_in(cmd, dir.path(), None);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "expfile: --qdotx: <stdin>: record 2 (byte 1024): expected tag `Y DATA`, found ``\n"
    );
}

#[test]
fn random_bytes_on_stdin_are_refused_at_line_1() {
    let dir = Dir::new();
    // A fixed pseudo-random megabyte (xorshift), never valid UTF-8 in its
    // first line.
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    let bytes: Vec<u8> = (0..1 << 20)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 24) as u8 | 0x80
        })
        .collect();
    refused(
        &dir,
        "expfile",
        &["--dt", "0.001", "--qdotx", "-"],
        Some(&bytes),
        "--qdotx: <stdin>:1: expected text, found bytes that are not valid UTF-8",
    );
}

/// ISO-MME channel files that lie: a blank line between samples, a sample
/// count beyond the cap, endless blank lines after the last sample.
#[test]
fn iso_mme_channel_files_that_lie_are_refused_with_their_line() {
    let dir = Dir::new();
    nine_files(&dir, 3);
    let head = "Channel code                :11HEADCG00H3ACX0\n\
                Unit                        :g\n\
                Time of first sample        :0\n\
                Sampling interval           :0.0001\n";
    dir.write(
        "gap.001",
        format!("{head}Number of samples           :3\n1\n\n2\n3\n"),
    );
    refused(
        &dir,
        "nap9",
        &strs(&nine_args("a0x", "gap.001")),
        None,
        "--a0x: gap.001:7: sample 1: expected a number or NOVALUE, found a blank line",
    );
    dir.write(
        "huge.001",
        format!("{head}Number of samples           :99999999999\n1\n"),
    );
    refused(
        &dir,
        "nap9",
        &strs(&nine_args("a0x", "huge.001")),
        None,
        "--a0x: huge.001:5: `Number of samples`: expected a whole number from 1 to 67108864",
    );
    dir.write(
        "tail.001",
        format!(
            "{head}Number of samples           :3\n1\n2\n3\n{}",
            "\n".repeat(5000)
        ),
    );
    refused(
        &dir,
        "nap9",
        &strs(&nine_args("a0x", "tail.001")),
        None,
        "--a0x: tail.001:1033: more than 1024 blank lines after the last sample, the most a \
         channel file may end with",
    );
    dir.write(
        "short.001",
        format!("{head}Number of samples           :4\n1\n2\n3\n"),
    );
    refused(
        &dir,
        "nap9",
        &strs(&nine_args("a0x", "short.001")),
        None,
        "--a0x: short.001:8: expected 4 samples",
    );
}

#[test]
fn csv_columns_that_cannot_be_read_name_file_line_and_column() {
    let dir = Dir::new();
    nine_files(&dir, 3);
    dir.write("log.csv", "time,a0x,a0y\n0,1,2\n0.0001,3\n0.0002,5,6\n");
    refused(
        &dir,
        "nap9",
        &strs(&nine_args("a0x", "log.csv:a0x")),
        None,
        "--a0x: log.csv:3: expected 3 fields (as the header), found 2",
    );
    dir.write("log.csv", "time,a0x,a0y\n0,1,2\n0.0001,NaN,4\n0.0002,5,6\n");
    refused(
        &dir,
        "nap9",
        &strs(&nine_args("a0x", "log.csv:a0x")),
        None,
        "--a0x: log.csv:3: column 2 (\"a0x\"): expected a number, found \"NaN\"",
    );
    dir.write("log.csv", "time,a0x,a0y\n0,1,2\n0.00013,3,4\n0.0002,5,6\n");
    refused(
        &dir,
        "nap9",
        &strs(&nine_args("a0x", "log.csv:a0x")),
        None,
        "--a0x: log.csv:a0x: sample 1 is at 0.00013 s, 0.300 intervals off the equally spaced \
         times from 0.0 s every 0.0001 s",
    );
}

/// stdin named twice is a usage error, before anything is read.
#[test]
fn stdin_twice_is_a_usage_error() {
    let dir = Dir::new();
    nine_files(&dir, 3);
    let mut args = nine_args("a0x", "-");
    args[3] = "-".into();
    let before = snapshot(&dir);
    let r = dir.run_stdin("nap9", &strs(&args), Some(b"1\n2\n3\n"));
    r.usage("`-` (stdin) can be given for one channel only");
    assert_eq!(snapshot(&dir), before);
}

/// Files of other tools given as channels: the message says what the file
/// is and which tool reads it.
#[test]
fn files_of_other_tools_say_which_tool_reads_them() {
    let dir = Dir::new();
    nine_files(&dir, 3);
    dir.write(
        "coef.txt",
        fs::read(crate::common::erterm("ERTERM009.DAT")).unwrap(),
    );
    refused(
        &dir,
        "expfile",
        &["--dt", "0.001", "--gdotx", "coef.txt"],
        None,
        "--gdotx: coef.txt is an error-term file, not a channel: creatmat, naplab --errors and \
         napcal plan read it",
    );
    dir.write("seven.dat", "0 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n");
    refused(
        &dir,
        "nap9",
        &strs(&nine_args("a2x", "seven.dat")),
        None,
        "--a2x: seven.dat looks like a 7-column file (t ax ay az wdotx wdoty wdotz): give \
         seven.dat:ax",
    );
}

/// An output that is one of the files a channel spec reads (docs/FORMATS.md,
/// "Inputs are never overwritten"): the file of `FILE` and of a column, the
/// `.mme`, the listing and the channel files of an ISO-MME test named by its
/// folder, and a zip. Refused before anything is read (the test's files need
/// not even be valid), every file unchanged.
#[test]
fn an_output_that_a_channel_spec_reads_is_refused() {
    let dir = Dir::new();
    nine_files(&dir, 3);
    fs::create_dir_all(dir.join("T/Channel")).unwrap();
    let test_files = ["T/T.mme", "T/Channel/T.chn", "T/Channel/T.001"];
    for f in test_files {
        dir.write(f, format!("{f}\n"));
    }
    dir.write("T.zip", b"PK\x03\x04");
    dir.write("log.csv", "t,ax\n0,1\n0.0001,2\n0.0002,3\n");
    let code = "11HEADCG00H3ACX0";
    let cases = [
        (format!("T:{code}"), "T/Channel/T.001"),
        (format!("T:{code}"), "T/T.mme"),
        (format!("T/T.mme:{code}"), "T/Channel/T.chn"),
        (format!("T.zip:{code}"), "T.zip"),
        ("log.csv:ax".to_string(), "log.csv"),
    ];
    let saved: Vec<Vec<u8>> = test_files
        .iter()
        .map(|f| fs::read(dir.join(f)).unwrap())
        .collect();
    for (spec, output) in &cases {
        let mut args = nine_args("a0x", spec);
        args.extend(["-o".to_string(), output.to_string()]);
        refused(
            &dir,
            "nap9",
            &strs(&args),
            None,
            &format!("the output {output} is the same file as the input {output}"),
        );
        refused(
            &dir,
            "expfile",
            &["--dt", "0.0001", "--qdotx", spec, "-o", output],
            None,
            &format!("the output {output} is the same file as the input {output}"),
        );
    }
    for (f, before) in test_files.iter().zip(&saved) {
        assert_eq!(&fs::read(dir.join(f)).unwrap(), before, "{f} changed");
    }
    let mut left: Vec<String> = fs::read_dir(dir.join("T/Channel"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["T.001", "T.chn"], "files left in the test's folder");
}

/// napcfc on an ISO-MME channel file (which the channel reader reads since
/// nap9 and expfile take them): refused, since rewriting the values alone
/// would leave `Channel frequency class :NOVALUE` and the code's filter
/// letter `0` on filtered data.
#[test]
fn napcfc_refuses_an_iso_mme_channel_file_rather_than_leave_its_header_wrong() {
    let dir = Dir::new();
    dir.write(
        "T01.001",
        fs::read(crate::common::testdata("series/T01/Channel/T01.001")).unwrap(),
    );
    refused(
        &dir,
        "napcfc",
        &["T01.001", "--cfc", "1000", "-o", "out.001"],
        None,
        "T01.001 is an ISO-MME channel file: napcfc does not rewrite one",
    );
}
