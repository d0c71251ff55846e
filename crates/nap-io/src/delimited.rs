//! Logger CSV files: one channel as one column of a delimited text file
//! with a header row, as data-acquisition systems export them.
//!
//! * **Reference**: `FILE:NAME` (the column whose header is NAME) or
//!   `FILE:#K` (the K-th column, 1-based), split by [`split_spec`] (which
//!   the channel-spec parser, `crate::channels::parse_spec`, uses).
//! * **Delimiter**: given, or detected from the header row
//!   ([`detect_delimiter`]): of tab, semicolon and comma, the one that
//!   occurs most often outside double quotes; a tie goes to tab, then
//!   semicolon, then comma (a semicolon file is usually a decimal-comma
//!   locale's, whose numbers hold commas); none at all makes a one-column
//!   file.
//! * **Time**: a column named or numbered, none, or (the default) found by
//!   its header: the first column called `t`, `time` or `time` followed by
//!   a blank, `(`, `[`, `_` or `/` (`Time (s)`, `time_ms`). Its unit is
//!   given per file (default s); a unit written in the time header (`(ms)`,
//!   `[s]`) that contradicts it is an error rather than a thousandfold
//!   slip.
//! * **Units**: given per file ([`DelimitedOptions::unit`]) and applied to
//!   the column; none leaves the values as written.
//! * **Numbers**: strict as every reader here (a word, an empty field, NaN,
//!   an infinity are errors naming `file:line` and the column); with a
//!   delimiter other than the comma, a decimal comma (`1,5`) is read as
//!   `1.5`.
//! * **Text**: UTF-8 (a byte-order mark is skipped) or Windows-1252 for the
//!   header names; UTF-16 is refused with a message saying so.
//!
//! The `csv` crate splits the records (quotes, CRLF). Every row must have
//! the header's number of fields. Lines longer than
//! [`crate::numbers::MAX_LINE`] and more than
//! [`crate::isomme::MAX_SAMPLES`] rows are refused, so no file can exhaust
//! memory through one field or one column.

use crate::error::quote;
use crate::isomme::{MAX_SAMPLES, UNIFORM_SLACK};
use crate::numbers::{fmt_f64, parse_f64, MAX_LINE};
use crate::units::{Quantity, Unit};
use std::io::{self, BufRead, BufReader, Read};
use std::path::Path;
use thiserror::Error;

/// Which column of the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ColumnRef {
    /// The column with this header (exact, else ignoring case; trimmed).
    Name(String),
    /// The K-th column, 1-based.
    Index(usize),
}

impl std::fmt::Display for ColumnRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ColumnRef::Name(n) => write!(f, "{n:?}"),
            ColumnRef::Index(k) => write!(f, "#{k}"),
        }
    }
}

/// Where the time is.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum TimeColumn {
    /// Found by its header (see the module notes); none if no header
    /// matches.
    #[default]
    Auto,
    /// No time column: the caller gives the interval.
    None,
    /// This column.
    Column(ColumnRef),
}

/// How to read a file.
#[derive(Debug, Clone, PartialEq)]
pub struct DelimitedOptions {
    /// The delimiter byte; `None` detects it.
    pub delimiter: Option<u8>,
    /// The time column.
    pub time: TimeColumn,
    /// Unit of the value column, converted to the toolchain's; `None`
    /// leaves the values as written.
    pub unit: Option<Unit>,
    /// Unit of the time column (default s).
    pub time_unit: Unit,
    /// Lines to skip before the header row (a logger's preamble).
    pub skip_lines: usize,
}

impl Default for DelimitedOptions {
    fn default() -> DelimitedOptions {
        DelimitedOptions {
            delimiter: None,
            time: TimeColumn::Auto,
            unit: None,
            time_unit: Unit::S,
            skip_lines: 0,
        }
    }
}

/// One column read.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The file's display name.
    pub name: String,
    /// The column's header.
    pub header: String,
    /// Its 1-based index.
    pub index: usize,
    /// The delimiter used.
    pub delimiter: u8,
    /// The time column's header and 1-based index, if there is one.
    pub time_column: Option<(String, usize)>,
    /// The times, s (strictly increasing), if there is a time column.
    pub times: Option<Vec<f64>>,
    /// The values (converted if a unit was given).
    pub values: Vec<f64>,
    /// The unit the values were converted from.
    pub unit: Option<Unit>,
    /// Line of the first data row (row i is on line `first_line + i`).
    pub first_line: u64,
}

