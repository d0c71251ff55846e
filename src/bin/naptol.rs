//! naptol: sensor tolerances -> the mean and covariance of the 78 system
//! coefficients (Appendix A Section 3 carried to every coefficient). The math
//! is `nap_core::uncertainty`, the file `nap_io::covariance`.
//!
//! The tool is `nap::tools::naptol` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::naptol::main()
}
