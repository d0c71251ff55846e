//! The coefficient file (docs/FORMATS.md, "Coefficient file"): creatmat's output,
//! napfld's input.
//!
//! ```text
//! # nap coefficient file                <- free comments at the top
//! # [A+I]                               <- block label
//! 1.0 0.0 0.0 0.0 0.0 0.0               <- six rows of six, blank-separated
//! ...
//!                                       <- a blank line closes the block
//! # [B]
//! ...
//! # [BI]                                <- vectors: one value per line
//! ```
//!
//! The blocks come in the report's order (CREATMAT, Appendix G): `[A+I]`,
//! `[B]`, `[BI]`, then the field forms `[C] = [A+I]^-1`, `[D] = [C][B]`,
//! `[E] = [C][BI]`.
//! Only the first three carry information; the field forms are written for
//! the reader's eyes and for tools that want them, and when a file carries
//! them they are checked against the ones recomputed from `[A+I]`, `[B]` and
//! `[BI]`, so that an edited `[A+I]` with a stale `[C]` cannot pass unnoticed.

use crate::error::{quote, FormatError, ParseError};
use crate::numbers::{fmt_f64, non_finite, parse_numbers_into, write_row, LineReader};
use nap_core::constants::FIELD_TOLERANCE;
use nap_core::{FieldMatrices, Mat6, SystemMatrices, Vec6};
use std::io::{self, BufRead, Write};

/// The six blocks, in file order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Block {
    APlusI,
    B,
    Bi,
    C,
    D,
    E,
}

impl Block {
    const ALL: [Block; 6] = [
        Block::APlusI,
        Block::B,
        Block::Bi,
        Block::C,
        Block::D,
        Block::E,
    ];

    fn label(self) -> &'static str {
        match self {
            Block::APlusI => "[A+I]",
            Block::B => "[B]",
            Block::Bi => "[BI]",
            Block::C => "[C]",
            Block::D => "[D]",
            Block::E => "[E]",
        }
    }

    /// Values per row: matrices are 6x6, vectors one value per line.
    fn cols(self) -> usize {
        match self {
            Block::Bi | Block::E => 1,
            _ => 6,
        }
    }

    /// Blocks the reader cannot do without.
    fn required(self) -> bool {
        self <= Block::Bi
    }

    /// What a field block is recomputed from, for messages.
    fn source(self) -> &'static str {
        match self {
            Block::C => "[A+I]",
            Block::D => "[A+I] and [B]",
            _ => "[A+I] and [BI]",
        }
    }

    fn from_label(s: &str) -> Option<Block> {
        Block::ALL.into_iter().find(|b| b.label() == s)
    }
}

/// Writes a coefficient file: `header` lines as `#` comments (each line of
/// each entry), then the six blocks. A value that is not finite (a `[D]` that
/// overflowed, say) is refused with `InvalidData` before anything is
/// written, since the file could not be read back.
pub fn write_coefficients<S: AsRef<str>>(
    mut w: impl Write,
    header: &[S],
    sys: &SystemMatrices,
    field: &FieldMatrices,
) -> io::Result<()> {
    let blocks: [(&str, &[f64]); 6] = [
        ("[A+I]", sys.a_plus_i.as_slice()),
        ("[B]", sys.b.as_slice()),
        ("[BI]", sys.bi.as_slice()),
        ("[C]", field.c.as_slice()),
        ("[D]", field.d.as_slice()),
        ("[E]", field.e.as_slice()),
    ];
    for (label, values) in blocks {
        if let Some(&v) = values.iter().find(|v| !v.is_finite()) {
            return Err(non_finite(&format!("an entry of {label}"), v));
        }
    }
    writeln!(
        w,
        "# nap coefficient file: blocks [A+I] [B] [BI] [C] [D] [E]"
    )?;
    for h in header {
        for line in h.as_ref().lines() {
            // A header line that looks like a block label would be read as
            // one; wrapping it in parentheses keeps it a comment.
            if line.trim_start().starts_with('[') {
                writeln!(w, "# ({line})")?;
            } else {
                writeln!(w, "# {line}")?;
            }
        }
    }
    writeln!(
        w,
        "# condition number of [A+I] (1-norm): {}",
        fmt_f64(field.condition)
    )?;
    write_matrix(&mut w, Block::APlusI, &sys.a_plus_i)?;
    write_matrix(&mut w, Block::B, &sys.b)?;
    write_vector(&mut w, Block::Bi, &sys.bi)?;
    write_matrix(&mut w, Block::C, &field.c)?;
    write_matrix(&mut w, Block::D, &field.d)?;
    write_vector(&mut w, Block::E, &field.e)?;
    w.flush()
}

