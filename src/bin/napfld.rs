//! napfld: the field correction (the report's NAPFLDEUL and NAPFLDRK,
//! Appendix D).
//!
//! The tool is `nap::tools::napfld` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::napfld::main()
}
