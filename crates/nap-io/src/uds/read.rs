//! Reading a UDS-1992 file: [`read_uds`] from its bytes, strict about every
//! record; [`read_uds_from`] from a stream of unknown length, reading no
//! more than the header announces; [`UdsStream`] the Y data of a file on
//! disk record by record (a channel of nap9 or expfile, memory flat in its
//! length).

use std::io::Read;

use super::layout::{chars, field, word, Cmp2, Curve, FieldValue, Header};
use super::numform::NumForm;
use super::{
    UdsError, UdsFile, NCHAN_OFFSET, NUMFORM_OFFSET, RECORD_LEN, TAG_CMP2, TAG_CURVE, TAG_HEADER,
    TAG_LEN, TAG_X, TAG_Y, VALUES_PER_RECORD,
};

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

/// What the header records say of a file's layout: everything
/// [`read_uds`] checks before the data, so that a stream can be checked
/// record by record against it.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    pub(crate) form: NumForm,
    pub(crate) header: Header,
    pub(crate) cmp2: Option<Cmp2>,
    pub(crate) curve: Curve,
    pub(crate) xy: bool,
    /// Points per axis, NLP - NFP + 1 (may be huge before the count check).
    pub(crate) npoints: i64,
    /// Data records per axis.
    pub(crate) per_axis: i64,
    /// Record of the first `Y DATA`.
    pub(crate) first_data: usize,
    /// Records the file must hold (exactly, or more than that for NCHAN > 1).
    pub(crate) expected: i64,
    /// Whether further channels follow (NCHAN > 1).
    pub(crate) at_least: bool,
}

/// The tag check every reading starts with: a file that does not open with
/// the tag is not a UDS file at all, whatever its length.
fn check_tag(bytes: &[u8], name: &str) -> Result<(), UdsError> {
    let tag0 = bytes.get(..TAG_LEN.min(bytes.len())).unwrap_or(&[]);
    let not_uds = if bytes.len() >= TAG_LEN {
        !is_uds(bytes)
    } else {
        !format!("{TAG_HEADER:<12}").as_bytes().starts_with(tag0)
    };
    if not_uds {
        return Err(UdsError::WrongTag {
            name: name.to_string(),
            record: 0,
            expected: "`UDS-1992`",
            found: tag_of(tag0),
        });
    }
    Ok(())
}

/// A wrong-tag error for record `record`.
fn wrong_tag(name: &str, record: usize, expected: &'static str, rec: &[u8]) -> UdsError {
    UdsError::WrongTag {
        name: name.to_string(),
        record,
        expected,
        found: tag_of(rec),
    }
}

impl Layout {
    /// Reads the header, the optional CMP-2 record and the curve header
    /// from `bytes` (the file, or at least its first three records), with
    /// the checks of [`read_uds`] from NUMFORM to NLP >= NFP.
    pub(crate) fn parse(bytes: &[u8], name: &str) -> Result<Layout, UdsError> {
        let err_name = || name.to_string();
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
            _ => return Err(wrong_tag(name, 1, "`CURVE HDR` or `CMP-2 HDR`", rec1)),
        };
        let crec = record(bytes, curve_at).ok_or_else(|| missing(curve_at, "curve header"))?;
        if tag_of(crec) != TAG_CURVE {
            return Err(wrong_tag(name, curve_at, "`CURVE HDR`", crec));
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
        // In i64: NLP - NFP can exceed i32.
        let span = i64::from(curve.nlp) - i64::from(curve.nfp);
        let per_axis = span / VALUES_PER_RECORD as i64 + 1;
        let axes = if xy { 2 } else { 1 };
        let first_data = curve_at + 1;
        Ok(Layout {
            form,
            at_least: header.nchan > 1,
            header,
            cmp2,
            curve,
            xy,
            npoints: span + 1,
            per_axis,
            first_data,
            expected: first_data as i64 + axes * per_axis,
        })
    }

