//! ISO-MME tests made by hand: fixtures written from Rust strings into
//! temporary folders (and a zip made with the zip crate), one case of the
//! format each, and the writer read back.
//!
//! Expected values are computed here from the defining factors (g =
//! 386.089 in/s^2, 1 in = 0.0254 m, 1 deg = pi/180 rad), never taken from
//! the code under test.

use nap_io::isomme::{
    mme_for_output, parse_channel_file, read_spec, write_test, ChannelCode, Fill, Header, IsoError,
    IsoParseError, IsoRef, IsoTest, IsoUnit, OutChannel, OutTest, Quantity, TestError, TimeBase,
};
use proptest::prelude::*;
use std::f64::consts::PI;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

const G: f64 = 386.089;

/// A channel file's text: header lines then samples.
fn channel(header: &[(&str, &str)], samples: &[&str]) -> String {
    let mut s = String::new();
    for (k, v) in header {
        s.push_str(&format!("{k:<28}:{v}\n"));
    }
    for v in samples {
        s.push_str(v);
        s.push('\n');
    }
    s
}

fn implicit(code: &str, unit: &str, n: usize) -> Vec<(&'static str, String)> {
    vec![
        ("Channel code", code.to_string()),
        ("Name of the channel", "test channel".to_string()),
        ("Reference channel", "implicit".to_string()),
        ("Unit", unit.to_string()),
        ("Time of first sample", "-0.0005".to_string()),
        ("Sampling interval", "0.0001".to_string()),
        ("Number of samples", n.to_string()),
    ]
}

