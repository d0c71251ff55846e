//! Writing: the bytes of a UDS-1992 file (for tests and fixtures), and the
//! text uds2ascii prints: values, `time,value` columns, `NAME: value` fields.

use super::layout::{field_mut, put};
use super::{
    Abscissa, UdsError, UdsFile, RECORD_LEN, TAG_CMP2, TAG_CURVE, TAG_LEN, TAG_X, TAG_Y,
    VALUES_PER_RECORD,
};
use std::io::{self, Write};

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

/// The UDS-1992 file `bytes` (called `name` in messages) with its first
/// channel's Y data replaced by `y`, rounded to single precision and encoded
/// in the file's NUMFORM, every other byte as it was (headers, further
/// channels, the padding of the last data record): napcfc writes a filtered
/// UDS channel so. Errors: the file does not read ([`super::read_uds`]), `y`
/// has another length than the channel, or a value has no form in the file.
pub fn replace_y(bytes: &[u8], name: &str, y: &[f64]) -> Result<Vec<u8>, UdsError> {
    let file = super::read_uds(bytes, name)?;
    if y.len() != file.y.len() {
        return Err(UdsError::Unwritable {
            field: "Y DATA",
            reason: format!("{} values for a channel of {}", y.len(), file.y.len()),
        });
    }
    let form = file.header.numform;
    // Records: the header, the CMP-2 record if any, the curve header, then
    // the Y data (super::read::read_uds reads them in this order).
    let first = if file.cmp2.is_some() { 3 } else { 2 };
    let mut out = bytes.to_vec();
    for (i, &v) in y.iter().enumerate() {
        let b = form
            .encode_real(v as f32)
            .map_err(|reason| UdsError::Unwritable {
                field: "Y DATA",
                reason,
            })?;
        let off =
            (first + i / VALUES_PER_RECORD) * RECORD_LEN + TAG_LEN + 4 * (i % VALUES_PER_RECORD);
        put(field_mut(&mut out, off, 4), &b);
    }
    Ok(out)
}

/// Writes the values one per line, each in the shortest form that reads
/// back to the identical `f64` (NHTSA's UDSConv layout: no header).
pub fn write_values(mut w: impl Write, values: &[f64]) -> io::Result<()> {
    for &v in values {
        crate::numbers::write_f64(&mut w, v)?;
        w.write_all(b"\n")?;
    }
    Ok(())
}

/// Writes a two-column CSV, a header row `{label},value`, then one
/// `x,y` row per point in shortest round-trip form.
pub fn write_columns(mut w: impl Write, x: &Abscissa, y: &[f64]) -> io::Result<()> {
    writeln!(w, "{},value", x.label)?;
    for (&a, &b) in x.values.iter().zip(y) {
        crate::numbers::write_f64(&mut w, a)?;
        w.write_all(b",")?;
        crate::numbers::write_f64(&mut w, b)?;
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
    use crate::uds::fixtures::{sample, vax_range, REAL};
    use crate::uds::{read_uds, NumForm};
    use proptest::prelude::*;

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

    proptest! {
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
    }

    #[test]
    fn replace_y_changes_only_the_data_values() {
        for (form, cmp2) in [
            (NumForm::Ieee, false),
            (NumForm::Vax, true),
            (NumForm::Sun, false),
        ] {
            let mut f = UdsFile::default();
            f.header.filever = "UDS-1992".into();
            f.header.nchan = 1;
            f.header.fileform = "Y".into();
            f.header.numform = form;
            if cmp2 {
                f.cmp2 = Some(Default::default());
            }
            f.curve.chanform = "Y".into();
            f.curve.yunits = "G'S".into();
            f.curve.xunits = "SECONDS".into();
            f.curve.nfp = -3;
            f.curve.nlp = 126;
            f.curve.del = 1e-4;
            f.curve.sclfac = 1.0;
            f.y = (0..130).map(|i| i as f64 * 0.5).collect();
            let bytes = write_uds(&f).unwrap();
            let y: Vec<f64> = (0..130).map(|i| -(i as f64) * 0.25).collect();
            let out = replace_y(&bytes, "a.uds", &y).unwrap();
            assert_eq!(out.len(), bytes.len());
            let back = crate::uds::read_uds(&out, "a.uds").unwrap();
            assert_eq!(back.y, y);
            // Everything but the values is the same: the file written from
            // the same fields with the new values, byte for byte.
            let mut g = f.clone();
            g.y = y.clone();
            assert_eq!(out, write_uds(&g).unwrap());
            assert!(replace_y(&bytes, "a.uds", &y[..5]).is_err());
        }
    }
}