/// An error reading a delimited file; each names the file and, where it
/// applies, the line and column.
#[derive(Debug, Error)]
pub enum DelimitedError {
    /// The file cannot be read.
    #[error("{name}: {error}")]
    Io {
        /// The file.
        name: String,
        /// What the operating system said. Named `error`, not `source`:
        /// thiserror takes a field named `source` as the error's source, and
        /// `{:#}` then printed the reason twice ("x: No such file or
        /// directory (os error 2): No such file or directory (os error 2)").
        error: io::Error,
    },
    /// A line longer than the reader accepts.
    #[error("{name}: a line is longer than {limit} bytes (a binary file?)")]
    LineTooLong {
        /// The file.
        name: String,
        /// The limit.
        limit: usize,
    },
    /// More rows than the reader accepts.
    #[error("{name}: more than {limit} rows")]
    TooManyRows {
        /// The file.
        name: String,
        /// The limit.
        limit: u64,
    },
    /// UTF-16 text.
    #[error("{name}:1: expected UTF-8 or Windows-1252 text, found UTF-16; save the file as UTF-8")]
    Utf16 {
        /// The file.
        name: String,
    },
    /// No header row.
    #[error("{name}:{line}: expected a header row, found the end of the file")]
    NoHeader {
        /// The file.
        name: String,
        /// Line where the file ended.
        line: u64,
    },
    /// A header row but no data.
    #[error("{name}:{line}: expected data rows after the header, found none")]
    NoRows {
        /// The file.
        name: String,
        /// The header's line.
        line: u64,
    },
    /// No column of that name or number.
    #[error("{name}:{line}: no column {wanted}; the header has: {columns}")]
    NoColumn {
        /// The file.
        name: String,
        /// The header's line.
        line: u64,
        /// What was asked for.
        wanted: String,
        /// The header's names, numbered.
        columns: String,
    },
    /// Several columns of that name.
    #[error("{name}:{line}: {wanted} names several columns ({columns}); give #K")]
    Ambiguous {
        /// The file.
        name: String,
        /// The header's line.
        line: u64,
        /// What was asked for.
        wanted: String,
        /// The matching columns' numbers.
        columns: String,
    },
    /// A row with another number of fields than the header.
    #[error("{name}:{line}: expected {expected} fields (as the header), found {found}")]
    Row {
        /// The file.
        name: String,
        /// The row's line.
        line: u64,
        /// The header's count.
        expected: usize,
        /// The row's count.
        found: usize,
    },
    /// A field that is not a finite number.
    #[error("{name}:{line}: column {column} ({header:?}): expected a number, found {found:?}")]
    Value {
        /// The file.
        name: String,
        /// The row's line.
        line: u64,
        /// 1-based column.
        column: usize,
        /// The column's header.
        header: String,
        /// The field (cut).
        found: String,
    },
    /// A time that does not increase.
    #[error("{name}:{line}: column {column} ({header:?}): time {time} s does not increase (previous {previous} s)")]
    TimeNotIncreasing {
        /// The file.
        name: String,
        /// The row's line.
        line: u64,
        /// 1-based time column.
        column: usize,
        /// Its header.
        header: String,
        /// This row's time, s.
        time: String,
        /// The previous row's.
        previous: String,
    },
    /// A time not on the equally spaced grid where one is required.
    #[error("{name}:{line}: {what}")]
    NotUniform {
        /// The file.
        name: String,
        /// The row's line.
        line: u64,
        /// The time, how far off the grid, and the grid.
        what: String,
    },
    /// A time header naming a unit other than the one given.
    #[error(
        "{name}:{line}: column {column} ({header:?}) says its time is in {found}, but the time \
         unit given is {given}; give the time unit {found}"
    )]
    TimeUnit {
        /// The file.
        name: String,
        /// The header's line.
        line: u64,
        /// 1-based column.
        column: usize,
        /// The header.
        header: String,
        /// The unit the header names.
        found: &'static str,
        /// The unit given.
        given: &'static str,
    },
    /// A unit given that is not a time (for the time column).
    #[error("{name}: the time unit given, {unit}, is not a unit of time")]
    NotTimeUnit {
        /// The file.
        name: String,
        /// The unit.
        unit: &'static str,
    },
    /// What the csv reader refused (quotes, ...).
    #[error("{name}:{line}: {message}")]
    Csv {
        /// The file.
        name: String,
        /// The line.
        line: u64,
        /// What the csv reader said.
        message: String,
    },
}

