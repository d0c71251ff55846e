//! napcfc: CFC filtering (SAE J211-1 Appendix C, ISO 6487) of a channel
//! file, a 7-column experimental file or a trace, written back in its own
//! format. The reading, the filter and the writing are `nap_io::cfc` over
//! `nap_core::filter`; this is glue.
//!
//! The tool is `nap::tools::napcfc` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::napcfc::main()
}