fn write_matrix(w: &mut impl Write, b: Block, m: &Mat6) -> io::Result<()> {
    writeln!(w, "# {}", b.label())?;
    for i in 0..6 {
        let row: [f64; 6] = std::array::from_fn(|j| m[(i, j)]);
        write_row(w, &row, " ")?;
    }
    writeln!(w)
}

fn write_vector(w: &mut impl Write, b: Block, v: &Vec6) -> io::Result<()> {
    writeln!(w, "# {}", b.label())?;
    for x in v.iter() {
        write_row(w, &[*x], " ")?;
    }
    writeln!(w)
}

/// A block as read: its rows (vectors use column 0) and the line of its
/// label.
#[derive(Debug, Clone, Copy)]
struct Read {
    rows: [[f64; 6]; 6],
    line: u64,
}

impl Read {
    fn matrix(&self) -> Mat6 {
        Mat6::from_fn(|i, j| self.rows[i][j])
    }
    fn vector(&self) -> Vec6 {
        Vec6::from_fn(|i, _| self.rows[i][0])
    }
}

/// The block being filled.
struct Open {
    block: Block,
    read: Read,
    n: usize,
}

/// Reads a coefficient file. `[A+I]`, `[B]` and `[BI]` are required, in that
/// order, each with its exact label; `[C]`, `[D]`, `[E]` are optional but when
/// present must follow in that order and agree with the ones recomputed by
/// [`SystemMatrices::field`] within [`FIELD_TOLERANCE`]. If `[A+I]` cannot be
/// inverted the file still reads (napfld reports that when it calls
/// `field()`), and the field blocks go unchecked.
pub fn read_coefficients(r: impl BufRead, name: &str) -> Result<SystemMatrices, FormatError> {
    let mut lines = LineReader::new(r, name);
    let mut blocks: [Option<Read>; 6] = [None; 6];
    let mut open: Option<Open> = None;
    let mut last: Option<Block> = None;

    while lines.next_line()? {
        let text = lines.text().trim();
        if text.is_empty() {
            // A blank line closes the block, which must then be complete.
            if let Some(o) = open.take() {
                check_complete(&lines, &o)?;
                blocks[o.block as usize] = Some(o.read);
            }
            continue;
        }
        if let Some(rest) = text.strip_prefix('#') {
            let rest = rest.trim();
            if !rest.starts_with('[') {
                continue; // an ordinary comment, allowed anywhere
            }
            let block = Block::from_label(rest)
                .ok_or_else(|| lines.error(ParseError::UnknownBlock { found: quote(rest) }))?;
            // A label also ends a block whose closing blank line is missing.
            if let Some(o) = open.take() {
                check_complete(&lines, &o)?;
                blocks[o.block as usize] = Some(o.read);
            }
            check_order(&lines, last, block)?;
            last = Some(block);
            open = Some(Open {
                block,
                read: Read {
                    rows: [[0.0; 6]; 6],
                    line: lines.line_number(),
                },
                n: 0,
            });
            continue;
        }
        if text.starts_with('*') {
            continue;
        }
        let Some(o) = open.as_mut() else {
            return Err(lines.error(ParseError::Unexpected {
                expected: match last {
                    None => "a block label such as `# [A+I]`".to_string(),
                    Some(_) => "a block label or a blank line".to_string(),
                },
                found: "a row of numbers outside any block".into(),
            }));
        };
        let label = o.block.label();
        if o.n == 6 {
            return Err(lines.error(ParseError::Unexpected {
                expected: format!("a blank line after the six rows of {label}"),
                found: "a seventh row".into(),
            }));
        }
        let cols = o.block.cols();
        let row = &mut o.read.rows[o.n];
        let found = parse_numbers_into(text, &mut row[..cols]).map_err(|k| lines.error(k))?;
        if found != cols {
            return Err(lines.error(ParseError::WrongCount {
                expected: cols,
                found,
                what: format!("row {} of {label}", o.n + 1),
            }));
        }
        o.n += 1;
    }
    if let Some(o) = open.take() {
        check_complete(&lines, &o)?;
        blocks[o.block as usize] = Some(o.read);
    }

    let get = |b: Block| {
        blocks[b as usize].ok_or_else(|| {
            lines.error(ParseError::UnexpectedEof {
                expected: format!("block {}", b.label()),
            })
        })
    };
    let sys = SystemMatrices {
        a_plus_i: get(Block::APlusI)?.matrix(),
        b: get(Block::B)?.matrix(),
        bi: get(Block::Bi)?.vector(),
    };

    if let Ok(f) = sys.field() {
        for b in [Block::C, Block::D, Block::E] {
            let Some(read) = blocks[b as usize] else {
                continue;
            };
            let (file, want): (Vec<f64>, Vec<f64>) = match b {
                Block::C => (read.matrix().as_slice().into(), f.c.as_slice().into()),
                Block::D => (read.matrix().as_slice().into(), f.d.as_slice().into()),
                _ => (read.vector().as_slice().into(), f.e.as_slice().into()),
            };
            let by = relative_difference(&file, &want);
            if by > FIELD_TOLERANCE {
                return Err(FormatError::parse(
                    name,
                    read.line,
                    ParseError::BlockMismatch {
                        block: b.label(),
                        from: b.source(),
                        by,
                    },
                ));
            }
        }
    }
    Ok(sys)
}

