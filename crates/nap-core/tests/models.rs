//! The laboratory and field models against closed forms and each other.

use crate::common::parse_erterm;

use approx::assert_relative_eq;
use nap_core::constants::G;
use nap_core::{
    field_run, lab_run, Coefficients, ErrorTerms, Interp, Method, Model, Pulse, PulseSet,
    SampleStream, SystemMatrices, TimeGrid, TraceSample, Vec3, Vec6,
};
use std::convert::Infallible;

/// ERTERM009 (Appendix E, testdata/erterm/ERTERM009.DAT): the ENDEVCO mount
/// with the coordinate planes through the seismic centres.
fn erterm009() -> ErrorTerms {
    parse_erterm(include_str!("../../../testdata/erterm/ERTERM009.DAT"))
}

fn system(t: &ErrorTerms) -> SystemMatrices {
    SystemMatrices::from_coefficients(&Coefficients::from_error_terms(t, Model::Exact))
}

fn halfsines(peak: [f64; 3], duration: f64) -> PulseSet {
    let mut p = PulseSet::ZERO;
    for (a, m) in p.angular.iter_mut().zip(peak) {
        *a = Pulse::HalfSine { peak: m, duration };
    }
    p
}

fn lab(t: &ErrorTerms, pulses: PulseSet, end: f64, dt: f64) -> Vec<TraceSample> {
    let grid = TimeGrid::new(0.0, end, dt).unwrap();
    lab_run(system(t), pulses, grid, Vec3::zeros())
        .map(|s| s.unwrap())
        .collect()
}

/// The measured columns of a lab run as a sampled record.
fn measured_record(
    run: &[TraceSample],
) -> impl Iterator<Item = Result<(f64, Vec6), Infallible>> + '_ {
    run.iter().map(|s| Ok((s.time, s.measured)))
}

/// Largest |corrected - true| over a run: (angular rad/s^2, linear g).
fn residual(truth: &[TraceSample], corrected: &[TraceSample]) -> (f64, f64) {
    assert_eq!(truth.len(), corrected.len());
    let (mut ang, mut lin) = (0.0f64, 0.0f64);
    for (a, b) in truth.iter().zip(corrected) {
        assert_eq!(a.time, b.time);
        let d = b.truth - a.truth;
        ang = ang.max(d.fixed_rows::<3>(0).amax());
        lin = lin.max(d.fixed_rows::<3>(3).amax() / G);
    }
    (ang, lin)
}

fn correct(
    t: &ErrorTerms,
    run: &[TraceSample],
    dt: f64,
    method: Method,
    interp: Interp,
) -> Vec<TraceSample> {
    let fm = system(t).field().unwrap();
    let end = run.last().unwrap().time;
    let grid = TimeGrid::new(0.0, end, dt).unwrap();
    let stream = SampleStream::new(measured_record(run), interp);
    field_run(fm, stream, grid, method, Vec3::zeros())
        .map(|s| s.unwrap())
        .collect()
}

#[test]
fn half_sine_angular_velocity_matches_closed_form() {
    // w = M T/pi (1 - cos(pi t/T)) during the pulse, 2 M T/pi after it.
    let (m, dur) = (10_000.0, 0.1);
    let run = lab(&erterm009(), halfsines([0.0, m, 0.0], dur), 0.2, 0.001);
    assert_eq!(run.len(), 201);
    for s in &run {
        let tt = s.time.min(dur);
        let w = m * dur / std::f64::consts::PI * (1.0 - (std::f64::consts::PI * tt / dur).cos());
        if w != 0.0 {
            assert_relative_eq!(s.w.y, w, max_relative = 1e-9);
        } else {
            assert_eq!(s.w.y, 0.0);
        }
        assert_eq!(s.w.x, 0.0);
        assert_eq!(s.w.z, 0.0);
    }
}

