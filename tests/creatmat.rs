//! creatmat through the built binary: the shipped matrices, stdin, and
//! malformed files.

use crate::common::{assert_fails, testdata, Dir};
use nap_core::Mat6;

const ALL: [&str; 19] = [
    "ERTERM000",
    "ERTERM001",
    "ERTERM002",
    "ERTERM003",
    "ERTERM004",
    "ERTERM005",
    "ERTERM006",
    "ERTERM007",
    "ERTERM008",
    "ERTERM009",
    "ERTERM010",
    "ERTERM011",
    "ERTERM012",
    "ERTERM013",
    "ERTERM014",
    "ERTERM015",
    "ERTERM016",
    "ERTERMA",
    "ERTERMB",
];

fn read_coef(text: &str) -> nap_core::SystemMatrices {
    nap_io::read_coefficients(text.as_bytes(), "out").unwrap()
}

#[test]
fn every_shipped_matrix_gives_a_finite_well_conditioned_system() {
    let d = Dir::new();
    for m in ALL {
        let f = testdata(&format!("erterm/{m}.DAT"));
        let o = d.run("creatmat", &[&f]);
        assert!((o.code == 0), "{m}: {}", o.stderr.clone());
        let sys = read_coef(o.out());
        let field = sys.field().unwrap();
        assert!(field.condition < 10.0, "{m}: condition {}", field.condition);
        assert!(sys
            .a_plus_i
            .iter()
            .chain(sys.b.iter())
            .all(|v| v.is_finite()));
        // [C][A+I] = I
        assert!((field.c * sys.a_plus_i - Mat6::identity()).amax() < 1e-12);
    }
}

#[test]
fn erterm000_is_the_identity() {
    let d = Dir::new();
    let o = d.run("creatmat", &[&testdata("erterm/ERTERM000.DAT")]);
    let sys = read_coef(o.out());
    assert_eq!(sys.a_plus_i, Mat6::identity());
    assert_eq!(sys.b, Mat6::zeros());
    assert_eq!(sys.bi, nap_core::Vec6::zeros());
}

