//! A column of a delimited file with a header row (a logger's CSV:
//! `log.csv:a0x`, `log.csv:#3`) as a channel, read row by row by
//! [`crate::delimited::ColumnReader`]. The file states no unit: the column
//! is taken in the unit the caller gives for channels without one (as an
//! ASCII channel is). Its time column, when it has one, times the samples.

use crate::channels::stream::Parse;
use crate::channels::ChannelError;
use crate::delimited::ColumnReader;
use std::io::Read;

/// A column being read.
pub(crate) struct CsvParse<R: Read> {
    pub(crate) rows: ColumnReader<R>,
}

impl<R: Read + Send> Parse for CsvParse<R> {
    fn read(
        &mut self,
        values: &mut Vec<f64>,
        times: &mut Vec<f64>,
        want: usize,
    ) -> Result<usize, ChannelError> {
        let mut n = 0;
        while n < want {
            match self.rows.next_row()? {
                Some(row) => {
                    values.push(row.value);
                    if let Some(t) = row.time {
                        times.push(t);
                    }
                    n += 1;
                }
                None => break,
            }
        }
        Ok(n)
    }
}
