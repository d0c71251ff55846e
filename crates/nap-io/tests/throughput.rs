//! Throughput of the trace writer and readers. Not a timed assertion (that
//! would fail on a busy machine); run by hand and read the numbers:
//!
//! `cargo test --release -p nap-io --test tests -- throughput:: --ignored --nocapture`

use nap_core::{TraceSample, Vec3, Vec6};
use nap_io::{RawTraceReader, ReportHeader, TraceFormat, TraceReader, TraceWriter};
use std::time::Instant;

const ROWS: usize = 1_000_000;

/// Samples with values of realistic length (15-17 significant digits), as a
/// lab or field run produces them; with `short`, rounded to four decimals
/// (as measured channels often are), which shows the format's own cost.
fn samples_of(short: bool) -> impl Iterator<Item = TraceSample> {
    (0..ROWS)
        .map(move |i| {
            let t = i as f64 * 1e-4;
            let s = (t * 157.0).sin();
            let s = if short { (s * 1e4).round() / 1e4 } else { s };
            TraceSample {
                time: t,
                w: Vec3::new(s * 1.7, s * -2.3, s * 0.9),
                truth: Vec6::new(
                    s * 1234.5,
                    s * -987.6,
                    s * 55.5,
                    s * 3860.89,
                    s * -0.7,
                    s * 1e-3,
                ),
                measured: Vec6::new(
                    s * 1234.7,
                    s * -987.1,
                    s * 55.9,
                    s * 3861.0,
                    s * -0.69,
                    s * 2e-3,
                ),
            }
        })
        .map(move |mut x| {
            if short {
                // Round the products too, and keep time exact.
                let r = |v: f64| (v * 1e4).round() / 1e4;
                x.w = x.w.map(r);
                x.truth = x.truth.map(r);
                x.measured = x.measured.map(r);
            }
            x
        })
}

fn samples() -> impl Iterator<Item = TraceSample> {
    samples_of(false)
}

#[test]
#[ignore]
fn trace_throughput() {
    let header = ReportHeader::new(0.0, 1e-4, 100.0, nap_core::Arms::equal(1.5));
    for (format, short) in [
        (TraceFormat::Csv, false),
        (TraceFormat::Report, false),
        (TraceFormat::Csv, true),
    ] {
        let input: Vec<TraceSample> = samples_of(short).collect();
        // Touch the pages first so the first run does not pay for them.
        let mut buf = vec![0u8; 400 << 20];
        buf.clear();
        let mut w = TraceWriter::new(buf, format, &header).unwrap();
        let t0 = Instant::now();
        for s in &input {
            w.write(s).unwrap();
        }
        let buf = w.finish().unwrap();
        let dt = t0.elapsed().as_secs_f64();
        let format = format!("{format:?}{}", if short { " (short values)" } else { "" });
        println!(
            "{format} write: {:.2} M rows/s ({:.0} MB/s)",
            ROWS as f64 / dt / 1e6,
            buf.len() as f64 / dt / 1e6
        );

        let t0 = Instant::now();
        let mut n = 0;
        let mut v = [0.0; 16];
        let mut r = RawTraceReader::new(&buf[..], "bench").unwrap();
        while r.read_values(&mut v).unwrap() {
            n += 1;
        }
        let dt = t0.elapsed().as_secs_f64();
        assert_eq!(n, ROWS);
        println!(
            "{format} raw read: {:.2} M rows/s ({:.0} MB/s)",
            ROWS as f64 / dt / 1e6,
            buf.len() as f64 / dt / 1e6
        );

        let t0 = Instant::now();
        let mut n = 0;
        for s in TraceReader::new(&buf[..], "bench").unwrap() {
            std::hint::black_box(s.unwrap());
            n += 1;
        }
        let dt = t0.elapsed().as_secs_f64();
        assert_eq!(n, ROWS);
        println!(
            "{format} sample read: {:.2} M rows/s",
            ROWS as f64 / dt / 1e6
        );
    }
}

/// The floor under the trace numbers: ryu and `str::parse` alone on the same
/// values, to tell the format's overhead from the number conversion's.
#[test]
#[ignore]
fn number_conversion_floor() {
    let vals: Vec<f64> = samples().flat_map(|s| nap_io::file_values(&s)).collect();
    let mut buf = ryu::Buffer::new();
    let mut text = Vec::with_capacity(vals.len() * 20);
    let t0 = Instant::now();
    for &v in &vals {
        text.extend_from_slice(buf.format_finite(v).as_bytes());
        text.push(b',');
    }
    let dt = t0.elapsed().as_secs_f64();
    println!("ryu only: {:.2} M rows/s", ROWS as f64 / dt / 1e6);
    let s = std::str::from_utf8(&text).unwrap();
    let t0 = Instant::now();
    let mut sum = 0.0;
    for tok in s.split(',') {
        if let Ok(v) = tok.parse::<f64>() {
            sum += v;
        }
    }
    let dt = t0.elapsed().as_secs_f64();
    println!("parse only: {:.2} M rows/s ({sum})", ROWS as f64 / dt / 1e6);
}
