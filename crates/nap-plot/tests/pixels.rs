//! The pictures show what the data says: each SVG is rasterised (resvg) and
//! the curves are looked for at the pixels where an independent computation
//! in this file puts them.
//!
//! The plot's position is not taken from the code under test: it is found in
//! the image, as the 2-pixel black frame round each plot (`nap_plot::testing`,
//! which napplot's tests share). With the axis ranges fixed by the test (or
//! known from the data: the time axis spans the samples), a data point
//! (t, v) then belongs at `x = left + (t - t0) / (t1 - t0) * (right - left)`,
//! and likewise for y.

use std::f64::consts::PI;

use nap_plot::testing::{
    apex, assert_near, frames, is_black, is_color, mean, pixels_of, top_in_column, PIXEL_TOL,
};
use nap_plot::{
    chart_svg, rasterize, six_panel_svg, Band, Chart, Series, Summary, TestTraces, YScale,
    CHART_SIZE, HIC15_COLOR, RESULTANT_COLOR, X_COLOR, Y_COLOR, Z_COLOR,
};

/// `peak * sin(pi (t - t0) / width)` inside the pulse, zero outside.
fn half_sine(t: &[f64], t0: f64, width: f64, peak: f64) -> Vec<f64> {
    t.iter()
        .map(|&x| {
            if (t0..=t0 + width).contains(&x) {
                peak * (PI * (x - t0) / width).sin()
            } else {
                0.0
            }
        })
        .collect()
}

fn grid(n: usize, dt: f64) -> Vec<f64> {
    (0..n).map(|i| i as f64 * dt).collect()
}

#[test]
fn half_sine_peak_is_drawn_at_its_time_and_value() {
    // A 100 g half-sine from 0.02 to 0.05 s peaks at 0.035 s.
    let t = grid(2001, 5e-5);
    let v = half_sine(&t, 0.02, 0.03, 100.0);
    let chart = Chart::new("half-sine", "Linear acceleration")
        .with_series(Series::new("a", "g", &t, &v).with_color(X_COLOR))
        .with_x_range(0.0, 0.1)
        .with_y_range(-20.0, 120.0);
    let img = rasterize(chart_svg(&chart, CHART_SIZE).unwrap().as_str(), 1.0).unwrap();
    let f = frames(&img);
    assert_eq!(f.len(), 1, "one plot, one frame: {f:?}");
    let f = f[0];
    let px = pixels_of(&img, &f, X_COLOR);
    let (x, y) = apex(&px);
    assert_near("peak time", x, f.px(0.035, 0.0, 0.1));
    assert_near("peak value", y, f.py(100.0, -20.0, 120.0));
    // Where the pulse is over, the curve lies on zero.
    let col = f.px(0.08, 0.0, 0.1).round() as u32;
    let row = top_in_column(&img, &f, X_COLOR, col).expect("no curve at 0.08 s");
    assert_near("zero line", f64::from(row) + 1.0, f.py(0.0, -20.0, 120.0));
    // Half-way up the rise, 50 g at 0.02 + 0.03/6 s: sin(pi/6) = 1/2.
    let col = f.px(0.025, 0.0, 0.1).round() as u32;
    let rows: Vec<u32> = (0..img.height)
        .filter(|&y| f.inside(col, y) && is_color(img.pixel(col, y).unwrap(), X_COLOR))
        .collect();
    assert!(!rows.is_empty(), "no curve at 0.025 s");
    let expected = f.py(50.0, -20.0, 120.0);
    assert!(
        rows.iter()
            .any(|&r| (f64::from(r) + 0.5 - expected).abs() <= PIXEL_TOL + 1.0),
        "at 0.025 s the curve is at rows {rows:?}, the data puts it at {expected}"
    );
}

