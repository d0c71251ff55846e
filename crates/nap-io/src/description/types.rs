//! The typed description: what [`super::read_description`] gives, every
//! value checked, every path resolved (the checks are `checks`, the TOML
//! text `writer`).

use super::{BricSet, CfcStandard, ChannelRef};
use crate::channels::ReadOptions;
use crate::delimited::DelimitedOptions;
use crate::isomme::{CodeMap, Fill, RAW_NAMES};
use crate::units::Unit;
use nap_core::criteria::Frame;
use nap_core::{Arms, Interp, Method, Model, Vec3};
use std::path::PathBuf;

/// The nine raw channels and how to read them.
#[derive(Debug, Clone, PartialEq)]
pub struct Channels {
    /// The channels in [`RAW_NAMES`] order (`a0x a0y a0z a1y a1z a2x a2z
    /// a3x a3y`, which is also `nap_core::nine::CHANNEL_NAMES`).
    pub refs: [ChannelRef; 9],
    /// Unit of the channels that carry none (ASCII files and CSV columns);
    /// `None` when every channel carries its own (ISO-MME, UDS).
    pub unit: Option<Unit>,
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
        (opts, c.unit)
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
            matrix: Frame::identity().matrix(),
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
    /// The CFC of output `name` (one of [`OUTPUT_NAMES`](crate::isomme::OUTPUT_NAMES)).
    pub fn of(&self, name: &str) -> Option<u32> {
        match name {
            "rx" | "ry" | "rz" => self.linear,
            "wdotx" | "wdoty" | "wdotz" => self.angular_acceleration,
            "wx" | "wy" | "wz" => self.angular_velocity,
            _ => None,
        }
    }

    /// Whether any output is filtered.
    pub(super) fn any(&self) -> bool {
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
