//! The correction kernel: a field run (rk4, cubic interpolation, streaming
//! window) over an in-memory record, and the laboratory model that makes it.
//!
//! `cargo bench -p nap-core --bench kernel`; figures in docs/PERFORMANCE.md.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nap_core::{
    field_run, lab_run, Coefficients, ErrorTerms, Interp, Method, Model, Pulse, PulseSet,
    SampleStream, SystemMatrices, TimeGrid, Vec3, Vec6,
};
use std::convert::Infallible;

const N: u64 = 100_000;

/// A package with every kind of error, so no coefficient is zero.
fn package() -> SystemMatrices {
    let mut t = ErrorTerms::perfect(1.5);
    for (i, row) in t.rows.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = 0.01 * ((i * 7 + j) as f64 * 0.37).sin();
        }
    }
    SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&t, Model::Exact))
}

fn record(sys: SystemMatrices, dt: f64) -> Vec<(f64, Vec6)> {
    let mut p = PulseSet::ZERO;
    p.angular = [Pulse::HalfSine {
        peak: 20_000.0,
        duration: 0.1,
    }; 3];
    p.linear_g[0] = Pulse::Sine {
        amplitude: 50.0,
        freq_hz: 20.0,
        phase: 0.0,
    };
    let grid = TimeGrid::new(0.0, (N - 1) as f64 * dt, dt).unwrap();
    lab_run(sys, p, grid, Vec3::zeros())
        .map(|s| {
            let s = s.unwrap();
            (s.time, s.measured)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let sys = package();
    let fm = sys.field().unwrap();
    let dt = 1e-5;
    let rec = record(sys, dt);
    let mut g = c.benchmark_group("kernel");
    g.throughput(Throughput::Elements(N));
    for (name, method, interp) in [
        ("rk4-cubic", Method::Rk4, Interp::Cubic),
        ("rk4-quintic", Method::Rk4, Interp::Quintic),
        ("euler-cubic", Method::Euler, Interp::Cubic),
    ] {
        g.bench_with_input(BenchmarkId::new("field", name), &rec, |b, rec| {
            b.iter(|| {
                let src = rec.iter().map(|s| Ok::<_, Infallible>(*s));
                let stream = SampleStream::new(src, interp);
                let grid = TimeGrid::open(0.0, dt).unwrap();
                let mut acc = 0.0;
                for s in field_run(fm, stream, grid, method, Vec3::zeros()) {
                    acc += s.unwrap().truth[3];
                }
                black_box(acc)
            })
        });
    }
    g.bench_function("lab/halfsine", |b| {
        b.iter(|| {
            let mut p = PulseSet::ZERO;
            p.angular = [Pulse::HalfSine {
                peak: 20_000.0,
                duration: 0.1,
            }; 3];
            let grid = TimeGrid::new(0.0, (N - 1) as f64 * dt, dt).unwrap();
            let mut acc = 0.0;
            for s in lab_run(sys, p, grid, Vec3::zeros()) {
                acc += s.unwrap().measured[3];
            }
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
