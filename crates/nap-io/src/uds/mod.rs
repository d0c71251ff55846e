//! NHTSA UDS-1992 signal files, the "UDS files" that the report's UDS2ASCII
//! (Appendix I) reads through the unlisted routine UDSIO (Section 5.2).
//!
//! The layout is read from NHTSA's own documentation (DeadParrot/NHTSA-Tools
//! `doc/UDS_File.txt`, `doc/UDS_Vars.txt`); this reader is written from
//! those facts alone, and docs/FORMATS.md, "UDS-1992", says what it accepts.
//!
//! A file is a run of 512-byte records with no record markers, each opening
//! with a 12-byte blank-padded tag: the `UDS-1992` header, an optional
//! `CMP-2 HDR` (second component and occupant), the `CURVE HDR`, then
//! `(NLP - NFP)/125 + 1` `Y DATA` records of 125 reals, and as many `X DATA`
//! records for an X-Y channel. NUMFORM (header byte 26) says how every number
//! decodes: `VAX` (little-endian integers, VAX F-floating reals), `IEEE`
//! (little-endian integers and IEEE singles) or `SUN` (big-endian integers and
//! IEEE singles). Only the first channel is read, as NHTSA's own tools do.
//!
//! [`read_uds`] is strict: a cut-short file, a wrong tag, an unknown NUMFORM,
//! NLP < NFP, a record count that does not match NFP..NLP, or a data value
//! that is not a finite number is a [`UdsError`] naming the byte offset or
//! record, and no input makes it panic (it indexes only through checked
//! accessors and allocates only after the record count has been checked
//! against the file's length).
//!
//! Numbers keep their file precision: header and curve reals are `f32`
//! (printed in shortest form, so DEL shows as `0.0001`), data values are
//! widened exactly to `f64` for the rest of the toolchain.
//!
//! The parts: [`NumForm`] (`numform`: how numbers decode), the header
//! records ([`Header`], [`Cmp2`], [`Curve`] in `layout`: every field's offset
//! declared once), [`read_uds`] (`read`) and the writers (`write`).

mod layout;
mod numform;
mod read;
mod write;

#[cfg(test)]
mod fixtures;

pub use layout::{Cmp2, Curve, Header};
pub use numform::NumForm;
pub use read::{is_uds, read_uds, read_uds_from, UdsStream};
pub use write::{replace_y, write_columns, write_info, write_uds, write_values};

use layout::FieldValue;
use nap_core::decimal::{Decimal, UniformTimes};

/// Length of every record, in bytes.
pub const RECORD_LEN: usize = 512;

/// Values in one `Y DATA` or `X DATA` record (after its 12-byte tag).
pub const VALUES_PER_RECORD: usize = 125;

/// Length of the tag that opens each record.
const TAG_LEN: usize = 12;

/// The record tags (blank padded to 12 bytes in the file).
const TAG_HEADER: &str = "UDS-1992";
const TAG_CMP2: &str = "CMP-2 HDR";
const TAG_CURVE: &str = "CURVE HDR";
const TAG_Y: &str = "Y DATA";
const TAG_X: &str = "X DATA";

/// Byte offset of NUMFORM in the header record; it must be read before any
/// number, NCHAN at byte 12 included.
const NUMFORM_OFFSET: usize = 26;
/// Byte offsets of NCHAN (header) and of NFP, DEL (curve header), for
/// messages.
const NCHAN_OFFSET: usize = 12;
const NFP_OFFSET: usize = 278;
const DEL_OFFSET: usize = 286;

