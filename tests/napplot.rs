//! napplot through the built binary: its SVG (and PNG) rendered with resvg
//! and looked at where the data puts the curves (a half-sine's peak at its
//! time and value; on the test page the resultant above each component and
//! the HIC windows over their times), the same bytes on every run, and the
//! bad inputs: an empty record, NaN, a parameter that does not exist, a
//! range with no data, and the other slips, each with its exit code, its
//! message naming the file (and line), no file left behind and the inputs
//! unchanged.
//!
//! The plot's position is not taken from the code under test: it is found in
//! the image as the 2-pixel black frame round each plot (`nap_plot::testing`,
//! shared with nap-plot's own pixel tests). With the time range
//! fixed by the command line (and the value range, where the test needs
//! it), a data point (t, v) belongs at
//! `x = left + (t - t0) / (t1 - t0) * (right - left)`, likewise for y.

use crate::common;
use crate::common::{test6_lab, Dir};
use nap_plot::testing::{
    apex, apex_of_width, assert_near, frames, pixels_of, top_in_column, Frame, PIXEL_TOL,
};
use nap_plot::{
    rasterize, Raster, HIC15_COLOR, HIC36_COLOR, PALETTE, RESULTANT_COLOR, X_COLOR, Y_COLOR,
    Z_COLOR,
};
use std::f64::consts::PI;

/// g in in/s^2 (the report's GC): a 7-column file's in/s^2 are drawn in g.
const G: f64 = 386.089;

/// A pixel is tinted (a translucent window over white or grey) when its
/// channels differ by more than this; greys and blacks differ by none.
const TINT: i32 = 8;

/// `peak sin(pi (t - t0) / width)` inside the pulse, zero outside.
fn half_sine(t: f64, t0: f64, width: f64, peak: f64) -> f64 {
    if (t0..=t0 + width).contains(&t) {
        peak * (PI * (t - t0) / width).sin()
    } else {
        0.0
    }
}

/// `n` times `i * dt`.
fn grid(n: usize, dt: f64) -> Vec<f64> {
    (0..n).map(|i| i as f64 * dt).collect()
}

/// Runs napplot in `dir`, which must succeed, and renders its SVG output.
fn draw(dir: &Dir, args: &[&str]) -> Raster {
    let mut a = args.to_vec();
    a.extend(["-o", "out.svg"]);
    dir.run("napplot", &a).quiet_ok();
    rasterize(&dir.read("out.svg"), 1.0).unwrap()
}

/// An ASCII channel: one number per line.
fn ascii(values: impl Iterator<Item = f64>) -> String {
    values.map(|v| format!("{v}\n")).collect()
}

#[test]
fn a_half_sine_in_an_ascii_channel_peaks_at_its_time_and_value() {
    // 100 from 0.02 s for 0.03 s: the peak at 0.035 s, sampled every 0.5 ms.
    let dir = Dir::new();
    let t = grid(201, 5e-4);
    dir.write(
        "hs.txt",
        ascii(t.iter().map(|&x| half_sine(x, 0.02, 0.03, 100.0))),
    );
    let img = draw(
        &dir,
        &[
            "hs.txt",
            "--dt",
            "0.0005",
            "--x-range",
            "0,0.1",
            "--y-range",
            "-20,120",
        ],
    );
    let f = frames(&img);
    assert_eq!(f.len(), 1, "one chart: {f:?}");
    let (x, y) = apex(&pixels_of(&img, &f[0], PALETTE[0]));
    assert_near("peak time", x, f[0].px(0.035, 0.0, 0.1));
    assert_near("peak value", y, f[0].py(100.0, -20.0, 120.0));
    // After the pulse the curve lies on zero.
    let col = f[0].px(0.08, 0.0, 0.1).round() as u32;
    let row = top_in_column(&img, &f[0], PALETTE[0], col).expect("no curve at 0.08 s");
    assert_near("zero", f64::from(row) + 1.0, f[0].py(0.0, -20.0, 120.0));
}

#[test]
fn a_seven_column_files_linear_column_is_drawn_in_g() {
    // ax is 100 g as in/s^2 (100 * 386.089), peaking at 0.06 s.
    let dir = Dir::new();
    let mut text = String::from("# t ax ay az wdotx wdoty wdotz\n");
    for &x in &grid(201, 5e-4) {
        let a = half_sine(x, 0.045, 0.03, 100.0) * G;
        text.push_str(&format!("{x} {a} 0 0 0 0 0\n"));
    }
    dir.write("exp.txt", text);
    let img = draw(
        &dir,
        &[
            "--param",
            "AX",
            "exp.txt",
            "--x-range",
            "0,0.1",
            "--y-range",
            "-20,120",
        ],
    );
    let f = frames(&img)[0];
    let (x, y) = apex(&pixels_of(&img, &f, PALETTE[0]));
    assert_near("peak time", x, f.px(0.06, 0.0, 0.1));
    assert_near("peak value in g", y, f.py(100.0, -20.0, 120.0));
}