#[test]
fn a_one_sample_spike_in_a_million_samples_survives_decimation() {
    let n = 1_000_000;
    let dt = 1e-7;
    let t = grid(n, dt);
    let spike = 612_345;
    let mut v: Vec<f64> = t.iter().map(|x| 5.0 * (x * 2000.0).sin()).collect();
    v[spike] = 100.0;
    let t_end = (n - 1) as f64 * dt;
    let chart = Chart::new("spike", "Linear acceleration")
        .with_series(Series::new("a", "g", &t, &v).with_color(X_COLOR))
        .with_y_range(-20.0, 120.0);
    let svg = chart_svg(&chart, CHART_SIZE).unwrap();
    // Decimated: a few points per pixel column, not a million.
    assert!(
        svg.as_str().len() < 200_000,
        "SVG of {} bytes",
        svg.as_str().len()
    );
    let img = rasterize(svg.as_str(), 1.0).unwrap();
    let f = frames(&img)[0];
    let (x, y) = apex(&pixels_of(&img, &f, X_COLOR));
    assert_near("spike time", x, f.px(t[spike], 0.0, t_end));
    assert_near("spike value", y, f.py(100.0, -20.0, 120.0));
}

#[test]
fn log_axis_places_decades_evenly() {
    // 0.1 for the first half, 10 for the second, on 1e-4 .. 1e2: six
    // decades, so 0.1 is 3/6 and 10 is 5/6 of the way up.
    let t = grid(101, 1e-3);
    let v: Vec<f64> = t
        .iter()
        .map(|&x| if x < 0.05 { 0.1 } else { 10.0 })
        .collect();
    let chart = Chart::new("log", "Residual")
        .with_series(Series::new("r", "g", &t, &v).with_color(Y_COLOR))
        .with_y_scale(YScale::Log)
        .with_y_range(1e-4, 1e2);
    let img = rasterize(chart_svg(&chart, CHART_SIZE).unwrap().as_str(), 1.0).unwrap();
    let f = frames(&img)[0];
    let (lo, hi) = (-4.0, 2.0);
    for (time, value) in [(0.02, 0.1f64), (0.08, 10.0)] {
        let col = f.px(time, 0.0, 0.1).round() as u32;
        let row = top_in_column(&img, &f, Y_COLOR, col).expect("curve missing");
        assert_near(
            &format!("{value} at {time} s"),
            f64::from(row) + 1.0,
            f.py(value.log10(), lo, hi),
        );
    }
}

#[test]
fn curves_outside_the_y_range_are_cut_not_flattened_on_the_frame() {
    // A 200 g pulse on a 0..100 axis: above 100 g nothing may be drawn, not
    // even along the top edge (plotters alone would clamp it there).
    let t = grid(1001, 1e-4);
    let v = half_sine(&t, 0.02, 0.06, 200.0);
    let chart = Chart::new("cut", "Linear acceleration")
        .with_series(Series::new("a", "g", &t, &v).with_color(X_COLOR))
        .with_y_range(-10.0, 100.0);
    let img = rasterize(chart_svg(&chart, CHART_SIZE).unwrap().as_str(), 1.0).unwrap();
    let f = frames(&img)[0];
    // The pulse exceeds 100 g where sin > 1/2: from 0.03 to 0.07 s.
    let (a, b) = (f.px(0.032, 0.0, 0.1), f.px(0.068, 0.0, 0.1));
    let top_band = f.top + 6.0;
    let on_top = pixels_of(&img, &f, X_COLOR)
        .into_iter()
        .filter(|&(x, y)| f64::from(x) > a && f64::from(x) < b && f64::from(y) < top_band)
        .count();
    assert_eq!(on_top, 0, "pixels of the curve along the top edge");
    // It is drawn up to where it leaves: at 100 g, t = 0.02 + 0.06/6 = 0.03 s.
    let col = f.px(0.0295, 0.0, 0.1).round() as u32;
    assert!(top_in_column(&img, &f, X_COLOR, col).is_some());
}

