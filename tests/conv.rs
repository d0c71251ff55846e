//! conv, run as a built binary on naplab and napfld runs: each extracted
//! column is exactly the trace's column (bit-identical f64), whatever the
//! layout, however the parameter is named.

use crate::common::{parse_csv, test6_lab, Dir};

const NAMES: [&str; 16] = [
    "time", "wx", "wy", "wz", "rx", "ry", "rz", "wdotx", "wdoty", "wdotz", "qdotx", "qdoty",
    "qdotz", "gdotx", "gdoty", "gdotz",
];

/// Column `c` of the parsed trace, as bits.
fn column_bits(rows: &[Vec<f64>], c: usize) -> Vec<u64> {
    rows.iter().map(|r| r[c].to_bits()).collect()
}

/// Runs conv in `dir` and returns its CSV parsed, after checking the header.
fn conv(dir: &Dir, args: &[&str], header: &str) -> Vec<Vec<f64>> {
    let r = dir.run("conv", args);
    r.quiet_ok();
    assert_eq!(r.out().lines().next(), Some(header));
    parse_csv(r.out()).1
}

#[test]
fn every_column_of_a_csv_trace_comes_out_bit_identical() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    let (names, lab) = parse_csv(&dir.read("lab.csv"));
    assert_eq!(names, NAMES);
    assert_eq!(lab.len(), 101);
    for (c, name) in NAMES.iter().enumerate().skip(1) {
        let got = conv(&dir, &["--param", name, "lab.csv"], &format!("time,{name}"));
        assert_eq!(
            column_bits(&got, 0),
            column_bits(&lab, 0),
            "time for {name}"
        );
        assert_eq!(column_bits(&got, 1), column_bits(&lab, c), "{name}");
    }
}

#[test]
fn the_report_layout_gives_the_same_columns_as_csv() {
    let dir = Dir::new();
    test6_lab(&dir, true);
    assert!(dir.read("lab.rep").starts_with(" STIME DTIME FTIME R\n"));
    let (_, lab) = parse_csv(&dir.read("lab.csv"));
    for (c, name) in NAMES.iter().enumerate().skip(1) {
        let got = conv(&dir, &["--param", name, "lab.rep"], &format!("time,{name}"));
        assert_eq!(column_bits(&got, 0), column_bits(&lab, 0));
        assert_eq!(column_bits(&got, 1), column_bits(&lab, c), "{name}");
    }
}

#[test]
fn names_in_any_case_and_conv_menu_indices_pick_the_same_column() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    for (c, name) in NAMES.iter().enumerate().skip(1) {
        let index = (c + 1).to_string();
        let upper = name.to_ascii_uppercase();
        let mixed: String = name
            .chars()
            .enumerate()
            .map(|(i, ch)| {
                if i % 2 == 0 {
                    ch.to_ascii_uppercase()
                } else {
                    ch
                }
            })
            .collect();
        let header = format!("time,{name}");
        let want = dir.run("conv", &["--param", name, "lab.csv"]);
        for alias in [index.as_str(), upper.as_str(), mixed.as_str()] {
            let got = dir.run("conv", &["-p", alias, "lab.csv"]);
            got.quiet_ok();
            assert_eq!(got.out(), want.out(), "{alias} vs {name}");
            assert!(got.out().starts_with(&format!("{header}\n")));
        }
    }
}

#[test]
fn several_params_give_their_columns_in_the_order_asked() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    let (_, lab) = parse_csv(&dir.read("lab.csv"));
    let got = conv(
        &dir,
        &["-p", "16", "--param", "wx", "-p", "QDOTY", "lab.csv"],
        "time,gdotz,wx,qdoty",
    );
    assert_eq!(column_bits(&got, 0), column_bits(&lab, 0));
    assert_eq!(column_bits(&got, 1), column_bits(&lab, 15));
    assert_eq!(column_bits(&got, 2), column_bits(&lab, 1));
    assert_eq!(column_bits(&got, 3), column_bits(&lab, 11));
}

#[test]
fn napfld_output_converts_too() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    dir.run("creatmat", &["E.DAT", "-o", "E.coef"]).quiet_ok();
    dir.run(
        "napfld",
        &["--coef", "E.coef", "--input", "lab.csv", "-o", "fld.csv"],
    )
    .quiet_ok();
    let (_, fld) = parse_csv(&dir.read("fld.csv"));
    let got = conv(
        &dir,
        &["-p", "rz", "-p", "wdoty", "fld.csv"],
        "time,rz,wdoty",
    );
    assert_eq!(column_bits(&got, 1), column_bits(&fld, 6));
    assert_eq!(column_bits(&got, 2), column_bits(&fld, 8));
}

#[test]
fn stdin_by_default_or_dash_and_o_writes_only_the_file() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    let lab = dir.read("lab.csv");
    let file = dir.run("conv", &["-p", "gdotx", "lab.csv"]);
    let no_arg = dir.run_stdin("conv", &["-p", "gdotx"], Some(lab.as_bytes()));
    let dash = dir.run_stdin("conv", &["-p", "gdotx", "-"], Some(lab.as_bytes()));
    no_arg.quiet_ok();
    dash.quiet_ok();
    assert_eq!(no_arg.out(), file.out());
    assert_eq!(dash.out(), file.out());
    let o = dir.run("conv", &["-p", "gdotx", "lab.csv", "-o", "g.csv"]);
    o.quiet_ok();
    assert!(o.stdout.is_empty());
    assert_eq!(dir.read("g.csv"), file.out());
}

#[test]
fn an_unknown_name_lists_the_valid_ones() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    let r = dir.run("conv", &["--param", "rdotx", "lab.csv"]);
    r.usage("rdotx");
    for entry in ["2 WX", "5 RX", "11 QDOTX", "16 GDOTZ"] {
        assert!(r.stderr.contains(entry), "{entry} missing:\n{}", r.stderr);
    }
    dir.run("conv", &["--param", "17", "lab.csv"]).usage("17");
    dir.run("conv", &["--param", "0", "lab.csv"]).usage("'0'");
    // Time is always written; asking for it is a mistake worth a word.
    dir.run("conv", &["--param", "1", "lab.csv"])
        .usage("always the first column");
    dir.run("conv", &["--param", "TIME", "lab.csv"])
        .usage("always the first column");
    dir.run("conv", &["lab.csv"]).usage("--param");
}