fn text_of(header: &[(&'static str, String)], samples: &[&str]) -> String {
    let h: Vec<(&str, &str)> = header.iter().map(|(k, v)| (*k, v.as_str())).collect();
    channel(&h, samples)
}

/// Files of a test, as (relative path, bytes).
type Files = Vec<(String, Vec<u8>)>;

fn mme_text() -> String {
    "Data format                 :ISO-MME\r\n\
     Version                     :1.6\r\n\
     Test number                 :T1\r\n\
     Time of test                :10:32:45\r\n\
     Regulation                  :\r\n\
     Movie reference\t\t:NOVALUE\r\n\
     \r\n\
     Test performed by           :Crash Team 3   \r\n\
     Comments                    :first\r\n\
     Comments                    :second\r\n"
        .to_string()
}

/// The standard test T1: three implicit channels (g, m/s**2, deg/s), a
/// time channel and an explicit one.
fn standard_files() -> Files {
    let chn = "Instrumentation standard    :SAEJ211\n\
               Number of channels          :5\n\
               Name of channel 001         :11HEAD0000H3ACXA / Head acc X\n\
               Name of channel 002         :11HEAD0000H3ACYA / Head acc Y\n\
               Name of channel 003         :11HEAD0000H3AVZ0 / Head rate Z\n\
               Name of channel 004         :11TIRS000000TI00 / Time\n\
               Name of channel 005         :11HEAD0000H3AAXA / Head ang acc X\n";
    let c1 = text_of(
        &implicit("11HEAD0000H3ACXA", "g", 4),
        &["4.200000E+01", "-1.5", "0", "1e-7"],
    );
    let c2 = text_of(
        &implicit("11HEAD0000H3ACYA", "m/s**2", 3),
        &["9.80665", "1", "-2.54"],
    );
    let c3 = text_of(
        &implicit("11HEAD0000H3AVZ0", "deg/s", 3),
        &["180", "90", "-45"],
    );
    let c4 = channel(
        &[
            ("Channel code", "11TIRS000000TI00"),
            ("Unit", "ms"),
            ("Number of samples", "3"),
        ],
        &["-0.5", "-0.4", "-0.3"],
    );
    let c5 = channel(
        &[
            ("Channel code", "11HEAD0000H3AAXA"),
            ("Reference channel", "explicit"),
            ("Reference channel name", "11TIRS000000TI00"),
            ("Unit", "rad/s**2"),
            ("Number of samples", "3"),
        ],
        &["10", "20", "30"],
    );
    vec![
        ("T1.mme".into(), mme_text().into_bytes()),
        ("Channel/T1.chn".into(), chn.as_bytes().to_vec()),
        ("Channel/T1.001".into(), c1.into_bytes()),
        ("Channel/T1.002".into(), c2.into_bytes()),
        ("Channel/T1.003".into(), c3.into_bytes()),
        ("Channel/T1.004".into(), c4.into_bytes()),
        ("Channel/T1.005".into(), c5.into_bytes()),
    ]
}

fn write_folder(root: &Path, files: &Files) {
    for (rel, bytes) in files {
        let p = root.join(rel);
        fs::create_dir_all(p.parent().unwrap()).unwrap();
        fs::write(p, bytes).unwrap();
    }
}

fn write_zip(path: &Path, prefix: &str, files: &Files) {
    let f = fs::File::create(path).unwrap();
    let mut z = zip::ZipWriter::new(f);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    z.add_directory(format!("{prefix}Channel/"), opts).unwrap();
    for (rel, bytes) in files {
        z.start_file(format!("{prefix}{rel}"), opts).unwrap();
        z.write_all(bytes).unwrap();
    }
    z.finish().unwrap();
}

fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn folder_test() -> (tempfile::TempDir, PathBuf) {
    let d = tempdir();
    let root = d.path().join("T1");
    write_folder(&root, &standard_files());
    (d, root)
}

fn one_channel_test(d: &Path, file: Vec<u8>) -> PathBuf {
    let root = d.join("T");
    let chn = "Number of channels          :1\nName of channel 001         :11HEAD0000H3ACXA / x\n";
    write_folder(
        &root,
        &vec![
            ("T.mme".into(), b"Test number :T\n".to_vec()),
            ("Channel/T.chn".into(), chn.as_bytes().to_vec()),
            ("Channel/T.001".into(), file),
        ],
    );
    root
}

#[test]
fn implicit_channels_read_by_code_with_units_converted() {
    let (_d, root) = folder_test();
    let mut t = IsoTest::open(&root).unwrap();
    assert_eq!(t.name(), "T1");
    let mme = t.mme().unwrap();
    assert_eq!(mme.value("Time of test"), Some("10:32:45"));
    assert_eq!(mme.value("Regulation"), None);
    assert_eq!(mme.value("Movie reference"), None);
    assert_eq!(mme.value("Test performed by"), Some("Crash Team 3"));
    assert_eq!(
        mme.get_all("Comments").collect::<Vec<_>>(),
        vec!["first", "second"]
    );
    assert_eq!(t.channels().len(), 5);
    assert_eq!(t.channels()[2].text, "Head rate Z");

    let x = t.read_channel("11HEAD0000H3ACXA").unwrap();
    assert_eq!(x.quantity(), Quantity::Linear);
    assert_eq!(x.uniform().unwrap(), (-0.0005, 0.0001));
    assert_eq!(
        x.values_raw(Fill::Refuse).unwrap(),
        vec![42.0, -1.5, 0.0, 1e-7]
    );
    assert_eq!(
        x.values(Fill::Refuse).unwrap(),
        vec![42.0 * G, -1.5 * G, 0.0, 1e-7 * G]
    );
    assert_eq!(x.file.first_line, 8);

    let y = t.read_channel("11head0000h3acya").unwrap();
    let want: Vec<f64> = [9.80665, 1.0, -2.54].iter().map(|v| v / 0.0254).collect();
    assert_eq!(y.values(Fill::Refuse).unwrap(), want);

    let z = t.read_channel("11HEAD0000H3AVZ?").unwrap();
    assert_eq!(z.quantity(), Quantity::AngularVelocity);
    let want: Vec<f64> = [180.0, 90.0, -45.0]
        .iter()
        .map(|v| v * PI / 180.0)
        .collect();
    assert_eq!(z.values(Fill::Refuse).unwrap(), want);
}

#[test]
fn explicit_time_base_from_the_reference_channel() {
    let (_d, root) = folder_test();
    let mut t = IsoTest::open(&root).unwrap();
    let a = t.read_channel("11HEAD0000H3AAXA").unwrap();
    match &a.time {
        TimeBase::Explicit {
            reference,
            times,
            file,
            first_line,
        } => {
            assert!(file.ends_with("T1.004"), "{file}");
            assert_eq!(*first_line, 4);
            assert_eq!(reference, "11TIRS000000TI00");
            assert_eq!(times, &vec![-0.0005, -0.0004, -0.0003]);
        }
        other => panic!("{other:?}"),
    }
    let (t0, dt) = a.uniform().unwrap();
    assert_eq!(t0, -0.0005);
    assert!((dt - 0.0001).abs() < 1e-15);
    assert_eq!(a.values(Fill::Refuse).unwrap(), vec![10.0, 20.0, 30.0]);
    // The same channel by its file finds the reference through the listing
    // beside it.
    let b = IsoRef::File(root.join("Channel/T1.005")).read().unwrap();
    assert_eq!(b.time, a.time);
}

#[test]
fn explicit_time_base_faults() {
    let d = tempdir();
    let mut files = standard_files();
    // Reference with a step twice as long in the middle.
    files[5].1 = channel(
        &[
            ("Channel code", "11TIRS000000TI00"),
            ("Unit", "s"),
            ("Number of samples", "3"),
        ],
        &["0", "0.0001", "0.0003"],
    )
    .into_bytes();
    write_folder(&d.path().join("A"), &files);
    let a = IsoTest::open(&d.path().join("A"))
        .unwrap()
        .read_channel("11HEAD0000H3AAXA")
        .unwrap();
    let e = a.uniform().unwrap_err();
    assert!(
        e.to_string()
            .contains("T1.004:5: sample 1 (t = 0.0001 s) is -0.333 intervals off"),
        "{e}"
    );

    // Reference of another length.
    files[5].1 = channel(
        &[
            ("Channel code", "11TIRS000000TI00"),
            ("Unit", "s"),
            ("Number of samples", "2"),
        ],
        &["0", "0.0001"],
    )
    .into_bytes();
    write_folder(&d.path().join("B"), &files);
    let e = IsoTest::open(&d.path().join("B"))
        .unwrap()
        .read_channel("11HEAD0000H3AAXA")
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("reference time channel 11TIRS000000TI00: it has 2 samples"),
        "{e}"
    );

    // Time not increasing, and a reference that is not a time.
    files[5].1 = channel(
        &[
            ("Channel code", "11TIRS000000TI00"),
            ("Unit", "s"),
            ("Number of samples", "3"),
        ],
        &["0", "0", "1"],
    )
    .into_bytes();
    write_folder(&d.path().join("C"), &files);
    let e = IsoTest::open(&d.path().join("C"))
        .unwrap()
        .read_channel("11HEAD0000H3AAXA")
        .unwrap_err();
    assert!(e.to_string().contains("T1.004:5: reference time channel 11TIRS000000TI00: sample 1: time 0.0 s does not increase"), "{e}");

    // A lone explicit channel file, no listing beside it.
    let lone = d.path().join("lone");
    fs::create_dir(&lone).unwrap();
    fs::write(lone.join("X.001"), &standard_files()[6].1).unwrap();
    let e = IsoRef::File(lone.join("X.001")).read().unwrap_err();
    assert!(
        matches!(
            e,
            IsoError::Test {
                kind: TestError::ExplicitAlone { .. },
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn every_way_of_naming_the_test_reads_the_same_channel() {
    let (_d, root) = folder_test();
    let want = IsoTest::open(&root)
        .unwrap()
        .read_channel("11HEAD0000H3ACXA")
        .unwrap()
        .values(Fill::Refuse)
        .unwrap();
    for p in [
        root.join("T1.mme"),
        root.join("Channel/T1.chn"),
        root.join("Channel/T1.001"),
    ] {
        let got = IsoTest::open(&p)
            .unwrap()
            .read_channel("11HEAD0000H3ACXA")
            .unwrap();
        assert_eq!(got.values(Fill::Refuse).unwrap(), want, "{}", p.display());
    }
    // Specs, as a tool's argument gives them.
    let spec = format!("{}:11HEAD0000H3ACXA", root.join("T1.mme").display());
    assert_eq!(
        read_spec(&spec).unwrap().values(Fill::Refuse).unwrap(),
        want
    );
    let spec = format!("{}:11HEAD0000H3ACX?", root.display());
    assert_eq!(
        read_spec(&spec).unwrap().values(Fill::Refuse).unwrap(),
        want
    );
    let spec = root.join("Channel/T1.001").display().to_string();
    assert_eq!(
        read_spec(&spec).unwrap().values(Fill::Refuse).unwrap(),
        want
    );
    // Case of file and folder names does not matter.
    let up = root.parent().unwrap().join("UP");
    let files: Files = standard_files()
        .into_iter()
        .map(|(r, b)| (r.replace("Channel", "CHANNEL").replace(".chn", ".CHN"), b))
        .collect();
    write_folder(&up, &files);
    let got = IsoTest::open(&up)
        .unwrap()
        .read_channel("11HEAD0000H3ACXA")
        .unwrap();
    assert_eq!(got.values(Fill::Refuse).unwrap(), want);
}

#[test]
fn specs_and_colons_in_paths() {
    let d = tempdir();
    // A folder whose name holds a colon, as Linux allows.
    let root = d.path().join("run:2");
    write_folder(&root, &standard_files());
    let spec = format!("{}:11HEAD0000H3ACYA", root.display());
    assert!(matches!(IsoRef::parse(&spec), Some(IsoRef::Coded { .. })));
    assert_eq!(read_spec(&spec).unwrap().len(), 3);
    // A test without a code, a file that is not ISO-MME, nothing at all.
    let e = read_spec(&root.display().to_string()).unwrap_err();
    assert!(
        e.to_string()
            .contains("names a test or file, not one channel"),
        "{e}"
    );
    assert_eq!(IsoRef::parse(&format!("{}:ax", root.display())), None);
    let e = read_spec("/no/such/T.mme:11HEAD0000H3ACXA").unwrap_err();
    assert!(matches!(e, IsoError::Spec { .. }), "{e}");
}

#[test]
fn listing_lookups_fail_clearly() {
    let (_d, root) = folder_test();
    let mut t = IsoTest::open(&root).unwrap();
    let e = t.read_channel("11HEAD0000H3ACZA").unwrap_err();
    assert!(e.to_string().ends_with(
        "no channel 11HEAD0000H3ACZA in the listing; the test has: 11HEAD0000H3ACXA, 11HEAD0000H3ACYA, \
         11HEAD0000H3AVZ0, 11TIRS000000TI00, 11HEAD0000H3AAXA"
    ), "{e}");
    let e = t.read_channel("11HEAD0000H3AC??").unwrap_err();
    assert!(
        e.to_string()
            .contains("matches several channels: 11HEAD0000H3ACXA (001), 11HEAD0000H3ACYA (002)"),
        "{e}"
    );

    // A listed channel whose file is absent, a count that disagrees.
    let d = tempdir();
    let mut files = standard_files();
    files.remove(4);
    write_folder(&d.path().join("A"), &files);
    let e = IsoTest::open(&d.path().join("A"))
        .unwrap()
        .read_channel("11HEAD0000H3AVZ0")
        .unwrap_err();
    assert!(
        e.to_string().ends_with(
            "channel 11HEAD0000H3AVZ0 is listed as number 003, but `Channel/T1.003` is absent"
        ),
        "{e}"
    );
    let mut files = standard_files();
    files[1].1 = b"Number of channels :2\nName of channel 001 :11HEAD0000H3ACXA / x\n".to_vec();
    write_folder(&d.path().join("B"), &files);
    let e = IsoTest::open(&d.path().join("B")).unwrap_err();
    assert!(
        e.to_string()
            .ends_with("T1.chn:1: `Number of channels` says 2, the listing has 1"),
        "{e}"
    );
    // No .mme, two .mme.
    fs::create_dir(d.path().join("C")).unwrap();
    let e = IsoTest::open(&d.path().join("C")).unwrap_err();
    assert!(
        matches!(
            e,
            IsoError::Test {
                kind: TestError::NoMme,
                ..
            }
        ),
        "{e}"
    );
    fs::write(d.path().join("B/Other.mme"), "A:1\n").unwrap();
    let e = IsoTest::open(&d.path().join("B")).unwrap_err();
    assert!(
        matches!(
            e,
            IsoError::Test {
                kind: TestError::ManyMme(_),
                ..
            }
        ),
        "{e}"
    );
    // The file's code disagrees with the listing.
    let mut files = standard_files();
    files.swap(2, 3);
    let (a, b) = (files[2].0.clone(), files[3].0.clone());
    files[2].0 = b;
    files[3].0 = a;
    write_folder(&d.path().join("D"), &files);
    let e = IsoTest::open(&d.path().join("D"))
        .unwrap()
        .read_channel("11HEAD0000H3ACYA")
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("T1.002:1: `Channel code`: expected the code the `.chn` listing gives"),
        "{e}"
    );
}

#[test]
fn zip_with_the_test_in_a_folder_and_at_the_root() {
    let d = tempdir();
    let want = vec![42.0 * G, -1.5 * G, 0.0, 1e-7 * G];
    for (name, prefix) in [("nested.zip", "T1/"), ("flat.zip", "")] {
        let z = d.path().join(name);
        write_zip(&z, prefix, &standard_files());
        let mut t = IsoTest::open(&z).unwrap();
        assert_eq!(t.name(), "T1");
        assert_eq!(
            t.read_channel("11HEAD0000H3ACXA")
                .unwrap()
                .values(Fill::Refuse)
                .unwrap(),
            want
        );
        let a = t.read_channel("11HEAD0000H3AAXA").unwrap();
        assert_eq!(a.values(Fill::Refuse).unwrap(), vec![10.0, 20.0, 30.0]);
        assert_eq!(a.name(), format!("{}!{prefix}Channel/T1.005", z.display()));
        let spec = format!("{}:11HEAD0000H3ACXA", z.display());
        assert_eq!(
            read_spec(&spec).unwrap().values(Fill::Refuse).unwrap(),
            want
        );
    }
    // An error inside the zip names the member.
    let mut files = standard_files();
    files[2].1 = text_of(&implicit("11HEAD0000H3ACXA", "g", 2), &["1", "oops"]).into_bytes();
    let z = d.path().join("bad.zip");
    write_zip(&z, "T1/", &files);
    let e = IsoTest::open(&z)
        .unwrap()
        .read_channel("11HEAD0000H3ACXA")
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}!T1/Channel/T1.001:9: sample 1: expected a number or NOVALUE, found \"oops\"",
            z.display()
        )
    );
    // Not a zip at all.
    fs::write(d.path().join("junk.zip"), b"PK\x03\x04 not really").unwrap();
    let e = IsoTest::open(&d.path().join("junk.zip")).unwrap_err();
    assert!(matches!(e, IsoError::Zip { .. }), "{e}");
}

#[test]
fn encodings_found_in_practice() {
    let d = tempdir();
    // Windows-1252 header with a degree sign and an umlaut, CRLF.
    let mut cp = b"Channel code                :11HEAD0000H3ACXA\r\n".to_vec();
    cp.extend_from_slice(
        b"Name of the channel         :Kopfbeschleunigung X, Pr\xfcfung bei 22 \xb0C\r\n",
    );
    cp.extend_from_slice(b"Unit                        :m/s\xb2\r\n");
    cp.extend_from_slice(b"Time of first sample        :0\r\nSampling interval           :0.001\r\nNumber of samples           :2\r\n1\r\n2\r\n");
    let f = parse_channel_file(&cp, "cp.001").unwrap();
    assert_eq!(
        f.header.value("Name of the channel"),
        Some("Kopfbeschleunigung X, Prüfung bei 22 °C")
    );
    assert_eq!(f.unit, IsoUnit::M_S2);
    assert_eq!(f.samples, vec![Some(1.0), Some(2.0)]);

    // UTF-16 LE and BE with a byte-order mark.
    let text = text_of(&implicit("11HEAD0000H3ACXA", "°/s", 2), &["1", "2"]);
    let text = text.replace("11HEAD0000H3ACXA", "11HEAD0000H3AVXA");
    for le in [true, false] {
        let mut b: Vec<u8> = if le {
            vec![0xff, 0xfe]
        } else {
            vec![0xfe, 0xff]
        };
        for u in text.encode_utf16() {
            b.extend_from_slice(&if le { u.to_le_bytes() } else { u.to_be_bytes() });
        }
        let root = one_channel_test(&d.path().join(if le { "le" } else { "be" }), b);
        let mut t = IsoTest::open(&root).unwrap_or_else(|e| panic!("{e}"));
        // The listing says ACXA; the file is AVXA: read the file directly.
        let c = nap_io::isomme::read_channel_file(&root.join("Channel/T.001")).unwrap();
        assert_eq!(
            c.values(Fill::Refuse).unwrap(),
            vec![PI / 180.0, 2.0 * PI / 180.0]
        );
        assert!(t.read_channel("11HEAD0000H3ACXA").is_err());
    }

    // UTF-8 with a byte-order mark on the .mme.
    let (_d2, root) = folder_test();
    let mut mme = b"\xef\xbb\xbf".to_vec();
    mme.extend_from_slice("Laboratory name :Crash-Prüfzentrum Köln\n".as_bytes());
    fs::write(root.join("T1.mme"), mme).unwrap();
    let t = IsoTest::open(&root).unwrap();
    assert_eq!(
        t.mme().unwrap().value("Laboratory name"),
        Some("Crash-Prüfzentrum Köln")
    );

    // UTF-16 without its mark is refused, not misread.
    let mut raw = Vec::new();
    for u in "Channel code :X\n".encode_utf16() {
        raw.extend_from_slice(&u.to_le_bytes());
    }
    let e = parse_channel_file(&raw, "nobom.001").unwrap_err();
    assert_eq!(e.kind(), Some(&IsoParseError::Nul));
}

#[test]
fn novalue_refused_by_default_filled_on_request() {
    let text = text_of(
        &implicit("11HEAD0000H3ACXA", "g", 7),
        &["NOVALUE", "1", "2", "NOVALUE", "NOVALUE", "5", "novalue"],
    );
    let d = tempdir();
    let root = one_channel_test(d.path(), text.into_bytes());
    let c = IsoTest::open(&root)
        .unwrap()
        .read_channel("11HEAD0000H3ACXA")
        .unwrap();
    assert_eq!(c.file.samples[3], None);
    let e = c.values(Fill::Refuse).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:8: channel 11HEAD0000H3ACXA: sample 0 (t = -0.0005 s) is NOVALUE; give a fill policy \
             (linear or hold) to fill it",
            root.join("Channel/T.001").display()
        )
    );
    // Linear: 2 -> 5 over three intervals; the ends take the nearest.
    assert_eq!(
        c.values_raw(Fill::Linear).unwrap(),
        vec![1.0, 1.0, 2.0, 3.0, 4.0, 5.0, 5.0]
    );
    assert_eq!(
        c.values_raw(Fill::Hold).unwrap(),
        vec![1.0, 1.0, 2.0, 2.0, 2.0, 5.0, 5.0]
    );
    assert_eq!(c.values(Fill::Hold).unwrap()[3], 2.0 * G);

    // pyisomme writes a missing sample as NaN: read as NOVALUE.
    let f = parse_channel_file(
        text_of(&implicit("11HEAD0000H3ACXA", "g", 2), &["NaN", "1"]).as_bytes(),
        "n",
    )
    .unwrap();
    assert_eq!(f.samples, vec![None, Some(1.0)]);
    // Every sample missing: nothing to fill from.
    let f = parse_channel_file(
        text_of(
            &implicit("11HEAD0000H3ACXA", "g", 2),
            &["NOVALUE", "NOVALUE"],
        )
        .as_bytes(),
        "n",
    )
    .unwrap();
    let e = f.into_implicit().unwrap().values(Fill::Linear).unwrap_err();
    assert!(
        matches!(e.kind(), Some(IsoParseError::AllMissing { .. })),
        "{e}"
    );
}

