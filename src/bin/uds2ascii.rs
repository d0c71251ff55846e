//! `uds2ascii`: an NHTSA UDS-1992 signal file to ASCII, the report's
//! UDS2ASCII (Appendix I). The reading is `nap_io::uds`; this is glue.
//!
//! The tool is `nap::tools::uds2ascii` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::uds2ascii::main()
}