#[test]
fn a_band_is_shaded_between_its_bounds() {
    let t = grid(101, 1e-3);
    let v = vec![50.0; 101];
    let lo = vec![40.0; 101];
    let hi = vec![60.0; 101];
    let c = Z_COLOR;
    let chart = Chart::new("band", "Linear acceleration")
        .with_series(Series::new("a", "g", &t, &v).with_color(c).with_band(Band {
            lower: lo.as_slice().into(),
            upper: hi.as_slice().into(),
            label: Some("± 2σ".into()),
        }))
        .with_y_range(0.0, 100.0);
    let img = rasterize(chart_svg(&chart, CHART_SIZE).unwrap().as_str(), 1.0).unwrap();
    let f = frames(&img)[0];
    let col = f.px(0.05, 0.0, 0.1).round() as u32;
    let tinted = |v: f64| {
        let p = img.pixel(col, f.py(v, 0.0, 100.0).round() as u32).unwrap();
        // Translucent green over white: red falls, green stays high.
        p[0] < 230 && p[1] > 200
    };
    assert!(
        tinted(55.0) && tinted(45.0),
        "band not shaded inside 40..60"
    );
    assert!(!tinted(65.0) && !tinted(35.0), "band shaded outside 40..60");
}

struct Pulses {
    t: Vec<f64>,
    lin: [Vec<f64>; 3],
    acc: [Vec<f64>; 3],
    vel: [Vec<f64>; 3],
}

/// All nine traces as half-sines on 0.02..0.04 s (peak at 0.03 s) with the
/// given peaks; angular velocity the same shapes in rad/s.
fn pulses() -> Pulses {
    let t = grid(1001, 1e-4);
    let hs = |p| half_sine(&t, 0.02, 0.02, p);
    Pulses {
        lin: [hs(80.0), hs(40.0), hs(20.0)],
        acc: [hs(3000.0), hs(2000.0), hs(1000.0)],
        vel: [hs(30.0), hs(-20.0), hs(10.0)],
        t,
    }
}

fn traces(p: &Pulses) -> TestTraces<'_> {
    TestTraces {
        title: "six",
        times: &p.t,
        linear_g: [&p.lin[0], &p.lin[1], &p.lin[2]],
        angular_acc: [&p.acc[0], &p.acc[1], &p.acc[2]],
        angular_vel: [&p.vel[0], &p.vel[1], &p.vel[2]],
    }
}

#[test]
fn six_panels_put_each_peak_at_its_time_and_the_resultant_above_its_components() {
    let p = pulses();
    let img = rasterize(six_panel_svg(&traces(&p), None).unwrap().as_str(), 1.0).unwrap();
    let f = frames(&img);
    assert_eq!(f.len(), 6, "six plots: {f:?}");
    // Row by row: x | y, z | resultant, angular acceleration | velocity.
    let t_end = 0.1;
    let checks = [
        (0, X_COLOR),
        (1, Y_COLOR),
        (2, Z_COLOR),
        (3, RESULTANT_COLOR),
        (4, RESULTANT_COLOR),
    ];
    for (panel, c) in checks {
        let (x, _) = apex(&pixels_of(&img, &f[panel], c));
        assert_near(
            &format!("panel {panel} peak time"),
            x,
            f[panel].px(0.03, 0.0, t_end),
        );
    }

    // Angular acceleration, components and resultant on one axis. Heights
    // above the zero line (where every curve lies after the pulse) are in
    // proportion to the values: resultant sqrt(3000² + 2000² + 1000²).
    let g = f[4];
    let zero_col = g.px(0.08, 0.0, t_end).round() as u32;
    let zero = f64::from(top_in_column(&img, &g, RESULTANT_COLOR, zero_col).unwrap()) + 1.0;
    let peak_col = g.px(0.03, 0.0, t_end).round() as u32;
    let res_top = f64::from(top_in_column(&img, &g, RESULTANT_COLOR, peak_col).unwrap()) + 1.0;
    let x_top = f64::from(top_in_column(&img, &g, X_COLOR, peak_col).unwrap()) + 1.0;
    let r = (3000.0f64.powi(2) + 2000.0f64.powi(2) + 1000.0f64.powi(2)).sqrt();
    assert_near("x peak height", zero - x_top, (zero - res_top) * 3000.0 / r);
    // Everywhere in the pulse the resultant is drawn above each component.
    for k in 1..20 {
        let time = 0.02 + 0.001 * f64::from(k);
        let col = g.px(time, 0.0, t_end).round() as u32;
        let res = top_in_column(&img, &g, RESULTANT_COLOR, col).unwrap();
        for c in [X_COLOR, Y_COLOR, Z_COLOR] {
            if let Some(row) = top_in_column(&img, &g, c, col) {
                assert!(
                    res < row,
                    "at {time} s the resultant (row {res}) is not above {c:?} (row {row})"
                );
            }
        }
    }
}

