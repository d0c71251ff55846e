//! Tool output quoted in the docs is generated, and checked here, so that
//! it cannot drift from what the commands print.
//!
//! A quoted output is a block of a Markdown file (README.md, docs/*.md):
//!
//! ````text
//! ```sh
//! napcal fit --manifest cal/manifest.txt -o fit.coef
//! ```
//! <!-- BEGIN output: napcal fit --manifest cal/manifest.txt -o fit.coef -->
//! ```text
//! napcal: fitted 78 coefficients to 42 records (21042 samples)
//! ```
//! <!-- END output -->
//! ````
//!
//! * `<!-- BEGIN output: COMMAND -->` ... `<!-- END output -->` holds the
//!   output of COMMAND (stdout and stderr together, as a terminal shows
//!   them) in a `text` block. `<!-- BEGIN output (exit N): COMMAND -->`
//!   expects exit status N (a quoted refusal); otherwise it must be 0.
//! * `<!-- BEGIN output -->` (no command) holds the output of the whole `sh`
//!   block just above it, run as one script (a loop, a pipeline over
//!   several lines).
//! * `<!-- run: COMMAND -->` runs COMMAND without quoting anything (a step
//!   whose files a later output needs).
//! * Every COMMAND must be, word for word, a command line of a `sh` block
//!   above its marker (lines continued by `\`, `|`, `&&` or `||` joined,
//!   runs of blanks as one, a trailing `# comment` dropped): what runs is
//!   what the reader is shown.
//! * The commands of one file run in order, each by `bash -o pipefail`, in
//!   one scratch directory of their own, with the built tools first on PATH
//!   and `NAP` set to the repository root (the docs write `$NAP/testdata/...`);
//!   in the output the root's path is written `$NAP`.
//!
//! A block that differs fails the test, listing the command, the quoted
//! text and what the command printed. `NAP_BLESS=1` (or
//! `scripts/doc-outputs.sh`) rewrites the blocks instead.

use crate::common::{bin_dir, root};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const BEGIN: &str = "<!-- BEGIN output";
const END: &str = "<!-- END output -->";
const RUN: &str = "<!-- run: ";
const CLOSE: &str = " -->";

/// What a marker asks for.
#[derive(Debug)]
struct Marker {
    /// 0-based line of the marker.
    line: usize,
    /// The command as written; `None` for the whole `sh` block above.
    command: Option<String>,
    /// Expected exit status.
    exit: i32,
    /// `Some((first, end))`: the quoted block is lines `first..end` (the
    /// lines between BEGIN and END); `None` for a `run:` marker.
    block: Option<(usize, usize)>,
}

/// A command line of a `sh` block, normalised for comparison: blanks
/// collapsed, a trailing comment dropped.
fn normalise(line: &str) -> String {
    let words: Vec<&str> = line.split_whitespace().collect();
    let cut = words
        .iter()
        .position(|w| w.starts_with('#'))
        .unwrap_or(words.len());
    words[..cut].join(" ")
}

/// A fenced ```` ```sh ```` block: its 0-based closing line and its text.
#[derive(Debug, PartialEq)]
struct ShBlock {
    end: usize,
    text: String,
}

/// The `sh` blocks among `lines`.
fn sh_blocks(lines: &[&str]) -> Vec<ShBlock> {
    let mut out = Vec::new();
    let mut open: Option<(bool, String)> = None;
    for (i, l) in lines.iter().enumerate() {
        let t = l.trim_start();
        if t.starts_with("```") {
            match open.take() {
                Some((true, text)) => out.push(ShBlock { end: i, text }),
                Some((false, _)) => {}
                None => open = Some((t.trim_end() == "```sh", String::new())),
            }
            continue;
        }
        if let Some((true, text)) = open.as_mut() {
            text.push_str(l);
            text.push('\n');
        }
    }
    out
}

/// The logical command lines of the `sh` blocks among `lines`, each with
/// the 0-based closing line of its block; continuation lines (ending in
/// `\`, `|`, `&&` or `||`) joined.
fn sh_commands(lines: &[&str]) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for block in sh_blocks(lines) {
        let mut pending = String::new();
        for l in block.text.lines() {
            let t = l.trim_end();
            if let Some(head) = t.strip_suffix('\\') {
                pending.push_str(head);
                pending.push(' ');
            } else if t.ends_with('|') || t.ends_with("&&") {
                pending.push_str(t);
                pending.push(' ');
            } else {
                pending.push_str(t);
                let c = normalise(&pending);
                if !c.is_empty() {
                    out.push((block.end, c));
                }
                pending.clear();
            }
        }
    }
    out
}

