//! The error-term file of Appendix E (docs/FORMATS.md, "Error-term file").
//!
//! ```text
//! * ERTERM003.DAT                      <- comments: `*` or `#`, blank lines
//! 0,0.001,0.1,1.5                      <- STIME, DTIME, FTIME, R
//! 0,0,0,0,-.025,-.025,0                <- E010 E011 E012 E013 S011 S012 S013
//! ...                                  <- eight more rows: 02 03 12 13 21 23 31 32
//! ```
//!
//! The header may also carry three moment arms, `STIME, DTIME, FTIME, R1, R2,
//! R3`, for a package whose arms differ (the report's files all have one R).
//! Comments may stand anywhere, also after the data: the report printed its
//! comment blocks after the numbers (see testdata/erterm/PROVENANCE.md).
//!
//! STIME, DTIME and FTIME are only the defaults of naplab's `--start`, `--dt`
//! and `--end`, so any finite values are accepted, except that DTIME must be
//! positive (a default step of zero or less could never make a run) and
//! FTIME not before STIME (a run that ends before it starts).
//!
//! **Other layouts** ([`read_error_terms_for`]): the same seven columns, one
//! row per sensor in the layout's order; the header gives STIME, DTIME,
//! FTIME and then the layout's arms: for 3-3-3 one radius, for 3-2-1 one R
//! or the two arms on x and y, for a layout file none (its positions are
//! fixed). docs/FORMATS.md has the rows of each layout.
//!
//! A comment line `* layout NAME` (or `# layout NAME`) anywhere in the file
//! says which layout its rows are for; read for another layout the file is
//! refused (nine rows of a 3-3-3 package read as a 3-2-2-2 one would give
//! wrong answers without a word). nap writes it for every layout but the
//! 3-2-2-2, whose files, the report's, carry none; a file without it is
//! taken for the layout asked.

use crate::error::{FormatError, ParseError};
use crate::numbers::{parse_numbers_into, parse_row, write_row, LineReader};
use crate::output::{display_name, open_input};
use nap_core::layout::Builtin;
use nap_core::{Arms, ErrorTerms, Layout};
use std::io::{self, BufRead, Write};