#[test]
fn naplabs_true_and_measured_columns_overlay_and_napflds_corrected_lies_on_the_truth() {
    // Test 20 (ERTERM012): 10,000 rad/s^2 about y for 0.1 s, so the true
    // wdoty peaks at 0.05 s at 10,000. Overlaid with napfld's correction
    // (the truth to 1e-4 rad/s^2, VERIFICATION.md): both peaks in one place.
    let dir = Dir::new();
    dir.write(
        "E.DAT",
        std::fs::read(common::erterm("ERTERM012.DAT")).unwrap(),
    );
    dir.run(
        "naplab",
        &[
            "--errors",
            "E.DAT",
            "--wdot-y",
            "halfsine:10000,0.1",
            "--acc-x",
            "halfsine:50,0.1",
            "-o",
            "lab.csv",
        ],
    )
    .quiet_ok();
    dir.run("creatmat", &["E.DAT", "-o", "e.coef"]).quiet_ok();
    dir.run(
        "napfld",
        &["--coef", "e.coef", "--input", "lab.csv", "-o", "fld.csv"],
    )
    .quiet_ok();
    let range = ["--x-range", "0,0.1", "--y-range", "0,12000"];
    // The corrected curve lies on the true one and would hide it; drawn
    // wide, the true one shows round it.
    let mut args = vec!["--param", "wdoty", "lab.csv", "fld.csv", "--wide-first"];
    args.extend(range);
    let img = draw(&dir, &args);
    let f = frames(&img)[0];
    for (c, width) in [(PALETTE[0], nap_plot::FIRST_CURVE_WIDTH), (PALETTE[1], 2)] {
        let (x, y) = apex_of_width(&pixels_of(&img, &f, c), width);
        assert_near("peak time", x, f.px(0.05, 0.0, 0.1));
        assert_near("peak value", y, f.py(10_000.0, 0.0, 12_000.0));
    }
    // The measured gdoty of Test 20 is no half-sine: at 0.05 s it is above
    // the truth (Figure 66, +46.9 % at its peak).
    let img = draw(
        &dir,
        &[
            "--param",
            "wdoty",
            "--param",
            "gdoty",
            "lab.csv",
            "--y-range",
            "0,16000",
        ],
    );
    let f = frames(&img)[0];
    // The time axis spans the record, 0 to 0.1 s.
    let col = f.px(0.05, 0.0, 0.1).round() as u32;
    let truth = top_in_column(&img, &f, PALETTE[0], col).unwrap();
    let measured = top_in_column(&img, &f, PALETTE[1], col).unwrap();
    assert!(
        measured + 10 < truth,
        "measured at row {measured}, true at {truth}"
    );
}

#[test]
fn the_same_input_gives_the_same_bytes_and_the_png_shows_the_svg() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    let args = ["--param", "qdotz", "lab.csv", "--title", "Test 6"];
    let one = |out: &str| {
        let mut a = args.to_vec();
        a.extend(["-o", out]);
        dir.run("napplot", &a).quiet_ok();
        std::fs::read(dir.join(out)).unwrap()
    };
    assert_eq!(one("a.svg"), one("b.svg"));
    let png = one("a.png");
    assert_eq!(png, one("b.png"));
    // The PNG is the SVG's picture: decoded, pixel for pixel what the SVG
    // renders to.
    let decoded = resvg::tiny_skia::Pixmap::decode_png(&png).unwrap();
    let img = rasterize(&dir.read("a.svg"), 1.0).unwrap();
    assert_eq!((decoded.width(), decoded.height()), (img.width, img.height));
    let rgba: Vec<u8> = decoded
        .pixels()
        .iter()
        .flat_map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue(), c.alpha()]
        })
        .collect();
    assert!(rgba == img.rgba, "the PNG's pixels differ from the SVG's");
}

