//! Layout files: a package's sensors as data (TOML), for `--layout FILE`
//! and a description's `[package] layout` (docs/FORMATS.md, "Layout
//! files").
//!
//! ```toml
//! name = "helmet-12"
//! unit = "in"                 # in or mm: required
//! [[sensor]]
//! label = "a1"                # the channel's name for nap9 --channel and in a test description
//! at = [0.0, 1.2, 0.0]
//! axis = "x"                  # x, y, z, -x, ... or [ux, uy, uz] (unit length within 1e-6)
//! kind = "accelerometer"      # default; "rate" is an angular rate sensor (w along axis, rad/s)
//! ```
//!
//! Every key is checked, with the file's line: an unknown key, a missing
//! one, a word that is not allowed, a position or axis that is not three
//! finite numbers. Words (`in`, `x`, `rate`) are taken in any case, as
//! every enumerated value of the toolchain is. The layout itself is then
//! checked by `nap_core::layout::Layout::from_sensors` (distinct labels,
//! unit axes, no two sensors alike, and a layout that determines the
//! motion, classified by its rank), whose refusal names the file.
//!
//! `--layout NAME|FILE` ([`resolve`]): a built-in name (`3-2-2-2`,
//! `3-3-3`, `3-2-1`) is the built-in; anything else is a layout file's
//! path (write `./3-3-3` for a file of that name).

use nap_core::constants::MM_PER_IN;
use nap_core::layout::{Builtin, Layout, LayoutError, SensorKind, SensorSpec, AXIS_TOLERANCE};
use nap_core::Vec3;
use serde::Deserialize;
use std::io::Read;
use std::path::Path;
use thiserror::Error;
use toml::Spanned;

/// Largest layout file read (a layout of a few hundred sensors is a few
/// tens of kB).
pub const MAX_LAYOUT_BYTES: u64 = 1 << 20;