#[test]
fn linear_fill_follows_an_explicit_time_base() {
    // Times 0, 1, 3 ms: the missing middle sample at 1 ms is a third of the
    // way from 0 to 3 in time, not half.
    let mut files = standard_files();
    files[5].1 = channel(
        &[
            ("Channel code", "11TIRS000000TI00"),
            ("Unit", "ms"),
            ("Number of samples", "3"),
        ],
        &["0", "1", "3"],
    )
    .into_bytes();
    files[6].1 = channel(
        &[
            ("Channel code", "11HEAD0000H3AAXA"),
            ("Reference channel name", "11TIRS000000TI00"),
            ("Unit", "rad/s**2"),
            ("Number of samples", "3"),
        ],
        &["0", "NOVALUE", "30"],
    )
    .into_bytes();
    let d = tempdir();
    write_folder(&d.path().join("T1"), &files);
    let c = IsoTest::open(&d.path().join("T1"))
        .unwrap()
        .read_channel("11HEAD0000H3AAXA")
        .unwrap();
    let v = c.values(Fill::Linear).unwrap();
    assert!((v[1] - 10.0).abs() < 1e-12, "{v:?}");
}

#[test]
fn header_faults_name_file_and_line() {
    let cases: Vec<(String, &str)> = vec![
        (text_of(&implicit("11HEAD0000H3ACXA", "furlong/s**2", 1), &["1"]), ":4: `Unit`: \"furlong/s**2\" is not a unit this toolchain knows"),
        (text_of(&implicit("11HEAD0000H3ACXA", "rad/s", 1), &["1"]), ":4: `Unit`: rad/s is an angular velocity (rad/s), but the channel code's dimension AC is a linear acceleration (in/s^2)"),
        (text_of(&implicit("11HEAD0000H3ACXA", "g", 3), &["1", "2"]), ":9: expected 3 samples (`Number of samples`, line 7), found 2: the file is cut short"),
        (text_of(&implicit("11HEAD0000H3ACXA", "g", 1), &["1", "2"]), ":9: expected 1 samples (`Number of samples`, line 7), found more"),
        (text_of(&implicit("11HEAD0000H3ACXA", "g", 2), &["1", "", "2"]), ":9: sample 1: expected a number or NOVALUE, found a blank line"),
        (text_of(&implicit("11HEAD0000H3ACXA", "g", 1), &["inf"]), ":8: sample 0: expected a number or NOVALUE, found \"inf\""),
        (channel(&[("Channel code", "11HEAD0000H3ACXA"), ("Unit", "g")], &["1"]), ":2: expected a `Number of samples` line in the channel header, found none"),
        (channel(&[("Unit", "g"), ("Number of samples", "1")], &["1"]), ":2: expected a `Channel code` line in the channel header, found none"),
        (channel(&[("Channel code", "11HEAD0000H3ACXA"), ("Unit", "g"), ("Number of samples", "1.5")], &["1"]), ":3: `Number of samples`: expected a whole number"),
        (channel(&[("Channel code", "11HEAD0000H3ACXA"), ("Unit", "g"), ("Number of samples", "999999999999")], &["1"]), ":3: `Number of samples`: expected a whole number from 1 to 67108864"),
        (channel(&[("Channel code", "11HEAD0000H3ACXA"), ("Unit", "g"), ("Sampling interval", "0"), ("Time of first sample", "0"), ("Number of samples", "1")], &["1"]), ":3: `Sampling interval`: expected a positive number of seconds, found \"0.0\""),
        (channel(&[("Channel code", "11HEAD0000H3ACXA"), ("Unit", "g"), ("Sampling interval", "1e-4"), ("Number of samples", "1")], &["1"]), ":4: expected a `Time of first sample` line for an implicit time base, found none"),
        (channel(&[("Channel code", "11HEAD0000H3ACXA"), ("Unit", "g"), ("Reference channel", "sometimes"), ("Number of samples", "1")], &["1"]), ":3: `Reference channel`: expected implicit or explicit, found \"sometimes\""),
        (channel(&[("Channel code", "11HEAD0000H3ACXA"), ("Unit", "g"), ("Reference channel", "explicit"), ("Number of samples", "1")], &["1"]), ":4: expected a `Reference channel name` line for an explicit time base, found none"),
        (channel(&[("Channel code", "11HEAD0000H3ACXA"), ("Unit", "g"), ("Sampling interval", "abc"), ("Number of samples", "1")], &["1"]), ":3: `Sampling interval`: expected a finite number, found \"abc\""),
    ];
    for (text, want) in cases {
        let e = parse_channel_file(text.as_bytes(), "c.001").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!("c.001{want}")),
            "{msg}\nwant c.001{want}"
        );
    }
    // A channel with no time base at all parses (a time channel may be so)
    // but is refused as a signal.
    let f = parse_channel_file(
        channel(
            &[
                ("Channel code", "11HEAD0000H3ACXA"),
                ("Unit", "g"),
                ("Number of samples", "1"),
            ],
            &["1"],
        )
        .as_bytes(),
        "c.001",
    )
    .unwrap();
    let e = f.into_implicit().unwrap_err();
    assert!(
        e.to_string().starts_with("c.001:3: expected a time base"),
        "{e}"
    );
}