/// A trace of 201 samples every 0.5 ms whose linear, angular acceleration
/// and angular velocity columns are half-sines of the given (start, width,
/// peak), x y z each; every other column zero.
fn trace(
    lin: [(f64, f64, f64); 3],
    acc: [(f64, f64, f64); 3],
    vel: [(f64, f64, f64); 3],
) -> String {
    let mut s = String::from(
        "time,wx,wy,wz,rx,ry,rz,wdotx,wdoty,wdotz,qdotx,qdoty,qdotz,gdotx,gdoty,gdotz\n",
    );
    for &t in &grid(201, 5e-4) {
        let h = |p: (f64, f64, f64)| half_sine(t, p.0, p.1, p.2);
        let row = [
            t,
            h(vel[0]),
            h(vel[1]),
            h(vel[2]),
            h(lin[0]),
            h(lin[1]),
            h(lin[2]),
            h(acc[0]),
            h(acc[1]),
            h(acc[2]),
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ];
        let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

const LIN: [(f64, f64, f64); 3] = [
    (0.02, 0.03, 80.0),
    (0.025, 0.02, 30.0),
    (0.022, 0.025, 50.0),
];
const ACC: [(f64, f64, f64); 3] = [
    (0.02, 0.03, 3000.0),
    (0.03, 0.03, 2000.0),
    (0.025, 0.04, 1500.0),
];
const VEL: [(f64, f64, f64); 3] = [(0.02, 0.06, 20.0), (0.03, 0.05, 12.0), (0.025, 0.05, 8.0)];

#[test]
fn the_test_page_puts_each_resultant_above_its_components() {
    let dir = Dir::new();
    dir.write("t.csv", trace(LIN, ACC, VEL));
    let img = draw(&dir, &["--page", "six", "t.csv", "--x-range", "0,0.1"]);
    let f = frames(&img);
    assert_eq!(f.len(), 6, "six panels: {f:?}");
    // Row by row: linear x, y; z, resultant; angular acceleration, velocity.
    // Linear x: the half-sine's peak at its time.
    let (x, _) = apex(&pixels_of(&img, &f[0], X_COLOR));
    assert_near("linear x peak time", x, f[0].px(0.035, 0.0, 0.1));
    let (x, _) = apex(&pixels_of(&img, &f[1], Y_COLOR));
    assert_near("linear y peak time", x, f[1].px(0.035, 0.0, 0.1));
    let (x, _) = apex(&pixels_of(&img, &f[2], Z_COLOR));
    assert_near("linear z peak time", x, f[2].px(0.0345, 0.0, 0.1));
    // The resultant linear acceleration peaks where |(x, y, z)| does,
    // computed here on a fine grid.
    let (mut best, mut t_best) = (0.0, 0.0);
    for &t in &grid(100_001, 1e-6) {
        let r = LIN
            .iter()
            .map(|&(t0, w, p)| half_sine(t, t0, w, p).powi(2))
            .sum::<f64>()
            .sqrt();
        if r > best {
            (best, t_best) = (r, t);
        }
    }
    let (x, _) = apex(&pixels_of(&img, &f[3], RESULTANT_COLOR));
    assert_near("resultant peak time", x, f[3].px(t_best, 0.0, 0.1));
    // Angular acceleration and velocity: in every column where a component
    // is drawn, the resultant is at or above it (a norm is at least each
    // component), and at the x peak clearly above.
    for (panel, (t_x, peak_x)) in [(4, (0.035, 3000.0)), (5, (0.05, 20.0))] {
        let fr = &f[panel];
        let mut compared = 0;
        for c in [X_COLOR, Y_COLOR, Z_COLOR] {
            for col in (fr.left as u32 + 3)..(fr.right as u32 - 3) {
                let (Some(comp), Some(res)) = (
                    top_in_column(&img, fr, c, col),
                    top_in_column(&img, fr, RESULTANT_COLOR, col),
                ) else {
                    continue;
                };
                compared += 1;
                assert!(
                    f64::from(res) <= f64::from(comp) + PIXEL_TOL,
                    "panel {panel}, column {col}: resultant at row {res}, a component at {comp}"
                );
            }
        }
        // The pulses cover a third to a half of the plot's 560 columns for
        // each of three components: hundreds of columns, not a handful.
        assert!(
            compared > 300,
            "panel {panel}: only {compared} columns compared"
        );
        // At the x component's peak the others add: |r| - x in pixels is
        // the others' share, more than the stroke's width.
        let col = fr.px(t_x, 0.0, 0.1).round() as u32;
        let comp = top_in_column(&img, fr, X_COLOR, col).unwrap();
        let res = top_in_column(&img, fr, RESULTANT_COLOR, col).unwrap();
        assert!(
            res + 3 < comp,
            "panel {panel}: resultant at {res}, x ({peak_x}) at {comp}"
        );
    }
}

/// napinj's header row (docs/FORMATS.md, "The summary").
const SUMMARY_HEAD: &str = "record,hic15,hic15_t1,hic15_t2,hic36,hic36_t1,hic36_t2,a_peak_g,\
    a_peak_t,a3ms_g,wdot_peak,wdot_peak_t,w_peak,w_peak_t,wx_peak,wy_peak,wz_peak,bric,damage";

#[test]
fn the_summary_shades_the_hic_windows_over_their_times() {
    let dir = Dir::new();
    dir.write("t.csv", trace(LIN, ACC, VEL));
    // HIC36 0.025..0.05 s, HIC15 0.03..0.045 s inside it (illustrative
    // numbers: the page draws the summary, it does not compute HIC).
    dir.write(
        "s.csv",
        format!(
            "{SUMMARY_HEAD}\nother.csv,1,0,0.01,1,0,0.01,1,0,1,1,0,1,0,1,1,1,,\n\
             t.csv,300,0.03,0.045,320,0.025,0.05,99,0.034,90,3500,0.035,22,0.05,20,12,8,0.5,0.2\n"
        ),
    );
    let img = draw(
        &dir,
        &[
            "--page",
            "six",
            "t.csv",
            "--summary",
            "s.csv",
            "--x-range",
            "0,0.1",
        ],
    );
    let f = frames(&img)[3];
    // Columns with a tinted pixel anywhere in the plot: the windows'. The
    // HIC15 window (orange) over HIC36 (sky blue) turns red above blue.
    let (mut blue, mut orange) = (Vec::new(), Vec::new());
    for col in (f.left as u32 + 2)..(f.right as u32 - 2) {
        let mut kind = None;
        for row in (f.top as u32 + 2)..(f.bottom as u32 - 2) {
            let p = img.pixel(col, row).unwrap();
            let (r, g, b) = (i32::from(p[0]), i32::from(p[1]), i32::from(p[2]));
            if (r - g).abs() <= TINT && (g - b).abs() <= TINT {
                continue;
            }
            kind = Some(r > b);
            break;
        }
        match kind {
            Some(true) => orange.push(col),
            Some(false) => blue.push(col),
            None => {}
        }
    }
    let span = |v: &[u32]| (f64::from(v[0]), f64::from(*v.last().unwrap()));
    assert!(!orange.is_empty() && !blue.is_empty(), "no windows drawn");
    let (a, b) = span(&orange);
    assert_near("HIC15 start", a, f.px(0.03, 0.0, 0.1));
    assert_near("HIC15 end", b, f.px(0.045, 0.0, 0.1));
    let all: Vec<u32> = {
        let mut v = [blue.clone(), orange.clone()].concat();
        v.sort_unstable();
        v
    };
    let (a, b) = span(&all);
    assert_near("HIC36 start", a, f.px(0.025, 0.0, 0.1));
    assert_near("HIC36 end", b, f.px(0.05, 0.0, 0.1));
    // Every column between is shaded: one window each, no gaps.
    assert_eq!(all.len() as u32, all[all.len() - 1] - all[0] + 1);
    // The colour test relies on HIC36's colour leaning blue, HIC15's red.
    const { assert!(HIC36_COLOR.2 > HIC36_COLOR.0 && HIC15_COLOR.0 > HIC15_COLOR.2) };
}

#[test]
fn a_residual_against_the_truth_shows_euler_above_rk4_on_a_log_axis() {
    // Test 6: NAPFLDEUL leaves 29 g on rz, RK4 9e-5 g (VERIFICATION.md);
    // five decades apart, on a log axis of 1e-6 .. 100 g.
    let dir = Dir::new();
    test6_lab(&dir, false);
    dir.run("creatmat", &["E.DAT", "-o", "e.coef"]).quiet_ok();
    for m in ["euler", "rk4"] {
        let out = format!("{m}.csv");
        dir.run(
            "napfld",
            &[
                "--coef", "e.coef", "--input", "lab.csv", "--method", m, "-o", &out,
            ],
        )
        .quiet_ok();
    }
    let img = draw(
        &dir,
        &[
            "--param",
            "rz",
            "--reference",
            "lab.csv",
            "euler.csv",
            "rk4.csv",
            "--log",
            "--x-range",
            "0,0.1",
            "--y-range",
            "1e-6,100",
        ],
    );
    let f = frames(&img)[0];
    let col = f.px(0.09, 0.0, 0.1).round() as u32;
    let euler = top_in_column(&img, &f, PALETTE[0], col).unwrap();
    let rk4 = top_in_column(&img, &f, PALETTE[1], col).unwrap();
    // Pixels per decade: the plot's height over eight decades.
    let decade = (f.bottom - f.top) / 8.0;
    let apart = f64::from(rk4) - f64::from(euler);
    assert!(
        apart > 4.0 * decade,
        "euler at row {euler}, rk4 at {rk4}: {apart} pixels, a decade is {decade}"
    );
}

/// A bad input case: napplot must exit `code` with one line on stderr that
/// is `napplot: <message>`, write nothing on stdout, leave no file (the
/// directory holds only the inputs), and change no input.
#[track_caller]
fn refuses(dir: &Dir, args: &[&str], code: i32, message: &str) {
    let before: Vec<(String, Vec<u8>)> = dir
        .listing()
        .into_iter()
        .map(|n| {
            let bytes = std::fs::read(dir.join(&n)).unwrap_or_default();
            (n, bytes)
        })
        .collect();
    let mut a = args.to_vec();
    a.extend(["-o", "out.svg"]);
    let r = dir.run("napplot", &a);
    if code == 2 {
        r.usage(message);
    } else {
        r.fails("napplot", "");
        assert_eq!(r.stderr, format!("napplot: {message}\n"));
    }
    assert!(r.stdout.is_empty(), "stdout: {:?}", r.out());
    let after: Vec<(String, Vec<u8>)> = dir
        .listing()
        .into_iter()
        .map(|n| {
            let bytes = std::fs::read(dir.join(&n)).unwrap_or_default();
            (n, bytes)
        })
        .collect();
    assert!(
        before == after,
        "files changed or left: {:?}",
        dir.listing()
    );
}

const TRACE_PARAMS: &str =
    "wx wy wz rx ry rz wdotx wdoty wdotz qdotx qdoty qdotz gdotx gdoty gdotz";

#[test]
fn an_empty_record_is_refused() {
    let dir = Dir::new();
    dir.write(
        "head.csv",
        "time,wx,wy,wz,rx,ry,rz,wdotx,wdoty,wdotz,qdotx,qdoty,qdotz,gdotx,gdoty,gdotz\n",
    );
    dir.write("blank.txt", "# nothing\n\n");
    dir.write("seven.txt", "# t ax ay az wdotx wdoty wdotz\n");
    refuses(
        &dir,
        &["--param", "rx", "head.csv"],
        1,
        "head.csv: empty record: the trace has a header but no samples",
    );
    refuses(
        &dir,
        &["blank.txt"],
        1,
        "blank.txt: empty record: nothing but blanks and comments",
    );
    refuses(
        &dir,
        &["--page", "six", "head.csv"],
        1,
        "head.csv: empty record: the trace has a header but no samples",
    );
}

#[test]
fn nan_is_refused_with_its_file_and_line() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    let lab = dir.read("lab.csv");
    let mut lines: Vec<&str> = lab.lines().collect();
    // Line 4 of the file (its third sample, at 0.002 s): wy is NaN.
    lines[3] = "0.002,0,NaN,0,0,0,0,0,0,0,0,0,0,0,0,0";
    dir.write("nan.csv", lines.join("\n") + "\n");
    refuses(
        &dir,
        &["--param", "wdotx", "nan.csv"],
        1,
        "nan.csv:4: field 3: expected a finite number, found \"NaN\"",
    );
    dir.write("nan.txt", "1\n2\nnan\n");
    refuses(
        &dir,
        &["nan.txt", "--dt", "0.001"],
        1,
        "nan.txt:3: field 1: expected a finite number, found \"nan\"",
    );
    dir.write("nan7.txt", "0 1 2 3 4 5 6\n0.001 1 2 inf 4 5 6\n");
    refuses(
        &dir,
        &["--param", "ax", "nan7.txt"],
        1,
        "nan7.txt:2: field 4: expected a finite number, found \"inf\"",
    );
}

#[test]
fn a_parameter_that_does_not_exist_lists_the_valid_ones() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    dir.write("seven.txt", "0 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n");
    refuses(
        &dir,
        &["--param", "wdoy", "lab.csv"],
        1,
        &format!("lab.csv: no parameter \"wdoy\" in a trace; its parameters: {TRACE_PARAMS}"),
    );
    // A trace's name on a 7-column file.
    refuses(
        &dir,
        &["--param", "rx", "seven.txt"],
        1,
        "seven.txt: no parameter \"rx\" in a 7-column file; its parameters: ax ay az wdotx wdoty wdotz",
    );
    // None at all: the names, and the flag.
    refuses(
        &dir,
        &["lab.csv"],
        1,
        &format!(
            "lab.csv: a trace holds several parameters and none was chosen; its parameters: \
             {TRACE_PARAMS}: choose with --param NAME (or --page six)"
        ),
    );
}

