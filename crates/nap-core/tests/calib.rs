//! The laboratory calibration against the coefficients it should recover:
//! simulated Table 3-1 campaigns of packages whose coefficients come from
//! `Coefficients::from_error_terms` (an independent computation from the
//! sensor model), with and without noise, and campaigns that leave terms
//! undetermined.

use crate::common::{parse_erterm, Rng};
use nap_core::calib::{
    fit, simulate, CalibError, Calibration, Campaign, Noise, Normal, Record, RECORD_PREFERENCE,
};
use nap_core::{Channel, Coefficients, ErrorTerms, Model, SystemMatrices, TraceSample, Vec3, Vec6};

/// A package with every kind of error: biases up to 5 in/s^2, sensitivities
/// up to 2 %, location errors up to 0.05 in, arms 1.5, 1.8, 2.1 in.
fn busy_package(seed: u64) -> ErrorTerms {
    Rng(seed).error_terms(5.0, 0.02, 0.05, [1.5, 1.8, 2.1])
}

/// A campaign with short records (0.2 s at 1 kHz) to keep the tests fast.
fn short(tests: [bool; 6]) -> Campaign {
    Campaign {
        tests,
        duration: 0.2,
        ..Campaign::default()
    }
}

fn records(terms: &ErrorTerms, campaign: &Campaign, noise: Noise, seed: u64) -> Vec<Record> {
    let sys =
        SystemMatrices::from_coefficients(&Coefficients::from_error_terms(terms, Model::Exact));
    let grid = campaign.grid().unwrap();
    let mut rng = Normal::new(seed);
    campaign
        .runs()
        .iter()
        .map(|run| {
            let samples = simulate(&sys, run, grid, noise, &mut rng);
            let mut r = Record::from_samples(&run.name, &samples).unwrap();
            r.test = Some(run.test.clone());
            r
        })
        .collect()
}

/// Largest |fit - true| relative to |true| (absolute for |true| < 1e-12,
/// the zeros), over the 78 coefficients.
fn worst_relative(cal: &Calibration, truth: &Coefficients) -> f64 {
    let mut worst = 0.0f64;
    for c in 0..6 {
        for k in 0..13 {
            let (a, b) = (cal.coefficients.rows[c][k], truth.rows[c][k]);
            let d = (a - b).abs();
            worst = worst.max(if b.abs() < 1e-12 { d } else { d / b.abs() });
        }
    }
    worst
}

#[test]
fn noise_free_campaign_recovers_every_coefficient() {
    for (name, terms) in [
        (
            "ERTERM004",
            parse_erterm(include_str!("../../../testdata/erterm/ERTERM004.DAT")),
        ),
        (
            "ERTERMA",
            parse_erterm(include_str!("../../../testdata/erterm/ERTERMA.DAT")),
        ),
        ("busy", busy_package(11)),
    ] {
        let truth = Coefficients::from_error_terms(&terms, Model::Exact);
        let cal = fit(
            &records(&terms, &short([true; 6]), Noise::default(), 1),
            false,
        )
        .unwrap();
        let worst = worst_relative(&cal, &truth);
        eprintln!(
            "{name}: worst relative {worst:.3e}, condition {:.3e}",
            cal.condition
        );
        assert!(worst < 1e-9, "{name}: {worst:e}");
        assert!(
            cal.residual_rms.iter().all(|&r| r < 1e-9),
            "{:?}",
            cal.residual_rms
        );
    }
}

#[test]
fn noisy_coefficients_lie_within_four_standard_errors() {
    // A realistic rig's noise: 0.5 g RMS on the linear, 50 rad/s^2 on the
    // angular channels (ANGULAR_NOISE_PER_G's pairing), over 20 seeds.
    let noise = Noise {
        linear_g: 0.5,
        angular: 50.0,
    };
    let terms = busy_package(3);
    let truth = Coefficients::from_error_terms(&terms, Model::Exact);
    let campaign = short([true; 6]);
    let mut worst = (0.0f64, String::new());
    let mut sum_z2 = 0.0;
    for seed in 1..=20 {
        let cal = fit(&records(&terms, &campaign, noise, seed), false).unwrap();
        for c in Channel::ALL {
            for k in 0..13 {
                let i = c.index();
                let z =
                    (cal.coefficients.rows[i][k] - truth.rows[i][k]) / cal.standard_errors[i][k];
                assert!(z.is_finite());
                sum_z2 += z * z;
                if z.abs() > worst.0 {
                    worst = (z.abs(), format!("{} seed {seed}", Coefficients::name(c, k)));
                }
            }
        }
        // The residual RMS is the noise.
        for c in 0..3 {
            assert!((cal.residual_rms[c] / 50.0 - 1.0).abs() < 0.05);
        }
        for c in 3..6 {
            assert!((cal.residual_rms[c] / (0.5 * nap_core::constants::G) - 1.0).abs() < 0.05);
        }
    }
    let mean_z2 = sum_z2 / (20.0 * 78.0);
    eprintln!(
        "worst |error|/stderr {:.3} ({}); mean z^2 {mean_z2:.3}",
        worst.0, worst.1
    );
    assert!(worst.0 < 4.0, "{worst:?}");
    // The standard errors are honest, not merely generous.
    assert!((0.8..1.2).contains(&mean_z2), "{mean_z2}");
}

