//! Units, one vocabulary for every file and flag: what a value measures
//! ([`Quantity`]) and how its unit converts to the toolchain's in/s^2,
//! rad/s^2, rad/s and s ([`Unit`]). Channels (a UDS YUNITS, an ASCII
//! channel's unit given by a tool), ISO-MME channels (`Unit`), test
//! descriptions (`channels.unit`, `time_unit`) and logger CSV time columns
//! all take their units from the one table here.
//!
//! A conversion is kept as a fraction `value * mul / div` so that each is
//! the one the unit is defined by, rounded once: g is 386.089 in/s^2 (the
//! report's GC, `nap_core::constants::G`), an inch is 0.0254 m exactly, a
//! degree pi/180 rad; the toolchain's own units (`mul = div = 1`) return
//! every value bit-identical.
//!
//! A unit has two spellings: the toolchain's (`m/s^2`, as its messages and
//! flags write units) and ISO-MME's (`m/s**2`, what nap writes into an
//! ISO-MME test or a description). Which spellings are read depends on the
//! file: ISO-MME's many ([`Unit::parse`]: `m/s**2`, `m/(s*s)`, `m / s2`,
//! `°/s`, ...) or a UDS YUNITS field's ([`Unit::parse_yunits`]: `G'S`,
//! `M/SEC**2`, ...).

use nap_core::constants::G;
use std::f64::consts::PI;

/// Metres per inch, exact by definition.
const M_PER_IN: f64 = 0.0254;

/// What a value measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// Linear acceleration (the toolchain's unit: in/s^2).
    Linear,
    /// Angular acceleration (the toolchain's unit: rad/s^2).
    Angular,
    /// Angular velocity (rad/s): an ISO-MME `AV` channel, never an input of
    /// expfile or nap9.
    AngularVelocity,
    /// Time (s): an ISO-MME time channel, a logger CSV's time column.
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

    /// The quantity an ISO-MME channel code's dimension (`AC`, `AA`, `AV`,
    /// `TI`) stands for, if it is one of these.
    pub fn of_dimension(dimension: &str) -> Option<Quantity> {
        Some(match dimension.to_ascii_uppercase().as_str() {
            "AC" => Quantity::Linear,
            "AA" => Quantity::Angular,
            "AV" => Quantity::AngularVelocity,
            "TI" => Quantity::Time,
            _ => return None,
        })
    }
}

/// A unit and its conversion to the toolchain's unit of its quantity.
///
/// Two units are equal when they are the same unit (quantity, ISO-MME
/// name, conversion), whichever spelling `name` holds.
#[derive(Debug, Clone, Copy)]
pub struct Unit {
    /// What the unit measures.
    pub quantity: Quantity,
    /// The unit as messages name it: the toolchain's spelling (`m/s^2`)
    /// for the constants below and a UDS YUNITS, ISO-MME's (`m/s**2`) for
    /// a unit read by [`Unit::parse`] from an ISO-MME file, a description
    /// or a CSV header.
    pub name: &'static str,
    /// ISO-MME's spelling (`g`, `m/s**2`, `rad/s**2`, `rad/s`, `s`): what
    /// nap writes, in an ISO-MME channel's `Unit` and a description.
    pub iso_name: &'static str,
    /// Multiplier to the toolchain's unit.
    pub mul: f64,
    /// Divisor to the toolchain's unit.
    pub div: f64,
}

impl PartialEq for Unit {
    fn eq(&self, other: &Unit) -> bool {
        self.quantity == other.quantity
            && self.iso_name == other.iso_name
            && self.mul == other.mul
            && self.div == other.div
    }
}

