//! Long records: a chart of 10^6 samples (drawn in well under a second,
//! docs/PERFORMANCE.md). Three stages: the min/max decimation alone, the whole SVG
//! (checks, decimation, drawing), and the SVG plus its PNG.
//!
//! `cargo bench -p nap-plot --bench decimate`.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use nap_plot::{chart_svg, six_panel_svg, svg_to_png, Chart, Series, TestTraces, CHART_SIZE};

const N: usize = 1_000_000;

/// A 10 kHz-sampled-looking record: a pulse with noise-like ripple, so every
/// pixel column has a real min and max to find.
fn record() -> (Vec<f64>, Vec<f64>) {
    let dt = 1e-6;
    let t: Vec<f64> = (0..N).map(|i| i as f64 * dt).collect();
    let v: Vec<f64> = t
        .iter()
        .map(|&x| 80.0 * (std::f64::consts::PI * x).sin() + 3.0 * (x * 91_000.0).sin())
        .collect();
    (t, v)
}

fn bench(c: &mut Criterion) {
    let (t, v) = record();
    let mut g = c.benchmark_group("1e6 samples");
    g.sample_size(10);
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("decimate", |b| {
        b.iter(|| nap_plot::bench_decimate(black_box(&t), black_box(&v), 800))
    });
    let chart =
        Chart::new("long record", "Linear acceleration").with_series(Series::new("x", "g", &t, &v));
    g.bench_function("chart_svg", |b| {
        b.iter(|| chart_svg(black_box(&chart), CHART_SIZE).unwrap())
    });
    g.bench_function("chart_svg+png", |b| {
        b.iter(|| {
            let svg = chart_svg(black_box(&chart), CHART_SIZE).unwrap();
            svg_to_png(svg.as_str(), 1.0).unwrap()
        })
    });
    // The six-panel page: nine traces of 10^6 samples and three resultants.
    let traces = TestTraces {
        title: "long test",
        times: &t,
        linear_g: [&v, &v, &v],
        angular_acc: [&v, &v, &v],
        angular_vel: [&v, &v, &v],
    };
    g.throughput(Throughput::Elements(9 * N as u64));
    g.bench_function("six_panel_svg", |b| {
        b.iter(|| six_panel_svg(black_box(&traces), None).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