/// The delimiter of a header row (see the module notes).
///
/// ```
/// use nap_io::delimited::detect_delimiter;
/// assert_eq!(detect_delimiter("time,ax,ay"), b',');
/// assert_eq!(detect_delimiter("Zeit;Kanal 1, g;Kanal 2"), b';');
/// assert_eq!(detect_delimiter("t\tax"), b'\t');
/// assert_eq!(detect_delimiter("\"a,b\";c"), b';');
/// ```
pub fn detect_delimiter(header: &str) -> u8 {
    let (mut tab, mut semi, mut comma) = (0usize, 0usize, 0usize);
    let mut quoted = false;
    for b in header.bytes() {
        match b {
            b'"' => quoted = !quoted,
            b'\t' if !quoted => tab += 1,
            b';' if !quoted => semi += 1,
            b',' if !quoted => comma += 1,
            _ => {}
        }
    }
    // Ties go to the earlier of tab, semicolon, comma.
    let best = [(b'\t', tab), (b';', semi), (b',', comma)]
        .into_iter()
        .fold(
            (b',', 0),
            |acc, (d, n)| if n > acc.1 { (d, n) } else { acc },
        );
    best.0
}

/// The fields of one line of CSV, quotes and all, as the `csv` crate splits
/// them (`None` if it finds none or the line is not well-formed CSV): for
/// the CSV files read a line at a time, napinj's summary and the
/// calibration manifest, whose lines come through [`crate::numbers::LineReader`]
/// with its comments and line numbers.
pub(crate) fn line_fields(line: &str) -> Option<csv::StringRecord> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(line.as_bytes())
        .records()
        .next()?
        .ok()
}

/// Splits `spec` as `FILE:NAME` or `FILE:#K` at one of its colons, trying
/// them from the last to the first and taking the first whose left part
/// `exists` (so a path may hold colons, `C:\data\log.csv:ax`, and so may a
/// column name, `log.csv:a:x`). `None` if no split has an existing file.
pub fn split_spec(spec: &str, exists: impl Fn(&str) -> bool) -> Option<(&str, ColumnRef)> {
    let mut end = spec.len();
    while let Some(i) = spec[..end].rfind(':') {
        let (path, col) = (&spec[..i], &spec[i + 1..]);
        if !path.is_empty() && !col.is_empty() && exists(path) {
            let col = match col.strip_prefix('#').map(str::parse::<usize>) {
                Some(Ok(k)) if k >= 1 => ColumnRef::Index(k),
                _ => ColumnRef::Name(col.to_string()),
            };
            return Some((path, col));
        }
        end = i;
    }
    None
}

/// A reader that refuses a line longer than [`MAX_LINE`] (the csv reader
/// would grow one field without bound) and drops carriage returns, so that
/// CRLF files count lines as LF files do (the csv reader's record positions
/// are off by one line after a CR).
struct LineCap<R> {
    r: R,
    run: usize,
}

impl<R: Read> Read for LineCap<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        loop {
            let n = self.r.read(buf)?;
            if n == 0 {
                return Ok(0);
            }
            let mut kept = 0;
            for i in 0..n {
                let b = buf[i];
                if b == b'\r' {
                    continue;
                }
                if b == b'\n' {
                    self.run = 0;
                } else {
                    self.run += 1;
                    if self.run > MAX_LINE {
                        return Err(io::Error::new(io::ErrorKind::InvalidData, LINE_TOO_LONG));
                    }
                }
                buf[kept] = b;
                kept += 1;
            }
            // A chunk of nothing but CRs is not the end of the input.
            if kept > 0 {
                return Ok(kept);
            }
        }
    }
}

const LINE_TOO_LONG: &str = "line too long";

/// Header text as UTF-8 if it is, else Windows-1252.
fn text_of(bytes: &[u8]) -> String {
    match std::str::from_utf8(bytes) {
        Ok(s) => s.to_string(),
        Err(_) => encoding_rs::WINDOWS_1252
            .decode_without_bom_handling(bytes)
            .0
            .into_owned(),
    }
}

/// The unit in a header's `(..)` or `[..]`, if it names a time unit.
fn header_time_unit(header: &str) -> Option<Unit> {
    let open = header.find(['(', '['])?;
    let close = header[open..].find([')', ']'])? + open;
    Unit::parse(&header[open + 1..close]).filter(|u| u.quantity == Quantity::Time)
}

