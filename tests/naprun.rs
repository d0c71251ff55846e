//! naprun (docs/FORMATS.md, "What naprun does with a description"): test
//! descriptions run in one process.
//!
//! * the same numbers as the shell pipeline of the separate tools (napcfc
//!   on each raw channel | nap9 | napfld with the zeroed coefficients |
//!   napcfc on the outputs | napinj): the trace byte for byte, the summary
//!   row equal;
//! * `-j 1` and `-j 2` write the same files;
//! * `--resume` skips what is up to date and reruns what is not;
//! * a failing test among good ones: its message, exit 1, the others' rows;
//! * the messages of failing descriptions, exactly.

use crate::common;
use crate::common::{root, Dir};
use nap_core::{Coefficients, SystemMatrices, Vec3};
use nap_io::read_error_terms_path;
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

const RAW: [&str; 9] = [
    "a0x", "a0y", "a0z", "a1y", "a1z", "a2x", "a2z", "a3x", "a3y",
];

/// testdata/nap9's record (ASCII channels in g at 10 kHz from t = 0, the
/// package of package.dat turning at omega0 = (40, -30, 50) rad/s), as a
/// description with every step: zero window, raw CFC 1000, a point, a
/// frame, output CFCs on two groups, a BrIC set.
fn nap9_description(dir: &Dir) {
    let mut text = String::from("name = \"T\"\n\n[channels]\nunit = \"g\"\ndt = 0.0001\n");
    for c in RAW {
        text.push_str(&format!("{c} = {{ spec = \"testdata/nap9/{c}.txt\" }}\n"));
    }
    text.push_str(
        "\n[package]\narms = [1.2, 1.9, 2.4]\narms_unit = \"in\"\n\
         errors = \"testdata/nap9/package.dat\"\nframe = \"x=-y,y=x,z=z\"\n\n\
         [processing]\nzero = [0.0, 0.002]\ncfc = 1000\nomega0 = [40.0, -30.0, 50.0]\n\n\
         [point]\nat = [1.0, 0.0, -2.0]\nunit = \"in\"\n\n\
         [outputs]\ncsv = \"out/T.csv\"\nisomme = \"out/T\"\n\n\
         [outputs.cfc]\nangular_velocity = 60\nlinear = 180\n\n\
         [criteria]\nbric_set = \"csdm\"\n",
    );
    dir.sh("true").ok(); // links testdata
    dir.write("T.toml", text);
}

#[test]
fn naprun_gives_the_pipeline_of_the_separate_tools_byte_for_byte() {
    let dir = Dir::new();
    nap9_description(&dir);
    let run = dir.run("naprun", &["-q", "T.toml"]);
    run.quiet_ok();
    // The pipeline. The coefficients zeroed at omega0 are written by the
    // library (no tool writes them): SystemMatrices::zeroed, as
    // docs/FORMATS.md step 5 says naprun corrects.
    let terms = read_error_terms_path(&common::testdata("nap9/package.dat")).unwrap();
    let sys = SystemMatrices::from_coefficients(&Coefficients::from_error_terms(
        &terms,
        nap_core::Model::Exact,
    ))
    .zeroed(&Vec3::new(40.0, -30.0, 50.0));
    let mut coef = Vec::new();
    nap_io::write_coefficients(&mut coef, &["zeroed"], &sys, &sys.field().unwrap()).unwrap();
    dir.write("zeroed.coef", coef);
    let mut script = String::from("set -e\n");
    for c in RAW {
        script.push_str(&format!(
            "napcfc --cfc 1000 --zero 0,0.002 --dt 0.0001 testdata/nap9/{c}.txt -o {c}.txt\n"
        ));
    }
    let flags: Vec<String> = RAW.iter().map(|c| format!("--{c} {c}.txt")).collect();
    script.push_str(&format!(
        "nap9 {} --arms 1.2,1.9,2.4 --dt 0.0001 --linear-units g -o nap9.dat\n\
         napfld --coef zeroed.coef --input nap9.dat --omega0 40,-30,50 --dt 0.0001 --at 1,0,-2 -o fld.csv\n\
         napcfc --cfc 60 --param wx --param wy --param wz fld.csv -o fld60.csv\n\
         napcfc --cfc 180 --param rx --param ry --param rz fld60.csv -o T\n\
         napinj --frame x=-y,y=x,z=z --bric-set csdm T\n",
        flags.join(" ")
    ));
    let piped = dir.sh(&script);
    piped.ok();
    let trace = fs::read(dir.join("out/T.csv")).unwrap();
    assert!(
        trace == fs::read(dir.join("T")).unwrap(),
        "naprun's trace differs from the pipeline's"
    );
    assert_eq!(trace.iter().filter(|&&b| b == b'\n').count(), 102);
    // The summary rows (record "T" both: napinj names the file T).
    assert_eq!(run.out(), piped.out());
    assert_eq!(run.out().lines().count(), 2);
}