#[test]
fn without_tests_5_and_6_the_cross_terms_are_named() {
    let terms = busy_package(5);
    let e = fit(
        &records(
            &terms,
            &short([true, true, true, true, false, false]),
            Noise::default(),
            1,
        ),
        false,
    )
    .unwrap_err();
    let CalibError::Undetermined { terms: t, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(t, &[7, 8, 9]);
    let want: Vec<String> = (7..=9)
        .flat_map(|k| Channel::ALL.map(|c| Coefficients::name(c, k)))
        .collect();
    assert_eq!(e.undetermined_names(), want);
    let msg = e.to_string();
    assert!(msg.contains("do not determine 18 of the 78"), "{msg}");
    assert!(
        msg.contains(
            "AA9 BA9 CA9 AL9 BL9 CL9 need Test 5a: rotation about an axis between y and z"
        ),
        "{msg}"
    );
    assert!(
        msg.contains("AA7 BA7 CA7 AL7 BL7 CL7 need Test 5c"),
        "{msg}"
    );
}

#[test]
fn without_rotation_the_angular_terms_are_named() {
    let terms = busy_package(6);
    let e = fit(
        &records(
            &terms,
            &short([true, true, false, false, false, false]),
            Noise::default(),
            1,
        ),
        false,
    )
    .unwrap_err();
    let CalibError::Undetermined { terms: t, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(t, &(1..=9).collect::<Vec<_>>());
    let msg = e.to_string();
    assert!(
        msg.contains("AA1 BA1 CA1 AL1 BL1 CL1 need Test 4a"),
        "{msg}"
    );
    assert!(
        msg.contains("AA4 BA4 CA4 AL4 BL4 CL4 need Test 3a"),
        "{msg}"
    );
}

#[test]
fn only_one_tilted_sine_leaves_its_combinations_named() {
    // Test 6a alone moves wdot_y and wdot_z together, and the three products
    // wy^2, wz^2, wy*wz together: both groups are named with the terms it
    // does not excite at all; only the bias is determined (told apart from
    // sin^2 by its 2w component).
    let terms = busy_package(8);
    let mut c = short([false, false, false, false, false, true]);
    c.rotation_frequencies_hz = vec![20.0];
    let all = records(&terms, &c, Noise::default(), 1);
    let e = fit(&all[..1], false).unwrap_err();
    let CalibError::Undetermined { terms: t, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(t, &[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]);
}

#[test]
fn per_record_fits_take_the_terms_of_their_test() {
    let terms = busy_package(9);
    let truth = Coefficients::from_error_terms(&terms, Model::Exact);
    let campaign = short([true; 6]);
    let cal = fit(&records(&terms, &campaign, Noise::default(), 1), true).unwrap();
    assert_eq!(cal.per_record.len(), campaign.runs().len());
    let by_test = |t: &str| {
        cal.per_record
            .iter()
            .find(|r| r.test.as_deref() == Some(t))
            .unwrap()
    };
    // Table 3-1's "unknowns identified".
    assert_eq!(by_test("1a").fitted, vec![10]);
    assert_eq!(by_test("2b").fitted, vec![0, 11]);
    assert_eq!(by_test("3c").fitted, vec![6]);
    assert_eq!(by_test("4a").fitted, vec![0, 1, 4]);
    assert_eq!(by_test("5a").fitted, vec![9]);
    assert_eq!(by_test("5b").fitted, vec![8]);
    assert_eq!(by_test("5c").fitted, vec![7]);
    // 6a: y-z plane; wdot_y and wdot_z move together, so only the first of
    // them in RECORD_PREFERENCE is fitted.
    assert_eq!(by_test("6a").fitted, vec![0, 2, 9]);
    assert_eq!(RECORD_PREFERENCE[3..6], [1, 2, 3]);
    // Frequencies estimated from the reference.
    for (r, run) in cal.per_record.iter().zip(campaign.runs()) {
        let f = r.frequency_hz;
        assert!(
            (f - run.frequency_hz).abs() <= 0.02 * run.frequency_hz,
            "{}: {f} vs {}",
            r.name,
            run.frequency_hz
        );
        // Noise-free: every record alone gives the true values.
        for c in 0..6 {
            for &k in &r.fitted {
                let (a, b) = (r.coefficients.rows[c][k], truth.rows[c][k]);
                assert!(
                    (a - b).abs() <= 1e-8 * b.abs().max(1e-3),
                    "{} {c} {k}: {a} {b}",
                    r.name
                );
            }
        }
    }
}

#[test]
fn bad_records_are_errors_not_panics() {
    assert_eq!(fit(&[], false).unwrap_err(), CalibError::NoRecords);
    assert_eq!(
        Record::from_samples("e.csv", &[]).unwrap_err().to_string(),
        "e.csv: the record has no samples"
    );
    let s = TraceSample {
        time: 0.5,
        w: Vec3::new(0.0, f64::NAN, 0.0),
        truth: Vec6::zeros(),
        measured: Vec6::zeros(),
    };
    assert_eq!(
        Record::from_samples("n.csv", &[s]).unwrap_err().to_string(),
        "n.csv: the sample at t = 0.5 s holds a value that is not finite"
    );
    // Finite values whose squares overflow.
    let huge = TraceSample {
        w: Vec3::new(1e200, 0.0, 0.0),
        ..s
    };
    assert_eq!(
        Record::from_samples("h.csv", &[huge])
            .unwrap_err()
            .to_string(),
        "h.csv: the values are too large to fit (their squares overflow)"
    );
    // Fewer samples than coefficients: everything but a combination is
    // undetermined, and it is said, not divided by zero.
    let s = TraceSample {
        w: Vec3::zeros(),
        ..s
    };
    let r = Record::from_samples("one.csv", &[s]).unwrap();
    assert!(matches!(
        fit(&[r], false),
        Err(CalibError::Undetermined { .. })
    ));
}

/// Wilson-Hilferty: `(X/k)^(1/3)` of a chi-square variable with `k` degrees
/// of freedom is close to normal with mean `1 - 2/(9k)` and variance
/// `2/(9k)` (accurate to a few 1e-3 in the tail probability for k >= 50).
/// Returns that normal's z for an observed `x`.
fn wilson_hilferty_z(x: f64, k: f64) -> f64 {
    let v = 2.0 / (9.0 * k);
    ((x / k).cbrt() - (1.0 - v)) / v.sqrt()
}

/// The upper tail of the standard normal beyond `z` (z >= 0), bounded from
/// above by Mills' ratio `phi(z)/z`.
fn normal_tail_bound(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (z * (2.0 * std::f64::consts::PI).sqrt())
}

#[test]
// Indices run over several matrices at once (channels, terms, flat order).
#[allow(clippy::needless_range_loop)]
fn the_fits_covariance_is_the_spread_of_coefficients_over_noisy_campaigns() {
    // One package, one campaign of short records, simulated once without
    // noise; then CAMPAIGNS copies with fresh noise on the measured
    // channels. The noise is correlated between channels, as a real
    // package's is (a sensor's noise enters several outputs): wdot_x with
    // a_y (rho 0.6, the origin y sensor is in both) and wdot_z with a_x
    // (rho -0.4). Its covariance SIGMA = L L^T is the test's own.
    const CAMPAIGNS: usize = 100;
    let g = nap_core::constants::G;
    let (ang, lin) = (50.0, 0.5 * g);
    let mut l = nalgebra::Matrix6::<f64>::zeros();
    l[(0, 0)] = ang;
    l[(1, 1)] = ang;
    l[(2, 2)] = ang;
    l[(3, 2)] = -0.4 * lin;
    l[(3, 3)] = (1.0f64 - 0.16).sqrt() * lin;
    l[(4, 0)] = 0.6 * lin;
    l[(4, 4)] = 0.8 * lin;
    l[(5, 5)] = lin;
    let sigma = l * l.transpose();

    let terms = busy_package(5);
    let truth = Coefficients::from_error_terms(&terms, Model::Exact);
    let campaign = short([true; 6]);
    let sys = SystemMatrices::from_coefficients(&truth);
    let grid = campaign.grid().unwrap();
    let mut quiet = Normal::new(1);
    let clean: Vec<(String, Vec<TraceSample>)> = campaign
        .runs()
        .iter()
        .map(|run| {
            (
                run.name.clone(),
                simulate(&sys, run, grid, Noise::default(), &mut quiet),
            )
        })
        .collect();

    // (A^T A)^-1 computed here from the regressors of Figure 3, by normal
    // equations in a different order from the library's QR and SVD; the
    // regressors carry no noise, so it is the same for every campaign.
    let mut ata = nalgebra::SMatrix::<f64, 13, 13>::zeros();
    let mut n = 0usize;
    for (_, samples) in &clean {
        for s in samples {
            let (t, w) = (&s.truth, &s.w);
            let r = nalgebra::SVector::<f64, 13>::from_column_slice(&[
                1.0,
                t[0],
                t[1],
                t[2],
                w[0] * w[0],
                w[1] * w[1],
                w[2] * w[2],
                w[0] * w[1],
                w[0] * w[2],
                w[1] * w[2],
                t[3],
                t[4],
                t[5],
            ]);
            ata += r * r.transpose();
            n += 1;
        }
    }
    let ainv = ata.try_inverse().unwrap();
    let dof = (n - 13) as f64;
    // The true covariance of the 78 coefficients: SIGMA (x) (A^T A)^-1.
    let true_cov = nalgebra::DMatrix::from_fn(78, 78, |i, j| {
        sigma[(i / 13, j / 13)] * ainv[(i % 13, j % 13)]
    });

    let m = CAMPAIGNS as f64;
    let mut rng = Normal::new(2026);
    let mut whitened = 0.0; // sum over campaigns of d^T C^-1 d, C as reported
    let mut deviations: Vec<[f64; 78]> = Vec::with_capacity(CAMPAIGNS);
    let mut reported_correlation = [[0.0f64; 13]; 2]; // AA_k-BL_k, CA_k-AL_k
    let mut spread = [0.0f64; 78]; // sum of d_i^2 / C_true_ii
    let mut sigma_sum = nalgebra::Matrix6::<f64>::zeros();
    let mut worst_ainv = 0.0f64;
    for _ in 0..CAMPAIGNS {
        let records: Vec<Record> = clean
            .iter()
            .map(|(name, samples)| {
                let noisy: Vec<TraceSample> = samples
                    .iter()
                    .map(|s| {
                        let z = Vec6::from_fn(|_, _| rng.sample());
                        let e = l * z;
                        TraceSample {
                            measured: s.measured + Vec6::from_fn(|i, _| e[i]),
                            ..*s
                        }
                    })
                    .collect();
                Record::from_samples(name, &noisy).unwrap()
            })
            .collect();
        let cal = fit(&records, false).unwrap();
        let cov = cal.covariance().unwrap();
        let c = cov.covariance();
        // Its diagonal is the square of the standard errors napcal reports.
        for ch in 0..6 {
            for k in 0..13 {
                let se = cal.standard_errors[ch][k];
                let v = c[(ch * 13 + k, ch * 13 + k)];
                assert!((v.sqrt() / se - 1.0).abs() < 1e-12, "{ch} {k}: {v} {se}");
            }
        }
        // Its (A^T A)^-1 is the one computed here.
        for k in 0..13 {
            for j in 0..13 {
                let scale = (ainv[(k, k)] * ainv[(j, j)]).sqrt();
                let d = (cal.inverse_normal[k][j] - ainv[(k, j)]).abs() / scale;
                worst_ainv = worst_ainv.max(d);
            }
        }
        for a in 0..6 {
            for b in 0..6 {
                sigma_sum[(a, b)] += cal.residual_covariance[a][b];
            }
        }
        let d = nalgebra::DVector::from_fn(78, |i, _| {
            cal.coefficients.rows[i / 13][i % 13] - truth.rows[i / 13][i % 13]
        });
        let chol = c
            .clone()
            .cholesky()
            .expect("a fit's covariance is definite");
        whitened += d.dot(&chol.solve(&d));
        deviations.push(std::array::from_fn(|i| d[i]));
        for k in 0..13 {
            reported_correlation[0][k] += cov.correlation(k, 4 * 13 + k).unwrap() / m;
            reported_correlation[1][k] += cov.correlation(2 * 13 + k, 3 * 13 + k).unwrap() / m;
        }
        for i in 0..78 {
            spread[i] += d[i] * d[i] / true_cov[(i, i)];
        }
    }
    assert!(worst_ainv < 1e-8, "(A^T A)^-1 off by {worst_ainv:e}");

    // 1. The residual covariance estimates SIGMA: each entry's estimate
    // (Wishart, dof degrees of freedom) has variance
    // (S_aa S_bb + S_ab^2) / dof per campaign, so the mean over the
    // campaigns lies within 5 of its standard deviations (a chance of
    // 36 x 6e-7 of failing by bad luck).
    for a in 0..6 {
        for b in 0..6 {
            let mean = sigma_sum[(a, b)] / m;
            let sd = ((sigma[(a, a)] * sigma[(b, b)] + sigma[(a, b)].powi(2)) / dof / m).sqrt();
            assert!(
                (mean - sigma[(a, b)]).abs() < 5.0 * sd,
                "SIGMA {a}{b}: {mean} against {} (sd {sd})",
                sigma[(a, b)]
            );
        }
    }

    // 2. The whole reported covariance: with the true one, d^T C^-1 d is
    // chi-square with 78 degrees of freedom and the sum over campaigns
    // chi-square with 78 M; the estimated SIGMA inflates its mean by
    // about dof / (dof - 7), under 1e-3 here (Hotelling). Bound: 4.5
    // standard deviations by Wilson-Hilferty.
    let k = 78.0 * m;
    let inflation = dof / (dof - 7.0);
    assert!(inflation - 1.0 < 1e-3);
    let z = wilson_hilferty_z(whitened / inflation, k);
    eprintln!("sum d^T C^-1 d = {whitened:.1} for {k} expected (z {z:.2})");
    assert!(z.abs() < 4.5, "z {z}");

    // The cross-channel blocks. (The quadratic form above cannot see them:
    // its mean is 78 with or without.) The sample correlation r over the
    // campaigns of AA_k with BL_k (and CA_k with AL_k) against the
    // reported one, mean over campaigns: Fisher's atanh(r) is normal with
    // sd 1/sqrt(M - 3) about atanh(rho). Bound 4.5 sd for each of the 26.
    let fisher_sd = 1.0 / (m - 3.0).sqrt();
    for (p, (a, b)) in [(0usize, 4usize), (2, 3)].into_iter().enumerate() {
        for kk in 0..13 {
            let (i, j) = (a * 13 + kk, b * 13 + kk);
            let sxy: f64 = deviations.iter().map(|d| d[i] * d[j]).sum();
            let sxx: f64 = deviations.iter().map(|d| d[i] * d[i]).sum();
            let syy: f64 = deviations.iter().map(|d| d[j] * d[j]).sum();
            // About the known truth (mean zero): M degrees of freedom.
            let r = sxy / (sxx * syy).sqrt();
            let rho = reported_correlation[p][kk];
            let expected = sigma[(a, b)] / (sigma[(a, a)] * sigma[(b, b)]).sqrt();
            assert!(
                (rho - expected).abs() < 0.01,
                "reported {rho} for {expected}"
            );
            let z = (r.atanh() - rho.atanh()) / fisher_sd;
            assert!(
                z.abs() < 4.5,
                "channels {a} {b} term {kk}: r {r}, reported {rho}"
            );
            // A covariance without the cross blocks (rho = 0) is told
            // apart: at rho = 0.6, atanh(r) lies 6.8 sd from 0, so beyond
            // 2 sd of it except by a 4.8 sd chance.
            if a == 0 {
                assert!(r.atanh().abs() > 2.0 * fisher_sd, "term {kk}: r {r}");
            }
        }
    }

    // 3. Each coefficient's spread against its reported variance: the sum
    // over campaigns of d_i^2 / C_ii is chi-square with M degrees of
    // freedom. A two-sided bound at z = 4.5 for each of the 78, false alarm
    // chance below 78 x 2 x 3.4e-6 (checked here).
    let bound = 4.5;
    assert!(78.0 * 2.0 * normal_tail_bound(bound) < 1e-3);
    for (i, s) in spread.iter().enumerate() {
        let z = wilson_hilferty_z(*s, m);
        assert!(
            z.abs() < bound,
            "{}: spread/variance {} over {CAMPAIGNS} campaigns (z {z:.2})",
            nap_core::uncertainty::coefficient_name(i).unwrap(),
            s / m
        );
    }
}
