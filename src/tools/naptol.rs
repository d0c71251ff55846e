//! naptol: sensor tolerances -> the mean and covariance of the 78 system
//! coefficients (Appendix A Section 3 carried to every coefficient). The math
//! is `nap_core::uncertainty`, the file `nap_io::covariance`.

use crate::cli::{main_with, parse_arms, usage_error, LayoutFlag, ModelArg};
use anyhow::{Context, Result};
use clap::{Parser, ValueEnum};
use nap_core::uncertainty::{
    coefficient_name, first_order, monte_carlo, second_order, SensorTolerance, Tolerances,
    COEFFICIENTS,
};
use nap_core::{Arms, ErrorTerms, Layout};
use nap_io::fmt_f64;
use nap_io::output::{create_output, RunFiles};
use std::process::ExitCode;

/// Sensor tolerances -> mean, standard deviation and full covariance of the
/// 78 coefficients [A+I], [B], [BI], as a covariance file.
///
/// Each error term is an independent normal variable about its nominal value
/// (a perfect package, or --nominal): bias sigma in g, scale-factor and
/// cross-axis sigmas as fractions (0.05) or per cent (5%), location sigma in
/// inches along each axis. Cross-axis 2 is the sensitivity to the axis after
/// the sensitive one (y for an x sensor, z for y, x for z), cross-axis 3 to
/// the one after that. Coefficients come from the exact model (or --model),
/// in their own units: AA0 rad/s^2, AL0 in/s^2, AA10 rad/s^2 per in/s^2.
/// Not included: sensor noise, omega0, sample rate, correlated errors.
///
/// With --layout, the package is of that layout (e.g. `--layout 3-3-3
/// --arms 4` for Appendix A2's Table A2-4); a layout file's sensors must
/// measure along x, y or z.
#[derive(Parser, Debug)]
#[command(
    version,
    after_help = "File formats: docs/FORMATS.md (in the nap repository).\n\nExample (Appendix A's 200 g accelerometer, r = 4 in):\n  \
                  naptol --bias 1 --scale 5% --cross 3% --location 0.01 --arms 4 -o a.cov\n  \
                  naptol --bias 1 --scale 5% --cross 3% --location 0.01 --arms 4 \
                  --method monte-carlo --draws 100000 --seed 1 -o a-mc.cov"
)]
struct Args {
    /// Bias sigma of every sensor, g.
    #[arg(long, value_name = "G", default_value = "0", value_parser = parse_sigma)]
    bias: f64,
    /// Scale-factor sigma of every sensor, fraction or per cent.
    #[arg(long, value_name = "F", default_value = "0", value_parser = parse_fraction)]
    scale: f64,
    /// Both cross-axis sigmas of every sensor, fraction or per cent.
    #[arg(long, value_name = "F", default_value = "0", value_parser = parse_fraction)]
    cross: f64,
    /// Cross-axis 2 sigma (overrides --cross), fraction or per cent.
    #[arg(long, value_name = "F", value_parser = parse_fraction)]
    cross2: Option<f64>,
    /// Cross-axis 3 sigma (overrides --cross), fraction or per cent.
    #[arg(long, value_name = "F", value_parser = parse_fraction)]
    cross3: Option<f64>,
    /// Location sigma of every sensor along each axis, inches.
    #[arg(long, value_name = "IN", default_value = "0", value_parser = parse_sigma)]
    location: f64,
    /// One sensor's own sigmas, e.g. `23=1,5%,3%,3%,0.01` (the sensor's
    /// label as in an error file: for the 3-2-2-2 location+direction, 01 02
    /// 03 12 13 21 23 31 32; bias g, scale, cross2, cross3, location in).
    /// Repeatable.
    #[arg(long, value_name = "LABEL=B,S,C2,C3,L", value_parser = parse_sensor)]
    sensor: Vec<(String, SensorTolerance)>,
    /// Moment arms (inches): one for all three locations, or rho_1,rho_2,rho_3.
    /// Required unless --nominal gives them.
    #[arg(long, value_name = "R|R1,R2,R3", value_parser = parse_arms)]
    arms: Option<Arms>,
    /// Nominal error-term file (Appendix E layout, or the layout's) to vary
    /// about; its arms are used unless --arms is given. Default: a perfect
    /// package.
    #[arg(long, value_name = "FILE")]
    nominal: Option<String>,
    /// Propagation: `first-order` (J S J^T, exact Jacobian), `second-order`
    /// (adds the Hessian terms: exact for this model), `monte-carlo`.
    #[arg(long, value_enum, default_value_t = MethodArg::FirstOrder)]
    method: MethodArg,
    /// Monte Carlo draws.
    #[arg(long, default_value_t = 100_000)]
    draws: usize,
    /// Monte Carlo seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Coefficient model (as creatmat).
    #[arg(long, value_enum, default_value_t = ModelArg::Exact)]
    model: ModelArg,
    /// Output covariance file (default stdout; `-` is stdout).
    #[arg(short, long, value_name = "FILE")]
    output: Option<String>,
    #[command(flatten)]
    layout: LayoutFlag,
}