#[test]
fn the_hic_window_and_peak_of_a_summary_are_drawn_where_they_say() {
    let p = pulses();
    let s = Summary {
        record: "six".into(),
        hic15: 500.0,
        hic15_t1: 0.025,
        hic15_t2: 0.035,
        hic36: f64::NAN,
        hic36_t1: f64::NAN,
        hic36_t2: f64::NAN,
        a_peak_g: (80.0f64.powi(2) + 40.0f64.powi(2) + 20.0f64.powi(2)).sqrt(),
        a_peak_t: 0.03,
        a3ms_g: f64::NAN,
        wdot_peak: f64::NAN,
        wdot_peak_t: f64::NAN,
        w_peak: f64::NAN,
        w_peak_t: f64::NAN,
        wx_peak: f64::NAN,
        wy_peak: f64::NAN,
        wz_peak: f64::NAN,
        bric: f64::NAN,
        damage: f64::NAN,
    };
    let svg = six_panel_svg(&traces(&p), Some(&s)).unwrap();
    let img = rasterize(svg.as_str(), 1.0).unwrap();
    let f = frames(&img);
    assert_eq!(f.len(), 6);
    let g = f[3];
    // Low in the plot, away from the curve: tinted inside 0.025..0.035 s,
    // white outside.
    let row = (g.bottom - 0.15 * (g.bottom - g.top)).round() as u32;
    let tint = |time: f64| {
        let px = img.pixel(g.px(time, 0.0, 0.1).round() as u32, row).unwrap();
        // Orange over white: blue drops most.
        i32::from(px[0]) - i32::from(px[2]) > 25
    };
    assert!(
        tint(0.0255) && tint(0.03) && tint(0.0345),
        "window not shaded inside"
    );
    assert!(
        !tint(0.0235) && !tint(0.0365) && !tint(0.07),
        "shaded outside the window"
    );
    // The tint test relies on an orange window: red well above blue.
    const { assert!(HIC15_COLOR.0 > HIC15_COLOR.2) };
    // The peak marker: a black disc on the resultant's apex. The disc hides
    // the apex, so the value-to-row scale is measured on the curve beside
    // it: the zero line after the pulse, and the curve 12 pixels left of
    // the peak (the label box is on the right), whose value the half-sine
    // gives.
    let r = s.a_peak_g;
    let zero_col = g.px(0.08, 0.0, 0.1).round() as u32;
    let zero = f64::from(top_in_column(&img, &g, RESULTANT_COLOR, zero_col).unwrap()) + 1.0;
    let cx = g.px(0.03, 0.0, 0.1);
    let c1 = cx.round() as u32 - 12;
    let t1 = (f64::from(c1) - g.left) / (g.right - g.left) * 0.1;
    let v1 = r * (PI * (t1 - 0.02) / 0.02).sin();
    let row1 = f64::from(top_in_column(&img, &g, RESULTANT_COLOR, c1).unwrap()) + 1.0;
    let expected_row = zero - r * (zero - row1) / v1;
    // Black pixels near the peak's column (the label's text starts further
    // right).
    let disc: Vec<(u32, u32)> = (0..img.height)
        .flat_map(|y| (0..img.width).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            g.inside(x, y) && (f64::from(x) - cx).abs() <= 9.0 && is_black(img.pixel(x, y).unwrap())
        })
        .collect();
    assert!(
        disc.len() >= 30,
        "no marker disc: {} black pixels",
        disc.len()
    );
    assert_near("marker time", mean(disc.iter().map(|p| p.0)) + 0.5, cx);
    assert_near(
        "marker value",
        mean(disc.iter().map(|p| p.1)) + 0.5,
        expected_row,
    );
}

