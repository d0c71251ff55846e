//! expfile: separate channel files -> the 7-column experimental input (the
//! report's EXPERFILE, Appendix J). Reading, units and the time base are
//! `nap_io::channels`; this is glue.
//!
//! The tool is `nap::tools::expfile` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::expfile::main()
}
