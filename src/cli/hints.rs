//! The flag that mends a library's error: the libraries' messages name no
//! flag (`--dt`, `--samples`), so the tools add it here; and, for a file
//! of another kind, what it looks like and which tool reads it.

use anyhow::anyhow;
use nap_core::decimal::Short;
use nap_io::channels::{ChannelError, IntervalFrom};
use nap_io::detect::FileKind;
use nap_io::error::{FormatError, ParseError};
use nap_io::isomme::{IsoError, IsoParseError};
use nap_io::numbers::fmt_f64;
use nap_io::output::display_name;
use nap_io::reference::ReferenceError;

/// A model input's error as the user sees it (napfld's and naplab's
/// `--input` at `path`): a reader's error names its file and line, and says
/// which tool reads the file when it is of another kind ([`wrong_tool`]);
/// a time outside the record names the record's first or last sample and
/// the flag that keeps the run inside it; past the record's end, with the
/// run's end time `end` (the grid's last time), that time rather than the
/// integrator's own (an RK4 stage half a step on).
pub fn record_error<E>(path: &str, e: nap_core::StreamError<E>, end: Option<f64>) -> anyhow::Error
where
    E: std::error::Error + Send + Sync + 'static,
{
    use nap_core::StreamError;
    let name = display_name(path, true);
    match e {
        StreamError::Source(inner) => wrong_tool(anyhow::Error::new(inner), path, model_input),
        StreamError::OutOfRange { t, first, .. } if t < first => {
            anyhow!("{name}: {e}; give --start {} or later", Short(first))
        }
        StreamError::OutOfRange {
            t,
            last: Some(last),
            ..
        } if t > last && end.is_some_and(|end| end > last) => anyhow!(
            "{name}: the record ends at {} s, before the run's end time {} s; give --end {} or \
             earlier",
            Short(last),
            Short(end.unwrap_or(last)),
            Short(last)
        ),
        StreamError::OutOfRange {
            last: Some(last), ..
        } => anyhow!("{name}: {e}; give --end {} or earlier", Short(last)),
        other => anyhow!("{name}: {other}"),
    }
}

/// Lines of a file's head within which a reader's failure counts as
/// "early" for [`wrong_tool`]: the file's first data lines, past the
/// comment block the report's files open with.
const EARLY_LINES: u64 = 64;

/// `e`, the error of reading `path`, with what that file looks like and
/// which tool reads it (`this looks like a coefficient file; napfld --coef
/// reads it`) when the reader failed early (within [`EARLY_LINES`], or
/// before any line) and the file's head ([`nap_io::detect()`]) is of a kind
/// `accepts` refuses. Stdin cannot be read again and gets no hint.
pub fn wrong_tool(e: anyhow::Error, path: &str, accepts: fn(FileKind) -> bool) -> anyhow::Error {
    let early = e
        .chain()
        .find_map(|c| c.downcast_ref::<FormatError>())
        .is_none_or(|f| f.line().is_none_or(|l| l <= EARLY_LINES));
    if !early || path == "-" {
        return e;
    }
    let Ok(file) = std::fs::File::open(path) else {
        return e;
    };
    let mut head = Vec::with_capacity(4096);
    if std::io::Read::read_to_end(
        &mut std::io::Read::take(file, nap_io::detect::HEAD_LEN as u64),
        &mut head,
    )
    .is_err()
    {
        return e;
    }
    let kind = nap_io::detect(&head);
    match kind.wrong_tool_hint() {
        Some(hint) if !accepts(kind) => anyhow!("{e:#}; {hint}"),
        _ => e,
    }
}

/// The kinds a model's `--input` takes (napfld, naplab): a trace or a
/// 7-column file.
pub fn model_input(kind: FileKind) -> bool {
    matches!(kind, FileKind::Trace(_) | FileKind::SevenColumn)
}

/// The kind creatmat, naplab `--errors` and napcal plan take.
pub fn error_terms(kind: FileKind) -> bool {
    kind == FileKind::ErrorTerms
}

/// The kind napfld `--coef` takes.
pub fn coefficients(kind: FileKind) -> bool {
    kind == FileKind::Coefficients
}

/// The kind conv and napcal fit take: a trace.
pub fn trace(kind: FileKind) -> bool {
    matches!(kind, FileKind::Trace(_))
}

/// A reference error as napfld's user sees it: a reference on another grid
/// is mended by napfld's own flags.
pub fn reference_error(e: ReferenceError) -> anyhow::Error {
    match e {
        ReferenceError::Mismatch { .. } => {
            anyhow!("{e}; give napfld the reference's --dt and --start")
        }
        other => other.into(),
    }
}

/// A channel error as the user of expfile or nap9 sees it: the library
/// says what is wrong with the files; this adds the flag that mends it.
pub fn channel_error(e: ChannelError) -> anyhow::Error {
    match with_flags(&e) {
        Some(text) => anyhow!(text),
        None => e.into(),
    }
}