/// The header's arms as a layout takes them, from the `n` numbers after
/// STIME, DTIME, FTIME; `None` if the layout takes no such count.
fn arms_of(layout: &Layout, h: &[f64], n: usize) -> Option<(Arms, [&'static str; 3])> {
    if !layout.arm_counts().contains(&n) {
        return None;
    }
    Some(match (layout.builtin_kind(), n) {
        (_, 0) => (Arms::equal(1.0), ["R"; 3]),
        (Some(Builtin::Six321), 2) => (Arms([h[3], h[4], h[4]]), ["R1", "R2", "R2"]),
        (_, 1) => (Arms::equal(h[3]), ["R"; 3]),
        _ => (Arms([h[3], h[4], h[5]]), ["R1", "R2", "R3"]),
    })
}

/// The header a layout takes, for messages.
fn header_words(layout: &Layout) -> String {
    let forms: Vec<String> = layout
        .arm_counts()
        .iter()
        .map(|&n| {
            let arms = match (layout.builtin_kind(), n) {
                (_, 0) => "",
                (Some(Builtin::Coplanar333), _) => ", R (the radius)",
                (_, 1) => ", R",
                (_, 2) => ", R1, R2",
                _ => ", R1, R2, R3",
            };
            format!("{} (STIME, DTIME, FTIME{arms})", 3 + n)
        })
        .collect();
    forms.join(" or ")
}

/// Reads an error-term file.
///
/// ```
/// let text = "* perfect\n0, 0.001, 0.1, 1.5\n".to_string() + &"0,0,0,0,0,0,0\n".repeat(9);
/// let e = nap_io::read_error_terms(text.as_bytes(), "ERTERM000.DAT").unwrap();
/// assert_eq!(e.arms.0, [1.5; 3]);
/// ```
pub fn read_error_terms(r: impl BufRead, name: &str) -> Result<ErrorTerms, FormatError> {
    read_error_terms_for(r, name, &Layout::nap_3222())
}

/// Reads an error-term file of a package of `layout` (module docs).
pub fn read_error_terms_for(
    r: impl BufRead,
    name: &str,
    layout: &Layout,
) -> Result<ErrorTerms, FormatError> {
    let mut lines = LineReader::new(r, name);
    let nap = layout.is_nap_3222();
    let mut tag = TagCheck::new(layout);
    if !tag.next_data_line(&mut lines)? {
        let expected = if nap {
            "the header line STIME, DTIME, FTIME, R".to_string()
        } else {
            format!("the header line of {}", header_words(layout))
        };
        return Err(lines.error(ParseError::UnexpectedEof { expected }));
    }
    let mut h = [0.0; 6];
    let n = parse_numbers_into(lines.text(), &mut h).map_err(|k| lines.error(k))?;
    let Some((arms, arm_names)) = n.checked_sub(3).and_then(|k| arms_of(layout, &h, k)) else {
        return Err(lines.error(if nap {
            ParseError::HeaderCount { found: n }
        } else {
            ParseError::LayoutHeaderCount {
                layout: layout.name().to_string(),
                expected: header_words(layout),
                found: n,
            }
        }));
    };
    let given = n - 3;
    for (what, &value) in arm_names.iter().zip(&arms.0).take(given) {
        if value <= 0.0 {
            return Err(lines.error(ParseError::NotPositive { what, value }));
        }
    }
    if h[1] <= 0.0 {
        return Err(lines.error(ParseError::NotPositive {
            what: "DTIME",
            value: h[1],
        }));
    }
    if h[2] < h[0] {
        return Err(lines.error(ParseError::EndBeforeStart {
            stime: h[0],
            ftime: h[2],
        }));
    }

    let count = layout.len();
    let mut rows = vec![[0.0; 7]; count];
    for (found, (row, sensor)) in rows.iter_mut().zip(layout.sensors()).enumerate() {
        if !tag.next_data_line(&mut lines)? {
            return Err(lines.error(ParseError::MissingRows {
                expected: count,
                found,
            }));
        }
        parse_row(lines.text(), row, || row_names(&sensor.label)).map_err(|k| lines.error(k))?;
    }

    if tag.next_data_line(&mut lines)? {
        let (expected, found) = if nap {
            (
                "only comments after the nine error rows".into(),
                "a tenth row".into(),
            )
        } else {
            (
                format!(
                    "only comments after the {count} error rows of layout {}",
                    layout.name()
                ),
                format!("row {}", count + 1),
            )
        };
        return Err(lines.error(ParseError::Unexpected { expected, found }));
    }
    Ok(ErrorTerms {
        stime: h[0],
        dtime: h[1],
        ftime: h[2],
        arms,
        layout: layout.clone(),
        rows,
    })
}

/// The word of a layout comment line (`* layout 3-3-3`).
const LAYOUT_TAG: &str = "layout";

/// Reads data lines while checking every comment line that names a layout
/// against the one asked for.
struct TagCheck<'a> {
    layout: &'a Layout,
}

impl<'a> TagCheck<'a> {
    fn new(layout: &'a Layout) -> Self {
        TagCheck { layout }
    }

    /// [`LineReader::next_data_line`], refusing a `layout` comment that
    /// names another layout.
    fn next_data_line<R: BufRead>(
        &mut self,
        lines: &mut LineReader<R>,
    ) -> Result<bool, FormatError> {
        while lines.next_line()? {
            let text = lines.text();
            if !crate::numbers::is_comment_or_blank(text) {
                return Ok(true);
            }
            let body = text.trim_start().trim_start_matches(['*', '#']).trim();
            let mut words = body.split_whitespace();
            if words.next() == Some(LAYOUT_TAG) {
                if let (Some(named), None) = (words.next(), words.next()) {
                    if named != self.layout.name() {
                        return Err(lines.error(ParseError::Unexpected {
                            expected: format!(
                                "the error terms of a {} package",
                                self.layout.name()
                            ),
                            found: format!(
                                "a file for layout {named} (give --layout {named}, or the file \
                                 of this package)"
                            ),
                        }));
                    }
                }
            }
        }
        Ok(false)
    }
}

