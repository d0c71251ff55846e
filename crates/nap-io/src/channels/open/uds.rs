//! A UDS-1992 file as a channel: its first channel's Y values, time base
//! `(NFP + k) * DEL` and unit YUNITS (the file itself is read by
//! [`crate::uds`]).

use crate::channels::stream::Parse;
use crate::channels::{Channel, ChannelError, Source, Timing};
use crate::uds::{UdsFile, UdsStream};
use nap_core::decimal::UniformTimes;
use std::io::Read;

/// A channel of a UDS file: a uniformly sampled `Y` channel in time, whose
/// values are not scaled.
pub fn uds_channel(file: UdsFile, name: &str) -> Result<Channel, ChannelError> {
    let (source, times) = uds_source(&file, name)?;
    Ok(Channel {
        name: name.to_string(),
        timing: Timing::Uniform(times),
        source,
        values: file.y,
    })
}

/// What a UDS file's headers make of it as a channel: its source and time
/// base, or why it cannot be one.
pub(crate) fn uds_source(
    file: &UdsFile,
    name: &str,
) -> Result<(Source, UniformTimes), ChannelError> {
    let c = &file.curve;
    let unsupported = |field, found: &str, why| ChannelError::Unsupported {
        name: name.to_string(),
        field,
        found: format!("{found:?}"),
        why,
    };
    if file.is_xy() {
        return Err(unsupported(
            "CHANFORM",
            &c.chanform,
            "an X-Y channel has no uniform sample interval; a channel must be `Y`",
        ));
    }
    if !matches!(
        c.xunits.trim().to_ascii_uppercase().as_str(),
        "SECONDS" | "SECOND" | "SEC" | "S"
    ) {
        return Err(unsupported(
            "XUNITS",
            &c.xunits,
            "the abscissa must be time in SECONDS",
        ));
    }
    // SCLFAC is 1.0 for unscaled data; what a scaled file means is not
    // documented well enough to apply, so it is refused rather than guessed.
    if !(c.sclfac == 0.0 || c.sclfac == 1.0) {
        return Err(unsupported(
            "SCLFAC",
            &crate::numbers::fmt_f32(c.sclfac),
            "scaled data are not supported (1.0 means unscaled)",
        ));
    }
    let times = file.time_base(name)?;
    Ok((
        Source::Uds {
            yunits: c.yunits.trim().to_string(),
            nfp: i64::from(c.nfp),
        },
        times,
    ))
}

/// A UDS channel on disk, record by record.
pub(crate) struct UdsParse<R> {
    stream: Option<UdsStream<R>>,
}

impl<R: Read> UdsParse<R> {
    /// Opens the file `r` of `len` bytes: its headers checked against its
    /// length, its source and time base returned with the stream.
    pub(crate) fn open(
        r: R,
        name: &str,
        len: u64,
    ) -> Result<(Source, UniformTimes, usize, UdsParse<R>), ChannelError> {
        let (file, stream) = UdsStream::open(r, name, len)?;
        let (source, times) = uds_source(&file, name)?;
        let n = stream.len();
        Ok((
            source,
            times,
            n,
            UdsParse {
                stream: Some(stream),
            },
        ))
    }
}

