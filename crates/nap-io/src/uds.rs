//! NHTSA UDS-1992 signal files, the "UDS files" that the report's UDS2ASCII
//! (Appendix I) reads through the unlisted routine UDSIO (Section 5.2).
//!
//! The layout is `../shared/formats/UDS-1992.md`, read from NHTSA's own
//! documentation (DeadParrot/NHTSA-Tools `doc/UDS_File.txt`,
//! `doc/UDS_Vars.txt`); this reader is written from those facts alone.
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

use std::io::{self, Write};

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

/// How the numbers of a file are stored (its NUMFORM field).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NumForm {
    /// `VAX`: little-endian integers, VAX F-floating reals.
    Vax,
    /// `IEEE`: little-endian integers and IEEE single reals.
    #[default]
    Ieee,
    /// `SUN`: big-endian integers and IEEE single reals.
    Sun,
}

impl NumForm {
    /// All three forms.
    pub const ALL: [NumForm; 3] = [NumForm::Vax, NumForm::Ieee, NumForm::Sun];

    /// The NUMFORM text: `VAX`, `IEEE` or `SUN`.
    pub fn name(self) -> &'static str {
        match self {
            NumForm::Vax => "VAX",
            NumForm::Ieee => "IEEE",
            NumForm::Sun => "SUN",
        }
    }

    fn from_name(s: &str) -> Option<NumForm> {
        NumForm::ALL.into_iter().find(|f| f.name() == s)
    }

    fn decode_int(self, b: [u8; 4]) -> i32 {
        match self {
            NumForm::Vax | NumForm::Ieee => i32::from_le_bytes(b),
            NumForm::Sun => i32::from_be_bytes(b),
        }
    }

    fn encode_int(self, v: i32) -> [u8; 4] {
        match self {
            NumForm::Vax | NumForm::Ieee => v.to_le_bytes(),
            NumForm::Sun => v.to_be_bytes(),
        }
    }

    fn decode_real(self, b: [u8; 4]) -> f32 {
        match self {
            NumForm::Vax => vax_to_f32(b),
            NumForm::Ieee => f32::from_le_bytes(b),
            NumForm::Sun => f32::from_be_bytes(b),
        }
    }

    fn encode_real(self, v: f32) -> Result<[u8; 4], String> {
        match self {
            NumForm::Vax => f32_to_vax(v),
            NumForm::Ieee => Ok(v.to_le_bytes()),
            NumForm::Sun => Ok(v.to_be_bytes()),
        }
    }
}

/// Decodes a VAX F-floating real (layout doc, "Number format").
///
/// VAX F keeps the sign, an 8-bit exponent excess 128 and 23 fraction bits
/// like an IEEE single, but its hidden bit stands for 0.1 (binary) rather
/// than 1.0, and it stores the two 16-bit halves of the word in swapped
/// order. So after swapping the halves the value is the IEEE reading of the
/// same bits divided by 4, for every exponent 1..=255; exponent 0 is zero
/// whatever the sign and fraction (sign 1 is the VAX "reserved operand",
/// taken as zero as the layout doc says). The value is built in `f64`, where
/// it is exact, and rounded once to `f32`: only exponents 1 and 2 (below
/// 2^-126) fall in the `f32` subnormal range and round; exponent 255, which
/// an IEEE reading would take for infinity, is an ordinary number near 2^127.
fn vax_to_f32(b: [u8; 4]) -> f32 {
    let word = u32::from_le_bytes([b[2], b[3], b[0], b[1]]);
    let exp = (word >> 23) & 0xff;
    if exp == 0 {
        return 0.0;
    }
    let sign = u64::from(word >> 31);
    let frac = u64::from(word & 0x7f_ffff);
    // Value 1.frac * 2^(exp - 129); as an f64 the biased exponent is
    // exp - 129 + 1023, always in the normal range.
    let bits = (sign << 63) | ((u64::from(exp) + 1023 - 129) << 52) | (frac << 29);
    f64::from_bits(bits) as f32
}

/// Encodes an `f32` as VAX F-floating, exactly, or says why it cannot:
/// VAX F has no infinity or NaN, stops just short of 2^127 and below 2^-128.
/// It has no negative zero either: -0.0 is written as zero.
fn f32_to_vax(v: f32) -> Result<[u8; 4], String> {
    if v == 0.0 {
        return Ok([0; 4]);
    }
    if !v.is_finite() {
        return Err(format!("{v} has no VAX F-floating form"));
    }
    // Widening is exact and makes f32 subnormals normal, so one path serves.
    let bits = f64::from(v).to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i64 - 1023 + 129;
    if !(1..=255).contains(&exp) {
        return Err(format!("{v} is outside the VAX F-floating range"));
    }
    let sign = ((bits >> 63) as u32) << 31;
    let frac = ((bits >> 29) & 0x7f_ffff) as u32;
    let w = (sign | ((exp as u32) << 23) | frac).to_le_bytes();
    Ok([w[2], w[3], w[0], w[1]])
}

