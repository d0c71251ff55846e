//! The description as serde sees it: every table with `deny_unknown_fields`
//! and every value `Spanned`, so that `checks` can name the line of any key.
//! Nothing here is checked beyond TOML's types.

use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Raw {
    pub(super) version: Option<Spanned<i64>>,
    pub(super) name: Option<Spanned<String>>,
    pub(super) comment: Option<String>,
    pub(super) channels: Spanned<RawChannels>,
    pub(super) package: Spanned<RawPackage>,
    pub(super) processing: Option<Spanned<RawProcessing>>,
    pub(super) point: Option<Spanned<RawPoint>>,
    pub(super) outputs: Option<Spanned<RawOutputs>>,
    pub(super) criteria: Option<Spanned<RawCriteria>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawChannels {
    pub(super) isomme: Option<Spanned<String>>,
    pub(super) csv: Option<Spanned<String>>,
    pub(super) unit: Option<Spanned<String>>,
    pub(super) dt: Option<Spanned<f64>>,
    pub(super) samples: Option<Spanned<i64>>,
    pub(super) novalue: Option<Spanned<String>>,
    pub(super) delimiter: Option<Spanned<String>>,
    pub(super) time: Option<Spanned<String>>,
    pub(super) time_unit: Option<Spanned<String>>,
    pub(super) skip_lines: Option<Spanned<i64>>,
    pub(super) a0x: Option<Spanned<toml::Value>>,
    pub(super) a0y: Option<Spanned<toml::Value>>,
    pub(super) a0z: Option<Spanned<toml::Value>>,
    pub(super) a1y: Option<Spanned<toml::Value>>,
    pub(super) a1z: Option<Spanned<toml::Value>>,
    pub(super) a2x: Option<Spanned<toml::Value>>,
    pub(super) a2z: Option<Spanned<toml::Value>>,
    pub(super) a3x: Option<Spanned<toml::Value>>,
    pub(super) a3y: Option<Spanned<toml::Value>>,
}

impl RawChannels {
    /// The nine channel entries in [`RAW_NAMES`](crate::isomme::RAW_NAMES) order.
    pub(super) fn entries(&self) -> [&Option<Spanned<toml::Value>>; 9] {
        [
            &self.a0x, &self.a0y, &self.a0z, &self.a1y, &self.a1z, &self.a2x, &self.a2z, &self.a3x,
            &self.a3y,
        ]
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPackage {
    pub(super) arms: Spanned<toml::Value>,
    pub(super) arms_unit: Spanned<String>,
    pub(super) errors: Option<Spanned<String>>,
    pub(super) coefficients: Option<Spanned<String>>,
    pub(super) model: Option<Spanned<String>>,
    pub(super) frame: Option<Spanned<toml::Value>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawProcessing {
    pub(super) zero: Option<Spanned<Vec<f64>>>,
    pub(super) cfc: Option<Spanned<i64>>,
    pub(super) standard: Option<Spanned<String>>,
    pub(super) omega0: Option<Spanned<Vec<f64>>>,
    pub(super) method: Option<Spanned<String>>,
    pub(super) interp: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPoint {
    pub(super) at: Spanned<Vec<f64>>,
    pub(super) unit: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOutputs {
    pub(super) csv: Option<Spanned<String>>,
    pub(super) isomme: Option<Spanned<String>>,
    pub(super) cfc: Option<Spanned<RawOutputCfc>>,
    pub(super) codes: Option<Spanned<RawCodes>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOutputCfc {
    pub(super) linear: Option<Spanned<i64>>,
    pub(super) angular_acceleration: Option<Spanned<i64>>,
    pub(super) angular_velocity: Option<Spanned<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCodes {
    pub(super) rx: Option<Spanned<String>>,
    pub(super) ry: Option<Spanned<String>>,
    pub(super) rz: Option<Spanned<String>>,
    pub(super) wdotx: Option<Spanned<String>>,
    pub(super) wdoty: Option<Spanned<String>>,
    pub(super) wdotz: Option<Spanned<String>>,
    pub(super) wx: Option<Spanned<String>>,
    pub(super) wy: Option<Spanned<String>>,
    pub(super) wz: Option<Spanned<String>>,
}

impl RawCodes {
    /// The nine entries in [`OUTPUT_NAMES`](crate::isomme::OUTPUT_NAMES) order.
    pub(super) fn entries(&self) -> [&Option<Spanned<String>>; 9] {
        [
            &self.rx,
            &self.ry,
            &self.rz,
            &self.wdotx,
            &self.wdoty,
            &self.wdotz,
            &self.wx,
            &self.wy,
            &self.wz,
        ]
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCriteria {
    pub(super) bric_set: Option<Spanned<String>>,
}
