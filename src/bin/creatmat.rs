//! creatmat: error-term matrix -> system matrices (the report's CREATMAT,
//! Appendix G).
//!
//! The tool is `nap::tools::creatmat` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::creatmat::main()
}