    /// Records a reader needs to see: the channel's, and for NCHAN > 1 the
    /// next channel's curve header.
    pub(crate) fn records_needed(&self) -> i64 {
        self.expected + i64::from(self.at_least)
    }

    /// Checks the file's record count `nrec` against the layout (before
    /// anything is allocated: a damaged NLP could call for billions of
    /// points).
    pub(crate) fn check_count(&self, nrec: usize, name: &str) -> Result<(), UdsError> {
        let count_ok = if self.at_least {
            self.expected < nrec as i64
        } else {
            self.expected == nrec as i64
        };
        if count_ok {
            return Ok(());
        }
        Err(UdsError::RecordCount {
            name: name.to_string(),
            // Bounded by nrec (or one more) when the count fails the "at
            // least" way, otherwise possibly huge: saturate.
            expected: usize::try_from(self.records_needed()).unwrap_or(usize::MAX),
            at_least: self.at_least,
            found: nrec,
            layout: self.describe(),
        })
    }

    /// How the expected count is made up, for messages: `header, curve
    /// header, 16 Y DATA for NFP -100 .. NLP 1899`.
    pub(crate) fn describe(&self) -> String {
        let per_axis = self.per_axis;
        format!(
            "header, {}curve header, {per_axis} Y DATA{} for NFP {} .. NLP {}{}",
            if self.cmp2.is_some() { "CMP-2, " } else { "" },
            if self.xy {
                format!(" and {per_axis} X DATA")
            } else {
                String::new()
            },
            self.curve.nfp,
            self.curve.nlp,
            if self.at_least {
                ", then channel 2's curve header"
            } else {
                ""
            },
        )
    }

    /// The tag record `r` must carry, if it is a data record or the next
    /// channel's curve header (`None` for the header records and beyond).
    pub(crate) fn tag_of_record(&self, r: usize) -> Option<(&'static str, &'static str)> {
        let r = r as i64;
        let first = self.first_data as i64;
        if r < first {
            None
        } else if r < first + self.per_axis {
            Some((TAG_Y, "`Y DATA`"))
        } else if self.xy && r < first + 2 * self.per_axis {
            Some((TAG_X, "`X DATA`"))
        } else if self.at_least && r == self.expected {
            Some((TAG_CURVE, "`CURVE HDR` (channel 2)"))
        } else {
            None
        }
    }

    /// Checks that record `r` (its 512 bytes `rec`) carries the tag the
    /// layout calls for there.
    pub(crate) fn check_record_tag(
        &self,
        r: usize,
        rec: &[u8],
        name: &str,
    ) -> Result<(), UdsError> {
        match self.tag_of_record(r) {
            Some((tag, expected)) if tag_of(rec) != tag => Err(wrong_tag(name, r, expected, rec)),
            _ => Ok(()),
        }
    }

    /// Decodes data record `r` of axis `axis` (`Y` or `X`) into `out`: its
    /// tag checked, and each of its values (the last record holds fewer)
    /// finite. `k` is the record's index within the axis.
    pub(crate) fn decode_record(
        &self,
        rec: &[u8],
        r: usize,
        k: usize,
        axis: &'static str,
        name: &str,
        out: &mut Vec<f64>,
    ) -> Result<(), UdsError> {
        let tag = if axis == "Y" { TAG_Y } else { TAG_X };
        if tag_of(rec) != tag {
            let expected = if axis == "Y" { "`Y DATA`" } else { "`X DATA`" };
            return Err(wrong_tag(name, r, expected, rec));
        }
        let done = (k * VALUES_PER_RECORD) as i64;
        let n = (self.npoints - done).clamp(0, VALUES_PER_RECORD as i64) as usize;
        for j in 0..n {
            let off = TAG_LEN + 4 * j;
            let val = self.form.decode_real(word(field(rec, off, 4)));
            if !val.is_finite() {
                return Err(UdsError::NonFinite {
                    name: name.to_string(),
                    record: r,
                    offset: r * RECORD_LEN + off,
                    axis,
                    index: i64::from(self.curve.nfp) + done + j as i64,
                    found: val,
                });
            }
            out.push(f64::from(val));
        }
        Ok(())
    }