#[test]
fn a_range_with_no_data_names_the_file_and_its_extent() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    dir.write("late.txt", "1\n2\n3\n");
    refuses(
        &dir,
        &["--param", "rx", "lab.csv", "--x-range", "0.2,0.3"],
        1,
        "lab.csv: no sample in the time range 0.2 to 0.3 s (the record runs from 0.0 to 0.1 s)",
    );
    // One file of two out of range: that one is named.
    refuses(
        &dir,
        &[
            "--param",
            "rx",
            "lab.csv",
            "late.txt",
            "--dt",
            "1",
            "--x-range",
            "0.01,0.1",
        ],
        1,
        "late.txt: no sample in the time range 0.01 to 0.1 s (the record runs from 0.0 to 2.0 s)",
    );
    // A reversed range is a usage error.
    refuses(
        &dir,
        &["--param", "rx", "lab.csv", "--x-range", "0.3,0.2"],
        2,
        "--x-range",
    );
}

#[test]
fn other_slips_are_refused_with_what_mends_them() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    dir.write("seven.txt", "0 1 2 3 4 5 6\n0.001 1 2 3 4 5 6\n");
    dir.write("list.txt", "1\n2\n3\n");
    dir.write("E.coef", "# [A+I]\n1 0 0 0 0 0\n");
    dir.write("s.csv", format!("{SUMMARY_HEAD}\nother,1,0,0.01,1,0,0.01,1,0,1,1,0,1,0,1,1,1,,\nmore,1,0,0.01,1,0,0.01,1,0,1,1,0,1,0,1,1,1,,\n"));
    refuses(
        &dir,
        &["list.txt"],
        1,
        "list.txt: the file states no sample interval (an ASCII channel carries none); give --dt S",
    );
    refuses(
        &dir,
        &["--param", "rx", "E.DAT"],
        1,
        "E.DAT: an error-term file, not a record to draw (a trace, a 7-column file or a channel)",
    );
    refuses(
        &dir,
        &["E.coef"],
        1,
        "E.coef: a coefficient file, not a record to draw (a trace, a 7-column file or a channel)",
    );
    refuses(
        &dir,
        &["--page", "six", "seven.txt"],
        1,
        "seven.txt: the six-panel page needs a trace (linear r*, angular wdot* and w*), not a 7-column file",
    );
    refuses(
        &dir,
        &["--page", "six", "lab.csv", "lab.csv"],
        1,
        "the six-panel page draws one record; 2 files were given",
    );
    refuses(
        &dir,
        &["--page", "six", "lab.csv", "--summary", "s.csv"],
        1,
        "s.csv: no row for the record lab.csv; its records: other, more",
    );
    refuses(
        &dir,
        &["--page", "six", "lab.csv", "--summary", "seven.txt"],
        1,
        &format!(
            "seven.txt:1: expected the header {}, found \"0 1 2 3 4 5 6\"",
            SUMMARY_HEAD
        ),
    );
    refuses(
        &dir,
        &["--param", "ax", "seven.txt", "--reference", "lab.csv"],
        1,
        &format!("lab.csv: no parameter \"ax\" in a trace; its parameters: {TRACE_PARAMS}"),
    );
    refuses(
        &dir,
        &["--param", "wdotx", "lab.csv", "--reference", "seven.txt"],
        1,
        "lab.csv: 101 samples, but the reference seven.txt has 2: a residual needs the same times",
    );
    // Test 6's r* is zero: nothing on a log axis.
    refuses(
        &dir,
        &["--param", "rx", "lab.csv", "--log"],
        1,
        "lab.csv: rx has no value above zero in the range drawn: nothing to draw on a log axis; leave out --log",
    );
    refuses(
        &dir,
        &["--param", "rx", "lab.csv", "--label", "a", "--label", "b"],
        1,
        "more labels (2) than curves (1): at most one label per curve (--label)",
    );
    refuses(
        &dir,
        &["missing.csv"],
        1,
        "missing.csv: No such file or directory (os error 2)",
    );
    // Usage errors: the output's kind, a page with a parameter, a summary
    // without the page.
    let r = dir.run("napplot", &["--param", "rx", "lab.csv", "-o", "out.pdf"]);
    r.usage("must end in .svg, .png or .html");
    refuses(
        &dir,
        &["--page", "six", "--param", "rx", "lab.csv"],
        2,
        "--param",
    );
    refuses(&dir, &["--summary", "s.csv", "lab.csv"], 2, "--page");
    // An HTML page is a series of test pages.
    let r = dir.run("napplot", &["--param", "rx", "lab.csv", "-o", "index.html"]);
    r.fails(
        "napplot",
        "index.html: an HTML page shows the six-panel pages of a series: give --page six",
    );
    assert!(!dir.join("index.html").exists());
    assert!(!dir.join("out.pdf").exists());
}

