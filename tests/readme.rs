//! The README's shell commands, as written (its ```` ```sh ```` blocks).
//!
//! * "On a fresh machine" must hold exactly two commands, the main job
//!   (one script, so that what it runs can grow behind its name) and the
//!   tests (`cargo test --workspace`, which `.ci/run` runs verbatim). They
//!   are checked, not run: the second is this test's own command.
//! * Every other `sh` block runs, in order, in one bash session, as a
//!   newcomer pasting them would run them: from the root of a checkout,
//!   here a stand-in one (the repository's `testdata`, and
//!   `target/release` holding the tools this test was built with), with a
//!   `cargo` that records its arguments instead of building. Each command
//!   must succeed, and the checkout must hold no new file afterwards.

use crate::common::{bin_dir, root};
use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};

/// The section whose two commands do everything on a fresh machine.
const FRESH: &str = "On a fresh machine";

/// The README's `sh` blocks, each with the `## ` heading it stands under.
fn sh_blocks(readme: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut heading = String::new();
    let mut block: Option<(bool, String)> = None;
    for line in readme.lines() {
        if line.trim_start().starts_with("```") {
            match block.take() {
                Some((true, text)) => out.push((heading.clone(), text)),
                Some((false, _)) => {}
                None => block = Some((line.trim() == "```sh", String::new())),
            }
            continue;
        }
        match block.as_mut() {
            Some((_, text)) => {
                text.push_str(line);
                text.push('\n');
            }
            None => {
                if let Some(h) = line.strip_prefix("## ") {
                    heading = h.trim().to_string();
                }
            }
        }
    }
    out
}

fn readme() -> String {
    fs::read_to_string(root().join("README.md")).unwrap()
}

#[test]
fn a_fresh_machine_needs_exactly_the_main_job_and_the_tests() {
    let blocks: Vec<String> = sh_blocks(&readme())
        .into_iter()
        .filter(|(h, _)| h == FRESH)
        .map(|(_, b)| b)
        .collect();
    assert_eq!(
        blocks,
        ["scripts/verify-report.sh\n", "cargo test --workspace\n"],
        "README \"{FRESH}\": one command for the main job, one for the tests"
    );

    // The main job is one executable script that builds every tool (the
    // README's other examples use them all).
    let script = root().join("scripts/verify-report.sh");
    let text = fs::read_to_string(&script).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = fs::metadata(&script).unwrap().permissions().mode();
        assert_ne!(
            mode & 0o111,
            0,
            "scripts/verify-report.sh is not executable"
        );
    }
    let build: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("cargo build"))
        .collect();
    assert!(
        !build.is_empty()
            && build
                .iter()
                .all(|l| l.contains("--release") && l.contains("--bins") && !l.contains("--bin ")),
        "the main job must build every tool: {build:?}"
    );

    // CI runs the README's test command as it is written.
    let ci = fs::read_to_string(root().join(".ci/run")).unwrap();
    assert!(
        ci.lines().any(|l| l.trim() == "cargo test --workspace"),
        ".ci/run does not run `cargo test --workspace`:\n{ci}"
    );
}

/// Every name under `dir`, recursively, without following symbolic links.
fn tree(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let e = e.unwrap();
            let p = e.path();
            out.push(p.strip_prefix(dir).unwrap().display().to_string());
            if e.file_type().unwrap().is_dir() {
                stack.push(p);
            }
        }
    }
    out.sort();
    out
}