#[test]
fn y_only_input_through_erterm009_follows_figure_3_by_hand() {
    // ERTERM009: with only wdot_y, Figure 3 reduces to
    // QDOTX = AL2*WDOTY + AL5*WY^2, QDOTZ = CL2*WDOTY + CL5*WY^2 (Section
    // 6.1.1), GDOTY = WDOTY(1 + BA2) + BA5*WY^2, and from Figure 2-2 with
    // ERTERM009's numbers (every S is .34, .29 or 0, every E is 0):
    // AL2 = S013 = .29, AL5 = -S011 = 0, CL2 = -S031 = -.34, CL5 = -S033 = 0.
    // QDOTY = BL2*WDOTY + BL5*WY^2 = 0: the origin's y sensor sits at
    // S02 = (.34, 0, .29), in the x-z plane, which a rotation about y keeps
    // it in (BL2 = S023*E021 - S021*E023 = 0 with no E). BA2 =
    // (S313-S013+S131-S031)/(2R) = (.29 - .29 + .34 - .34)/3 = 0; BA5 =
    // (S011-S311+S133-S033)/(2R) = 0. AA2 = -(S231 - S031)/(2R) =
    // -(.34 - .34)/3 = 0, AA5 = (S033-S233)/(2R) = 0, CA2 = (S013 - S213)/(2R)
    // = (.29 - .29)/3 = 0, CA5 = (S211-S011)/(2R) = 0. With AL5 = CL5 = BA5 = 0
    // no WY^2 term is left.
    let run = lab(
        &erterm009(),
        halfsines([0.0, 20_000.0, 0.0], 0.1),
        0.1,
        0.001,
    );
    for s in &run {
        let wdy = s.truth[1];
        let qx = 0.29 * wdy;
        let qz = -0.34 * wdy;
        assert!(
            (s.measured[3] - qx).abs() <= 1e-9 * (1.0 + qx.abs()),
            "t={}",
            s.time
        );
        assert!((s.measured[5] - qz).abs() <= 1e-9 * (1.0 + qz.abs()));
        assert!(s.measured[4].abs() <= 1e-9);
        assert!((s.measured[1] - wdy).abs() <= 1e-9 * (1.0 + wdy.abs()));
        assert!(s.measured[0].abs() <= 1e-9 && s.measured[2].abs() <= 1e-9);
    }
}

#[test]
fn constant_spin_keeps_omega_and_shows_the_w_squared_terms() {
    // Test 3 of Table 3-1: the turntable. No angular acceleration, w = w0.
    let t = erterm009();
    let sys = system(&t);
    let w0 = Vec3::new(30.0, -20.0, 50.0);
    let grid = TimeGrid::new(0.0, 0.5, 0.01).unwrap();
    let run: Vec<_> = lab_run(sys, PulseSet::ZERO, grid, w0)
        .map(|s| s.unwrap())
        .collect();
    let p = nap_core::omega_products(&w0);
    let expected = sys.bi + sys.b * p;
    for s in &run {
        assert_eq!(s.w, w0);
        assert_eq!(s.measured, expected);
    }
    // By hand for the x linear channel: AL4..AL9 of ERTERM009 are
    // AL5 = AL6 = -S011 = 0, AL7 = S012 = .34, AL8 = S013 = .29.
    let qx = 0.34 * w0.x * w0.y + 0.29 * w0.x * w0.z;
    assert_relative_eq!(run[10].measured[3], qx, max_relative = 1e-14);
}

/// Observed order of the experimental-input path: the lab run fed with the
/// samples of a smooth analytic input, against the analytic run.
fn sampled_vs_analytic(dt: f64, interp: Interp) -> f64 {
    let t = erterm009();
    let mut pulses = PulseSet::ZERO;
    pulses.angular = [
        Pulse::Sine {
            amplitude: 3000.0,
            freq_hz: 7.0,
            phase: 0.3,
        },
        Pulse::Sine {
            amplitude: 5000.0,
            freq_hz: 11.0,
            phase: 0.0,
        },
        Pulse::Sine {
            amplitude: 2000.0,
            freq_hz: 5.0,
            phase: 1.0,
        },
    ];
    pulses.linear_g[0] = Pulse::Sine {
        amplitude: 40.0,
        freq_hz: 9.0,
        phase: 0.0,
    };
    let analytic = lab(&t, pulses, 0.2, dt);
    let samples: Vec<(f64, Vec6)> = analytic.iter().map(|s| (s.time, s.truth)).collect();
    let stream = SampleStream::new(samples.into_iter().map(Ok::<_, Infallible>), interp);
    let grid = TimeGrid::new(0.0, 0.2, dt).unwrap();
    let sampled: Vec<_> = lab_run(system(&t), stream, grid, Vec3::zeros())
        .map(|s| s.unwrap())
        .collect();
    analytic
        .iter()
        .zip(&sampled)
        .map(|(a, b)| (a.w - b.w).amax())
        .fold(0.0, f64::max)
}

#[test]
fn experimental_input_path_is_fourth_order() {
    let e1 = sampled_vs_analytic(0.002, Interp::Cubic);
    let e2 = sampled_vs_analytic(0.001, Interp::Cubic);
    let order = (e1 / e2).log2();
    println!("cubic: {e1:e} -> {e2:e}, observed order {order:.2}");
    assert!(order > 3.7, "observed order {order}");
    // The report's linear EXTRAP is second order.
    let l1 = sampled_vs_analytic(0.002, Interp::Linear);
    let l2 = sampled_vs_analytic(0.001, Interp::Linear);
    let lorder = (l1 / l2).log2();
    println!("linear: {l1:e} -> {l2:e}, observed order {lorder:.2}");
    assert!((1.8..2.3).contains(&lorder), "observed order {lorder}");
}

