//! The command line parsed: each tool's own help for a shared flag block,
//! its tips for flags it lacks (in place of clap's guess), value names in
//! any case, and usage errors (exit 2) in clap's form.

use super::flags::PulseArgs;

/// Parses the command line into `A`, first replacing the help of the
/// arguments named in `help` (`(id, text)`): a flattened block such as
/// [`RunFlags`](crate::cli::RunFlags) states each tool's own defaults that
/// way. Exits as clap does on a usage error or `--help`.
pub fn parse_with_help<A: clap::Parser>(help: &[(&'static str, &'static str)]) -> A {
    parse_hinted(help, &[])
}

/// A tool's own tip for a flag it does not have, in place of clap's guess:
/// `(flag, tip)`, or `(subcommand flag, tip)` for a flag of one
/// subcommand (`"plan -o"`). clap suggests the nearest name by spelling
/// (`--noise-linear` -> `--noise-angular`) or, beside a positional
/// argument, `-- --errors` (to pass the flag as a value): where that
/// misleads, the tool says what the user meant.
pub type FlagHint = (&'static str, &'static str);

/// [`parse_with_help`], with the values of every value enum taken in any
/// case, and an unknown flag listed in `hints` given the tool's tip instead
/// of clap's suggestion.
pub fn parse_hinted<A: clap::Parser>(
    help: &[(&'static str, &'static str)],
    hints: &[FlagHint],
) -> A {
    // Value names in any case (`--format CSV`): they are words, not codes.
    fn any_case(a: clap::Arg) -> clap::Arg {
        if a.get_possible_values().is_empty() || !a.get_action().takes_values() {
            a
        } else {
            a.ignore_case(true)
        }
    }
    let mut cmd = A::command()
        .mut_args(any_case)
        .mut_subcommands(|c| c.mut_args(any_case));
    for &(id, text) in help {
        cmd = cmd.mut_arg(id, |a| a.help(text));
    }
    let matches = cmd
        .clone()
        .try_get_matches()
        .unwrap_or_else(|e| with_hint(e, hints, &mut cmd).exit());
    A::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}

/// `e` with the tip of `hints` for its unknown flag, if it has one (a
/// subcommand's hints apply when the command line's first word names it),
/// and the plain usage of `cmd` (or of that subcommand) in place of the one
/// clap drew with its guess in it.
fn with_hint(mut e: clap::Error, hints: &[FlagHint], cmd: &mut clap::Command) -> clap::Error {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if e.kind() != ErrorKind::UnknownArgument {
        return e;
    }
    let Some(ContextValue::String(arg)) = e.get(ContextKind::InvalidArg) else {
        return e;
    };
    let flag = arg.split('=').next().unwrap_or(arg).to_string();
    let subcommand = std::env::args()
        .nth(1)
        .filter(|s| cmd.find_subcommand(s).is_some());
    let tip = hints
        .iter()
        .find_map(|&(key, tip)| match key.split_once(' ') {
            Some((sub, f)) => (subcommand.as_deref() == Some(sub) && f == flag).then_some(tip),
            None => (key == flag).then_some(tip),
        });
    if let Some(tip) = tip {
        e.remove(ContextKind::SuggestedArg);
        e.insert(
            ContextKind::Suggested,
            ContextValue::StyledStrs(vec![tip.into()]),
        );
        let name = called_as(cmd);
        *cmd = cmd.clone().bin_name(name);
        cmd.build();
        let usage = match subcommand.and_then(|s| cmd.find_subcommand_mut(s)) {
            Some(sub) => sub.render_usage(),
            None => cmd.render_usage(),
        };
        e.insert(ContextKind::Usage, ContextValue::StyledStr(usage));
    }
    e
}

/// Exits with a usage error (exit 2, clap's form) saying `message`.
pub fn usage_error<A: clap::CommandFactory>(message: impl std::fmt::Display) -> ! {
    let cmd = A::command();
    let name = called_as(&cmd);
    cmd.bin_name(name)
        .error(clap::error::ErrorKind::MissingRequiredArgument, message)
        .exit()
}

/// The tool's name as it was called (as clap names it in its own errors),
/// else `cmd`'s.
fn called_as(cmd: &clap::Command) -> String {
    std::env::args_os()
        .next()
        .and_then(|a| {
            std::path::Path::new(&a)
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
        })
        .unwrap_or_else(|| cmd.get_name().to_string())
}

/// Refuses a run of the field or laboratory model with no input at all
/// (neither `--input` nor a pulse flag), which would otherwise be a run of
/// zeros; a usage error (exit 2).
pub fn require_input<A: clap::CommandFactory>(input: Option<&str>, pulses: &PulseArgs) {
    if input.is_none() && !pulses.any() {
        usage_error::<A>(
            "no input: give --input FILE (a measured record) or at least one pulse \
             (--wdot-x, --wdot-y, --wdot-z, --acc-x, --acc-y, --acc-z)",
        );
    }
}