/// One fixed-position field of a header record.
trait FieldValue: Sized {
    /// Whether this is a 4-byte number (checked against the layout tables).
    #[cfg(test)]
    const NUMBER: bool;
    fn decode(raw: &[u8], form: NumForm) -> Self;
    fn encode(&self, raw: &mut [u8], form: NumForm, field: &'static str) -> Result<(), UdsError>;
    fn show(&self) -> String;
}

/// Copies up to four bytes into a word (the layout gives numbers exactly
/// four, which the layout tests check; this never panics regardless).
fn word(raw: &[u8]) -> [u8; 4] {
    let mut w = [0u8; 4];
    for (d, s) in w.iter_mut().zip(raw) {
        *d = *s;
    }
    w
}

fn put(raw: &mut [u8], bytes: &[u8]) {
    for (d, s) in raw.iter_mut().zip(bytes) {
        *d = *s;
    }
}

impl FieldValue for i32 {
    #[cfg(test)]
    const NUMBER: bool = true;
    fn decode(raw: &[u8], form: NumForm) -> Self {
        form.decode_int(word(raw))
    }
    fn encode(&self, raw: &mut [u8], form: NumForm, _: &'static str) -> Result<(), UdsError> {
        put(raw, &form.encode_int(*self));
        Ok(())
    }
    fn show(&self) -> String {
        self.to_string()
    }
}

impl FieldValue for f32 {
    #[cfg(test)]
    const NUMBER: bool = true;
    fn decode(raw: &[u8], form: NumForm) -> Self {
        form.decode_real(word(raw))
    }
    fn encode(&self, raw: &mut [u8], form: NumForm, field: &'static str) -> Result<(), UdsError> {
        let b = form
            .encode_real(*self)
            .map_err(|reason| UdsError::Unwritable { field, reason })?;
        put(raw, &b);
        Ok(())
    }
    fn show(&self) -> String {
        ryu::Buffer::new().format(*self).to_string()
    }
}

/// Character fields: each byte is one character (Latin-1, so any byte
/// decodes), trailing blanks and NULs dropped; leading blanks are kept
/// (NHTSA right-justifies numbers in TSTNAM and CURNAM).
impl FieldValue for String {
    #[cfg(test)]
    const NUMBER: bool = false;
    fn decode(raw: &[u8], _: NumForm) -> Self {
        chars(raw)
    }
    fn encode(&self, raw: &mut [u8], _: NumForm, field: &'static str) -> Result<(), UdsError> {
        let bytes: Option<Vec<u8>> = self.chars().map(|c| u8::try_from(c).ok()).collect();
        let bytes = bytes.ok_or_else(|| UdsError::Unwritable {
            field,
            reason: format!("{self:?} has a character beyond Latin-1"),
        })?;
        if bytes.len() > raw.len() {
            return Err(UdsError::Unwritable {
                field,
                reason: format!(
                    "{self:?} is longer than the field's {} characters",
                    raw.len()
                ),
            });
        }
        raw.fill(b' ');
        put(raw, &bytes);
        Ok(())
    }
    fn show(&self) -> String {
        // One field per output line: control characters from a damaged
        // file are escaped rather than breaking the line.
        self.chars()
            .map(|c| {
                if c.is_control() {
                    c.escape_default().to_string()
                } else {
                    c.to_string()
                }
            })
            .collect()
    }
}

/// NUMFORM is decoded (and checked) before any other field, so decoding the
/// field just returns the form already found.
impl FieldValue for NumForm {
    #[cfg(test)]
    const NUMBER: bool = false;
    fn decode(_: &[u8], form: NumForm) -> Self {
        form
    }
    fn encode(&self, raw: &mut [u8], _: NumForm, field: &'static str) -> Result<(), UdsError> {
        self.name().to_string().encode(raw, *self, field)
    }
    fn show(&self) -> String {
        self.name().to_string()
    }
}

/// Latin-1 text of a character field, trailing blanks and NULs dropped.
fn chars(raw: &[u8]) -> String {
    let end = raw
        .iter()
        .rposition(|&b| b != b' ' && b != 0)
        .map_or(0, |i| i + 1);
    raw.iter().take(end).map(|&b| char::from(b)).collect()
}

/// The bytes `off .. off + len` of a record; the layout tables keep every
/// field inside the 512 bytes (checked by the layout tests), and an empty
/// slice would only decode as zero or blank.
fn field(rec: &[u8], off: usize, len: usize) -> &[u8] {
    rec.get(off..off + len).unwrap_or(&[])
}

fn field_mut(rec: &mut [u8], off: usize, len: usize) -> &mut [u8] {
    rec.get_mut(off..off + len).unwrap_or(&mut [])
}

/// Declares a record's fields once, with their NAME, byte offset and width,
/// and derives the struct, its decoder and encoder and its `NAME: value`
/// listing from that one table, so reader, writer and `--info` cannot
/// disagree about an offset.
macro_rules! record {
    (
        $(#[$meta:meta])*
        pub struct $ty:ident {
            $( $(#[$fmeta:meta])* $f:ident : $fty:ty = $label:literal @ $off:literal , $len:literal ; )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, Default)]
        pub struct $ty {
            $( $(#[$fmeta])* pub $f: $fty, )*
        }

        impl $ty {
            /// (NAME, byte offset, width, is a number) of every field, in file order.
            #[cfg(test)]
            const LAYOUT: &'static [(&'static str, usize, usize, bool)] =
                &[ $( ($label, $off, $len, <$fty as FieldValue>::NUMBER), )* ];

            fn decode(rec: &[u8], form: NumForm) -> Self {
                $ty { $( $f: FieldValue::decode(field(rec, $off, $len), form), )* }
            }

            fn encode(&self, rec: &mut [u8], form: NumForm) -> Result<(), UdsError> {
                $( FieldValue::encode(&self.$f, field_mut(rec, $off, $len), form, $label)?; )*
                Ok(())
            }

            /// Every field as (NAME, value) in file order, NAME as in NHTSA's
            /// documentation; reals in shortest form, text without padding.
            pub fn fields(&self) -> Vec<(&'static str, String)> {
                vec![ $( ($label, FieldValue::show(&self.$f)), )* ]
            }
        }
    };
}

record! {
    /// The header record (record 0): file, test, component, occupant and
    /// injury information.
    pub struct Header {
        /// FILEVER: file version, `UDS-1992` (the record's tag).
        filever: String = "FILEVER" @ 0, 12;
        /// NCHAN: number of channels in the file (only the first is read).
        nchan: i32 = "NCHAN" @ 12, 4;
        /// FILEFORM: `Y`, `X-Y` or `MIXED`.
        fileform: String = "FILEFORM" @ 16, 10;
        /// NUMFORM: how the numbers are stored.
        numform: NumForm = "NUMFORM" @ 26, 5;
        /// DIMSYS: dimensional system, `MET`, `SI` or `ENG`.
        dimsys: String = "DIMSYS" @ 31, 3;
        /// TSTSRC: test data source, e.g. `VEHICLE DB`.
        tstsrc: String = "TSTSRC" @ 34, 15;
        /// TSTNO: test number.
        tstno: i32 = "TSTNO" @ 49, 4;
        /// TSTNAM: test name or number as text.
        tstnam: String = "TSTNAM" @ 53, 12;
        /// TITLE: test title.
        title: String = "TITLE" @ 65, 70;
        /// TSTPRF: test performer.
        tstprf: String = "TSTPRF" @ 135, 25;
        /// TSTREF: test reference number.
        tstref: String = "TSTREF" @ 160, 10;
        /// TSTCFN: test configuration code, e.g. `VTB`.
        tstcfn: String = "TSTCFN" @ 170, 3;
        /// IMPANG: impact angle.
        impang: i32 = "IMPANG" @ 173, 4;
        /// CLSSPD: closing speed.
        clsspd: f32 = "CLSSPD" @ 177, 4;
        /// CMPNO: component or vehicle number.
        cmpno: i32 = "CMPNO" @ 181, 4;
        /// CMPTYP: component type code (`VE`, `OC`, `ID`, `IR`).
        cmptyp: String = "CMPTYP" @ 185, 2;
        /// CMPDSC: component or vehicle description.
        cmpdsc: String = "CMPDSC" @ 187, 30;
        /// MAKE: vehicle make or barrier rigidity.
        make: String = "MAKE" @ 217, 15;
        /// MODEL: vehicle model or barrier shape.
        model: String = "MODEL" @ 232, 25;
        /// YEAR: vehicle model year.
        year: i32 = "YEAR" @ 257, 4;
        /// BODY: vehicle body type.
        body: String = "BODY" @ 261, 25;
        /// ENGINE: engine type code.
        engine: String = "ENGINE" @ 286, 4;
        /// CMPWGT: component or vehicle test weight.
        cmpwgt: f32 = "CMPWGT" @ 290, 4;
        /// CMPSPD: component or vehicle speed.
        cmpspd: f32 = "CMPSPD" @ 294, 4;
        /// OCCTYP: occupant type code.
        occtyp: String = "OCCTYP" @ 298, 6;
        /// OCCAGE: occupant age, years.
        occage: i32 = "OCCAGE" @ 304, 4;
        /// OCCSEX: occupant sex code.
        occsex: String = "OCCSEX" @ 308, 1;
        /// OCCWT: occupant weight.
        occwt: f32 = "OCCWT" @ 309, 4;
        /// DUMSIZ: dummy size code.
        dumsiz: String = "DUMSIZ" @ 313, 2;
        /// RESTR1: primary restraint system.
        restr1: String = "RESTR1" @ 315, 20;
        /// RESTR2: secondary restraint system.
        restr2: String = "RESTR2" @ 335, 20;
        /// HIC: head injury criterion.
        hic: f32 = "HIC" @ 355, 4;
        /// T1: HIC start time, ms.
        t1: f32 = "T1" @ 359, 4;
        /// T2: HIC stop time, ms.
        t2: f32 = "T2" @ 363, 4;
        /// HICDTUP: upper limit of T2 - T1, ms (0: none).
        hicdtup: f32 = "HICDTUP" @ 367, 4;
        /// CLIP3M: maximum 3 ms clip of the chest resultant, G's.
        clip3m: f32 = "CLIP3M" @ 371, 4;
        /// CSI: chest severity index.
        csi: f32 = "CSI" @ 375, 4;
        /// AIS: abbreviated injury scale code.
        ais: String = "AIS" @ 379, 1;
    }
}

record! {
    /// The optional `CMP-2 HDR` record: the other component and occupant of
    /// a two-component test, mirroring header bytes 181..355 from byte 12
    /// (NHTSA's `doc/UDS_File.txt`: reserved space CMP2_RESV*326 from 186).
    pub struct Cmp2 {
        /// CMPNO2: component or vehicle number.
        cmpno2: i32 = "CMPNO2" @ 12, 4;
        /// CMPTYP2: component type code.
        cmptyp2: String = "CMPTYP2" @ 16, 2;
        /// CMPDSC2: component or vehicle description.
        cmpdsc2: String = "CMPDSC2" @ 18, 30;
        /// MAKE2: vehicle make or barrier rigidity.
        make2: String = "MAKE2" @ 48, 15;
        /// MODEL2: vehicle model or barrier shape.
        model2: String = "MODEL2" @ 63, 25;
        /// YEAR2: vehicle model year.
        year2: i32 = "YEAR2" @ 88, 4;
        /// BODY2: vehicle body type.
        body2: String = "BODY2" @ 92, 25;
        /// ENGINE2: engine type code.
        engine2: String = "ENGINE2" @ 117, 4;
        /// CMPWGT2: component or vehicle test weight.
        cmpwgt2: f32 = "CMPWGT2" @ 121, 4;
        /// CMPSPD2: component or vehicle speed.
        cmpspd2: f32 = "CMPSPD2" @ 125, 4;
        /// OCCTYP2: occupant type code.
        occtyp2: String = "OCCTYP2" @ 129, 6;
        /// OCCAGE2: occupant age, years.
        occage2: i32 = "OCCAGE2" @ 135, 4;
        /// OCCSEX2: occupant sex code.
        occsex2: String = "OCCSEX2" @ 139, 1;
        /// OCCWT2: occupant weight.
        occwt2: f32 = "OCCWT2" @ 140, 4;
        /// DUMSIZ2: dummy size code.
        dumsiz2: String = "DUMSIZ2" @ 144, 2;
        /// RESTR12: primary restraint system.
        restr12: String = "RESTR12" @ 146, 20;
        /// RESTR22: secondary restraint system.
        restr22: String = "RESTR22" @ 166, 20;
    }
}

record! {
    /// The `CURVE HDR` record of the first channel: what was measured, the
    /// point range NFP..NLP, the interval DEL and the filtering.
    pub struct Curve {
        /// ICHAN: channel index within the file.
        ichan: i32 = "ICHAN" @ 12, 4;
        /// CHANFORM: `Y` (uniform step DEL) or `X-Y` (X data records follow).
        chanform: String = "CHANFORM" @ 16, 10;
        /// CURNO: curve number.
        curno: i32 = "CURNO" @ 26, 4;
        /// CURNAM: curve name or number as text.
        curnam: String = "CURNAM" @ 30, 12;
        /// SENATT: sensor attachment, e.g. `HEAD CG`.
        senatt: String = "SENATT" @ 42, 30;
        /// SENLOC: occupant sensor location code.
        senloc: String = "SENLOC" @ 72, 2;
        /// SENNUM: sensor type number.
        sennum: i32 = "SENNUM" @ 74, 4;
        /// BANDNO: chest band number.
        bandno: i32 = "BANDNO" @ 78, 4;
        /// GAGNO: chest gauge number.
        gagno: i32 = "GAGNO" @ 82, 4;
        /// AXIS: axis code, e.g. `XG` (X global), `YL`, `RS` (resultant).
        axis: String = "AXIS" @ 86, 2;
        /// YTYP: Y data type, e.g. `ACCELERATION`.
        ytyp: String = "YTYP" @ 88, 20;
        /// YUNITS: Y data units, e.g. `G'S`, `RADIANS/SEC**2`.
        yunits: String = "YUNITS" @ 108, 20;
        /// XTYP: X data type, e.g. `TIME`.
        xtyp: String = "XTYP" @ 128, 20;
        /// XUNITS: X data units, e.g. `SECONDS`.
        xunits: String = "XUNITS" @ 148, 20;
        /// STATUS: data status, e.g. `AS MEASURED`.
        status: String = "STATUS" @ 168, 20;
        /// CURTYP: curve type, e.g. `TIME SERIES`.
        curtyp: String = "CURTYP" @ 188, 20;
        /// CURDSC: curve description.
        curdsc: String = "CURDSC" @ 208, 70;
        /// NFP: index of the first point (index 0 is x = 0; negative for
        /// pre-trigger data).
        nfp: i32 = "NFP" @ 278, 4;
        /// NLP: index of the last point.
        nlp: i32 = "NLP" @ 282, 4;
        /// DEL: step between points, in XUNITS (seconds for time).
        del: f32 = "DEL" @ 286, 4;
        /// INIVEL: initial velocity along the measured axis.
        inivel: f32 = "INIVEL" @ 290, 4;
        /// PREF: prefilter cutoff frequency as delivered, Hz.
        pref: f32 = "PREF" @ 294, 4;
        /// FCUT: cutoff frequency of the last filter applied, Hz.
        fcut: f32 = "FCUT" @ 298, 4;
        /// FCOR: corner frequency of the last filter applied, Hz.
        fcor: f32 = "FCOR" @ 302, 4;
        /// FSTP: stop frequency of the last filter applied, Hz.
        fstp: f32 = "FSTP" @ 306, 4;
        /// SCLFAC: scaling factor, 1.0 for unscaled data (not applied here).
        sclfac: f32 = "SCLFAC" @ 310, 4;
        /// ID1: integer for special purposes.
        id1: i32 = "ID1" @ 314, 4;
        /// ID2: integer for special purposes.
        id2: i32 = "ID2" @ 318, 4;
        /// ID3: integer for special purposes.
        id3: i32 = "ID3" @ 322, 4;
        /// ID4: integer for special purposes.
        id4: i32 = "ID4" @ 326, 4;
        /// ID5: integer for special purposes.
        id5: i32 = "ID5" @ 330, 4;
        /// RD1: real for special purposes.
        rd1: f32 = "RD1" @ 334, 4;
        /// RD2: real for special purposes.
        rd2: f32 = "RD2" @ 338, 4;
        /// RD3: real for special purposes.
        rd3: f32 = "RD3" @ 342, 4;
        /// RD4: real for special purposes.
        rd4: f32 = "RD4" @ 346, 4;
        /// RD5: real for special purposes.
        rd5: f32 = "RD5" @ 350, 4;
        /// CD1: text for special purposes.
        cd1: String = "CD1" @ 354, 20;
        /// CD2: text for special purposes.
        cd2: String = "CD2" @ 374, 70;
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
        let (m, e) = self.del_decimal(name)?;
        Ok(decimal(i128::from(m), e))
    }

    /// DEL as an integer mantissa and a power of ten, read from its
    /// shortest `f32` form.
    fn del_decimal(&self, name: &str) -> Result<(i64, i32), UdsError> {
        let del = self.curve.del;
        let bad = || UdsError::BadField {
            name: name.to_string(),
            record: self.curve_record(),
            offset: self.curve_record() * RECORD_LEN + DEL_OFFSET,
            field: "DEL",
            expected: "a positive sample interval",
            found: FieldValue::show(&del),
        };
        if !(del.is_finite() && del > 0.0) {
            return Err(bad());
        }
        // ryu writes `0.0001`, `2.5e-5` or `10.0`: digits, an optional
        // point, an optional exponent.
        let mut buf = ryu::Buffer::new();
        let s = buf.format_finite(del);
        let (digits, exp) = match s.split_once('e') {
            Some((d, e)) => (d, e.parse::<i32>().map_err(|_| bad())?),
            None => (s, 0),
        };
        let (int, frac) = digits.split_once('.').unwrap_or((digits, ""));
        let mantissa = format!("{int}{frac}").parse::<i64>().map_err(|_| bad())?;
        let frac_len = i32::try_from(frac.len()).map_err(|_| bad())?;
        Ok((mantissa, exp - frac_len))
    }

    /// The time of every point, (NFP + k) * DEL seconds for k = 0, 1, ...
    /// (index 0 is t = 0, so pre-trigger points have negative times), with
    /// DEL read as in [`UdsFile::sample_interval`] and each product formed
    /// exactly in decimal and rounded once, so 3 * 0.0001 is 0.0003, not
    /// 0.00030000000000000003.
    pub fn times(&self, name: &str) -> Result<Vec<f64>, UdsError> {
        let (m, e) = self.del_decimal(name)?;
        let nfp = i128::from(self.curve.nfp);
        Ok((0..self.y.len())
            .map(|k| decimal((nfp + k as i128) * i128::from(m), e))
            .collect())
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

/// The `f64` nearest m * 10^e, rounded once (the standard library's parse
/// is correctly rounded).
fn decimal(m: i128, e: i32) -> f64 {
    format!("{m}e{e}").parse().unwrap_or(f64::NAN)
}

/// Whether `bytes` open with the `UDS-1992` tag (to tell a UDS file from an
/// ASCII one).
pub fn is_uds(bytes: &[u8]) -> bool {
    bytes.get(..TAG_LEN).is_some_and(|t| chars(t) == TAG_HEADER)
}

/// Record `k` of the file, or `None` past the end.
fn record(bytes: &[u8], k: usize) -> Option<&[u8]> {
    bytes.get(k * RECORD_LEN..(k + 1) * RECORD_LEN)
}

/// The tag of a record, for comparing and for messages (non-printable
/// bytes escaped).
fn tag_of(rec: &[u8]) -> String {
    let t = chars(rec.get(..TAG_LEN).unwrap_or(rec));
    t.chars().flat_map(char::escape_default).collect()
}

/// Reads a UDS-1992 file from its bytes; `name` is used in messages.
///
/// Reads the header, the optional CMP-2 record, the first channel's curve
/// header and its Y (and, for an X-Y channel, X) data, in any of the three
/// number forms. Errors, in the order checked: a wrong first tag, a length
/// that is not whole records, an unknown NUMFORM, NCHAN < 1, a missing or
/// mistagged curve header, a CHANFORM other than `Y` or `X-Y`, NLP < NFP,
/// a record count that does not match (exactly, for NCHAN = 1; at least,
/// followed by the next `CURVE HDR`, for NCHAN > 1), a mistagged data
/// record and a data value that is infinite or NaN.
pub fn read_uds(bytes: &[u8], name: &str) -> Result<UdsFile, UdsError> {
    let err_name = || name.to_string();
    let wrong_tag = |record: usize, expected: &'static str, rec: &[u8]| UdsError::WrongTag {
        name: err_name(),
        record,
        expected,
        found: tag_of(rec),
    };

    // A file that does not open with the tag is not a UDS file at all,
    // whatever its length; say so before anything about records.
    let tag0 = bytes.get(..TAG_LEN.min(bytes.len())).unwrap_or(&[]);
    let not_uds = if bytes.len() >= TAG_LEN {
        !is_uds(bytes)
    } else {
        !format!("{TAG_HEADER:<12}").as_bytes().starts_with(tag0)
    };
    if not_uds {
        return Err(wrong_tag(0, "`UDS-1992`", tag0));
    }
    if bytes.len() % RECORD_LEN != 0 || bytes.is_empty() {
        return Err(UdsError::Truncated {
            name: err_name(),
            len: bytes.len(),
            record: bytes.len() / RECORD_LEN,
        });
    }
    let nrec = bytes.len() / RECORD_LEN;
    let head = record(bytes, 0).unwrap_or(&[]);

    let form_text = chars(field(head, NUMFORM_OFFSET, 5));
    let form = NumForm::from_name(&form_text).ok_or_else(|| UdsError::UnknownNumForm {
        name: err_name(),
        found: FieldValue::show(&form_text),
    })?;
    let header = Header::decode(head, form);
    if header.nchan < 1 {
        return Err(UdsError::BadField {
            name: err_name(),
            record: 0,
            offset: NCHAN_OFFSET,
            field: "NCHAN",
            expected: "at least 1 channel",
            found: header.nchan.to_string(),
        });
    }

    // Record 1 is the CMP-2 record or the curve header.
    let missing = |record: usize, what: &'static str| UdsError::MissingRecord {
        name: err_name(),
        record,
        what,
    };
    let rec1 = record(bytes, 1).ok_or_else(|| missing(1, "curve header"))?;
    let (cmp2, curve_at) = match tag_of(rec1).as_str() {
        TAG_CMP2 => (Some(Cmp2::decode(rec1, form)), 2),
        TAG_CURVE => (None, 1),
        _ => return Err(wrong_tag(1, "`CURVE HDR` or `CMP-2 HDR`", rec1)),
    };
    let crec = record(bytes, curve_at).ok_or_else(|| missing(curve_at, "curve header"))?;
    if tag_of(crec) != TAG_CURVE {
        return Err(wrong_tag(curve_at, "`CURVE HDR`", crec));
    }
    let curve = Curve::decode(crec, form);
    let xy = match curve.chanform.as_str() {
        "Y" => false,
        "X-Y" => true,
        _ => {
            return Err(UdsError::BadField {
                name: err_name(),
                record: curve_at,
                offset: curve_at * RECORD_LEN + 16,
                field: "CHANFORM",
                expected: "`Y` or `X-Y`",
                found: format!("`{}`", FieldValue::show(&curve.chanform)),
            })
        }
    };
    if curve.nlp < curve.nfp {
        return Err(UdsError::PointRange {
            name: err_name(),
            record: curve_at,
            nfp: curve.nfp,
            nlp: curve.nlp,
        });
    }

    // The record count, checked against the file before anything is
    // allocated (a damaged NLP could call for billions of points). In i64:
    // NLP - NFP can exceed i32.
    let span = i64::from(curve.nlp) - i64::from(curve.nfp);
    let npoints = span + 1;
    let per_axis = span / VALUES_PER_RECORD as i64 + 1;
    let axes = if xy { 2 } else { 1 };
    let first_data = curve_at + 1;
    let expected = first_data as i64 + axes * per_axis;
    let at_least = header.nchan > 1;
    let count_ok = if at_least {
        expected < nrec as i64
    } else {
        expected == nrec as i64
    };
    if !count_ok {
        let layout = format!(
            "header, {}curve header, {per_axis} Y DATA{} for NFP {} .. NLP {}{}",
            if cmp2.is_some() { "CMP-2, " } else { "" },
            if xy {
                format!(" and {per_axis} X DATA")
            } else {
                String::new()
            },
            curve.nfp,
            curve.nlp,
            if at_least {
                ", then channel 2's curve header"
            } else {
                ""
            },
        );
        return Err(UdsError::RecordCount {
            name: err_name(),
            // Bounded by nrec (or one more) when count_ok fails the
            // "at least" way, otherwise possibly huge: saturate.
            expected: usize::try_from(expected + i64::from(at_least)).unwrap_or(usize::MAX),
            at_least,
            found: nrec,
            layout,
        });
    }
    // Now every count below is bounded by the file's length.
    let per_axis = per_axis as usize;
    let npoints = npoints as usize;
    if at_least {
        let next = first_data + axes as usize * per_axis;
        let rec = record(bytes, next).unwrap_or(&[]);
        if tag_of(rec) != TAG_CURVE {
            return Err(wrong_tag(next, "`CURVE HDR` (channel 2)", rec));
        }
    }

    let read_axis = |first: usize, tag: &'static str, axis: &'static str| {
        let mut v = Vec::with_capacity(npoints);
        for k in 0..per_axis {
            let r = first + k;
            let rec = record(bytes, r).unwrap_or(&[]);
            if tag_of(rec) != tag {
                let expected = if axis == "Y" { "`Y DATA`" } else { "`X DATA`" };
                return Err(wrong_tag(r, expected, rec));
            }
            let n = (npoints - k * VALUES_PER_RECORD).min(VALUES_PER_RECORD);
            for j in 0..n {
                let off = TAG_LEN + 4 * j;
                let val = form.decode_real(word(field(rec, off, 4)));
                if !val.is_finite() {
                    return Err(UdsError::NonFinite {
                        name: err_name(),
                        record: r,
                        offset: r * RECORD_LEN + off,
                        axis,
                        index: i64::from(curve.nfp) + (k * VALUES_PER_RECORD + j) as i64,
                        found: val,
                    });
                }
                v.push(f64::from(val));
            }
        }
        Ok(v)
    };
    let y = read_axis(first_data, TAG_Y, "Y")?;
    let x = if xy {
        Some(read_axis(first_data + per_axis, TAG_X, "X")?)
    } else {
        None
    };
    Ok(UdsFile {
        header,
        cmp2,
        curve,
        y,
        x,
    })
}

/// Builds the bytes of a UDS-1992 file holding `file` in the number form
/// `file.header.numform`, for tests: the three forms of the same values must
/// read back identical. The records follow the layout doc; the CMP-2 record
/// is written when present, X data records for an X-Y channel, and the last
/// data record is padded with zeros. Data values are rounded to single
/// precision. Errors: a value with no form in the file (infinite or NaN, or
/// outside VAX F-floating's range), text too long for its field or beyond
/// Latin-1, a point count that is not NLP - NFP + 1, X data that does not
/// match CHANFORM.
#[doc(hidden)]
pub fn write_uds(file: &UdsFile) -> Result<Vec<u8>, UdsError> {
    let form = file.header.numform;
    let c = &file.curve;
    let unwritable = |field, reason: String| UdsError::Unwritable { field, reason };
    let npoints = i64::from(c.nlp) - i64::from(c.nfp) + 1;
    if npoints < 1 || npoints != file.y.len() as i64 {
        return Err(unwritable(
            "Y DATA",
            format!("{} values for NFP {} .. NLP {}", file.y.len(), c.nfp, c.nlp),
        ));
    }
    if file.x.is_some() != file.is_xy() {
        return Err(unwritable(
            "X DATA",
            format!(
                "CHANFORM is `{}` but X data is {}",
                c.chanform,
                if file.x.is_some() { "given" } else { "missing" }
            ),
        ));
    }
    if file.x.as_ref().is_some_and(|x| x.len() != file.y.len()) {
        return Err(unwritable("X DATA", "X and Y lengths differ".to_string()));
    }

    let mut out = Vec::new();
    let mut rec = [b' '; RECORD_LEN];
    file.header.encode(&mut rec, form)?;
    out.extend_from_slice(&rec);
    if let Some(cmp2) = &file.cmp2 {
        let mut rec = [b' '; RECORD_LEN];
        put(&mut rec, TAG_CMP2.as_bytes());
        cmp2.encode(&mut rec, form)?;
        out.extend_from_slice(&rec);
    }
    let mut rec = [b' '; RECORD_LEN];
    put(&mut rec, TAG_CURVE.as_bytes());
    c.encode(&mut rec, form)?;
    out.extend_from_slice(&rec);

    let mut axes = vec![(TAG_Y, "Y DATA", &file.y)];
    if let Some(x) = &file.x {
        axes.push((TAG_X, "X DATA", x));
    }
    for (tag, field, values) in axes {
        for chunk in values.chunks(VALUES_PER_RECORD) {
            let mut rec = [0u8; RECORD_LEN];
            rec[..TAG_LEN].fill(b' ');
            put(&mut rec, tag.as_bytes());
            for (j, &v) in chunk.iter().enumerate() {
                let b = form
                    .encode_real(v as f32)
                    .map_err(|reason| unwritable(field, reason))?;
                put(field_mut(&mut rec, TAG_LEN + 4 * j, 4), &b);
            }
            out.extend_from_slice(&rec);
        }
    }
    Ok(out)
}

/// Writes the values one per line, each in the shortest form that reads
/// back to the identical `f64` (NHTSA's UDSConv layout: no header).
pub fn write_values(mut w: impl Write, values: &[f64]) -> io::Result<()> {
    let mut buf = ryu::Buffer::new();
    for &v in values {
        w.write_all(buf.format(v).as_bytes())?;
        w.write_all(b"\n")?;
    }
    Ok(())
}

/// Writes a two-column CSV, a header row `{label},value`, then one
/// `x,y` row per point in shortest round-trip form.
pub fn write_columns(mut w: impl Write, x: &Abscissa, y: &[f64]) -> io::Result<()> {
    writeln!(w, "{},value", x.label)?;
    let (mut bx, mut by) = (ryu::Buffer::new(), ryu::Buffer::new());
    for (&a, &b) in x.values.iter().zip(y) {
        w.write_all(bx.format(a).as_bytes())?;
        w.write_all(b",")?;
        w.write_all(by.format(b).as_bytes())?;
        w.write_all(b"\n")?;
    }
    Ok(())
}

/// Writes every field of the file as a `NAME: value` line, in file order
/// (see [`UdsFile::fields`]).
pub fn write_info(mut w: impl Write, file: &UdsFile) -> io::Result<()> {
    for (name, value) in file.fields() {
        writeln!(w, "{name}: {value}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Byte offset of NLP in the curve header.
    const NLP_OFFSET: usize = 282;

    /// The file written by NHTSA's own library (see testdata/uds/README.md).
    const REAL: &[u8] = include_bytes!("../../../testdata/uds/nap_IEEE.uds");

    /// The README's 3.14159265, a Fortran REAL constant (it rounds to the
    /// f32 nearest pi, but the test mirrors the README's text).
    #[allow(clippy::approx_constant, clippy::excessive_precision)]
    const README_PI: f32 = 3.141_592_65;

    /// Y(i) as the data README gives it, evaluated in single precision as
    /// the Fortran writer did.
    fn documented_y(i: i32) -> f32 {
        if i < 0 {
            // Fortran MOD keeps the sign of i, as Rust's % does.
            0.01f32 * (i % 7) as f32
        } else {
            let i = i as f32;
            80.0f32 * (README_PI * i / 1000.0).sin() + 0.5f32 * (0.37f32 * i).sin()
        }
    }

    /// A small file of the documented kind, with a CMP-2 record optional.
    fn sample(form: NumForm, n: usize, cmp2: bool) -> UdsFile {
        let nfp = -7;
        UdsFile {
            header: Header {
                filever: "UDS-1992".into(),
                nchan: 1,
                fileform: "Y".into(),
                numform: form,
                dimsys: "MET".into(),
                tstno: 4242,
                title: "TEST".into(),
                hic: 123.5,
                ..Header::default()
            },
            cmp2: cmp2.then(|| Cmp2 {
                cmpno2: 2,
                make2: "CHEVROLET".into(),
                cmpwgt2: 1500.25,
                restr22: "KNEE RESTRAINT".into(),
                ..Cmp2::default()
            }),
            curve: Curve {
                ichan: 1,
                chanform: "Y".into(),
                yunits: "G'S".into(),
                xunits: "SECONDS".into(),
                nfp,
                nlp: nfp + n as i32 - 1,
                del: 1e-4,
                pref: 4000.0,
                fcut: -1000.0,
                sclfac: 1.0,
                ..Curve::default()
            },
            y: (0..n)
                .map(|k| f64::from(documented_y(nfp + k as i32)))
                .collect(),
            x: None,
        }
    }

    fn layout_is_contiguous(layout: &[(&str, usize, usize, bool)], start: usize, end: usize) {
        let mut at = start;
        for &(name, off, len, number) in layout {
            assert_eq!(off, at, "{name} starts at {off}, expected {at}");
            if number {
                assert_eq!(len, 4, "{name}");
            }
            at = off + len;
        }
        assert_eq!(at, end);
    }

    #[test]
    fn uds_layouts_match_the_doc_totals() {
        // Layout doc: header fields end at reserved@380, the curve header's
        // at reserved@444, CMP-2's at reserved@186; all within 512.
        layout_is_contiguous(Header::LAYOUT, 0, 380);
        layout_is_contiguous(Cmp2::LAYOUT, 12, 186);
        layout_is_contiguous(Curve::LAYOUT, 12, 444);
        assert_eq!(TAG_LEN + 4 * VALUES_PER_RECORD, 512);
    }

    #[test]
    fn uds_vax_decodes_the_documented_example() {
        // Layout doc: 100.0 is stored C8 43 00 00.
        assert_eq!(vax_to_f32([0xC8, 0x43, 0, 0]), 100.0);
        assert_eq!(f32_to_vax(100.0), Ok([0xC8, 0x43, 0, 0]));
        assert_eq!(vax_to_f32([0xC8, 0xC3, 0, 0]), -100.0);
    }

    #[test]
    fn uds_vax_exponent_zero_is_zero_even_reserved_operand() {
        assert_eq!(vax_to_f32([0, 0, 0, 0]), 0.0);
        // Sign set, exponent 0: the reserved operand.
        assert_eq!(vax_to_f32([0x00, 0x80, 0, 0]), 0.0);
        assert_eq!(vax_to_f32([0x12, 0x00, 0x34, 0x56]), 0.0);
    }

    #[test]
    fn uds_vax_top_exponent_is_finite() {
        // Exponent 255, fraction 0: 0.5 * 2^127 = 2^126, which an IEEE
        // reading of the bits would take for infinity.
        let v = vax_to_f32([0x80, 0x7f, 0, 0]);
        assert_eq!(v, 2f32.powi(126));
        assert_eq!(f32_to_vax(v), Ok([0x80, 0x7f, 0, 0]));
        assert!(f32_to_vax(f32::MAX).is_err());
        assert!(f32_to_vax(f32::NAN).is_err());
        assert!(f32_to_vax(f32::from_bits(1)).is_err());
    }

    #[test]
    fn uds_reads_the_nhtsa_file() {
        let f = read_uds(REAL, "nap_IEEE.uds").unwrap();
        let h = &f.header;
        assert_eq!(h.filever, "UDS-1992");
        assert_eq!(h.nchan, 1);
        assert_eq!(h.fileform, "Y");
        assert_eq!(h.numform, NumForm::Ieee);
        assert_eq!(h.dimsys, "MET");
        assert_eq!(h.tstsrc, "NAP TEST");
        assert_eq!(h.tstno, 4242);
        assert_eq!(h.title, "NINE ACCELEROMETER REFERENCE SIGNAL");
        assert!(f.cmp2.is_none());
        let c = &f.curve;
        assert_eq!(
            (
                c.curno,
                c.curnam.as_str(),
                c.senatt.as_str(),
                c.axis.as_str()
            ),
            (7, "HEAD X", "HEAD CG", "XG")
        );
        assert_eq!(
            (c.ytyp.as_str(), c.yunits.as_str(), c.xtyp.as_str()),
            ("ACCELERATION", "G'S", "TIME")
        );
        assert_eq!(
            (c.xunits.as_str(), c.curtyp.as_str(), c.chanform.as_str()),
            ("SECONDS", "TIME SERIES", "Y")
        );
        assert_eq!((c.nfp, c.nlp), (-100, 1899));
        assert_eq!(c.del, 1e-4f32);
        assert_eq!(
            (c.pref, c.fcut, c.fcor, c.fstp),
            (4000.0, 1000.0, 1000.0, 2500.0)
        );
        assert_eq!(c.sclfac, 1.0);
        assert_eq!(f.y.len(), 2000);
        for (k, &y) in f.y.iter().enumerate() {
            let want = documented_y(-100 + k as i32);
            // Same formula, same precision: equal to within one f32 ulp
            // (the Fortran and Rust sinf may differ in the last bit).
            let ulp = f64::from(want.abs().max(1e-30)) * f64::from(f32::EPSILON);
            assert!(
                (y - f64::from(want)).abs() <= ulp,
                "Y({}) = {y}, documented {want}",
                k as i32 - 100
            );
        }
        assert_eq!(f.sample_interval("n").unwrap(), 0.0001);
        let t = f.times("n").unwrap();
        assert_eq!(
            (t[0], t[1], t[100], t[103], t[1999]),
            (-0.01, -0.0099, 0.0, 0.0003, 0.1899)
        );
    }

    #[test]
    fn uds_three_forms_read_back_identical() {
        for cmp2 in [false, true] {
            let files: Vec<UdsFile> = NumForm::ALL
                .iter()
                .map(|&form| {
                    let bytes = write_uds(&sample(form, 300, cmp2)).unwrap();
                    assert_eq!(bytes.len(), RECORD_LEN * (2 + usize::from(cmp2) + 3));
                    read_uds(&bytes, form.name()).unwrap()
                })
                .collect();
            for f in &files {
                assert_eq!(f, &sample(f.header.numform, 300, cmp2));
            }
        }
    }

    #[test]
    fn uds_writer_reproduces_the_nhtsa_file_byte_for_byte() {
        // The writer's layout agrees with the real writer's, padding aside:
        // the real file pads character fields with blanks and unused
        // numbers with zeros, as ours does.
        let f = read_uds(REAL, "nap_IEEE.uds").unwrap();
        assert_eq!(write_uds(&f).unwrap(), REAL);
    }

    #[test]
    fn uds_xy_channel_round_trips() {
        let mut f = sample(NumForm::Sun, 130, false);
        f.curve.chanform = "X-Y".into();
        f.x = Some((0..130).map(|k| k as f64 * 0.5).collect());
        let bytes = write_uds(&f).unwrap();
        assert_eq!(bytes.len(), RECORD_LEN * (2 + 2 + 2));
        let back = read_uds(&bytes, "xy").unwrap();
        assert_eq!(back, f);
        assert_eq!(back.abscissa("xy").unwrap().label, "x");
    }

    fn err(bytes: &[u8]) -> UdsError {
        read_uds(bytes, "f.uds").unwrap_err()
    }

    #[test]
    fn uds_truncated_file_is_an_error() {
        let e = err(&REAL[..9000]);
        assert_eq!(
            e,
            UdsError::Truncated {
                name: "f.uds".into(),
                len: 9000,
                record: 17
            }
        );
        assert_eq!(
            e.to_string(),
            "f.uds: truncated: the file is 9000 bytes, which ends inside record 17 (byte 8704); \
             a UDS-1992 file is whole 512-byte records"
        );
        assert!(matches!(err(&[]), UdsError::Truncated { len: 0, .. }));
        assert!(matches!(err(b"UDS-19"), UdsError::Truncated { len: 6, .. }));
        assert!(matches!(
            err(&REAL[..512]),
            UdsError::MissingRecord { record: 1, .. }
        ));
        // Whole records, but fewer than NFP..NLP needs.
        let e = err(&REAL[..RECORD_LEN * 17]);
        assert_eq!(
            e.to_string(),
            "f.uds: expected 18 records of 512 bytes (header, curve header, 16 Y DATA for \
             NFP -100 .. NLP 1899), found 17"
        );
    }

    #[test]
    fn uds_wrong_tag_is_an_error() {
        let mut b = REAL.to_vec();
        b[..8].copy_from_slice(b"UDS-1991");
        assert_eq!(
            err(&b).to_string(),
            "f.uds: record 0 (byte 0): expected tag `UDS-1992`, found `UDS-1991`"
        );
        assert!(matches!(
            err(b"hello"),
            UdsError::WrongTag { record: 0, .. }
        ));
        let mut b = REAL.to_vec();
        b[RECORD_LEN * 5..RECORD_LEN * 5 + 6].copy_from_slice(b"X DATA");
        assert_eq!(
            err(&b).to_string(),
            "f.uds: record 5 (byte 2560): expected tag `Y DATA`, found `X DATA`"
        );
        let mut b = REAL.to_vec();
        b[RECORD_LEN] = b'\n';
        assert_eq!(
            err(&b).to_string(),
            "f.uds: record 1 (byte 512): expected tag `CURVE HDR` or `CMP-2 HDR`, found `\\nURVE HDR`"
        );
    }

    #[test]
    fn uds_unknown_numform_is_an_error() {
        let mut b = REAL.to_vec();
        b[26..31].copy_from_slice(b"CRAY ");
        assert_eq!(
            err(&b).to_string(),
            "f.uds: byte 26: NUMFORM: expected `VAX`, `IEEE` or `SUN`, found `CRAY`"
        );
    }

    #[test]
    fn uds_nlp_before_nfp_is_an_error() {
        let mut b = REAL.to_vec();
        b[RECORD_LEN + NLP_OFFSET..][..4].copy_from_slice(&(-101i32).to_le_bytes());
        assert_eq!(
            err(&b).to_string(),
            "f.uds: record 1 (byte 790): expected NLP >= NFP, found NFP -100, NLP -101"
        );
    }

    #[test]
    fn uds_record_count_mismatch_is_an_error() {
        let mut b = REAL.to_vec();
        b.extend_from_slice(&REAL[RECORD_LEN * 17..]);
        assert!(matches!(
            err(&b),
            UdsError::RecordCount {
                expected: 18,
                found: 19,
                at_least: false,
                ..
            }
        ));
        // A damaged NLP calling for billions of points: an error, without
        // trying to allocate them.
        let mut b = REAL.to_vec();
        b[RECORD_LEN + NLP_OFFSET..][..4].copy_from_slice(&i32::MAX.to_le_bytes());
        assert!(matches!(err(&b), UdsError::RecordCount { found: 18, .. }));
        // NCHAN 2 but nothing after channel 1.
        let mut b = REAL.to_vec();
        b[12..16].copy_from_slice(&2i32.to_le_bytes());
        assert!(matches!(
            err(&b),
            UdsError::RecordCount {
                expected: 19,
                at_least: true,
                ..
            }
        ));
    }

    #[test]
    fn uds_second_channel_is_skipped() {
        let mut b = REAL.to_vec();
        b[12..16].copy_from_slice(&2i32.to_le_bytes());
        b.extend_from_slice(&REAL[RECORD_LEN..]);
        let f = read_uds(&b, "two").unwrap();
        assert_eq!(f.y.len(), 2000);
        assert!(f.summary().contains("NCHAN=2: only channel 1 is read"));
    }

    #[test]
    fn uds_bad_fields_are_errors() {
        let mut b = REAL.to_vec();
        b[12..16].copy_from_slice(&0i32.to_le_bytes());
        assert_eq!(
            err(&b).to_string(),
            "f.uds: record 0 (byte 12): NCHAN: expected at least 1 channel, found 0"
        );
        let mut b = REAL.to_vec();
        b[RECORD_LEN + 16] = b'Z';
        assert!(matches!(
            err(&b),
            UdsError::BadField {
                field: "CHANFORM",
                ..
            }
        ));
        let mut b = REAL.to_vec();
        b[RECORD_LEN * 3 + 12 + 8..][..4].copy_from_slice(&f32::NAN.to_le_bytes());
        assert_eq!(
            err(&b).to_string(),
            "f.uds: record 3 (byte 1556): Y(27): expected a finite number, found NaN"
        );
        let mut f = read_uds(REAL, "f.uds").unwrap();
        f.curve.del = 0.0;
        assert_eq!(
            f.times("f.uds").unwrap_err().to_string(),
            "f.uds: record 1 (byte 798): DEL: expected a positive sample interval, found 0.0"
        );
    }

    #[test]
    fn uds_truncation_at_every_length_is_an_error_not_a_panic() {
        for len in 0..REAL.len() {
            assert!(read_uds(&REAL[..len], "cut").is_err(), "length {len}");
        }
    }

    #[test]
    fn uds_writer_refuses_what_it_cannot_write() {
        let mut f = sample(NumForm::Vax, 3, false);
        f.y[1] = 1e39;
        assert!(matches!(
            write_uds(&f),
            Err(UdsError::Unwritable {
                field: "Y DATA",
                ..
            })
        ));
        let mut f = sample(NumForm::Ieee, 3, false);
        f.curve.curnam = "MUCH TOO LONG A NAME".into();
        assert!(matches!(
            write_uds(&f),
            Err(UdsError::Unwritable {
                field: "CURNAM",
                ..
            })
        ));
        let mut f = sample(NumForm::Ieee, 3, false);
        f.y.pop();
        assert!(write_uds(&f).is_err());
    }

    /// f32 values VAX F-floating can hold, with their signs.
    fn vax_range() -> impl Strategy<Value = f32> {
        prop_oneof![
            Just(0.0f32),
            (any::<bool>(), -128i32..127, 0u32..(1 << 23)).prop_map(|(neg, e, frac)| {
                let m = 1.0 + frac as f64 / (1u64 << 23) as f64;
                let v = (m * 2f64.powi(e)) as f32;
                if neg {
                    -v
                } else {
                    v
                }
            }),
        ]
    }

    proptest! {
        #[test]
        fn uds_vax_round_trips(v in vax_range()) {
            let b = f32_to_vax(v).unwrap();
            prop_assert_eq!(vax_to_f32(b).to_bits(), v.to_bits());
        }

        #[test]
        fn uds_vax_any_bits_follow_the_doc_rule(b in any::<[u8; 4]>()) {
            let v = vax_to_f32(b);
            prop_assert!(v.is_finite());
            let swapped = f32::from_le_bytes([b[2], b[3], b[0], b[1]]);
            let exp = (swapped.to_bits() >> 23) & 0xff;
            if (1..=254).contains(&exp) {
                // The layout doc's rule: swap the halves, read IEEE, divide
                // by 4 (one correctly rounded division, as our f64 route).
                prop_assert_eq!(v.to_bits(), (swapped / 4.0).to_bits());
            }
            if exp >= 3 {
                // Normal in f32 too: the encoding comes back bit for bit.
                prop_assert_eq!(f32_to_vax(v).unwrap(), b);
            }
        }

        #[test]
        fn uds_forms_agree_on_random_values(
            ys in proptest::collection::vec(vax_range(), 1..400),
            nfp in -1000i32..1000,
        ) {
            let mut f = sample(NumForm::Ieee, 1, false);
            f.curve.nfp = nfp;
            f.curve.nlp = nfp + ys.len() as i32 - 1;
            f.y = ys.iter().map(|&v| f64::from(v)).collect();
            for form in NumForm::ALL {
                f.header.numform = form;
                let back = read_uds(&write_uds(&f).unwrap(), "p").unwrap();
                prop_assert_eq!(&back, &f);
            }
        }

        #[test]
        fn uds_random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
            // Random bytes almost never carry the tag: a clean error.
            prop_assert!(read_uds(&bytes, "r").is_err() || is_uds(&bytes));
            let mut with_tag = b"UDS-1992    ".to_vec();
            with_tag.extend_from_slice(&bytes);
            with_tag.resize(with_tag.len().div_ceil(RECORD_LEN).max(2) * RECORD_LEN, 0);
            match read_uds(&with_tag, "r") {
                Ok(f) => prop_assert!(write_info(io::sink(), &f).is_ok()),
                Err(e) => prop_assert!(e.to_string().starts_with("r: ")),
            }
        }

        #[test]
        fn uds_mutated_files_never_panic(
            form in prop_oneof![Just(NumForm::Vax), Just(NumForm::Ieee), Just(NumForm::Sun)],
            cmp2 in any::<bool>(),
            edits in proptest::collection::vec((0usize..4 * RECORD_LEN, any::<u8>()), 1..16),
            nlp in proptest::option::of(any::<i32>()),
            cut in proptest::option::of(0usize..5 * RECORD_LEN),
        ) {
            let f = sample(form, 250, cmp2);
            let mut b = write_uds(&f).unwrap();
            for (at, v) in edits {
                if let Some(x) = b.get_mut(at) {
                    *x = v;
                }
            }
            if let Some(nlp) = nlp {
                let at = (1 + usize::from(cmp2)) * RECORD_LEN + NLP_OFFSET;
                b[at..at + 4].copy_from_slice(&form.encode_int(nlp));
            }
            if let Some(cut) = cut {
                b.truncate(cut);
            }
            match read_uds(&b, "m") {
                Ok(f) => {
                    let n = i64::from(f.curve.nlp) - i64::from(f.curve.nfp) + 1;
                    prop_assert_eq!(f.y.len() as i64, n);
                    match f.times("m") {
                        Ok(t) => prop_assert_eq!(t.len(), f.y.len()),
                        Err(e) => prop_assert!(e.to_string().starts_with("m: ")),
                    }
                    prop_assert!(f.summary().contains("NFP="));
                }
                // Every message names the file and renders without panicking.
                Err(e) => prop_assert!(e.to_string().starts_with("m: ")),
            }
        }
    }
}
