//! Test descriptions: one TOML file that says everything one test needs,
//! the unit of work of the batch tool `naprun`.
//!
//! A description names the nine raw channels, the package (moment arms,
//! error-term or coefficient file, the frame of its axes in the head), the
//! processing (zero-offset window, CFC, `omega0`, method, interpolation), the
//! point for `napfld --at`, and where the outputs go. docs/FORMATS.md, "TOML
//! test description", is the schema with a complete annotated example; in
//! short:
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
//!
//! The module's files, one job each: `raw` (the TOML as serde reads it,
//! every value with its span), `checks` (every key checked, one file per
//! table, errors at the key's line), `types` (the checked description),
//! `writer` ([`TestDescription::to_toml`]) and `error`.

mod checks;
pub(crate) mod error;
mod raw;
mod types;
mod writer;

pub use error::{DescriptionError, DescriptionErrorKind};
pub use types::{
    Calibration, Channels, FrameSpec, OutputCfc, Outputs, Package, Processing, TestDescription,
};

use checks::Cx;
use error::tidy_toml_message;
use raw::Raw;
use std::io::Read;
use std::path::{Path, PathBuf};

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

/// One raw channel, as the toolchain's channel-spec syntax names it, with
/// its path resolved against the description's folder: the channels'
/// own reference, under the name this module gave it.
pub use crate::channels::ChannelRef;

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
    cx.description(raw)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::channels::{read_ref, ReadOptions, Source, Timing};
    use crate::isomme::Fill;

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
}