fn is_time_header(h: &str) -> bool {
    let h = h.trim().to_lowercase();
    h == "t"
        || h == "time"
        || h.strip_prefix("time")
            .is_some_and(|rest| rest.starts_with([' ', '(', '[', '_', '/']))
        || h.strip_prefix('t')
            .is_some_and(|rest| rest.starts_with([' ', '(', '[']))
}

/// One data row of a column: its line, value and time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// The row's line in the file.
    pub line: u64,
    /// The column's value (converted if a unit was given).
    pub value: f64,
    /// The time column's value, s, if there is a time column.
    pub time: Option<f64>,
}

/// The bytes the csv reader reads: the header row read by hand, then the
/// rest of the file through the line cap.
type Rows<R> = io::Chain<io::Cursor<Vec<u8>>, BufReader<LineCap<R>>>;

/// A column of a delimited file read row by row (memory flat in the
/// file's length): the header row read and the columns found when it is
/// made, then [`ColumnReader::next_row`] for each data row, with the checks
/// of [`read_column`] (fields per row, numbers, increasing times, the row
/// cap).
pub struct ColumnReader<R: Read> {
    rdr: csv::Reader<Rows<R>>,
    rec: csv::ByteRecord,
    name: String,
    headers: Vec<String>,
    header_line: u64,
    col: usize,
    time_col: Option<usize>,
    delimiter: u8,
    unit: Option<Unit>,
    time_unit: Unit,
    line_no: u64,
    rows: u64,
    first_line: u64,
    prev_time: Option<f64>,
}

fn io_error(name: &str, e: io::Error) -> DelimitedError {
    if e.get_ref().is_some_and(|m| m.to_string() == LINE_TOO_LONG) {
        DelimitedError::LineTooLong {
            name: name.to_string(),
            limit: MAX_LINE,
        }
    } else {
        DelimitedError::Io {
            name: name.to_string(),
            error: e,
        }
    }
}

fn csv_error(name: &str, e: csv::Error, line: u64) -> DelimitedError {
    match e.into_kind() {
        csv::ErrorKind::Io(e) => io_error(name, e),
        other => DelimitedError::Csv {
            name: name.to_string(),
            line,
            message: format!("{other:?}"),
        },
    }
}

impl<R: Read> ColumnReader<R> {
    /// Reads the preamble and the header row of `r` (called `name` in
    /// messages) and finds column `column` and the time column.
    pub fn new(
        r: R,
        name: &str,
        column: &ColumnRef,
        opts: &DelimitedOptions,
    ) -> Result<ColumnReader<R>, DelimitedError> {
        if opts.time_unit.quantity != Quantity::Time {
            return Err(DelimitedError::NotTimeUnit {
                name: name.to_string(),
                unit: opts.time_unit.name,
            });
        }
        let mut br = BufReader::new(LineCap { r, run: 0 });
        // The preamble and the header row, read by hand to find the delimiter.
        let mut line_no: u64 = 0;
        let mut head = Vec::new();
        loop {
            head.clear();
            let n = br
                .read_until(b'\n', &mut head)
                .map_err(|e| io_error(name, e))?;
            if n == 0 {
                return Err(DelimitedError::NoHeader {
                    name: name.to_string(),
                    line: line_no.max(1),
                });
            }
            line_no += 1;
            if line_no == 1 {
                if head.starts_with(b"\xff\xfe") || head.starts_with(b"\xfe\xff") {
                    return Err(DelimitedError::Utf16 {
                        name: name.to_string(),
                    });
                }
                if head.starts_with(b"\xef\xbb\xbf") {
                    head.drain(..3);
                }
            }
            if line_no as usize > opts.skip_lines && !head.iter().all(u8::is_ascii_whitespace) {
                break;
            }
        }
        let header_line = line_no;
        let delimiter = opts
            .delimiter
            .unwrap_or_else(|| detect_delimiter(&text_of(&head)));
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .delimiter(delimiter)
            .from_reader(io::Cursor::new(head).chain(br));
        let mut rec = csv::ByteRecord::new();
        if !rdr
            .read_byte_record(&mut rec)
            .map_err(|e| csv_error(name, e, header_line))?
        {
            return Err(DelimitedError::NoHeader {
                name: name.to_string(),
                line: header_line,
            });
        }
        let headers: Vec<String> = rec.iter().map(|f| text_of(f).trim().to_string()).collect();
        let col = find_column(&headers, column, name, header_line)?;
        let time_col = match &opts.time {
            TimeColumn::None => None,
            TimeColumn::Column(c) => Some(find_column(&headers, c, name, header_line)?),
            TimeColumn::Auto => {
                (0..headers.len()).find(|&i| i != col && is_time_header(&headers[i]))
            }
        };
        if let Some(t) = time_col {
            if let Some(u) = header_time_unit(&headers[t]) {
                if u != opts.time_unit {
                    return Err(DelimitedError::TimeUnit {
                        name: name.to_string(),
                        line: header_line,
                        column: t + 1,
                        header: headers[t].clone(),
                        found: u.name,
                        given: opts.time_unit.name,
                    });
                }
            }
        }
        Ok(ColumnReader {
            rdr,
            rec,
            name: name.to_string(),
            headers,
            header_line,
            col,
            time_col,
            delimiter,
            unit: opts.unit,
            time_unit: opts.time_unit,
            line_no,
            rows: 0,
            first_line: 0,
            prev_time: None,
        })
    }