/// Why a layout cannot be had.
#[derive(Debug, Error)]
pub enum LayoutFileError {
    /// The file cannot be read.
    #[error("{name}: {error}")]
    Io {
        /// The file.
        name: String,
        /// What failed.
        error: std::io::Error,
    },
    /// A key of the file is wrong.
    #[error("{name}:{line}: {message}")]
    Invalid {
        /// The file.
        name: String,
        /// 1-based line of the offending key.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// The sensors do not make a usable layout.
    #[error("{name}: {error}")]
    Layout {
        /// The file.
        name: String,
        /// Why.
        error: LayoutError,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: Option<Spanned<String>>,
    unit: Option<Spanned<String>>,
    comment: Option<String>,
    #[serde(default)]
    sensor: Vec<Spanned<RawSensor>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSensor {
    label: Option<Spanned<String>>,
    at: Option<Spanned<Vec<toml::Value>>>,
    axis: Option<Spanned<toml::Value>>,
    kind: Option<Spanned<String>>,
}

/// A layout from the text of a layout file called `name` in messages.
pub fn read_layout(text: &str, name: &str) -> Result<Layout, LayoutFileError> {
    let line_of = |at: usize| 1 + text[..at.min(text.len())].matches('\n').count() as u64;
    let invalid = |at: usize, message: String| LayoutFileError::Invalid {
        name: name.to_string(),
        line: line_of(at),
        message,
    };
    let raw: Raw = toml::from_str(text).map_err(|e| {
        let at = e.span().map_or(0, |s| s.start);
        invalid(
            at,
            crate::description::error::tidy_toml_message(e.message()),
        )
    })?;
    let layout_name = match &raw.name {
        Some(n) if !n.get_ref().trim().is_empty() && !n.get_ref().contains(char::is_control) => {
            n.get_ref().clone()
        }
        Some(n) => {
            return Err(invalid(
                n.span().start,
                format!("name: {:?} is not a usable name", n.get_ref()),
            ))
        }
        None => return Err(invalid(0, "name: missing (the layout's name)".into())),
    };
    if Layout::builtin(&layout_name).is_some() {
        let span = raw.name.as_ref().map_or(0, |n| n.span().start);
        return Err(invalid(
            span,
            format!(
                "name: {layout_name:?} is a built-in layout's name; give the file's layout its own"
            ),
        ));
    }
    // Millimetres are divided by 25.4 (not multiplied by its reciprocal),
    // so that 25.4 mm is exactly 1 in.
    let per_inch = match &raw.unit {
        Some(u) => match u.get_ref().to_ascii_lowercase().as_str() {
            "in" => 1.0,
            "mm" => MM_PER_IN,
            _ => {
                return Err(invalid(
                    u.span().start,
                    format!(
                        "unit: {:?} is not allowed here: expected in or mm",
                        u.get_ref()
                    ),
                ))
            }
        },
        None => {
            return Err(invalid(
                0,
                "unit: missing (in or mm: the unit of every `at`)".into(),
            ))
        }
    };
    let _ = &raw.comment;
    if raw.sensor.is_empty() {
        return Err(invalid(
            text.len(),
            "no [[sensor]]: a layout lists its sensors".into(),
        ));
    }
    let mut sensors = Vec::with_capacity(raw.sensor.len());
    for s in &raw.sensor {
        let start = s.span().start;
        let s = s.get_ref();
        let label = match &s.label {
            Some(l) => l.get_ref().clone(),
            None => return Err(invalid(start, "sensor.label: missing".into())),
        };
        let at = match &s.at {
            Some(a) => {
                Vec3::from(three(a.get_ref()).ok_or_else(|| {
                    invalid(
                        a.span().start,
                        format!("sensor {label:?}: at: expected three finite numbers [x, y, z]"),
                    )
                })?) / per_inch
            }
            None => return Err(invalid(start, format!("sensor {label:?}: at: missing"))),
        };
        let axis = match &s.axis {
            Some(a) => axis_of(a.get_ref()).ok_or_else(|| {
                invalid(
                    a.span().start,
                    format!(
                        "sensor {label:?}: axis: expected x, y, z, -x, -y, -z or three numbers \
                         [ux, uy, uz] of unit length (within {AXIS_TOLERANCE})"
                    ),
                )
            })?,
            None => return Err(invalid(start, format!("sensor {label:?}: axis: missing"))),
        };
        let kind = match &s.kind {
            None => SensorKind::Accelerometer,
            Some(k) => match k.get_ref().to_ascii_lowercase().as_str() {
                "accelerometer" => SensorKind::Accelerometer,
                "rate" => SensorKind::Rate,
                _ => {
                    return Err(invalid(
                        k.span().start,
                        format!(
                            "sensor {label:?}: kind: {:?} is not allowed here: expected \
                             accelerometer or rate",
                            k.get_ref()
                        ),
                    ))
                }
            },
        };
        sensors.push(SensorSpec {
            channel: label.clone(),
            label,
            kind,
            axis,
            offset: at,
            arm: None,
        });
    }
    Layout::from_sensors(&layout_name, sensors).map_err(|error| LayoutFileError::Layout {
        name: name.to_string(),
        error,
    })
}

/// Three finite numbers (integers taken as numbers).
fn three(v: &[toml::Value]) -> Option<[f64; 3]> {
    if v.len() != 3 {
        return None;
    }
    let mut out = [0.0; 3];
    for (o, x) in out.iter_mut().zip(v) {
        *o = match x {
            toml::Value::Float(f) => *f,
            toml::Value::Integer(i) => *i as f64,
            _ => return None,
        };
        if !o.is_finite() {
            return None;
        }
    }
    Some(out)
}

/// A sensitive axis: a signed axis letter or three numbers of unit length.
fn axis_of(v: &toml::Value) -> Option<Vec3> {
    match v {
        toml::Value::String(s) => {
            let s = s.to_ascii_lowercase();
            let (sign, letter) = match s.strip_prefix('-') {
                Some(rest) => (-1.0, rest),
                None => (1.0, s.strip_prefix('+').unwrap_or(&s)),
            };
            let k = ["x", "y", "z"].iter().position(|a| *a == letter)?;
            let mut u = Vec3::zeros();
            u[k] = sign;
            Some(u)
        }
        toml::Value::Array(a) => {
            let u = Vec3::from(three(a)?);
            ((u.norm() - 1.0).abs() <= AXIS_TOLERANCE).then_some(u)
        }
        _ => None,
    }
}

/// [`read_layout`] of the file at `path`.
pub fn read_layout_path(path: &Path) -> Result<Layout, LayoutFileError> {
    let name = path.display().to_string();
    let io = |error| LayoutFileError::Io {
        name: name.clone(),
        error,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file: a layout is a TOML file",
        )));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_LAYOUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_LAYOUT_BYTES {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than {MAX_LAYOUT_BYTES} bytes: not a layout file"),
        )));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        LayoutFileError::Invalid {
            name: name.clone(),
            line: 1 + e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() as u64,
            message: "the file is not UTF-8 text (TOML is UTF-8)".into(),
        }
    })?;
    read_layout(&text, &name)
}

