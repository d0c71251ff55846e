//! nap9: nine raw accelerometer channels -> the package's six outputs (the
//! combination A1-17..A1-19 and Appendix A3, `nap_core::nine`), written as
//! the 7-column experimental file that naplab and napfld read. Reading,
//! units, the time base and the streaming are `nap_io::channels`; this is
//! glue.
//!
//! The tool is `nap::tools::nap9` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::nap9::main()
}