#[test]
fn a_failed_run_keeps_an_existing_output_as_it_was() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    dir.write("out.svg", "precious");
    let r = dir.run("napplot", &["--param", "nope", "lab.csv", "-o", "out.svg"]);
    r.fails("napplot", "lab.csv: no parameter");
    assert_eq!(dir.read("out.svg"), "precious");
    let mut names = dir.listing();
    names.sort();
    assert_eq!(names, ["E.DAT", "lab.csv", "out.svg"]);
}

#[test]
fn a_series_page_holds_the_summary_table_and_each_tests_page_as_drawn_alone() {
    let dir = Dir::new();
    dir.write("T01.csv", trace(LIN, ACC, VEL));
    let scaled = |p: [(f64, f64, f64); 3], k: f64| p.map(|(a, b, c)| (a, b, c * k));
    dir.write(
        "T02.csv",
        trace(scaled(LIN, 1.5), scaled(ACC, 0.5), scaled(VEL, 2.0)),
    );
    // napinj's rows for both, named by file stem and by file name.
    dir.write(
        "s.csv",
        format!(
            "{SUMMARY_HEAD}\nT02,500,0.03,0.045,520,0.025,0.05,140,0.034,130,1800,0.035,44,0.05,40,24,16,,0.4\n\
             T01.csv,300,0.03,0.045,320,0.025,0.05,99,0.034,90,3500,0.035,22,0.05,20,12,8,0.5,0.2\n"
        ),
    );
    let args = [
        "--page",
        "six",
        "T01.csv",
        "T02.csv",
        "--summary",
        "s.csv",
        "--title",
        "Series <A&B>",
    ];
    let mut a = args.to_vec();
    a.extend(["-o", "index.html"]);
    dir.run("napplot", &a).quiet_ok();
    let html = dir.read("index.html");
    // The same run gives the same bytes.
    a.pop();
    a.push("again.html");
    dir.run("napplot", &a).quiet_ok();
    assert_eq!(html, dir.read("again.html"));
    // Each test's page is the SVG napplot draws of it alone with its row,
    // inlined as it is, in the order given.
    let mut at = 0;
    for (file, row) in [("T01.csv", "T01.csv"), ("T02.csv", "T02")] {
        let s = format!(
            "{SUMMARY_HEAD}\n{}\n",
            dir.read("s.csv")
                .lines()
                .find(|l| l.starts_with(&format!("{row},")))
                .unwrap()
        );
        dir.write("one.csv", s);
        dir.run(
            "napplot",
            &[
                "--page",
                "six",
                file,
                "--summary",
                "one.csv",
                "-o",
                "one.svg",
            ],
        )
        .quiet_ok();
        let svg = dir.read("one.svg");
        let found = html[at..]
            .find(svg.as_str())
            .unwrap_or_else(|| panic!("{file}'s page not in the HTML"));
        at += found + svg.len();
        // Its row in the table under the summary's name, linked to its
        // section.
        assert!(
            html.contains(&format!(">{row}</a></td>")),
            "no row for {file}"
        );
    }
    assert!(
        html.contains("<td data-v=\"300.0\" title=\"300.0\">300.0</td>"),
        "T01's HIC15 cell"
    );
    assert!(
        html.contains("<td data-v=\"500.0\" title=\"500.0\">500.0</td>"),
        "T02's HIC15 cell"
    );
    // The title escaped; nothing fetched from elsewhere.
    assert!(html.contains("<title>Series &lt;A&amp;B&gt;</title>"));
    for fetch in ["src=", "href=\"http", "@import", "url("] {
        assert!(!html.contains(fetch), "the page fetches: {fetch}");
    }
    // In a series a row is found by name only: a summary without T02's row
    // is refused, though it has one row.
    let only = format!(
        "{SUMMARY_HEAD}\n{}\n",
        dir.read("s.csv").lines().nth(2).unwrap()
    );
    dir.write("t01only.csv", only);
    let r = dir.run(
        "napplot",
        &[
            "--page",
            "six",
            "T01.csv",
            "T02.csv",
            "--summary",
            "t01only.csv",
            "-o",
            "bad.html",
        ],
    );
    r.fails(
        "napplot",
        "t01only.csv: no row for the record T02.csv; its records: T01.csv",
    );
    assert!(!dir.join("bad.html").exists());
}

