//! Helpers shared by nap-core's integration tests: an independent rigid-body
//! simulation of the nine sensors (its sensor outputs and generator are
//! `nap_core::testing`, which the nap9 tool's tests use too) and the printed
//! Figure 2-2.

pub use nap_core::testing::{sensor_outputs, Rng};
use nap_core::{ErrorTerms, Sensor, Vec3, Vec6};

/// The package's six outputs from its nine sensors: A1-17..A1-19 (angular)
/// and Appendix A3 (linear = the origin sensors).
pub fn package_outputs(t: &ErrorTerms, q: &[f64; 9]) -> Vec6 {
    let g = |s: Sensor| q[s.row()];
    let (r1, r2, r3) = (t.arms.of(1), t.arms.of(2), t.arms.of(3));
    Vec6::new(
        (g(Sensor::Y3) - g(Sensor::O3)) / (2.0 * r2) - (g(Sensor::Z2) - g(Sensor::O2)) / (2.0 * r3),
        (g(Sensor::Z1) - g(Sensor::O1)) / (2.0 * r3) - (g(Sensor::X3) - g(Sensor::O3)) / (2.0 * r1),
        (g(Sensor::X2) - g(Sensor::O2)) / (2.0 * r1) - (g(Sensor::Y1) - g(Sensor::O1)) / (2.0 * r2),
        g(Sensor::O1),
        g(Sensor::O2),
        g(Sensor::O3),
    )
}

/// A minimal reader of the shipped matrices (comma-separated, as they are)
/// for these tests: nap-io has the real, strict one, and nap-core cannot
/// depend on it.
pub fn parse_erterm(text: &str) -> ErrorTerms {
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('*') && !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
        .collect();
    let mut t = ErrorTerms::perfect(rows[0][3]);
    for (i, r) in rows[1..].iter().enumerate() {
        t.rows[i].copy_from_slice(r);
    }
    t
}

/// The 78 coefficients measured on the simulated sensors: the package's
/// outputs for unit motions (each regressor alone), less the truth. Exact
/// for the exact model, since the outputs are linear in the regressors.
pub fn kinematic_coefficients(t: &ErrorTerms) -> [[f64; 13]; 6] {
    let z = Vec3::zeros();
    let out = |a0: Vec3, wdot: Vec3, w: Vec3| package_outputs(t, &sensor_outputs(t, a0, wdot, w));
    let base = out(z, z, z);
    let unit = |k: usize| {
        let mut u = Vec3::zeros();
        u[k] = 1.0;
        u
    };
    let mut c = [[0.0; 13]; 6];
    let mut sq = [Vec6::zeros(); 3];
    for k in 0..3 {
        let wd = out(z, unit(k), z) - base;
        let a = out(unit(k), z, z) - base;
        sq[k] = out(z, z, unit(k)) - base;
        for ch in 0..6 {
            c[ch][0] = base[ch];
            c[ch][1 + k] = wd[ch] - if ch == k { 1.0 } else { 0.0 };
            c[ch][10 + k] = a[ch] - if ch == 3 + k { 1.0 } else { 0.0 };
            c[ch][4 + k] = sq[k][ch];
        }
    }
    for (n, (a, b)) in [(0, 1), (0, 2), (1, 2)].into_iter().enumerate() {
        let both = out(z, z, unit(a) + unit(b)) - base;
        for ch in 0..6 {
            c[ch][7 + n] = both[ch] - sq[a][ch] - sq[b][ch];
        }
    }
    c
}

