//! Test descriptions: one TOML file that says everything one test needs,
//! the unit of work of the batch tool `naprun` (issue 13 section 4).
//!
//! A description names the nine raw channels, the package (moment arms,
//! error-term or coefficient file, the frame of its axes in the head), the
//! processing (zero-offset window, CFC, `omega0`, method, interpolation), the
//! point for `napfld --at`, and where the outputs go. `docs/FORMATS-DESCRIPTION.md`
//! is the schema with a complete annotated example; in short:
//!
//! ```toml
//! name = "T01"
//! [channels]
//! isomme = "T01"            # an ISO-MME test: the nine codes default to CodeMap::standard()
//! [package]
//! arms = [1.2, 1.9, 2.4]
//! arms_unit = "in"
//! errors = "package.dat"
//! [processing]
//! zero = [-0.02, -0.005]
//! cfc = 1000
//! [outputs]
//! csv = "out/T01.csv"
//! ```
//!
//! **Strict, with `file:line` errors.** Every table refuses an unknown key
//! (serde `deny_unknown_fields`); a value of the wrong type, a missing key or
//! channel, a unit that is not allowed, two keys that exclude each other, a
//! key that would have no effect, an input file that does not exist: each is
//! a [`DescriptionError::Invalid`] naming the description and the 1-based
//! line of the offending key (toml's byte span mapped to a line), so
//! `T01.toml:12: package.arms_unit: "cm" is not allowed here: expected in or mm`.
//!
//! **Paths** are relative to the description's folder (`base_dir`), as a
//! shell user reads them from beside the file; absolute paths stay as they
//! are. Inputs are checked to exist when the description is read, so that a
//! typo is reported against the description's line rather than later by a
//! reader that cannot know which line named the file. Outputs are not
//! checked (naprun creates them).
//!
//! **Channel references** become [`ChannelRef`]s, which carry what the
//! toolchain's channel-spec syntax says (`FILE`, `TEST.mme:CODE`,
//! `FILE:NAME`, `FILE:#K`) with the path resolved; [`ChannelRef::spec`]
//! gives the spec string back for a reader that takes one.
//!
//! The reader takes the text, not a path ([`read_description`]), so tests
//! feed strings; [`read_description_path`] adds the file and its folder.

use crate::channels::{ReadOptions, Unit};
use crate::delimited::{ColumnRef, DelimitedOptions, TimeColumn};
use crate::error::quote;
use crate::isomme::{
    check_pattern, is_channel_file_name, is_test_path, CodeError, CodeMap, Fill, IsoUnit, MapError,
    Quantity, OUTPUT_NAMES, RAW_NAMES,
};
use crate::numbers::fmt_f64;
use nap_core::constants::MM_PER_IN;
use nap_core::criteria::ORTHONORMAL_TOL;
use nap_core::{Arms, Interp, Method, Model, Vec3};
use serde::Deserialize;
use std::io::Read;
use std::path::{Path, PathBuf};
use thiserror::Error;
use toml::Spanned;

/// The description format this reader knows (`version = 1`, optional).
pub const FORMAT_VERSION: i64 = 1;

/// Longest test name (bytes): it names the output ISO-MME test's files
/// (`NAME.mme`, `NAME.001`), and a file name has at most 255.
pub const MAX_NAME_BYTES: usize = 100;

/// The BrIC critical sets and the CFC design standard are nap-core's own
/// (`nap_core::criteria::BricSet`, `nap_core::filter::Standard`, re-exported
/// under the name this module gave it), so that a description's names are
/// the tools' names.
pub use nap_core::criteria::BricSet;
pub use nap_core::filter::Standard as CfcStandard;

/// Largest description file read (a real one is a few hundred bytes): a
/// mistaken path to a large data file fails fast instead of being parsed.
pub const MAX_DESCRIPTION_BYTES: u64 = 1 << 20;

/// The tag a UDS-1992 file opens with; such a channel carries its unit and
/// time base, an ASCII channel neither.
const UDS_TAG: &[u8] = b"UDS-1992";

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

/// One raw channel, as the toolchain's channel-spec syntax names it, with
/// its path resolved against the description's folder: the channels'
/// own reference, under the name this module gave it.
pub use crate::channels::ChannelRef;

/// The nine raw channels and how to read them.
#[derive(Debug, Clone, PartialEq)]
pub struct Channels {
    /// The channels in [`RAW_NAMES`] order (`a0x a0y a0z a1y a1z a2x a2z
    /// a3x a3y`, which is also `nap_core::nine::CHANNEL_NAMES`).
    pub refs: [ChannelRef; 9],
    /// Unit of the channels that carry none (ASCII files and CSV columns);
    /// `None` when every channel carries its own (ISO-MME, UDS).
    pub unit: Option<IsoUnit>,
    /// Sample interval (s) of ASCII channels (nap9's `--dt`).
    pub dt: Option<f64>,
    /// Use the first N samples of every channel (nap9's `--samples`).
    pub samples: Option<u64>,
    /// How NOVALUE samples of ISO-MME channels are filled.
    pub fill: Fill,
    /// How CSV columns are read (delimiter, time column, its unit,
    /// preamble); its `unit` is [`Channels::unit`].
    pub delimited: DelimitedOptions,
}

impl Channels {
    /// The reference of channel `name` (`a0x` ...).
    pub fn get(&self, name: &str) -> Option<&ChannelRef> {
        RAW_NAMES
            .iter()
            .position(|n| *n == name)
            .and_then(|i| self.refs.get(i))
    }

    /// The nine spec strings, in [`RAW_NAMES`] order.
    pub fn specs(&self) -> [String; 9] {
        std::array::from_fn(|i| self.refs[i].spec())
    }
}

impl ReadOptions {
    /// The options a test description gives its channels, and the unit of
    /// those that carry none (ASCII files and CSV columns: the
    /// description's `channels.unit`), for
    /// [`Channel::values_in`](crate::channels::Channel::values_in). Defined
    /// here, not with [`ReadOptions`]: the channels know nothing of
    /// descriptions.
    pub fn from_description(c: &Channels) -> (ReadOptions, Option<Unit>) {
        let opts = ReadOptions {
            fill: c.fill,
            delimited: DelimitedOptions {
                unit: None,
                ..c.delimited.clone()
            },
            samples: c.samples.map(|n| usize::try_from(n).unwrap_or(usize::MAX)),
        };
        (opts, c.unit.map(Unit::from_iso))
    }
}

/// Where the package's imperfections come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Calibration {
    /// An error-term file (Appendix E), turned into coefficients by
    /// `model` (creatmat's `--model`).
    ErrorTerms {
        /// The file.
        path: PathBuf,
        /// The coefficient model.
        model: Model,
    },
    /// A coefficient file (creatmat's output).
    Coefficients(PathBuf),
}

/// The package's axes in the head: `head = R package`, SAE J211 head axes
/// (x forward, y right, z down), as napinj's `--frame` takes it.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameSpec {
    /// The frame as napinj's `--frame` takes it: the permutation as written
    /// (`x=-y,y=x,z=z`) or the nine numbers row by row.
    pub text: String,
    /// R, rows = head axes in package components; orthonormal, det +1.
    pub matrix: [[f64; 3]; 3],
}

impl FrameSpec {
    /// The identity: package axes are head axes.
    pub fn identity() -> FrameSpec {
        FrameSpec {
            text: "x=x,y=y,z=z".to_string(),
            matrix: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        }
    }
}

/// The package.
#[derive(Debug, Clone, PartialEq)]
pub struct Package {
    /// Moment arms rho_1, rho_2, rho_3, inches (converted from mm if the
    /// description gives mm).
    pub arms: Arms,
    /// Error terms or coefficients.
    pub calibration: Calibration,
    /// The package's axes in the head (identity if not given).
    pub frame: FrameSpec,
}