// --- Bands (docs/UNCERTAINTY.md): napfld --covariance's sd columns ---------

/// The 25-column header of a trace with bands (docs/FORMATS.md, "With
/// bands"), written out here rather than taken from nap-io.
const BANDS_HEADER: &str = "time,wx,wy,wz,rx,ry,rz,wdotx,wdoty,wdotz,qdotx,qdoty,qdotz,\
                            gdotx,gdoty,gdotz,sd_wx,sd_wy,sd_wz,sd_rx,sd_ry,sd_rz,\
                            sd_wdotx,sd_wdoty,sd_wdotz";

/// The nominal `wdoty` of the band tests: a half-sine of 100 rad/s^2 over
/// 0..0.1 s; `rx` the same shape at 50 g.
const BAND_PEAK: f64 = 100.0;
const BAND_RX_PEAK: f64 = 50.0;
/// The constant sd of `wdoty` (rad/s^2) and of `rx` (g) in the file.
const SD_WDOTY: f64 = 10.0;
const SD_RX: f64 = 2.0;

/// 201 samples every 0.5 ms: `wdoty` and `rx` as above, every other
/// column zero; with `sds`, the nine sd columns (sd_wdoty and sd_rx the
/// constants above, every other sd 0), else the plain 16 columns.
fn band_trace(sds: bool) -> String {
    let mut s = if sds {
        BANDS_HEADER.to_string()
    } else {
        BANDS_HEADER.split(",sd_wx").next().unwrap().to_string()
    };
    s.push('\n');
    for &t in &grid(201, 5e-4) {
        let mut row = vec![0.0; if sds { 25 } else { 16 }];
        row[0] = t;
        row[4] = half_sine(t, 0.0, 0.1, BAND_RX_PEAK);
        row[8] = half_sine(t, 0.0, 0.1, BAND_PEAK);
        if sds {
            row[16 + 3] = SD_RX;
            row[16 + 7] = SD_WDOTY;
        }
        let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// True for a pixel with colour in it (a translucent fill or a curve), not
/// white, grey or black.
fn tinted(p: [u8; 4]) -> bool {
    let (r, g, b) = (i32::from(p[0]), i32::from(p[1]), i32::from(p[2]));
    (r - g).abs() > TINT || (g - b).abs() > TINT
}

/// The tinted rows of column `x` inside `f`.
fn tinted_rows(img: &Raster, f: &Frame, x: u32) -> Vec<u32> {
    (0..img.height)
        .filter(|&y| f.inside(x, y) && tinted(img.pixel(x, y).unwrap()))
        .collect()
}

/// Checks that in the column of time `t` every pixel between the rows of
/// `lo` and `hi` (less [`PIXEL_TOL`] at each edge, where the fill is
/// anti-aliased) is tinted, leaning blue as the x colour's fill does, and
/// no pixel beyond them (by more than [`PIXEL_TOL`]) is.
#[track_caller]
fn assert_band_spans(img: &Raster, f: &Frame, t: f64, lo: f64, hi: f64, v_range: (f64, f64)) {
    let x = f.px(t, 0.0, 0.1).round() as u32;
    let (top, bottom) = (
        f.py(hi, v_range.0, v_range.1),
        f.py(lo, v_range.0, v_range.1),
    );
    let rows = tinted_rows(img, f, x);
    for y in (top + PIXEL_TOL).ceil() as u32..=(bottom - PIXEL_TOL).floor() as u32 {
        let p = img.pixel(x, y).unwrap();
        assert!(
            tinted(p) && p[2] > p[0],
            "t = {t}: row {y} between the band's edges ({top:.1}, {bottom:.1}) is {p:?}"
        );
    }
    for &y in &rows {
        let y = f64::from(y);
        assert!(
            y >= top - PIXEL_TOL && y <= bottom + PIXEL_TOL,
            "t = {t}: row {y} outside the band ({top:.1}, {bottom:.1}) is tinted"
        );
    }
}

#[test]
fn a_trace_with_bands_shades_nominal_plus_minus_k_sd() {
    let dir = Dir::new();
    dir.write("b.csv", band_trace(true));
    let range = (0.0, 200.0);
    let base = [
        "--param",
        "wdoty",
        "b.csv",
        "--x-range",
        "0,0.1",
        "--y-range",
        "0,200",
    ];
    // The default k = 2, then --band-k 3, at the peak and on the slopes.
    for (k, extra) in [(2.0, None), (3.0, Some("3"))] {
        let mut args = base.to_vec();
        if let Some(k) = extra {
            args.extend(["--band-k", k]);
        }
        let img = draw(&dir, &args);
        let f = frames(&img);
        assert_eq!(f.len(), 1, "one chart: {f:?}");
        for t in [0.02, 0.05, 0.08] {
            let v = half_sine(t, 0.0, 0.1, BAND_PEAK);
            assert_band_spans(&img, &f[0], t, v - k * SD_WDOTY, v + k * SD_WDOTY, range);
        }
        // The legend says what the band is.
        assert!(
            dir.read("out.svg").contains(&format!("±{k} sd")),
            "k = {k}: no legend entry"
        );
    }
    // --no-band: only the curve is coloured, a stroke 2 pixels wide.
    let mut args = base.to_vec();
    args.push("--no-band");
    let img = draw(&dir, &args);
    let f = frames(&img)[0];
    let x = f.px(0.05, 0.0, 0.1).round() as u32;
    let rows = tinted_rows(&img, &f, x);
    assert!(
        !rows.is_empty() && rows.len() <= 4,
        "--no-band: tinted rows {rows:?}"
    );
    // A measured column (gdoty) has no sd: no band.
    let img = draw(
        &dir,
        &[
            "--param",
            "gdoty",
            "b.csv",
            "--x-range",
            "0,0.1",
            "--y-range",
            "-1,1",
        ],
    );
    let f = frames(&img)[0];
    let rows = tinted_rows(&img, &f, f.px(0.05, 0.0, 0.1).round() as u32);
    assert!(rows.len() <= 4, "gdoty: tinted rows {rows:?}");
}

#[test]
fn the_test_page_bands_the_components_and_not_the_resultant() {
    let dir = Dir::new();
    dir.write("b.csv", band_trace(true));
    dir.write("p.csv", band_trace(false));
    let img = draw(&dir, &["--page", "six", "b.csv", "--x-range", "0,0.1"]);
    let f = frames(&img);
    assert_eq!(f.len(), 6, "six panels: {f:?}");
    // Linear x: rx +- 2 sd_rx is 8 g tall at every time, and the panel's
    // fitted axis spans about 58 g over its height, so the band is tens of
    // rows where the curve alone is 2; the resultant (of the same rx) has
    // none: no colour at all in its panel (it is drawn near-black).
    let rows_at = |panel: usize| {
        let p = &f[panel];
        tinted_rows(&img, p, p.px(0.05, 0.0, 0.1).round() as u32)
    };
    let band_rows = rows_at(0).len() as f64;
    let expected = 4.0 * SD_RX / (BAND_RX_PEAK + 4.0 * SD_RX) * (f[0].bottom - f[0].top);
    assert!(
        band_rows > 0.5 * expected,
        "linear x: {band_rows} tinted rows, the band is about {expected:.0} tall"
    );
    for col in (f[3].left as u32 + 2)..(f[3].right as u32 - 2) {
        assert!(
            tinted_rows(&img, &f[3], col).is_empty(),
            "the resultant's panel has colour in column {col}"
        );
    }
    // Angular acceleration: the y component's band (orange, wdoty +- 20).
    assert!(rows_at(4).len() > 4, "no band on angular acceleration y");
    // The same page of the plain trace: the curve alone.
    let img = draw(&dir, &["--page", "six", "p.csv", "--x-range", "0,0.1"]);
    let f = frames(&img);
    let p = &f[0];
    let rows = tinted_rows(&img, p, p.px(0.05, 0.0, 0.1).round() as u32);
    assert!(rows.len() <= 4, "plain trace, linear x: {rows:?}");
}

#[test]
fn a_plain_trace_draws_as_without_bands_and_the_sds_change_nothing_else() {
    // The same samples with and without sd columns, each called t.csv (the
    // name is in the title): with --no-band the pictures are the same bytes,
    // and the plain trace is the same with any band flag (there is nothing
    // to band). Against main's napplot before bands, the plain trace's
    // pictures were checked byte-identical by hand (the merge report).
    let (plain, banded) = (Dir::new(), Dir::new());
    plain.write("t.csv", band_trace(false));
    banded.write("t.csv", band_trace(true));
    let svg = |dir: &Dir, args: &[&str]| {
        let mut a = args.to_vec();
        a.extend(["-o", "out.svg"]);
        dir.run("napplot", &a).quiet_ok();
        dir.read("out.svg")
    };
    for args in [
        &["--param", "wdoty", "--param", "rx", "t.csv"][..],
        &["--page", "six", "t.csv"][..],
    ] {
        let before = svg(&plain, args);
        for flags in [&["--no-band"][..], &["--band-k", "3"][..]] {
            let with: Vec<&str> = args.iter().chain(flags).copied().collect();
            assert_eq!(svg(&plain, &with), before, "plain {with:?}");
        }
        let no_band: Vec<&str> = args.iter().chain(&["--no-band"]).copied().collect();
        assert_eq!(svg(&banded, &no_band), before, "banded {no_band:?}");
        assert_ne!(svg(&banded, args), before, "banded {args:?} drew no band");
    }
}

#[test]
fn a_bad_sd_is_refused_with_its_file_and_line() {
    let dir = Dir::new();
    let text = band_trace(true);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    // Line 4 (the third sample): sd_wy negative; then NaN in sd_wdotz.
    let cells = |line: &str, col: usize, v: &str| {
        let mut c: Vec<&str> = line.split(',').collect();
        c[col] = v;
        c.join(",")
    };
    let good = lines[3].clone();
    lines[3] = cells(&good, 17, "-0.5");
    dir.write("neg.csv", lines.join("\n") + "\n");
    lines[3] = cells(&good, 24, "NaN");
    dir.write("nan.csv", lines.join("\n") + "\n");
    refuses(
        &dir,
        &["--param", "wdoty", "neg.csv"],
        1,
        "neg.csv:4: expected field 18 (sd_wy): a standard deviation at or above zero, found -0.5",
    );
    refuses(
        &dir,
        &["--page", "six", "nan.csv"],
        1,
        "nan.csv:4: field 25: expected a finite number, found \"NaN\"",
    );
    // A header whose sd names are wrong says which.
    let renamed = text.replacen("sd_wz", "sd_zz", 1);
    dir.write("name.csv", renamed);
    refuses(
        &dir,
        &["--param", "wdoty", "name.csv"],
        1,
        "name.csv:1: expected the label line time,wx,wy,wz,rx,ry,rz,wdotx,wdoty,wdotz,\
         qdotx,qdoty,qdotz,gdotx,gdoty,gdotz,sd_wx,sd_wy,sd_wz,sd_rx,sd_ry,sd_rz,\
         sd_wdotx,sd_wdoty,sd_wdotz, found \"sd_zz\" as column 19, where sd_wz belongs",
    );
    dir.write("b.csv", text);
    refuses(
        &dir,
        &["--param", "wdoty", "b.csv", "--band-k", "0"],
        2,
        "--band-k",
    );
    refuses(
        &dir,
        &["--param", "wdoty", "b.csv", "--band-k", "2", "--no-band"],
        2,
        "--no-band",
    );
}