impl Unit {
    /// Standard gravity: x 386.089 to in/s^2 (EXPERFILE's GC).
    pub const G: Unit = Unit::new(Quantity::Linear, "g", "g", G, 1.0);
    /// in/s^2, the toolchain's linear unit.
    pub const IN_S2: Unit = Unit::new(Quantity::Linear, "in/s^2", "in/s**2", 1.0, 1.0);
    /// ft/s^2: x 12.
    pub const FT_S2: Unit = Unit::new(Quantity::Linear, "ft/s^2", "ft/s**2", 12.0, 1.0);
    /// m/s^2: / 0.0254.
    pub const M_S2: Unit = Unit::new(Quantity::Linear, "m/s^2", "m/s**2", 1.0, M_PER_IN);
    /// cm/s^2: / 2.54.
    pub const CM_S2: Unit = Unit::new(Quantity::Linear, "cm/s^2", "cm/s**2", 1.0, 2.54);
    /// mm/s^2: / 25.4.
    pub const MM_S2: Unit = Unit::new(Quantity::Linear, "mm/s^2", "mm/s**2", 1.0, 25.4);
    /// rad/s^2, the toolchain's angular unit.
    pub const RAD_S2: Unit = Unit::new(Quantity::Angular, "rad/s^2", "rad/s**2", 1.0, 1.0);
    /// deg/s^2: x pi / 180.
    pub const DEG_S2: Unit = Unit::new(Quantity::Angular, "deg/s^2", "deg/s**2", PI, 180.0);
    /// rad/s, the toolchain's angular-velocity unit.
    pub const RAD_S: Unit = Unit::new(Quantity::AngularVelocity, "rad/s", "rad/s", 1.0, 1.0);
    /// deg/s: x pi / 180.
    pub const DEG_S: Unit = Unit::new(Quantity::AngularVelocity, "deg/s", "deg/s", PI, 180.0);
    /// Seconds.
    pub const S: Unit = Unit::new(Quantity::Time, "s", "s", 1.0, 1.0);
    /// Milliseconds.
    pub const MS: Unit = Unit::new(Quantity::Time, "ms", "ms", 1.0, 1000.0);
    /// Microseconds.
    pub const US: Unit = Unit::new(Quantity::Time, "us", "us", 1.0, 1e6);

    const fn new(
        quantity: Quantity,
        name: &'static str,
        iso_name: &'static str,
        mul: f64,
        div: f64,
    ) -> Unit {
        Unit {
            quantity,
            name,
            iso_name,
            mul,
            div,
        }
    }

    /// The same unit, named in messages as ISO-MME spells it.
    const fn iso(self) -> Unit {
        Unit {
            name: self.iso_name,
            ..self
        }
    }

