//! Criteria and the CFC filter on 1,000,000-sample records.
//!
//! `cargo bench -p nap-core --bench criteria`; the target
//! (docs/PERFORMANCE.md) is the summary of a 1e6-sample record in <= 0.5 s. Two records:
//!
//! - `impact-100kHz`: 10 s at 100 kHz, quiet (a couple of g of noise) but
//!   for one head impact (a 10 ms, 80 g linear half-sine, angular pulses
//!   about all three axes): a lab record; HIC36 spans 3600 samples.
//! - `busy-10kHz`: 100 s at 10 kHz, high everywhere (50 g +- 40 g at
//!   20 Hz): the worst case for HIC's pruning, the full O(N W) search
//!   with W = 150 and 360 samples.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use nap_core::criteria::{a3ms, damage, hic, summarize, SummaryOptions, HIC36_WINDOW};
use nap_core::filter::{CfcFilter, Standard};
use nap_core::Vec3;
use std::f64::consts::PI;

const N: usize = 1_000_000;

/// Deterministic noise in [-1, 1) (a linear congruential generator).
fn noise(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

struct Record {
    t: Vec<f64>,
    lin: Vec<Vec3>,
    wdot: Vec<Vec3>,
    w: Vec<Vec3>,
}

fn impact_100khz() -> Record {
    let dt = 1e-5;
    let mut s = 1u64;
    let t: Vec<f64> = (0..N).map(|i| i as f64 * dt).collect();
    let hs = |t: f64, t0: f64, dur: f64, peak: f64| {
        if t >= t0 && t <= t0 + dur {
            peak * (PI * (t - t0) / dur).sin()
        } else {
            0.0
        }
    };
    let mut lin = Vec::with_capacity(N);
    let mut wdot = Vec::with_capacity(N);
    let mut w = Vec::with_capacity(N);
    for &t in &t {
        let a = hs(t, 3.0, 0.010, 80.0);
        lin.push(Vec3::new(
            0.6 * a + noise(&mut s),
            noise(&mut s),
            0.8 * a + noise(&mut s),
        ));
        let p = [
            hs(t, 3.0, 0.012, 4000.0),
            hs(t, 3.001, 0.015, -6000.0),
            hs(t, 3.002, 0.010, 2500.0),
        ];
        wdot.push(
            Vec3::new(p[0], p[1], p[2])
                + Vec3::new(noise(&mut s), noise(&mut s), noise(&mut s)) * 50.0,
        );
        let tau = (t - 3.0).clamp(0.0, 0.012);
        w.push(Vec3::new(
            4000.0 * 0.012 / PI * (1.0 - (PI * tau / 0.012).cos()),
            0.0,
            0.0,
        ));
    }
    Record { t, lin, wdot, w }
}

fn busy_10khz() -> Record {
    let dt = 1e-4;
    let mut s = 7u64;
    let t: Vec<f64> = (0..N).map(|i| i as f64 * dt).collect();
    let lin = t
        .iter()
        .map(|&t| {
            Vec3::new(
                50.0 + 40.0 * (2.0 * PI * 20.0 * t).sin() + noise(&mut s),
                noise(&mut s),
                noise(&mut s),
            )
        })
        .collect();
    let wdot = t
        .iter()
        .map(|&t| Vec3::new(0.0, 3000.0 * (2.0 * PI * 20.0 * t).sin(), 0.0))
        .collect();
    let w = t
        .iter()
        .map(|&t| {
            Vec3::new(
                0.0,
                -3000.0 / (2.0 * PI * 20.0) * (2.0 * PI * 20.0 * t).cos(),
                0.0,
            )
        })
        .collect();
    Record { t, lin, wdot, w }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("criteria");
    g.sample_size(10);
    g.throughput(Throughput::Elements(N as u64));
    for (name, rec) in [
        ("impact-100kHz", impact_100khz()),
        ("busy-10kHz", busy_10khz()),
    ] {
        let opts = SummaryOptions::default();
        g.bench_function(format!("summary/{name}"), |b| {
            b.iter(|| {
                black_box(summarize("r", &rec.t, &rec.lin, &rec.wdot, &rec.w, &opts).unwrap())
            })
        });
        let a: Vec<f64> = rec.lin.iter().map(|v| v.norm()).collect();
        g.bench_function(format!("hic36/{name}"), |b| {
            b.iter(|| black_box(hic(&rec.t, &a, HIC36_WINDOW).unwrap()))
        });
        g.bench_function(format!("a3ms/{name}"), |b| {
            b.iter(|| black_box(a3ms(&rec.t, &a).unwrap()))
        });
        g.bench_function(format!("damage/{name}"), |b| {
            b.iter(|| black_box(damage(&rec.t, &rec.wdot).unwrap()))
        });
        let dt = rec.t[1] - rec.t[0];
        let cfc = CfcFilter::new(1000.0, dt, Standard::J211).unwrap();
        let x: Vec<f64> = rec.lin.iter().map(|v| v.x).collect();
        g.bench_function(format!("cfc1000/{name}"), |b| {
            b.iter(|| black_box(cfc.apply(&x).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