/// What happens to the channels before and during the correction.
#[derive(Debug, Clone, PartialEq)]
pub struct Processing {
    /// Zero-offset window [T0, T1] (s): each raw channel's mean over it is
    /// subtracted before anything else (SAE J211 asks for it first).
    pub zero: Option<[f64; 2]>,
    /// CFC applied to the nine raw channels (after the zero offset).
    pub cfc: Option<u32>,
    /// Design frequency of every CFC of this test.
    pub standard: CfcStandard,
    /// Angular velocity at the start of the record, rad/s.
    pub omega0: Vec3,
    /// Integration of the angular velocity.
    pub method: Method,
    /// Interpolation between samples.
    pub interp: Interp,
}

impl Default for Processing {
    fn default() -> Processing {
        Processing {
            zero: None,
            cfc: None,
            standard: CfcStandard::J211,
            omega0: Vec3::zeros(),
            method: Method::Rk4,
            interp: Interp::Cubic,
        }
    }
}

/// CFCs applied to the outputs, by group.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct OutputCfc {
    /// Linear acceleration (rx ry rz).
    pub linear: Option<u32>,
    /// Angular acceleration (wdotx wdoty wdotz).
    pub angular_acceleration: Option<u32>,
    /// Angular velocity (wx wy wz).
    pub angular_velocity: Option<u32>,
}

impl OutputCfc {
    /// The CFC of output `name` (one of [`OUTPUT_NAMES`]).
    pub fn of(&self, name: &str) -> Option<u32> {
        match name {
            "rx" | "ry" | "rz" => self.linear,
            "wdotx" | "wdoty" | "wdotz" => self.angular_acceleration,
            "wx" | "wy" | "wz" => self.angular_velocity,
            _ => None,
        }
    }

    fn any(&self) -> bool {
        self.linear.is_some()
            || self.angular_acceleration.is_some()
            || self.angular_velocity.is_some()
    }
}

/// Where the results go (the summary row is naprun's).
#[derive(Debug, Clone, PartialEq)]
pub struct Outputs {
    /// The corrected trace, csv layout (napfld's output).
    pub csv: Option<PathBuf>,
    /// The corrected outputs as an ISO-MME test: a folder, or a `.zip`.
    pub isomme: Option<PathBuf>,
    /// CFCs applied to the outputs.
    pub cfc: OutputCfc,
    /// Codes of the outputs in the ISO-MME test (standard, or with the
    /// description's overrides; at the point of `--at` if one is given).
    pub codes: CodeMap,
}

/// One test, everything checked and every path resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct TestDescription {
    /// The description's display name (for messages).
    pub file: String,
    /// The folder relative paths were resolved against.
    pub base_dir: PathBuf,
    /// The test's name (`name`, else the description file's stem): the
    /// summary row's `record` and the output ISO-MME test's name.
    pub name: String,
    /// Free text, for the output `.mme`'s `Comments`.
    pub comment: Option<String>,
    /// The nine raw channels.
    pub channels: Channels,
    /// The package.
    pub package: Package,
    /// Zero offset, CFC, omega0, method, interpolation.
    pub processing: Processing,
    /// The point of `napfld --at`, inches, package axes (`None`: the origin).
    pub point: Option<Vec3>,
    /// Where the results go.
    pub outputs: Outputs,
    /// Which BrIC critical values napinj uses.
    pub bric_set: BricSet,
}

// ---------------------------------------------------------------------------
// The file as serde sees it.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    version: Option<Spanned<i64>>,
    name: Option<Spanned<String>>,
    comment: Option<String>,
    channels: Spanned<RawChannels>,
    package: Spanned<RawPackage>,
    processing: Option<Spanned<RawProcessing>>,
    point: Option<Spanned<RawPoint>>,
    outputs: Option<Spanned<RawOutputs>>,
    criteria: Option<Spanned<RawCriteria>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawChannels {
    isomme: Option<Spanned<String>>,
    csv: Option<Spanned<String>>,
    unit: Option<Spanned<String>>,
    dt: Option<Spanned<f64>>,
    samples: Option<Spanned<i64>>,
    novalue: Option<Spanned<String>>,
    delimiter: Option<Spanned<String>>,
    time: Option<Spanned<String>>,
    time_unit: Option<Spanned<String>>,
    skip_lines: Option<Spanned<i64>>,
    a0x: Option<Spanned<toml::Value>>,
    a0y: Option<Spanned<toml::Value>>,
    a0z: Option<Spanned<toml::Value>>,
    a1y: Option<Spanned<toml::Value>>,
    a1z: Option<Spanned<toml::Value>>,
    a2x: Option<Spanned<toml::Value>>,
    a2z: Option<Spanned<toml::Value>>,
    a3x: Option<Spanned<toml::Value>>,
    a3y: Option<Spanned<toml::Value>>,
}

