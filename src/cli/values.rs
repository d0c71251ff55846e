//! The values of the flags: parsers of numbers, times, windows and lists
//! (clap's `value_parser`s, whose message is the usage error), and the
//! value enums of the flags two or more tools share, each with its
//! conversion into the libraries' type.

use clap::ValueEnum;
use nap_core::{Arms, Interp, Method, Model, Pulse, Vec3};
use nap_io::delimited::{ColumnRef, TimeColumn};
use nap_io::isomme::{Fill, IsoUnit};

/// Parses a pulse flag's SPEC (a usage error, exit 2, when it does not).
pub fn parse_pulse(s: &str) -> Result<Pulse, String> {
    Pulse::parse(s).map_err(|e| e.to_string())
}

/// Parses `--omega0 WX,WY,WZ` (rad/s).
pub fn parse_omega0(s: &str) -> Result<Vec3, String> {
    parse_three(s, "WX,WY,WZ")
}

/// Three finite numbers separated by commas; `names` says which in a
/// message.
pub fn parse_three(s: &str, names: &str) -> Result<Vec3, String> {
    let v: Vec<&str> = s.split(',').map(str::trim).collect();
    if v.len() != 3 {
        return Err(format!("expected {names} (three numbers), found '{s}'"));
    }
    let mut w = Vec3::zeros();
    for (i, x) in v.iter().enumerate() {
        w[i] = match x.parse::<f64>() {
            Ok(f) if f.is_finite() => f,
            _ => return Err(format!("'{x}' is not a finite number")),
        };
    }
    Ok(w)
}

/// Parses a finite number for a flag such as `--dt`.
pub fn parse_finite(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(f) if f.is_finite() => Ok(f),
        _ => Err(format!("'{s}' is not a finite number")),
    }
}

/// Parses a time step: a finite number > 0.
pub fn parse_step(s: &str) -> Result<f64, String> {
    let f = parse_finite(s)?;
    if f > 0.0 {
        Ok(f)
    } else {
        Err(format!("the time step must be > 0, found {s}"))
    }
}

/// Parses moment arms `R` or `R1,R2,R3` (finite, > 0).
pub fn parse_arms(s: &str) -> Result<Arms, String> {
    let v = s
        .split(',')
        .map(|x| match x.trim().parse::<f64>() {
            Ok(f) if f.is_finite() && f > 0.0 => Ok(f),
            _ => Err(format!("'{}' is not a finite number > 0", x.trim())),
        })
        .collect::<Result<Vec<f64>, String>>()?;
    match v[..] {
        [r] => Ok(Arms::equal(r)),
        [r1, r2, r3] => Ok(Arms([r1, r2, r3])),
        _ => Err(format!("expected R or R1,R2,R3, found {} numbers", v.len())),
    }
}

/// Trace layout on output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum FormatArg {
    /// Header row of lowercase names, one row per sample.
    #[default]
    Csv,
    /// The report's NAPLABG layout (Appendix C), four lines per sample.
    Report,
}

impl From<FormatArg> for nap_io::trace::TraceFormat {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Csv => nap_io::trace::TraceFormat::Csv,
            FormatArg::Report => nap_io::trace::TraceFormat::Report,
        }
    }
}

/// Interpolation of sampled input between samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum InterpArg {
    /// Cubic through the four neighbouring samples (fourth order).
    #[default]
    Cubic,
    /// Quintic through the six neighbouring samples (sixth order).
    Quintic,
    /// Straight line between neighbours (the report's EXTRAP).
    Linear,
}

impl From<InterpArg> for Interp {
    fn from(i: InterpArg) -> Self {
        match i {
            InterpArg::Cubic => Interp::Cubic,
            InterpArg::Quintic => Interp::Quintic,
            InterpArg::Linear => Interp::Linear,
        }
    }
}

/// Integration of the angular velocity in the field model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum MethodArg {
    /// Classical RK4, inputs evaluated at each stage's own time.
    #[default]
    Rk4,
    /// NAPFLDEUL: w(n+1) = w(n) + dt * wdot(n).
    Euler,
    /// NAPFLDRK as listed: RK4 with the inputs frozen at the step's end
    /// (first order; only to reproduce the report's residuals).
    Rk4Frozen,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Rk4 => Method::Rk4,
            MethodArg::Euler => Method::Euler,
            MethodArg::Rk4Frozen => Method::Rk4Frozen,
        }
    }
}

/// Which coefficient model to build from error terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum ModelArg {
    /// Rigid-body kinematics with the sensor model, nothing neglected.
    #[default]
    Exact,
    /// Appendix B Figure 2-2 repaired: angular channels to first order.
    FirstOrder,
    /// Figure 2-2 exactly as printed, slips included (reproduces CREATMAT).
    Report,
}

impl From<ModelArg> for Model {
    fn from(m: ModelArg) -> Self {
        match m {
            ModelArg::Exact => Model::Exact,
            ModelArg::FirstOrder => Model::FirstOrder,
            ModelArg::Report => Model::Report,
        }
    }
}

/// Unit of ASCII linear channels (expfile's and nap9's `--linear-units`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LinearUnits {
    /// g, x 386.089 (EXPERFILE's GC).
    #[value(name = "g")]
    G,
    /// in/s^2, as they are.
    #[value(name = "in/s2")]
    InS2,
    /// m/s^2, / 0.0254.
    #[value(name = "m/s2")]
    MS2,
}