/// Tests 2/4/6 of the report, ERTERM009: 20,000 rad/s^2 half-sines of 0.1 s
/// about all three axes, no linear input, 1,000 samples/s.
fn test6(dt: f64, method: Method, interp: Interp) -> (f64, f64, f64) {
    let t = erterm009();
    let truth = lab(&t, halfsines([20_000.0; 3], 0.1), 0.1, dt);
    let apparent = truth
        .iter()
        .map(|s| s.measured.fixed_rows::<3>(3).amax() / G)
        .fold(0.0, f64::max);
    let corrected = correct(&t, &truth, dt, method, interp);
    let (ang, lin) = residual(&truth, &corrected);
    (apparent, ang, lin)
}

#[test]
fn test6_rk4_residual_and_order() {
    let (apparent, ang, lin) = test6(0.001, Method::Rk4, Interp::Cubic);
    println!("apparent {apparent:.1} g, rk4 cubic residual {ang:e} rad/s^2, {lin:e} g");
    assert!(apparent > 2000.0);
    assert!(lin <= 1e-4, "linear residual {lin} g");
    assert!(ang <= 1e-3, "angular residual {ang}");
    let (_, ang2, lin2) = test6(0.0005, Method::Rk4, Interp::Cubic);
    println!(
        "dt/2: {ang2:e} rad/s^2, {lin2:e} g; ratio {:.1}",
        lin / lin2
    );
    assert!(
        lin / lin2 >= 11.0,
        "halving dt cut the residual {}x",
        lin / lin2
    );
    let (_, qa, ql) = test6(0.001, Method::Rk4, Interp::Quintic);
    println!("rk4 quintic residual {qa:e} rad/s^2, {ql:e} g");
}

#[test]
fn test6_euler_lands_where_napfldeul_did() {
    let (_, ang, lin) = test6(0.001, Method::Euler, Interp::Cubic);
    println!("euler residual {ang:e} rad/s^2, {lin:e} g");
    // The report: 29 to 35 g after correction for Tests 2, 4, 6.
    assert!((20.0..=40.0).contains(&lin), "euler residual {lin} g");
}

/// Figure 76 (Tests 20-24): ERTERM012..016, a 10,000 rad/s^2 0.1 s half-sine
/// about y with a linear half-sine along x, dt = 0.001. The captions of
/// Figures 66, 68, 70, 72, 74 give the peak of the uncorrected GDOTY and its
/// time; we take the largest sample and refine it by the parabola through
/// it and its neighbours (the captions' times lie between samples).
#[test]
fn figure_76_uncorrected_peaks() {
    let cases = [
        (
            include_str!("../../../testdata/erterm/ERTERM012.DAT"),
            14_688.0,
            0.0715,
        ),
        (
            include_str!("../../../testdata/erterm/ERTERM013.DAT"),
            13_393.0,
            0.0672,
        ),
        (
            include_str!("../../../testdata/erterm/ERTERM014.DAT"),
            12_282.0,
            0.0625,
        ),
        (
            include_str!("../../../testdata/erterm/ERTERM015.DAT"),
            11_362.0,
            0.0578,
        ),
        (
            include_str!("../../../testdata/erterm/ERTERM016.DAT"),
            10_613.0,
            0.0535,
        ),
    ];
    for (text, peak, time) in cases {
        let t = parse_erterm(text);
        let mut p = halfsines([0.0, 10_000.0, 0.0], 0.1);
        p.linear_g[0] = Pulse::HalfSine {
            peak: 50.0,
            duration: 0.1,
        };
        let run = lab(&t, p, 0.1, 0.001);
        let k = (0..run.len())
            .max_by(|&a, &b| run[a].measured[1].total_cmp(&run[b].measured[1]))
            .unwrap();
        let (f0, f1, f2) = (
            run[k - 1].measured[1],
            run[k].measured[1],
            run[k + 1].measured[1],
        );
        let shift = 0.5 * (f0 - f2) / (f0 - 2.0 * f1 + f2);
        let t_peak = run[k].time + shift * 0.001;
        let v_peak = f1 - 0.25 * (f0 - f2) * shift;
        println!("peak {v_peak:.1} at {t_peak:.5} (report {peak} at {time})");
        assert_relative_eq!(v_peak, peak, max_relative = 1e-3);
        assert_relative_eq!(t_peak, time, max_relative = 1e-3);
        // The linear input does not reach the angular estimate (Section 7.2:
        // "had there been no linear input, the results ... unchanged").
        let no_lin = lab(&t, halfsines([0.0, 10_000.0, 0.0], 0.1), 0.1, 0.001);
        assert_eq!(no_lin[k].measured[1], run[k].measured[1]);
        // Test 20's corrected peak: 10,000 +- 1 rad/s^2 (the report got 9,989).
        let corrected = correct(&t, &run, 0.001, Method::Rk4, Interp::Cubic);
        let cpeak = corrected
            .iter()
            .map(|s| s.truth[1])
            .fold(f64::MIN, f64::max);
        assert!((cpeak - 10_000.0).abs() <= 1.0, "corrected peak {cpeak}");
    }
}
