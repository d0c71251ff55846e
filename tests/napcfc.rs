//! napcfc through the built binary: every kind of file it filters, written
//! back in its own format, against the SAE J211-1 Appendix C filter written
//! out in this file; the zero offset and the end treatments; bad input.

use crate::common;
use crate::common::{erterm, parse_csv, uds_channel, Dir};
use nap_io::uds::{read_uds, NumForm};
use std::f64::consts::{PI, SQRT_2};

/// SAE J211-1 design frequency factor (Appendix C: wd = 2 pi CFC 2.0775).
const J211: f64 = 2.0775;
/// ISO 6487's: 1.25 x 5/3.
const ISO: f64 = 1.25 * 5.0 / 3.0;
/// Relative agreement with the filter written out here: the same formulas
/// in another order of operations differ by a few ulps per step, and the
/// recursion's gain keeps them near the rounding of the largest value.
const AGREE: f64 = 1e-12;

/// How the reference starts its passes.
#[derive(Clone, Copy, PartialEq)]
enum Ends {
    Reflect,
    Steady,
    Zero,
}

/// SAE J211-1 Appendix C, from the standard's text: the two-pole section
/// `y = a0 x + a1 x1 + a2 x2 + b1 y1 + b2 y2` with its coefficients from
/// wd = 2 pi CFC factor and wa = tan(wd T / 2), run forward then backward.
/// `Reflect` pads each end by odd reflection (`2 x0 - x[k]`) over max(10 ms,
/// 100 samples), at most n - 1, and starts each pass from steady state at
/// its first sample (docs/CRITERIA.md "End treatment"); `Steady` pads
/// nothing; `Zero` pads nothing and starts from rest.
fn reference(x: &[f64], dt: f64, cfc: f64, factor: f64, ends: Ends) -> Vec<f64> {
    let wd = 2.0 * PI * cfc * factor;
    let wa = (wd * dt / 2.0).tan();
    let den = 1.0 + SQRT_2 * wa + wa * wa;
    let a0 = wa * wa / den;
    let (a1, a2) = (2.0 * a0, a0);
    let b1 = -2.0 * (wa * wa - 1.0) / den;
    let b2 = (-1.0 + SQRT_2 * wa - wa * wa) / den;
    let n = x.len();
    let p = if ends == Ends::Reflect {
        ((0.010 / dt).round() as usize).max(100).min(n - 1)
    } else {
        0
    };
    let mut v: Vec<f64> = (1..=p).rev().map(|k| 2.0 * x[0] - x[k]).collect();
    v.extend_from_slice(x);
    v.extend((1..=p).map(|k| 2.0 * x[n - 1] - x[n - 1 - k]));
    let pass = |v: &mut Vec<f64>| {
        let h = if ends == Ends::Zero { 0.0 } else { v[0] };
        let (mut x1, mut x2, mut y1, mut y2) = (h, h, h, h);
        for s in v.iter_mut() {
            let y = a0 * *s + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2;
            x2 = x1;
            x1 = *s;
            y2 = y1;
            y1 = y;
            *s = y;
        }
    };
    pass(&mut v);
    v.reverse();
    pass(&mut v);
    v.reverse();
    v[p..p + n].to_vec()
}

/// Asserts `got` agrees with `want` to [`AGREE`] of the largest |want|.
#[track_caller]
fn assert_agrees(got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= AGREE * scale,
            "sample {i}: {g} vs {w} (scale {scale})"
        );
    }
}

