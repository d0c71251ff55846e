//! conv: one or more parameters' time histories out of a trace file (the
//! report's CONV, Appendix H).
//!
//! The values are echoed exactly: read as the trace's raw numbers (no g ->
//! in/s^2 -> g round trip) and written in shortest round-trip form, so every
//! value reads back to the f64 of the input's text.
//!
//! The tool is `nap::tools::conv` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::conv::main()
}
