//! The streaming interpolation: exact for polynomials of its degree
//! everywhere in the record, its ends included, and strict about range.

use nap_core::{Interp, SampleStream, StreamError, Vec6};
use std::convert::Infallible;

fn record(
    n: usize,
    dt: f64,
    f: impl Fn(f64) -> f64 + 'static,
) -> impl Iterator<Item = Result<(f64, Vec6), Infallible>> {
    (0..n).map(move |i| {
        let t = i as f64 * dt;
        Ok((t, Vec6::repeat(f(t))))
    })
}

/// Every midpoint, the first and last intervals included, for a polynomial
/// of the stencil's degree.
fn exact_for_degree(interp: Interp, degree: i32) {
    let f = move |t: f64| {
        (0..=degree)
            .map(|k| (k as f64 + 1.0) * t.powi(k))
            .sum::<f64>()
    };
    let mut s = SampleStream::new(record(12, 0.1, f), interp);
    for i in 0..11 {
        let t = (i as f64 + 0.5) * 0.1;
        let v = s.value(t).unwrap()[0];
        assert!(
            (v - f(t)).abs() <= 1e-12 * f(t).abs(),
            "{interp:?} at {t}: {v} vs {}",
            f(t)
        );
        // A sample time gives the sample itself.
        let t1 = (i + 1) as f64 * 0.1;
        assert_eq!(s.value(t1).unwrap()[0], f(t1));
    }
}

#[test]
fn cubic_stencil_is_full_at_the_record_start() {
    // Regression: the first interval once fell back to a quadratic because
    // only two samples ahead were read before interpolating.
    exact_for_degree(Interp::Cubic, 3);
}

#[test]
fn quintic_is_exact_for_quintics() {
    exact_for_degree(Interp::Quintic, 5);
}

#[test]
fn linear_is_exact_for_lines() {
    exact_for_degree(Interp::Linear, 1);
}

#[test]
fn uneven_samples_are_interpolated_through_their_own_times() {
    let times = [0.0, 0.07, 0.1, 0.19, 0.3, 0.33, 0.5];
    let f = |t: f64| 2.0 * t * t * t - t + 4.0;
    let src = times
        .iter()
        .map(move |&t| Ok::<_, Infallible>((t, Vec6::repeat(f(t)))));
    let mut s = SampleStream::new(src, Interp::Cubic);
    for t in [0.01, 0.08, 0.15, 0.25, 0.31, 0.4, 0.49] {
        let v = s.value(t).unwrap()[0];
        assert!((v - f(t)).abs() < 1e-12, "{t}");
    }
}

#[test]
fn times_outside_the_record_are_errors() {
    let mut s = SampleStream::new(record(5, 0.1, |t| t), Interp::Cubic);
    assert!(matches!(
        s.value(-0.05),
        Err(StreamError::OutOfRange { .. })
    ));
    let mut s = SampleStream::new(record(5, 0.1, |t| t), Interp::Cubic);
    assert!(s.value(0.4).is_ok());
    assert!(matches!(s.value(0.41), Err(StreamError::OutOfRange { .. })));
}

#[test]
fn a_time_that_does_not_increase_is_an_error() {
    let src = [0.0, 0.1, 0.1, 0.2]
        .into_iter()
        .map(|t| Ok::<_, Infallible>((t, Vec6::zeros())));
    let mut s = SampleStream::new(src, Interp::Cubic);
    assert!(matches!(
        s.value(0.05),
        Err(StreamError::NotIncreasing { index: 2, .. })
    ));
}

#[test]
fn an_empty_record_is_an_error() {
    let mut s = SampleStream::new(record(0, 0.1, |t| t), Interp::Cubic);
    assert!(matches!(s.value(0.0), Err(StreamError::Empty)));
}
