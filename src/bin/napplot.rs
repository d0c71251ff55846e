//! napplot: pictures of traces, 7-column files and channels, as SVG or PNG. The
//! reading and the chart assembly are `nap_plot::figure` (over nap-io's
//! readers); this file is the command line.
//!
//! The tool is `nap::tools::napplot` (docs/ARCHITECTURE.md: the binaries are
//! entry points; the tools are library modules, testable and linted with it).

nap::exit_on_oom!();

fn main() -> std::process::ExitCode {
    nap::tools::napplot::main()
}