/// The record's interval as the filter takes it: the mean step.
fn mean_step(t: &[f64]) -> f64 {
    (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64
}

/// A naplab run of ERTERM009 at 10 kHz over 50 ms: a linear half-sine with
/// a 2 kHz ripple on x, an angular half-sine about y.
fn lab(d: &Dir, format: &str, out: &str) {
    d.write("E.DAT", std::fs::read(erterm("ERTERM009.DAT")).unwrap());
    d.run(
        "naplab",
        &[
            "--errors",
            "E.DAT",
            "--acc-x",
            "halfsine:80,0.01",
            "--acc-y",
            "sine:3,2000",
            "--wdot-y",
            "halfsine:6000,0.012",
            "--dt",
            "0.0001",
            "--end",
            "0.05",
            "--format",
            format,
            "-o",
            out,
        ],
    )
    .quiet_ok();
}

/// Column `c` of csv rows.
fn col(rows: &[Vec<f64>], c: usize) -> Vec<f64> {
    rows.iter().map(|r| r[c]).collect()
}

#[test]
fn a_trace_keeps_everything_but_the_filtered_columns() {
    let d = Dir::new();
    lab(&d, "csv", "lab.csv");
    d.run(
        "napcfc",
        &[
            "--cfc", "180", "--param", "qdoty", "--param", "GDOTY", "lab.csv", "-o", "f.csv",
        ],
    )
    .quiet_ok();
    let (src, out) = (d.read("lab.csv"), d.read("f.csv"));
    let (names, rows) = parse_csv(&src);
    let (names2, frows) = parse_csv(&out);
    assert_eq!(names, names2);
    let (qy, gy) = (11, 14);
    // Every other field is the input's text, byte for byte.
    for (a, b) in src.lines().zip(out.lines()).skip(1) {
        let (fa, fb): (Vec<&str>, Vec<&str>) = (a.split(',').collect(), b.split(',').collect());
        for c in (0..16).filter(|c| *c != qy && *c != gy) {
            assert_eq!(fa[c], fb[c]);
        }
    }
    let dt = mean_step(&col(&rows, 0));
    for c in [qy, gy] {
        assert_agrees(
            &col(&frows, c),
            &reference(&col(&rows, c), dt, 180.0, J211, Ends::Reflect),
        );
    }
    // The report layout: its header block unchanged, the same numbers.
    lab(&d, "report", "lab.rep");
    d.run(
        "napcfc",
        &[
            "--cfc", "180", "--param", "qdoty", "--param", "gdoty", "lab.rep", "-o", "f.rep",
        ],
    )
    .quiet_ok();
    let (src, out) = (d.read("lab.rep"), d.read("f.rep"));
    let (ls, lo): (Vec<&str>, Vec<&str>) = (src.lines().collect(), out.lines().collect());
    assert_eq!(ls.len(), lo.len());
    assert_eq!(ls[..16], lo[..16]);
    let num = |l: &str| -> Vec<f64> { l.split_whitespace().map(|x| x.parse().unwrap()).collect() };
    for (i, row) in frows.iter().enumerate() {
        // Line 4 of each sample: QDOTX QDOTY QDOTZ GDOTX GDOTY GDOTZ.
        assert_eq!(num(lo[16 + 4 * i + 3]), row[10..16].to_vec());
        assert_eq!(lo[16 + 4 * i + 2], ls[16 + 4 * i + 2]);
    }
}

#[test]
fn every_value_column_by_default_and_iso_6487_on_request() {
    let d = Dir::new();
    lab(&d, "csv", "lab.csv");
    d.run("napcfc", &["--cfc", "60", "lab.csv", "-o", "j.csv"])
        .quiet_ok();
    d.run(
        "napcfc",
        &[
            "--cfc",
            "60",
            "--standard",
            "iso6487",
            "lab.csv",
            "-o",
            "i.csv",
        ],
    )
    .quiet_ok();
    let rows = parse_csv(&d.read("lab.csv")).1;
    let (j, i) = (parse_csv(&d.read("j.csv")).1, parse_csv(&d.read("i.csv")).1);
    let dt = mean_step(&col(&rows, 0));
    assert_eq!(col(&j, 0), col(&rows, 0));
    for c in 1..16 {
        let x = col(&rows, c);
        assert_agrees(&col(&j, c), &reference(&x, dt, 60.0, J211, Ends::Reflect));
        assert_agrees(&col(&i, c), &reference(&x, dt, 60.0, ISO, Ends::Reflect));
    }
    // The two differ (ISO's design frequency is 0.28 % higher).
    assert_ne!(col(&j, 4), col(&i, 4));
}

#[test]
fn a_7_column_file_keeps_its_separators_and_comments() {
    let d = Dir::new();
    let mut text = String::from("# t ax ay az wdotx wdoty wdotz\n");
    let (dt, n) = (1e-4, 400);
    let ax = |t: f64| 1000.0 * (2.0 * PI * 120.0 * t).sin() + 300.0 * (2.0 * PI * 3000.0 * t).sin();
    let wz = |t: f64| 5000.0 * (-t / 0.01).exp();
    for k in 0..n {
        let t = k as f64 * dt;
        if k == 200 {
            text.push_str("* halfway\n");
        }
        text.push_str(&format!("{t:?}, {:?}, 2, 3, 4, 5, {:?}\n", ax(t), wz(t)));
    }
    d.write("exp.dat", &text);
    d.run(
        "napcfc",
        &[
            "--cfc", "600", "--param", "ax", "--param", "wdotz", "exp.dat", "-o", "f.dat",
        ],
    )
    .quiet_ok();
    let out = d.read("f.dat");
    let (ls, lo): (Vec<&str>, Vec<&str>) = (text.lines().collect(), out.lines().collect());
    assert_eq!(ls.len(), lo.len());
    let (mut xa, mut xw, mut ga, mut gw) = (vec![], vec![], vec![], vec![]);
    for (a, b) in ls.iter().zip(&lo) {
        if a.starts_with(['#', '*']) {
            assert_eq!(a, b);
            continue;
        }
        let (fa, fb): (Vec<&str>, Vec<&str>) = (a.split(", ").collect(), b.split(", ").collect());
        assert_eq!((fa[0], &fa[2..6]), (fb[0], &fb[2..6]));
        xa.push(fa[1].parse::<f64>().unwrap());
        xw.push(fa[6].parse::<f64>().unwrap());
        ga.push(fb[1].parse::<f64>().unwrap());
        gw.push(fb[6].parse::<f64>().unwrap());
    }
    let times: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let dt = mean_step(&times);
    assert_agrees(&ga, &reference(&xa, dt, 600.0, J211, Ends::Reflect));
    assert_agrees(&gw, &reference(&xw, dt, 600.0, J211, Ends::Reflect));
}

#[test]
fn channel_files_ascii_and_uds() {
    let d = Dir::new();
    let (dt, n) = (1e-4, 300);
    let x: Vec<f64> = (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            40.0 * (2.0 * PI * 90.0 * t).sin() + 5.0 * (2.0 * PI * 2500.0 * t).cos()
        })
        .collect();
    // Three numbers a line in aligned columns, after a comment.
    let mut text = String::from("# uds2ascii\n");
    for c in x.chunks(3) {
        text.push_str(&c.iter().map(|v| format!("{v:>28.17e}")).collect::<String>());
        text.push('\n');
    }
    d.write("ch.txt", &text);
    d.run(
        "napcfc",
        &["--cfc", "180", "--dt", "0.0001", "ch.txt", "-o", "f.txt"],
    )
    .quiet_ok();
    let out = d.read("f.txt");
    assert!(out.starts_with("# uds2ascii\n"));
    let got: Vec<f64> = common::parse_rows(&out).concat();
    // The ASCII channel's times are 0, 0.0001, ... (the decimal rule).
    let times: Vec<f64> = (0..n).map(|k| (k as f64) / 10_000.0).collect();
    let want = reference(&x, mean_step(&times), 180.0, J211, Ends::Reflect);
    assert_agrees(&got, &want);
    // Aligned columns stay aligned: every line as long as before.
    for (a, b) in text.lines().zip(out.lines()).skip(1) {
        assert_eq!(a.len(), b.len(), "{a:?} -> {b:?}");
    }

    // UDS-1992: the values rounded to single precision, the headers kept.
    for form in [NumForm::Ieee, NumForm::Vax, NumForm::Sun] {
        let bytes = uds_channel(&x, -5, 1e-4, "G'S", form);
        d.write("ch.uds", &bytes);
        d.run("napcfc", &["--cfc", "180", "ch.uds", "-o", "f.uds"])
            .quiet_ok();
        let out = std::fs::read(d.join("f.uds")).unwrap();
        assert_eq!(out.len(), bytes.len());
        // Header and curve header records, byte for byte.
        assert_eq!(out[..1024], bytes[..1024]);
        let (a, b) = (read_uds(&bytes, "a").unwrap(), read_uds(&out, "b").unwrap());
        // The channel's stated time base: (NFP + k) DEL, DEL = 1e-4 as f32.
        let del = f64::from(1e-4f32);
        let times: Vec<f64> = (0..n).map(|k| (k as f64 - 5.0) * del).collect();
        let want = reference(&a.y, mean_step(&times), 180.0, J211, Ends::Reflect);
        // Each value is the filtered one rounded to single precision: within
        // half an f32 ulp (2^-24 relative) of the filter written out here,
        // plus the agreement of the two filters.
        let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (g, w) in b.y.iter().zip(&want) {
            assert!(
                (g - w).abs() <= w.abs() * 2f64.powi(-24) + AGREE * scale,
                "{g} vs {w}"
            );
        }
    }
}