/// `--layout NAME|FILE`: a built-in layout by name, else a layout file.
pub fn resolve(spec: &str) -> Result<Layout, LayoutFileError> {
    match Layout::builtin(spec) {
        Some(l) => Ok(l),
        None => read_layout_path(Path::new(spec)),
    }
}

/// The built-in layouts' names, for `--help` and messages.
pub fn builtin_names() -> Vec<&'static str> {
    Builtin::ALL.iter().map(|b| b.name()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nap_core::layout::Class;

    const SIX_DX: &str = r#"
name = "6dx"
unit = "mm"
[[sensor]]
label = "ax"
at = [0, 0, 0]
axis = "x"
[[sensor]]
label = "ay"
at = [0, 0, 0]
axis = "Y"
[[sensor]]
label = "az"
at = [0.0, 0.0, 0.0]
axis = "z"
[[sensor]]
label = "wx"
at = [0, 0, 0]
axis = "x"
kind = "rate"
[[sensor]]
label = "wy"
at = [0, 0, 0]
axis = [0, 1, 0]
kind = "Rate"
[[sensor]]
label = "wz"
at = [0, 0, 0]
axis = "-z"
kind = "rate"
"#;

    #[test]
    fn reads_a_layout_file() {
        let l = read_layout(SIX_DX, "6dx.toml").unwrap();
        assert_eq!(l.name(), "6dx");
        assert_eq!(l.labels(), ["ax", "ay", "az", "wx", "wy", "wz"]);
        assert_eq!(l.sensors()[5].axis, Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(l.sensors()[4].kind, SensorKind::Rate);
        let p = l.package(&nap_core::Arms::equal(1.0)).unwrap();
        assert_eq!(p.class(), Class::Differentiated);
    }

    #[test]
    fn millimetres_are_converted_to_inches() {
        let text = SIX_DX.replace("at = [0.0, 0.0, 0.0]", "at = [25.4, 0.0, 0.0]");
        let l = read_layout(&text, "l").unwrap();
        assert_eq!(l.sensors()[2].offset, Vec3::new(1.0, 0.0, 0.0));
    }

    fn err(text: &str) -> String {
        read_layout(text, "l.toml").unwrap_err().to_string()
    }

    #[test]
    fn bad_files_name_the_line() {
        assert_eq!(
            err("name = \"l\"\nunit = \"cm\"\n"),
            "l.toml:2: unit: \"cm\" is not allowed here: expected in or mm"
        );
        assert_eq!(
            err("unit = \"in\"\n"),
            "l.toml:1: name: missing (the layout's name)"
        );
        assert_eq!(
            err("name = \"3-3-3\"\nunit = \"in\"\n"),
            "l.toml:1: name: \"3-3-3\" is a built-in layout's name; give the file's layout its own"
        );
        let no_axis = "name = \"l\"\nunit = \"in\"\n[[sensor]]\nlabel = \"a\"\nat = [0, 0, 0]\n";
        assert_eq!(err(no_axis), "l.toml:3: sensor \"a\": axis: missing");
        let zero = format!("{no_axis}axis = [0, 0, 0]\n");
        assert!(err(&zero).starts_with("l.toml:6: sensor \"a\": axis: expected x, y, z"));
        let unknown = format!("{no_axis}axis = \"x\"\ncolour = \"red\"\n");
        assert!(err(&unknown).starts_with("l.toml:7: "), "{}", err(&unknown));
        let two = "at = [1, 2]";
        assert!(err(&no_axis.replace("at = [0, 0, 0]", two)).contains("at: expected three finite"));
    }

    #[test]
    fn unusable_layouts_are_refused_naming_the_file() {
        let dup = SIX_DX.replace("label = \"ay\"", "label = \"ax\"");
        assert_eq!(err(&dup), "l.toml: two sensors are labelled `ax`");
        let same = SIX_DX.replace("axis = \"Y\"", "axis = \"x\"");
        assert_eq!(
            err(&same),
            "l.toml: sensors `ax` and `ay` measure the same thing: same kind, position and axis"
        );
        // Three accelerometers and no rates: too few for the six unknowns.
        let three = SIX_DX.split("[[sensor]]\nlabel = \"wx\"").next().unwrap();
        assert!(
            err(three).starts_with("l.toml: the layout has 3 accelerometers; it needs at least 6")
        );
    }

    #[test]
    fn resolve_takes_builtins_by_name() {
        assert_eq!(resolve("3-3-3").unwrap().len(), 9);
        assert!(resolve("3-2-2-2").unwrap().is_nap_3222());
        assert!(matches!(
            resolve("/no/such/layout.toml"),
            Err(LayoutFileError::Io { .. })
        ));
    }

    #[test]
    fn the_shipped_layouts_are_the_builtins() {
        // testdata/layouts holds the report's three arrays as layout files:
        // the same sensors at the same places, classified alike, solved by
        // least squares to the report's combination (to rounding).
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/layouts");
        for (file, builtin, arms) in [
            ("nap-3222-r1.5.toml", "3-2-2-2", 1.5),
            ("coplanar-333-r4.toml", "3-3-3", 4.0),
            ("six-321-r4.toml", "3-2-1", 4.0),
        ] {
            let from_file = read_layout_path(&dir.join(file)).unwrap();
            let b = Layout::builtin(builtin).unwrap();
            let arms = nap_core::Arms::equal(arms);
            let (pf, pb) = (from_file.bind(&arms), b.bind(&arms));
            assert_eq!(pf.positions(), pb.positions(), "{file}");
            for (f, s) in from_file.sensors().iter().zip(b.sensors()) {
                assert_eq!(f.axis, s.axis, "{file}");
            }
            assert_eq!(pf.class(), pb.class(), "{file}");
            let n = b.len();
            let diff = (pf.combination().weights(n) - pb.combination().weights(n))
                .abs()
                .max();
            assert!(diff < 1e-12, "{file}: {diff}");
        }
        // The others: a twelve-accelerometer cube (algebraic), 3-3-3 with
        // rate sensors (measured) and a 6DX package (differentiated).
        for (file, class) in [
            ("cube-12.toml", Class::Algebraic),
            ("coplanar-333-rates-r4.toml", Class::Measured),
            ("six-dx.toml", Class::Differentiated),
        ] {
            let l = read_layout_path(&dir.join(file)).unwrap();
            assert_eq!(l.bind(&nap_core::Arms::equal(1.0)).class(), class, "{file}");
        }
    }
}