    /// The file without its data (for a reader that streams the data).
    pub(crate) fn file(&self) -> UdsFile {
        UdsFile {
            header: self.header.clone(),
            cmp2: self.cmp2.clone(),
            curve: self.curve.clone(),
            y: Vec::new(),
            x: None,
        }
    }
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
    check_tag(bytes, name)?;
    if !bytes.len().is_multiple_of(RECORD_LEN) || bytes.is_empty() {
        return Err(UdsError::Truncated {
            name: name.to_string(),
            len: bytes.len(),
            record: bytes.len() / RECORD_LEN,
        });
    }
    let nrec = bytes.len() / RECORD_LEN;
    let layout = Layout::parse(bytes, name)?;
    layout.check_count(nrec, name)?;
    // Now every count below is bounded by the file's length.
    let per_axis = layout.per_axis as usize;
    let npoints = layout.npoints as usize;
    let first_data = layout.first_data;
    if layout.at_least {
        let next = layout.expected as usize;
        layout.check_record_tag(next, record(bytes, next).unwrap_or(&[]), name)?;
    }
    let read_axis = |first: usize, axis: &'static str| {
        let mut v = Vec::with_capacity(npoints);
        for k in 0..per_axis {
            let r = first + k;
            layout.decode_record(record(bytes, r).unwrap_or(&[]), r, k, axis, name, &mut v)?;
        }
        Ok::<_, UdsError>(v)
    };
    let y = read_axis(first_data, "Y")?;
    let x = if layout.xy {
        Some(read_axis(first_data + per_axis, "X")?)
    } else {
        None
    };
    let mut file = layout.file();
    file.y = y;
    file.x = x;
    Ok(file)
}

/// Records read past the channel's own when the length of the input is not
/// known beforehand (a pipe, a device), to tell a file that ends where its
/// header says from one that goes on: one record and a byte.
const STREAM_SLACK: usize = RECORD_LEN + 1;

/// Appends to `buf` from `r` until it holds `want` bytes or `r` ends;
/// whether it ended.
fn fill_to(
    r: &mut impl Read,
    buf: &mut Vec<u8>,
    want: usize,
    name: &str,
) -> Result<bool, UdsError> {
    let room = want.saturating_sub(buf.len()) as u64;
    let got = r.take(room).read_to_end(buf).map_err(|e| UdsError::Io {
        name: name.to_string(),
        error: e.to_string(),
    })?;
    Ok((got as u64) < room)
}

/// Reads a UDS-1992 file from a stream whose length is not known (stdin, a
/// pipe, a device), reading no more than its header announces.
///
/// The first record is read and its tag checked before anything else, so
/// that a stream that is not a UDS file (`/dev/zero`, `/dev/urandom`, a text
/// file) is refused within its first 512 bytes. Then the header records are
/// read, the layout they announce is checked, and the data are read record
/// by record, each record's tag checked as it arrives (so a header followed
/// by junk stops at the first junk record), up to the records announced plus
/// one record and a byte of slack; a single-channel input that goes on past
/// that is an error. What was read is then checked whole by [`read_uds`], so
/// every message is the one the file itself would give. Memory is the
/// file's own size, never more than its header announces.
pub fn read_uds_from(mut r: impl Read, name: &str) -> Result<UdsFile, UdsError> {
    let mut bytes = Vec::with_capacity(3 * RECORD_LEN);
    if fill_to(&mut r, &mut bytes, RECORD_LEN, name)? {
        return read_uds(&bytes, name);
    }
    check_tag(&bytes, name)?;
    if fill_to(&mut r, &mut bytes, 3 * RECORD_LEN, name)? {
        return read_uds(&bytes, name);
    }
    let layout = Layout::parse(&bytes, name)?;
    // Three records are in; the layout is at least as long.
    let needed = usize::try_from(layout.records_needed()).unwrap_or(usize::MAX);
    let mut rec_no = layout.first_data;
    loop {
        // Check the tag of every whole record read so far but not checked.
        while (rec_no + 1) * RECORD_LEN <= bytes.len() && rec_no < needed {
            let rec = record(&bytes, rec_no).unwrap_or(&[]);
            layout.check_record_tag(rec_no, rec, name)?;
            rec_no += 1;
        }
        if rec_no >= needed {
            break;
        }
        let want = (rec_no + 1) * RECORD_LEN;
        if fill_to(&mut r, &mut bytes, want, name)? {
            return read_uds(&bytes, name);
        }
    }
    if layout.at_least {
        // Further channels follow: not read.
        return read_uds(&bytes, name);
    }
    let limit = needed
        .saturating_mul(RECORD_LEN)
        .saturating_add(STREAM_SLACK);
    if fill_to(&mut r, &mut bytes, limit, name)? {
        return read_uds(&bytes, name);
    }
    Err(UdsError::TooLong {
        name: name.to_string(),
        expected: needed,
        layout: layout.describe(),
    })
}