impl<R: Read + Send> Parse for UdsParse<R> {
    fn read(
        &mut self,
        values: &mut Vec<f64>,
        _times: &mut Vec<f64>,
        want: usize,
    ) -> Result<usize, ChannelError> {
        let before = values.len();
        while values.len() - before < want {
            let Some(stream) = self.stream.as_mut() else {
                break;
            };
            if stream.read_record(values)? == 0 {
                // Every Y record is in: the record after them, for NCHAN > 1.
                if let Some(s) = self.stream.take() {
                    s.finish()?;
                }
            }
        }
        Ok(values.len() - before)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::channels::{read_channel, Quantity, Unit};
    use crate::uds::{write_uds, NumForm};
    use nap_core::constants::G;

    fn uds_file(y: &[f64], nfp: i32, del: f32, yunits: &str) -> UdsFile {
        let mut f = UdsFile::default();
        f.header.filever = "UDS-1992".into();
        f.header.nchan = 1;
        f.header.fileform = "Y".into();
        f.header.numform = NumForm::Ieee;
        f.curve.chanform = "Y".into();
        f.curve.yunits = yunits.into();
        f.curve.xunits = "SECONDS".into();
        f.curve.nfp = nfp;
        f.curve.nlp = nfp + y.len() as i32 - 1;
        f.curve.del = del;
        f.curve.sclfac = 1.0;
        f.y = y.to_vec();
        f
    }

    fn uds_bytes(y: &[f64], nfp: i32, del: f32, yunits: &str) -> Vec<u8> {
        write_uds(&uds_file(y, nfp, del, yunits)).unwrap()
    }

    #[test]
    fn detects_and_reads_uds() {
        let b = uds_bytes(&[1.0, 2.0, 3.5], -2, 1e-4, "G'S");
        let c = read_channel(&b[..], "a.uds").unwrap();
        assert_eq!(c.values, vec![1.0, 2.0, 3.5]);
        let Timing::Uniform(t) = &c.timing else {
            panic!("a UDS channel states its time base: {:?}", c.timing)
        };
        assert_eq!((t.interval(), t.first()), (0.0001, -0.0002));
        assert_eq!(
            c.source,
            Source::Uds {
                yunits: "G'S".into(),
                nfp: -2
            }
        );
        let lin = c
            .values_in("--qdotx", Quantity::Linear, Unit::IN_S2, false, 1.0)
            .unwrap();
        assert_eq!(lin, vec![G, 2.0 * G, 3.5 * G]);
        let e = c
            .values_in("--gdotx", Quantity::Angular, Unit::RAD_S2, false, 1.0)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "--gdotx: a.uds: YUNITS \"G'S\" is a linear acceleration (in/s^2), but --gdotx is \
             an angular acceleration (rad/s^2)"
        );
        // Section 5.4: linear head data taken as angular, times 1000.
        let ang = c
            .values_in("--gdotx", Quantity::Angular, Unit::RAD_S2, true, 1000.0)
            .unwrap();
        assert_eq!(ang, vec![1000.0, 2000.0, 3500.0]);
        let ascii = read_channel("1 2\n".as_bytes(), "a.txt").unwrap();
        assert_eq!(
            (&ascii.timing, &ascii.source),
            (&Timing::Unstated, &Source::Ascii)
        );
        assert_eq!(ascii.values, vec![1.0, 2.0]);
    }

    #[test]
    fn uds_channels_that_cannot_be_used() {
        let name = "x.uds";
        let mut f = uds_file(&[1.0], 0, 1e-4, "FURLONGS");
        let c = uds_channel(f.clone(), name).unwrap();
        assert!(c
            .values_in("--qdotx", Quantity::Linear, Unit::G, false, 1.0)
            .unwrap_err()
            .to_string()
            .starts_with("x.uds: YUNITS \"FURLONGS\" is not a unit"));
        assert_eq!(
            c.values_in("--qdotx", Quantity::Linear, Unit::G, true, 1.0)
                .unwrap(),
            vec![G]
        );
        f.curve.sclfac = 2.5;
        assert_eq!(
            uds_channel(f.clone(), name).unwrap_err().to_string(),
            "x.uds: SCLFAC \"2.5\": scaled data are not supported (1.0 means unscaled)"
        );
        f.curve.sclfac = 1.0;
        f.curve.xunits = "MSEC".into();
        assert!(uds_channel(f.clone(), name)
            .unwrap_err()
            .to_string()
            .starts_with("x.uds: XUNITS \"MSEC\""));
        // A truncated UDS file is the UDS reader's error.
        let b = uds_bytes(&[1.0], 0, 1e-4, "G'S");
        let e = read_channel(&b[..700], name).unwrap_err();
        assert!(e.to_string().starts_with("x.uds: truncated"), "{e}");
    }
}
