//! The summary of head-injury criteria, one row per record (napinj's output;
//! naprun writes it and napplot reads it back): CSV with a header row, or
//! JSON with the same keys.
//!
//! The fields are `nap_core::criteria::SUMMARY_FIELDS`, in that order:
//!
//! ```text
//! record,hic15,hic15_t1,hic15_t2,hic36,hic36_t1,hic36_t2,a_peak_g,a_peak_t,a3ms_g,
//! wdot_peak,wdot_peak_t,w_peak,w_peak_t,wx_peak,wy_peak,wz_peak,bric,damage
//! ```
//!
//! (times in s, linear acceleration in g, angular acceleration in rad/s^2,
//! angular velocity in rad/s, HIC, BrIC and DAMAGE without unit;
//! docs/CRITERIA.md). Every number is in shortest round-trip form, so a row
//! reads back to the identical f64s. A criterion that was not computed (NaN)
//! is an empty CSV field and a JSON `null`; the reader gives NaN back for
//! both, and refuses every other field that is not a finite number.
//!
//! CSV follows RFC 4180 (read with the `csv` crate): a record name holding a
//! comma or a quote, starting like a comment or with a blank, is quoted. A record name holding a line break cannot be written
//! (the rows are read line by line, as every reader of this crate reads, so
//! that each error names its line). `#`/`*` comment lines and blank lines are
//! skipped on reading.
//!
//! JSON is an array of objects, one per record, one per line:
//!
//! ```text
//! [
//! {"record":"T01","hic15":237.357,...,"damage":0.2}
//! ]
//! ```

use crate::delimited::line_fields;
use crate::error::{quote, FormatError, ParseError};
use crate::numbers::{parse_f64, LineReader};
use crate::output::{display_name, open_input};
use nap_core::criteria::{Summary, SUMMARY_FIELDS, VALUES};
use std::io::{self, BufRead, Write};

/// The CSV header row: [`SUMMARY_FIELDS`] joined by commas.
pub fn csv_header() -> String {
    SUMMARY_FIELDS.join(",")
}

/// A record name the line-oriented formats cannot carry.
fn check_record(record: &str) -> io::Result<()> {
    if record.contains(['\n', '\r']) {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "cannot write the summary of record {:?}: a record name must not hold a line break",
                quote(record)
            ),
        ));
    }
    Ok(())
}

/// A value's text: shortest round trip, empty for NaN (not computed). An
/// infinity has no text any reader accepts and is refused.
fn value_text(s: &Summary, i: usize, v: f64) -> io::Result<String> {
    if v.is_nan() {
        Ok(String::new())
    } else if v.is_finite() {
        Ok(crate::numbers::fmt_f64(v))
    } else {
        Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "cannot write the summary of record {:?}: {} is {v}",
                quote(&s.record),
                SUMMARY_FIELDS[i + 1]
            ),
        ))
    }
}

/// The record name as a CSV field: quoted (RFC 4180, inner quotes doubled)
/// when it holds a comma or a quote, or when unquoted it would read as
/// something else: a comment line (`#`, `*` first), or blanks the reader
/// could take for padding.
fn record_field(record: &str) -> String {
    let needs = record.contains([',', '"'])
        || record.starts_with(['#', '*'])
        || record.starts_with(char::is_whitespace)
        || record.ends_with(char::is_whitespace);
    if needs {
        format!("\"{}\"", record.replace('"', "\"\""))
    } else {
        record.to_string()
    }
}

/// Writes the header row and one CSV row per summary.
pub fn write_csv(mut w: impl Write, rows: &[Summary]) -> io::Result<()> {
    let mut text = csv_header();
    text.push('\n');
    for s in rows {
        check_record(&s.record)?;
        text.push_str(&record_field(&s.record));
        for (i, v) in s.values().into_iter().enumerate() {
            text.push(',');
            text.push_str(&value_text(s, i, v)?);
        }
        text.push('\n');
    }
    w.write_all(text.as_bytes())?;
    w.flush()
}