#[test]
fn the_isomme_output_holds_the_trace_in_head_axes() {
    let dir = Dir::new();
    nap9_description(&dir);
    dir.run("naprun", &["-q", "T.toml"]).quiet_ok();
    let rows = common::csv_rows(&dir.read("out/T.csv"));
    let mut t = nap_io::isomme::IsoTest::open(&dir.join("out/T")).unwrap();
    // frame x=-y,y=x,z=z: head x = -package y, head y = package x.
    let cases = [
        ("11HEAD0000H3ACXC", 5, -1.0, "rx"),
        ("11HEAD0000H3ACYC", 4, 1.0, "ry"),
        ("11HEAD0000H3ACZC", 6, 1.0, "rz"),
        ("11HEADCG00H3AVZD", 3, 1.0, "wz"),
        ("11HEADCG00H3AVXD", 2, -1.0, "wx"),
        ("11HEADCG00H3AAX0", 8, -1.0, "wdotx"),
        ("11HEADCG00H3AAY0", 7, 1.0, "wdoty"),
    ];
    for (code, col, sign, what) in cases {
        let ch = t.read_channel(code).unwrap();
        // In the file's unit: g, rad/s^2, rad/s, as the trace holds them.
        let v = ch.values_raw(nap_io::isomme::Fill::Refuse).unwrap();
        assert_eq!(v.len(), rows.len(), "{what}");
        assert_eq!(ch.uniform().unwrap(), (0.0, 0.0001), "{what}");
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(v[k], sign * r[col], "{what} sample {k}");
        }
    }
    let mme = fs::read_to_string(dir.join("out/T/T.mme")).unwrap();
    // No input test: nap's own three lines, then what nap did.
    assert_eq!(
        mme,
        "Data format edition number  :1.6\n\
         Laboratory test ref. number :T\n\
         Title                       :Head kinematics from a nine-accelerometer package (nap)\n\
         Comments                    :nap naprun 0.1.0: corrected with the error terms \
         testdata/nap9/package.dat (model exact); zeroed over 0.0 .. 0.002 s; raw channels CFC \
         1000; linear acceleration at (1.0, 0.0, -2.0) in, package axes; SAE J211 head axes \
         (frame x=-y,y=x,z=z)\n"
    );
}

/// A copy of the shipped series (and the package it names) in `dir`.
fn series_copy(dir: &Path) {
    let copy = |from: &Path, to: &Path| {
        fn walk(from: &Path, to: &Path) {
            fs::create_dir_all(to).unwrap();
            for e in fs::read_dir(from).unwrap() {
                let p = e.unwrap().path();
                let name = p.file_name().unwrap();
                if name == "out" {
                    continue;
                }
                if p.is_dir() {
                    walk(&p, &to.join(name));
                } else {
                    fs::copy(&p, to.join(name)).unwrap();
                }
            }
        }
        walk(from, to)
    };
    copy(&root().join("testdata/series"), &dir.join("series"));
    fs::create_dir_all(dir.join("nap9")).unwrap();
    fs::copy(
        root().join("testdata/nap9/package.dat"),
        dir.join("nap9/package.dat"),
    )
    .unwrap();
}

const SERIES: [&str; 5] = [
    "series/T01.toml",
    "series/T02.toml",
    "series/T03.toml",
    "series/T04.toml",
    "series/T05.toml",
];

