//! Units of acceleration: what a channel measures ([`Quantity`]) and how a
//! file's unit converts to the toolchain's in/s^2 and rad/s^2 ([`Unit`]).

use nap_core::constants::G;

/// What a channel measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Linear acceleration (the toolchain's unit: in/s^2).
    Linear,
    /// Angular acceleration (the toolchain's unit: rad/s^2).
    Angular,
    /// Angular velocity (rad/s): an ISO-MME `AV` channel, never an input of
    /// expfile or nap9 (named in messages only).
    AngularVelocity,
    /// Time (s): an ISO-MME time channel (named in messages only).
    Time,
}

impl Quantity {
    /// The quantity and its toolchain unit, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Quantity::Linear => "a linear acceleration (in/s^2)",
            Quantity::Angular => "an angular acceleration (rad/s^2)",
            Quantity::AngularVelocity => "an angular velocity (rad/s)",
            Quantity::Time => "a time (s)",
        }
    }

    /// The toolchain's unit of the quantity, for messages.
    pub fn unit_name(self) -> &'static str {
        match self {
            Quantity::Linear => "in/s^2",
            Quantity::Angular => "rad/s^2",
            Quantity::AngularVelocity => "rad/s",
            Quantity::Time => "s",
        }
    }
}

/// A unit of acceleration and how to convert it to the toolchain's unit:
/// `value * mul / div`. Kept as a fraction so that each conversion is the
/// one the unit is defined by (g is 386.089 in/s^2, the report's GC; an inch
/// is 0.0254 m exactly), each rounded once, and so that the unit of the
/// toolchain itself (`mul = div = 1`) returns every value bit-identical.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// What the unit measures.
    pub quantity: Quantity,
    /// The unit's canonical spelling, for messages and provenance.
    pub name: &'static str,
    /// Multiplier to the toolchain's unit.
    pub mul: f64,
    /// Divisor to the toolchain's unit.
    pub div: f64,
}

impl Unit {
    /// Standard gravity: x 386.089 to in/s^2 (EXPERFILE's GC).
    pub const G: Unit = Unit::linear("g", G, 1.0);
    /// in/s^2, the toolchain's linear unit.
    pub const IN_S2: Unit = Unit::linear("in/s^2", 1.0, 1.0);
    /// ft/s^2: x 12.
    pub const FT_S2: Unit = Unit::linear("ft/s^2", 12.0, 1.0);
    /// m/s^2: / 0.0254.
    pub const M_S2: Unit = Unit::linear("m/s^2", 1.0, 0.0254);
    /// cm/s^2: / 2.54.
    pub const CM_S2: Unit = Unit::linear("cm/s^2", 1.0, 2.54);
    /// mm/s^2: / 25.4.
    pub const MM_S2: Unit = Unit::linear("mm/s^2", 1.0, 25.4);
    /// rad/s^2, the toolchain's angular unit.
    pub const RAD_S2: Unit = Unit::angular("rad/s^2", 1.0, 1.0);
    /// deg/s^2: x pi / 180.
    pub const DEG_S2: Unit = Unit::angular("deg/s^2", std::f64::consts::PI, 180.0);

    const fn linear(name: &'static str, mul: f64, div: f64) -> Unit {
        Unit {
            quantity: Quantity::Linear,
            name,
            mul,
            div,
        }
    }

    const fn angular(name: &'static str, mul: f64, div: f64) -> Unit {
        Unit {
            quantity: Quantity::Angular,
            name,
            mul,
            div,
        }
    }