impl LinearUnits {
    /// The channel unit it names.
    pub fn unit(self) -> nap_io::channels::Unit {
        use nap_io::channels::Unit;
        match self {
            LinearUnits::G => Unit::G,
            LinearUnits::InS2 => Unit::IN_S2,
            LinearUnits::MS2 => Unit::M_S2,
        }
    }
}

/// How NOVALUE samples of ISO-MME channels are filled (`--fill`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FillArg {
    /// A straight line in time between the valid samples either side.
    Linear,
    /// The previous valid sample.
    Hold,
}

impl From<FillArg> for Fill {
    fn from(f: FillArg) -> Fill {
        match f {
            FillArg::Linear => Fill::Linear,
            FillArg::Hold => Fill::Hold,
        }
    }
}

/// Parses a CSV delimiter: one ASCII character, or `tab`.
pub fn parse_delimiter(s: &str) -> Result<u8, String> {
    match s {
        "tab" | "\\t" | "\t" => Ok(b'\t'),
        s if s.len() == 1 && s.is_ascii() && !s.contains(['"', '\n', '\r']) => Ok(s.as_bytes()[0]),
        _ => Err(format!(
            "expected one ASCII character (`,` `;` `|` ...) or `tab`, found '{s}'"
        )),
    }
}

/// Parses a unit of time: `s`, `ms` or `us`.
pub fn parse_time_unit(s: &str) -> Result<IsoUnit, String> {
    match IsoUnit::parse(s) {
        Some(u) if u.quantity == nap_io::isomme::Quantity::Time => Ok(u),
        _ => Err(format!(
            "expected a unit of time (s, ms or us), found '{s}'"
        )),
    }
}

/// Parses a CSV time column: a header, `#K` (1-based) or `none`.
pub fn parse_time_column(s: &str) -> Result<TimeColumn, String> {
    if s == "none" {
        return Ok(TimeColumn::None);
    }
    match s.strip_prefix('#') {
        Some(k) => match k.parse::<usize>() {
            Ok(k) if k >= 1 => Ok(TimeColumn::Column(ColumnRef::Index(k))),
            _ => Err(format!("expected #K with K >= 1, found '{s}'")),
        },
        None if s.is_empty() => Err("expected a column's header, #K or none".to_string()),
        None => Ok(TimeColumn::Column(ColumnRef::Name(s.to_string()))),
    }
}

/// Parses a zero-offset window `T0,T1` (s): two finite numbers, T0 < T1
/// (`--zero`).
pub fn parse_window(s: &str) -> Result<(f64, f64), String> {
    let v: Vec<&str> = s.split(',').map(str::trim).collect();
    let [a, b] = v[..] else {
        return Err(format!("expected T0,T1 (two times in s), found '{s}'"));
    };
    let (t0, t1) = (parse_finite(a)?, parse_finite(b)?);
    if t0 < t1 {
        Ok((t0, t1))
    } else {
        Err(format!("expected T0 < T1, found {a} and {b}"))
    }
}

/// Parses a channel frequency class: a finite number > 0 (Hz).
pub fn parse_cfc(s: &str) -> Result<f64, String> {
    match parse_finite(s)? {
        v if v > 0.0 => Ok(v),
        _ => Err(format!(
            "a channel frequency class is a number > 0 (60, 180, 600, 1000), found {s}"
        )),
    }
}

/// Whose CFC design frequency (`nap_core::filter::Standard`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum StandardArg {
    /// SAE J211-1 Appendix C: design frequency 2.0775 x CFC.
    #[default]
    J211,
    /// ISO 6487: design frequency 1.25 x 5/3 x CFC (2.0833 x CFC).
    Iso6487,
}

impl From<StandardArg> for nap_core::filter::Standard {
    fn from(s: StandardArg) -> Self {
        match s {
            StandardArg::J211 => nap_core::filter::Standard::J211,
            StandardArg::Iso6487 => nap_core::filter::Standard::Iso6487,
        }
    }
}

/// How the CFC filter starts at the ends (`nap_core::filter::EndTreatment`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum EndsArg {
    /// Odd reflection over max(10 ms, 100 samples), each pass from steady
    /// state.
    #[default]
    Reflect,
    /// No padding, each pass from steady state at its first sample.
    Steady,
    /// No padding, from rest (the bare Appendix C recursion).
    Zero,
}

impl From<EndsArg> for nap_core::filter::EndTreatment {
    fn from(e: EndsArg) -> Self {
        use nap_core::filter::EndTreatment;
        match e {
            EndsArg::Reflect => EndTreatment::Reflect,
            EndsArg::Steady => EndTreatment::SteadyState,
            EndsArg::Zero => EndTreatment::Zero,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_and_classes_are_checked() {
        assert_eq!(parse_window("-0.01, 0"), Ok((-0.01, 0.0)));
        assert!(parse_window("0,0").unwrap_err().contains("T0 < T1"));
        assert!(parse_window("0").unwrap_err().contains("T0,T1"));
        assert!(parse_window("0,1,2").is_err());
        assert!(parse_window("a,1").is_err());
        assert_eq!(parse_cfc("1000"), Ok(1000.0));
        assert!(parse_cfc("0").is_err() && parse_cfc("-60").is_err() && parse_cfc("inf").is_err());
    }
}