/// `s` as a JSON string literal (RFC 8259 escapes).
fn json_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Writes the summaries as a JSON array of objects with the keys of
/// [`SUMMARY_FIELDS`], one object per line; NaN (not computed) as `null`.
pub fn write_json(mut w: impl Write, rows: &[Summary]) -> io::Result<()> {
    w.write_all(b"[\n")?;
    for (k, s) in rows.iter().enumerate() {
        let mut line = format!(
            "{{{}:{}",
            json_string(SUMMARY_FIELDS[0]),
            json_string(&s.record)
        );
        for (i, v) in s.values().into_iter().enumerate() {
            let text = value_text(s, i, v)?;
            line.push(',');
            line.push_str(&json_string(SUMMARY_FIELDS[i + 1]));
            line.push(':');
            line.push_str(if text.is_empty() { "null" } else { &text });
        }
        line.push('}');
        if k + 1 < rows.len() {
            line.push(',');
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
    }
    w.write_all(b"]\n")?;
    w.flush()
}

/// Reads a CSV summary (as [`write_csv`] writes it); every problem names
/// `name:line`. The header must be exactly [`SUMMARY_FIELDS`]; each row
/// must have all 19 fields; a number field must be a finite number, or
/// empty (NaN: not computed).
pub fn read_csv(r: impl BufRead, name: &str) -> Result<Vec<Summary>, FormatError> {
    let mut lines = LineReader::new(r, name);
    let header = csv_header();
    let mut seen_header = false;
    let mut out = Vec::new();
    while lines.next_data_line()? {
        let text = lines.text();
        let Some(record) = line_fields(text) else {
            return Err(lines.error(ParseError::Unexpected {
                expected: format!("a row of {header}"),
                found: format!("{:?}", quote(text)),
            }));
        };
        if !seen_header {
            if record.iter().map(str::trim).ne(SUMMARY_FIELDS) {
                return Err(lines.error(ParseError::Unexpected {
                    expected: format!("the header {header}"),
                    found: format!("{:?}", quote(text)),
                }));
            }
            seen_header = true;
            continue;
        }
        if record.len() != SUMMARY_FIELDS.len() {
            return Err(lines.error(ParseError::WrongCount {
                expected: SUMMARY_FIELDS.len(),
                found: record.len(),
                what: header.clone(),
            }));
        }
        let mut v = [0.0; VALUES];
        for (i, slot) in v.iter_mut().enumerate() {
            let field = record.get(i + 1).unwrap_or("").trim();
            *slot = if field.is_empty() {
                f64::NAN
            } else {
                parse_f64(field).map_err(|e| lines.error(e.at(i + 2, field)))?
            };
        }
        out.push(from_values(record.get(0).unwrap_or("").to_string(), &v));
    }
    if !seen_header {
        return Err(lines.error(ParseError::UnexpectedEof {
            expected: format!("the header {header}"),
        }));
    }
    Ok(out)
}

/// Reads the CSV summary at `path` (`-` is stdin).
pub fn read_csv_path(path: &str) -> Result<Vec<Summary>, FormatError> {
    let name = display_name(path, true);
    let r = open_input(path).map_err(|e| FormatError::io(&name, e))?;
    read_csv(r, &name)
}

/// A summary from its record name and its numbers in [`SUMMARY_FIELDS`]
/// order (the inverse of `Summary::values`).
pub fn from_values(record: String, v: &[f64; VALUES]) -> Summary {
    Summary::from_values(record, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn summary(record: &str, base: f64) -> Summary {
        let mut v = [0.0; VALUES];
        for (i, x) in v.iter_mut().enumerate() {
            *x = base + i as f64 * 0.25;
        }
        from_values(record.to_string(), &v)
    }

    fn csv(rows: &[Summary]) -> String {
        let mut out = Vec::new();
        write_csv(&mut out, rows).unwrap();
        String::from_utf8(out).unwrap()
    }

    fn read(text: &str) -> Result<Vec<Summary>, FormatError> {
        read_csv(text.as_bytes(), "s.csv")
    }

    #[test]
    fn csv_layout_is_the_header_and_a_row_per_record() {
        let text = csv(&[summary("T01", 1.0)]);
        assert_eq!(
            text,
            "record,hic15,hic15_t1,hic15_t2,hic36,hic36_t1,hic36_t2,a_peak_g,a_peak_t,a3ms_g,\
             wdot_peak,wdot_peak_t,w_peak,w_peak_t,wx_peak,wy_peak,wz_peak,bric,damage\n\
             T01,1.0,1.25,1.5,1.75,2.0,2.25,2.5,2.75,3.0,3.25,3.5,3.75,4.0,4.25,4.5,4.75,5.0,5.25\n"
        );
        // Nothing but the rows: an empty summary is its header.
        assert_eq!(csv(&[]), format!("{}\n", csv_header()));
    }

    #[test]
    fn csv_quotes_a_record_with_a_comma_and_reads_it_back() {
        let rows = [
            summary("test 1, left", 2.0),
            summary("say \"hi\"", -3.5),
            summary("# not a comment", 1.0),
            summary(" padded ", 1.0),
            summary("", 1.0),
        ];
        let text = csv(&rows);
        assert!(text.contains("\"test 1, left\",2.0,"), "{text}");
        assert!(text.contains("\"say \"\"hi\"\"\",-3.5,"), "{text}");
        assert_eq!(read(&text).unwrap(), rows);
    }

    #[test]
    fn not_computed_is_empty_in_csv_and_null_in_json() {
        let mut s = summary("r", 1.0);
        s.damage = f64::NAN;
        let text = csv(std::slice::from_ref(&s));
        assert!(text.ends_with(",5.0,\n"), "{text}");
        let back = read(&text).unwrap();
        assert!(back[0].damage.is_nan() && back[0].bric == 5.0);
        let mut j = Vec::new();
        write_json(&mut j, &[s]).unwrap();
        assert!(String::from_utf8(j)
            .unwrap()
            .ends_with(",\"damage\":null}\n]\n"));
        let mut inf = summary("r", 1.0);
        inf.hic15 = f64::INFINITY;
        let e = write_csv(Vec::new(), &[inf]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "cannot write the summary of record \"r\": hic15 is inf"
        );
    }

    #[test]
    fn json_has_the_same_keys_in_order() {
        let mut out = Vec::new();
        write_json(&mut out, &[summary("a\"b\\c", 0.5), summary("T02", 1e-7)]).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4);
        assert_eq!((lines[0], lines[3]), ("[", "]"));
        assert!(
            lines[1].starts_with("{\"record\":\"a\\\"b\\\\c\",\"hic15\":0.5,\"hic15_t1\":0.75,")
        );
        assert!(lines[1].ends_with(",\"damage\":4.75},"), "{}", lines[1]);
        assert!(lines[2].starts_with("{\"record\":\"T02\",\"hic15\":1e-7,"));
        // Every key once, in SUMMARY_FIELDS order.
        let mut at = 0;
        for k in SUMMARY_FIELDS {
            let p = lines[2][at..].find(&format!("\"{k}\":")).unwrap();
            at += p + 1;
        }
        let mut empty = Vec::new();
        write_json(&mut empty, &[]).unwrap();
        assert_eq!(empty, b"[\n]\n");
    }

    #[test]
    fn a_line_break_in_a_record_cannot_be_written() {
        let e = write_csv(Vec::new(), &[summary("a\nb", 0.0)]).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidData);
        assert!(write_json(Vec::new(), &[summary("a\rb", 0.0)]).is_ok());
    }

    #[test]
    fn reading_names_the_line_of_each_problem() {
        let good = csv(&[summary("T01", 1.0)]);
        let row = good.lines().nth(1).unwrap().to_string();
        let h = csv_header();
        assert_eq!(
            read("").unwrap_err().to_string(),
            format!("s.csv:1: expected the header {h}, found end of file")
        );
        assert_eq!(
            read("record,hic\n").unwrap_err().to_string(),
            format!("s.csv:1: expected the header {h}, found \"record,hic\"")
        );
        let short = format!("# comment\n{h}\n\nT01,1,2\n");
        assert_eq!(
            read(&short).unwrap_err().to_string(),
            format!("s.csv:4: expected 19 numbers ({h}), found 3")
        );
        let nan = format!("{h}\n{row}\n{}\n", row.replace(",1.25,", ",NaN,"));
        assert_eq!(
            read(&nan).unwrap_err().to_string(),
            "s.csv:3: field 3: expected a finite number, found \"NaN\""
        );
        let word = format!("{h}\n{}\n", row.replace(",5.25", ",lots"));
        assert_eq!(
            read(&word).unwrap_err().to_string(),
            "s.csv:2: field 19: expected a number, found \"lots\""
        );
    }

    proptest! {
        #[test]
        fn csv_round_trips_bit_identical(
            vals in prop::collection::vec(
                any::<u64>().prop_map(f64::from_bits).prop_filter("finite", |v| v.is_finite()),
                18),
            record in "[ -~]{0,20}",
        ) {
            let mut v = [0.0; VALUES];
            v.copy_from_slice(&vals);
            let s = from_values(record, &v);
            let text = csv(std::slice::from_ref(&s));
            let back = read(&text).unwrap();
            prop_assert_eq!(back.len(), 1);
            // A record of blanks only is read as it was (the csv crate
            // keeps a field's blanks).
            prop_assert_eq!(&back[0].record, &s.record);
            for (a, b) in back[0].values().iter().zip(s.values().iter()) {
                prop_assert_eq!(a.to_bits(), b.to_bits());
            }
        }

        #[test]
        fn random_text_never_panics(text in "\\PC{0,300}") {
            if let Err(e) = read(&text) {
                prop_assert!(e.to_string().starts_with("s.csv:"));
            }
        }
    }
}
