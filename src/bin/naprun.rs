//! naprun: test descriptions -> corrected traces and one summary table, the
//! tests in parallel. The engine is `nap::batch`; this is glue.
//!
//! The tool is `nap::tools::naprun` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::naprun::main()
}