/// How to propagate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum MethodArg {
    FirstOrder,
    SecondOrder,
    MonteCarlo,
}

/// A finite number >= 0.
fn parse_sigma(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(f) if f.is_finite() && f >= 0.0 => Ok(f),
        _ => Err(format!("'{s}' is not a finite number >= 0")),
    }
}

/// A fraction (`0.05`) or a per cent (`5%`), 0 to 1: a sensitivity sigma
/// above 100 % is a per cent written without its `%`.
fn parse_fraction(s: &str) -> Result<f64, String> {
    let f = match s.trim().strip_suffix('%') {
        Some(p) => parse_sigma(p)? / 100.0,
        None => parse_sigma(s)?,
    };
    if f > 1.0 {
        return Err(format!(
            "'{s}' is above 100 %: write a fraction (0.05) or a per cent (5%)"
        ));
    }
    Ok(f)
}

/// `LABEL=B,S,C2,C3,L` (the label checked against the layout in `run`).
fn parse_sensor(s: &str) -> Result<(String, SensorTolerance), String> {
    let (label, values) = s
        .split_once('=')
        .ok_or_else(|| format!("expected LABEL=B,S,C2,C3,L, found '{s}'"))?;
    let v: Vec<&str> = values.split(',').collect();
    let [b, sc, c2, c3, l] = v[..] else {
        return Err(format!("expected 5 values B,S,C2,C3,L, found {}", v.len()));
    };
    Ok((
        label.trim().to_string(),
        SensorTolerance {
            bias_g: parse_sigma(b)?,
            scale: parse_fraction(sc)?,
            cross2: parse_fraction(c2)?,
            cross3: parse_fraction(c3)?,
            location: parse_sigma(l)?,
        },
    ))
}

/// The row of `label` in `layout`; a label the layout lacks is a usage
/// error naming the layout's labels.
fn sensor_row(layout: &Layout, label: &str) -> usize {
    match layout.sensors().iter().position(|s| s.label == label) {
        Some(row) => row,
        None => {
            let labels = layout.labels().join(" ");
            let of = if layout.is_nap_3222() {
                String::new()
            } else {
                format!(" in layout {}", layout.name())
            };
            usage_error::<Args>(format!(
                "invalid value for '--sensor <LABEL=B,S,C2,C3,L>': no sensor '{label}'{of}: one \
                 of {labels}"
            ))
        }
    }
}