    /// The headers of every column.
    pub fn headers(&self) -> &[String] {
        &self.headers
    }

    /// The line of the header row.
    pub fn header_line(&self) -> u64 {
        self.header_line
    }

    /// The column's header.
    pub fn header(&self) -> &str {
        &self.headers[self.col]
    }

    /// The column's 1-based index.
    pub fn index(&self) -> usize {
        self.col + 1
    }

    /// The delimiter used.
    pub fn delimiter(&self) -> u8 {
        self.delimiter
    }

    /// The time column's header and 1-based index, if there is one.
    pub fn time_column(&self) -> Option<(String, usize)> {
        self.time_col.map(|t| (self.headers[t].clone(), t + 1))
    }

    /// The unit the values are converted from.
    pub fn unit(&self) -> Option<Unit> {
        self.unit
    }

    /// Line of the first data row (0 before it is read).
    pub fn first_line(&self) -> u64 {
        self.first_line
    }

    /// Rows read so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    fn number(&self, field: &[u8], line: u64, c: usize) -> Result<f64, DelimitedError> {
        let text = String::from_utf8_lossy(field);
        let t = text.trim();
        // With a delimiter other than the comma, a decimal comma is a point.
        let decimal_comma = self.delimiter != b',';
        let parsed = parse_f64(t).or_else(|e| {
            if decimal_comma && t.matches(',').count() == 1 && !t.contains('.') {
                parse_f64(&t.replace(',', "."))
            } else {
                Err(e)
            }
        });
        parsed.map_err(|_| DelimitedError::Value {
            name: self.name.clone(),
            line,
            column: c + 1,
            header: self.headers[c].clone(),
            found: quote(t),
        })
    }

    /// The next data row; `Ok(None)` at the end of the file (no data row at
    /// all is [`DelimitedError::NoRows`]).
    pub fn next_row(&mut self) -> Result<Option<Row>, DelimitedError> {
        // Line numbers: csv counts from the header row as its line 1.
        let offset = self.header_line - 1;
        loop {
            let more = self
                .rdr
                .read_byte_record(&mut self.rec)
                .map_err(|e| csv_error(&self.name, e, self.line_no + 1))?;
            if !more {
                if self.rows == 0 {
                    return Err(DelimitedError::NoRows {
                        name: self.name.clone(),
                        line: self.header_line,
                    });
                }
                return Ok(None);
            }
            let line = self
                .rec
                .position()
                .map_or(self.line_no + 1, |p| p.line() + offset);
            self.line_no = line;
            if self.rec.len() == 1
                && self
                    .rec
                    .get(0)
                    .is_some_and(|f| f.iter().all(u8::is_ascii_whitespace))
                && self.headers.len() > 1
            {
                // A blank line (the csv reader skips truly empty ones).
                continue;
            }
            if self.rec.len() != self.headers.len() {
                return Err(DelimitedError::Row {
                    name: self.name.clone(),
                    line,
                    expected: self.headers.len(),
                    found: self.rec.len(),
                });
            }
            if self.rows >= MAX_SAMPLES {
                return Err(DelimitedError::TooManyRows {
                    name: self.name.clone(),
                    limit: MAX_SAMPLES,
                });
            }
            if self.first_line == 0 {
                self.first_line = line;
            }
            let v = self.number(self.rec.get(self.col).unwrap_or(b""), line, self.col)?;
            let value = self.unit.map_or(v, |u| u.to_toolchain(v));
            let time = match self.time_col {
                None => None,
                Some(tc) => {
                    let t = self.time_unit.to_toolchain(self.number(
                        self.rec.get(tc).unwrap_or(b""),
                        line,
                        tc,
                    )?);
                    if let Some(prev) = self.prev_time {
                        if t <= prev {
                            return Err(DelimitedError::TimeNotIncreasing {
                                name: self.name.clone(),
                                line,
                                column: tc + 1,
                                header: self.headers[tc].clone(),
                                time: fmt_f64(t),
                                previous: fmt_f64(prev),
                            });
                        }
                    }
                    self.prev_time = Some(t);
                    Some(t)
                }
            };
            self.rows += 1;
            return Ok(Some(Row { line, value, time }));
        }
    }
}

