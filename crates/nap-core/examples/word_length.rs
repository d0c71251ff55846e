//! Does f64 change a conclusion of Appendix A Section 4, whose runs used
//! "about 35 significant figures"? The same Euler field runs in f64 (what
//! napfld runs) and in double-double (`nap_core::dd`, about 32 digits), on
//! the cases scripts/appendix-a-studies.sh runs through the tools; prints a
//! Markdown table for docs/VERIFICATION.md.
//!
//!     cargo run --release -p nap-core --example word_length

use nap_core::dd::{euler_dd, euler_f64};
use nap_core::layout::{Builtin, Layout};
use nap_core::signal::Signal;
use nap_core::system::FieldMatrices;
use nap_core::{
    lab_run, Arms, Coefficients, ErrorTerms, Model, SystemMatrices, TimeGrid, Vec3, Vec6,
};
use std::convert::Infallible;

/// The estimator: a perfect package's field matrices.
fn perfect(b: Builtin) -> FieldMatrices {
    let t = ErrorTerms::perfect_of(Layout::of(b), Arms::equal(4.0));
    SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&t, Model::Exact))
        .field()
        .expect("a perfect package inverts")
}

/// Every sensitivity +-`size`, signs from the linear congruential generator
/// of scripts/appendix-a-studies.sh (`pattern`), seeded alike.
fn pattern(b: Builtin, seed: u64, size: f64) -> ErrorTerms {
    let mut t = ErrorTerms::perfect_of(Layout::of(b), Arms::equal(4.0));
    let mut x = seed;
    for row in t.rows.iter_mut() {
        for v in row[1..4].iter_mut() {
            x = (x * 16807) % 2147483647;
            *v = if x > 1073741823 { size } else { -size };
        }
    }
    t
}

/// Figure A-4's sine about `axis` from 50 ms (the run starts there).
struct Sine(usize);

impl Signal for Sine {
    type Error = Infallible;
    fn at(&mut self, t: f64) -> Result<Vec6, Infallible> {
        let mut v = Vec6::zeros();
        v[self.0] = 11_580.0 * (2.0 * std::f64::consts::PI * 10.0 * t - std::f64::consts::PI).sin();
        Ok(v)
    }
}

/// The first time the estimated wdot_x leaves 115,800 rad/s^2 (or is not
/// a number).
fn blow_up(times: &[f64], est: &[Vec3]) -> Option<f64> {
    times
        .iter()
        .zip(est)
        .find(|(_, e)| {
            let off = e.x.abs();
            off.is_nan() || off > 115_800.0
        })
        .map(|(t, _)| *t)
}

fn main() {
    println!("| case | f64 | double-double | agreement |");
    println!("|---|---|---|---|");
    // Section 1: a constant 100 on each signal, 3-3-3, 1e-6 s, 1 s.
    let fm = perfect(Builtin::Coplanar333);
    let grid = TimeGrid::new(0.0, 1.0, 1e-6).expect("a grid");
    let times: Vec<f64> = (0..grid.len()).map(|i| grid.t(i)).collect();
    let m = vec![Vec6::new(100.0, 100.0, 100.0, 0.0, 0.0, 0.0); times.len()];
    let f = euler_f64(&fm, grid, &times, &m, &Vec3::zeros());
    let d = euler_dd(&fm, &times, &m, &Vec3::zeros());
    let (f, d) = (f[f.len() - 1], d[d.len() - 1]);
    println!(
        "| Section 1, 3-3-3, 100 rad/s² on each signal, step 1e-6 s, 10^6 steps: wdot_x, wdot_y after 1 s | {:.6}, {:.6} | {:.6}, {:.6} | {:.1e} relative |",
        f.x,
        f.y,
        d.x,
        d.y,
        (f - d).norm() / d.norm()
    );
    // Section 4.3: the unstable cases, 20 sign patterns each.
    for (b, axis, dt) in [
        (Builtin::Six321, 1, 1e-3),
        (Builtin::Six321, 1, 1e-4),
        (Builtin::Coplanar333, 2, 1e-3),
        (Builtin::Coplanar333, 2, 1e-4),
        (Builtin::Coplanar333, 1, 1e-3),
    ] {
        let fm = perfect(b);
        let grid = TimeGrid::new(0.05, 1.0, dt).expect("a grid");
        let times: Vec<f64> = (0..grid.len()).map(|i| grid.t(i)).collect();
        let (mut unstable, mut same, mut worst) = ((0, 0), 0, 0.0f64);
        for seed in 1..=20 {
            let sys = SystemMatrices::from_coefficients(&Coefficients::from_error_terms(
                &pattern(b, seed, 0.02),
                Model::Exact,
            ));
            let m: Vec<Vec6> = lab_run(sys, Sine(axis), grid, Vec3::zeros())
                .map(|s| match s {
                    Ok(s) => s.measured,
                    Err(never) => match never {},
                })
                .collect();
            let bf = blow_up(&times, &euler_f64(&fm, grid, &times, &m, &Vec3::zeros()));
            let bd = blow_up(&times, &euler_dd(&fm, &times, &m, &Vec3::zeros()));
            unstable.0 += usize::from(bf.is_some());
            unstable.1 += usize::from(bd.is_some());
            if bf.is_some() == bd.is_some() {
                same += 1;
            }
            if let (Some(a), Some(c)) = (bf, bd) {
                worst = worst.max((a - c).abs() / dt);
            }
        }
        println!(
            "| Section 4.3, {}, sine about {}, step {dt:e} s, 20 sign patterns of 2 % | {} unstable | {} unstable | {same} of 20 alike; times within {worst} step(s) |",
            b.name(),
            ["x", "y", "z"][axis],
            unstable.0,
            unstable.1
        );
    }
}
