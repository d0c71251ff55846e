//! Times Monte Carlo bands (the speed target of docs/PERFORMANCE.md: 1,000
//! draws on a 1e5-sample record in <= 30 s):
//! `cargo run --release -p nap-core --example bands_speed [DRAWS] [SAMPLES]`.

use nap_core::bands::monte_carlo_bands;
use nap_core::uncertainty::{first_order, SensorTolerance, Tolerances};
use nap_core::{
    lab_run, Arms, Coefficients, Interp, Method, Model, Pulse, PulseSet, SampleStream,
    SystemMatrices, TimeGrid, Vec3, Vec6,
};
use std::convert::Infallible;
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let draws: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1000);
    let samples: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    // Test 7's motion (2,000 rad/s^2 half-sines of 0.1 s about x, y, z) on a
    // package drawn from Appendix A's tolerances, sampled `samples` times
    // over 0.1 s; bands from the tolerances' first-order covariance.
    let dt = 0.1 / (samples - 1) as f64;
    let grid = TimeGrid::new(0.0, 0.1, dt).expect("grid");
    let hs = Pulse::HalfSine {
        peak: 2_000.0,
        duration: 0.1,
    };
    let motion = PulseSet {
        angular: [hs; 3],
        linear_g: [Pulse::ZERO; 3],
    };
    let tol = Tolerances::uniform(SensorTolerance::APPENDIX_A, Arms::equal(1.5));
    let terms = tol.draw(&mut nap_core::calib::Normal::new(1));
    let sys =
        SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&terms, Model::Exact));
    let rec: Vec<(f64, Vec6)> = lab_run(sys, motion, grid, Vec3::zeros())
        .map(|s| s.map(|s| (s.time, s.measured)).expect("lab"))
        .collect();
    let cov = first_order(&tol, Model::Exact).expect("covariance");
    let t0 = Instant::now();
    let b = monte_carlo_bands(
        &cov,
        SampleStream::new(rec.iter().map(|s| Ok::<_, Infallible>(*s)), Interp::Cubic),
        grid,
        Method::Rk4,
        Vec3::zeros(),
        draws,
        1,
    )
    .expect("bands");
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "{draws} draws x {} samples on {} threads: {secs:.2} s ({:.1} M sample-corrections/s); sd(wdot_x) at the peak {:.1} rad/s^2",
        b.samples.len(),
        rayon::current_num_threads(),
        (draws + 1) as f64 * b.samples.len() as f64 / secs / 1e6,
        b.samples[b.samples.len() / 2].sd[0]
    );
}
