//! A description as TOML text ([`TestDescription::to_toml`]): every value
//! explicit, so that what naprun ran can be read back and run again.

use super::checks::{kind_of, numbers, Kind};
use super::{Calibration, ChannelRef, TestDescription, FORMAT_VERSION};
use crate::delimited::{ColumnRef, TimeColumn};
use crate::isomme::{Fill, OUTPUT_NAMES, RAW_NAMES};
use crate::numbers::fmt_f64;
use nap_core::{Interp, Method, Model};
use std::path::Path;

/// A TOML basic string.
fn toml_str(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

fn toml_path(p: &Path) -> String {
    toml_str(&p.to_string_lossy())
}

fn toml_numbers(v: &[f64]) -> String {
    numbers(v)
}

impl TestDescription {
    /// The description as TOML text that reads back (with the same
    /// `base_dir`) to an equal description: every value explicit, paths as
    /// resolved (so absolute when `base_dir` was), arms and point in
    /// inches, numbers in shortest round-trip form.
    pub fn to_toml(&self) -> String {
        let mut s = String::new();
        let mut line = |text: String| {
            s.push_str(&text);
            s.push('\n');
        };
        line(format!("version = {FORMAT_VERSION}"));
        line(format!("name = {}", toml_str(&self.name)));
        if let Some(c) = &self.comment {
            line(format!("comment = {}", toml_str(c)));
        }
        line(String::new());
        line("[channels]".into());
        let c = &self.channels;
        let one_test = match &c.refs[0] {
            ChannelRef::IsoMme { test, .. } => c
                .refs
                .iter()
                .all(|r| matches!(r, ChannelRef::IsoMme { test: t, .. } if t == test))
                .then_some(test),
            _ => None,
        };
        let one_csv = match &c.refs[0] {
            ChannelRef::Column { file, .. } => c
                .refs
                .iter()
                .all(|r| matches!(r, ChannelRef::Column { file: f, .. } if f == file))
                .then_some(file),
            _ => None,
        };
        if let Some(t) = one_test {
            line(format!("isomme = {}", toml_path(t)));
        } else if let Some(f) = one_csv {
            line(format!("csv = {}", toml_path(f)));
        }
        for (name, r) in RAW_NAMES.iter().zip(&c.refs) {
            let value = match r {
                ChannelRef::IsoMme { code, .. } if one_test.is_some() => toml_str(code),
                ChannelRef::Column { column, .. } if one_csv.is_some() => match column {
                    ColumnRef::Name(n) => toml_str(n),
                    ColumnRef::Index(k) => toml_str(&format!("#{k}")),
                },
                _ => format!("{{ spec = {} }}", toml_str(&r.spec())),
            };
            line(format!("{name} = {value}"));
        }
        if let Some(u) = c.unit {
            line(format!("unit = {}", toml_str(u.iso_name)));
        }
        if let Some(dt) = c.dt {
            line(format!("dt = {}", fmt_f64(dt)));
        }
        if let Some(n) = c.samples {
            line(format!("samples = {n}"));
        }
        let any_iso = c
            .refs
            .iter()
            .any(|r| kind_of(r) == Kind::SelfDescribed { iso: true });
        if any_iso {
            let f = match c.fill {
                Fill::Refuse => "refuse",
                Fill::Linear => "linear",
                Fill::Hold => "hold",
            };
            line(format!("novalue = {}", toml_str(f)));
        }
        if c.refs
            .iter()
            .any(|r| matches!(r, ChannelRef::Column { .. }))
        {
            let d = &c.delimited;
            if let Some(b) = d.delimiter {
                let text = if b == b'\t' {
                    "tab".to_string()
                } else {
                    char::from(b).to_string()
                };
                line(format!("delimiter = {}", toml_str(&text)));
            }
            match &d.time {
                TimeColumn::Auto => {}
                TimeColumn::None => line("time = \"none\"".into()),
                TimeColumn::Column(ColumnRef::Name(n)) => line(format!("time = {}", toml_str(n))),
                TimeColumn::Column(ColumnRef::Index(k)) => {
                    line(format!("time = {}", toml_str(&format!("#{k}"))))
                }
            }
            line(format!("time_unit = {}", toml_str(d.time_unit.iso_name)));
            line(format!("skip_lines = {}", d.skip_lines));
        }
        line(String::new());
        line("[package]".into());
        let p = &self.package;
        line(format!("arms = {}", toml_numbers(&p.arms.0)));
        line("arms_unit = \"in\"".into());
        match &p.calibration {
            Calibration::ErrorTerms { path, model } => {
                line(format!("errors = {}", toml_path(path)));
                let m = match model {
                    Model::Exact => "exact",
                    Model::FirstOrder => "first-order",
                    Model::Report => "report",
                };
                line(format!("model = {}", toml_str(m)));
            }
            Calibration::Coefficients(path) => line(format!("coefficients = {}", toml_path(path))),
        }
        if p.frame.text.contains('=') {
            line(format!("frame = {}", toml_str(&p.frame.text)));
        } else {
            let rows: Vec<String> = p.frame.matrix.iter().map(|r| toml_numbers(r)).collect();
            line(format!("frame = [{}]", rows.join(", ")));
        }
        line(String::new());
        line("[processing]".into());
        let q = &self.processing;
        if let Some(z) = q.zero {
            line(format!("zero = {}", toml_numbers(&z)));
        }
        if let Some(cfc) = q.cfc {
            line(format!("cfc = {cfc}"));
        }
        if q.cfc.is_some() || self.outputs.cfc.any() {
            line(format!("standard = {}", toml_str(&q.standard.to_string())));
        }
        line(format!(
            "omega0 = {}",
            toml_numbers(&[q.omega0.x, q.omega0.y, q.omega0.z])
        ));
        let m = match q.method {
            Method::Rk4 => "rk4",
            Method::Euler => "euler",
            Method::Rk4Frozen => "rk4-frozen",
        };
        line(format!("method = {}", toml_str(m)));
        let i = match q.interp {
            Interp::Linear => "linear",
            Interp::Cubic => "cubic",
            Interp::Quintic => "quintic",
        };
        line(format!("interp = {}", toml_str(i)));
        if let Some(at) = self.point {
            line(String::new());
            line("[point]".into());
            line(format!("at = {}", toml_numbers(&[at.x, at.y, at.z])));
            line("unit = \"in\"".into());
        }
        let o = &self.outputs;
        line(String::new());
        line("[outputs]".into());
        if let Some(p) = &o.csv {
            line(format!("csv = {}", toml_path(p)));
        }
        if let Some(p) = &o.isomme {
            line(format!("isomme = {}", toml_path(p)));
        }
        if o.cfc.any() {
            line(String::new());
            line("[outputs.cfc]".into());
            for (key, v) in [
                ("linear", o.cfc.linear),
                ("angular_acceleration", o.cfc.angular_acceleration),
                ("angular_velocity", o.cfc.angular_velocity),
            ] {
                if let Some(v) = v {
                    line(format!("{key} = {v}"));
                }
            }
        }
        if o.isomme.is_some() {
            line(String::new());
            line("[outputs.codes]".into());
            for name in OUTPUT_NAMES {
                line(format!(
                    "{name} = {}",
                    toml_str(o.codes.get(name).unwrap_or_default())
                ));
            }
        }
        line(String::new());
        line("[criteria]".into());
        line(format!(
            "bric_set = {}",
            toml_str(&self.bric_set.to_string())
        ));
        s
    }
}