    /// The unit `text` spells in an ISO-MME file, a description or a CSV
    /// header, or `None`; messages name it as ISO-MME spells it.
    ///
    /// Blanks and parentheses do not matter, nor ASCII case; `**2`, `^2`,
    /// `2` (astropy's `s2`), `²`, `*s` (`s*s`) and `/s/s` all square the
    /// second; `sec`/`second(s)` is `s`, `°`/`degree(s)` is `deg`,
    /// `radian(s)` is `rad`, `metre(s)`/`meter(s)` is `m`, `µ`/`μ` is `u`.
    ///
    /// | spellings (e.g.)                         | unit     | to toolchain      |
    /// |------------------------------------------|----------|-------------------|
    /// | `g`, `G`, `g's`, `g0`, `gn`              | g        | x 386.089 in/s^2  |
    /// | `m/s**2`, `m/s^2`, `m/(s*s)`, `m / s2`, `m/s²` | m/s^2 | / 0.0254     |
    /// | `cm/s**2`, `mm/s**2`                     | cm, mm/s^2 | / 2.54, / 25.4  |
    /// | `ft/s**2`, `in/s**2`                     | ft, in/s^2 | x 12, x 1       |
    /// | `rad/s**2`, `rad/(s*s)`, `rad / s2`      | rad/s^2  | x 1               |
    /// | `deg/s**2`, `°/s²`                       | deg/s^2  | x pi/180          |
    /// | `rad/s`, `rad/sec`                       | rad/s    | x 1               |
    /// | `deg/s`, `°/s`                           | deg/s    | x pi/180          |
    /// | `s`, `sec`, `ms`, `us`, `µs`             | s, ms, us | x 1, / 1e3, / 1e6 |
    ///
    /// ```
    /// use nap_io::units::Unit;
    /// assert_eq!(Unit::parse("m/(s*s)"), Some(Unit::M_S2));
    /// assert_eq!(Unit::parse("rad / s2"), Some(Unit::RAD_S2));
    /// assert_eq!(Unit::parse("°/s"), Some(Unit::DEG_S));
    /// assert_eq!(Unit::parse("m/s"), None); // a velocity
    /// assert_eq!(Unit::parse("m/s^2").unwrap().name, "m/s**2");
    /// ```
    pub fn parse(text: &str) -> Option<Unit> {
        let mut s: String = text
            .chars()
            .filter(|c| !c.is_whitespace() && !matches!(c, '(' | ')'))
            .map(|c| match c {
                '²' => '2',
                'µ' | 'μ' => 'u',
                c => c.to_ascii_lowercase(),
            })
            .collect::<String>()
            .replace('°', "deg");
        // Longest spellings first, so that `seconds` is not read as `sec`
        // followed by `onds`.
        for (long, short) in [
            ("**2", "2"),
            ("^2", "2"),
            ("seconds", "s"),
            ("second", "s"),
            ("sec", "s"),
            ("radians", "rad"),
            ("radian", "rad"),
            ("degrees", "deg"),
            ("degree", "deg"),
            ("metres", "m"),
            ("meters", "m"),
            ("metre", "m"),
            ("meter", "m"),
            ("inches", "in"),
            ("inch", "in"),
            ("feet", "ft"),
            ("foot", "ft"),
            ("s*s", "s2"),
            ("*s^-2", "/s2"),
            ("*s-2", "/s2"),
            (".s-2", "/s2"),
        ] {
            s = s.replace(long, short);
        }
        if let Some(stem) = s.strip_suffix("/s/s") {
            s = format!("{stem}/s2");
        }
        let unit = match s.as_str() {
            "g" | "gs" | "g's" | "g0" | "gn" => Unit::G,
            "m/s2" => Unit::M_S2,
            "cm/s2" => Unit::CM_S2,
            "mm/s2" => Unit::MM_S2,
            "ft/s2" => Unit::FT_S2,
            "in/s2" => Unit::IN_S2,
            "rad/s2" => Unit::RAD_S2,
            "deg/s2" => Unit::DEG_S2,
            "rad/s" => Unit::RAD_S,
            "deg/s" => Unit::DEG_S,
            "s" => Unit::S,
            "ms" => Unit::MS,
            "us" => Unit::US,
            _ => return None,
        };
        Some(unit.iso())
    }

