//! naplab: the laboratory model (the report's NAPLABG, Appendix C).
//!
//! The tool is `nap::tools::naplab` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::naplab::main()
}
