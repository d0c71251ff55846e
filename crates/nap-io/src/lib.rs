//! The file formats of the nap toolchain (docs/FORMATS.md): the
//! error-term file of Appendix E, the coefficient file written by creatmat,
//! trace files (csv and the report's NAPLABG layout), the 7-column
//! experimental input, NHTSA UDS-1992 files, channel files, ISO-MME tests
//! ([`isomme`]), columns of logger CSV files ([`delimited`]), test
//! descriptions ([`description`]), coefficient covariances ([`covariance`]),
//! the calibration campaign's files and report; one detection of them all
//! ([`detect()`]); and the shared plumbing: `-` for stdin/stdout, atomic output
//! files, `path:line` errors, and the threads a long record streams through
//! ([`pipeline`]). docs/ARCHITECTURE.md maps the modules.
//!
//! Readers take `impl BufRead` and a display name for messages; writers take
//! `impl Write`. Every number is written in shortest round-trip form, so it
//! reads back to the identical f64. Messages say what is wrong with a file;
//! they name no command-line flag (the tools add those).
#![deny(missing_docs)]

pub mod bands;
pub mod calib;
pub mod cfc;
pub mod channels;
pub mod coef;
pub mod covariance;
pub mod delimited;
pub mod description;
pub mod detect;
pub mod error;
pub mod erterm;
pub mod experimental;
pub mod input;
pub mod isomme;
pub mod kinematics;
pub mod layout_file;
pub mod numbers;
pub mod output;
pub mod pipeline;
pub mod record;
pub mod reference;
pub mod rewrite;
pub(crate) mod rows;
pub mod summary;
pub mod trace;
pub mod uds;
pub mod units;

pub use channels::{read_channel, read_channel_path, Channel, ChannelError, Quantity, Unit};
pub use coef::{read_coefficients, write_coefficients};
pub use detect::{detect, FileKind};
pub use error::{FormatError, ParseError};
pub use erterm::{read_error_terms, read_error_terms_path, write_error_terms};
pub use experimental::{write_experimental, ExperimentalReader, ExperimentalWriter};
pub use input::{measured_samples, true_samples, Samples};
pub use numbers::{fmt_f64, write_f64};
pub use trace::{
    file_values, sample_from_file_values, RawTraceReader, ReportHeader, TraceFormat, TraceReader,
    TraceWriter, TRACE_NAMES,
};

/// What the unit tests of several modules share.
#[cfg(test)]
pub(crate) mod testing {
    use proptest::prelude::*;

    /// Any finite f64, every bit pattern alike (subnormals, zeros of both
    /// signs, the extremes).
    pub fn finite() -> impl Strategy<Value = f64> {
        any::<u64>()
            .prop_map(f64::from_bits)
            .prop_filter("finite", |v| v.is_finite())
    }
}