/// The Y data of a UDS-1992 file on disk, streamed record by record: the
/// header and its layout are checked against the file's length when it is
/// opened (so a file that does not match its header is refused before any
/// value is read), then each `Y DATA` record is decoded as it is read (tag
/// and finite values checked). For a `Y` channel only: the X data of an
/// X-Y channel follow all the Y data.
pub struct UdsStream<R> {
    r: R,
    name: String,
    layout: Layout,
    /// Index within the Y axis of the next record.
    next: usize,
    rec: Vec<u8>,
}

impl<R: Read> UdsStream<R> {
    /// Opens the UDS file `r` of `len` bytes (its length on disk), called
    /// `name` in messages. Returns the file without its data and the
    /// stream of its Y values.
    pub fn open(mut r: R, name: &str, len: u64) -> Result<(UdsFile, UdsStream<R>), UdsError> {
        let mut head = Vec::with_capacity(3 * RECORD_LEN);
        let want = usize::try_from(len.min(3 * RECORD_LEN as u64)).unwrap_or(0);
        fill_to(&mut r, &mut head, want, name)?;
        check_tag(&head, name)?;
        let len_usize = usize::try_from(len).unwrap_or(usize::MAX);
        if !len_usize.is_multiple_of(RECORD_LEN) || len == 0 || head.len() < want {
            return Err(UdsError::Truncated {
                name: name.to_string(),
                len: len_usize,
                record: len_usize / RECORD_LEN,
            });
        }
        let layout = Layout::parse(&head, name)?;
        layout.check_count(len_usize / RECORD_LEN, name)?;
        // A record read beyond the headers is the first data record: the
        // stream starts with it.
        let mut stream = UdsStream {
            r,
            name: name.to_string(),
            layout,
            next: 0,
            rec: Vec::with_capacity(RECORD_LEN),
        };
        let first = stream.layout.first_data;
        let pending: Vec<u8> = head.get(first * RECORD_LEN..).unwrap_or(&[]).to_vec();
        stream.rec = pending;
        let file = stream.layout.file();
        Ok((file, stream))
    }

    /// Points in the channel (NLP - NFP + 1).
    pub fn len(&self) -> usize {
        self.layout.npoints as usize
    }

    /// Whether the channel has no points (never: NLP >= NFP).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Appends the values of the next data record to `out`; `Ok(0)` when
    /// every Y record has been read.
    pub fn read_record(&mut self, out: &mut Vec<f64>) -> Result<usize, UdsError> {
        if self.next as i64 >= self.layout.per_axis {
            return Ok(0);
        }
        // `rec` may hold the record read ahead with the headers.
        if self.rec.len() < RECORD_LEN {
            fill_to(&mut self.r, &mut self.rec, RECORD_LEN, &self.name)?;
        }
        let r = self.layout.first_data + self.next;
        if self.rec.len() < RECORD_LEN {
            // The file shrank since it was opened.
            return Err(UdsError::MissingRecord {
                name: self.name.clone(),
                record: r,
                what: "`Y DATA` record",
            });
        }
        let before = out.len();
        self.layout
            .decode_record(&self.rec, r, self.next, "Y", &self.name, out)?;
        self.rec.clear();
        self.next += 1;
        Ok(out.len() - before)
    }

