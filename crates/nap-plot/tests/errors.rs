//! Bad input gives a typed error naming the chart and the series, and no
//! picture (`nap_plot::PlotError`): an empty series, NaN, a time range with
//! no data, and the other ways a chart can be wrong.

use nap_plot::{
    chart_svg, page_svg, rasterize, six_panel, svg_to_png, Band, Chart, Page, PlotError, Series,
    Size, TestTraces, YScale, CHART_SIZE, PANEL_SIZE,
};

fn t4() -> Vec<f64> {
    vec![0.0, 0.1, 0.2, 0.3]
}

fn err(chart: &Chart) -> PlotError {
    chart_svg(chart, CHART_SIZE).expect_err("bad input was drawn")
}

#[test]
fn an_empty_series_is_refused() {
    let chart = Chart::new("c", "q").with_series(Series::new("empty", "g", &[], &[]));
    assert_eq!(
        err(&chart),
        PlotError::EmptySeries {
            chart: "c".into(),
            series: "empty".into()
        }
    );
    assert_eq!(
        err(&Chart::new("c", "q")),
        PlotError::NoSeries { chart: "c".into() }
    );
}

#[test]
fn nan_and_infinity_are_refused_with_their_index() {
    let t = t4();
    let v = [1.0, 2.0, f64::NAN, 4.0];
    let e = err(&Chart::new("c", "q").with_series(Series::new("s", "g", &t, &v)));
    match e {
        PlotError::NonFinite {
            what, index, value, ..
        } => {
            assert_eq!((what, index), ("value", 2));
            assert!(value.is_nan());
        }
        other => panic!("{other:?}"),
    }
    let bad_t = [0.0, f64::INFINITY, 0.2, 0.3];
    let v = [1.0; 4];
    let e = err(&Chart::new("c", "q").with_series(Series::new("s", "g", &bad_t, &v)));
    assert!(
        matches!(
            e,
            PlotError::NonFinite {
                what: "time",
                index: 1,
                ..
            }
        ),
        "{e:?}"
    );
    // In a band too.
    let lo = [0.0, 0.0, f64::NAN, 0.0];
    let e = err(
        &Chart::new("c", "q").with_series(Series::new("s", "g", &t, &v).with_band(Band {
            lower: lo.as_slice().into(),
            upper: v.as_slice().into(),
            label: None,
        })),
    );
    assert!(
        matches!(
            e,
            PlotError::NonFinite {
                what: "band lower",
                index: 2,
                ..
            }
        ),
        "{e:?}"
    );
    // The message names chart, series, sample and value.
    let msg = PlotError::NonFinite {
        chart: "Test 6".into(),
        series: "rk4".into(),
        what: "value",
        index: 2,
        value: f64::NAN,
    }
    .to_string();
    assert_eq!(
        msg,
        "chart \"Test 6\", series \"rk4\": value at sample 2 is NaN, not a finite number"
    );
}

#[test]
fn a_time_range_without_samples_is_refused() {
    let t = t4();
    let v = [1.0; 4];
    let chart = Chart::new("c", "q")
        .with_series(Series::new("s", "g", &t, &v))
        .with_x_range(5.0, 6.0);
    assert_eq!(
        err(&chart),
        PlotError::NoDataInRange {
            chart: "c".into(),
            lo: 5.0,
            hi: 6.0
        }
    );
    // Between two samples, with none inside: still no data.
    let chart = Chart::new("c", "q")
        .with_series(Series::new("s", "g", &t, &v))
        .with_x_range(0.11, 0.19);
    assert!(matches!(err(&chart), PlotError::NoDataInRange { .. }));
}

#[test]
fn reversed_or_empty_ranges_are_refused() {
    let t = t4();
    let v = [1.0; 4];
    let s = || Series::new("s", "g", &t, &v);
    for chart in [
        Chart::new("c", "q").with_series(s()).with_x_range(0.3, 0.1),
        Chart::new("c", "q").with_series(s()).with_x_range(0.1, 0.1),
        Chart::new("c", "q")
            .with_series(s())
            .with_y_range(0.0, f64::NAN),
        Chart::new("c", "q")
            .with_series(s())
            .with_y_scale(YScale::Log)
            .with_y_range(0.0, 1.0),
    ] {
        assert!(
            matches!(err(&chart), PlotError::BadRange { .. }),
            "{chart:?}"
        );
    }
}