#[test]
fn zero_offset_then_filter_and_the_end_treatments() {
    let d = Dir::new();
    let (dt, n) = (1e-4, 500);
    // A 7.5 g offset, then a half-sine from 20 ms.
    let x: Vec<f64> = (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            let p = if (0.02..=0.03).contains(&t) {
                60.0 * (PI * (t - 0.02) / 0.01).sin()
            } else {
                0.0
            };
            7.5 + p + 0.01 * (k % 7) as f64
        })
        .collect();
    let text: String = x.iter().map(|v| format!("{v:?}\n")).collect();
    d.write("ch.txt", &text);
    let times: Vec<f64> = (0..n).map(|k| (k as f64) / 10_000.0).collect();
    let step = mean_step(&times);
    d.run(
        "napcfc",
        &[
            "--cfc", "1000", "--dt", "0.0001", "--zero", "0,0.015", "ch.txt", "-o", "z.txt",
        ],
    )
    .quiet_ok();
    // The mean of the samples at 0 .. 15 ms (151 of them), by hand.
    let mean = x[..=150].iter().sum::<f64>() / 151.0;
    let zeroed: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let got: Vec<f64> = common::parse_rows(&d.read("z.txt")).concat();
    assert_agrees(&got, &reference(&zeroed, step, 1000.0, J211, Ends::Reflect));
    for (ends, e) in [
        ("steady", Ends::Steady),
        ("zero", Ends::Zero),
        ("reflect", Ends::Reflect),
    ] {
        d.run(
            "napcfc",
            &[
                "--cfc", "1000", "--dt", "0.0001", "--ends", ends, "ch.txt", "-o", "e.txt",
            ],
        )
        .quiet_ok();
        let got: Vec<f64> = common::parse_rows(&d.read("e.txt")).concat();
        assert_agrees(&got, &reference(&x, step, 1000.0, J211, e));
    }
}

