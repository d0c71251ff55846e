//! A description's errors: [`DescriptionError`] (the file, the line) and
//! [`DescriptionErrorKind`] (what is wrong, keys as dotted paths), and the
//! TOML reader's messages put in the format's words.

use super::FORMAT_VERSION;
use crate::isomme::CodeError;
use thiserror::Error;

/// A description that cannot be read or is not valid.
#[derive(Debug, Error)]
pub enum DescriptionError {
    /// The file could not be read.
    #[error("{name}: {error}")]
    Io {
        /// The description's display name.
        name: String,
        /// What the operating system said. Named `error`, not `source`:
        /// thiserror takes a field named `source` as the error's source, and
        /// `{:#}` then printed the reason twice ("x: No such file or
        /// directory (os error 2): No such file or directory (os error 2)").
        error: std::io::Error,
    },
    /// The text is not a valid description; `line` is 1-based.
    #[error("{name}:{line}: {kind}")]
    Invalid {
        /// The description's display name.
        name: String,
        /// 1-based line of the offending key or table.
        line: u64,
        /// What is wrong (boxed: errors travel in every `Result` here and
        /// should stay small).
        kind: Box<DescriptionErrorKind>,
    },
}

impl DescriptionError {
    /// The line an invalid description is reported at (`None` for I/O).
    pub fn line(&self) -> Option<u64> {
        match self {
            DescriptionError::Invalid { line, .. } => Some(*line),
            DescriptionError::Io { .. } => None,
        }
    }

    /// What is wrong with an invalid description (`None` for I/O).
    pub fn kind(&self) -> Option<&DescriptionErrorKind> {
        match self {
            DescriptionError::Invalid { kind, .. } => Some(kind.as_ref()),
            DescriptionError::Io { .. } => None,
        }
    }
}

/// Why a description is not valid. Keys are written as dotted paths
/// (`package.arms_unit`).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DescriptionErrorKind {
    /// TOML syntax, an unknown key, a missing key or a value of the wrong
    /// type, in the TOML reader's words (`unknown field `bogus`, expected
    /// one of ...`).
    #[error("{0}")]
    Toml(String),
    /// A value of the right type that is not allowed.
    #[error("{key}: expected {expected}, found {found}")]
    BadValue {
        /// The key.
        key: String,
        /// What is allowed.
        expected: String,
        /// What was given.
        found: String,
    },
    /// A unit that is not allowed for the key.
    #[error("{key}: {found:?} is not allowed here: expected {expected}")]
    BadUnit {
        /// The key.
        key: String,
        /// The unit given.
        found: String,
        /// The units allowed.
        expected: String,
    },
    /// A raw channel that is not given, with no default source.
    #[error(
        "channels.{channel} is missing: give all nine channels (a0x a0y a0z a1y a1z a2x a2z \
         a3x a3y), or `isomme = TEST` or `csv = FILE` whose defaults name them"
    )]
    MissingChannel {
        /// The channel's name.
        channel: &'static str,
    },
    /// A key that is required here.
    #[error("{key} is missing: {why}")]
    Missing {
        /// The key.
        key: String,
        /// Why it is required.
        why: String,
    },
    /// Two keys that exclude each other.
    #[error("{first} and {second} exclude each other: give one")]
    Conflict {
        /// The key given first.
        first: String,
        /// The other key.
        second: String,
    },
    /// A key that would have no effect: refused rather than ignored, since
    /// the writer surely meant something by it.
    #[error("{key} has no effect here: {why}")]
    Unused {
        /// The key.
        key: String,
        /// Why it does nothing.
        why: String,
    },
    /// An input (file or test) that does not exist.
    #[error("{key}: no such {what} {path}")]
    NoSuchInput {
        /// The key.
        key: String,
        /// "file", "test", ...
        what: &'static str,
        /// The path as resolved.
        path: String,
    },
    /// A channel spec that names no channel.
    #[error("{key}: {spec:?} {reason}")]
    BadSpec {
        /// The key.
        key: String,
        /// The spec as written.
        spec: String,
        /// Why it names nothing.
        reason: String,
    },
    /// A frame that is not a rotation.
    #[error("package.frame: {0}")]
    BadFrame(String),
    /// A channel code the code map refuses (a raw channel's, or an
    /// output's override).
    #[error("{key}: {error}{note}")]
    Code {
        /// The key.
        key: String,
        /// Why.
        error: CodeError,
        /// More on why, or empty.
        note: &'static str,
    },
    /// A format version this reader does not know.
    #[error("version: this reader knows version {FORMAT_VERSION}, found {0}")]
    Version(i64),
}

/// The TOML reader's message in this format's words: serde's `invalid
/// type: floating point `1e300`, expected i64` names Rust's types, writes
/// a large float out in full (301 digits) and a too-large integer as an
/// `i128`; it becomes `expected a whole number, found 1e300`.
pub(crate) fn tidy_toml_message(msg: &str) -> String {
    let ty = |t: &str| match t {
        "i64" => "a whole number".to_string(),
        "f64" => "a number".to_string(),
        "a boolean" | "bool" => "true or false".to_string(),
        other => other.to_string(),
    };
    let Some((what, expected)) = msg
        .strip_prefix("invalid type: ")
        .and_then(|m| m.rsplit_once(", expected "))
    else {
        return msg.to_string();
    };
    // `floating point `F``, `integer `N` as i128`, `string "s"`, `boolean `b``.
    let value = |rest: &str| {
        rest.split_once('`')
            .map(|(v, tail)| (v.to_string(), tail.to_string()))
    };
    let found = if let Some((v, _)) = what.strip_prefix("floating point `").and_then(value) {
        v.parse::<f64>().map_or(v, crate::numbers::fmt_f64)
    } else if let Some((v, tail)) = what.strip_prefix("integer `").and_then(value) {
        if tail.contains("128") {
            format!("{v}, which is too large (at most {})", i64::MAX)
        } else {
            v
        }
    } else if let Some((v, _)) = what.strip_prefix("boolean `").and_then(value) {
        v
    } else if let Some(v) = what.strip_prefix("string ") {
        v.to_string()
    } else {
        what.to_string()
    };
    format!("expected {}, found {found}", ty(expected))
}