#[test]
fn text_is_drawn_with_the_shipped_font_and_falls_back_in_browsers() {
    // resvg is given no system font at all, only the embedded one: a title
    // that shows as dark pixels proves the text was drawn with it.
    let t = grid(11, 0.01);
    let v = vec![1.0; 11];
    let chart = Chart::new("MMMMMMMMMM", "q").with_series(Series::new("a", "g", &t, &v));
    let svg = chart_svg(&chart, CHART_SIZE).unwrap();
    let img = rasterize(svg.as_str(), 1.0).unwrap();
    // The title is centred at the top, 22 px plotters size (about 18 px
    // glyphs) from row 8: ten capital Ms cover some 150 px.
    let cx = CHART_SIZE.width / 2;
    let dark = (8..34)
        .flat_map(|y| (cx - 70..cx + 70).map(move |x| (x, y)))
        .filter(|&(x, y)| img.pixel(x, y).unwrap()[0] < 100)
        .count();
    assert!(dark > 400, "title not drawn: {dark} dark pixels");
    // A browser without Liberation Sans takes its metric twins, then any
    // sans-serif font.
    assert!(svg
        .as_str()
        .contains("font-family=\"Liberation Sans, Arial, Helvetica, sans-serif\""));
}

/// A pixel of a reference level: a dark grey, well apart from the frame's
/// black, the grid's light grey and the palette's colours (r = g = b).
fn is_level_grey(p: [u8; 4]) -> bool {
    p[0] == p[1] && p[1] == p[2] && (0x40..=0x70).contains(&p[0])
}

#[test]
fn a_level_is_a_dashed_line_at_its_value_and_a_band_is_shaded_between_its_ends() {
    let t = grid(101, 1e-3);
    let v = half_sine(&t, 0.0, 0.1, 30.0);
    let chart = Chart::new("level", "Linear acceleration")
        .with_series(Series::new("a", "g", &t, &v).with_color(X_COLOR))
        .with_level(80.0, 80.0, "report: > 80 g")
        .with_level(50.0, 60.0, "report: 50 to 60 g")
        .with_y_range(0.0, 100.0);
    let img = rasterize(chart_svg(&chart, CHART_SIZE).unwrap().as_str(), 1.0).unwrap();
    let f = frames(&img)[0];
    let grey_in_row = |row: u32| {
        ((f.left as u32 + 2)..(f.right as u32 - 2))
            .filter(|&x| is_level_grey(img.pixel(x, row).unwrap()))
            .count()
    };
    let width = f.right - f.left;
    // The line's two rows straddle the value's boundary (a 2-pixel stroke
    // on whole pixels): dashes of 9 and gaps of 5 cover 9/14 of the width.
    let at = f.py(80.0, 0.0, 100.0).round() as u32;
    let covered = grey_in_row(at - 1).max(grey_in_row(at));
    let share = covered as f64 / width;
    assert!(
        (share - 9.0 / 14.0).abs() < 0.05,
        "the line at 80 g covers {share} of the row"
    );
    // Dashed: a run of grey is never longer than a dash.
    let row = if grey_in_row(at - 1) > grey_in_row(at) {
        at - 1
    } else {
        at
    };
    let mut run = 0;
    for x in (f.left as u32 + 2)..(f.right as u32 - 2) {
        run = if is_level_grey(img.pixel(x, row).unwrap()) {
            run + 1
        } else {
            0
        };
        assert!(run <= 10, "a dash longer than 9 pixels at column {x}");
    }
    // Nothing of it a few pixels off the value.
    assert_eq!(grey_in_row(at + 4) + grey_in_row(at - 5), 0);
    // The band: both edges dashed, the inside tinted grey, outside white.
    for edge in [50.0, 60.0] {
        let at = f.py(edge, 0.0, 100.0).round() as u32;
        assert!(
            grey_in_row(at - 1).max(grey_in_row(at)) as f64 > 0.5 * width,
            "no dashed edge at {edge} g"
        );
    }
    let col = f.px(0.093, 0.0, 0.1).round() as u32;
    let inside = img
        .pixel(col, f.py(55.0, 0.0, 100.0).round() as u32)
        .unwrap();
    let outside = img
        .pixel(col, f.py(70.0, 0.0, 100.0).round() as u32)
        .unwrap();
    assert!(
        inside[0] < 245 && inside[0] == inside[1] && inside[1] == inside[2],
        "band not shaded grey: {inside:?}"
    );
    assert_eq!(outside, [255, 255, 255, 255], "shaded outside the band");
}