/// The comment line that says which layout an error file is for (none for
/// the 3-2-2-2, whose files are the report's).
pub fn layout_comment(layout: &Layout) -> Option<String> {
    (!layout.is_nap_3222()).then(|| format!("{LAYOUT_TAG} {}", layout.name()))
}

/// The names of a sensor's seven values, e.g. `E120 E121 E122 E123 S121
/// S122 S123` (a two-digit label, the report's names), or `a1:E0 ... a1:S3`,
/// for messages.
pub(crate) fn row_names(label: &str) -> String {
    let report = label.len() == 2 && label.bytes().all(|b| b.is_ascii_digit());
    let name = |letter: char, k: usize| {
        if report {
            format!("{letter}{label}{k}")
        } else {
            format!("{label}:{letter}{k}")
        }
    };
    [
        name('E', 0),
        name('E', 1),
        name('E', 2),
        name('E', 3),
        name('S', 1),
        name('S', 2),
        name('S', 3),
    ]
    .join(" ")
}

/// [`read_error_terms`] of a file, `-` being stdin.
pub fn read_error_terms_path(path: &str) -> Result<ErrorTerms, FormatError> {
    read_error_terms_path_for(path, &Layout::nap_3222())
}

/// [`read_error_terms_for`] of a file, `-` being stdin.
pub fn read_error_terms_path_for(path: &str, layout: &Layout) -> Result<ErrorTerms, FormatError> {
    let name = display_name(path, true);
    let r = open_input(path).map_err(|e| FormatError::io(&name, e))?;
    read_error_terms_for(r, &name, layout)
}

