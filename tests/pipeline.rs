//! The tools as a Unix toolkit, run through a shell: the README chain from an
//! error matrix to a corrected trace, closed pipes, and every tool's --help
//! example on the shipped testdata.

use crate::common::{assert_no_panic, parse_csv, test6_lab, Dir};

/// The README chain: error matrix -> coefficients -> corrected lab run ->
/// one parameter.
const README_CHAIN: &str = "creatmat E.DAT | napfld --coef - --input lab.csv | conv --param RX";

/// Largest |corrected - true| accepted for the linear channels of Test 6
/// (g). Ours is about 4e-5 g; the report's NAPFLDRK left 29-35 g.
const RX_TOLERANCE: f64 = 1e-3;

#[test]
fn the_readme_chain_recovers_the_true_rx_of_an_angular_only_run() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    let r = dir.sh(README_CHAIN);
    r.quiet_ok();
    let (names, rx) = parse_csv(r.out());
    assert_eq!(names, ["time", "rx"]);
    let (_, lab) = parse_csv(&dir.read("lab.csv"));
    assert_eq!(rx.len(), lab.len());
    let mut worst: f64 = 0.0;
    for (got, truth) in rx.iter().zip(&lab) {
        assert_eq!(got[0], truth[0], "same times");
        // Test 6 has no linear input: the true RX is 0 throughout, while
        // the package reports up to tenths of a g (QDOTX).
        assert_eq!(truth[4], 0.0);
        worst = worst.max((got[1] - truth[4]).abs());
    }
    assert!(worst < RX_TOLERANCE, "largest |RX error| {worst} g");
    let qdotx = lab.iter().map(|r| r[10].abs()).fold(0.0, f64::max);
    assert!(
        qdotx > 100.0 * RX_TOLERANCE,
        "the uncorrected error is large"
    );
}

#[test]
fn the_chain_through_pipes_equals_the_chain_through_files() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    let piped = dir.sh(README_CHAIN);
    piped.quiet_ok();
    let files = dir.sh(
        "creatmat E.DAT -o E.coef && napfld --coef E.coef --input lab.csv -o fld.csv \
         && conv --param RX fld.csv -o rx.csv",
    );
    files.quiet_ok();
    assert_eq!(piped.out(), dir.read("rx.csv"));
    // stdin as `-` and as nothing, for each tool that reads one input.
    let stdin = dir.sh(
        "creatmat - < E.DAT > E2.coef && napfld --coef E2.coef --input - < lab.csv \
         | conv --param RX -",
    );
    stdin.quiet_ok();
    assert_eq!(stdin.out(), piped.out());
}

/// Runs `producer | head -1` and returns (the producer's exit status as
/// the shell saw it, head's output, the producer's stderr).
fn closed_pipe(dir: &Dir, producer: &str) -> (String, String, String) {
    let r = dir.sh(&format!(
        "{{ {producer} 2> err.txt; echo $? > status.txt; }} | head -1"
    ));
    r.ok();
    (
        dir.read("status.txt"),
        r.out().to_string(),
        dir.read("err.txt"),
    )
}

#[test]
fn a_closed_pipe_ends_each_tool_quietly_with_exit_0() {
    let dir = Dir::new();
    test6_lab(&dir, false);
    dir.sh("creatmat E.DAT -o E.coef").quiet_ok();
    // Outputs of megabytes, far beyond a pipe's buffer, so that the write
    // after `head` has gone really fails with a broken pipe.
    dir.sh("napfld --coef E.coef --wdot-x halfsine:1000,0.1 --end 20 -o big.csv")
        .quiet_ok();
    let producers = [
        "napfld --coef E.coef --wdot-x halfsine:1000,0.1 --end 20",
        "naplab --errors E.DAT --wdot-x halfsine:1000,0.1 --end 20",
        "conv --param gdotx --param qdotx big.csv",
        "expfile --dt 0.001 --samples 400000",
    ];
    for p in producers {
        let (status, out, err) = closed_pipe(&dir, p);
        assert_eq!(status.trim(), "0", "{p}: exit status; stderr: {err}");
        assert_eq!(err, "", "{p}: stderr");
        assert_eq!(out.lines().count(), 1, "{p}");
    }
}

/// The example lines of a tool's --help: the indented lines after the
/// line that starts with `Example`.
fn examples(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| !l.starts_with("Example"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .map(|l| l.trim().to_string())
        .collect()
}

#[test]
fn every_help_has_a_description_units_and_an_example_that_runs_on_the_testdata() {
    let tools = [
        "creatmat",
        "naplab",
        "napfld",
        "conv",
        "expfile",
        "uds2ascii",
        "nap9",
        "napcal",
        "napplot",
        "napcfc",
        "napinj",
        "naprun",
    ];
    for tool in tools {
        let dir = Dir::new();
        let r = dir.run(tool, &["--help"]);
        r.quiet_ok();
        let help = r.out();
        let first = help.lines().next().unwrap_or("");
        assert!(first.len() > 20, "{tool}: one-line description: {first:?}");
        // uds2ascii passes the file's own units through (YUNITS).
        assert!(
            help.contains("in/s^2") || help.contains("rad/s^2") || help.contains("YUNITS"),
            "{tool}: --help names no units"
        );
        let lines = examples(help);
        assert!(!lines.is_empty(), "{tool}: --help has no example");
        // Run in order in one directory: a later line may use what an
        // earlier one wrote.
        for line in lines {
            let run = dir.sh(&line);
            assert_no_panic(&run.stderr);
            assert_eq!(run.code, 0, "{tool} example `{line}`:\n{}", run.stderr);
            // napcal reports what it wrote and fitted on stderr by design.
            for t in tools.iter().filter(|t| **t != "napcal") {
                assert!(
                    !run.stderr.contains(&format!("{t}: ")),
                    "{tool} example `{line}` reported an error:\n{}",
                    run.stderr
                );
            }
        }
    }
}
