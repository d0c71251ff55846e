//! The corrected trace with bands (`napfld --covariance`): a csv trace
//! whose 16 columns are those of [`crate::trace`] (the nominal correction,
//! byte for byte what napfld writes without `--covariance`), followed by the
//! standard deviations of the nine quantities the coefficients' uncertainty
//! reaches, in the same units as their columns:
//!
//! ```text
//! time,wx,...,gdotz,sd_wx,sd_wy,sd_wz,sd_rx,sd_ry,sd_rz,sd_wdotx,sd_wdoty,sd_wdotz
//! ```
//!
//! `sd_w*` in rad/s, `sd_r*` in g, `sd_wdot*` in rad/s^2. The measured
//! columns (`q*`, `g*`) are the input and carry no band. Numbers in
//! shortest round-trip form. Only the csv layout: the report's layout has
//! no room for more columns.
//!
//! With `--criteria FILE`, the criteria of the same draws ([`write_criteria`]):
//!
//! ```text
//! criterion,nominal,sd,draws
//! hic15,<value on the nominal correction>,<sd over the draws>,1000
//! ...                                     <- the 18 of napinj's summary, in its order
//! ```

use crate::trace::{file_values, TraceFormat, TraceWriter, TRACE_NAMES};
use nap_core::bands::{Band, QUANTITIES};
use nap_core::constants::G;
use std::io::{self, Write};

/// The names of the standard-deviation columns, in file order after the
/// 16 trace columns.
pub const SD_NAMES: [&str; QUANTITIES] = [
    "sd_wx", "sd_wy", "sd_wz", "sd_rx", "sd_ry", "sd_rz", "sd_wdotx", "sd_wdoty", "sd_wdotz",
];

/// The header row of a trace with bands.
pub fn header() -> String {
    let mut names: Vec<&str> = TRACE_NAMES.to_vec();
    names.extend_from_slice(&SD_NAMES);
    names.join(",")
}

/// A band's standard deviations in file order and units ([`SD_NAMES`]):
/// the angular velocity, the linear accelerations in g, the angular ones.
pub fn sd_file_values(b: &Band) -> [f64; QUANTITIES] {
    let s = &b.sd;
    [
        s[6],
        s[7],
        s[8],
        s[3] / G,
        s[4] / G,
        s[5] / G,
        s[0],
        s[1],
        s[2],
    ]
}

/// Writes a trace with bands: the header row, then one row per band. A
/// value that is not finite is refused (`InvalidData`).
pub fn write_bands(mut w: impl Write, bands: &[Band]) -> io::Result<()> {
    writeln!(w, "{}", header())?;
    let mut row = TraceWriter::body(Vec::with_capacity(512), TraceFormat::Csv);
    let mut num = ryu::Buffer::new();
    for b in bands {
        row.get_mut().clear();
        row.write_values(&file_values(&b.sample()))?;
        let line = row.get_mut();
        line.pop(); // the newline
        for (name, v) in SD_NAMES.iter().zip(sd_file_values(b)) {
            if !v.is_finite() {
                return Err(crate::numbers::non_finite(
                    &format!("{name} at time {}", b.time),
                    v,
                ));
            }
            line.push(b',');
            line.extend_from_slice(num.format_finite(v).as_bytes());
        }
        line.push(b'\n');
        w.write_all(line)?;
    }
    w.flush()
}

/// The header of the criteria file (`napfld --covariance --criteria`).
pub const CRITERIA_HEADER: &str = "criterion,nominal,sd,draws";

/// Writes the criteria file: one row per criterion of
/// `nap_core::criteria::SUMMARY_FIELDS` (after `record`): its name, its
/// value on the nominal correction, its sample standard deviation over the
/// draws, and the number of draws.
pub fn write_criteria(
    mut w: impl Write,
    nominal: &nap_core::criteria::Summary,
    draws: &[nap_core::criteria::Summary],
) -> io::Result<()> {
    use nap_core::criteria::SUMMARY_FIELDS;
    writeln!(w, "{CRITERIA_HEADER}")?;
    let values: Vec<[f64; 18]> = draws.iter().map(|d| d.values()).collect();
    for (i, (name, v)) in SUMMARY_FIELDS[1..].iter().zip(nominal.values()).enumerate() {
        let column: Vec<f64> = values.iter().map(|d| d[i]).collect();
        let sd = nap_core::bands::sample_sd(&column);
        for x in [v, sd] {
            if !x.is_finite() {
                return Err(crate::numbers::non_finite(name, x));
            }
        }
        writeln!(
            w,
            "{name},{},{},{}",
            crate::fmt_f64(v),
            crate::fmt_f64(sd),
            draws.len()
        )?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nap_core::Vec6;

    #[test]
    fn a_row_is_the_trace_row_then_the_sds_in_file_units() {
        let b = Band {
            time: 0.5,
            nominal: [1.0, 2.0, 3.0, G, 2.0 * G, -G, 0.1, 0.2, 0.3],
            sd: [10.0, 20.0, 30.0, 0.5 * G, G, 2.0 * G, 0.01, 0.02, 0.03],
            measured: Vec6::new(4.0, 5.0, 6.0, G, 0.0, 0.0),
        };
        let mut out = Vec::new();
        write_bands(&mut out, &[b]).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "time,wx,wy,wz,rx,ry,rz,wdotx,wdoty,wdotz,qdotx,qdoty,qdotz,gdotx,gdoty,gdotz,\
             sd_wx,sd_wy,sd_wz,sd_rx,sd_ry,sd_rz,sd_wdotx,sd_wdoty,sd_wdotz"
        );
        // File order: time, w, linear (g), angular, then the measured
        // linear (qdot, g: AL..CL of `measured` over G) and angular (gdot).
        assert_eq!(
            lines.next().unwrap(),
            "0.5,0.1,0.2,0.3,1.0,2.0,-1.0,1.0,2.0,3.0,1.0,0.0,0.0,4.0,5.0,6.0,\
             0.01,0.02,0.03,0.5,1.0,2.0,10.0,20.0,30.0"
        );
        assert_eq!(lines.next(), None);
    }

    #[test]
    fn a_non_finite_sd_is_an_error() {
        let b = Band {
            time: 0.0,
            nominal: [0.0; QUANTITIES],
            sd: [f64::NAN; QUANTITIES],
            measured: Vec6::zeros(),
        };
        let e = write_bands(Vec::new(), &[b]).unwrap_err();
        assert!(e.to_string().contains("sd_wx"), "{e}");
    }
}
