//! napcal: laboratory calibration of the package's 78 system coefficients
//! (Section 3.3, Appendix B Section 3, Table 3-1). The report describes the
//! tests but ships no program to solve for the coefficients; this is it.
//!
//! The tool is `nap::tools::napcal` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::napcal::main()
}