#[test]
fn stdin_to_stdout() {
    let d = Dir::new();
    let text: String = (0..200)
        .map(|k| format!("{}\n", (k as f64 * 0.1).sin()))
        .collect();
    let r = d.run_stdin(
        "napcfc",
        &["--cfc", "60", "--dt", "0.001", "-"],
        Some(text.as_bytes()),
    );
    r.quiet_ok();
    d.write("ch.txt", &text);
    d.run(
        "napcfc",
        &["--cfc", "60", "--dt", "0.001", "ch.txt", "-o", "f.txt"],
    )
    .quiet_ok();
    assert_eq!(r.out(), d.read("f.txt"));
}

/// A bad run: exit 1, one line on stderr starting `napcfc: message`,
/// nothing on stdout, no file left in the directory but the inputs, the
/// inputs unchanged.
#[track_caller]
fn refused(d: &Dir, args: &[&str], message: &str) {
    let before: Vec<(String, Vec<u8>)> = d
        .listing()
        .into_iter()
        .map(|n| {
            let b = std::fs::read(d.join(&n)).unwrap_or_default();
            (n, b)
        })
        .collect();
    let mut a = args.to_vec();
    a.extend(["-o", "out.txt"]);
    let r = d.run("napcfc", &a);
    r.fails("napcfc", message);
    assert!(r.stdout.is_empty());
    let after: Vec<(String, Vec<u8>)> = d
        .listing()
        .into_iter()
        .map(|n| {
            let b = std::fs::read(d.join(&n)).unwrap_or_default();
            (n, b)
        })
        .collect();
    assert_eq!(before, after, "the directory changed");
}