impl RawChannels {
    /// The nine channel entries in [`RAW_NAMES`] order.
    fn entries(&self) -> [&Option<Spanned<toml::Value>>; 9] {
        [
            &self.a0x, &self.a0y, &self.a0z, &self.a1y, &self.a1z, &self.a2x, &self.a2z, &self.a3x,
            &self.a3y,
        ]
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPackage {
    arms: Spanned<toml::Value>,
    arms_unit: Spanned<String>,
    errors: Option<Spanned<String>>,
    coefficients: Option<Spanned<String>>,
    model: Option<Spanned<String>>,
    frame: Option<Spanned<toml::Value>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProcessing {
    zero: Option<Spanned<Vec<f64>>>,
    cfc: Option<Spanned<i64>>,
    standard: Option<Spanned<String>>,
    omega0: Option<Spanned<Vec<f64>>>,
    method: Option<Spanned<String>>,
    interp: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPoint {
    at: Spanned<Vec<f64>>,
    unit: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutputs {
    csv: Option<Spanned<String>>,
    isomme: Option<Spanned<String>>,
    cfc: Option<Spanned<RawOutputCfc>>,
    codes: Option<Spanned<RawCodes>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutputCfc {
    linear: Option<Spanned<i64>>,
    angular_acceleration: Option<Spanned<i64>>,
    angular_velocity: Option<Spanned<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCodes {
    rx: Option<Spanned<String>>,
    ry: Option<Spanned<String>>,
    rz: Option<Spanned<String>>,
    wdotx: Option<Spanned<String>>,
    wdoty: Option<Spanned<String>>,
    wdotz: Option<Spanned<String>>,
    wx: Option<Spanned<String>>,
    wy: Option<Spanned<String>>,
    wz: Option<Spanned<String>>,
}

impl RawCodes {
    /// The nine entries in [`OUTPUT_NAMES`] order.
    fn entries(&self) -> [&Option<Spanned<String>>; 9] {
        [
            &self.rx,
            &self.ry,
            &self.rz,
            &self.wdotx,
            &self.wdoty,
            &self.wdotz,
            &self.wx,
            &self.wy,
            &self.wz,
        ]
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCriteria {
    bric_set: Option<Spanned<String>>,
}

// ---------------------------------------------------------------------------
// Reading.

/// The TOML reader's message in this format's words: serde's `invalid
/// type: floating point `1e300`, expected i64` names Rust's types, writes
/// a large float out in full (301 digits) and a too-large integer as an
/// `i128`; it becomes `expected a whole number, found 1e300`.
fn tidy_toml_message(msg: &str) -> String {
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

/// Reads the description `text`, called `name` in messages, resolving
/// relative paths against `base_dir` (the description's folder) and
/// checking that its inputs exist.
pub fn read_description(
    text: &str,
    name: &str,
    base_dir: &Path,
) -> Result<TestDescription, DescriptionError> {
    let cx = Cx {
        text,
        name,
        base: base_dir,
    };
    let raw: Raw = toml::from_str(text).map_err(|e| {
        let line = e.span().map_or(1, |s| cx.line_of(s.start));
        cx.err_at(
            line,
            DescriptionErrorKind::Toml(tidy_toml_message(e.message())),
        )
    })?;
    if let Some(v) = &raw.version {
        if *v.get_ref() != FORMAT_VERSION {
            return Err(cx.err(v.span(), DescriptionErrorKind::Version(*v.get_ref())));
        }
    }
    let test_name = match &raw.name {
        Some(n) => {
            let s = n.get_ref();
            if s.is_empty()
                || s == "."
                || s == ".."
                || s.contains(['/', '\\', ':'])
                || s.chars().any(char::is_control)
                || s.trim() != s
                || s.len() > MAX_NAME_BYTES
            {
                return Err(cx.err(
                    n.span(),
                    bad(
                        "name",
                        "a plain test name (it names the output ISO-MME test and the summary's \
                         row: no `/`, `\\` or `:`, no control characters, no blanks at either \
                         end, at most 100 bytes)",
                        s,
                    ),
                ));
            }
            s.clone()
        }
        None => Path::new(name)
            .file_stem()
            .map_or_else(|| "test".to_string(), |s| s.to_string_lossy().into_owned()),
    };
    let channels = cx.channels(&raw.channels)?;
    let package = cx.package(&raw.package)?;
    let processing = match &raw.processing {
        Some(p) => cx.processing(p.get_ref())?,
        None => Processing::default(),
    };
    let point = match &raw.point {
        Some(p) => Some(cx.point(p.get_ref())?),
        None => None,
    };
    let outputs = cx.outputs(raw.outputs.as_ref(), point.is_some())?;
    // A standard named without any CFC to apply it to does nothing.
    let standard = raw
        .processing
        .as_ref()
        .and_then(|p| p.get_ref().standard.as_ref());
    if let Some(st) = standard {
        if processing.cfc.is_none() && !outputs.cfc.any() {
            return Err(cx.err(
                st.span(),
                DescriptionErrorKind::Unused {
                    key: "processing.standard".into(),
                    why: "no CFC is applied (processing.cfc, outputs.cfc)".into(),
                },
            ));
        }
    }
    let bric_set = match raw
        .criteria
        .as_ref()
        .and_then(|c| c.get_ref().bric_set.as_ref())
    {
        // nap-core's names (napinj's `--bric-set`).
        Some(s) => match s.get_ref().parse::<BricSet>() {
            Ok(set) => set,
            Err(_) => {
                return Err(cx.err(
                    s.span(),
                    bad("criteria.bric_set", "average, csdm or mps", s.get_ref()),
                ))
            }
        },
        None => BricSet::Average,
    };
    Ok(TestDescription {
        file: name.to_string(),
        base_dir: base_dir.to_path_buf(),
        name: test_name,
        comment: raw.comment,
        channels,
        package,
        processing,
        point,
        outputs,
        bric_set,
    })
}

/// Reads the description file at `path` (relative paths in it are relative
/// to its folder).
pub fn read_description_path(path: &Path) -> Result<TestDescription, DescriptionError> {
    let name = path.display().to_string();
    let io = |error| DescriptionError::Io {
        name: name.clone(),
        error,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(MAX_DESCRIPTION_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_DESCRIPTION_BYTES {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than {MAX_DESCRIPTION_BYTES} bytes: not a test description"),
        )));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        // TOML is UTF-8; name the line of the first bad byte.
        let at = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() as u64;
        DescriptionError::Invalid {
            name: name.clone(),
            line,
            kind: Box::new(DescriptionErrorKind::Toml(
                "the file is not UTF-8 text (TOML is UTF-8)".into(),
            )),
        }
    })?;
    let base = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    read_description(&text, &name, &base)
}

/// A `BadValue` reason.
fn bad(key: &str, expected: &str, found: &str) -> DescriptionErrorKind {
    DescriptionErrorKind::BadValue {
        key: key.to_string(),
        expected: expected.to_string(),
        found: format!("{:?}", quote(found)),
    }
}

/// A `BadValue` reason for a number.
fn bad_number(key: &str, expected: &str, found: f64) -> DescriptionErrorKind {
    DescriptionErrorKind::BadValue {
        key: key.to_string(),
        expected: expected.to_string(),
        found: fmt_f64(found),
    }
}

/// What every check needs: the text (for lines), its name, the base folder.
struct Cx<'a> {
    text: &'a str,
    name: &'a str,
    base: &'a Path,
}

/// What kind of channel a [`ChannelRef`] is, for the checks of units, time
/// bases and options.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Carries unit and time base (ISO-MME, UDS).
    SelfDescribed { iso: bool },
    /// An ASCII file: no unit, no time.
    Ascii,
    /// A CSV column: no unit; time if the file has a time column.
    Column,
}

impl Cx<'_> {
    /// 1-based line of byte `at`.
    fn line_of(&self, at: usize) -> u64 {
        let bytes = self.text.as_bytes();
        let end = at.min(bytes.len());
        1 + bytes[..end].iter().filter(|&&b| b == b'\n').count() as u64
    }

    fn err_at(&self, line: u64, kind: DescriptionErrorKind) -> DescriptionError {
        DescriptionError::Invalid {
            name: self.name.to_string(),
            line,
            kind: Box::new(kind),
        }
    }

    fn err(&self, span: std::ops::Range<usize>, kind: DescriptionErrorKind) -> DescriptionError {
        self.err_at(self.line_of(span.start), kind)
    }

    fn resolve(&self, p: &str) -> PathBuf {
        self.base.join(p)
    }

    /// An input file that must exist.
    fn input_file(&self, key: &str, v: &Spanned<String>) -> Result<PathBuf, DescriptionError> {
        let p = self.resolve(v.get_ref());
        if !v.get_ref().is_empty() && p.exists() && !p.is_file() {
            return Err(self.err(
                v.span(),
                bad(
                    key,
                    "a regular file (not a folder, a FIFO or a device)",
                    v.get_ref(),
                ),
            ));
        }
        if v.get_ref().is_empty() || !p.is_file() {
            return Err(self.err(
                v.span(),
                DescriptionErrorKind::NoSuchInput {
                    key: key.to_string(),
                    what: "file",
                    path: p.display().to_string(),
                },
            ));
        }
        Ok(p)
    }

    fn channels(&self, sp: &Spanned<RawChannels>) -> Result<Channels, DescriptionError> {
        let c = sp.get_ref();
        if let (Some(_), Some(csv)) = (&c.isomme, &c.csv) {
            return Err(self.err(
                csv.span(),
                DescriptionErrorKind::Conflict {
                    first: "channels.isomme".into(),
                    second: "channels.csv".into(),
                },
            ));
        }
        let iso_test = match &c.isomme {
            Some(t) => {
                let p = self.resolve(t.get_ref());
                if t.get_ref().is_empty() || !p.exists() {
                    return Err(self.err(
                        t.span(),
                        DescriptionErrorKind::NoSuchInput {
                            key: "channels.isomme".into(),
                            what: "ISO-MME test",
                            path: p.display().to_string(),
                        },
                    ));
                }
                if !is_test_path(&p) {
                    return Err(self.err(
                        t.span(),
                        bad(
                            "channels.isomme",
                            "an ISO-MME test: its folder, its .mme or .chn file, or a .zip",
                            t.get_ref(),
                        ),
                    ));
                }
                Some(p)
            }
            None => None,
        };
        let csv_file = match &c.csv {
            Some(f) => Some(self.input_file("channels.csv", f)?),
            None => None,
        };
        let std = CodeMap::standard();
        let mut refs = Vec::with_capacity(9);
        let mut kinds = Vec::with_capacity(9);
        for (i, entry) in c.entries().into_iter().enumerate() {
            let ch = RAW_NAMES[i];
            let key = format!("channels.{ch}");
            let r = match entry {
                Some(v) => self.channel_value(&key, v, iso_test.as_deref(), csv_file.as_deref())?,
                None => match (&iso_test, &csv_file) {
                    (Some(t), _) => ChannelRef::IsoMme {
                        test: t.clone(),
                        code: std.get(ch).unwrap_or_default().to_string(),
                    },
                    (_, Some(f)) => ChannelRef::Column {
                        file: f.clone(),
                        column: ColumnRef::Name(ch.to_string()),
                    },
                    _ => {
                        return Err(self.err(
                            sp.span(),
                            DescriptionErrorKind::MissingChannel { channel: ch },
                        ))
                    }
                },
            };
            let span = entry.as_ref().map_or(sp.span(), |v| v.span());
            kinds.push((kind_of(&r), span));
            refs.push(r);
        }
        // One channel for two accelerometers is a slip that no later check
        // finds: the outputs would be wrong, not refused.
        for (i, r) in refs.iter().enumerate() {
            if let Some(j) = refs[..i].iter().position(|q| q == r) {
                return Err(self.err(
                    kinds[i].1.clone(),
                    DescriptionErrorKind::Toml(format!(
                        "channels.{} names the same channel as channels.{}: each of the nine \
                         accelerometers is a channel of its own",
                        RAW_NAMES[i], RAW_NAMES[j]
                    )),
                ));
            }
        }
        // Nine entries went in, so nine come out; the error cannot happen.
        let refs: [ChannelRef; 9] = refs.try_into().map_err(|_| {
            self.err(
                sp.span(),
                DescriptionErrorKind::Toml("expected nine channels".into()),
            )
        })?;

        // The unit: required exactly when some channel carries none.
        let needs_unit = kinds
            .iter()
            .find(|(k, _)| matches!(k, Kind::Ascii | Kind::Column));
        let unit = match (&c.unit, needs_unit) {
            (Some(u), Some(_)) => Some(self.linear_unit("channels.unit", u)?),
            (Some(u), None) => {
                return Err(self.err(
                    u.span(),
                    DescriptionErrorKind::Unused {
                        key: "channels.unit".into(),
                        why: "every channel carries its own unit (ISO-MME, UDS-1992)".into(),
                    },
                ))
            }
            (None, Some((k, span))) => {
                let what = if *k == Kind::Ascii {
                    "an ASCII channel file"
                } else {
                    "a CSV column"
                };
                let which = RAW_NAMES[kinds.iter().position(|(kk, _)| kk == k).unwrap_or(0)];
                return Err(self.err(
                    span.clone(),
                    DescriptionErrorKind::Missing {
                        key: "channels.unit".into(),
                        why: format!(
                            "{which} is {what}, which carries no unit (g, m/s**2, in/s**2, ...)"
                        ),
                    },
                ));
            }
            (None, None) => None,
        };

        let any_column = kinds.iter().any(|(k, _)| *k == Kind::Column);
        let any_iso = kinds
            .iter()
            .any(|(k, _)| matches!(k, Kind::SelfDescribed { iso: true }));
        let unused = |key: &str, v: std::ops::Range<usize>, why: &str| {
            self.err(
                v,
                DescriptionErrorKind::Unused {
                    key: key.to_string(),
                    why: why.to_string(),
                },
            )
        };
        const NO_CSV: &str = "no channel is a CSV column";
        let mut delimited = DelimitedOptions {
            unit,
            ..DelimitedOptions::default()
        };
        if let Some(d) = &c.delimiter {
            if !any_column {
                return Err(unused("channels.delimiter", d.span(), NO_CSV));
            }
            delimited.delimiter = Some(match d.get_ref().as_str() {
                "tab" | "\t" => b'\t',
                s if s.len() == 1 && s.is_ascii() && !s.contains(['"', '\n', '\r']) => {
                    s.as_bytes()[0]
                }
                s => {
                    return Err(self.err(
                        d.span(),
                        bad(
                            "channels.delimiter",
                            "one ASCII character (`,`, `;`, `|`, ...) or \"tab\"",
                            s,
                        ),
                    ))
                }
            });
        }
        if let Some(t) = &c.time {
            if !any_column {
                return Err(unused("channels.time", t.span(), NO_CSV));
            }
            let s = t.get_ref().as_str();
            delimited.time = if s == "none" {
                TimeColumn::None
            } else if let Some(k) = s.strip_prefix('#') {
                match k.parse::<usize>() {
                    Ok(k) if k >= 1 => TimeColumn::Column(ColumnRef::Index(k)),
                    _ => {
                        return Err(self.err(
                            t.span(),
                            bad(
                                "channels.time",
                                "a column name, #K (1-based) or \"none\"",
                                s,
                            ),
                        ))
                    }
                }
            } else if s.is_empty() {
                return Err(self.err(
                    t.span(),
                    bad(
                        "channels.time",
                        "a column name, #K (1-based) or \"none\"",
                        s,
                    ),
                ));
            } else {
                TimeColumn::Column(ColumnRef::Name(s.to_string()))
            };
        }
        if let Some(u) = &c.time_unit {
            if !any_column {
                return Err(unused("channels.time_unit", u.span(), NO_CSV));
            }
            delimited.time_unit = match IsoUnit::parse(u.get_ref()) {
                Some(unit) if unit.quantity == Quantity::Time => unit,
                _ => {
                    return Err(self.err(
                        u.span(),
                        DescriptionErrorKind::BadUnit {
                            key: "channels.time_unit".into(),
                            found: u.get_ref().clone(),
                            expected: "a unit of time: s, ms or us".into(),
                        },
                    ))
                }
            };
        }
        if let Some(n) = &c.skip_lines {
            if !any_column {
                return Err(unused("channels.skip_lines", n.span(), NO_CSV));
            }
            let v = *n.get_ref();
            delimited.skip_lines = usize::try_from(v).map_err(|_| {
                self.err(
                    n.span(),
                    bad("channels.skip_lines", "a whole number >= 0", &v.to_string()),
                )
            })?;
        }
        let fill = match &c.novalue {
            Some(f) => {
                if !any_iso {
                    return Err(unused(
                        "channels.novalue",
                        f.span(),
                        "no channel is an ISO-MME channel (only those have NOVALUE samples)",
                    ));
                }
                match f.get_ref().as_str() {
                    "refuse" => Fill::Refuse,
                    "linear" => Fill::Linear,
                    "hold" => Fill::Hold,
                    s => {
                        return Err(self.err(
                            f.span(),
                            bad("channels.novalue", "refuse, linear or hold", s),
                        ))
                    }
                }
            }
            None => Fill::Refuse,
        };
        let dt = match &c.dt {
            Some(d) => {
                let v = *d.get_ref();
                if !(v.is_finite() && v > 0.0) {
                    return Err(self.err(
                        d.span(),
                        bad_number("channels.dt", "a finite sample interval > 0 (s)", v),
                    ));
                }
                if kinds
                    .iter()
                    .all(|(k, _)| matches!(k, Kind::SelfDescribed { .. }))
                {
                    return Err(unused(
                        "channels.dt",
                        d.span(),
                        "every channel states its own time base (ISO-MME, UDS-1992)",
                    ));
                }
                Some(v)
            }
            None => {
                // Without a time base anywhere, the channels cannot be
                // placed in time at all.
                let timed = kinds.iter().any(|(k, _)| match k {
                    Kind::SelfDescribed { .. } => true,
                    Kind::Ascii => false,
                    Kind::Column => delimited.time != TimeColumn::None,
                });
                if !timed {
                    return Err(self.err(
                        sp.span(),
                        DescriptionErrorKind::Missing {
                            key: "channels.dt".into(),
                            why: "no channel carries a time base (ASCII files, CSV without \
                                  a time column)"
                                .into(),
                        },
                    ));
                }
                None
            }
        };
        let samples = match &c.samples {
            Some(n) => {
                let v = *n.get_ref();
                match u64::try_from(v) {
                    Ok(k) if k >= 1 => Some(k),
                    _ => {
                        return Err(self.err(
                            n.span(),
                            bad("channels.samples", "a whole number >= 1", &v.to_string()),
                        ))
                    }
                }
            }
            None => None,
        };
        Ok(Channels {
            refs,
            unit,
            dt,
            samples,
            fill,
            delimited,
        })
    }

    /// One channel entry: a string (a code with `isomme`, a column with
    /// `csv`, else a spec) or `{ spec = "..." }` (a spec in any case).
    fn channel_value(
        &self,
        key: &str,
        v: &Spanned<toml::Value>,
        iso: Option<&Path>,
        csv: Option<&Path>,
    ) -> Result<ChannelRef, DescriptionError> {
        const EXPECTED: &str = "a string (a code with `isomme`, a column with `csv`, else a \
                                channel spec) or { spec = \"FILE[:CODE|:NAME|:#K]\" }";
        match v.get_ref() {
            toml::Value::String(s) => match (iso, csv) {
                (Some(test), _) => match check_pattern(s) {
                    Ok(code) => Ok(ChannelRef::IsoMme {
                        test: test.to_path_buf(),
                        code,
                    }),
                    Err(error) => Err(self.err(
                        v.span(),
                        DescriptionErrorKind::Code {
                            key: key.to_string(),
                            error,
                            note: "",
                        },
                    )),
                },
                (_, Some(file)) => {
                    let column = match s.strip_prefix('#') {
                        Some(k) => match k.parse::<usize>() {
                            Ok(k) if k >= 1 => ColumnRef::Index(k),
                            _ => {
                                return Err(self.err(
                                    v.span(),
                                    bad(key, "a column's header or #K (1-based)", s),
                                ))
                            }
                        },
                        None if s.is_empty() => {
                            return Err(self
                                .err(v.span(), bad(key, "a column's header or #K (1-based)", s)))
                        }
                        None => ColumnRef::Name(s.clone()),
                    };
                    Ok(ChannelRef::Column {
                        file: file.to_path_buf(),
                        column,
                    })
                }
                _ => self.spec(key, s, v.span()),
            },
            toml::Value::Table(t) => match (t.len(), t.get("spec")) {
                (1, Some(toml::Value::String(s))) => self.spec(key, s, v.span()),
                _ => Err(self.err(
                    v.span(),
                    DescriptionErrorKind::BadValue {
                        key: key.to_string(),
                        expected: EXPECTED.to_string(),
                        found: format!(
                            "a table with keys {}",
                            t.keys()
                                .map(|k| format!("`{k}`"))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    },
                )),
            },
            other => Err(self.err(
                v.span(),
                DescriptionErrorKind::BadValue {
                    key: key.to_string(),
                    expected: EXPECTED.to_string(),
                    found: format!("a {}", other.type_str()),
                },
            )),
        }
    }

    /// A channel spec in the toolchain's syntax, its path relative to the
    /// description: [`crate::channels::parse_spec`], the tools' one parser
    /// (the whole spec as a path first; then `TEST:CODE` split at the last
    /// colon; then `FILE:NAME` at the colon whose left part is an existing
    /// file).
    fn spec(
        &self,
        key: &str,
        s: &str,
        span: std::ops::Range<usize>,
    ) -> Result<ChannelRef, DescriptionError> {
        let r = self.parse_spec(key, s, span.clone())?;
        // A FIFO or a device would block the reading of the description
        // (its first bytes tell an ASCII file from a UDS one) or never end.
        let file = match &r {
            ChannelRef::File(p) | ChannelRef::Column { file: p, .. } => Some(p),
            ChannelRef::IsoMme { .. } => None,
        };
        if let Some(p) = file {
            if !std::fs::metadata(p).is_ok_and(|m| m.is_file()) {
                return Err(self.err(
                    span,
                    bad(
                        key,
                        "a channel spec naming a regular file (not a folder, a FIFO or a device)",
                        s,
                    ),
                ));
            }
        }
        Ok(r)
    }

    fn parse_spec(
        &self,
        key: &str,
        s: &str,
        span: std::ops::Range<usize>,
    ) -> Result<ChannelRef, DescriptionError> {
        crate::channels::parse_spec(s, Some(self.base)).map_err(|e| {
            self.err(
                span.clone(),
                DescriptionErrorKind::BadSpec {
                    key: key.to_string(),
                    spec: quote(s),
                    reason: e.reason(),
                },
            )
        })
    }

    fn linear_unit(&self, key: &str, u: &Spanned<String>) -> Result<IsoUnit, DescriptionError> {
        match IsoUnit::parse(u.get_ref()) {
            Some(unit) if unit.quantity == Quantity::LinearAcceleration => Ok(unit),
            parsed => {
                let found = match parsed {
                    Some(p) => format!("{} ({})", u.get_ref(), p.quantity.describe()),
                    None => u.get_ref().clone(),
                };
                Err(self.err(
                    u.span(),
                    DescriptionErrorKind::BadUnit {
                        key: key.to_string(),
                        found,
                        expected: "a unit of linear acceleration: g, m/s**2, cm/s**2, mm/s**2, \
                                   ft/s**2 or in/s**2"
                            .into(),
                    },
                ))
            }
        }
    }

    /// `in` or `mm`: what to divide by for inches (a division by 25.4 is
    /// one rounding, so 25.4 mm is exactly 1 in).
    fn length_unit(&self, key: &str, u: &Spanned<String>) -> Result<f64, DescriptionError> {
        match u.get_ref().as_str() {
            "in" => Ok(1.0),
            "mm" => Ok(MM_PER_IN),
            other => Err(self.err(
                u.span(),
                DescriptionErrorKind::BadUnit {
                    key: key.to_string(),
                    found: other.to_string(),
                    expected: "in or mm".into(),
                },
            )),
        }
    }

    fn package(&self, sp: &Spanned<RawPackage>) -> Result<Package, DescriptionError> {
        let p = sp.get_ref();
        let per_in = self.length_unit("package.arms_unit", &p.arms_unit)?;
        let arms = self.arms(&p.arms, per_in)?;
        let calibration = match (&p.errors, &p.coefficients) {
            (Some(_), Some(c)) => {
                return Err(self.err(
                    c.span(),
                    DescriptionErrorKind::Conflict {
                        first: "package.errors".into(),
                        second: "package.coefficients".into(),
                    },
                ))
            }
            (None, None) => {
                return Err(self.err(
                    sp.span(),
                    DescriptionErrorKind::Missing {
                        key: "package.errors".into(),
                        why: "give the package's error-term file (errors) or its coefficient \
                              file (coefficients)"
                            .into(),
                    },
                ))
            }
            (Some(e), None) => {
                let model = match &p.model {
                    Some(m) => match m.get_ref().as_str() {
                        "exact" => Model::Exact,
                        "first-order" => Model::FirstOrder,
                        "report" => Model::Report,
                        s => {
                            return Err(self.err(
                                m.span(),
                                bad("package.model", "exact, first-order or report", s),
                            ))
                        }
                    },
                    None => Model::Exact,
                };
                Calibration::ErrorTerms {
                    path: self.input_file("package.errors", e)?,
                    model,
                }
            }
            (None, Some(c)) => {
                if let Some(m) = &p.model {
                    return Err(self.err(
                        m.span(),
                        DescriptionErrorKind::Unused {
                            key: "package.model".into(),
                            why: "the coefficients are given; model turns error terms into \
                                  coefficients"
                                .into(),
                        },
                    ));
                }
                Calibration::Coefficients(self.input_file("package.coefficients", c)?)
            }
        };
        let frame = match &p.frame {
            Some(f) => parse_frame(f.get_ref())
                .map_err(|why| self.err(f.span(), DescriptionErrorKind::BadFrame(why)))?,
            None => FrameSpec::identity(),
        };
        Ok(Package {
            arms,
            calibration,
            frame,
        })
    }

    fn arms(&self, v: &Spanned<toml::Value>, per_in: f64) -> Result<Arms, DescriptionError> {
        const EXPECTED: &str = "a moment arm > 0 for all three locations, or [rho_1, rho_2, rho_3]";
        let fail = |found: String| {
            self.err(
                v.span(),
                DescriptionErrorKind::BadValue {
                    key: "package.arms".into(),
                    expected: EXPECTED.into(),
                    found,
                },
            )
        };
        let number = |x: &toml::Value| match x {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        };
        let values: Vec<f64> = match v.get_ref() {
            toml::Value::Array(a) => {
                let mut out = Vec::with_capacity(3);
                for x in a {
                    out.push(
                        number(x)
                            .ok_or_else(|| fail(format!("a {} in the array", x.type_str())))?,
                    );
                }
                out
            }
            x => vec![number(x).ok_or_else(|| fail(format!("a {}", x.type_str())))?],
        };
        let arms = match values[..] {
            [r] => [r, r, r],
            [a, b, c] => [a, b, c],
            _ => return Err(fail(format!("{} numbers", values.len()))),
        };
        for r in arms {
            if !(r.is_finite() && r > 0.0) {
                return Err(fail(fmt_f64(r)));
            }
        }
        Ok(Arms(arms.map(|r| r / per_in)))
    }

    fn processing(&self, p: &RawProcessing) -> Result<Processing, DescriptionError> {
        let mut out = Processing::default();
        if let Some(z) = &p.zero {
            match z.get_ref()[..] {
                [t0, t1] if t0.is_finite() && t1.is_finite() && t0 < t1 => {
                    out.zero = Some([t0, t1])
                }
                _ => {
                    return Err(self.err(
                        z.span(),
                        DescriptionErrorKind::BadValue {
                            key: "processing.zero".into(),
                            expected: "[T0, T1] in s, finite, T0 < T1".into(),
                            found: numbers(z.get_ref()),
                        },
                    ))
                }
            }
        }
        if let Some(c) = &p.cfc {
            out.cfc = Some(self.cfc("processing.cfc", c)?);
        }
        if let Some(s) = &p.standard {
            // nap-core's names (napcfc's `--standard`).
            out.standard = match s.get_ref().parse::<CfcStandard>() {
                Ok(standard) => standard,
                Err(_) => {
                    return Err(self.err(
                        s.span(),
                        bad("processing.standard", "j211 or iso6487", s.get_ref()),
                    ))
                }
            };
        }
        if let Some(w) = &p.omega0 {
            out.omega0 = self.vec3("processing.omega0", w, "[WX, WY, WZ] in rad/s, finite")?;
        }
        if let Some(m) = &p.method {
            out.method = match m.get_ref().as_str() {
                "rk4" => Method::Rk4,
                "euler" => Method::Euler,
                "rk4-frozen" => Method::Rk4Frozen,
                s => {
                    return Err(self.err(
                        m.span(),
                        bad("processing.method", "rk4, euler or rk4-frozen", s),
                    ))
                }
            };
        }
        if let Some(i) = &p.interp {
            out.interp = match i.get_ref().as_str() {
                "linear" => Interp::Linear,
                "cubic" => Interp::Cubic,
                "quintic" => Interp::Quintic,
                s => {
                    return Err(self.err(
                        i.span(),
                        bad("processing.interp", "linear, cubic or quintic", s),
                    ))
                }
            };
        }
        Ok(out)
    }

    fn cfc(&self, key: &str, c: &Spanned<i64>) -> Result<u32, DescriptionError> {
        match u32::try_from(*c.get_ref()) {
            Ok(v) if v >= 1 => Ok(v),
            _ => Err(self.err(
                c.span(),
                bad(
                    key,
                    "a channel frequency class > 0 (1000, 600, 180, 60, ...)",
                    &c.get_ref().to_string(),
                ),
            )),
        }
    }

    fn vec3(
        &self,
        key: &str,
        v: &Spanned<Vec<f64>>,
        expected: &str,
    ) -> Result<Vec3, DescriptionError> {
        match v.get_ref()[..] {
            [x, y, z] if x.is_finite() && y.is_finite() && z.is_finite() => Ok(Vec3::new(x, y, z)),
            _ => Err(self.err(
                v.span(),
                DescriptionErrorKind::BadValue {
                    key: key.into(),
                    expected: expected.into(),
                    found: numbers(v.get_ref()),
                },
            )),
        }
    }

    fn point(&self, p: &RawPoint) -> Result<Vec3, DescriptionError> {
        let per_in = self.length_unit("point.unit", &p.unit)?;
        let at = self.vec3("point.at", &p.at, "[X, Y, Z] in point.unit, finite")?;
        Ok(at / per_in)
    }

    fn outputs(
        &self,
        o: Option<&Spanned<RawOutputs>>,
        at_point: bool,
    ) -> Result<Outputs, DescriptionError> {
        let mut codes = CodeMap::standard();
        if at_point {
            codes = codes.at_point();
        }
        let Some(o) = o else {
            return Ok(Outputs {
                csv: None,
                isomme: None,
                cfc: OutputCfc::default(),
                codes,
            });
        };
        let o = o.get_ref();
        let path = |v: &Spanned<String>, key: &str| {
            if v.get_ref().is_empty() {
                Err(self.err(v.span(), bad(key, "a path", "")))
            } else {
                Ok(self.resolve(v.get_ref()))
            }
        };
        let csv = o.csv.as_ref().map(|v| path(v, "outputs.csv")).transpose()?;
        let isomme = o
            .isomme
            .as_ref()
            .map(|v| path(v, "outputs.isomme"))
            .transpose()?;
        if let (Some(a), Some(b), Some(v)) = (&csv, &isomme, &o.isomme) {
            if a == b {
                return Err(self.err(
                    v.span(),
                    DescriptionErrorKind::Conflict {
                        first: "outputs.csv".into(),
                        second: "outputs.isomme (the same path)".into(),
                    },
                ));
            }
        }
        let mut cfc = OutputCfc::default();
        if let Some(c) = &o.cfc {
            let c = c.get_ref();
            let one = |v: &Option<Spanned<i64>>, key: &str| {
                v.as_ref().map(|v| self.cfc(key, v)).transpose()
            };
            cfc.linear = one(&c.linear, "outputs.cfc.linear")?;
            cfc.angular_acceleration =
                one(&c.angular_acceleration, "outputs.cfc.angular_acceleration")?;
            cfc.angular_velocity = one(&c.angular_velocity, "outputs.cfc.angular_velocity")?;
        }
        if let Some(sp) = &o.codes {
            if isomme.is_none() {
                return Err(self.err(
                    sp.span(),
                    DescriptionErrorKind::Unused {
                        key: "outputs.codes".into(),
                        why: "no ISO-MME output (outputs.isomme) to name channels in".into(),
                    },
                ));
            }
            for (i, v) in sp.get_ref().entries().into_iter().enumerate() {
                let Some(v) = v else { continue };
                let name = OUTPUT_NAMES[i];
                let code_err = |e: MapError, note: &'static str| {
                    let key = format!("outputs.codes.{name}");
                    let kind = match e {
                        MapError::Code { error, .. } => {
                            DescriptionErrorKind::Code { key, error, note }
                        }
                        // The names are the map's own: no other error.
                        other => DescriptionErrorKind::Toml(format!("{key}: {other}")),
                    };
                    self.err(v.span(), kind)
                };
                codes.set(name, v.get_ref()).map_err(|e| code_err(e, ""))?;
                // A written code must be whole: `?` only as the filter
                // letter, which the CFC fills in.
                codes.output_code(name, cfc.of(name)).map_err(|e| {
                    code_err(
                        e,
                        " (an output's code is written whole: `?` may stand only for the \
                         filter letter, which the output's CFC fills in)",
                    )
                })?;
            }
        }
        Ok(Outputs {
            csv,
            isomme,
            cfc,
            codes,
        })
    }
}

/// Numbers of an array, for messages.
fn numbers(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| fmt_f64(*x)).collect();
    format!("[{}]", parts.join(", "))
}

/// What a channel carries, looking at a file's name and first bytes.
fn kind_of(r: &ChannelRef) -> Kind {
    match r {
        ChannelRef::IsoMme { .. } => Kind::SelfDescribed { iso: true },
        ChannelRef::Column { .. } => Kind::Column,
        ChannelRef::File(p) if is_channel_file_name(p) => Kind::SelfDescribed { iso: true },
        ChannelRef::File(p) => {
            let mut head = [0u8; 8];
            let n = std::fs::File::open(p)
                .and_then(|mut f| f.read(&mut head))
                .unwrap_or(0);
            if head[..n].starts_with(UDS_TAG) {
                Kind::SelfDescribed { iso: false }
            } else {
                Kind::Ascii
            }
        }
    }
}

/// A frame: `x=-y,y=x,z=z` (each head axis as a signed package axis), nine
/// numbers in a string, or a 3x3 array; checked to be a rotation.
fn parse_frame(v: &toml::Value) -> Result<FrameSpec, String> {
    let number = |x: &toml::Value| match x {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    let (text, m) = match v {
        toml::Value::String(s) if s.contains('=') => (s.clone(), permutation(s)?),
        toml::Value::String(s) => {
            let tokens: Vec<&str> = s
                .split(|c: char| c == ',' || c.is_whitespace())
                .filter(|t| !t.is_empty())
                .collect();
            if tokens.len() != 9 {
                return Err(format!(
                    "expected `x=-y,y=x,z=z` or nine numbers, found {:?}",
                    quote(s)
                ));
            }
            let mut m = [[0.0; 3]; 3];
            for (k, t) in tokens.iter().enumerate() {
                m[k / 3][k % 3] = t
                    .parse::<f64>()
                    .ok()
                    .filter(|f| f.is_finite())
                    .ok_or_else(|| format!("{:?} is not a finite number", quote(t)))?;
            }
            (canonical(&m), m)
        }
        toml::Value::Array(rows) => {
            const SHAPE: &str = "a 3x3 array [[r11, r12, r13], [r21, r22, r23], [r31, r32, r33]]";
            if rows.len() != 3 {
                return Err(format!("expected {SHAPE}, found {} rows", rows.len()));
            }
            let mut m = [[0.0; 3]; 3];
            for (i, row) in rows.iter().enumerate() {
                let toml::Value::Array(row) = row else {
                    return Err(format!(
                        "expected {SHAPE}, row {} is a {}",
                        i + 1,
                        row.type_str()
                    ));
                };
                if row.len() != 3 {
                    return Err(format!(
                        "expected {SHAPE}, row {} has {} values",
                        i + 1,
                        row.len()
                    ));
                }
                for (j, x) in row.iter().enumerate() {
                    m[i][j] = number(x)
                        .filter(|f| f.is_finite())
                        .ok_or_else(|| format!("row {} holds {}, not a finite number", i + 1, x))?;
                }
            }
            (canonical(&m), m)
        }
        other => {
            return Err(format!(
                "expected a string (`x=-y,y=x,z=z`) or a 3x3 array, found a {}",
                other.type_str()
            ))
        }
    };
    check_rotation(&m)?;
    Ok(FrameSpec { text, matrix: m })
}

/// The nine numbers of a matrix frame, row by row, as napinj's `--frame`
/// takes them.
fn canonical(m: &[[f64; 3]; 3]) -> String {
    m.iter()
        .flatten()
        .map(|x| fmt_f64(*x))
        .collect::<Vec<_>>()
        .join(",")
}

/// `x=-y,y=x,z=z`: head axis = signed package axis, each once.
fn permutation(s: &str) -> Result<[[f64; 3]; 3], String> {
    let axis = |c: &str| match c.trim() {
        "x" | "X" => Some(0),
        "y" | "Y" => Some(1),
        "z" | "Z" => Some(2),
        _ => None,
    };
    let mut m = [[0.0; 3]; 3];
    let mut head_seen = [false; 3];
    let mut pkg_seen = [false; 3];
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!(
            "expected three assignments like `x=-y,y=x,z=z`, found {:?}",
            quote(s)
        ));
    }
    for part in parts {
        let assignment_err = || {
            format!(
                "{:?} is not an assignment AXIS=[+|-]AXIS with AXIS one of x, y, z",
                quote(part.trim())
            )
        };
        let (h, p) = part.split_once('=').ok_or_else(assignment_err)?;
        let p = p.trim();
        let (sign, p) = match p.strip_prefix('-') {
            Some(rest) => (-1.0, rest),
            None => (1.0, p.strip_prefix('+').unwrap_or(p)),
        };
        let (h, p) = (
            axis(h).ok_or_else(assignment_err)?,
            axis(p).ok_or_else(assignment_err)?,
        );
        if head_seen[h] || pkg_seen[p] {
            return Err(format!("an axis appears twice in {:?}", quote(s)));
        }
        head_seen[h] = true;
        pkg_seen[p] = true;
        m[h][p] = sign;
    }
    Ok(m)
}

/// Orthonormal within [`ORTHONORMAL_TOL`] and determinant +1: a
/// mirror would flip the axial vectors (angular velocity, acceleration).
fn check_rotation(m: &[[f64; 3]; 3]) -> Result<(), String> {
    let mut dev: f64 = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            let dot: f64 = (0..3).map(|k| m[i][k] * m[j][k]).sum();
            let want = if i == j { 1.0 } else { 0.0 };
            dev = dev.max((dot - want).abs());
        }
    }
    if dev.is_nan() || dev > ORTHONORMAL_TOL {
        return Err(format!(
            "the matrix is not orthonormal: R R^T differs from I by {dev:e} (more than \
             {ORTHONORMAL_TOL:e})"
        ));
    }
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if det < 0.0 {
        return Err(format!(
            "the mapping has determinant {}: a mirror, not a rotation (both frames are \
             right-handed)",
            fmt_f64(det)
        ));
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Writing.

/// A TOML basic string.
fn toml_str(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

fn toml_path(p: &Path) -> String {
    toml_str(&p.to_string_lossy())
}

fn toml_numbers(v: &[f64]) -> String {
    numbers(v)
}

impl TestDescription {
    /// The description as TOML text that reads back (with the same
    /// `base_dir`) to an equal description: every value explicit, paths as
    /// resolved (so absolute when `base_dir` was), arms and point in
    /// inches, numbers in shortest round-trip form.
    pub fn to_toml(&self) -> String {
        let mut s = String::new();
        let mut line = |text: String| {
            s.push_str(&text);
            s.push('\n');
        };
        line(format!("version = {FORMAT_VERSION}"));
        line(format!("name = {}", toml_str(&self.name)));
        if let Some(c) = &self.comment {
            line(format!("comment = {}", toml_str(c)));
        }
        line(String::new());
        line("[channels]".into());
        let c = &self.channels;
        let one_test = match &c.refs[0] {
            ChannelRef::IsoMme { test, .. } => c
                .refs
                .iter()
                .all(|r| matches!(r, ChannelRef::IsoMme { test: t, .. } if t == test))
                .then_some(test),
            _ => None,
        };
        let one_csv = match &c.refs[0] {
            ChannelRef::Column { file, .. } => c
                .refs
                .iter()
                .all(|r| matches!(r, ChannelRef::Column { file: f, .. } if f == file))
                .then_some(file),
            _ => None,
        };
        if let Some(t) = one_test {
            line(format!("isomme = {}", toml_path(t)));
        } else if let Some(f) = one_csv {
            line(format!("csv = {}", toml_path(f)));
        }
        for (name, r) in RAW_NAMES.iter().zip(&c.refs) {
            let value = match r {
                ChannelRef::IsoMme { code, .. } if one_test.is_some() => toml_str(code),
                ChannelRef::Column { column, .. } if one_csv.is_some() => match column {
                    ColumnRef::Name(n) => toml_str(n),
                    ColumnRef::Index(k) => toml_str(&format!("#{k}")),
                },
                _ => format!("{{ spec = {} }}", toml_str(&r.spec())),
            };
            line(format!("{name} = {value}"));
        }
        if let Some(u) = c.unit {
            line(format!("unit = {}", toml_str(u.name)));
        }
        if let Some(dt) = c.dt {
            line(format!("dt = {}", fmt_f64(dt)));
        }
        if let Some(n) = c.samples {
            line(format!("samples = {n}"));
        }
        let any_iso = c
            .refs
            .iter()
            .any(|r| kind_of(r) == Kind::SelfDescribed { iso: true });
        if any_iso {
            let f = match c.fill {
                Fill::Refuse => "refuse",
                Fill::Linear => "linear",
                Fill::Hold => "hold",
            };
            line(format!("novalue = {}", toml_str(f)));
        }
        if c.refs
            .iter()
            .any(|r| matches!(r, ChannelRef::Column { .. }))
        {
            let d = &c.delimited;
            if let Some(b) = d.delimiter {
                let text = if b == b'\t' {
                    "tab".to_string()
                } else {
                    char::from(b).to_string()
                };
                line(format!("delimiter = {}", toml_str(&text)));
            }
            match &d.time {
                TimeColumn::Auto => {}
                TimeColumn::None => line("time = \"none\"".into()),
                TimeColumn::Column(ColumnRef::Name(n)) => line(format!("time = {}", toml_str(n))),
                TimeColumn::Column(ColumnRef::Index(k)) => {
                    line(format!("time = {}", toml_str(&format!("#{k}"))))
                }
            }
            line(format!("time_unit = {}", toml_str(d.time_unit.name)));
            line(format!("skip_lines = {}", d.skip_lines));
        }
        line(String::new());
        line("[package]".into());
        let p = &self.package;
        line(format!("arms = {}", toml_numbers(&p.arms.0)));
        line("arms_unit = \"in\"".into());
        match &p.calibration {
            Calibration::ErrorTerms { path, model } => {
                line(format!("errors = {}", toml_path(path)));
                let m = match model {
                    Model::Exact => "exact",
                    Model::FirstOrder => "first-order",
                    Model::Report => "report",
                };
                line(format!("model = {}", toml_str(m)));
            }
            Calibration::Coefficients(path) => line(format!("coefficients = {}", toml_path(path))),
        }
        if p.frame.text.contains('=') {
            line(format!("frame = {}", toml_str(&p.frame.text)));
        } else {
            let rows: Vec<String> = p.frame.matrix.iter().map(|r| toml_numbers(r)).collect();
            line(format!("frame = [{}]", rows.join(", ")));
        }
        line(String::new());
        line("[processing]".into());
        let q = &self.processing;
        if let Some(z) = q.zero {
            line(format!("zero = {}", toml_numbers(&z)));
        }
        if let Some(cfc) = q.cfc {
            line(format!("cfc = {cfc}"));
        }
        if q.cfc.is_some() || self.outputs.cfc.any() {
            line(format!("standard = {}", toml_str(&q.standard.to_string())));
        }
        line(format!(
            "omega0 = {}",
            toml_numbers(&[q.omega0.x, q.omega0.y, q.omega0.z])
        ));
        let m = match q.method {
            Method::Rk4 => "rk4",
            Method::Euler => "euler",
            Method::Rk4Frozen => "rk4-frozen",
        };
        line(format!("method = {}", toml_str(m)));
        let i = match q.interp {
            Interp::Linear => "linear",
            Interp::Cubic => "cubic",
            Interp::Quintic => "quintic",
        };
        line(format!("interp = {}", toml_str(i)));
        if let Some(at) = self.point {
            line(String::new());
            line("[point]".into());
            line(format!("at = {}", toml_numbers(&[at.x, at.y, at.z])));
            line("unit = \"in\"".into());
        }
        let o = &self.outputs;
        line(String::new());
        line("[outputs]".into());
        if let Some(p) = &o.csv {
            line(format!("csv = {}", toml_path(p)));
        }
        if let Some(p) = &o.isomme {
            line(format!("isomme = {}", toml_path(p)));
        }
        if o.cfc.any() {
            line(String::new());
            line("[outputs.cfc]".into());
            for (key, v) in [
                ("linear", o.cfc.linear),
                ("angular_acceleration", o.cfc.angular_acceleration),
                ("angular_velocity", o.cfc.angular_velocity),
            ] {
                if let Some(v) = v {
                    line(format!("{key} = {v}"));
                }
            }
        }
        if o.isomme.is_some() {
            line(String::new());
            line("[outputs.codes]".into());
            for name in OUTPUT_NAMES {
                line(format!(
                    "{name} = {}",
                    toml_str(o.codes.get(name).unwrap_or_default())
                ));
            }
        }
        line(String::new());
        line("[criteria]".into());
        line(format!(
            "bric_set = {}",
            toml_str(&self.bric_set.to_string())
        ));
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::channels::{read_ref, Source, Timing};

    fn testdata(rel: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../testdata")
            .join(rel)
    }

    /// The samples of an ISO-MME channel file as written (its header
    /// lines hold a colon).
    fn samples(path: &Path) -> Vec<f64> {
        std::fs::read_to_string(path)
            .unwrap()
            .lines()
            .filter(|l| !l.contains(':') && !l.trim().is_empty())
            .map(|l| l.trim().parse().unwrap())
            .collect()
    }

    #[test]
    fn a_description_reads_its_nine_channels() {
        let d = read_description_path(&testdata("series/T01.toml")).unwrap();
        let (opts, unit) = ReadOptions::from_description(&d.channels);
        assert_eq!(unit, None);
        assert_eq!(opts.fill, Fill::Refuse);
        for (i, r) in d.channels.refs.iter().enumerate() {
            let c = read_ref(r, &opts).unwrap();
            let want = samples(&testdata(&format!("series/T01/Channel/T01.00{}", i + 1)));
            assert_eq!(c.values, want, "channel {i}");
            let Timing::Uniform(t) = c.timing else {
                panic!("an implicit time base: {:?}", c.timing)
            };
            assert_eq!((t.first(), t.interval(), t.at(200)), (-0.02, 0.0001, 0.0));
            assert!(matches!(c.source, Source::IsoMme { .. }));
        }
    }

    #[test]
    fn frames_parse_and_refuse_mirrors() {
        let f = parse_frame(&toml::Value::String("x=-y,y=x,z=z".into())).unwrap();
        assert_eq!(
            f.matrix,
            [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
        );
        let mirror = parse_frame(&toml::Value::String("x=y,y=x,z=z".into())).unwrap_err();
        assert!(mirror.contains("mirror"), "{mirror}");
        let twice = parse_frame(&toml::Value::String("x=y,y=y,z=z".into())).unwrap_err();
        assert!(twice.contains("twice"), "{twice}");
        let nine = parse_frame(&toml::Value::String("0 -1 0, 1 0 0, 0 0 1".into())).unwrap();
        assert_eq!(nine.matrix, f.matrix);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let rows = toml::Value::Array(vec![
            toml::Value::Array(vec![h.into(), (-h).into(), 0.0.into()]),
            toml::Value::Array(vec![h.into(), h.into(), 0.0.into()]),
            toml::Value::Array(vec![0.into(), 0.into(), 1.into()]),
        ]);
        assert!(parse_frame(&rows).is_ok());
        // Six digits of 1/sqrt2 pass the tolerance; two do not.
        let six = parse_frame(&toml::Value::String(
            "0.707107 -0.707107 0 0.707107 0.707107 0 0 0 1".into(),
        ));
        assert!(six.is_ok(), "{six:?}");
        let two = parse_frame(&toml::Value::String(
            "0.71 -0.71 0 0.71 0.71 0 0 0 1".into(),
        ));
        assert!(two.unwrap_err().contains("orthonormal"));
    }

    #[test]
    fn lines_are_one_based() {
        let cx = Cx {
            text: "a\nb\nc",
            name: "x",
            base: Path::new("."),
        };
        assert_eq!(cx.line_of(0), 1);
        assert_eq!(cx.line_of(2), 2);
        assert_eq!(cx.line_of(4), 3);
        assert_eq!(cx.line_of(999), 3);
    }
}