    /// After the last Y record: checks the record that follows the
    /// channel when further channels do (NCHAN > 1: the next `CURVE HDR`).
    pub fn finish(mut self) -> Result<(), UdsError> {
        if !self.layout.at_least || self.layout.xy {
            return Ok(());
        }
        self.rec.clear();
        fill_to(&mut self.r, &mut self.rec, RECORD_LEN, &self.name)?;
        let next = self.layout.expected as usize;
        self.layout.check_record_tag(next, &self.rec, &self.name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uds::fixtures::{documented_y, sample, REAL};
    use crate::uds::{write_info, write_uds};
    use proptest::prelude::*;
    use std::io;

    /// Byte offset of NLP in the curve header.
    const NLP_OFFSET: usize = 282;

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

    /// A reader that counts what is taken from it, over `inner`.
    struct Counting<R> {
        inner: R,
        taken: std::rc::Rc<std::cell::Cell<usize>>,
    }

    impl<R: io::Read> io::Read for Counting<R> {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            let n = self.inner.read(buf)?;
            self.taken.set(self.taken.get() + n);
            Ok(n)
        }
    }

    fn counting<R: io::Read>(inner: R) -> (Counting<R>, std::rc::Rc<std::cell::Cell<usize>>) {
        let taken = std::rc::Rc::new(std::cell::Cell::new(0));
        (
            Counting {
                inner,
                taken: taken.clone(),
            },
            taken,
        )
    }

    #[test]
    fn a_stream_reads_as_its_bytes_do_with_the_same_messages() {
        assert_eq!(
            read_uds_from(REAL, "f.uds").unwrap(),
            read_uds(REAL, "f.uds").unwrap()
        );
        // Cut anywhere (a record at a time, and inside records), the stream
        // gives the message the bytes give.
        for len in (0..REAL.len())
            .step_by(97)
            .chain([512, 1024, 1536, 2048, 8704])
        {
            let cut = &REAL[..len];
            assert_eq!(
                read_uds_from(cut, "c").unwrap_err(),
                read_uds(cut, "c").unwrap_err(),
                "length {len}"
            );
        }
        // One record too many: the count the file has.
        let mut b = REAL.to_vec();
        b.extend_from_slice(&REAL[RECORD_LEN * 17..]);
        assert_eq!(
            read_uds_from(&b[..], "f").unwrap_err(),
            read_uds(&b, "f").unwrap_err()
        );
    }

    #[test]
    fn a_stream_that_is_not_uds_is_refused_within_its_first_record() {
        let (zero, taken) = counting(io::repeat(0));
        let e = read_uds_from(zero, "/dev/zero").unwrap_err();
        assert!(matches!(e, UdsError::WrongTag { record: 0, .. }), "{e}");
        assert_eq!(taken.get(), RECORD_LEN);
        let (text, taken) = counting(io::repeat(b'7'));
        assert!(read_uds_from(text, "sevens").is_err());
        assert_eq!(taken.get(), RECORD_LEN);
    }

    #[test]
    fn a_stream_reads_no_more_than_its_header_announces() {
        // A good header, then zeros for ever: refused at the first data
        // record, having read it and no more.
        let (rest, taken) = counting(REAL[..2 * RECORD_LEN].chain(io::repeat(0)));
        let e = read_uds_from(rest, "h").unwrap_err();
        assert_eq!(
            e.to_string(),
            "h: record 2 (byte 1024): expected tag `Y DATA`, found ``"
        );
        assert_eq!(taken.get(), 3 * RECORD_LEN);
        // A good file followed by more good-looking records for ever: read
        // to the announced 18 records, one more and a byte, then refused.
        let tail = REAL[RECORD_LEN * 17..].repeat(4);
        let (more, taken) = counting(REAL.chain(io::Read::chain(&tail[..], io::repeat(b'Y'))));
        let e = read_uds_from(more, "m").unwrap_err();
        assert_eq!(
            e.to_string(),
            "m: expected 18 records of 512 bytes (header, curve header, 16 Y DATA for NFP -100 \
             .. NLP 1899), found more: the input goes on past them"
        );
        assert_eq!(taken.get(), 19 * RECORD_LEN + 1);
        // A damaged NLP that calls for billions of points: read only as
        // far as the data really go.
        let mut b = REAL.to_vec();
        b[RECORD_LEN + NLP_OFFSET..][..4].copy_from_slice(&i32::MAX.to_le_bytes());
        assert!(matches!(
            read_uds_from(&b[..], "n").unwrap_err(),
            UdsError::RecordCount { found: 18, .. }
        ));
    }

    #[test]
    fn a_file_streams_record_by_record_with_its_checks_up_front() {
        let len = REAL.len() as u64;
        let (file, mut s) = UdsStream::open(REAL, "f.uds", len).unwrap();
        assert_eq!(file.curve.nfp, -100);
        assert_eq!(s.len(), 2000);
        let mut y = Vec::new();
        while s.read_record(&mut y).unwrap() > 0 {}
        s.finish().unwrap();
        assert_eq!(y, read_uds(REAL, "f.uds").unwrap().y);
        // A length that does not match the header: refused before any value.
        let mut b = REAL.to_vec();
        b.extend_from_slice(&REAL[RECORD_LEN * 17..]);
        assert_eq!(
            UdsStream::open(&b[..], "f", b.len() as u64).err().unwrap(),
            read_uds(&b, "f").unwrap_err()
        );
        assert!(matches!(
            UdsStream::open(&REAL[..9000], "f", 9000).err().unwrap(),
            UdsError::Truncated { len: 9000, .. }
        ));
        assert!(matches!(
            UdsStream::open(&b"hello"[..], "f", 5).err().unwrap(),
            UdsError::WrongTag { record: 0, .. }
        ));
        // A NaN is found in its record.
        let mut b = REAL.to_vec();
        b[RECORD_LEN * 3 + 12 + 8..][..4].copy_from_slice(&f32::NAN.to_le_bytes());
        let (_, mut s) = UdsStream::open(&b[..], "f.uds", len).unwrap();
        let mut y = Vec::new();
        let e = loop {
            match s.read_record(&mut y) {
                Ok(0) => panic!("the NaN was not found"),
                Ok(_) => {}
                Err(e) => break e,
            }
        };
        assert_eq!(
            e.to_string(),
            read_uds(&b, "f.uds").unwrap_err().to_string()
        );
        // A file that shrank after it was opened.
        let (_, mut s) = UdsStream::open(&REAL[..5 * RECORD_LEN], "f", len).unwrap();
        let mut y = Vec::new();
        let e = loop {
            match s.read_record(&mut y) {
                Ok(0) => panic!("the end was not found"),
                Ok(_) => {}
                Err(e) => break e,
            }
        };
        assert!(
            matches!(e, UdsError::MissingRecord { record: 5, .. }),
            "{e}"
        );
    }

    proptest! {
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
            // A stream of the same bytes reads the same file, or fails too
            // (not always with the same message: a stream's length is known
            // only at its end, so its header is checked first).
            match (read_uds_from(&b[..], "m"), read_uds(&b, "m")) {
                (Ok(a), Ok(b)) => prop_assert_eq!(a, b),
                (Err(e), Err(_)) => prop_assert!(e.to_string().starts_with("m: ")),
                (a, b) => prop_assert!(false, "stream {:?}, bytes {:?}", a, b),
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
