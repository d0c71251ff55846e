//! Test descriptions (`nap_io::description`): the full example read field
//! by field and written back, every error with its exact `file:line`
//! message, and random text that must never panic.

use nap_core::{Arms, Interp, Method, Model, Vec3};
use nap_io::delimited::{ColumnRef, TimeColumn};
use nap_io::description::{
    read_description, read_description_path, BricSet, Calibration, CfcStandard, ChannelRef,
    DescriptionError, TestDescription,
};
use nap_io::isomme::{CodeMap, Fill, IsoUnit};
use proptest::prelude::*;
use std::fs;
use std::path::{Path, PathBuf};

/// The complete annotated example the schema document shows.
const FULL: &str = include_str!("../../../testdata/descriptions/full.toml");

/// A folder with the inputs the descriptions below name: an ISO-MME test
/// folder (only its existence is checked when a description is read), a
/// channel file, error-term and coefficient files, ASCII and UDS channel
/// files and a logger CSV.
fn fixture() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    fs::create_dir_all(p.join("T07/Channel")).unwrap();
    fs::write(p.join("T07/T07.mme"), "Data format edition number  :1.6\n").unwrap();
    fs::create_dir_all(p.join("extra")).unwrap();
    fs::write(p.join("extra/a3y.001"), "Channel code :x\n").unwrap();
    fs::write(p.join("package.dat"), "* error terms\n").unwrap();
    fs::write(p.join("package.coef"), "# [A+I]\n").unwrap();
    fs::create_dir_all(p.join("raw")).unwrap();
    for name in [
        "a0x", "a0y", "a0z", "a1y", "a1z", "a2x", "a2z", "a3x", "a3y",
    ] {
        fs::write(p.join(format!("raw/{name}.txt")), "0.0\n1.0\n").unwrap();
    }
    fs::write(p.join("raw/a0x.uds"), "UDS-1992    and the rest").unwrap();
    fs::write(p.join("log.csv"), "t,a0x,a0y\n0,1,2\n").unwrap();
    // A FIFO: reading it would wait for a writer that never comes.
    let made = std::process::Command::new("mkfifo")
        .arg(p.join("raw/fifo"))
        .status()
        .unwrap();
    assert!(made.success());
    d
}

fn read(dir: &Path, text: &str) -> Result<TestDescription, DescriptionError> {
    read_description(text, "d.toml", dir)
}

/// The message of the error `text` gives.
fn err(dir: &Path, text: &str) -> String {
    match read(dir, text) {
        Ok(d) => panic!("expected an error, read {d:?}"),
        Err(e) => e.to_string(),
    }
}

/// A minimal valid description (lines 1-6), to which each error case adds
/// or changes one thing.
const BASE: &str = "[channels]\n\
                    isomme = \"T07\"\n\
                    [package]\n\
                    arms = 1.5\n\
                    arms_unit = \"in\"\n\
                    errors = \"package.dat\"\n";

const NINE: [&str; 9] = [
    "a0x", "a0y", "a0z", "a1y", "a1z", "a2x", "a2z", "a3x", "a3y",
];