#[test]
fn stdin_and_output_file_give_the_same_bytes_as_stdout() {
    let d = Dir::new();
    let f = testdata("erterm/ERTERM004.DAT");
    let direct = (d.run("creatmat", &[&f])).out().to_string();
    let text = std::fs::read(&f).unwrap();
    let piped = d.run_stdin("creatmat", &["-"], Some(&text));
    assert!((piped.code == 0));
    // Only the provenance comment names the input differently.
    let strip = |s: &str| {
        s.lines()
            .filter(|l| !l.contains("creatmat"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(strip(&direct), strip(piped.out()));
    let o = d.run("creatmat", &[&f, "-o", "c.coef"]);
    assert!((o.code == 0) && o.stdout.is_empty());
    assert_eq!(d.read("c.coef"), direct);
}

#[test]
fn report_model_reproduces_the_printed_formulas() {
    // ERTERM006: a 1 g bias on the origin y sensor; the printed CA0 drops it.
    let d = Dir::new();
    let f = testdata("erterm/ERTERM006.DAT");
    let exact = read_coef((d.run("creatmat", &[&f])).out());
    let report = read_coef((d.run("creatmat", &[&f, "--model", "report"])).out());
    let g = nap_core::constants::G;
    assert!((exact.bi[2] + g / 3.0).abs() < 1e-12);
    assert_eq!(report.bi[2], 0.0);
    assert_eq!(exact.bi[4], g);
}

const GOOD: &str = "0,0.001,0.1,1.5\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n\
0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n";

/// GOOD with line `n` (1-based) replaced.
fn with_line(n: usize, line: &str) -> String {
    let mut v: Vec<&str> = GOOD.lines().collect();
    v[n - 1] = line;
    v.join("\n") + "\n"
}

fn bad(name: &str, text: &str, needle: &str) {
    let d = Dir::new();
    let f = d.write(name, text);
    let o = d.run("creatmat", &[f.as_str(), "-o", "out.coef"]);
    assert_fails(&o, "creatmat", needle);
    assert_eq!(d.listing(), vec![name.to_string()], "no output left behind");
}

#[test]
fn ten_rows_are_refused() {
    bad("e.dat", &format!("{GOOD}0,0,0,0,0,0,0\n"), "e.dat:11:");
}

#[test]
fn a_short_row_is_refused() {
    bad("e.dat", &with_line(2, "0,0,0,0,0,0"), "e.dat:2:");
}

#[test]
fn a_word_is_refused() {
    bad("e.dat", &with_line(3, "0,0,zero,0,0,0,0"), "e.dat:3:");
}

#[test]
fn nan_is_refused() {
    bad("e.dat", &with_line(5, "0,NaN,0,0,0,0,0"), "e.dat:5:");
}

#[test]
fn a_zero_arm_is_refused() {
    bad("e.dat", &with_line(1, "0,0.001,0.1,0"), "e.dat:1:");
}

#[test]
fn an_empty_file_is_refused() {
    bad("e.dat", "", "e.dat");
}

#[test]
fn a_missing_file_is_refused() {
    let d = Dir::new();
    let o = d.run("creatmat", &["nope.dat", "-o", "out.coef"]);
    assert_fails(&o, "creatmat", "nope.dat");
    assert!(d.listing().is_empty());
}

#[test]
fn a_singular_system_is_an_error_not_a_division_by_zero() {
    // E011 = -1: the origin x sensor sees nothing of x; row 4 of [A+I] is 0.
    bad("e.dat", &with_line(2, "0,-1,0,0,0,0,0"), "singular");
}

#[test]
fn an_ill_conditioned_system_gives_its_condition_number() {
    bad(
        "e.dat",
        &with_line(2, "0,-0.99999999999999,0,0,0,0,0"),
        "condition number",
    );
}

mod properties {
    use nap_core::{Coefficients, ErrorTerms, Mat6, Model, SystemMatrices};
    use proptest::prelude::*;

    /// Random small error terms: biases up to 50 in/s^2, sensitivities up
    /// to 5 %, location errors up to 0.4 in, arms 1-3 in.
    fn terms() -> impl Strategy<Value = ErrorTerms> {
        (
            prop::array::uniform9(prop::array::uniform7(-1.0f64..1.0)),
            prop::array::uniform3(1.0f64..3.0),
        )
            .prop_map(|(rows, arms)| {
                let mut t = ErrorTerms::perfect(1.5);
                t.arms = nap_core::Arms(arms);
                for (r, src) in t.rows.iter_mut().zip(rows) {
                    r[0] = 50.0 * src[0];
                    for k in 1..4 {
                        r[k] = 0.05 * src[k];
                    }
                    for k in 4..7 {
                        r[k] = 0.4 * src[k];
                    }
                }
                t
            })
    }

    proptest! {
        #[test]
        fn c_times_a_plus_i_is_the_identity(t in terms()) {
            let sys = SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&t, Model::Exact));
            let f = sys.field().unwrap();
            prop_assert!((f.c * sys.a_plus_i - Mat6::identity()).amax() <= 1e-12);
        }

        #[test]
        fn the_written_coefficient_file_reads_back_bit_identical(t in terms()) {
            let sys = SystemMatrices::from_coefficients(&Coefficients::from_error_terms(&t, Model::Exact));
            let f = sys.field().unwrap();
            let mut buf = Vec::new();
            nap_io::write_coefficients(&mut buf, &["test"], &sys, &f).unwrap();
            let back = nap_io::read_coefficients(&buf[..], "buf").unwrap();
            prop_assert_eq!(back, sys);
            // And the recomputed field matrices are the same bits too.
            prop_assert_eq!(back.field().unwrap(), f);
        }
    }
}