#[cfg(unix)]
#[test]
fn the_other_commands_run_as_written_and_leave_the_checkout_clean() {
    use std::os::unix::fs::{symlink, PermissionsExt};

    let script: String = sh_blocks(&readme())
        .into_iter()
        .filter(|(h, _)| h != FRESH)
        .map(|(_, b)| b)
        .collect();
    assert!(
        script.contains("naplab") && script.contains("napfld"),
        "the README shows no pipeline:\n{script}"
    );

    let tmp = tempfile::tempdir().unwrap();
    // The stand-in checkout.
    let checkout = tmp.path().join("nap");
    fs::create_dir_all(checkout.join("target")).unwrap();
    symlink(root().join("testdata"), checkout.join("testdata")).unwrap();
    symlink(bin_dir(), checkout.join("target/release")).unwrap();
    let before = tree(&checkout);
    // A cargo that records what it was asked to do.
    let shims = tmp.path().join("shims");
    fs::create_dir(&shims).unwrap();
    let log = tmp.path().join("cargo.log");
    fs::write(
        shims.join("cargo"),
        "#!/bin/sh\necho \"$*\" >> \"$CARGO_LOG\"\n",
    )
    .unwrap();
    fs::set_permissions(shims.join("cargo"), fs::Permissions::from_mode(0o755)).unwrap();
    let scratch = tmp.path().join("tmp");
    fs::create_dir(&scratch).unwrap();

    let path = std::env::var_os("PATH").unwrap_or_default();
    let mut paths = vec![shims];
    paths.extend(std::env::split_paths(&path));
    let out = Command::new("bash")
        .arg("-c")
        .arg(format!("set -eo pipefail\n{script}"))
        .current_dir(&checkout)
        .env("PATH", std::env::join_paths(paths).unwrap())
        .env("TMPDIR", &scratch)
        .env("CARGO_LOG", &log)
        .env_remove("NAP")
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "the README's commands failed ({}):\n{script}\nstderr:\n{stderr}",
        out.status
    );
    assert!(!stderr.contains("command not found"), "{stderr}");

    // What they did: built every tool, ran the pipeline to its end (conv's
    // corrected RX, 101 samples of the 0.1 s run), measured the residuals.
    assert_eq!(
        fs::read_to_string(&log).unwrap_or_default(),
        "build --release --bins\n",
        "the README builds the tools with `cargo build --release --bins`"
    );
    let rx = stdout
        .lines()
        .skip_while(|l| *l != "time,rx")
        .take_while(|l| !l.is_empty() && l.contains(','))
        .count();
    assert_eq!(rx, 102, "conv's header and 101 rows of RX:\n{stdout}");
    assert_eq!(
        stderr
            .matches("residual against lab.csv (101 samples):")
            .count(),
        2,
        "{stderr}"
    );

    // Nothing new in the checkout; the files went to the scratch directory.
    assert_eq!(
        tree(&checkout),
        before,
        "the README's commands left files in the checkout"
    );
    let left = tree(&scratch);
    assert!(
        left.iter().any(|p| p.ends_with("lab.csv")),
        "the pipeline wrote no lab.csv in its scratch directory: {left:?}"
    );
}

#[test]
fn the_report_is_named_where_to_get_it_not_by_a_path_a_clone_lacks() {
    let r = readme();
    assert!(
        r.contains("DOT HS-807-370") && r.contains("PB89-233597"),
        "{r}"
    );
    // A path into the workspace may be mentioned only as the workspace's.
    for (i, line) in r.lines().enumerate() {
        if line.contains("../shared/") {
            assert!(
                r.lines()
                    .skip(i.saturating_sub(2))
                    .take(3)
                    .any(|l| l.contains("workspace")),
                "README line {}: a path a clone does not have: {line}",
                i + 1
            );
        }
    }
}

/// Every tool (each `src/bin/*.rs`) has its row in the README's table of
/// tools, and its `--help` points at docs/FORMATS.md (every format it reads
/// or writes is there).
#[test]
fn every_tool_is_in_the_readme_and_its_help_points_at_the_formats() {
    let r = readme();
    let mut tools: Vec<String> = fs::read_dir(root().join("src/bin"))
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "rs").then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    tools.sort();
    assert!(tools.len() >= 9, "{tools:?}");
    assert!(root().join("docs/FORMATS.md").is_file());
    for tool in tools {
        assert!(
            r.lines().any(|l| l.starts_with(&format!("| `{tool}` |"))),
            "README's table of tools has no row for {tool}"
        );
        let out = Command::new(bin_dir().join(&tool))
            .arg("--help")
            .output()
            .unwrap();
        let help = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{tool} --help failed");
        assert!(
            help.contains("docs/FORMATS.md"),
            "{tool} --help does not point at docs/FORMATS.md:\n{help}"
        );
    }
}