    /// The unit of acceleration a UDS YUNITS field spells `text`, or
    /// `None`; messages name it as the toolchain spells it.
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
    /// use nap_io::units::Unit;
    /// assert_eq!(Unit::parse_yunits("G'S"), Some(Unit::G));
    /// assert_eq!(Unit::parse_yunits("RADIANS/SEC**2"), Some(Unit::RAD_S2));
    /// assert_eq!(Unit::parse_yunits(" m/s^2 ").unwrap().name, "m/s^2");
    /// assert_eq!(Unit::parse_yunits("RADIANS/SEC"), None); // a velocity
    /// ```
    pub fn parse_yunits(text: &str) -> Option<Unit> {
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

    /// `v` in the toolchain's unit.
    #[inline]
    pub fn to_toolchain(&self, v: f64) -> f64 {
        v * self.mul / self.div
    }

    /// `v` (in the toolchain's unit) in this unit.
    #[inline]
    pub fn from_toolchain(&self, v: f64) -> f64 {
        v * self.div / self.mul
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso_mme_spellings_seen_in_practice() {
        for (text, unit) in [
            ("g", Unit::G),
            ("G", Unit::G),
            ("g's", Unit::G),
            ("m/s**2", Unit::M_S2),
            ("m/s^2", Unit::M_S2),
            ("m/(s*s)", Unit::M_S2),
            ("m / s2", Unit::M_S2),
            ("m/s²", Unit::M_S2),
            ("m/s/s", Unit::M_S2),
            ("m*s^-2", Unit::M_S2),
            ("M/SEC**2", Unit::M_S2),
            ("mm/s**2", Unit::MM_S2),
            ("ft/sec^2", Unit::FT_S2),
            ("in/s**2", Unit::IN_S2),
            ("rad/s**2", Unit::RAD_S2),
            ("rad/(s*s)", Unit::RAD_S2),
            ("rad / s2", Unit::RAD_S2),
            ("radians/second^2", Unit::RAD_S2),
            ("deg/s**2", Unit::DEG_S2),
            ("°/s²", Unit::DEG_S2),
            ("rad/s", Unit::RAD_S),
            ("rad/sec", Unit::RAD_S),
            ("deg/s", Unit::DEG_S),
            ("°/s", Unit::DEG_S),
            ("degrees/second", Unit::DEG_S),
            ("s", Unit::S),
            ("ms", Unit::MS),
            ("msec", Unit::MS),
            ("µs", Unit::US),
        ] {
            let u = Unit::parse(text);
            assert_eq!(u, Some(unit), "{text}");
            assert_eq!(u.map(|u| u.name), Some(unit.iso_name), "{text}");
        }
        for text in ["", "m/s", "N", "Nm", "um", "kg", "rad", "1/s2", "gram/s"] {
            assert_eq!(Unit::parse(text), None, "{text}");
        }
    }

    #[test]
    fn yunits_table() {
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
            let u = Unit::parse_yunits(text);
            assert_eq!(u, Some(unit), "{text}");
            assert_eq!(u.map(|u| u.name), Some(unit.name), "{text}");
        }
        for text in ["", "RADIANS/SEC", "NEWTONS", "G/S", "M/SEC", "S", "RAD/S"] {
            assert_eq!(Unit::parse_yunits(text), None, "{text}");
        }
    }

    #[test]
    fn conversions_are_the_defining_factors() {
        assert_eq!(Unit::G.to_toolchain(1.0), 386.089);
        assert_eq!(Unit::G.to_toolchain(2.0), 2.0 * G);
        // 9.80665 m/s^2 / 0.0254 m/in, computed independently.
        let want = 9.80665 / 0.0254;
        assert!((Unit::M_S2.to_toolchain(9.80665) - want).abs() <= 1e-12 * want);
        assert_eq!(Unit::FT_S2.to_toolchain(2.0), 24.0);
        assert_eq!(Unit::DEG_S.to_toolchain(180.0), PI);
        assert_eq!(Unit::DEG_S2.to_toolchain(90.0), PI / 2.0);
        assert_eq!(Unit::MS.to_toolchain(1.5), 0.0015);
        for x in [0.1, -3.7, 1e-9] {
            assert_eq!(Unit::IN_S2.to_toolchain(x).to_bits(), x.to_bits());
            assert_eq!(Unit::RAD_S2.to_toolchain(x).to_bits(), x.to_bits());
        }
        assert_eq!(Unit::G.from_toolchain(386.089), 1.0);
    }

    #[test]
    fn a_unit_is_one_unit_in_either_spelling() {
        let iso = Unit::parse("m/s**2").unwrap();
        let uds = Unit::parse_yunits("M/SEC**2").unwrap();
        assert_eq!(iso, uds);
        assert_eq!((iso.name, uds.name), ("m/s**2", "m/s^2"));
        assert_eq!((iso.iso_name, uds.iso_name), ("m/s**2", "m/s**2"));
        assert_ne!(Unit::M_S2, Unit::MM_S2);
    }

    #[test]
    fn dimensions() {
        assert_eq!(Quantity::of_dimension("AC"), Some(Quantity::Linear));
        assert_eq!(Quantity::of_dimension("aa"), Some(Quantity::Angular));
        assert_eq!(
            Quantity::of_dimension("AV"),
            Some(Quantity::AngularVelocity)
        );
        assert_eq!(Quantity::of_dimension("TI"), Some(Quantity::Time));
        assert_eq!(Quantity::of_dimension("DS"), None);
    }
}
