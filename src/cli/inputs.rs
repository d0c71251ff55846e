//! A run's inputs before and as they are read: stdin taken once, the
//! files that channel specs read (for the `RunFiles` check), an input
//! opened under its name, and the warnings of a record's gaps.

use anyhow::{anyhow, Context, Result};
use nap_io::input::Gap;
use nap_io::output::{display_name, open_input};
use std::io::BufRead;

/// Whether more than one whole channel reads stdin, or stdin feeds both a
/// whole channel and columns: it can be read once.
pub fn stdin_conflict<'a>(specs: impl IntoIterator<Item = &'a str>) -> bool {
    let (mut whole, mut columns) = (0, 0);
    for s in specs {
        if s == "-" {
            whole += 1;
        } else if s.starts_with("-:") {
            columns += 1;
        }
    }
    whole > 1 || (whole == 1 && columns > 0)
}

/// The files that channel specs read (`nap_io::channels::spec_files`), as
/// the inputs of a [`RunFiles`](nap_io::output::RunFiles) check, so that
/// `-o` cannot name one of them.
pub fn spec_inputs<'a>(specs: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    specs
        .into_iter()
        .flat_map(nap_io::channels::spec_files)
        .map(|p| p.to_string_lossy().into_owned())
        .collect()
}

/// Refuses, before anything is read, two inputs that both read stdin
/// (`--coef - --input -`): the first would take all of it and the second
/// find it empty. `inputs` are `(flag, path)`.
pub fn one_stdin(inputs: &[(&str, Option<&str>)]) -> Result<()> {
    let dashes: Vec<&str> = inputs
        .iter()
        .filter(|(_, p)| *p == Some("-"))
        .map(|(f, _)| *f)
        .collect();
    match dashes[..] {
        [] | [_] => Ok(()),
        [a, b] => Err(anyhow!(
            "{a} and {b} both read stdin (`-`), which holds one input: give one of them as a file"
        )),
        [.., last] => Err(anyhow!(
            "{} and {last} all read stdin (`-`), which holds one input: give all but one of \
             them as files",
            dashes[..dashes.len() - 1].join(", ")
        )),
    }
}

/// Opens an input (`-` is stdin) and names it for messages (`<stdin>`);
/// failing, `cannot open NAME: why`.
pub fn open_named(path: &str) -> Result<(Box<dyn BufRead>, String)> {
    let name = display_name(path, true);
    let r = open_input(path).with_context(|| format!("cannot open {name}"))?;
    Ok((r, name))
}

/// Gaps reported one by one before the rest are only counted.
const GAP_WARNINGS: usize = 3;

/// A `tool: warning: ...` line on stderr for each of the first
/// [`GAP_WARNINGS`] gaps of a record (whole missing samples, accepted by
/// the uniformity rule), then one line saying that further ones are not
/// reported.
pub fn gap_warner(tool: &'static str) -> impl FnMut(&Gap) + Send + 'static {
    let mut seen = 0usize;
    move |g: &Gap| {
        seen += 1;
        if seen <= GAP_WARNINGS {
            eprintln!("{tool}: warning: {g}");
        }
        if seen == GAP_WARNINGS + 1 {
            eprintln!(
                "{tool}: warning: {}: more gaps; not reported one by one",
                g.name
            );
        }
    }
}