/// Largest |file - want| relative to the largest |entry| of either block
/// (of `want` normally; of `file` too, so that a block recomputed as exact
/// zeros is compared with what the file claims rather than divided by 0).
fn relative_difference(file: &[f64], want: &[f64]) -> f64 {
    let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = file
        .iter()
        .zip(want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let scale = max_abs(want).max(max_abs(file));
    if diff == 0.0 {
        0.0
    } else {
        diff / scale
    }
}

fn check_complete<R: BufRead>(lines: &LineReader<R>, o: &Open) -> Result<(), FormatError> {
    if o.n == 6 {
        return Ok(());
    }
    let label = o.block.label();
    Err(lines.error(ParseError::Unexpected {
        expected: format!("6 rows in {label}"),
        found: format!("the block ending after {} rows", o.n),
    }))
}

fn check_order<R: BufRead>(
    lines: &LineReader<R>,
    last: Option<Block>,
    block: Block,
) -> Result<(), FormatError> {
    // The next block the file may hold: the one after the last, but the
    // required ones cannot be skipped.
    let next = last.map_or(0, |b| b as usize + 1);
    let ok = match Block::ALL.get(next) {
        None => false,
        Some(&n) if n.required() => block == n,
        Some(&n) => block >= n,
    };
    if ok {
        return Ok(());
    }
    let expected = match Block::ALL.get(next) {
        None => "no further block after [E]".to_string(),
        Some(&n) if n.required() => format!("block {}", n.label()),
        Some(&n) => {
            let rest: Vec<&str> = Block::ALL[n as usize..].iter().map(|b| b.label()).collect();
            format!("one of the blocks {}", rest.join(" "))
        }
    };
    Err(lines.error(ParseError::Unexpected {
        expected,
        found: format!("block {}", block.label()),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::finite;
    use proptest::prelude::*;

    fn sample_sys() -> SystemMatrices {
        let mut a = Mat6::identity();
        a[(0, 1)] = 0.0125;
        a[(3, 4)] = -0.05;
        a[(5, 0)] = 1.5;
        let mut b = Mat6::zeros();
        b[(0, 4)] = -0.025;
        b[(4, 1)] = 0.1;
        let bi = Vec6::new(0.0, 386.089, 0.0, -1.0, 0.0, 0.5);
        SystemMatrices { a_plus_i: a, b, bi }
    }

    fn written(sys: &SystemMatrices) -> String {
        let mut out = Vec::new();
        let f = sys.field().unwrap();
        write_coefficients(&mut out, &["from ERTERM003.DAT", "[odd]"], sys, &f).unwrap();
        String::from_utf8(out).unwrap()
    }

    fn err(text: &str) -> String {
        read_coefficients(text.as_bytes(), "k.coef")
            .unwrap_err()
            .to_string()
    }

    /// Line number (1-based) of the first line equal to `s`.
    fn line_of(text: &str, s: &str) -> usize {
        text.lines().position(|l| l == s).unwrap() + 1
    }

    #[test]
    fn layout() {
        let t = written(&sample_sys());
        let l: Vec<&str> = t.lines().collect();
        assert_eq!(
            l[0],
            "# nap coefficient file: blocks [A+I] [B] [BI] [C] [D] [E]"
        );
        assert_eq!(l[1], "# from ERTERM003.DAT");
        assert_eq!(l[2], "# ([odd])");
        assert!(l[3].starts_with("# condition number of [A+I] (1-norm): "));
        assert_eq!(l[4], "# [A+I]");
        assert_eq!(l[5], "1.0 0.0125 0.0 0.0 0.0 0.0");
        assert_eq!(l[10], "1.5 0.0 0.0 0.0 0.0 1.0");
        assert_eq!(l[11], "");
        assert_eq!(l[12], "# [B]");
        assert_eq!(l[20], "# [BI]");
        assert_eq!(l[21..27], ["0.0", "386.089", "0.0", "-1.0", "0.0", "0.5"]);
        assert_eq!(l[27], "");
        assert_eq!(l[28], "# [C]");
        assert_eq!(l[36], "# [D]");
        assert_eq!(l[44], "# [E]");
        assert_eq!(l.len(), 52);
        assert_eq!(l[51], "");
    }

    #[test]
    fn reads_back_identical() {
        let s = sample_sys();
        assert_eq!(read_coefficients(written(&s).as_bytes(), "k").unwrap(), s);
    }

    #[test]
    fn field_blocks_are_optional() {
        let t = written(&sample_sys());
        let cut = t.find("# [C]").unwrap();
        assert_eq!(
            read_coefficients(&t.as_bytes()[..cut], "k").unwrap(),
            sample_sys()
        );
        // Only [D]: [C] and [E] left out.
        let d = t.find("# [D]").unwrap();
        let e = t.find("# [E]").unwrap();
        let only_d = format!("{}{}", &t[..cut], &t[d..e]);
        assert!(read_coefficients(only_d.as_bytes(), "k").is_ok());
    }

    #[test]
    fn closing_blank_line_may_be_missing_at_the_end() {
        let t = written(&sample_sys());
        let t = t.trim_end();
        assert!(read_coefficients(t.as_bytes(), "k").is_ok());
    }

    #[test]
    fn stale_field_block_is_named_with_its_line() {
        let t = written(&sample_sys());
        let d = line_of(&t, "# [D]");
        // Change one entry of [D].
        let mut l: Vec<String> = t.lines().map(String::from).collect();
        l[d] = "0.0 0.0 0.0 0.0 -0.025 1.0".into();
        let bad = l.join("\n") + "\n";
        let e = err(&bad);
        assert!(
            e.starts_with(&format!(
                "k.coef:{d}: [D] disagrees with the [D] recomputed from [A+I] and [B] by 1.0e0"
            )),
            "{e}"
        );
    }

    #[test]
    fn tiny_disagreement_within_tolerance_passes() {
        let t = written(&sample_sys());
        let e = line_of(&t, "# [E]");
        let f = sample_sys().field().unwrap();
        let mut l: Vec<String> = t.lines().map(String::from).collect();
        // A thousandth of the tolerance.
        l[e] = fmt_f64(f.e[0] + 1e-3 * FIELD_TOLERANCE * f.e.amax());
        let ok = l.join("\n") + "\n";
        assert!(read_coefficients(ok.as_bytes(), "k").is_ok());
    }

    #[test]
    fn singular_matrix_still_reads_and_is_not_checked() {
        let mut s = sample_sys();
        s.a_plus_i = Mat6::zeros();
        let f = FieldMatrices {
            c: Mat6::identity(),
            d: Mat6::identity(),
            e: Vec6::zeros(),
            condition: f64::MAX,
        };
        let mut out = Vec::new();
        write_coefficients(&mut out, &[] as &[&str], &s, &f).unwrap();
        assert_eq!(read_coefficients(&out[..], "k").unwrap(), s);
    }

    #[test]
    fn structural_errors() {
        let t = written(&sample_sys());
        let ai = line_of(&t, "# [A+I]");
        let b = line_of(&t, "# [B]");
        let bi = line_of(&t, "# [BI]");
        let lines: Vec<&str> = t.lines().collect();
        let with = |n: usize, s: &str| {
            let mut l = lines.clone();
            l[n - 1] = s;
            l.join("\n") + "\n"
        };
        let without = |from: usize, to: usize| {
            let mut l = lines.clone();
            l.drain(from - 1..to);
            l.join("\n") + "\n"
        };
        assert_eq!(
            err(&with(ai + 2, "0 1 0 0 0")),
            format!(
                "k.coef:{}: expected 6 numbers (row 2 of [A+I]), found 5",
                ai + 2
            )
        );
        assert_eq!(
            err(&with(bi + 3, "1 2")),
            format!(
                "k.coef:{}: expected 1 number (row 3 of [BI]), found 2",
                bi + 3
            )
        );
        assert_eq!(
            err(&with(ai + 1, "1 0 0 NaN 0 0")),
            format!(
                "k.coef:{}: field 4: expected a finite number, found \"NaN\"",
                ai + 1
            )
        );
        assert_eq!(
            err(&with(b, "# [F]")),
            format!("k.coef:{b}: expected one of the block labels [A+I] [B] [BI] [C] [D] [E], found \"[F]\"")
        );
        assert_eq!(
            err(&with(b, "# [a+i]")),
            format!("k.coef:{b}: expected one of the block labels [A+I] [B] [BI] [C] [D] [E], found \"[a+i]\"")
        );
        // [B] removed: [BI] follows [A+I].
        assert_eq!(
            err(&without(b, bi - 1)),
            format!("k.coef:{b}: expected block [B], found block [BI]")
        );
        // A short block closed by its blank line.
        assert_eq!(
            err(&without(ai + 6, ai + 6)),
            format!(
                "k.coef:{}: expected 6 rows in [A+I], found the block ending after 5 rows",
                ai + 6
            )
        );
        // A seventh row instead of the blank line.
        assert_eq!(
            err(&with(ai + 7, "1 1 1 1 1 1")),
            format!(
                "k.coef:{}: expected a blank line after the six rows of [A+I], found a seventh row",
                ai + 7
            )
        );
        // Numbers before any label.
        assert_eq!(
            err("# hello\n1 2 3\n"),
            "k.coef:2: expected a block label such as `# [A+I]`, found a row of numbers outside any block"
        );
        // Duplicate [C].
        let c = t.find("# [C]").unwrap();
        let d = t.find("# [D]").unwrap();
        let dup = format!("{}{}", &t[..d], &t[c..]);
        let dl = line_of(&t, "# [D]");
        assert_eq!(
            err(&dup),
            format!("k.coef:{dl}: expected one of the blocks [D] [E], found block [C]")
        );
        // After [E] nothing more.
        let again = format!("{t}{}", &t[c..]);
        assert!(err(&again).contains("expected no further block after [E], found block [C]"));
    }

    #[test]
    fn missing_blocks_are_reported_where_input_ends() {
        assert_eq!(err(""), "k.coef:1: expected block [A+I], found end of file");
        let t = written(&sample_sys());
        let cut = t.find("# [BI]").unwrap();
        let n = t[..cut].lines().count();
        assert_eq!(
            err(&t[..cut]),
            format!("k.coef:{n}: expected block [BI], found end of file")
        );
    }

    #[test]
    fn garbage_is_an_error_not_a_panic() {
        let e = read_coefficients(&b"# [A+I]\n\xff\n"[..], "bin").unwrap_err();
        assert!(e.to_string().starts_with("bin:2: "), "{e}");
    }

    fn near_identity() -> impl Strategy<Value = SystemMatrices> {
        (
            prop::array::uniform32(-0.1..0.1f64),
            prop::array::uniform4(-0.1..0.1f64),
            prop::array::uniform32(-1e3..1e3f64),
            prop::array::uniform4(-1e3..1e3f64),
            prop::array::uniform6(-1e4..1e4f64),
        )
            .prop_map(|(a1, a2, b1, b2, bi)| {
                let a: Vec<f64> = a1.iter().chain(&a2).copied().collect();
                let b: Vec<f64> = b1.iter().chain(&b2).copied().collect();
                SystemMatrices {
                    a_plus_i: Mat6::identity() + Mat6::from_column_slice(&a),
                    b: Mat6::from_column_slice(&b),
                    bi: Vec6::from_column_slice(&bi),
                }
            })
    }

    fn arbitrary() -> impl Strategy<Value = SystemMatrices> {
        (
            prop::collection::vec(finite(), 36),
            prop::collection::vec(finite(), 36),
            prop::collection::vec(finite(), 6),
        )
            .prop_map(|(a, b, bi)| SystemMatrices {
                a_plus_i: Mat6::from_column_slice(&a),
                b: Mat6::from_column_slice(&b),
                bi: Vec6::from_column_slice(&bi),
            })
    }

    fn bits(s: &SystemMatrices) -> Vec<u64> {
        s.a_plus_i
            .iter()
            .chain(s.b.iter())
            .chain(s.bi.iter())
            .map(|v| v.to_bits())
            .collect()
    }

    proptest! {
        #[test]
        fn round_trip_is_bit_identical(s in near_identity()) {
            let t = written(&s);
            let back = read_coefficients(t.as_bytes(), "rt").unwrap();
            prop_assert_eq!(bits(&back), bits(&s));
        }

        #[test]
        fn round_trip_of_arbitrary_matrices(s in arbitrary()) {
            // Arbitrary bits make [A+I] singular or wild; the field blocks
            // are then whatever field() gives, or absent.
            let mut out = Vec::new();
            let zeros = FieldMatrices { c: Mat6::zeros(), d: Mat6::zeros(), e: Vec6::zeros(), condition: 0.0 };
            let f = s.field().unwrap_or(zeros);
            // [D] = [C][B] of huge entries may overflow: such a file cannot
            // be written, which is the writer's documented refusal.
            prop_assume!(write_coefficients(&mut out, &["x"], &s, &f).is_ok());
            let back = read_coefficients(&out[..], "rt").unwrap();
            prop_assert_eq!(bits(&back), bits(&s));
        }

        #[test]
        fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
            std::hint::black_box(read_coefficients(&bytes[..], "fuzz")).ok();
        }

        #[test]
        fn near_valid_files_never_panic(
            line in 0usize..52,
            junk in prop_oneof![Just(""), Just("# [C]"), Just("# [A+I]"), Just("1 2 3 4 5 6"),
                                Just("1"), Just("x"), Just("1e999"), Just("# [Q]"), Just("*")],
        ) {
            let t = written(&sample_sys());
            let mut l: Vec<&str> = t.lines().collect();
            l[line] = junk;
            let t = l.join("\n");
            match read_coefficients(t.as_bytes(), "n") {
                Ok(_) => {}
                Err(e) => prop_assert!(e.to_string().starts_with("n:"), "{}", e),
            }
        }
    }
}