    /// The unit a UDS YUNITS field (or a user) spells `text`, or `None`.
    ///
    /// Case and blanks do not matter; `SEC`/`SECONDS` may stand for `S`,
    /// `**2`, `^2` or `/S/S` for the square, and the long names of the
    /// lengths and angles for their symbols. The table:
    ///
    /// | spellings (e.g.)                              | unit    | to toolchain |
    /// |-----------------------------------------------|---------|--------------|
    /// | `G'S`, `G`, `GS`                              | g       | x 386.089    |
    /// | `IN/SEC**2`, `IN/S^2`, `INCHES/SEC**2`        | in/s^2  | x 1          |
    /// | `FT/SEC**2`, `FEET/SEC**2`                    | ft/s^2  | x 12         |
    /// | `M/SEC**2`, `M/S**2`, `METERS/SEC**2`         | m/s^2   | / 0.0254     |
    /// | `CM/SEC**2`                                   | cm/s^2  | / 2.54       |
    /// | `MM/SEC**2`                                   | mm/s^2  | / 25.4       |
    /// | `RADIANS/SEC**2`, `RAD/SEC**2`, `R/S**2`      | rad/s^2 | x 1          |
    /// | `DEG/SEC**2`, `DEGREES/SEC**2`                | deg/s^2 | x pi / 180   |
    ///
    /// ```
    /// use nap_io::channels::Unit;
    /// assert_eq!(Unit::parse("G'S"), Some(Unit::G));
    /// assert_eq!(Unit::parse("RADIANS/SEC**2"), Some(Unit::RAD_S2));
    /// assert_eq!(Unit::parse(" m/s^2 "), Some(Unit::M_S2));
    /// assert_eq!(Unit::parse("RADIANS/SEC"), None); // a velocity
    /// ```
    pub fn parse(text: &str) -> Option<Unit> {
        let mut s: String = text
            .chars()
            .filter(|c| !c.is_whitespace() && !matches!(c, '(' | ')'))
            .collect::<String>()
            .to_ascii_uppercase();
        // Longest spellings first, so that `SECONDS` is not read as `SEC`
        // followed by `ONDS`.
        for (long, short) in [
            ("**2", "2"),
            ("^2", "2"),
            ("SECONDS", "S"),
            ("SECOND", "S"),
            ("SEC", "S"),
            ("RADIANS", "RAD"),
            ("RADIAN", "RAD"),
            ("DEGREES", "DEG"),
            ("DEGREE", "DEG"),
            ("METERS", "M"),
            ("METRES", "M"),
            ("METER", "M"),
            ("METRE", "M"),
            ("INCHES", "IN"),
            ("INCH", "IN"),
            ("FEET", "FT"),
            ("FOOT", "FT"),
        ] {
            s = s.replace(long, short);
        }
        // `M/S/S` is `M/S2`; only at the end, so that `INCHES/S2` stays.
        if let Some(stem) = s.strip_suffix("/S/S") {
            s = format!("{stem}/S2");
        }
        let unit = match s.as_str() {
            "G'S" | "G" | "GS" | "G'" => Unit::G,
            "IN/S2" => Unit::IN_S2,
            "FT/S2" => Unit::FT_S2,
            "M/S2" => Unit::M_S2,
            "CM/S2" => Unit::CM_S2,
            "MM/S2" => Unit::MM_S2,
            "RAD/S2" | "R/S2" => Unit::RAD_S2,
            "DEG/S2" => Unit::DEG_S2,
            _ => return None,
        };
        Some(unit)
    }

    /// An ISO-MME unit ([`crate::isomme::IsoUnit`], the units of ISO
    /// channels and of test descriptions) as a channel unit: the same
    /// conversion, the same name.
    pub fn from_iso(u: crate::isomme::IsoUnit) -> Unit {
        use crate::isomme::Quantity as Iso;
        Unit {
            quantity: match u.quantity {
                Iso::LinearAcceleration => Quantity::Linear,
                Iso::AngularAcceleration => Quantity::Angular,
                Iso::AngularVelocity => Quantity::AngularVelocity,
                Iso::Time => Quantity::Time,
            },
            name: u.name,
            mul: u.mul,
            div: u.div,
        }
    }

    /// `v` in the toolchain's unit.
    #[inline]
    pub fn convert(&self, v: f64) -> f64 {
        v * self.mul / self.div
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_table() {
        let cases = [
            ("G'S", Unit::G),
            ("g", Unit::G),
            ("G's", Unit::G),
            ("IN/SEC**2", Unit::IN_S2),
            ("inches/sec^2", Unit::IN_S2),
            ("FT/SEC**2", Unit::FT_S2),
            ("M/SEC**2", Unit::M_S2),
            ("m/s/s", Unit::M_S2),
            ("METERS/SECOND**2", Unit::M_S2),
            ("CM/SEC**2", Unit::CM_S2),
            ("MM/SEC**2", Unit::MM_S2),
            ("RADIANS/SEC**2", Unit::RAD_S2),
            ("RAD/SEC**2", Unit::RAD_S2),
            ("R/(S**2)", Unit::RAD_S2),
            ("DEG/SEC**2", Unit::DEG_S2),
            ("DEGREES/SEC**2", Unit::DEG_S2),
        ];
        for (text, unit) in cases {
            assert_eq!(Unit::parse(text), Some(unit), "{text}");
        }
        for text in ["", "RADIANS/SEC", "NEWTONS", "G/S", "M/SEC"] {
            assert_eq!(Unit::parse(text), None, "{text}");
        }
        assert_eq!(Unit::G.convert(2.0), 2.0 * G);
        assert_eq!(Unit::M_S2.convert(9.80665), 9.80665 / 0.0254);
        assert_eq!(Unit::DEG_S2.convert(180.0), std::f64::consts::PI);
        assert_eq!(Unit::IN_S2.convert(0.1).to_bits(), 0.1f64.to_bits());
        // ISO units carry the same conversions.
        use crate::isomme::IsoUnit;
        assert_eq!(Unit::from_iso(IsoUnit::G).convert(2.0), 2.0 * G);
        assert_eq!(
            Unit::from_iso(IsoUnit::M_S2).convert(9.80665),
            9.80665 / 0.0254
        );
        assert_eq!(Unit::from_iso(IsoUnit::DEG_S2).quantity, Quantity::Angular);
        assert_eq!(
            Unit::from_iso(IsoUnit::RAD_S).quantity,
            Quantity::AngularVelocity
        );
    }
}