/// The markers of a file (outside code blocks), or what is malformed.
fn markers(name: &str, lines: &[&str]) -> Result<Vec<Marker>, String> {
    let mut out = Vec::new();
    let mut fenced = false;
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i].trim();
        if l.starts_with("```") {
            fenced = !fenced;
            i += 1;
            continue;
        }
        if fenced {
            i += 1;
            continue;
        }
        if let Some(rest) = l.strip_prefix(RUN) {
            let command = rest
                .strip_suffix(CLOSE)
                .ok_or_else(|| format!("{name}:{}: a run marker ends in ` -->`", i + 1))?;
            out.push(Marker {
                line: i,
                command: Some(command.trim().to_string()),
                exit: 0,
                block: None,
            });
        } else if let Some(rest) = l.strip_prefix(BEGIN) {
            let bad = || {
                format!(
                    "{name}:{}: expected `{BEGIN}[ (exit N)][: COMMAND]{CLOSE}`",
                    i + 1
                )
            };
            // `rest` is `[ (exit N)][: COMMAND] -->`.
            let rest = rest.strip_suffix(CLOSE).ok_or_else(bad)?;
            let (exit, rest) = match rest.strip_prefix(" (exit ") {
                Some(r) => {
                    let (n, c) = r.split_once(')').ok_or_else(bad)?;
                    (n.trim().parse::<i32>().map_err(|_| bad())?, c)
                }
                None => (0, rest),
            };
            let command = match rest.strip_prefix(':') {
                Some(c) if !c.trim().is_empty() => Some(c.trim().to_string()),
                None if rest.is_empty() => None,
                _ => return Err(bad()),
            };
            let end = (i + 1..lines.len())
                .find(|&k| lines[k].trim() == END)
                .ok_or_else(|| format!("{name}:{}: no `{END}` after this marker", i + 1))?;
            out.push(Marker {
                line: i,
                command,
                exit,
                block: Some((i + 1, end)),
            });
            i = end;
        }
        i += 1;
    }
    Ok(out)
}

/// Runs `command` in `dir` as the docs say their commands run; returns the
/// exit status and the output (stdout and stderr in one stream).
fn run(command: &str, dir: &Path) -> (i32, String) {
    let path = std::env::var_os("PATH").unwrap_or_default();
    let mut paths = vec![bin_dir()];
    paths.extend(std::env::split_paths(&path));
    let out = Command::new("bash")
        .arg("-o")
        .arg("pipefail")
        .arg("-c")
        .arg(format!("exec 2>&1\n{command}"))
        .current_dir(dir)
        .env("PATH", std::env::join_paths(paths).unwrap())
        .env("NAP", root())
        .env("LC_ALL", "C")
        .env("TMPDIR", dir)
        .stdin(Stdio::null())
        .output()
        .expect("bash runs");
    let text = String::from_utf8_lossy(&out.stdout).replace(root().to_str().unwrap(), "$NAP");
    (out.status.code().unwrap_or(-1), text)
}

/// The quoted form of an output.
fn quoted(output: &str) -> String {
    let mut s = String::from("```text\n");
    s.push_str(output);
    if !output.is_empty() && !output.ends_with('\n') {
        s.push('\n');
    }
    s.push_str("```\n");
    s
}

/// The Markdown files that may hold markers.
fn documents() -> Vec<PathBuf> {
    let mut v = vec![root().join("README.md")];
    let mut docs: Vec<PathBuf> = fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    v.extend(docs);
    v
}

/// Checks (or, blessing, rewrites) one file; returns its problems and
/// whether it holds markers.
fn check(path: &Path, bless: bool) -> (Vec<String>, bool) {
    let name = path.strip_prefix(root()).unwrap().display().to_string();
    let text = fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let markers = match markers(&name, &lines) {
        Ok(m) => m,
        Err(e) => return (vec![e], true),
    };
    if markers.is_empty() {
        return (Vec::new(), false);
    }
    let shown = sh_commands(&lines);
    let blocks = sh_blocks(&lines);
    let scratch = tempfile::tempdir().unwrap();
    let mut problems = Vec::new();
    // (first, end, new text) of each block to rewrite.
    let mut rewrites = Vec::new();
    for m in &markers {
        let at = format!("{name}:{}", m.line + 1);
        let script = match &m.command {
            Some(c) => {
                let want = normalise(c);
                if !shown.iter().any(|(l, s)| *l < m.line && *s == want) {
                    problems.push(format!(
                        "{at}: `{c}` is not a command of a sh block above the marker"
                    ));
                }
                c.clone()
            }
            // The whole sh block that closes just above the marker (blank
            // lines between them allowed).
            None => match blocks.iter().rev().find(|b| b.end < m.line) {
                Some(b) if lines[b.end + 1..m.line].iter().all(|l| l.trim().is_empty()) => {
                    b.text.clone()
                }
                _ => {
                    problems.push(format!("{at}: no sh block just above the marker"));
                    continue;
                }
            },
        };
        let (code, output) = run(&script, scratch.path());
        if code != m.exit {
            problems.push(format!(
                "{at}: `{}` exited with {code}, the marker expects {}:\n{output}",
                script.trim_end(),
                m.exit
            ));
            continue;
        }
        let Some((first, end)) = m.block else {
            continue;
        };
        let now = quoted(&output);
        let was: String = lines[first..end].iter().map(|l| format!("{l}\n")).collect();
        if was != now {
            if bless {
                rewrites.push((first, end, now));
            } else {
                problems.push(format!(
                    "{at}: the output of `{}` has changed.\nquoted:\n{was}printed:\n{now}",
                    script.trim_end()
                ));
            }
        }
    }
    if bless && !rewrites.is_empty() && problems.is_empty() {
        let mut out = String::new();
        let mut next = 0;
        for (first, end, new) in rewrites {
            for l in &lines[next..first] {
                out.push_str(l);
                out.push('\n');
            }
            out.push_str(&new);
            next = end;
        }
        for l in &lines[next..] {
            out.push_str(l);
            out.push('\n');
        }
        fs::write(path, out).unwrap();
    }
    (problems, true)
}