/// An error reading (or, for the test writer, building) a UDS-1992 file.
/// `name` is the file's display name; offsets are bytes from the start of
/// the file and records count from 0 (the header).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UdsError {
    /// The file is not a whole number of 512-byte records.
    #[error(
        "{name}: truncated: the file is {len} bytes, which ends inside record {record} \
         (byte {}); a UDS-1992 file is whole 512-byte records",
        .record * RECORD_LEN
    )]
    Truncated {
        /// File name.
        name: String,
        /// File length in bytes.
        len: usize,
        /// The record the file ends in.
        record: usize,
    },
    /// A header record the file needs is missing: it ends first.
    #[error(
        "{name}: truncated: expected the {what} (record {record}, byte {}), found the end of the file",
        .record * RECORD_LEN
    )]
    MissingRecord {
        /// File name.
        name: String,
        /// The record that is missing.
        record: usize,
        /// What it should have been.
        what: &'static str,
    },
    /// A record opens with the wrong tag (record 0: not a UDS-1992 file).
    #[error(
        "{name}: record {record} (byte {}): expected tag {expected}, found `{found}`",
        .record * RECORD_LEN
    )]
    WrongTag {
        /// File name.
        name: String,
        /// The record whose tag is wrong.
        record: usize,
        /// The tag or tags allowed there, quoted.
        expected: &'static str,
        /// The tag found (trailing blanks dropped, other bytes escaped).
        found: String,
    },
    /// NUMFORM is none of `VAX`, `IEEE`, `SUN`.
    #[error("{name}: byte 26: NUMFORM: expected `VAX`, `IEEE` or `SUN`, found `{found}`")]
    UnknownNumForm {
        /// File name.
        name: String,
        /// The NUMFORM found.
        found: String,
    },
    /// The last point comes before the first.
    #[error(
        "{name}: record {record} (byte {}): expected NLP >= NFP, found NFP {nfp}, NLP {nlp}",
        .record * RECORD_LEN + NFP_OFFSET
    )]
    PointRange {
        /// File name.
        name: String,
        /// The curve header record.
        record: usize,
        /// Index of the first point.
        nfp: i32,
        /// Index of the last point.
        nlp: i32,
    },
    /// The number of records does not match the header, NFP and NLP.
    #[error(
        "{name}: expected {}{expected} records of 512 bytes ({layout}), found {found}",
        at_least_text(.at_least)
    )]
    RecordCount {
        /// File name.
        name: String,
        /// Records the header and curve header call for.
        expected: usize,
        /// Whether more are allowed (NCHAN > 1: further channels follow).
        at_least: bool,
        /// Records in the file.
        found: usize,
        /// How `expected` is made up, e.g. `header, curve header, 16 Y DATA
        /// for NFP -100 .. NLP 1899`.
        layout: String,
    },
    /// A header or curve field holds a value that cannot be used.
    #[error(
        "{name}: record {record} (byte {offset}): {field}: expected {expected}, found {found}"
    )]
    BadField {
        /// File name.
        name: String,
        /// The record holding the field.
        record: usize,
        /// Byte offset of the field in the file.
        offset: usize,
        /// The field's name (NCHAN, CHANFORM, DEL, ...).
        field: &'static str,
        /// What the field must hold.
        expected: &'static str,
        /// What it holds.
        found: String,
    },
    /// A data value is an IEEE infinity or NaN.
    #[error("{name}: record {record} (byte {offset}): {axis}({index}): expected a finite number, found {found}")]
    NonFinite {
        /// File name.
        name: String,
        /// The data record.
        record: usize,
        /// Byte offset of the value.
        offset: usize,
        /// `Y` or `X`.
        axis: &'static str,
        /// The point's index, NFP ..= NLP.
        index: i64,
        /// The value as decoded.
        found: f32,
    },
    /// A stream that goes on past the records its header announces (read
    /// by [`read_uds_from`], which stops there).
    #[error(
        "{name}: expected {expected} records of 512 bytes ({layout}), found more: the input \
         goes on past them"
    )]
    TooLong {
        /// File name.
        name: String,
        /// Records the header and curve header call for.
        expected: usize,
        /// How `expected` is made up.
        layout: String,
    },
    /// The input cannot be read.
    #[error("{name}: {error}")]
    Io {
        /// File name.
        name: String,
        /// What the operating system said.
        error: String,
    },
    /// [`write_uds`] cannot represent a value in the file.
    #[error("cannot write {field}: {reason}")]
    Unwritable {
        /// The field or data axis.
        field: &'static str,
        /// Why.
        reason: String,
    },
}

/// The words "at least " when more records are allowed, for a message.
fn at_least_text(at_least: &bool) -> &'static str {
    if *at_least {
        "at least "
    } else {
        ""
    }
}

/// The first channel of a UDS-1992 file: every header and curve field, and
/// its data.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct UdsFile {
    /// The header record.
    pub header: Header,
    /// The optional `CMP-2 HDR` record.
    pub cmp2: Option<Cmp2>,
    /// The first channel's curve header.
    pub curve: Curve,
    /// Y(NFP) ..= Y(NLP), each single-precision value widened exactly.
    pub y: Vec<f64>,
    /// X(NFP) ..= X(NLP) for an `X-Y` channel, `None` for a `Y` channel.
    pub x: Option<Vec<f64>>,
}