/// The message of `e` with the flag that mends it, if one does.
fn with_flags(e: &ChannelError) -> Option<String> {
    const IGNORE: &str = "; give --ignore-yunits to take the values as they are";
    Some(match e {
        ChannelError::UnknownUnit { .. } => format!("{e}{IGNORE}"),
        ChannelError::WrongQuantity { field, .. } if *field != "column" => format!("{e}{IGNORE}"),
        ChannelError::Iso(IsoError::Parse { kind, .. })
            if matches!(**kind, IsoParseError::Missing { .. }) =>
        {
            format!("{e}: --fill linear or --fill hold")
        }
        ChannelError::NoInterval => format!("{e}; give --dt"),
        ChannelError::NoLength => format!("{e}: give at least one channel, or --samples N"),
        ChannelError::LengthMismatch { .. } => {
            format!("{e}; give --samples N to use the first N of each")
        }
        ChannelError::IntervalDisagrees {
            given,
            label,
            name,
            stated,
        } => format!("--dt {given} s disagrees with {label}: {name}: {stated}"),
        ChannelError::TooShort {
            label,
            name,
            len,
            want,
        } => format!("--samples {want}: {label}: {name} has only {len} samples"),
        ChannelError::ColumnStep {
            label,
            name,
            step,
            interval,
            from: IntervalFrom::Given,
        } => format!(
            "{label}: {name}: the time column steps {} s, but --dt is {} s",
            fmt_f64(*step),
            fmt_f64(*interval)
        ),
        ChannelError::Format(FormatError::Parse {
            name,
            line,
            kind: ParseError::HeaderRow { found },
        }) => format!(
            "{name}:{line}: expected the numbers of one channel (uds2ascii without --time, or \
             the UDS file itself), found a header row {found:?}"
        ),
        ChannelError::Labelled { label, error } => format!("{label}: {}", with_flags(error)?),
        _ => return None,
    })
}

/// A picture's error as napplot's user sees it: the library says what is
/// wrong with the files; this adds the flag that mends it.
pub fn figure_error(e: nap_plot::FigureError) -> anyhow::Error {
    use nap_plot::FigureError;
    match e {
        FigureError::NoParam { .. } => anyhow!("{e}: choose with --param NAME (or --page six)"),
        FigureError::NoInterval { .. } => anyhow!("{e}; give --dt S"),
        FigureError::Labels { .. } => anyhow!("{e} (--label)"),
        FigureError::NothingOnLog { .. } => anyhow!("{e}; leave out --log"),
        FigureError::Channel(c) => channel_error(c),
        other => other.into(),
    }
}

/// A filtering error with the flag that mends it, where one does.
pub fn cfc_error(e: nap_io::cfc::CfcError) -> anyhow::Error {
    use nap_io::cfc::CfcError;
    match &e {
        CfcError::NoInterval { .. } => anyhow!("{e}; give --dt"),
        CfcError::IntervalStated { .. } => anyhow!("{e}; leave out --dt"),
        CfcError::NoColumns { .. } => {
            anyhow!("{e}; --param names columns of traces and 7-column files")
        }
        CfcError::Channel(c) => match with_flags(c) {
            Some(text) => anyhow!(text),
            None => e.into(),
        },
        _ => e.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nap_io::channels::Quantity;

    fn hinted(e: ChannelError) -> String {
        format!("{:#}", channel_error(e))
    }

    #[test]
    fn channel_errors_get_the_flag_that_mends_them() {
        assert_eq!(
            hinted(ChannelError::NoInterval),
            "no sample interval: ASCII channels carry none; give --dt"
        );
        assert_eq!(
            hinted(ChannelError::NoLength),
            "no channel given, so no record length: give at least one channel, or --samples N"
        );
        assert_eq!(
            hinted(ChannelError::TooShort {
                label: "--gdotz".into(),
                name: "short.txt".into(),
                len: 150,
                want: 151,
            }),
            "--samples 151: --gdotz: short.txt has only 150 samples"
        );
        assert_eq!(
            hinted(ChannelError::IntervalDisagrees {
                given: 0.001,
                label: "--qdotx".into(),
                name: "a.uds".into(),
                stated: "DEL 0.0001 s".into(),
            }),
            "--dt 0.001 s disagrees with --qdotx: a.uds: DEL 0.0001 s"
        );
        let wrong = ChannelError::WrongQuantity {
            label: "--gdotx".into(),
            name: "a.uds".into(),
            field: "YUNITS",
            unit: "G'S".into(),
            found: Quantity::Linear,
            want: Quantity::Angular,
        };
        assert!(hinted(wrong).ends_with("; give --ignore-yunits to take the values as they are"));
        // Inside a channel's role, and in a parse error of an ASCII channel.
        let row = ChannelError::Format(FormatError::parse(
            "tv.csv",
            1,
            ParseError::HeaderRow {
                found: "time,value".into(),
            },
        ));
        assert_eq!(
            hinted(ChannelError::Labelled {
                label: "--a0x".into(),
                error: Box::new(row),
            }),
            "--a0x: tv.csv:1: expected the numbers of one channel (uds2ascii without --time, or \
             the UDS file itself), found a header row \"time,value\""
        );
        // What no flag mends keeps the library's message.
        assert_eq!(
            hinted(ChannelError::NoSamples {
                name: "e.txt".into()
            }),
            "e.txt: no samples"
        );
    }

    #[test]
    fn filtering_errors_get_their_flag() {
        use nap_io::cfc::CfcError;
        let e = cfc_error(CfcError::NoInterval {
            name: "a.txt".into(),
        });
        assert_eq!(
            format!("{e:#}"),
            "a.txt: an ASCII channel states no sample interval; give --dt"
        );
    }
}
