//! The manifest of a calibration campaign (`napcal plan` writes it, `napcal
//! fit --manifest` reads it): CSV (RFC 4180 quoting, by the `csv` crate),
//! `#` comment lines first, then the header row
//! `run,test,description,frequency_hz,file` and one line per record. A
//! field holding a comma or a quote is written quoted; a description with
//! unquoted commas still reads, as all that lies between the first two
//! fields and the last two. `file` is relative to the manifest's directory.

use crate::delimited::line_fields;
use crate::error::{quote, FormatError, ParseError};
use crate::numbers::{fmt_f64, parse_f64, LineReader};
use serde::{Deserialize, Serialize};
use std::io::{self, BufRead, Write};

/// The manifest's header row.
pub const MANIFEST_HEADER: &str = "run,test,description,frequency_hz,file";

/// One record of a campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct ManifestEntry {
    /// Run name, e.g. `test3a-20rads`.
    pub run: String,
    /// Table 3-1 test, e.g. `3a` (may be empty).
    pub test: String,
    /// What the run does.
    pub description: String,
    /// Excitation frequency (Hz), 0 for a steady run.
    pub frequency_hz: f64,
    /// The record's file, relative to the manifest's directory.
    pub file: String,
}

/// A row as the file holds it: the frequency is text, written in shortest
/// round-trip form and read strictly by [`parse_f64`].
#[derive(Debug, Serialize, Deserialize)]
struct Row {
    run: String,
    test: String,
    description: String,
    frequency_hz: String,
    file: String,
}

/// A record's five fields, trimmed. A description written with unquoted
/// commas (as manifests were before they were quoted) spans several fields:
/// run and test are the first two, frequency_hz and file the last two, the
/// description all that lies between.
fn five(record: &csv::StringRecord) -> Option<csv::StringRecord> {
    let f: Vec<&str> = record.iter().collect();
    let n = f.len();
    if n < 5 {
        return None;
    }
    let description = f[2..n - 2].join(",");
    let five = [f[0], f[1], description.as_str(), f[n - 2], f[n - 1]];
    Some(five.iter().map(|x| x.trim()).collect())
}

/// Whether `test` names a test of Table 3-1 (Appendix B Section 3.1):
/// Tests 1 to 6, each with its x/y/z inputs (or, for Tests 5 and 6, its
/// three tilted planes) a, b and c; `napcal plan` writes `1a` .. `6c`.
pub fn is_test_id(test: &str) -> bool {
    matches!(test.as_bytes(), [b'1'..=b'6', b'a'..=b'c'])
}

/// Reads a manifest; every problem names `name:line`. A test must be one
/// of Table 3-1's ([`is_test_id`]) or empty, and no record file may be
/// listed twice. Lines are read as by
/// every reader of the crate (`#`/`*` comments and blank lines skipped,
/// line numbers of the file), each split by the `csv` crate.
pub fn read_manifest(r: impl BufRead, name: &str) -> Result<Vec<ManifestEntry>, FormatError> {
    let mut lines = LineReader::new(r, name);
    let mut header: Option<csv::StringRecord> = None;
    let mut out = Vec::new();
    // Each record's file and its line, to refuse a record listed twice.
    let mut files: Vec<(String, u64)> = Vec::new();
    while lines.next_data_line()? {
        let text = lines.text().trim();
        let Some(record) = line_fields(text) else {
            return Err(lines.error(ParseError::Unexpected {
                expected: format!("a row of {MANIFEST_HEADER}"),
                found: format!("{text:?}"),
            }));
        };
        let Some(header) = &header else {
            if record.iter().map(str::trim).collect::<Vec<_>>().join(",") != MANIFEST_HEADER {
                return Err(lines.error(ParseError::Unexpected {
                    expected: format!("the header {MANIFEST_HEADER}"),
                    found: format!("{text:?}"),
                }));
            }
            header = Some(record);
            continue;
        };
        let row: Row = match five(&record).map(|r| r.deserialize(Some(header))) {
            Some(Ok(row)) => row,
            _ => {
                return Err(lines.error(ParseError::Unexpected {
                    expected: format!("5 fields ({MANIFEST_HEADER})"),
                    found: record.len().to_string(),
                }))
            }
        };
        let frequency_hz = match parse_f64(&row.frequency_hz) {
            Ok(f) if f >= 0.0 => f,
            _ => {
                return Err(lines.error(ParseError::Unexpected {
                    expected: "a frequency_hz >= 0".to_string(),
                    found: format!("{:?}", row.frequency_hz),
                }))
            }
        };
        if !(row.test.is_empty() || is_test_id(&row.test)) {
            return Err(lines.error(ParseError::Unexpected {
                expected: "a Table 3-1 test 1a .. 6c (a test 1-6, an axis or plane a-c), or \
                           nothing"
                    .to_string(),
                found: format!("{:?}", quote(&row.test)),
            }));
        }
        if let Some((_, first)) = files.iter().find(|(f, _)| *f == row.file) {
            return Err(lines.error(ParseError::Unexpected {
                expected: "each record once".to_string(),
                found: format!("{:?} again (first on line {first})", quote(&row.file)),
            }));
        }
        files.push((row.file.clone(), lines.line_number()));
        out.push(ManifestEntry {
            run: row.run,
            test: row.test,
            description: row.description,
            frequency_hz,
            file: row.file,
        });
    }
    if header.is_none() {
        return Err(lines.error(ParseError::UnexpectedEof {
            expected: format!("the header {MANIFEST_HEADER}"),
        }));
    }
    Ok(out)
}

