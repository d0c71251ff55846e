//! Every key of a description checked, with the line of the offending key
//! in each error ([`Cx`]: the text, its name, the base folder; toml's byte
//! spans mapped to lines). One file per table: `channels`, `package` (with
//! its `frame`), `processing` (and `[point]`), `outputs`; the top-level
//! keys and `[criteria]` here.

mod channels;
mod frame;
mod outputs;
mod package;
mod processing;

use super::raw::Raw;
use super::types::{Outputs, Processing, TestDescription};
use super::{
    BricSet, ChannelRef, DescriptionError, DescriptionErrorKind, FORMAT_VERSION, MAX_NAME_BYTES,
};
use crate::detect::{detect, read_head, FileKind};
use crate::error::quote;
use crate::isomme::is_channel_file_name;
use crate::numbers::fmt_f64;
use nap_core::constants::MM_PER_IN;
use nap_core::Vec3;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A `BadValue` reason.
pub(super) fn bad(key: &str, expected: &str, found: &str) -> DescriptionErrorKind {
    DescriptionErrorKind::BadValue {
        key: key.to_string(),
        expected: expected.to_string(),
        found: format!("{:?}", quote(found)),
    }
}

/// A `BadValue` reason for a number.
pub(super) fn bad_number(key: &str, expected: &str, found: f64) -> DescriptionErrorKind {
    DescriptionErrorKind::BadValue {
        key: key.to_string(),
        expected: expected.to_string(),
        found: fmt_f64(found),
    }
}

/// What every check needs: the text (for lines), its name, the base folder.
pub(super) struct Cx<'a> {
    /// The description's text.
    pub(super) text: &'a str,
    /// Its display name.
    pub(super) name: &'a str,
    /// The folder relative paths are resolved against.
    pub(super) base: &'a Path,
}

/// What kind of channel a [`ChannelRef`] is, for the checks of units, time
/// bases and options.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    /// Carries unit and time base (ISO-MME, UDS).
    SelfDescribed { iso: bool },
    /// An ASCII file: no unit, no time.
    Ascii,
    /// A CSV column: no unit; time if the file has a time column.
    Column,
}

