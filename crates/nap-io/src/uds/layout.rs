//! The fixed layout of a UDS-1992 file's header records: every field's
//! NAME, byte offset and width declared once ([`record!`]), from which the
//! structs, their decoders and encoders and their `NAME: value` listing are
//! derived, so that reader, writer and `--info` cannot disagree about an
//! offset.

use super::numform::NumForm;
use super::UdsError;

/// One fixed-position field of a header record.
pub(super) trait FieldValue: Sized {
    /// Whether this is a 4-byte number (checked against the layout tables).
    #[cfg(test)]
    const NUMBER: bool;
    fn decode(raw: &[u8], form: NumForm) -> Self;
    fn encode(&self, raw: &mut [u8], form: NumForm, field: &'static str) -> Result<(), UdsError>;
    fn show(&self) -> String;
}

/// Copies up to four bytes into a word (the layout gives numbers exactly
/// four, which the layout tests check; this never panics regardless).
pub(super) fn word(raw: &[u8]) -> [u8; 4] {
    let mut w = [0u8; 4];
    for (d, s) in w.iter_mut().zip(raw) {
        *d = *s;
    }
    w
}

pub(super) fn put(raw: &mut [u8], bytes: &[u8]) {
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
        crate::numbers::fmt_f32(*self)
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
pub(super) fn chars(raw: &[u8]) -> String {
    let end = raw
        .iter()
        .rposition(|&b| b != b' ' && b != 0)
        .map_or(0, |i| i + 1);
    raw.iter().take(end).map(|&b| char::from(b)).collect()
}

/// The bytes `off .. off + len` of a record; the layout tables keep every
/// field inside the 512 bytes (checked by the layout tests), and an empty
/// slice would only decode as zero or blank.
pub(super) fn field(rec: &[u8], off: usize, len: usize) -> &[u8] {
    rec.get(off..off + len).unwrap_or(&[])
}

pub(super) fn field_mut(rec: &mut [u8], off: usize, len: usize) -> &mut [u8] {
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

            pub(super) fn decode(rec: &[u8], form: NumForm) -> Self {
                $ty { $( $f: FieldValue::decode(field(rec, $off, $len), form), )* }
            }

            pub(super) fn encode(&self, rec: &mut [u8], form: NumForm) -> Result<(), UdsError> {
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
#[cfg(test)]
mod tests {
    use super::*;
    use crate::uds::{TAG_LEN, VALUES_PER_RECORD};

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
}