/// Writes a manifest: `comment` as `#` lines, the header, the rows.
pub fn write_manifest(
    mut w: impl Write,
    comment: &str,
    entries: &[ManifestEntry],
) -> io::Result<()> {
    for line in comment.lines() {
        writeln!(w, "# {line}")?;
    }
    let mut csv = csv::Writer::from_writer(w);
    for e in entries {
        csv.serialize(Row {
            run: e.run.clone(),
            test: e.test.clone(),
            description: e.description.clone(),
            frequency_hz: fmt_f64(e.frequency_hz),
            file: e.file.clone(),
        })?;
    }
    if entries.is_empty() {
        // The header row comes with the first record; an empty campaign
        // still gets one.
        csv.write_record(MANIFEST_HEADER.split(','))?;
    }
    csv.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(run: &str, desc: &str, f: f64) -> ManifestEntry {
        ManifestEntry {
            run: run.into(),
            test: "5a".into(),
            description: desc.into(),
            frequency_hz: f,
            file: format!("{run}.csv"),
        }
    }

    #[test]
    fn round_trip_keeps_commas_in_descriptions() {
        let v = vec![
            entry("a", "spin, tilted 30 deg", 0.0),
            entry("b", "sine", 12.5),
        ];
        let mut buf = Vec::new();
        write_manifest(&mut buf, "campaign\nsecond line", &v).unwrap();
        let text = String::from_utf8(buf.clone()).unwrap();
        assert_eq!(
            text,
            "# campaign\n# second line\nrun,test,description,frequency_hz,file\n\
             a,5a,\"spin, tilted 30 deg\",0.0,a.csv\nb,5a,sine,12.5,b.csv\n"
        );
        assert_eq!(read_manifest(&buf[..], "m").unwrap(), v);
        // Quotes in a field are doubled, blank lines and padding ignored.
        let odd = vec![entry("c", "the \"big\" one", 1e-7)];
        let mut buf = Vec::new();
        write_manifest(&mut buf, "", &odd).unwrap();
        assert_eq!(read_manifest(&buf[..], "m").unwrap(), odd);
        let padded = format!("{MANIFEST_HEADER}\n\n a , 1a , d , 2.5 , a.csv \n");
        assert_eq!(
            read_manifest(padded.as_bytes(), "m").unwrap()[0].frequency_hz,
            2.5
        );
    }

    #[test]
    fn errors_name_the_line() {
        let e = read_manifest("# c\nwrong\n".as_bytes(), "m.txt").unwrap_err();
        assert!(
            e.to_string().starts_with("m.txt:2: expected the header"),
            "{e}"
        );
        let e = read_manifest(
            format!("{MANIFEST_HEADER}\na,b,c,-1,f\n").as_bytes(),
            "m.txt",
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("m.txt:2: expected a frequency_hz"),
            "{e}"
        );
        let e = read_manifest(format!("{MANIFEST_HEADER}\na,b\n").as_bytes(), "m.txt").unwrap_err();
        assert!(
            e.to_string().starts_with("m.txt:2: expected 5 fields"),
            "{e}"
        );
        let e = read_manifest("".as_bytes(), "m.txt").unwrap_err();
        assert!(e.to_string().contains("expected the header"), "{e}");
    }

    #[test]
    fn a_test_outside_table_3_1_and_a_record_twice_are_refused() {
        for ok in ["1a", "3b", "6c"] {
            assert!(is_test_id(ok), "{ok}");
        }
        for bad in ["9z", "7a", "1d", "0a", "1", "a", "1aa", "1A", " 1a"] {
            assert!(!is_test_id(bad), "{bad}");
        }
        let e = read_manifest(
            format!("{MANIFEST_HEADER}\nr,1a,d,0,r.csv\ns,9z,d,0,s.csv\n").as_bytes(),
            "m.txt",
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "m.txt:3: expected a Table 3-1 test 1a .. 6c (a test 1-6, an axis or plane a-c), \
             or nothing, found \"9z\""
        );
        let e = read_manifest(
            format!("{MANIFEST_HEADER}\nr,1a,d,0,r.csv\n\n# x\ns,1b,d,0,r.csv\n").as_bytes(),
            "m.txt",
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "m.txt:5: expected each record once, found \"r.csv\" again (first on line 2)"
        );
        // No test at all is fine.
        let text = format!("{MANIFEST_HEADER}\nr,,d,0,r.csv\n");
        assert_eq!(read_manifest(text.as_bytes(), "m").unwrap()[0].test, "");
    }
}