#[test]
fn lengths_order_and_units_are_checked() {
    let t = t4();
    let short = [1.0; 3];
    let e = err(&Chart::new("c", "q").with_series(Series::new("s", "g", &t, &short)));
    assert_eq!(
        e,
        PlotError::LengthMismatch {
            chart: "c".into(),
            series: "s".into(),
            what: "values",
            times: 4,
            found: 3
        }
    );
    let back = [0.0, 0.2, 0.1, 0.3];
    let v = [1.0; 4];
    let e = err(&Chart::new("c", "q").with_series(Series::new("s", "g", &back, &v)));
    assert!(
        matches!(e, PlotError::TimesDecreasing { index: 2, .. }),
        "{e:?}"
    );
    let e = err(&Chart::new("c", "q")
        .with_series(Series::new("a", "g", &t, &v))
        .with_series(Series::new("w", "rad/s", &t, &v)));
    assert_eq!(
        e,
        PlotError::MixedUnits {
            chart: "c".into(),
            series: "w".into(),
            unit: "rad/s".into(),
            expected: "g".into()
        }
    );
}

#[test]
fn a_log_axis_needs_a_positive_value() {
    let t = t4();
    let v = [0.0, -1.0, 0.0, -2.0];
    let e = err(&Chart::new("c", "q")
        .with_series(Series::new("s", "g", &t, &v))
        .with_y_scale(YScale::Log));
    assert_eq!(
        e,
        PlotError::NoPositiveValue {
            chart: "c".into(),
            series: "s".into()
        }
    );
    // Zeros among positive values are gaps, not errors.
    let v = [0.0, 1.0, 0.0, 2.0];
    let chart = Chart::new("c", "q")
        .with_series(Series::new("s", "g", &t, &v))
        .with_y_scale(YScale::Log);
    assert!(chart_svg(&chart, CHART_SIZE).is_ok());
}

#[test]
fn bad_annotations_and_layouts_are_refused() {
    let t = t4();
    let v = [1.0; 4];
    let s = || Series::new("s", "g", &t, &v);
    let e = err(&Chart::new("c", "q")
        .with_series(s())
        .with_window(0.2, 0.1, "HIC15"));
    assert!(
        matches!(e, PlotError::BadAnnotation { what: "window", .. }),
        "{e:?}"
    );
    let e = err(&Chart::new("c", "q")
        .with_series(s())
        .with_marker(f64::NAN, 1.0, "m"));
    assert!(
        matches!(e, PlotError::BadAnnotation { what: "marker", .. }),
        "{e:?}"
    );
    let tiny = Size {
        width: 10,
        height: 10,
    };
    let chart = Chart::new("c", "q").with_series(s());
    assert!(matches!(
        chart_svg(&chart, tiny),
        Err(PlotError::BadLayout { .. })
    ));
    let page = Page {
        title: "p".into(),
        columns: 0,
        panel: PANEL_SIZE,
        charts: vec![chart.clone()],
    };
    assert!(matches!(page_svg(&page), Err(PlotError::BadLayout { .. })));
    // One bad chart spoils the page: no page with a hole in it.
    let page = Page {
        title: "p".into(),
        columns: 2,
        panel: PANEL_SIZE,
        charts: vec![chart, Chart::new("empty", "q")],
    };
    assert_eq!(
        page_svg(&page),
        Err(PlotError::NoSeries {
            chart: "empty".into()
        })
    );
}

#[test]
fn six_traces_must_match_the_times() {
    let t = t4();
    let v = [1.0; 4];
    let short = [1.0; 3];
    let traces = TestTraces {
        title: "T1",
        times: &t,
        linear_g: [&v, &v, &v],
        angular_acc: [&v, &short, &v],
        angular_vel: [&v, &v, &v],
    };
    assert_eq!(
        six_panel(&traces, None).map(|_| ()),
        Err(PlotError::TraceLength {
            test: "T1".into(),
            trace: "angular acceleration y",
            times: 4,
            found: 3
        })
    );
}

#[test]
fn unreadable_svg_and_bad_scales_are_refused() {
    assert!(matches!(svg_to_png("<svg", 1.0), Err(PlotError::Svg(_))));
    let t = t4();
    let v = [1.0; 4];
    let svg = chart_svg(
        &Chart::new("c", "q").with_series(Series::new("s", "g", &t, &v)),
        CHART_SIZE,
    )
    .unwrap();
    for scale in [0.0, -1.0, f32::NAN, 100.0] {
        assert!(
            matches!(
                rasterize(svg.as_str(), scale),
                Err(PlotError::BadLayout { .. })
            ),
            "scale {scale}"
        );
    }
}