#[test]
fn quoted_outputs_are_what_the_commands_print() {
    let bless = std::env::var_os("NAP_BLESS").is_some();
    let mut problems = Vec::new();
    let mut with_markers = Vec::new();
    for doc in documents() {
        let (p, any) = check(&doc, bless);
        problems.extend(p);
        if any {
            with_markers.push(doc.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    assert!(
        problems.is_empty(),
        "{}\n\n(rerun with NAP_BLESS=1, or scripts/doc-outputs.sh, to rewrite the quoted \
         outputs; a command that fails or is not shown must be mended by hand)",
        problems.join("\n\n")
    );
    // The docs this mechanism was made for must keep using it.
    for doc in [
        "README.md",
        "CALIBRATION.md",
        "FORMATS.md",
        "REPORT-STUDIES.md",
    ] {
        assert!(
            with_markers.iter().any(|d| d == doc),
            "{doc} quotes tool output but holds no generated block"
        );
    }
}

/// The parser of the markers, on a document written here.
#[test]
fn markers_and_shown_commands_are_parsed_as_documented() {
    let doc = "\
# T
```sh
a --x 1 \\
  --y 2      # a comment
b |
  c
```
<!-- run: b | c -->
<!-- BEGIN output (exit 1): a --x 1 --y 2 -->
```text
old
```
<!-- END output -->
```text
<!-- run: not a marker inside a code block -->
```
<!-- BEGIN output -->
<!-- END output -->
";
    let lines: Vec<&str> = doc.lines().collect();
    assert_eq!(
        sh_commands(&lines),
        vec![(6, "a --x 1 --y 2".to_string()), (6, "b | c".to_string())]
    );
    assert_eq!(
        sh_blocks(&lines),
        vec![ShBlock {
            end: 6,
            text: "a --x 1 \\\n  --y 2      # a comment\nb |\n  c\n".to_string()
        }]
    );
    let m = markers("t.md", &lines).unwrap();
    assert_eq!(m.len(), 3);
    assert_eq!(
        (m[0].line, m[0].command.as_deref(), m[0].exit),
        (7, Some("b | c"), 0)
    );
    assert!(m[0].block.is_none());
    assert_eq!(
        (m[1].command.as_deref(), m[1].exit, m[1].block),
        (Some("a --x 1 --y 2"), 1, Some((9, 12)))
    );
    assert_eq!(
        (m[2].command.as_deref(), m[2].block),
        (None, Some((17, 17)))
    );
    assert!(
        markers("t.md", &["<!-- BEGIN output: x -->"]).is_err(),
        "no END"
    );
    for bad in [
        "<!-- BEGIN output (exit z): x -->",
        "<!-- BEGIN output: -->",
        "<!-- BEGIN outputs -->",
        "<!-- run: x",
    ] {
        assert!(markers("t.md", &[bad, END]).is_err(), "{bad}");
    }
    assert_eq!(quoted("a\nb"), "```text\na\nb\n```\n");
    assert_eq!(quoted(""), "```text\n```\n");
}

/// A command's output is read with stderr in its place, the root written
/// `$NAP`, and its exit status kept.
#[test]
fn commands_run_in_the_scratch_directory_with_the_tools_on_path() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out) = run("echo out; echo err >&2; echo \"$NAP\"; exit 3", dir.path());
    assert_eq!((code, out.as_str()), (3, "out\nerr\n$NAP\n"));
    let (code, out) = run("command -v creatmat && touch here && ls", dir.path());
    let tool = bin_dir().join("creatmat").display().to_string();
    let tool = tool.replace(root().to_str().unwrap(), "$NAP");
    assert_eq!((code, out), (0, format!("{tool}\nhere\n")));
    // pipefail: a failure early in a pipeline is the pipeline's failure.
    assert_ne!(run("false | cat", dir.path()).0, 0);
}