impl Cx<'_> {
    /// 1-based line of byte `at`.
    pub(super) fn line_of(&self, at: usize) -> u64 {
        let bytes = self.text.as_bytes();
        let end = at.min(bytes.len());
        1 + bytes[..end].iter().filter(|&&b| b == b'\n').count() as u64
    }

    /// An invalid description at `line`.
    pub(super) fn err_at(&self, line: u64, kind: DescriptionErrorKind) -> DescriptionError {
        DescriptionError::Invalid {
            name: self.name.to_string(),
            line,
            kind: Box::new(kind),
        }
    }

    /// An invalid description at the line of byte span `span`.
    pub(super) fn err(
        &self,
        span: std::ops::Range<usize>,
        kind: DescriptionErrorKind,
    ) -> DescriptionError {
        self.err_at(self.line_of(span.start), kind)
    }

    /// A path of the description, relative to its folder.
    pub(super) fn resolve(&self, p: &str) -> PathBuf {
        self.base.join(p)
    }

    /// An input file that must exist.
    pub(super) fn input_file(
        &self,
        key: &str,
        v: &Spanned<String>,
    ) -> Result<PathBuf, DescriptionError> {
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

    /// `in` or `mm`: what to divide by for inches (a division by 25.4 is
    /// one rounding, so 25.4 mm is exactly 1 in).
    pub(super) fn length_unit(
        &self,
        key: &str,
        u: &Spanned<String>,
    ) -> Result<f64, DescriptionError> {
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

    /// A CFC class: a whole number > 0.
    pub(super) fn cfc(&self, key: &str, c: &Spanned<i64>) -> Result<u32, DescriptionError> {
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

    /// Three finite numbers.
    pub(super) fn vec3(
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

    /// The whole description, table by table, in the order of the file's
    /// schema (so that the first error reported is the first in that
    /// order).
    pub(super) fn description(&self, raw: Raw) -> Result<TestDescription, DescriptionError> {
        self.version(&raw)?;
        let test_name = self.test_name(raw.name.as_ref())?;
        let channels = self.channels(&raw.channels)?;
        let package = self.package(&raw.package)?;
        let processing = match &raw.processing {
            Some(p) => self.processing(p.get_ref())?,
            None => Processing::default(),
        };
        let point = match &raw.point {
            Some(p) => Some(self.point(p.get_ref())?),
            None => None,
        };
        let outputs = self.outputs(raw.outputs.as_ref(), point.is_some())?;
        self.standard_used(&raw, &processing, &outputs)?;
        let bric_set = self.bric_set(&raw)?;
        Ok(TestDescription {
            file: self.name.to_string(),
            base_dir: self.base.to_path_buf(),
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

    /// `version`: this reader's, if given.
    fn version(&self, raw: &Raw) -> Result<(), DescriptionError> {
        if let Some(v) = &raw.version {
            if *v.get_ref() != FORMAT_VERSION {
                return Err(self.err(v.span(), DescriptionErrorKind::Version(*v.get_ref())));
            }
        }
        Ok(())
    }

    /// `name`, else the description file's stem.
    fn test_name(&self, name: Option<&Spanned<String>>) -> Result<String, DescriptionError> {
        Ok(match name {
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
                    return Err(self.err(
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
            None => Path::new(self.name)
                .file_stem()
                .map_or_else(|| "test".to_string(), |s| s.to_string_lossy().into_owned()),
        })
    }

    /// A standard named without any CFC to apply it to does nothing.
    fn standard_used(
        &self,
        raw: &Raw,
        processing: &Processing,
        outputs: &Outputs,
    ) -> Result<(), DescriptionError> {
        let standard = raw
            .processing
            .as_ref()
            .and_then(|p| p.get_ref().standard.as_ref());
        if let Some(st) = standard {
            if processing.cfc.is_none() && !outputs.cfc.any() {
                return Err(self.err(
                    st.span(),
                    DescriptionErrorKind::Unused {
                        key: "processing.standard".into(),
                        why: "no CFC is applied (processing.cfc, outputs.cfc)".into(),
                    },
                ));
            }
        }
        Ok(())
    }

    /// `[criteria] bric_set`, in nap-core's names (napinj's `--bric-set`).
    fn bric_set(&self, raw: &Raw) -> Result<BricSet, DescriptionError> {
        match raw
            .criteria
            .as_ref()
            .and_then(|c| c.get_ref().bric_set.as_ref())
        {
            Some(s) => match s.get_ref().parse::<BricSet>() {
                Ok(set) => Ok(set),
                Err(_) => Err(self.err(
                    s.span(),
                    bad("criteria.bric_set", "average, csdm or mps", s.get_ref()),
                )),
            },
            None => Ok(BricSet::Average),
        }
    }
}

/// Numbers of an array, for messages.
pub(super) fn numbers(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| fmt_f64(*x)).collect();
    format!("[{}]", parts.join(", "))
}

/// What a channel carries, looking at a file's name and, as every reader
/// does, at the kind [`detect`] finds in its first bytes: a UDS-1992 file
/// carries its unit and time base, an ASCII channel neither.
pub(super) fn kind_of(r: &ChannelRef) -> Kind {
    match r {
        ChannelRef::IsoMme { .. } => Kind::SelfDescribed { iso: true },
        ChannelRef::Column { .. } => Kind::Column,
        ChannelRef::File(p) if is_channel_file_name(p) => Kind::SelfDescribed { iso: true },
        ChannelRef::File(p) => {
            // A file that cannot be read is taken as ASCII here; its
            // reader says why when the test runs.
            let head = File::open(p)
                .and_then(|f| read_head(&mut BufReader::new(f)))
                .unwrap_or_default();
            match detect(&head) {
                FileKind::Uds => Kind::SelfDescribed { iso: false },
                _ => Kind::Ascii,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