/// Every file under `dir`, relative, with its bytes.
fn tree(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(base: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for e in fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(base, &p, out);
            } else {
                let rel = p.strip_prefix(base).unwrap().to_path_buf();
                out.insert(rel, fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn naprun(dir: &Path, args: &[&str]) -> common::Run {
    common::run_in("naprun", dir, args, None)
}

#[test]
fn one_job_and_two_jobs_write_the_same_files() {
    let (a, b) = (Dir::new(), Dir::new());
    series_copy(a.path());
    series_copy(b.path());
    let mut args = vec!["-q", "--summary", "summary.csv"];
    args.extend(SERIES);
    let mut one = vec!["-j", "1"];
    one.extend(&args);
    let mut two = vec!["-j", "2"];
    two.extend(&args);
    naprun(a.path(), &one).quiet_ok();
    naprun(b.path(), &two).quiet_ok();
    let (ta, tb) = (tree(a.path()), tree(b.path()));
    assert_eq!(ta.keys().collect::<Vec<_>>(), tb.keys().collect::<Vec<_>>());
    for (k, v) in &ta {
        assert!(tb[k] == *v, "{} differs between -j 1 and -j 2", k.display());
    }
    // Five rows in the order given, two output forms per test.
    let summary = a.read("summary.csv");
    let records: Vec<&str> = summary
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(records, ["T01", "T02", "T03", "T04", "T05"]);
    for t in ["T01", "T02", "T03", "T04", "T05"] {
        assert!(ta.contains_key(&PathBuf::from(format!("series/out/{t}.csv"))));
        assert!(ta.contains_key(&PathBuf::from(format!("series/out/{t}/{t}.mme"))));
    }
    // Nothing else is written: no temporary file left.
    assert!(
        !ta.keys().any(|k| k.to_string_lossy().contains(".nap-")),
        "{:?}",
        ta.keys()
    );
}

fn mtime(p: &Path) -> SystemTime {
    fs::metadata(p).unwrap().modified().unwrap()
}

fn set_mtime(p: &Path, t: SystemTime) {
    fs::File::options()
        .write(true)
        .open(p)
        .unwrap()
        .set_modified(t)
        .unwrap();
}

#[test]
fn resume_skips_the_tests_that_are_up_to_date_and_reruns_the_others() {
    let dir = Dir::new();
    series_copy(dir.path());
    let mut args = vec!["-q", "--summary", "summary.csv", "--resume"];
    args.extend(&SERIES[..3]);
    // First run: nothing exists yet, every test runs.
    naprun(dir.path(), &args).quiet_ok();
    let first = dir.read("summary.csv");
    assert_eq!(first.lines().count(), 4);
    // Put every output an hour in the past, every input two hours.
    let now = SystemTime::now();
    let (hour, two) = (
        now - Duration::from_secs(3600),
        now - Duration::from_secs(7200),
    );
    for (rel, _) in tree(dir.path()) {
        let p = dir.path().join(&rel);
        if rel.starts_with("series/out") {
            set_mtime(&p, hour);
        } else if rel != Path::new("summary.csv") {
            set_mtime(&p, two);
        }
    }
    // Nothing changed: nothing reruns, the rows are kept.
    naprun(dir.path(), &args).quiet_ok();
    assert_eq!(dir.read("summary.csv"), first);
    for t in ["T01", "T02", "T03"] {
        assert_eq!(
            mtime(&dir.join(&format!("series/out/{t}.csv"))),
            hour,
            "{t}"
        );
    }
    // T02's description is edited (newer than its outputs): T02 alone
    // reruns. And T03's channel file is newer: T03 reruns.
    set_mtime(&dir.join("series/T02.toml"), now);
    set_mtime(&dir.join("series/T03/Channel/T03.004"), now);
    naprun(dir.path(), &args).quiet_ok();
    assert_eq!(dir.read("summary.csv"), first);
    assert_eq!(mtime(&dir.join("series/out/T01.csv")), hour);
    assert!(mtime(&dir.join("series/out/T02.csv")) > hour);
    assert!(mtime(&dir.join("series/out/T03.csv")) > hour);
    // A summary that lost a row: that test reruns although up to date.
    let lines: Vec<&str> = first.lines().collect();
    dir.write("summary.csv", format!("{}\n{}\n", lines[0], lines[2]));
    set_mtime(&dir.join("series/out/T01.csv"), hour);
    naprun(dir.path(), &args).quiet_ok();
    assert_eq!(dir.read("summary.csv"), first);
    assert!(mtime(&dir.join("series/out/T01.csv")) > hour);
    // Without --resume everything reruns.
    naprun(dir.path(), &["-q", "--summary", "summary.csv", SERIES[0]]).quiet_ok();
    assert_eq!(
        dir.read("summary.csv"),
        format!("{}\n{}\n", lines[0], lines[1])
    );
}

#[test]
fn a_failed_test_is_reported_the_others_go_on_and_the_exit_is_1() {
    let dir = Dir::new();
    series_copy(dir.path());
    // An unknown key, and a description whose channel file is gone after
    // it was read... (the second: a zero window outside the record).
    let t01 = dir.read("series/T01.toml");
    dir.write(
        "series/bad.toml",
        t01.replace("name = \"T01\"", "name = \"bad\"\ncolour = \"red\""),
    );
    dir.write(
        "series/late.toml",
        t01.replace("name = \"T01\"", "name = \"late\"")
            .replace("zero = [-0.02, -0.002]", "zero = [-0.03, -0.002]")
            .replace("out/T01", "out/late"),
    );
    let r = naprun(
        dir.path(),
        &[
            "-q",
            "-j",
            "1",
            "--summary",
            "summary.csv",
            "series/bad.toml",
            "series/T02.toml",
            "series/late.toml",
            "series/T03.toml",
        ],
    );
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert_eq!(
        r.stderr,
        "naprun: series/bad.toml:4: unknown field `colour`, expected one of `version`, `name`, \
         `comment`, `channels`, `package`, `processing`, `point`, `outputs`, `criteria`\n\
         naprun: series/late.toml: channel a0x (series/T01/Channel/T01.001): the zero-offset \
         window -0.03 .. -0.002 s starts before the record's first sample, at -0.02 s\n\
         naprun: 2 of 4 tests failed\n"
    );
    let summary = dir.read("summary.csv");
    let records: Vec<&str> = summary
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(records, ["T02", "T03"]);
    // The failed test left no output.
    assert!(!dir.join("series/out/late.csv").exists());
    assert!(!dir.join("series/out/late").exists());
}

#[test]
fn failing_descriptions_give_their_file_and_line() {
    let dir = Dir::new();
    series_copy(dir.path());
    let t01 = dir.read("series/T01.toml");
    let cases = [
        (
            t01.replace("arms_unit = \"in\"", "arms_unit = \"ft\""),
            "naprun: series/x.toml:11: package.arms_unit: \"ft\" is not allowed here: expected in or mm\n",
        ),
        (
            t01.replace("errors = \"../nap9/package.dat\"", "errors = \"missing.dat\""),
            "naprun: series/x.toml:12: package.errors: no such file series/missing.dat\n",
        ),
    ];
    for (text, want) in cases {
        dir.write("series/x.toml", &text);
        let r = naprun(dir.path(), &["-q", "series/x.toml"]);
        assert_eq!(r.code, 1);
        assert_eq!(r.stderr, format!("{want}naprun: 1 of 1 tests failed\n"));
        // The summary of no test: its header.
        assert_eq!(r.out(), format!("{}\n", nap_io::summary::csv_header()));
    }
    // A description that reads, over a channel file that does not: the
    // description, then the channel file's line.
    let ch = dir.join("series/T01/Channel/T01.003");
    let text = fs::read_to_string(&ch).unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("Data status"))
        .unwrap()
        + 2;
    let mut lines: Vec<&str> = text.lines().collect();
    lines[line - 1] = "0.1.2";
    fs::write(&ch, lines.join("\n") + "\n").unwrap();
    let r = naprun(dir.path(), &["-q", "series/T01.toml"]);
    assert_eq!(r.code, 1);
    let first = r.stderr.lines().next().unwrap();
    let want = format!("naprun: series/T01.toml: series/T01/Channel/T01.003:{line}: ");
    assert!(first.starts_with(&want), "{first}");
    assert!(!dir.join("series/out/T01.csv").exists());
}

#[test]
fn html_gives_the_series_page_with_every_test_that_ran() {
    let dir = Dir::new();
    series_copy(dir.path());
    let mut args = vec!["-q", "--html", "index.html", "--summary", "summary.csv"];
    args.extend(&SERIES[..2]);
    naprun(dir.path(), &args).quiet_ok();
    let page = dir.read("index.html");
    assert!(page.starts_with("<!DOCTYPE html>"));
    // One inline picture per test, and the summary table's rows.
    assert_eq!(page.matches("<svg").count(), 2, "two pages");
    for t in ["T01", "T02"] {
        assert!(page.contains(&format!(">{t}<")), "{t} named");
    }
    // The page shows the summary's numbers: T01's HIC15 as the table
    // prints it (four significant digits).
    let summary = dir.read("summary.csv");
    let hic: f64 = summary
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        page.contains(&nap_plot::sig4(hic)),
        "HIC15 {hic} on the page"
    );
    // With --resume every test is up to date and none is written again,
    // but each is still on the page, drawn as before.
    let written = mtime(&dir.join("series/out/T01.csv"));
    let mut again = vec![
        "-q",
        "--resume",
        "--html",
        "index.html",
        "--summary",
        "summary.csv",
    ];
    again.extend(&SERIES[..2]);
    naprun(dir.path(), &again).quiet_ok();
    assert_eq!(mtime(&dir.join("series/out/T01.csv")), written, "T01 rerun");
    assert_eq!(dir.read("summary.csv"), summary);
    assert!(
        dir.read("index.html") == page,
        "the page of skipped tests differs"
    );
}

/// `series/x.toml`: T01's description named `x`, with `edit` applied to
/// its text.
fn variant(dir: &Dir, name: &str, edit: impl Fn(String) -> String) {
    let t01 = dir.read("series/T01.toml");
    dir.write(
        &format!("series/{name}.toml"),
        edit(t01.replace("name = \"T01\"", &format!("name = \"{name}\""))),
    );
}

/// Every file under the series' folders (not `series/out`) and the
/// package, with its bytes: what a run must leave as it found it.
fn inputs_of(dir: &Dir) -> BTreeMap<PathBuf, Vec<u8>> {
    tree(dir.path())
        .into_iter()
        .filter(|(k, _)| !k.starts_with("series/out") && k != Path::new("summary.csv"))
        .collect()
}

#[test]
fn an_output_over_the_tests_own_input_fails_that_test_and_the_others_run() {
    // (edit of T01's outputs, the message after "naprun: series/x.toml: ").
    type Edit = Box<dyn Fn(String) -> String>;
    let set = |key: &'static str, value: &'static str| -> Edit {
        Box::new(move |t: String| {
            let line = match key {
                "csv" => "csv = \"out/T01.csv\"",
                _ => "isomme = \"out/T01\"",
            };
            assert!(t.contains(line));
            t.replace(line, &format!("{key} = \"{value}\""))
        })
    };
    let cases: Vec<(Edit, &str)> = vec![
        (
            set("csv", "x.toml"),
            "outputs.csv series/x.toml is also the description series/x.toml: writing it would \
             destroy the description",
        ),
        (
            set("csv", "T01/T01.mme"),
            "outputs.csv series/T01/T01.mme is also the test's input series/T01/T01.mme: writing \
             it would destroy the input",
        ),
        (
            set("csv", "T01/Channel/T01.004"),
            "outputs.csv series/T01/Channel/T01.004 is also the test's input \
             series/T01/Channel/T01.004: writing it would destroy the input",
        ),
        (
            set("csv", "../nap9/package.dat"),
            "outputs.csv series/../nap9/package.dat is also the test's input \
             series/../nap9/package.dat: writing it would destroy the input",
        ),
        (
            set("isomme", "T01"),
            "outputs.isomme series/T01 is also the test's input series/T01: writing it would \
             destroy the input",
        ),
        (
            set("isomme", "T01/Channel"),
            "outputs.isomme series/T01/Channel is a folder that holds the test's input \
             series/T01/Channel/T01.001: writing it would destroy the input",
        ),
        (
            set("isomme", "."),
            "outputs.isomme series/. is a folder that holds the description series/x.toml: \
             writing it would destroy the description",
        ),
        (
            set("csv", "T01/extra.csv"),
            "outputs.csv series/T01/extra.csv lies inside the test's input series/T01, a folder \
             that is read: writing there would change the input",
        ),
        (
            set("csv", "out/T01/x.csv"),
            "outputs.isomme series/out/T01 is a folder that holds outputs.csv \
             series/out/T01/x.csv: one output would overwrite or remove the other",
        ),
    ];
    for (edit, want) in cases {
        let dir = Dir::new();
        series_copy(dir.path());
        variant(&dir, "x", &edit);
        let before = inputs_of(&dir);
        let r = naprun(
            dir.path(),
            &["-q", "--summary", "summary.csv", "series/x.toml", SERIES[1]],
        );
        assert_eq!(r.code, 1, "{want}: {}", r.stderr);
        assert_eq!(
            r.stderr,
            format!(
                "naprun: series/x.toml: {want} (choose another output)\n\
                 naprun: 1 of 2 tests failed\n"
            )
        );
        assert!(inputs_of(&dir) == before, "{want}: an input changed");
        let summary = dir.read("summary.csv");
        let records: Vec<&str> = summary.lines().skip(1).map(|l| &l[..3]).collect();
        assert_eq!(records, ["T02"], "{want}");
        assert!(!dir.join("series/out/T01").exists() && !dir.join("series/out/T01.csv").exists());
    }
}

#[cfg(unix)]
#[test]
fn an_output_named_by_a_link_is_compared_by_what_it_names() {
    let dir = Dir::new();
    series_copy(dir.path());
    let s = dir.join("series");
    std::os::unix::fs::symlink("T01/T01.mme", s.join("soft.csv")).unwrap();
    fs::hard_link(s.join("T01/Channel/T01.002"), s.join("hard.csv")).unwrap();
    std::os::unix::fs::symlink("T01", s.join("folder")).unwrap();
    const DESTROYS: &str = ": writing it would destroy the input";
    let cases = [
        (
            "soft.csv",
            format!(
                "outputs.csv series/soft.csv is also the test's input series/T01/T01.mme{DESTROYS}"
            ),
        ),
        (
            "hard.csv",
            format!(
                "outputs.csv series/hard.csv is also the test's input \
                 series/T01/Channel/T01.002{DESTROYS}"
            ),
        ),
        // A new file in the input test's folder, named through a link.
        (
            "folder/new.csv",
            "outputs.csv series/folder/new.csv lies inside the test's input series/T01, a folder \
             that is read: writing there would change the input"
                .to_string(),
        ),
    ];
    for (csv, want) in cases {
        variant(&dir, "x", |t| {
            t.replace("csv = \"out/T01.csv\"", &format!("csv = \"{csv}\""))
        });
        let before = inputs_of(&dir);
        let r = naprun(dir.path(), &["-q", "series/x.toml"]);
        assert!(inputs_of(&dir) == before, "{csv}: an input changed");
        assert_eq!(r.code, 1);
        assert_eq!(
            r.stderr,
            format!(
                "naprun: series/x.toml: {want} (choose another output)\nnaprun: 1 of 1 tests \
                 failed\n"
            )
        );
    }
}

#[test]
fn a_conflict_between_tests_or_with_the_summary_refuses_the_batch_and_writes_nothing() {
    let cases: Vec<(Vec<&str>, &str)> =
        vec![
        (
            vec!["series/T01.toml", "series/y.toml"],
            "outputs.csv series/out/T01.csv of series/y.toml is also outputs.csv \
             series/out/T01.csv of series/T01.toml: one output would overwrite or remove the \
             other",
        ),
        (
            vec!["series/z.toml", "series/T02.toml"],
            "outputs.isomme series/T02 of series/z.toml is also the input series/T02 of \
             series/T02.toml: writing it would destroy the input",
        ),
        (
            vec!["--summary", "series/T01/Channel/T01.001", "series/T01.toml"],
            "--summary series/T01/Channel/T01.001 is also the input series/T01/Channel/T01.001 \
             of series/T01.toml: writing it would destroy the input",
        ),
        (
            vec!["--summary", "series/out/T01.csv", "series/T01.toml"],
            "--summary series/out/T01.csv is also outputs.csv series/out/T01.csv of \
             series/T01.toml: one output would overwrite or remove the other",
        ),
        (
            vec!["--html", "series/T02/T02.mme", "series/T01.toml", "series/T02.toml"],
            "--html series/T02/T02.mme is also the input series/T02/T02.mme of \
             series/T02.toml: writing it would destroy the input",
        ),
        (
            vec!["series/w.toml", "series/T02.toml"],
            "outputs.csv series/T02/w.csv of series/w.toml lies inside the input series/T02 of \
             series/T02.toml, a folder that is read: writing there would change the input",
        ),
        (
            vec!["--summary", "series/out/T01/s.csv", "series/T01.toml"],
            "outputs.isomme series/out/T01 of series/T01.toml is a folder that holds \
             --summary series/out/T01/s.csv: one output would overwrite or remove the other",
        ),
    ];
    for (args, want) in cases {
        let dir = Dir::new();
        series_copy(dir.path());
        // y: T01's outputs under another name; z: writes over T02's input.
        variant(&dir, "y", |t| t);
        // w: writes its trace into T02's test folder.
        variant(&dir, "w", |t| {
            t.replace("csv = \"out/T01.csv\"", "csv = \"T02/w.csv\"")
                .replace("isomme = \"out/T01\"", "isomme = \"out/w\"")
        });
        variant(&dir, "z", |t| {
            t.replace("isomme = \"out/T01\"", "isomme = \"T02\"")
                .replace("csv = \"out/T01.csv\"", "csv = \"out/z.csv\"")
        });
        let before = tree(dir.path());
        let mut all = vec!["-q"];
        all.extend(&args);
        let r = naprun(dir.path(), &all);
        assert_eq!(r.code, 1, "{want}: {}", r.stderr);
        assert_eq!(
            r.stderr,
            format!("naprun: {want} (choose another output); nothing was run\n")
        );
        assert!(r.stdout.is_empty(), "{want}");
        assert!(tree(dir.path()) == before, "{want}: a file was written");
    }
}

#[test]
fn two_tests_of_one_name_are_refused() {
    let dir = Dir::new();
    series_copy(dir.path());
    variant(&dir, "x", |t| t.replace("out/T01", "out/x"));
    let x = dir
        .read("series/x.toml")
        .replace("name = \"x\"", "name = \"T02\"");
    dir.write("series/x.toml", x);
    let r = naprun(dir.path(), &["-q", SERIES[1], "series/x.toml"]);
    assert_eq!(r.code, 1);
    assert_eq!(
        r.stderr,
        "naprun: series/T02.toml and series/x.toml both name their test T02: the summary's rows \
         are told apart by name (give each test its own `name`); nothing was run\n"
    );
    assert!(!dir.join("series/out").exists());
}

#[test]
fn summary_dash_is_stdout() {
    let dir = Dir::new();
    series_copy(dir.path());
    dir.write("-", "kept\n");
    let r = naprun(dir.path(), &["-q", "--summary", "-", SERIES[0]]);
    r.quiet_ok();
    assert!(r.out().starts_with("record,hic15,"), "{}", r.out());
    assert_eq!(r.out().lines().count(), 2);
    assert_eq!(dir.read("-"), "kept\n", "a file named - was written");
}

#[test]
fn a_description_given_twice_is_refused() {
    let dir = Dir::new();
    series_copy(dir.path());
    for (a, b, want) in [
        (
            "series/T01.toml",
            "series/T01.toml",
            "the description series/T01.toml is given twice",
        ),
        (
            "series/T01.toml",
            "./series/../series/T01.toml",
            "the descriptions series/T01.toml and ./series/../series/T01.toml are one file",
        ),
    ] {
        let r = naprun(dir.path(), &["-q", a, SERIES[1], b]);
        assert_eq!(r.code, 1);
        assert_eq!(
            r.stderr,
            format!("naprun: {want}: each test runs once (give it once)\n")
        );
        assert!(!dir.join("series/out").exists());
    }
}

#[test]
fn channel_files_mixed_with_iso_mme_codes_give_the_tests_own_numbers() {
    let dir = Dir::new();
    series_copy(dir.path());
    naprun(dir.path(), &["-q", "--summary", "t01.csv", SERIES[0]]).quiet_ok();
    // a2z as a plain ASCII file of T01.007's values (in g, the same
    // text), a3y as T01's ISO-MME channel file named by its path; the
    // other seven by their codes in the test.
    let chn = dir.read("series/T01/Channel/T01.007");
    let lines: Vec<&str> = chn.lines().collect();
    let first = lines
        .iter()
        .position(|l| l.starts_with("Data status"))
        .unwrap()
        + 1;
    dir.write("series/a2z.txt", lines[first..].join("\n") + "\n");
    variant(&dir, "m", |t| {
        t.replace(
            "isomme = \"T01\"\n",
            "isomme = \"T01\"\nunit = \"g\"\na2z = { spec = \"a2z.txt\" }\n\
             a3y = { spec = \"T01/Channel/T01.009\" }\n",
        )
        .replace("out/T01", "out/m")
    });
    naprun(dir.path(), &["-q", "--summary", "m.csv", "series/m.toml"]).quiet_ok();
    assert!(
        dir.read("series/out/m.csv") == dir.read("series/out/T01.csv"),
        "the mixed record's trace differs from the test's"
    );
    let row = |f: &str| {
        dir.read(f)
            .lines()
            .nth(1)
            .unwrap()
            .split_once(',')
            .unwrap()
            .1
            .to_string()
    };
    assert_eq!(row("m.csv"), row("t01.csv"));
    // The output test copies the ISO-MME test's .mme.
    let mme = dir.read("series/out/m/m.mme");
    let title = |m: &str| {
        m.lines()
            .find(|l| l.starts_with("Title"))
            .map(str::to_string)
    };
    assert_eq!(title(&mme), title(&dir.read("series/T01/T01.mme")));
    // Without `unit`, the ASCII channel is refused by name.
    variant(&dir, "m", |t| {
        t.replace(
            "isomme = \"T01\"\n",
            "isomme = \"T01\"\na2z = { spec = \"a2z.txt\" }\n",
        )
        .replace("out/T01", "out/m2")
    });
    let r = naprun(dir.path(), &["-q", "series/m.toml"]);
    assert_eq!(r.code, 1);
    assert_eq!(
        r.stderr,
        "naprun: series/m.toml:8: channels.unit is missing: a2z is an ASCII channel file, which \
         carries no unit (g, m/s**2, in/s**2, ...)\nnaprun: 1 of 1 tests failed\n"
    );
    assert!(!dir.join("series/out/m2.csv").exists());
}

#[test]
fn a_test_refused_at_its_last_step_leaves_no_output_and_the_others_rows_stand() {
    let dir = Dir::new();
    series_copy(dir.path());
    // P's point is so far out that a criterion overflows: its summary row
    // cannot be written.
    variant(&dir, "P", |t| {
        t.replace("out/T01", "out/P") + "\n[point]\nat = [1e300, 0, 0]\nunit = \"mm\"\n"
    });
    let r = naprun(dir.path(), &["-q", SERIES[1], "series/P.toml", SERIES[2]]);
    assert_eq!(r.code, 1);
    assert_eq!(
        r.stderr,
        "naprun: series/P.toml: its summary row: cannot write the summary of record \"P\": \
         a_peak_g is inf\nnaprun: 1 of 3 tests failed\n"
    );
    let records: Vec<&str> = r.out().lines().skip(1).map(|l| &l[..3]).collect();
    assert_eq!(records, ["T02", "T03"]);
    assert!(!dir.join("series/out/P.csv").exists() && !dir.join("series/out/P").exists());
    // T01's ISO-MME folder is refused (it holds a Photo/): its csv, which
    // would be written first, is not written either.
    fs::create_dir_all(dir.join("series/out/T01/Photo")).unwrap();
    let r = naprun(dir.path(), &["-q", SERIES[0]]);
    assert_eq!(r.code, 1);
    assert!(
        r.stderr.starts_with(
            "naprun: series/T01.toml: series/out/T01: exists and holds Photo, which is not part \
             of an ISO-MME test"
        ),
        "{}",
        r.stderr
    );
    assert!(!dir.join("series/out/T01.csv").exists());
}

#[test]
fn the_output_mme_carries_the_inputs_lines_the_comment_and_the_provenance() {
    let dir = Dir::new();
    series_copy(dir.path());
    // A comment of two lines, one with a tab.
    let t01 = dir.read("series/T01.toml");
    let (before, _) = t01.split_once("comment = ").unwrap();
    let (_, after) = t01.split_once("[channels]").unwrap();
    dir.write(
        "series/T01.toml",
        format!("{before}comment = \"first line\\n\\tsecond\"\n\n[channels]{after}"),
    );
    naprun(dir.path(), &["-q", SERIES[0]]).quiet_ok();
    let input = dir.read("series/T01/T01.mme");
    let output = dir.read("series/out/T01/T01.mme");
    // The input's lines, unchanged and in order, come first.
    assert!(output.starts_with(&input), "{output}");
    let added: Vec<&str> = output[input.len()..].lines().collect();
    assert_eq!(added.len(), 3, "{added:?}");
    assert_eq!(added[0], "Comments                    :first line");
    assert_eq!(added[1], "Comments                    :second");
    assert!(
        added[2].starts_with("Comments                    :nap naprun "),
        "{}",
        added[2]
    );
}
