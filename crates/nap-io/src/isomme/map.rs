//! The channel codes nap uses by default for the nine raw accelerometer
//! channels and for its outputs, and a map a user can override them in.
//!
//! Sources (written out with their reasons in `docs/FORMATS-ISOMME.md`):
//!
//! * main location `HEAD`, dimension `AC` acceleration, `AA` angular
//!   acceleration, `AV` angular velocity, directions `X Y Z`: ISO/TS 13499's
//!   code tables (as pyisomme's `channel_codes.xml` carries them);
//! * fine location 1 of each sensor block: `CG` (centre of gravity) for the
//!   origin triaxial, `FR` (front) for location 1 on the x axis, `LE` (left)
//!   for location 2 on the y axis, `TP` (top) for location 3 on the z axis:
//!   the report's VRTC head (Figure 59: "the top, front and left side
//!   mounts", the centre block at the Hybrid III head C.G.);
//! * fine location 3 `H3`, Hybrid III 50th male: the report's dummy head
//!   (Figure 59, note 5); test object `1`, position `1` (vehicle 1, front
//!   left): the example code of the ISO-MME notes;
//! * the raw channels' filter class is `?` (any): a laboratory's raw data
//!   may be `0` (unfiltered) or `P` (prefiltered); the outputs' letter is
//!   the CFC applied ([`FilterClass::from_cfc`]), `0` when none.
//!
//! Outputs are named as the trace file's columns (docs/FORMATS.md, "Trace
//! file"): `rx ry rz`
//! the corrected linear acceleration, `wdotx wdoty wdotz` the angular
//! acceleration, `wx wy wz` the angular velocity. The linear acceleration
//! at a point other than the origin (napfld `--at`) is not at the C.G.:
//! [`CodeMap::at_point`] gives it fine location 1 `00` (not defined).

use super::code::{check_pattern, ChannelCode, CodeError, FilterClass};
use thiserror::Error;

/// The nine raw channels, in nap9's order (location, direction).
pub const RAW_NAMES: [&str; 9] = [
    "a0x", "a0y", "a0z", "a1y", "a1z", "a2x", "a2z", "a3x", "a3y",
];

/// nap's outputs, named as the trace file's columns.
pub const OUTPUT_NAMES: [&str; 9] = [
    "rx", "ry", "rz", "wdotx", "wdoty", "wdotz", "wx", "wy", "wz",
];

/// A name or code the map does not accept.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum MapError {
    /// Not one of [`RAW_NAMES`] or [`OUTPUT_NAMES`].
    #[error(
        "{0:?} is not a channel nap maps: expected one of a0x a0y a0z a1y a1z a2x a2z a3x a3y \
         (raw) or rx ry rz wdotx wdoty wdotz wx wy wz (outputs)"
    )]
    UnknownName(String),
    /// A code that is not 16 letters, digits or `?`.
    #[error("{name}: {error}")]
    Code {
        /// The channel name.
        name: String,
        /// Why the code is refused.
        error: CodeError,
    },
    /// An override line that is not `NAME=CODE`.
    #[error("expected NAME=CODE, found {0:?}")]
    Syntax(String),
}

/// Channel codes (or patterns with `?`) for the raw channels and outputs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CodeMap {
    raw: [String; 9],
    outputs: [String; 9],
}

impl Default for CodeMap {
    fn default() -> CodeMap {
        CodeMap::standard()
    }
}

fn code(fine: &str, dim: &str, dir: char, filter: char) -> String {
    format!("11HEAD{fine}00H3{dim}{dir}{filter}")
}

impl CodeMap {
    /// nap's default codes (see the module notes).
    ///
    /// ```
    /// use nap_io::isomme::CodeMap;
    /// let m = CodeMap::standard();
    /// assert_eq!(m.get("a0x"), Some("11HEADCG00H3ACX?"));
    /// assert_eq!(m.get("a2z"), Some("11HEADLE00H3ACZ?"));
    /// assert_eq!(m.get("wdoty"), Some("11HEADCG00H3AAY?"));
    /// ```
    pub fn standard() -> CodeMap {
        let raw = [
            code("CG", "AC", 'X', '?'),
            code("CG", "AC", 'Y', '?'),
            code("CG", "AC", 'Z', '?'),
            code("FR", "AC", 'Y', '?'),
            code("FR", "AC", 'Z', '?'),
            code("LE", "AC", 'X', '?'),
            code("LE", "AC", 'Z', '?'),
            code("TP", "AC", 'X', '?'),
            code("TP", "AC", 'Y', '?'),
        ];
        let outputs = [
            code("CG", "AC", 'X', '?'),
            code("CG", "AC", 'Y', '?'),
            code("CG", "AC", 'Z', '?'),
            code("CG", "AA", 'X', '?'),
            code("CG", "AA", 'Y', '?'),
            code("CG", "AA", 'Z', '?'),
            code("CG", "AV", 'X', '?'),
            code("CG", "AV", 'Y', '?'),
            code("CG", "AV", 'Z', '?'),
        ];
        CodeMap { raw, outputs }
    }

    /// The map with the linear outputs at a point that is not the origin
    /// (fine location 1 `00`, not defined), unless they were overridden.
    pub fn at_point(mut self) -> CodeMap {
        let std = CodeMap::standard();
        for i in 0..3 {
            if self.outputs[i] == std.outputs[i] {
                self.outputs[i] = code("00", "AC", ['X', 'Y', 'Z'][i], '?');
            }
        }
        self
    }

