//! A column of a 7-column experimental file as a channel (`FILE:ax`,
//! `FILE:wdotx`, `FILE:#2`): the file is read by [`crate::experimental`],
//! and the column keeps the rows' times. ax, ay, az are in/s^2 and wdotx,
//! wdoty, wdotz rad/s^2, by the format.

use crate::channels::stream::Parse;
use crate::channels::{Channel, ChannelError, Source, Timing};
use crate::delimited::ColumnRef;
use crate::experimental::{ExperimentalReader, EXPERIMENTAL_NAMES};
use std::io::BufRead;

/// The index into `t ax ay az wdotx wdoty wdotz` that `column` names (a
/// name of the format, ignoring case, or `#K`, 1-based), if any.
pub fn seven_index(column: &ColumnRef) -> Option<usize> {
    match column {
        ColumnRef::Name(n) => EXPERIMENTAL_NAMES
            .iter()
            .position(|c| c.eq_ignore_ascii_case(n.trim())),
        ColumnRef::Index(k) => (1..=EXPERIMENTAL_NAMES.len()).contains(k).then(|| k - 1),
    }
}

/// The column `column` (see [`seven_index`]) of the 7-column file called
/// `name`, checked to be a value column (not `t`).
pub(crate) fn value_column(name: &str, column: &ColumnRef) -> Result<usize, ChannelError> {
    match seven_index(column) {
        Some(0) => Err(ChannelError::TimeColumn {
            name: name.to_string(),
        }),
        Some(i) => Ok(i),
        None => Err(ChannelError::NoSevenColumn {
            name: name.to_string(),
            column: column.to_string(),
        }),
    }
}

/// Column `column` (1 to 6: ax ay az wdotx wdoty wdotz) of a 7-column file
/// as a channel, timed by the file's t column.
pub fn read_seven_column(bytes: &[u8], name: &str, column: usize) -> Result<Channel, ChannelError> {
    let mut p = SevenParse::new(bytes, name, column)?;
    let (mut values, mut times) = (Vec::new(), Vec::new());
    while p.read(&mut values, &mut times, usize::MAX)? > 0 {}
    if values.is_empty() {
        return Err(ChannelError::NoSamples {
            name: name.to_string(),
        });
    }
    Ok(Channel {
        name: seven_name(name, column),
        values,
        timing: Timing::Column(times),
        source: Source::SevenColumn { column },
    })
}

/// A column's display name, `FILE:ax`.
pub(crate) fn seven_name(name: &str, column: usize) -> String {
    format!(
        "{name}:{}",
        EXPERIMENTAL_NAMES[column.min(EXPERIMENTAL_NAMES.len() - 1)]
    )
}

/// A column of a 7-column file read row by row.
pub(crate) struct SevenParse<R> {
    rows: ExperimentalReader<R>,
    /// Slot of the column in the reader's six-vector (angular first).
    slot: usize,
    name: String,
    count: usize,
}

impl<R: BufRead> SevenParse<R> {
    pub(crate) fn new(r: R, name: &str, column: usize) -> Result<SevenParse<R>, ChannelError> {
        if !(1..EXPERIMENTAL_NAMES.len()).contains(&column) {
            return Err(ChannelError::TimeColumn {
                name: name.to_string(),
            });
        }
        // The reader's rows are `[wdotx wdoty wdotz ax ay az]`.
        let slot = if column <= 3 { column + 2 } else { column - 4 };
        Ok(SevenParse {
            rows: ExperimentalReader::new(r, name, 1.0),
            slot,
            name: name.to_string(),
            count: 0,
        })
    }
}

impl<R: BufRead + Send> Parse for SevenParse<R> {
    fn read(
        &mut self,
        values: &mut Vec<f64>,
        times: &mut Vec<f64>,
        want: usize,
    ) -> Result<usize, ChannelError> {
        let mut n = 0;
        while n < want {
            match self.rows.next() {
                Some(row) => {
                    let (t, x) = row?;
                    values.push(x[self.slot]);
                    times.push(t);
                    n += 1;
                }
                None => break,
            }
        }
        self.count += n;
        if n == 0 && self.count == 0 {
            return Err(ChannelError::NoSamples {
                name: self.name.clone(),
            });
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_column_is_named_or_numbered() {
        assert_eq!(seven_index(&ColumnRef::Name("ay".into())), Some(2));
        assert_eq!(seven_index(&ColumnRef::Name("WDOTZ".into())), Some(6));
        assert_eq!(seven_index(&ColumnRef::Index(2)), Some(1));
        assert_eq!(seven_index(&ColumnRef::Index(8)), None);
        assert_eq!(seven_index(&ColumnRef::Name("bx".into())), None);
        assert_eq!(
            value_column("s.txt", &ColumnRef::Name("t".into()))
                .unwrap_err()
                .to_string(),
            "s.txt:t: the time column is not a channel; give ax, ay, az, wdotx, wdoty or wdotz"
        );
        assert_eq!(
            value_column("s.txt", &ColumnRef::Name("bx".into()))
                .unwrap_err()
                .to_string(),
            "s.txt: a 7-column file has no column \"bx\"; its columns are t ax ay az wdotx wdoty \
             wdotz (or #1 to #7)"
        );
    }

    #[test]
    fn a_column_of_a_7_column_file_reads_with_its_times() {
        let text = b"# t ax ay az wdotx wdoty wdotz\n0 1 2 3 4 5 6\n0.5 7 8 9 10 11 12\n";
        let c = read_seven_column(text, "s.txt", 2).unwrap();
        assert_eq!(c.values, vec![2.0, 8.0]);
        assert_eq!(c.timing, Timing::Column(vec![0.0, 0.5]));
        assert_eq!(c.source, Source::SevenColumn { column: 2 });
        assert_eq!(c.name, "s.txt:ay");
        let w = read_seven_column(text, "s.txt", 4).unwrap();
        assert_eq!(
            (w.values, w.name.as_str()),
            (vec![4.0, 10.0], "s.txt:wdotx")
        );
        let e = read_seven_column(b"# nothing\n", "e.txt", 1).unwrap_err();
        assert_eq!(e.to_string(), "e.txt: no samples");
    }
}