#[test]
fn reads_are_capped_by_the_announced_sample_count() {
    let d = tempdir();
    // Announces 3 samples, holds 3 then 5 MB of blank-free junk lines.
    let mut text = text_of(&implicit("11HEAD0000H3ACXA", "g", 3), &["1", "2", "3"]).into_bytes();
    text.extend(std::iter::repeat_n(b"0\n", 3 << 20).flatten());
    let root = one_channel_test(d.path(), text.clone());
    let e = IsoTest::open(&root)
        .unwrap()
        .read_channel("11HEAD0000H3ACXA")
        .unwrap_err();
    assert!(matches!(e, IsoError::TooLarge { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("the most a header and 3 samples (its `Number of samples`) may take"),
        "{e}"
    );
    // The same as a zip member (a small zip, a large member) stops there too.
    let z = d.path().join("bomb.zip");
    write_zip(
        &z,
        "",
        &vec![
            ("T.mme".into(), b"Test number :T\n".to_vec()),
            (
                "Channel/T.chn".into(),
                b"Name of channel 001 :11HEAD0000H3ACXA\n".to_vec(),
            ),
            ("Channel/T.001".into(), text),
        ],
    );
    assert!(fs::metadata(&z).unwrap().len() < 200_000);
    let e = IsoTest::open(&z)
        .unwrap()
        .read_channel("11HEAD0000H3ACXA")
        .unwrap_err();
    assert!(
        e.to_string().starts_with(&format!(
            "{}!Channel/T.001: the file is longer than",
            z.display()
        )),
        "{e}"
    );
    // A .mme of more than 4 MiB is refused.
    let big = d.path().join("big");
    write_folder(&big, &vec![("big.mme".into(), vec![b'A'; 5 << 20])]);
    let e = IsoTest::open(&big).unwrap_err();
    assert!(matches!(e, IsoError::TooLarge { .. }), "{e}");
}

fn out_channel(code: &str, unit: IsoUnit, values: Vec<f64>, cfc: Option<u32>) -> OutChannel {
    OutChannel {
        code: ChannelCode::parse(code).unwrap(),
        name: format!("nap {code}"),
        unit,
        first: -0.0005,
        interval: 0.0001,
        values,
        cfc,
        extra: vec![("Comments".into(), "origin: package origin".into())],
    }
}

fn out_test(input: Option<&Header>) -> OutTest {
    OutTest {
        name: "T1".into(),
        mme: mme_for_output(
            input,
            "T1",
            "nap: corrected by nap (DOT HS-807-370 field model)",
        ),
        instrumentation: Some("SAEJ211".into()),
        channels: vec![
            out_channel(
                "11HEADCG00H3ACXA",
                IsoUnit::G,
                vec![0.1, 1.0 / 3.0, -1e-7, 12345678.91, 0.0],
                Some(1000),
            ),
            out_channel(
                "11HEADCG00H3AAYA",
                IsoUnit::RAD_S2,
                vec![1e300, -2.5, 5e-324, 0.25, 7.0],
                Some(1000),
            ),
            out_channel(
                "11HEADCG00H3AVZ0",
                IsoUnit::RAD_S,
                vec![1.0, 2.0, 3.0, 4.0, 5.0],
                None,
            ),
        ],
    }
}

#[test]
fn written_tests_read_back_bit_identical() {
    let (_d, input) = folder_test();
    let input_mme = IsoTest::open(&input).unwrap().mme().cloned();
    let d = tempdir();
    let test = out_test(input_mme.as_ref());
    for target in [d.path().join("out"), d.path().join("out.zip")] {
        write_test(&target, &test).unwrap();
        let mut back = IsoTest::open(&target).unwrap();
        assert_eq!(back.name(), "T1");
        // The input's .mme copied, nap's comment appended.
        let mme = back.mme().unwrap();
        assert_eq!(mme.value("Time of test"), Some("10:32:45"));
        assert_eq!(
            mme.get_all("Comments").collect::<Vec<_>>(),
            vec![
                "first",
                "second",
                "nap: corrected by nap (DOT HS-807-370 field model)"
            ]
        );
        assert_eq!(
            back.chn().value("Instrumentation standard"),
            Some("SAEJ211")
        );
        assert_eq!(back.channels()[0].text, "nap 11HEADCG00H3ACXA");
        for ch in &test.channels {
            let c = back.read_channel(ch.code.as_str()).unwrap();
            assert_eq!(c.file.unit, ch.unit);
            assert_eq!(c.uniform().unwrap(), (-0.0005, 0.0001));
            let got = c.values_raw(Fill::Refuse).unwrap();
            assert_eq!(got.len(), ch.values.len());
            for (a, b) in got.iter().zip(&ch.values) {
                assert_eq!(a.to_bits(), b.to_bits());
            }
            assert_eq!(c.file.cfc, ch.cfc.map(f64::from));
            assert_eq!(c.file.header.value("Dimension"), Some(ch.code.dimension()));
        }
    }
    // Without an input, nap's own three lines.
    let t = OutTest {
        mme: mme_for_output(None, "T1", "c"),
        ..out_test(None)
    };
    write_test(&d.path().join("bare"), &t).unwrap();
    let text = fs::read_to_string(d.path().join("bare/T1.mme")).unwrap();
    assert_eq!(
        text,
        "Data format edition number  :1.6\nLaboratory test ref. number :T1\n\
         Title                       :Head kinematics from a nine-accelerometer package (nap)\n\
         Comments                    :c\n"
    );
    let one = fs::read_to_string(d.path().join("bare/Channel/T1.001")).unwrap();
    assert!(
        one.starts_with("Channel code                :11HEADCG00H3ACXA\n"),
        "{one}"
    );
    assert!(one.contains("\nUnit                        :g\n"), "{one}");
    assert!(
        one.ends_with(
            "Data status                 :ok\n0.1\n0.3333333333333333\n-1e-7\n12345678.91\n0.0\n"
        ),
        "{one}"
    );
}

#[test]
fn a_failed_write_leaves_nothing_and_a_rewrite_replaces() {
    let d = tempdir();
    let target = d.path().join("out");
    let mut bad = out_test(None);
    bad.channels[1].values[2] = f64::NAN;
    let e = write_test(&target, &bad).unwrap_err();
    assert!(
        e.to_string().contains("channel 11HEADCG00H3AAYA sample 2"),
        "{e}"
    );
    assert!(!target.exists());
    assert_eq!(
        fs::read_dir(d.path()).unwrap().count(),
        0,
        "temporary files left"
    );
    // Duplicate codes are refused.
    let mut dup = out_test(None);
    dup.channels[1].code = dup.channels[0].code;
    assert!(write_test(&target, &dup).is_err());
    // An existing test folder is replaced once the new one is complete.
    write_test(&target, &out_test(None)).unwrap();
    let mut second = out_test(None);
    second.channels.truncate(1);
    write_test(&target, &second).unwrap();
    assert_eq!(IsoTest::open(&target).unwrap().channels().len(), 1);
    assert!(!target.join("Channel/T1.002").exists());
    let left: Vec<_> = fs::read_dir(d.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("out")]);
    // A file where the folder should go.
    fs::write(d.path().join("file"), "x").unwrap();
    assert!(write_test(&d.path().join("file"), &second).is_err());
}

/// Every file under `dir`, relative, with its bytes.
fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v = Vec::new();
    for e in fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            v.extend(
                tree(&p)
                    .into_iter()
                    .map(|(r, b)| (Path::new(&e.file_name()).join(r), b)),
            );
        } else {
            v.push((PathBuf::from(e.file_name()), fs::read(&p).unwrap()));
        }
    }
    v.sort();
    v
}