#[test]
fn bad_input_is_refused_with_its_file_and_line() {
    let d = Dir::new();
    d.write("E.DAT", std::fs::read(erterm("ERTERM009.DAT")).unwrap());
    d.run(
        "naplab",
        &[
            "--errors",
            "E.DAT",
            "--acc-x",
            "halfsine:80,0.01",
            "-o",
            "slow.csv",
        ],
    )
    .quiet_ok();
    d.write("nan.txt", "1\n2\n# c\nNaN\n");
    d.write("one.txt", "# one\n5\n");
    let mut rows: Vec<String> = d.read("slow.csv").lines().map(String::from).collect();
    // Sample 30 (line 32) half a step late.
    rows[31] = rows[31].replacen("0.03,", "0.0305,", 1);
    d.write("gap.csv", rows.join("\n") + "\n");
    refused(
        &d,
        &["--cfc", "60", "--dt", "0.001", "nan.txt"],
        "nan.txt:4: field 1: expected a finite number, found \"NaN\"",
    );
    refused(
        &d,
        &["--cfc", "60", "--dt", "0.001", "one.txt"],
        "one.txt:2: 1 time stamp(s): a sampled record needs at least two",
    );
    refused(
        &d,
        &["--cfc", "60", "gap.csv"],
        "gap.csv:32: the time step 0.00149",
    );
    refused(
        &d,
        &["--cfc", "1000", "slow.csv"],
        "slow.csv:3: a sample rate of 1000 Hz is too low for CFC 1000: SAE J211-1 asks for at \
         least 10000 Hz (10 x CFC)",
    );
    refused(
        &d,
        &["--cfc", "60", "--zero", "0.05,0.2", "slow.csv"],
        "slow.csv:102: the zero-offset window 0.05 .. 0.2 s ends after the record's last sample, \
         at 0.1 s",
    );
    refused(
        &d,
        &[
            "--cfc", "60", "--param", "rx", "--param", "speed", "slow.csv",
        ],
        "slow.csv is a trace (csv layout), whose value columns are wx, wy, wz, rx, ry, rz, wdotx, \
         wdoty, wdotz, qdotx, qdoty, qdotz, gdotx, gdoty, gdotz: it has no column `speed`",
    );
    refused(
        &d,
        &["--cfc", "60", "one.txt"],
        "one.txt: an ASCII channel states no sample interval; give --dt",
    );
    refused(
        &d,
        &["--cfc", "60", "--dt", "0.001", "slow.csv"],
        "slow.csv states its own times (its time column); a sample interval is given only for an \
         ASCII channel; leave out --dt",
    );
    refused(
        &d,
        &["--cfc", "60", "E.DAT"],
        "E.DAT is an error-term file: a CFC filters channel files, 7-column experimental files \
         and traces",
    );
    refused(
        &d,
        &["--cfc", "60", "missing.csv"],
        "cannot read missing.csv: ",
    );
    // Usage: no class, a class of 0, a window backwards.
    for args in [
        &["slow.csv"][..],
        &["--cfc", "0", "slow.csv"],
        &["--cfc", "60", "--zero", "0.02,0.01", "slow.csv"],
    ] {
        d.run("napcfc", args).usage("");
    }
}