/// What `--time` writes in the first column.
#[derive(Debug, Clone, PartialEq)]
pub struct Abscissa {
    /// Column name: `time` for a `Y` channel, `x` for an `X-Y` channel.
    pub label: &'static str,
    /// One value per data point.
    pub values: Vec<f64>,
}

impl UdsFile {
    /// Every header, CMP-2 (when present) and curve field as (NAME, value),
    /// in file order.
    pub fn fields(&self) -> Vec<(&'static str, String)> {
        let mut v = self.header.fields();
        if let Some(c) = &self.cmp2 {
            v.extend(c.fields());
        }
        v.extend(self.curve.fields());
        v
    }

    /// Whether the channel is X-Y (its CHANFORM is `X-Y`).
    pub fn is_xy(&self) -> bool {
        self.curve.chanform == "X-Y"
    }

    /// The record number of the curve header.
    fn curve_record(&self) -> usize {
        1 + usize::from(self.cmp2.is_some())
    }

    /// The sample interval DEL as an `f64`, in XUNITS (seconds for time).
    ///
    /// DEL is single precision in the file; the interval meant is the
    /// decimal its shortest form reads (`0.0001` for the `f32` nearest
    /// 0.0001), not the widened binary value (9.99999974737875e-05), which
    /// would put spurious digits on every time. `name` is for the message:
    /// DEL must be finite and positive.
    pub fn sample_interval(&self, name: &str) -> Result<f64, UdsError> {
        Ok(self.del_decimal(name)?.to_f64())
    }

    /// DEL as the decimal of its shortest `f32` form (`nap_core::decimal`).
    fn del_decimal(&self, name: &str) -> Result<Decimal, UdsError> {
        let del = self.curve.del;
        match Decimal::of_f32(del) {
            Some(d) if del > 0.0 => Ok(d),
            _ => Err(UdsError::BadField {
                name: name.to_string(),
                record: self.curve_record(),
                offset: self.curve_record() * RECORD_LEN + DEL_OFFSET,
                field: "DEL",
                expected: "a positive sample interval",
                found: FieldValue::show(&del),
            }),
        }
    }

    /// The channel's time base: point `k` at `(NFP + k) * DEL` seconds
    /// (index 0 is t = 0, so pre-trigger points have negative times), with
    /// DEL read as in [`UdsFile::sample_interval`] and each time by the rule
    /// of `nap_core::decimal` (formed exactly in decimal, rounded once), so
    /// 3 * 0.0001 is 0.0003, not 0.00030000000000000003.
    pub fn time_base(&self, name: &str) -> Result<UniformTimes, UdsError> {
        let del = self.del_decimal(name)?;
        Ok(UniformTimes::from_index(i64::from(self.curve.nfp), del))
    }

    /// The time of every point (see [`UdsFile::time_base`]).
    pub fn times(&self, name: &str) -> Result<Vec<f64>, UdsError> {
        let tb = self.time_base(name)?;
        Ok((0..self.y.len()).map(|k| tb.at(k as i64)).collect())
    }

    /// The first column for `--time`: the times of a `Y` channel, the X
    /// data of an `X-Y` channel.
    pub fn abscissa(&self, name: &str) -> Result<Abscissa, UdsError> {
        match &self.x {
            Some(x) => Ok(Abscissa {
                label: "x",
                values: x.clone(),
            }),
            None => Ok(Abscissa {
                label: "time",
                values: self.times(name)?,
            }),
        }
    }

    /// The lines uds2ascii prints on stderr, after the report's UDS2ASCII:
    /// NUMFORM, NFP, NLP, DEL, PREF, FCUT, FCOR, FSTP, then the units, and
    /// a note when the file has channels that are not read.
    pub fn summary(&self) -> String {
        let c = &self.curve;
        let r = |v: f32| FieldValue::show(&v);
        let mut s = format!(
            "NUMFORM={} NFP={} NLP={} DEL={} PREF={} FCUT={} FCOR={} FSTP={}\n\
             YUNITS={} XUNITS={}\n",
            self.header.numform.name(),
            c.nfp,
            c.nlp,
            r(c.del),
            r(c.pref),
            r(c.fcut),
            r(c.fcor),
            r(c.fstp),
            FieldValue::show(&c.yunits),
            FieldValue::show(&c.xunits),
        );
        if self.header.nchan > 1 {
            s.push_str(&format!(
                "NCHAN={}: only channel 1 is read\n",
                self.header.nchan
            ));
        }
        s
    }
}