/// The index of column `c` among `headers` (exact name, else ignoring
/// case; or `#K`).
fn find_column(
    headers: &[String],
    c: &ColumnRef,
    name: &str,
    header_line: u64,
) -> Result<usize, DelimitedError> {
    let listing = || {
        headers
            .iter()
            .enumerate()
            .take(40)
            .map(|(i, h)| format!("#{} {h:?}", i + 1))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let no_column = || DelimitedError::NoColumn {
        name: name.to_string(),
        line: header_line,
        wanted: c.to_string(),
        columns: listing(),
    };
    match c {
        ColumnRef::Index(k) if (1..=headers.len()).contains(k) => Ok(k - 1),
        ColumnRef::Index(_) => Err(no_column()),
        ColumnRef::Name(n) => {
            let n = n.trim();
            let mut hits: Vec<usize> = (0..headers.len()).filter(|&i| headers[i] == n).collect();
            if hits.is_empty() {
                hits = (0..headers.len())
                    .filter(|&i| headers[i].to_lowercase() == n.to_lowercase())
                    .collect();
            }
            match hits.as_slice() {
                [one] => Ok(*one),
                [] => Err(no_column()),
                many => Err(DelimitedError::Ambiguous {
                    name: name.to_string(),
                    line: header_line,
                    wanted: c.to_string(),
                    columns: many
                        .iter()
                        .map(|i| format!("#{}", i + 1))
                        .collect::<Vec<_>>()
                        .join(", "),
                }),
            }
        }
    }
}

/// Reads column `column` of the delimited text `r`, called `name` in
/// messages.
pub fn read_column(
    r: impl Read,
    name: &str,
    column: &ColumnRef,
    opts: &DelimitedOptions,
) -> Result<Column, DelimitedError> {
    let mut rdr = ColumnReader::new(r, name, column, opts)?;
    let mut values = Vec::new();
    let mut times: Option<Vec<f64>> = rdr.time_col.map(|_| Vec::new());
    while let Some(row) = rdr.next_row()? {
        values.push(row.value);
        if let (Some(t), Some(ts)) = (row.time, times.as_mut()) {
            ts.push(t);
        }
    }
    Ok(Column {
        name: name.to_string(),
        header: rdr.header().to_string(),
        index: rdr.index(),
        delimiter: rdr.delimiter,
        time_column: rdr.time_column(),
        times,
        values,
        unit: opts.unit,
        first_line: rdr.first_line,
    })
}

/// [`read_column`] of the file at `path`.
pub fn read_column_path(
    path: &Path,
    column: &ColumnRef,
    opts: &DelimitedOptions,
) -> Result<Column, DelimitedError> {
    let name = path.display().to_string();
    let f = std::fs::File::open(path).map_err(|e| DelimitedError::Io {
        name: name.clone(),
        error: e,
    })?;
    read_column(f, &name, column, opts)
}

impl Column {
    /// The time base as first time and interval, the times checked to be
    /// equally spaced within [`UNIFORM_SLACK`] intervals; `None` without a
    /// time column (or with one row, which gives no interval).
    pub fn uniform(&self) -> Result<Option<(f64, f64)>, DelimitedError> {
        let Some(ts) = &self.times else {
            return Ok(None);
        };
        let (Some(&t0), Some(&tn)) = (ts.first(), ts.last()) else {
            return Ok(None);
        };
        if ts.len() < 2 {
            return Ok(None);
        }
        let dt = (tn - t0) / (ts.len() - 1) as f64;
        for (i, &t) in ts.iter().enumerate() {
            let off = (t - (t0 + i as f64 * dt)) / dt;
            if off.abs() > UNIFORM_SLACK {
                return Err(DelimitedError::NotUniform {
                    name: self.name.clone(),
                    line: self.first_line + i as u64,
                    what: format!(
                        "time {} s is {off:.3} intervals off the equally spaced grid (t0 = {} s, dt = {} s)",
                        fmt_f64(t),
                        fmt_f64(t0),
                        fmt_f64(dt)
                    ),
                });
            }
        }
        Ok(Some((t0, dt)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn col(text: &str, c: ColumnRef, opts: &DelimitedOptions) -> Result<Column, DelimitedError> {
        read_column(text.as_bytes(), "log.csv", &c, opts)
    }

    #[test]
    fn comma_file_by_name_and_number_with_auto_time() {
        let text = "Time (s),a0x,a0y\r\n0,1.5,-2\r\n0.0001,2.5,-3\r\n0.0002,3.5,-4\r\n";
        let o = DelimitedOptions::default();
        let a = col(text, ColumnRef::Name("a0y".into()), &o).unwrap();
        assert_eq!(a.values, vec![-2.0, -3.0, -4.0]);
        assert_eq!(a.times, Some(vec![0.0, 0.0001, 0.0002]));
        assert_eq!(a.time_column, Some(("Time (s)".into(), 1)));
        assert_eq!((a.index, a.delimiter, a.first_line), (3, b',', 2));
        let (t0, dt) = a.uniform().unwrap().unwrap();
        assert_eq!(t0, 0.0);
        assert!((dt - 0.0001).abs() < 1e-18);
        let b = col(text, ColumnRef::Index(2), &o).unwrap();
        assert_eq!(b.header, "a0x");
        assert_eq!(b.values, vec![1.5, 2.5, 3.5]);
    }

    #[test]
    fn semicolon_decimal_comma_tab_and_units() {
        let o = DelimitedOptions {
            unit: Some(Unit::G),
            time_unit: Unit::MS,
            ..Default::default()
        };
        let a = col(
            "t [ms];Kanal 1\n0;1,5\n0,1;2\n",
            ColumnRef::Name("kanal 1".into()),
            &o,
        )
        .unwrap();
        assert_eq!(a.delimiter, b';');
        assert_eq!(a.values, vec![1.5 * 386.089, 2.0 * 386.089]);
        assert_eq!(a.times, Some(vec![0.0, 0.0001]));
        let t = col(
            "time\tx\n1\t2\n2\t3\n",
            ColumnRef::Name("x".into()),
            &DelimitedOptions::default(),
        )
        .unwrap();
        assert_eq!((t.delimiter, t.values.clone()), (b'\t', vec![2.0, 3.0]));
        let none = DelimitedOptions {
            time: TimeColumn::None,
            ..Default::default()
        };
        assert_eq!(
            col("time,x\n1,2\n", ColumnRef::Index(2), &none)
                .unwrap()
                .times,
            None
        );
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let o = DelimitedOptions::default();
        let e = col("t,x\n0,1\n1,abc\n", ColumnRef::Name("x".into()), &o).unwrap_err();
        assert_eq!(
            e.to_string(),
            "log.csv:3: column 2 (\"x\"): expected a number, found \"abc\""
        );
        let e = col("t,x\n0,1\n1\n", ColumnRef::Name("x".into()), &o).unwrap_err();
        assert_eq!(
            e.to_string(),
            "log.csv:3: expected 2 fields (as the header), found 1"
        );
        let e = col("t,x\n0,1\n1,\n", ColumnRef::Name("x".into()), &o).unwrap_err();
        assert_eq!(
            e.to_string(),
            "log.csv:3: column 2 (\"x\"): expected a number, found \"\""
        );
        let e = col("t,x\n0,1\n0,2\n", ColumnRef::Name("x".into()), &o).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("log.csv:3: column 1 (\"t\"): time 0.0 s does not increase"),
            "{e}"
        );
        let e = col("t,x\n0,1\n", ColumnRef::Name("y".into()), &o).unwrap_err();
        assert_eq!(
            e.to_string(),
            "log.csv:1: no column \"y\"; the header has: #1 \"t\", #2 \"x\""
        );
        let e = col("t,x\n0,1\n", ColumnRef::Index(3), &o).unwrap_err();
        assert!(e.to_string().starts_with("log.csv:1: no column #3"), "{e}");
        let e = col("x,x\n0,1\n", ColumnRef::Name("x".into()), &o).unwrap_err();
        assert_eq!(
            e.to_string(),
            "log.csv:1: \"x\" names several columns (#1, #2); give #K"
        );
        let e = col("", ColumnRef::Index(1), &o).unwrap_err();
        assert_eq!(
            e.to_string(),
            "log.csv:1: expected a header row, found the end of the file"
        );
        let e = col("t,x\n", ColumnRef::Index(2), &o).unwrap_err();
        assert!(matches!(e, DelimitedError::NoRows { line: 1, .. }));
        let e = col("t,x\n0,nan\n", ColumnRef::Index(2), &o).unwrap_err();
        assert!(matches!(
            e,
            DelimitedError::Value {
                line: 2,
                column: 2,
                ..
            }
        ));
        // A header that says ms while the unit given is s.
        let e = col("time (ms),x\n0,1\n", ColumnRef::Index(2), &o).unwrap_err();
        assert!(e.to_string().contains("says its time is in ms"), "{e}");
        let e =
            read_column(&b"\xff\xfet\x00"[..], "u16.csv", &ColumnRef::Index(1), &o).unwrap_err();
        assert!(matches!(e, DelimitedError::Utf16 { .. }));
    }

    #[test]
    fn preamble_bom_and_cp1252_header() {
        let o = DelimitedOptions {
            skip_lines: 2,
            ..Default::default()
        };
        let text = b"\xef\xbb\xbfLogger X\nRate 10 kHz\nt;Temp \xb0C\n0;1\n1;2\n";
        let a = read_column(&text[..], "f", &ColumnRef::Name("Temp °C".into()), &o).unwrap();
        assert_eq!(a.values, vec![1.0, 2.0]);
        assert_eq!(a.first_line, 4);
        let e = read_column(
            &b"a\nt,x\n0,1\n0,bad\n"[..],
            "f",
            &ColumnRef::Index(2),
            &DelimitedOptions {
                skip_lines: 1,
                ..Default::default()
            },
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("f:4: "), "{e}");
    }

    #[test]
    fn spec_splits_at_the_colon_whose_left_part_exists() {
        let exists = |p: &str| p == "C:\\data\\log.csv" || p == "log.csv";
        assert_eq!(
            split_spec("C:\\data\\log.csv:ax", exists),
            Some(("C:\\data\\log.csv", ColumnRef::Name("ax".into())))
        );
        assert_eq!(
            split_spec("log.csv:#3", exists),
            Some(("log.csv", ColumnRef::Index(3)))
        );
        assert_eq!(
            split_spec("log.csv:a:x", exists),
            Some(("log.csv", ColumnRef::Name("a:x".into())))
        );
        assert_eq!(
            split_spec("log.csv:#0", exists),
            Some(("log.csv", ColumnRef::Name("#0".into())))
        );
        assert_eq!(split_spec("other.csv:ax", exists), None);
        assert_eq!(split_spec("log.csv:", exists), None);
    }

    #[test]
    fn overlong_line_is_refused() {
        let mut text = b"t,x\n0,".to_vec();
        text.extend(std::iter::repeat_n(b'1', MAX_LINE + 10));
        let e = read_column(
            &text[..],
            "big",
            &ColumnRef::Index(2),
            &DelimitedOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(e, DelimitedError::LineTooLong { .. }), "{e}");
    }

    proptest::proptest! {
        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..600),
                                    k in 1usize..4) {
            let o = DelimitedOptions::default();
            if let Err(e) = read_column(&bytes[..], "fuzz.csv", &ColumnRef::Index(k), &o) {
                proptest::prop_assert!(e.to_string().starts_with("fuzz.csv"), "{}", e);
            }
        }
    }

    #[test]
    fn not_uniform_times() {
        let a = col(
            "t,x\n0,1\n1,1\n3,1\n",
            ColumnRef::Index(2),
            &DelimitedOptions::default(),
        )
        .unwrap();
        let e = a.uniform().unwrap_err();
        assert!(
            e.to_string()
                .starts_with("log.csv:3: time 1.0 s is -0.333 intervals off"),
            "{e}"
        );
    }
}