    fn slot(&mut self, name: &str) -> Option<&mut String> {
        if let Some(i) = RAW_NAMES.iter().position(|n| n.eq_ignore_ascii_case(name)) {
            return self.raw.get_mut(i);
        }
        let i = OUTPUT_NAMES
            .iter()
            .position(|n| n.eq_ignore_ascii_case(name))?;
        self.outputs.get_mut(i)
    }

    /// The code or pattern of `name`.
    pub fn get(&self, name: &str) -> Option<&str> {
        if let Some(i) = RAW_NAMES.iter().position(|n| n.eq_ignore_ascii_case(name)) {
            return self.raw.get(i).map(String::as_str);
        }
        let i = OUTPUT_NAMES
            .iter()
            .position(|n| n.eq_ignore_ascii_case(name))?;
        self.outputs.get(i).map(String::as_str)
    }

    /// Sets the code (or pattern) of `name`.
    pub fn set(&mut self, name: &str, code: &str) -> Result<(), MapError> {
        let code = check_pattern(code).map_err(|error| MapError::Code {
            name: name.to_string(),
            error,
        })?;
        let slot = self
            .slot(name)
            .ok_or_else(|| MapError::UnknownName(name.to_string()))?;
        *slot = code;
        Ok(())
    }

    /// Applies overrides `NAME=CODE`, separated by commas or new lines
    /// (blank entries and `#` comments skipped), e.g. from a command line
    /// or a description file.
    pub fn apply(&mut self, text: &str) -> Result<(), MapError> {
        for item in text.split([',', '\n']) {
            let item = item.trim();
            if item.is_empty() || item.starts_with('#') {
                continue;
            }
            let (name, code) = item
                .split_once('=')
                .ok_or_else(|| MapError::Syntax(item.to_string()))?;
            self.set(name.trim(), code.trim())?;
        }
        Ok(())
    }

    /// The code an output is written under: its pattern with a `?` filter
    /// class replaced by the class of `cfc` (`0` for none, or a CFC without
    /// a letter). Other `?` are refused: a written code must be whole.
    pub fn output_code(&self, name: &str, cfc: Option<u32>) -> Result<ChannelCode, MapError> {
        let pattern = self
            .get(name)
            .filter(|_| OUTPUT_NAMES.iter().any(|n| n.eq_ignore_ascii_case(name)));
        let pattern = pattern.ok_or_else(|| MapError::UnknownName(name.to_string()))?;
        let filter = cfc
            .and_then(FilterClass::from_cfc)
            .unwrap_or(FilterClass::Unfiltered);
        let mut text: String = pattern.to_string();
        if text.ends_with('?') {
            text.pop();
            text.push(filter.letter());
        }
        ChannelCode::parse(&text).map_err(|error| MapError::Code {
            name: name.to_string(),
            error,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_the_report_layout() {
        let m = CodeMap::standard();
        let got: Vec<&str> = RAW_NAMES.iter().map(|n| m.get(n).unwrap()).collect();
        assert_eq!(
            got,
            vec![
                "11HEADCG00H3ACX?",
                "11HEADCG00H3ACY?",
                "11HEADCG00H3ACZ?",
                "11HEADFR00H3ACY?",
                "11HEADFR00H3ACZ?",
                "11HEADLE00H3ACX?",
                "11HEADLE00H3ACZ?",
                "11HEADTP00H3ACX?",
                "11HEADTP00H3ACY?",
            ]
        );
        assert_eq!(
            m.output_code("rx", Some(1000)).unwrap().as_str(),
            "11HEADCG00H3ACXA"
        );
        assert_eq!(
            m.output_code("wdotz", Some(180)).unwrap().as_str(),
            "11HEADCG00H3AAZC"
        );
        assert_eq!(
            m.output_code("wy", None).unwrap().as_str(),
            "11HEADCG00H3AVY0"
        );
        assert_eq!(
            m.output_code("wy", Some(100)).unwrap().as_str(),
            "11HEADCG00H3AVY0"
        );
        assert_eq!(
            m.clone()
                .at_point()
                .output_code("rz", Some(60))
                .unwrap()
                .as_str(),
            "11HEAD0000H3ACZD"
        );
        assert!(m.output_code("a0x", None).is_err());
    }

    #[test]
    fn overrides() {
        let mut m = CodeMap::standard();
        m.apply("a0x = D0HEADCG00THACX0, # comment\nrx=d0headcg00thacx?")
            .unwrap();
        assert_eq!(m.get("a0x"), Some("D0HEADCG00THACX0"));
        assert_eq!(
            m.output_code("rx", Some(600)).unwrap().as_str(),
            "D0HEADCG00THACXB"
        );
        assert_eq!(
            m.apply("bogus=11HEADCG00H3ACX0"),
            Err(MapError::UnknownName("bogus".into()))
        );
        assert!(matches!(m.apply("a0x=short"), Err(MapError::Code { .. })));
        assert_eq!(m.apply("a0x"), Err(MapError::Syntax("a0x".into())));
        // A pattern with `?` elsewhere cannot name a written channel.
        m.set("wx", "11HEAD??00H3AVX?").unwrap();
        assert!(m.output_code("wx", None).is_err());
    }
}
