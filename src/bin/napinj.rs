//! napinj: head-injury criteria of corrected traces, one summary row per
//! record. Reading is `nap_io::kinematics`, the criteria
//! `nap_core::criteria`, the row `nap_io::summary`; this is glue.
//!
//! The tool is `nap::tools::napinj` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::napinj::main()
}