#[test]
fn a_folder_holding_more_than_a_test_is_not_replaced() {
    let test = out_test(None);
    // Each of these is a folder a user keeps something in: writing a test
    // over it would remove the extra entry with the folder.
    let extras = [
        "Photo/a.jpg",
        "notes.txt",
        "Channel/sub/x.001",
        "CHANNEL/T1.001",
        "Movie/clip.avi",
    ];
    for extra in extras {
        let d = tempdir();
        let target = d.path().join("keep");
        write_test(&target, &test).unwrap();
        let file = target.join(extra);
        fs::create_dir_all(file.parent().unwrap()).unwrap();
        fs::write(&file, "precious").unwrap();
        let before = tree(&target);
        let e = write_test(&target, &test).unwrap_err().to_string();
        let first = Path::new(extra).components().next().unwrap();
        let shown = if extra.starts_with("Channel/") {
            "Channel/sub".to_string()
        } else {
            first.as_os_str().to_string_lossy().into_owned()
        };
        assert!(
            e.starts_with(&format!("{}: exists and holds {shown},", target.display())),
            "{extra}: {e}"
        );
        assert!(e.contains("not replaced"), "{e}");
        assert_eq!(tree(&target), before, "{extra}: the folder changed");
        assert_eq!(
            fs::read_dir(d.path()).unwrap().count(),
            1,
            "{extra}: temporary files left"
        );
    }
    // A laboratory's own test (no `Comments :nap ...` line in its .mme),
    // the shipped series' T01 among them, is not replaced; nor is a
    // Channel/ without a .mme, nor a nap test beside another .mme.
    let d = tempdir();
    let raw = d.path().join("T01");
    let series = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/series/T01");
    fs::create_dir_all(raw.join("Channel")).unwrap();
    for e in fs::read_dir(series.join("Channel")).unwrap().flatten() {
        fs::copy(e.path(), raw.join("Channel").join(e.file_name())).unwrap();
    }
    fs::copy(series.join("T01.mme"), raw.join("T01.mme")).unwrap();
    let before = tree(&raw);
    let e = write_test(&raw, &test).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}: exists and holds the test T01.mme, which nap did not write (no `Comments :nap \
             ...` line): the folder is not replaced (remove it yourself, or choose another)",
            raw.display()
        )
    );
    assert_eq!(tree(&raw), before);
    fs::remove_file(raw.join("T01.mme")).unwrap();
    let e = write_test(&raw, &test).unwrap_err().to_string();
    assert!(
        e.contains("holds Channel/ without a .mme, which nap did not write"),
        "{e}"
    );
    let ours = d.path().join("ours");
    write_test(&ours, &test).unwrap();
    fs::write(ours.join("OLD.mme"), "Comments :someone else\n").unwrap();
    let e = write_test(&ours, &test).unwrap_err().to_string();
    assert!(
        e.contains("holds the test OLD.mme, which nap did not write"),
        "{e}"
    );
    // An empty folder, and a test nap wrote (two of them), are replaced.
    let empty = d.path().join("empty");
    fs::create_dir(&empty).unwrap();
    write_test(&empty, &test).unwrap();
    fs::write(
        empty.join("OLD.mme"),
        "Comments  :nap napfld 0.1.0: earlier\n",
    )
    .unwrap();
    write_test(&empty, &test).unwrap();
    assert!(!empty.join("OLD.mme").exists());
    assert_eq!(
        IsoTest::open(&empty).unwrap().channels().len(),
        test.channels.len()
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..2000)) {
        if let Err(e) = parse_channel_file(&bytes, "fuzz.001") {
            prop_assert!(e.to_string().starts_with("fuzz.001"), "{}", e);
        }
        if let Err(e) = Header::parse(&String::from_utf8_lossy(&bytes), "fuzz.mme") {
            prop_assert!(e.to_string().starts_with("fuzz.mme:"), "{}", e);
        }
    }

    #[test]
    fn mutated_channel_files_never_panic(pos in 0usize..400, byte in any::<u8>(), cut in 0usize..400) {
        let mut b = text_of(&implicit("11HEAD0000H3ACXA", "g", 4), &["1", "NOVALUE", "3", "4"]).into_bytes();
        let pos = pos % b.len();
        b[pos] = byte;
        b.truncate(cut.max(1).min(b.len()));
        if let Ok(f) = parse_channel_file(&b, "m.001") {
            if let Ok(c) = f.into_implicit() {
                for fill in [Fill::Refuse, Fill::Linear, Fill::Hold] {
                    std::hint::black_box(c.values(fill).ok());
                }
                std::hint::black_box(c.uniform().ok());
            }
        }
    }

    #[test]
    fn random_zip_files_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        let d = tempdir();
        let p = d.path().join("r.zip");
        let mut b = b"PK\x03\x04".to_vec();
        b.extend(bytes);
        fs::write(&p, &b).unwrap();
        if let Ok(mut t) = IsoTest::open(&p) {
            std::hint::black_box(t.read_channel("11HEAD0000H3ACXA").ok());
        }
    }

    #[test]
    fn written_values_read_back(xs in prop::collection::vec(
        any::<u64>().prop_map(f64::from_bits).prop_filter("finite", |v| v.is_finite()), 1..30)) {
        let mut buf = Vec::new();
        nap_io::isomme::write_channel(&mut buf, &out_channel("11HEADCG00H3ACXA", IsoUnit::G, xs.clone(), None)).unwrap();
        let f = parse_channel_file(&buf, "w.001").unwrap();
        let back: Vec<f64> = f.samples.iter().map(|s| s.unwrap()).collect();
        for (a, b) in back.iter().zip(&xs) {
            prop_assert_eq!(a.to_bits(), b.to_bits());
        }
    }
}
