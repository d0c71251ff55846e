//! What the tools share, one job a file: how a run ends (`run.rs`: exit
//! codes), how the command line is parsed (`usage.rs`: per-tool help and
//! flag tips, usage errors), the values of the flags (`values.rs`: parsers
//! and value enums), the flag blocks several tools flatten (`flags.rs`),
//! the bound on a run's size (`limit.rs`: `--max-samples`), a run's inputs
//! (`inputs.rs`: stdin once, the files of channel specs, gap warnings), and
//! the flags that mend a library's error (`hints.rs`: the libraries'
//! messages name none). A flag type or helper that one tool alone uses
//! lives in that tool's module, not here.
//!
//! Every item is re-exported here: a tool imports `crate::cli::{...}`.

mod flags;
mod hints;
mod inputs;
mod limit;
mod run;
mod usage;
mod values;

pub use flags::{ChannelFlags, LayoutFlag, ProcessFlags, PulseArgs, RunFlags};
pub use hints::{
    cfc_error, channel_error, coefficients, error_terms, figure_error, model_input, record_error,
    reference_error, trace, wrong_tool,
};
pub use inputs::{gap_warner, one_stdin, open_named, spec_inputs, stdin_conflict};
pub use limit::{parse_count, CapError, Capped, SampleLimit, MAX_SAMPLES};
pub use run::main_with;
pub use usage::{parse_hinted, parse_with_help, require_input, usage_error, FlagHint};
pub use values::{
    parse_arms, parse_cfc, parse_delimiter, parse_finite, parse_omega0, parse_pulse, parse_step,
    parse_three, parse_time_column, parse_time_unit, parse_window, EndsArg, FillArg, FormatArg,
    InterpArg, LinearUnits, MethodArg, ModelArg, StandardArg,
};