fn run(args: Args) -> Result<()> {
    RunFiles::new()
        .inputs(args.nominal.as_deref())
        .output(args.output.as_deref())
        .check()?;
    let layout = args.layout.resolve()?;
    let rows: Vec<(usize, SensorTolerance)> = args
        .sensor
        .iter()
        .map(|(label, t)| (sensor_row(&layout, label), *t))
        .collect();
    let mut nominal = match &args.nominal {
        Some(path) => nap_io::erterm::read_error_terms_path_for(path, &layout)?,
        // A layout file's positions are fixed: it takes no arms.
        None if layout.arm_counts() == [0] => {
            ErrorTerms::perfect_of(layout.clone(), Arms::equal(1.0))
        }
        None => {
            let arms = args
                .arms
                .context("give the moment arms: --arms R or --arms R1,R2,R3 (or --nominal FILE)")?;
            ErrorTerms::perfect_of(layout.clone(), arms)
        }
    };
    if let Some(arms) = args.arms {
        nominal.arms = arms;
    }
    let all = SensorTolerance {
        bias_g: args.bias,
        scale: args.scale,
        cross2: args.cross2.unwrap_or(args.cross),
        cross3: args.cross3.unwrap_or(args.cross),
        location: args.location,
    };
    if args.model == ModelArg::Report && !layout.is_nap_3222() {
        anyhow::bail!(
            "--model report is Figure 2-2 as printed, the 3-2-2-2's formulas; layout {} has no \
             printed formulas (use --model exact or first-order)",
            layout.name()
        );
    }
    let mut sensors = vec![all; layout.len()];
    for (row, t) in &rows {
        sensors[*row] = *t;
    }
    let tol = Tolerances {
        sensors: sensors.clone(),
        nominal,
    };
    let model = args.model.into();
    let a = tol.nominal.arms.0.map(fmt_f64);
    let model_name = match args.model {
        ModelArg::Exact => "exact",
        ModelArg::FirstOrder => "first-order",
        ModelArg::Report => "report",
    };
    let nominal_name = args.nominal.as_deref().unwrap_or("a perfect package");
    // The 3-2-2-2's header line stays as it was; another layout's names it.
    let first = match layout.builtin_kind() {
        Some(nap_core::layout::Builtin::Nap3222) => format!(
            "nap naptol {}: model {model_name}, arms rho_1 {} rho_2 {} rho_3 {} in, nominal \
             {nominal_name}",
            env!("CARGO_PKG_VERSION"),
            a[0],
            a[1],
            a[2],
        ),
        Some(nap_core::layout::Builtin::Coplanar333) => format!(
            "nap naptol {}: layout 3-3-3, model {model_name}, radius {} in, nominal {nominal_name}",
            env!("CARGO_PKG_VERSION"),
            a[0],
        ),
        Some(nap_core::layout::Builtin::Six321) => format!(
            "nap naptol {}: layout 3-2-1, model {model_name}, arms rho_1 {} rho_2 {} in, nominal \
             {nominal_name}",
            env!("CARGO_PKG_VERSION"),
            a[0],
            a[1],
        ),
        None => format!(
            "nap naptol {}: layout {}, model {model_name}, nominal {nominal_name}",
            env!("CARGO_PKG_VERSION"),
            layout.name(),
        ),
    };
    let mut header = vec![first];
    for (s, t) in layout.sensors().iter().zip(&sensors) {
        header.push(format!(
            "sensor {}: sigma bias {} g, scale {}, cross2 {}, cross3 {}, location {} in",
            s.label,
            fmt_f64(t.bias_g),
            fmt_f64(t.scale),
            fmt_f64(t.cross2),
            fmt_f64(t.cross3),
            fmt_f64(t.location)
        ));
    }
    header.push(
        "errors independent and normal; not included: sensor noise, omega0, sample rate".into(),
    );
    let cov = match args.method {
        MethodArg::FirstOrder => {
            header.push("method: first order, J S J^T with the exact Jacobian".into());
            first_order(&tol, model)?
        }
        MethodArg::SecondOrder => {
            header.push("method: second order (exact for the quadratic coefficient model)".into());
            second_order(&tol, model)?
        }
        MethodArg::MonteCarlo => {
            let mc = monte_carlo(&tol, model, args.draws, args.seed)?;
            header.push(format!(
                "method: Monte Carlo, {} draws, seed {}; sampling error per coefficient: \
                 se(mean) se(sd)",
                mc.draws, mc.seed
            ));
            for i in 0..COEFFICIENTS {
                header.push(format!(
                    "se {} {} {}",
                    coefficient_name(i).unwrap_or_default(),
                    fmt_f64(mc.se_mean[i]),
                    fmt_f64(mc.se_sd[i])
                ));
            }
            mc.estimate
        }
    };
    // Named output: a write error says which output (`cannot write NAME`).
    let mut out = create_output(args.output.as_deref())?;
    nap_io::covariance::write_covariance(&mut out, &header, &cov)?;
    Ok(out.commit()?)
}

/// Runs the tool on the process's command line; its exit code.
pub fn main() -> ExitCode {
    main_with("naptol", || run(Args::parse()))
}