/// Writes an error-term file: each comment as a `* ` line, the header (the
/// 4-value form when the arms are equal, else the 6-value form; for another
/// layout its arms, none for a layout file), then the rows; numbers in
/// shortest round-trip form separated by `, `.
pub fn write_error_terms<S: AsRef<str>>(
    mut w: impl Write,
    e: &ErrorTerms,
    comments: &[S],
) -> io::Result<()> {
    for c in comments {
        // A comment with line breaks stays a comment on every line.
        for line in c.as_ref().lines() {
            writeln!(w, "* {line}")?;
        }
    }
    if let Some(tag) = layout_comment(&e.layout) {
        writeln!(w, "* {tag}")?;
    }
    let a = e.arms.0;
    match e.layout.builtin_kind() {
        None => write_row(&mut w, &[e.stime, e.dtime, e.ftime], ", ")?,
        Some(Builtin::Coplanar333) => write_row(&mut w, &[e.stime, e.dtime, e.ftime, a[0]], ", ")?,
        Some(Builtin::Six321) if a[0] != a[1] => {
            write_row(&mut w, &[e.stime, e.dtime, e.ftime, a[0], a[1]], ", ")?
        }
        Some(Builtin::Six321) => write_row(&mut w, &[e.stime, e.dtime, e.ftime, a[0]], ", ")?,
        Some(Builtin::Nap3222) if e.arms.is_equal() => {
            write_row(&mut w, &[e.stime, e.dtime, e.ftime, a[0]], ", ")?
        }
        Some(Builtin::Nap3222) => {
            write_row(&mut w, &[e.stime, e.dtime, e.ftime, a[0], a[1], a[2]], ", ")?
        }
    }
    for row in &e.rows {
        write_row(&mut w, row, ", ")?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::finite;
    use proptest::prelude::*;

    const ERTERM003: &str = "\
# ERTERM003.DAT
* MATRIX WITH UNCERTAINTY IN SEISMIC CENTER LOCATIONS

0,0.001,0.1,1.5
0,0,0,0,-.025,-.025,0
0,0,0,0,-.025,-.025,0
0,0,0,0,-.025,0,-.025
0,0,0,0,.025,-.025,0
0,0,0,0,.025,0,-.025
0,0,0,0,-.025,.025,0
0,0,0,0,-.025,0,-.025
0,0,0,0,-.025,-.025,0
0,0,0,0,-.025,-.025,0
";

    fn err(text: &str) -> String {
        read_error_terms(text.as_bytes(), "e.dat")
            .unwrap_err()
            .to_string()
    }

    /// ERTERM003 with line `n` (1-based) replaced by `with`.
    fn edit(n: usize, with: &str) -> String {
        let mut l: Vec<&str> = ERTERM003.lines().collect();
        l[n - 1] = with;
        l.join("\n") + "\n"
    }

    #[test]
    fn reads_the_report_file() {
        let e = read_error_terms(ERTERM003.as_bytes(), "e.dat").unwrap();
        assert_eq!((e.stime, e.dtime, e.ftime), (0.0, 0.001, 0.1));
        assert_eq!(e.arms, Arms::equal(1.5));
        assert_eq!(e.rows[3], [0.0, 0.0, 0.0, 0.0, 0.025, -0.025, 0.0]);
        assert_eq!(e.s(1, 2, 1), 0.025);
        assert_eq!(e.s(3, 2, 2), -0.025);
    }

    #[test]
    fn reads_the_testdata_files() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata/erterm");
        let mut n = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().is_some_and(|x| x == "DAT") {
                read_error_terms_path(p.to_str().unwrap()).unwrap();
                n += 1;
            }
        }
        assert_eq!(n, 19);
    }

    #[test]
    fn six_value_header_gives_three_arms() {
        let t = edit(4, "0 1e-3 0.1 1.5 2 2.5");
        let e = read_error_terms(t.as_bytes(), "e").unwrap();
        assert_eq!(e.arms, Arms([1.5, 2.0, 2.5]));
    }

    #[test]
    fn comments_after_the_data_are_fine() {
        let t = ERTERM003.to_string() + "* trailing remark\n\n# another\n";
        assert!(read_error_terms(t.as_bytes(), "e").is_ok());
    }

    #[test]
    fn short_and_long_rows() {
        assert_eq!(
            err(&edit(8, "0,0,0,0,.025,-.025")),
            "e.dat:8: expected 7 numbers (E120 E121 E122 E123 S121 S122 S123), found 6"
        );
        assert!(err(&edit(13, "0,0,0,0,-.025,-.025,0,1")).starts_with("e.dat:13: expected 7"));
    }

    #[test]
    fn tenth_row() {
        let t = ERTERM003.to_string() + "* c\n0,0,0,0,0,0,0\n";
        assert_eq!(
            err(&t),
            "e.dat:15: expected only comments after the nine error rows, found a tenth row"
        );
    }

    #[test]
    fn too_few_rows_reported_where_input_ends() {
        let t: String = ERTERM003
            .lines()
            .take(9)
            .map(|l| format!("{l}\n"))
            .collect();
        assert_eq!(err(&t), "e.dat:9: expected 9 error rows, found 5");
    }

    #[test]
    fn empty_file_and_comments_only() {
        assert_eq!(
            err(""),
            "e.dat:1: expected the header line STIME, DTIME, FTIME, R, found end of file"
        );
        assert!(err("* a\n* b\n\n").starts_with("e.dat:3: expected the header line"));
    }

    #[test]
    fn words_nan_and_inf() {
        assert_eq!(
            err(&edit(6, "0,0,0,zero,-.025,-.025,0")),
            "e.dat:6: field 4: expected a number, found \"zero\""
        );
        assert!(err(&edit(7, "0,0,NaN,0,0,0,0")).starts_with("e.dat:7: field 3: expected a finite"));
        assert!(err(&edit(4, "0,0.001,inf,1.5")).starts_with("e.dat:4: field 3: expected a finite"));
        assert!(err(&edit(5, "0,0,1e999,0,0,0,0"))
            .starts_with("e.dat:5: field 3: expected a number within"));
    }

    #[test]
    fn header_problems() {
        assert_eq!(
            err(&edit(4, "0,0.001,0.1")),
            "e.dat:4: expected 4 numbers (STIME, DTIME, FTIME, R) or 6 (STIME, DTIME, FTIME, \
             R1, R2, R3), found 3"
        );
        assert_eq!(
            err(&edit(4, "0,0.001,0.1,0")),
            "e.dat:4: expected R > 0, found 0"
        );
        assert_eq!(
            err(&edit(4, "0,0.001,0.1,-1.5")),
            "e.dat:4: expected R > 0, found -1.5"
        );
        assert_eq!(
            err(&edit(4, "0,0.001,0.1,1,-2,1")),
            "e.dat:4: expected R2 > 0, found -2"
        );
        assert_eq!(
            err(&edit(4, "0,0,0.1,1.5")),
            "e.dat:4: expected DTIME > 0, found 0"
        );
        // STIME and FTIME are defaults only: any finite values pass, as
        // long as the run they describe does not end before it starts.
        assert_eq!(
            err(&edit(4, "5,0.01,-3,1.5")),
            "e.dat:4: expected FTIME >= STIME, found FTIME -3 before STIME 5"
        );
        assert!(read_error_terms(edit(4, "-5,0.01,-3,1.5").as_bytes(), "e").is_ok());
        assert!(read_error_terms(edit(4, "0.1,0.01,0.1,1.5").as_bytes(), "e").is_ok());
        // A number beyond sense is quoted short, not in three hundred digits.
        assert_eq!(
            err(&edit(4, "0,-1e300,0.1,1.5")),
            "e.dat:4: expected DTIME > 0, found -1e300"
        );
    }

    #[test]
    fn binary_garbage_is_an_error_with_a_line() {
        let e = read_error_terms(&b"0,1,2,3\n\x00\xff\xfe\n"[..], "bin").unwrap_err();
        assert!(e.to_string().starts_with("bin:2: "), "{e}");
    }

    #[test]
    fn missing_file_is_an_io_error_naming_it() {
        let e = read_error_terms_path("/nonexistent/ERTERM.DAT").unwrap_err();
        assert!(matches!(e, FormatError::Io { .. }));
        assert!(
            e.to_string().starts_with("/nonexistent/ERTERM.DAT: "),
            "{e}"
        );
    }

    #[test]
    fn writes_the_report_form() {
        let e = read_error_terms(ERTERM003.as_bytes(), "e").unwrap();
        let mut out = Vec::new();
        write_error_terms(&mut out, &e, &["ERTERM003", "two\nlines"]).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[..4],
            ["* ERTERM003", "* two", "* lines", "0.0, 0.001, 0.1, 1.5"]
        );
        assert_eq!(lines[5], "0.0, 0.0, 0.0, 0.0, -0.025, -0.025, 0.0");
        assert_eq!(lines.len(), 13);
    }

    fn error_terms() -> impl Strategy<Value = ErrorTerms> {
        (
            finite(),
            1e-300..1e300f64,
            finite(),
            prop::array::uniform3(1e-300..1e300f64),
            any::<bool>(),
            prop::array::uniform9(prop::array::uniform7(finite())),
        )
            .prop_map(|(a, dtime, b, arms, equal, rows)| ErrorTerms {
                stime: a.min(b),
                dtime,
                ftime: a.max(b),
                arms: if equal {
                    Arms::equal(arms[0])
                } else {
                    Arms(arms)
                },
                layout: Layout::nap_3222(),
                rows: rows.to_vec(),
            })
    }

    #[test]
    fn other_layouts_have_their_rows_and_arms() {
        let l333 = Layout::coplanar_333();
        let rows = |n: usize| "0,0,0,0,0,0,0\n".repeat(n);
        let e = read_error_terms_for(format!("0,0.001,0.1,4\n{}", rows(9)).as_bytes(), "e", &l333)
            .unwrap();
        assert_eq!((e.arms.of(1), e.rows.len()), (4.0, 9));
        // 3-3-3 takes one radius only.
        let err = read_error_terms_for(
            format!("0,0.001,0.1,4,4,4\n{}", rows(9)).as_bytes(),
            "e",
            &l333,
        )
        .unwrap_err()
        .to_string();
        assert_eq!(
            err,
            "e:1: expected 4 (STIME, DTIME, FTIME, R (the radius)) for layout 3-3-3, found 6 numbers"
        );
        // 3-2-1: one R or the two arms, and six rows (a seventh is refused).
        let l321 = Layout::six_321();
        let e = read_error_terms_for(
            format!("0,0.001,0.1,1.5,2.5\n{}", rows(6)).as_bytes(),
            "e",
            &l321,
        )
        .unwrap();
        assert_eq!((e.arms.of(1), e.arms.of(2)), (1.5, 2.5));
        let err = read_error_terms_for(
            format!("0,0.001,0.1,1.5\n{}", rows(7)).as_bytes(),
            "e",
            &l321,
        )
        .unwrap_err()
        .to_string();
        assert_eq!(
            err,
            "e:8: expected only comments after the 6 error rows of layout 3-2-1, found row 7"
        );
        let err = read_error_terms_for(
            format!("0,0.001,0.1,1.5\n{}", rows(5)).as_bytes(),
            "e",
            &l321,
        )
        .unwrap_err()
        .to_string();
        assert_eq!(err, "e:6: expected 6 error rows, found 5");
        // The rows' names in messages are the layout's labels.
        let bad = format!("0,0.001,0.1,4\n{}0,0,0\n", rows(3));
        let err = read_error_terms_for(bad.as_bytes(), "e", &l333)
            .unwrap_err()
            .to_string();
        assert!(err.contains("E210 E211 E212 E213 S211 S212 S213"), "{err}");
    }

    #[test]
    fn a_layout_comment_must_name_the_layout_read() {
        let l333 = Layout::coplanar_333();
        let mut e = ErrorTerms::perfect_of(l333.clone(), Arms::equal(4.0));
        e.rows[3][0] = 2.5;
        let mut text = Vec::new();
        write_error_terms(&mut text, &e, &["a 3-3-3 package"]).unwrap();
        let text = String::from_utf8(text).unwrap();
        assert!(text.contains("* layout 3-3-3\n"), "{text}");
        assert_eq!(
            read_error_terms_for(text.as_bytes(), "e", &l333).unwrap(),
            e
        );
        // Nine rows of the same shape, read as a 3-2-2-2 package: refused.
        let err = read_error_terms(text.as_bytes(), "e")
            .unwrap_err()
            .to_string();
        assert_eq!(
            err,
            "e:2: expected the error terms of a 3-2-2-2 package, found a file for layout 3-3-3 \
             (give --layout 3-3-3, or the file of this package)"
        );
        // The 3-2-2-2's own files carry no such line: written as before.
        let mut plain = Vec::new();
        write_error_terms(&mut plain, &ErrorTerms::perfect(1.5), &["x"]).unwrap();
        assert!(!String::from_utf8(plain).unwrap().contains("layout"));
    }

    proptest! {
        #[test]
        fn written_file_reads_back_identical(e in error_terms()) {
            let mut out = Vec::new();
            write_error_terms(&mut out, &e, &["c"]).unwrap();
            let back = read_error_terms(&out[..], "rt").unwrap();
            // Bitwise: -0.0 must stay -0.0.
            prop_assert_eq!(format!("{back:?}"), format!("{e:?}"));
            prop_assert_eq!(back, e);
        }

        #[test]
        fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
            std::hint::black_box(read_error_terms(&bytes[..], "fuzz")).ok();
        }

        #[test]
        fn near_valid_files_never_panic(
            line in 0usize..14,
            junk in prop_oneof![Just(""), Just(","), Just("1,,2"), Just("x"), Just("1e999"),
                                Just("0 0 0"), Just("1 2 3 4 5 6 7 8"), Just("\u{0}"), Just("-0")],
        ) {
            let t = edit(line.max(1), junk);
            match read_error_terms(t.as_bytes(), "n") {
                Ok(_) => {}
                Err(e) => prop_assert!(e.to_string().starts_with("n:"), "{}", e),
            }
        }
    }
}