#[test]
fn the_full_example_reads_as_it_says() {
    let dir = fixture();
    let base = dir.path();
    let d = read_description(FULL, "full.toml", base).unwrap();
    assert_eq!(d.file, "full.toml");
    assert_eq!(d.name, "T07");
    assert_eq!(
        d.comment.as_deref(),
        Some("Sled run 7, driver head, package S/N 12")
    );
    // Channels: the two given codes, the standard ones for the rest, one
    // full spec, each against the test folder beside the description.
    let std = CodeMap::standard();
    let test = base.join("T07");
    for (i, name) in NINE.iter().enumerate() {
        let want = match *name {
            "a0x" => ChannelRef::IsoMme {
                test: test.clone(),
                code: "11HEADCG00H3ACX0".into(),
            },
            "a1y" => ChannelRef::IsoMme {
                test: test.clone(),
                code: "11HEADFR00H3ACY?".into(),
            },
            "a3y" => ChannelRef::File(base.join("extra/a3y.001")),
            n => ChannelRef::IsoMme {
                test: test.clone(),
                code: std.get(n).unwrap().into(),
            },
        };
        assert_eq!(d.channels.refs[i], want, "{name}");
        assert_eq!(d.channels.get(name), Some(&want));
    }
    assert_eq!(
        d.channels.specs()[2],
        format!("{}:11HEADCG00H3ACZ?", test.display())
    );
    assert_eq!(d.channels.unit, None);
    assert_eq!(d.channels.dt, None);
    assert_eq!(d.channels.samples, None);
    assert_eq!(d.channels.fill, Fill::Linear);
    // Package.
    assert_eq!(d.package.arms, Arms([1.2, 1.9, 2.4]));
    assert_eq!(
        d.package.calibration,
        Calibration::ErrorTerms {
            path: base.join("package.dat"),
            model: Model::Exact
        }
    );
    assert_eq!(d.package.frame.text, "x=-y,y=x,z=z");
    // head x = -(package y), head y = package x, head z = package z.
    assert_eq!(
        d.package.frame.matrix,
        [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    );
    // Processing.
    let p = &d.processing;
    assert_eq!(p.zero, Some([-0.020, -0.005]));
    assert_eq!(p.cfc, Some(1000));
    assert_eq!(p.standard, CfcStandard::J211);
    assert_eq!(p.omega0, Vec3::zeros());
    assert_eq!(p.method, Method::Rk4);
    assert_eq!(p.interp, Interp::Cubic);
    // The point: 12.7 mm is 0.5 in (12.7 / 25.4, one rounding).
    assert_eq!(d.point, Some(Vec3::new(0.0, 0.0, 12.7 / 25.4)));
    assert_eq!(d.point.unwrap().z, 0.5);
    // Outputs.
    let o = &d.outputs;
    assert_eq!(o.csv, Some(base.join("out/T07.csv")));
    assert_eq!(o.isomme, Some(base.join("out/T07.zip")));
    assert_eq!(o.cfc.linear, None);
    assert_eq!(o.cfc.angular_acceleration, None);
    assert_eq!(o.cfc.angular_velocity, Some(60));
    assert_eq!(o.cfc.of("wy"), Some(60));
    // With a point, the linear outputs are not at the C.G. (fine location
    // 00), unless overridden: rx is, ry keeps the at-point default.
    assert_eq!(o.codes.get("rx"), Some("11HEAD0000H3ACX?"));
    assert_eq!(o.codes.get("ry"), Some("11HEAD0000H3ACY?"));
    assert_eq!(
        o.codes.output_code("wx", Some(60)).unwrap().as_str(),
        "11HEADCG00H3AVXD"
    );
    assert_eq!(d.bric_set, BricSet::Average);
}

#[test]
fn the_full_example_round_trips_through_to_toml() {
    let dir = fixture();
    let d = read_description(FULL, "full.toml", dir.path()).unwrap();
    let text = d.to_toml();
    let back =
        read_description(&text, "full.toml", dir.path()).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(back, d, "{text}");
    // And the written form is a fixed point.
    assert_eq!(back.to_toml(), text);
}

#[test]
fn the_schema_document_shows_the_full_example_verbatim() {
    // docs/FORMATS.md, "TOML test description", holds the example as it is.
    let doc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/FORMATS.md");
    let text = fs::read_to_string(&doc).unwrap();
    assert!(
        text.contains(FULL),
        "docs/FORMATS.md must show testdata/descriptions/full.toml verbatim"
    );
}

#[test]
fn other_forms_read_too() {
    let dir = fixture();
    let base = dir.path();
    // Bare specs (ASCII files) with their unit and interval, mm arms, a
    // matrix frame, coefficients.
    let mut text = String::from("[channels]\n");
    for n in NINE {
        text.push_str(&format!("{n} = \"raw/{n}.txt\"\n"));
    }
    text.push_str(
        "unit = \"m/s^2\"\ndt = 1e-4\nsamples = 2\n\
         [package]\narms = 25.4\narms_unit = \"mm\"\ncoefficients = \"package.coef\"\n\
         frame = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]\n\
         [processing]\nomega0 = [1, -2, 3.5]\nmethod = \"euler\"\ninterp = \"linear\"\n\
         [outputs.cfc]\nlinear = 1000\n[processing.x]\n",
    );
    // (the last line is an unknown table, refused below; first without it)
    let ok = text.replace("[processing.x]\n", "");
    let d = read(base, &ok).unwrap();
    assert_eq!(
        d.channels.refs[4],
        ChannelRef::File(base.join("raw/a1z.txt"))
    );
    assert_eq!(d.channels.unit, Some(IsoUnit::M_S2));
    assert_eq!(d.channels.dt, Some(1e-4));
    assert_eq!(d.channels.samples, Some(2));
    assert_eq!(d.channels.fill, Fill::Refuse);
    assert_eq!(d.package.arms, Arms([1.0, 1.0, 1.0]));
    assert_eq!(
        d.package.calibration,
        Calibration::Coefficients(base.join("package.coef"))
    );
    assert_eq!(d.package.frame.text, "0.0,-1.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0");
    assert_eq!(d.processing.omega0, Vec3::new(1.0, -2.0, 3.5));
    assert_eq!(d.processing.method, Method::Euler);
    assert_eq!(d.processing.interp, Interp::Linear);
    assert_eq!(d.outputs.cfc.linear, Some(1000));
    assert_eq!(d.name, "d");
    let back = read(base, &d.to_toml()).unwrap();
    assert_eq!(back, d);
    assert_eq!(
        err(base, &text),
        "d.toml:25: unknown field `x`, expected one of `zero`, `cfc`, `standard`, `omega0`, \
         `method`, `interp`"
    );

    // A logger CSV: default column names, one by number, its options.
    let csv = "[channels]\ncsv = \"log.csv\"\na1y = \"#3\"\na3y = \"A 3 Y\"\nunit = \"g\"\n\
               delimiter = \";\"\ntime = \"Time (ms)\"\ntime_unit = \"ms\"\nskip_lines = 2\n\
               [package]\narms = [1, 2, 3]\narms_unit = \"in\"\nerrors = \"package.dat\"\n\
               model = \"first-order\"\n";
    let d = read(base, csv).unwrap();
    let file = base.join("log.csv");
    assert_eq!(
        d.channels.refs[0],
        ChannelRef::Column {
            file: file.clone(),
            column: ColumnRef::Name("a0x".into())
        }
    );
    assert_eq!(
        d.channels.refs[3],
        ChannelRef::Column {
            file: file.clone(),
            column: ColumnRef::Index(3)
        }
    );
    assert_eq!(
        d.channels.refs[8].spec(),
        format!("{}:A 3 Y", file.display())
    );
    assert_eq!(d.channels.refs[3].spec(), format!("{}:#3", file.display()));
    let o = &d.channels.delimited;
    assert_eq!(o.delimiter, Some(b';'));
    assert_eq!(
        o.time,
        TimeColumn::Column(ColumnRef::Name("Time (ms)".into()))
    );
    assert_eq!(o.time_unit, IsoUnit::MS);
    assert_eq!(o.skip_lines, 2);
    assert_eq!(o.unit, Some(IsoUnit::G));
    assert_eq!(
        d.package.calibration,
        Calibration::ErrorTerms {
            path: base.join("package.dat"),
            model: Model::FirstOrder
        }
    );
    assert_eq!(read(base, &d.to_toml()).unwrap(), d);

    // Mixed bare specs: an ISO-MME TEST:CODE, a CSV FILE:NAME, a UDS file
    // (which carries its unit: no `unit` needed).
    let mut text = String::from("[channels]\na0x = \"raw/a0x.uds\"\na0y = \"log.csv:a0y\"\n");
    text.push_str("a0z = \"T07:11HEADCG00H3ACZ?\"\n");
    // Six codes, each its own channel (one channel for two is refused).
    for (k, n) in NINE[3..].iter().enumerate() {
        text.push_str(&format!("{n} = \"T07/T07.mme:11HEADCG0{k}H3ACX?\"\n"));
    }
    text.push_str("unit = \"g\"\n");
    text.push_str(&BASE[BASE.find("[package]").unwrap()..]);
    let d = read(base, &text).unwrap();
    assert_eq!(
        d.channels.refs[0],
        ChannelRef::File(base.join("raw/a0x.uds"))
    );
    assert_eq!(
        d.channels.refs[1],
        ChannelRef::Column {
            file: base.join("log.csv"),
            column: ColumnRef::Name("a0y".into())
        }
    );
    assert_eq!(
        d.channels.refs[2],
        ChannelRef::IsoMme {
            test: base.join("T07"),
            code: "11HEADCG00H3ACZ?".into()
        }
    );
    assert_eq!(
        d.channels.refs[3],
        ChannelRef::IsoMme {
            test: base.join("T07/T07.mme"),
            code: "11HEADCG00H3ACX?".into()
        }
    );
    assert_eq!(read(base, &d.to_toml()).unwrap(), d);
}

#[test]
fn read_description_path_resolves_against_the_files_folder() {
    let dir = fixture();
    let sub = dir.path().join("descr");
    fs::create_dir_all(&sub).unwrap();
    let text = BASE
        .replace("\"T07\"", "\"../T07\"")
        .replace("\"package.dat\"", "\"../package.dat\"");
    let path = sub.join("T07.toml");
    fs::write(&path, &text).unwrap();
    let d = read_description_path(&path).unwrap();
    assert_eq!(d.name, "T07");
    assert_eq!(d.base_dir, sub);
    assert_eq!(d.file, path.display().to_string());
    assert_eq!(
        d.package.calibration,
        Calibration::ErrorTerms {
            path: sub.join("../package.dat"),
            model: Model::Exact
        }
    );
    // Defaults of everything optional.
    assert_eq!(d.processing.zero, None);
    assert_eq!(d.processing.cfc, None);
    assert_eq!(d.point, None);
    assert_eq!(d.outputs.csv, None);
    assert_eq!(d.outputs.codes, CodeMap::standard());
    assert_eq!(d.package.frame.matrix[1], [0.0, 1.0, 0.0]);

    // Not there; not UTF-8 (line of the first bad byte).
    let missing = sub.join("none.toml");
    let e = read_description_path(&missing).unwrap_err();
    assert!(matches!(e, DescriptionError::Io { .. }));
    assert!(
        e.to_string()
            .starts_with(&format!("{}: ", missing.display())),
        "{e}"
    );
    let latin1 = sub.join("latin1.toml");
    fs::write(&latin1, b"name = \"a\"\ncomment = \"caf\xe9\"\n").unwrap();
    assert_eq!(
        read_description_path(&latin1).unwrap_err().to_string(),
        format!(
            "{}:2: the file is not UTF-8 text (TOML is UTF-8)",
            latin1.display()
        )
    );
}

/// Each case: the text, and the exact message.
fn cases(dir: &Path) -> Vec<(String, String)> {
    let with = |extra: &str| format!("{BASE}{extra}");
    let replace = |from: &str, to: &str| BASE.replace(from, to);
    let mut bare = String::from("[channels]\n");
    for n in &NINE[..8] {
        bare.push_str(&format!("{n} = \"raw/{n}.txt\"\n"));
    }
    let bare_pkg = "[package]\narms = 1\narms_unit = \"in\"\nerrors = \"package.dat\"\n";
    vec![
        // TOML itself.
        (
            "name = \n".into(),
            "d.toml:1: string values must be quoted, expected literal string".into(),
        ),
        (
            format!("{BASE}arms = 2\n"),
            "d.toml:7: duplicate key".into(),
        ),
        // Unknown keys, at the top, in a table, in a sub-table.
        (
            format!("colour = \"red\"\n{BASE}"),
            "d.toml:1: unknown field `colour`, expected one of `version`, `name`, `comment`, \
             `channels`, `package`, `processing`, `point`, `outputs`, `criteria`"
                .into(),
        ),
        (
            replace("isomme = \"T07\"\n", "isomme = \"T07\"\na0q = \"x\"\n"),
            "d.toml:3: unknown field `a0q`, expected one of `isomme`, `csv`, `unit`, `dt`, \
             `samples`, `novalue`, `delimiter`, `time`, `time_unit`, `skip_lines`, `a0x`, \
             `a0y`, `a0z`, `a1y`, `a1z`, `a2x`, `a2z`, `a3x`, `a3y`"
                .into(),
        ),
        (
            with("[outputs.cfc]\nlinaer = 1000\n"),
            "d.toml:8: unknown field `linaer`, expected one of `linear`, \
             `angular_acceleration`, `angular_velocity`"
                .into(),
        ),
        // Missing tables and keys.
        (
            "[channels]\nisomme = \"T07\"\n".into(),
            "d.toml:1: missing field `package`".into(),
        ),
        (
            replace("arms_unit = \"in\"\n", ""),
            "d.toml:3: missing field `arms_unit`".into(),
        ),
        (
            with("[point]\nat = [0, 0, 1]\n"),
            "d.toml:7: missing field `unit`".into(),
        ),
        (
            format!("{bare}{bare_pkg}"),
            "d.toml:1: channels.a3y is missing: give all nine channels (a0x a0y a0z a1y a1z \
             a2x a2z a3x a3y), or `isomme = TEST` or `csv = FILE` whose defaults name them"
                .into(),
        ),
        (
            replace("errors = \"package.dat\"\n", ""),
            "d.toml:3: package.errors is missing: give the package's error-term file \
             (errors) or its coefficient file (coefficients)"
                .into(),
        ),
        (
            format!("{bare}a3y = \"raw/a3y.txt\"\n{bare_pkg}"),
            "d.toml:2: channels.unit is missing: a0x is an ASCII channel file, which carries \
             no unit (g, m/s**2, in/s**2, ...)"
                .into(),
        ),
        (
            format!("{bare}a3y = \"raw/a3y.txt\"\nunit = \"g\"\n{bare_pkg}"),
            "d.toml:1: channels.dt is missing: no channel carries a time base (ASCII files, \
             CSV without a time column)"
                .into(),
        ),
        (
            "[channels]\ncsv = \"log.csv\"\n[package]\narms = 1\narms_unit = \"in\"\n\
             errors = \"package.dat\"\n"
                .into(),
            "d.toml:1: channels.unit is missing: a0x is a CSV column, which carries no unit \
             (g, m/s**2, in/s**2, ...)"
                .into(),
        ),
        // Wrong types.
        (
            with("[processing]\ncfc = 1000.5\n"),
            "d.toml:8: expected a whole number, found 1000.5".into(),
        ),
        (
            with("[processing]\ncfc = 1e300\n"),
            "d.toml:8: expected a whole number, found 1e300".into(),
        ),
        (
            with("[processing]\ncfc = 100000000000000000000000\n"),
            "d.toml:8: expected a whole number, found 100000000000000000000000, which is too \
             large (at most 9223372036854775807)"
                .into(),
        ),
        (
            replace(
                "isomme = \"T07\"\n",
                "isomme = \"T07\"\nsamples = \"all\"\n",
            ),
            "d.toml:3: expected a whole number, found \"all\"".into(),
        ),
        (
            replace("arms = 1.5", "arms = \"big\""),
            "d.toml:4: package.arms: expected a moment arm > 0 for all three locations, or \
             [rho_1, rho_2, rho_3], found a string"
                .into(),
        ),
        (
            replace("isomme = \"T07\"\n", "isomme = \"T07\"\na0x = 7\n"),
            "d.toml:3: channels.a0x: expected a string (a code with `isomme`, a column with \
             `csv`, else a channel spec) or { spec = \"FILE[:CODE|:NAME|:#K]\" }, found a \
             integer"
                .into(),
        ),
        (
            replace(
                "isomme = \"T07\"\n",
                "isomme = \"T07\"\na0x = { file = \"x\" }\n",
            ),
            "d.toml:3: channels.a0x: expected a string (a code with `isomme`, a column with \
             `csv`, else a channel spec) or { spec = \"FILE[:CODE|:NAME|:#K]\" }, found a \
             table with keys `file`"
                .into(),
        ),
        // Wrong units.
        (
            replace("arms_unit = \"in\"", "arms_unit = \"cm\""),
            "d.toml:5: package.arms_unit: \"cm\" is not allowed here: expected in or mm".into(),
        ),
        (
            format!("{bare}a3y = \"raw/a3y.txt\"\nunit = \"rad/s\"\ndt = 1e-4\n{bare_pkg}"),
            "d.toml:11: channels.unit: \"rad/s (an angular velocity (rad/s))\" is not allowed \
             here: expected a unit of linear acceleration: g, m/s**2, cm/s**2, mm/s**2, \
             ft/s**2 or in/s**2"
                .into(),
        ),
        (
            format!("{bare}a3y = \"raw/a3y.txt\"\nunit = \"furlong/s2\"\ndt = 1e-4\n{bare_pkg}"),
            "d.toml:11: channels.unit: \"furlong/s2\" is not allowed here: expected a unit of \
             linear acceleration: g, m/s**2, cm/s**2, mm/s**2, ft/s**2 or in/s**2"
                .into(),
        ),
        (
            "[channels]\ncsv = \"log.csv\"\nunit = \"g\"\ntime_unit = \"g\"\n[package]\n\
             arms = 1\narms_unit = \"in\"\nerrors = \"package.dat\"\n"
                .into(),
            "d.toml:4: channels.time_unit: \"g\" is not allowed here: expected a unit of \
             time: s, ms or us"
                .into(),
        ),
        (
            with("[point]\nat = [0, 0, 1]\nunit = \"inch\"\n"),
            "d.toml:9: point.unit: \"inch\" is not allowed here: expected in or mm".into(),
        ),
        // Values out of range or malformed.
        (
            replace("arms = 1.5", "arms = [1.2, 0, 2.4]"),
            "d.toml:4: package.arms: expected a moment arm > 0 for all three locations, or \
             [rho_1, rho_2, rho_3], found 0.0"
                .into(),
        ),
        (
            replace("arms = 1.5", "arms = [1.2, 2.4]"),
            "d.toml:4: package.arms: expected a moment arm > 0 for all three locations, or \
             [rho_1, rho_2, rho_3], found 2 numbers"
                .into(),
        ),
        (
            with("[processing]\nzero = [-0.005, -0.02]\n"),
            "d.toml:8: processing.zero: expected [T0, T1] in s, finite, T0 < T1, found \
             [-0.005, -0.02]"
                .into(),
        ),
        (
            with("[processing]\nomega0 = [1, 2]\n"),
            "d.toml:8: processing.omega0: expected [WX, WY, WZ] in rad/s, finite, found [1.0, 2.0]"
                .into(),
        ),
        (
            with("[processing]\nomega0 = [1, nan, 2]\n"),
            "d.toml:8: processing.omega0: expected [WX, WY, WZ] in rad/s, finite, found \
             [1.0, NaN, 2.0]"
                .into(),
        ),
        (
            with("[processing]\ncfc = 0\n"),
            "d.toml:8: processing.cfc: expected a channel frequency class > 0 (1000, 600, \
             180, 60, ...), found \"0\""
                .into(),
        ),
        (
            with("[processing]\nmethod = \"rk45\"\n"),
            "d.toml:8: processing.method: expected rk4, euler or rk4-frozen, found \"rk45\"".into(),
        ),
        (
            replace("isomme = \"T07\"\n", "isomme = \"T07\"\ndt = -1e-4\n"),
            "d.toml:3: channels.dt: expected a finite sample interval > 0 (s), found -0.0001"
                .into(),
        ),
        (
            replace("isomme = \"T07\"\n", "isomme = \"T07\"\na0x = \"11HEAD\"\n"),
            "d.toml:3: channels.a0x: expected a 16-character channel code, found \"11HEAD\" \
             (6 characters)"
                .into(),
        ),
        (
            replace(
                "isomme = \"T07\"\n",
                "isomme = \"T07\"\nnovalue = \"zero\"\n",
            ),
            "d.toml:3: channels.novalue: expected refuse, linear or hold, found \"zero\"".into(),
        ),
        (
            format!("name = \"a/b\"\n{BASE}"),
            "d.toml:1: name: expected a plain test name (it names the output ISO-MME test and \
             the summary's row: no `/`, `\\` or `:`, no control characters, no blanks at either \
             end, at most 100 bytes), found \"a/b\""
                .into(),
        ),
        (
            format!("name = \"a\\nb\"\n{BASE}"),
            "d.toml:1: name: expected a plain test name (it names the output ISO-MME test and \
             the summary's row: no `/`, `\\` or `:`, no control characters, no blanks at either \
             end, at most 100 bytes), found \"a\\nb\""
                .into(),
        ),
        (
            format!("name = \" T01\"\n{BASE}"),
            "d.toml:1: name: expected a plain test name (it names the output ISO-MME test and \
             the summary's row: no `/`, `\\` or `:`, no control characters, no blanks at either \
             end, at most 100 bytes), found \" T01\""
                .into(),
        ),
        (
            format!("name = \"{}\"\n{BASE}", "x".repeat(101)),
            format!(
                "d.toml:1: name: expected a plain test name (it names the output ISO-MME test and \
             the summary's row: no `/`, `\\` or `:`, no control characters, no blanks at either \
             end, at most 100 bytes), found \"{}...\"",
                "x".repeat(40)
            ),
        ),
        // One channel for two accelerometers (a0x's standard code).
        (
            replace(
                "isomme = \"T07\"\n",
                "isomme = \"T07\"\na0y = \"11HEADCG00H3ACX?\"\n",
            ),
            "d.toml:3: channels.a0y names the same channel as channels.a0x: each of the nine \
             accelerometers is a channel of its own"
                .into(),
        ),
        (
            replace("isomme = \"T07\"\n", "isomme = \"T07\"\ndt = 0.5\n"),
            "d.toml:3: channels.dt has no effect here: every channel states its own time base \
             (ISO-MME, UDS-1992)"
                .into(),
        ),
        (
            replace(
                "isomme = \"T07\"\n",
                "isomme = \"T07\"\na0x = { spec = \"raw/fifo\" }\n",
            ),
            "d.toml:3: channels.a0x: expected a channel spec naming a regular file (not a \
             folder, a FIFO or a device), found \"raw/fifo\""
                .into(),
        ),
        (
            format!("version = 2\n{BASE}"),
            "d.toml:1: version: this reader knows version 1, found 2".into(),
        ),
        (
            replace("package.dat", "raw"),
            "d.toml:6: package.errors: expected a regular file (not a folder, a FIFO or a \
             device), found \"raw\""
                .into(),
        ),
        (
            replace("package.dat", "raw/fifo"),
            "d.toml:6: package.errors: expected a regular file (not a folder, a FIFO or a \
             device), found \"raw/fifo\""
                .into(),
        ),
        (
            replace("package.dat", "package.dta"),
            format!(
                "d.toml:6: package.errors: no such file {}",
                dir.join("package.dta").display()
            ),
        ),
        (
            replace("\"T07\"", "\"T08\""),
            format!(
                "d.toml:2: channels.isomme: no such ISO-MME test {}",
                dir.join("T08").display()
            ),
        ),
        (
            replace("\"T07\"", "\"package.dat\""),
            "d.toml:2: channels.isomme: expected an ISO-MME test: its folder, its .mme or \
             .chn file, or a .zip, found \"package.dat\""
                .into(),
        ),
        (
            format!("{bare}a3y = \"raw/a3z.txt\"\nunit = \"g\"\ndt = 1e-4\n{bare_pkg}"),
            format!(
                "d.toml:10: channels.a3y: \"raw/a3z.txt\" names no channel: no such file {}, \
                 and no TEST:CODE or FILE:NAME with an existing test or file",
                dir.join("raw/a3z.txt").display()
            ),
        ),
        (
            format!("{bare}a3y = \"T07\"\nunit = \"g\"\ndt = 1e-4\n{bare_pkg}"),
            "d.toml:10: channels.a3y: \"T07\" names an ISO-MME test, not one channel: add :CODE \
             (a 16-character channel code) or give the channel file (Channel/TEST.001)"
                .into(),
        ),
        // Frames.
        (
            with("frame = \"x=y,y=x,z=z\"\n"),
            "d.toml:7: package.frame: the mapping has determinant -1.0: a mirror, not a \
             rotation (both frames are right-handed)"
                .into(),
        ),
        (
            with("frame = [[1, 0, 0], [0, 1, 0], [0, 0.1, 1]]\n"),
            "d.toml:7: package.frame: the matrix is not orthonormal: R R^T differs from I by \
             1e-1 (more than 1e-6)"
                .into(),
        ),
        (
            with("frame = \"x=-y,y=x\"\n"),
            "d.toml:7: package.frame: expected three assignments like `x=-y,y=x,z=z`, found \
             \"x=-y,y=x\""
                .into(),
        ),
        (
            with("frame = 3\n"),
            "d.toml:7: package.frame: expected a string (`x=-y,y=x,z=z`) or a 3x3 array, \
             found a integer"
                .into(),
        ),
        // Keys that exclude each other, and keys without effect.
        (
            replace(
                "isomme = \"T07\"\n",
                "isomme = \"T07\"\ncsv = \"log.csv\"\n",
            ),
            "d.toml:3: channels.isomme and channels.csv exclude each other: give one".into(),
        ),
        (
            with("coefficients = \"package.coef\"\n"),
            "d.toml:7: package.errors and package.coefficients exclude each other: give one".into(),
        ),
        (
            replace("isomme = \"T07\"\n", "isomme = \"T07\"\nunit = \"g\"\n"),
            "d.toml:3: channels.unit has no effect here: every channel carries its own unit \
             (ISO-MME, UDS-1992)"
                .into(),
        ),
        (
            replace(
                "isomme = \"T07\"\n",
                "isomme = \"T07\"\ndelimiter = \";\"\n",
            ),
            "d.toml:3: channels.delimiter has no effect here: no channel is a CSV column".into(),
        ),
        (
            replace(
                "errors = \"package.dat\"",
                "coefficients = \"package.coef\"\nmodel = \"exact\"",
            ),
            "d.toml:7: package.model has no effect here: the coefficients are given; model \
             turns error terms into coefficients"
                .into(),
        ),
        (
            with("[processing]\nstandard = \"iso6487\"\n"),
            "d.toml:8: processing.standard has no effect here: no CFC is applied \
             (processing.cfc, outputs.cfc)"
                .into(),
        ),
        (
            with("[outputs]\ncsv = \"o.csv\"\n[outputs.codes]\nrx = \"11HEADCG00H3ACXA\"\n"),
            "d.toml:9: outputs.codes has no effect here: no ISO-MME output (outputs.isomme) to \
             name channels in"
                .into(),
        ),
        (
            with("[outputs]\ncsv = \"o\"\nisomme = \"o\"\n"),
            "d.toml:9: outputs.csv and outputs.isomme (the same path) exclude each other: give \
             one"
            .into(),
        ),
        (
            with("[outputs]\nisomme = \"o\"\n[outputs.codes]\nwx = \"11HEAD??00H3AVX?\"\n"),
            "d.toml:10: outputs.codes.wx: expected letters and digits in a channel code, found \
             '?' at position 7 of \"11HEAD??00H3AVX0\" (an output's code is written whole: `?` \
             may stand only for the filter letter, which the output's CFC fills in)"
                .into(),
        ),
        (
            with("[criteria]\nbric_set = \"max\"\n"),
            "d.toml:8: criteria.bric_set: expected average, csdm or mps, found \"max\"".into(),
        ),
    ]
}

#[test]
fn every_error_names_the_file_and_line() {
    let dir = fixture();
    let mut failures = Vec::new();
    for (text, want) in cases(dir.path()) {
        let got = match read(dir.path(), &text) {
            Ok(_) => "(read without error)".to_string(),
            Err(e) => {
                // The line is also available structurally.
                let line = e.line().unwrap();
                assert!(e.to_string().starts_with(&format!("d.toml:{line}: ")));
                assert!(e.kind().is_some());
                e.to_string()
            }
        };
        if got != want {
            failures.push(format!(
                "--- text:\n{text}--- want: {want}\n--- got:  {got}\n"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_relative_base_dir_keeps_paths_relative() {
    // The paths of a description read against "." stay relative, as a user
    // wrote them.
    let dir = fixture();
    let rel: PathBuf = ["."].iter().collect();
    let text = BASE.replace(
        "\"T07\"",
        &format!("{:?}", dir.path().join("T07").display().to_string()),
    );
    let text = text.replace(
        "\"package.dat\"",
        &format!("{:?}", dir.path().join("package.dat").display().to_string()),
    );
    let d = read_description(&text, "x.toml", &rel).unwrap();
    // Absolute paths are kept as they are.
    assert_eq!(
        d.package.calibration,
        Calibration::ErrorTerms {
            path: dir.path().join("package.dat"),
            model: Model::Exact
        }
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Random text: an error or a description, never a panic.
    #[test]
    fn random_text_never_panics(text in "\\PC{0,400}") {
        let dir = fixture();
        let _result = read(dir.path(), &text);
    }

    /// The full example with random bytes changed, inserted or removed:
    /// closer to valid text, so the checks after parsing run too.
    #[test]
    fn mangled_examples_never_panic(
        edits in prop::collection::vec((0usize..2000, any::<u8>(), 0u8..3), 1..6)
    ) {
        let dir = fixture();
        let mut bytes = FULL.as_bytes().to_vec();
        for (at, b, op) in edits {
            let i = at % (bytes.len() + 1);
            match op {
                0 if i < bytes.len() => bytes[i] = b,
                1 => bytes.insert(i, b),
                _ if i < bytes.len() => { bytes.remove(i); }
                _ => {}
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        if let Err(e) = read(dir.path(), &text) {
            // Every error that is not I/O has a line within the text.
            let lines = text.lines().count().max(1) as u64;
            prop_assert!(e.line().is_some_and(|l| l >= 1 && l <= lines + 1), "{}", e);
        }
    }
}