/// Appendix B Figure 2-2 as printed (report lines 5771-5876, CREATMAT of
/// Appendix G), transcribed mechanically from the report's text: the
/// printed formulas, with their slips, for equal arms `r`.
pub fn figure_2_2(t: &ErrorTerms) -> [[f64; 13]; 6] {
    let r = t.arms.of(1);
    let mut c = [[0.0; 13]; 6];
    c[0][0] = (t.e(2, 3, 0) - t.e(0, 3, 0) - t.e(3, 2, 0) + t.e(0, 2, 0)) / (2.0 * r); // AA0
    c[0][1] = (t.e(2, 3, 3) + t.e(3, 2, 2)) / 2.0
        + (t.s(2, 3, 2) - t.s(0, 3, 2) + t.s(3, 2, 3) - t.s(0, 2, 3)) / (2.0 * r); // AA1
    c[0][2] = -t.e(3, 2, 1) / 2.0 + ((t.s(2, 3, 1) - t.s(0, 3, 1)) / (2.0 * r)); // AA2
    c[0][3] = -t.e(2, 3, 1) / 2.0 - ((t.s(3, 2, 1) - t.s(0, 2, 1)) / (2.0 * r)); // AA3
    c[0][4] = (t.e(3, 2, 3) - t.e(2, 3, 2)) / 2.0
        + ((t.s(3, 2, 2) - t.s(0, 2, 2) + t.s(0, 3, 3) - t.s(2, 3, 3)) / (2.0 * r)); // AA4
    c[0][5] = t.e(3, 2, 3) / 2.0 + (t.s(0, 3, 3) - t.s(2, 3, 3)) / (2.0 * r); // AA5
    c[0][6] = -t.e(2, 3, 2) / 2.0 + (t.s(3, 2, 2) - t.s(0, 2, 2)) / (2.0 * r); // AA6
    c[0][7] = t.e(2, 3, 1) / 2.0 + (t.s(0, 2, 1) - t.s(3, 2, 1)) / (2.0 * r); // AA7
    c[0][8] = -t.e(3, 2, 1) / 2.0 + (t.s(2, 3, 1) - t.s(0, 3, 1)) / (2.0 * r); // AA8
    c[0][9] = (t.e(2, 3, 3) - t.e(3, 2, 2)) / 2.0
        + (t.s(2, 3, 2) - t.s(0, 3, 2) - t.s(3, 2, 3) + t.s(0, 2, 3)) / (2.0 * r); // AA9
    c[0][10] = (t.e(2, 3, 1) - t.e(0, 3, 1) - t.e(3, 2, 1) + t.e(0, 2, 1)) / (2.0 * r); // AA10
    c[0][11] = (t.e(2, 3, 2) - t.e(0, 3, 2) - t.e(3, 2, 2) + t.e(0, 2, 2)) / (2.0 * r); // AA11
    c[0][12] = (t.e(2, 3, 3) - t.e(0, 3, 3) - t.e(3, 2, 3) + t.e(0, 2, 3)) / (2.0 * r); // AA12
    c[1][0] = (t.e(3, 1, 0) - t.e(0, 1, 0) - t.e(1, 3, 0) + t.e(0, 3, 0)) / (2.0 * r); // BA0
    c[1][1] = t.e(3, 1, 2) / 2.0 + (t.s(0, 3, 2) - t.s(1, 3, 2)) / (2.0 * r); // BA1
    c[1][2] = (t.e(3, 1, 1) + t.e(1, 3, 3)) / 2.0
        + (t.s(3, 1, 3) - t.s(0, 1, 3) + t.s(1, 3, 1) - t.s(0, 3, 1)) / (2.0 * r); // BA2
    c[1][3] = -t.e(1, 3, 2) / 2.0 + (t.s(0, 1, 2) - t.s(3, 1, 2)) / (2.0 * r); // BA3
    c[1][4] = -t.e(3, 1, 3) / 2.0 + (t.s(1, 3, 3) - t.s(0, 3, 3)) / (2.0 * r); // BA4
    c[1][5] = (t.e(1, 3, 1) - t.e(3, 1, 3)) / 2.0
        + (t.s(0, 1, 1) - t.s(3, 1, 1) + t.s(1, 3, 3) - t.s(0, 3, 3)) / (2.0 * r); // BA5
    c[1][6] = t.e(1, 3, 1) / 2.0 + (t.s(0, 1, 1) - t.s(3, 1, 1)) / (2.0 * r); // BA6
    c[1][7] = -t.e(1, 3, 2) / 2.0 + (t.s(3, 1, 2) - t.s(0, 1, 2)) / (2.0 * r); // BA7
    c[1][8] = (t.e(3, 1, 1) - t.e(1, 3, 3)) / 2.0
        + (t.s(3, 1, 3) - t.s(0, 1, 3) - t.s(1, 3, 1) + t.s(0, 3, 1)) / (2.0 * r); // BA8
    c[1][9] = t.e(3, 1, 2) / 2.0 + (t.s(0, 3, 2) - t.s(1, 3, 2)) / (2.0 * r); // BA9
    c[1][10] = (t.e(3, 1, 1) - t.e(0, 1, 1) - t.e(1, 3, 1) + t.e(0, 3, 1)) / (2.0 * r); // BA10
    c[1][11] = (t.e(3, 1, 2) - t.e(0, 1, 2) - t.e(1, 3, 2) + t.e(0, 3, 2)) / (2.0 * r); // BA11
    c[1][12] = (t.e(3, 1, 3) - t.e(0, 1, 3) - t.e(1, 3, 3) + t.e(0, 3, 3)) / (2.0 * r); // BA12
    c[2][0] = (t.e(1, 2, 0) - t.e(0, 1, 0) - t.e(2, 1, 0) + t.e(0, 1, 0)) / (2.0 * r); // CA0
    c[2][1] = -t.e(2, 1, 3) / 2.0 + (t.s(0, 2, 3) - t.s(1, 2, 3)) / (2.0 * r); // CA1
    c[2][2] = -t.e(1, 2, 3) / 2.0 + (t.s(0, 1, 3) - t.s(2, 1, 3)) / (2.0 * r); // CA2
    c[2][3] = (t.e(1, 2, 2) + t.e(2, 1, 1)) / 2.0
        + (t.s(1, 2, 1) - t.s(0, 2, 1) + t.s(2, 1, 2) - t.s(0, 1, 2)) / (2.0 * r); // CA3
    c[2][4] = t.e(2, 1, 2) / 2.0 + (t.s(0, 2, 2) - t.s(1, 2, 2)) / (2.0 * r); // CA4
    c[2][5] = -t.e(1, 2, 1) / 2.0 + (t.s(2, 1, 1) - t.s(0, 1, 1)) / (2.0 * r); // CA5
    c[2][6] = (t.e(2, 1, 2) - t.e(1, 2, 1)) / 2.0
        + (t.s(0, 2, 2) - t.s(1, 2, 2) + t.s(2, 1, 1) - t.s(0, 1, 1)) / (2.0 * r); // CA6
    c[2][7] = (t.e(1, 2, 2) - t.e(2, 1, 1)) / 2.0
        + (t.s(1, 2, 1) - t.s(0, 2, 1) - t.s(2, 1, 2) + t.s(0, 1, 2)) / (2.0 * r); // CA7
    c[2][8] = t.e(1, 2, 3) / 2.0 + (t.s(0, 1, 3) - t.s(2, 1, 3)) / (2.0 * r); // CA8
    c[2][9] = -t.e(2, 1, 3) / 2.0 + (t.s(1, 2, 3) - t.s(0, 2, 3)) / (2.0 * r); // CA9
    c[2][10] = (t.e(1, 2, 1) - t.e(0, 2, 1) - t.e(2, 1, 1) + t.e(0, 1, 1)) / (2.0 * r); // CA10
    c[2][11] = (t.e(1, 2, 2) - t.e(0, 2, 2) - t.e(2, 1, 2) + t.e(0, 1, 2)) / (2.0 * r); // CA11
    c[2][12] = (t.e(1, 2, 3) - t.e(0, 2, 3) - t.e(2, 1, 3) + t.e(0, 1, 3)) / (2.0 * r); // CA12
    c[3][0] = t.e(0, 1, 0); // AL0
    c[3][1] = -t.s(0, 1, 3) * t.e(0, 1, 2) + t.s(0, 1, 2) * t.e(0, 1, 3); // AL1
    c[3][2] = t.s(0, 1, 3) + t.s(0, 1, 3) * t.e(0, 1, 1) - t.s(0, 1, 1) * t.e(0, 1, 3); // AL2
    c[3][3] = -t.s(0, 1, 2) - t.s(0, 1, 2) * t.e(0, 1, 1) + t.s(0, 1, 1) * t.e(0, 1, 2); // AL3
    c[3][4] = -t.s(0, 1, 2) * t.e(0, 1, 2) - t.s(0, 1, 3) * t.e(0, 1, 3); // AL4
    c[3][5] = -t.s(0, 1, 1) - t.s(0, 1, 1) * t.e(0, 1, 1) - t.s(0, 1, 3) * t.e(0, 1, 3); // AL5
    c[3][6] = -t.s(0, 1, 1) - t.s(0, 1, 1) * t.e(0, 1, 1) - t.s(0, 1, 2) * t.e(0, 1, 2); // AL6
    c[3][7] = t.s(0, 1, 2) + t.s(0, 1, 2) * t.e(0, 1, 1) + t.s(0, 1, 1) * t.e(0, 1, 2); // AL7
    c[3][8] = t.s(0, 1, 3) + t.s(0, 1, 3) * t.e(0, 1, 1) + t.s(0, 1, 1) * t.e(0, 1, 3); // AL8
    c[3][9] = t.s(0, 1, 3) * t.e(0, 1, 2) + t.s(0, 1, 2) * t.e(0, 1, 3); // AL9
    c[3][10] = t.e(0, 1, 1); // AL10
    c[3][11] = t.e(0, 1, 2); // AL11
    c[3][12] = t.e(0, 1, 3); // AL12
    c[4][0] = t.e(0, 2, 0); // BL0
    c[4][1] = -t.s(0, 2, 3) - t.s(0, 2, 3) * t.e(0, 2, 2) + t.s(0, 2, 2) * t.e(0, 2, 3); // BL1
    c[4][2] = t.s(0, 2, 3) * t.e(0, 2, 1) - t.s(0, 2, 1) * t.e(0, 2, 3); // BL2
    c[4][3] = -t.s(0, 2, 2) * t.e(0, 2, 1) + t.s(0, 2, 1) + t.s(0, 2, 1) * t.e(0, 2, 2); // BL3
    c[4][4] = -t.s(0, 2, 2) - t.s(0, 2, 2) * t.e(0, 2, 2) - t.s(0, 2, 3) * t.e(0, 2, 3); // BL4
    c[4][5] = -t.s(0, 2, 1) * t.e(0, 2, 1) - t.s(0, 2, 3) * t.e(0, 2, 3); // BL5
    c[4][6] = -t.s(0, 2, 1) * t.e(0, 2, 1) - t.s(0, 2, 2) - t.s(0, 2, 2) * t.e(0, 2, 2); // BL6
    c[4][7] = t.s(0, 2, 2) * t.e(0, 2, 1) + t.s(0, 2, 1) + t.s(0, 2, 1) * t.e(0, 2, 2); // BL7
    c[4][8] = t.s(0, 2, 3) * t.e(0, 2, 1) + t.s(0, 2, 1) * t.e(0, 2, 3); // BL8
    c[4][9] = t.s(0, 2, 3) + t.s(0, 2, 3) * t.e(0, 2, 2) + t.s(0, 2, 2) * t.e(0, 2, 3); // BL9
    c[4][10] = t.e(0, 2, 1); // BL10
    c[4][11] = t.e(0, 2, 2); // BL11
    c[4][12] = t.e(0, 2, 3); // BL12
    c[5][0] = t.e(0, 3, 0); // CL0
    c[5][1] = -t.s(0, 3, 3) * t.e(0, 3, 2) + t.s(0, 3, 2) + t.s(0, 3, 2) * t.e(0, 3, 3); // CL1
    c[5][2] = t.s(0, 3, 3) * t.e(0, 3, 1) - t.s(0, 3, 1) - t.s(0, 3, 1) * t.e(0, 3, 3); // CL2
    c[5][3] = -t.s(0, 3, 2) * t.e(0, 3, 1) + t.s(0, 3, 1) * t.e(0, 3, 2); // CL3
    c[5][4] = -t.s(0, 3, 2) * t.e(0, 3, 2) - t.s(0, 3, 3) - t.s(0, 3, 3) * t.e(0, 3, 3); // CL4
    c[5][5] = -t.s(0, 3, 1) * t.e(0, 3, 1) - t.s(0, 3, 3) - t.s(0, 3, 3) * t.e(0, 3, 3); // CL5
    c[5][6] = -t.s(0, 3, 1) * t.e(0, 3, 1) - t.s(0, 3, 2) * t.e(0, 3, 2); // CL6
    c[5][7] = t.s(0, 3, 2) * t.e(0, 3, 1) + t.s(0, 3, 1) * t.e(0, 3, 2); // CL7
    c[5][8] = t.s(0, 3, 3) * t.e(0, 3, 1) + t.s(0, 3, 1) + t.s(0, 3, 1) * t.e(0, 3, 3); // CL8
    c[5][9] = t.s(0, 3, 3) * t.e(0, 3, 2) + t.s(0, 3, 2) + t.s(0, 3, 2) * t.e(0, 3, 3); // CL9
    c[5][10] = t.e(0, 3, 1); // CL10
    c[5][11] = t.e(0, 3, 2); // CL11
    c[5][12] = t.e(0, 3, 3); // CL12
    c
}
