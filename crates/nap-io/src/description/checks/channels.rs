//! `[channels]`: where the nine raw channels are (an ISO-MME test, a CSV
//! file, or each entry its own spec), what they carry (unit, time base),
//! and the options of the formats that need them. Each key group is its
//! own check, run in the order below, so that the first error reported is
//! the same whatever the table holds.

use super::{bad, bad_number, kind_of, Cx, Kind};
use crate::channels::ChannelRef;
use crate::delimited::{ColumnRef, DelimitedOptions, TimeColumn};
use crate::description::raw::RawChannels;
use crate::description::{Channels, DescriptionError, DescriptionErrorKind};
use crate::error::quote;
use crate::isomme::{check_pattern, is_test_path, CodeMap, Fill, RAW_NAMES};
use crate::units::{Quantity, Unit};
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A byte span of the description's text.
type Span = std::ops::Range<usize>;

/// The nine references, and for each what it carries and the span of its
/// entry.
type Refs = ([ChannelRef; 9], Vec<(Kind, Span)>);

/// Why a CSV option does nothing.
const NO_CSV: &str = "no channel is a CSV column";

impl Cx<'_> {
    /// The `[channels]` table.
    pub(super) fn channels(&self, sp: &Spanned<RawChannels>) -> Result<Channels, DescriptionError> {
        let c = sp.get_ref();
        let (iso_test, csv_file) = self.sources(c)?;
        let (refs, kinds) = self.refs(sp, iso_test.as_deref(), csv_file.as_deref())?;
        let unit = self.unit(c, &kinds)?;
        let any_column = kinds.iter().any(|(k, _)| *k == Kind::Column);
        let any_iso = kinds
            .iter()
            .any(|(k, _)| matches!(k, Kind::SelfDescribed { iso: true }));
        let delimited = self.delimited(c, any_column, unit)?;
        let fill = self.fill(c, any_iso)?;
        let dt = self.dt(sp, &kinds, &delimited)?;
        let samples = self.samples(c)?;
        Ok(Channels {
            refs,
            unit,
            dt,
            samples,
            fill,
            delimited,
        })
    }

    /// `isomme` or `csv`, the source whose defaults name the channels: the
    /// test (checked to exist and to be a test's path) or the file.
    fn sources(
        &self,
        c: &RawChannels,
    ) -> Result<(Option<PathBuf>, Option<PathBuf>), DescriptionError> {
        if let (Some(_), Some(csv)) = (&c.isomme, &c.csv) {
            return Err(self.err(
                csv.span(),
                DescriptionErrorKind::Conflict {
                    first: "channels.isomme".into(),
                    second: "channels.csv".into(),
                },
            ));
        }
        let iso_test = match &c.isomme {
            Some(t) => {
                let p = self.resolve(t.get_ref());
                if t.get_ref().is_empty() || !p.exists() {
                    return Err(self.err(
                        t.span(),
                        DescriptionErrorKind::NoSuchInput {
                            key: "channels.isomme".into(),
                            what: "ISO-MME test",
                            path: p.display().to_string(),
                        },
                    ));
                }
                if !is_test_path(&p) {
                    return Err(self.err(
                        t.span(),
                        bad(
                            "channels.isomme",
                            "an ISO-MME test: its folder, its .mme or .chn file, or a .zip",
                            t.get_ref(),
                        ),
                    ));
                }
                Some(p)
            }
            None => None,
        };
        let csv_file = match &c.csv {
            Some(f) => Some(self.input_file("channels.csv", f)?),
            None => None,
        };
        Ok((iso_test, csv_file))
    }

    /// The nine entries in [`RAW_NAMES`] order, a missing one defaulted
    /// from the source (its standard code, or the column of its name), each
    /// with what it carries and its entry's span (the table's for a
    /// default); no channel named twice.
    fn refs(
        &self,
        sp: &Spanned<RawChannels>,
        iso_test: Option<&Path>,
        csv_file: Option<&Path>,
    ) -> Result<Refs, DescriptionError> {
        let std = CodeMap::standard();
        let mut refs = Vec::with_capacity(9);
        let mut kinds = Vec::with_capacity(9);
        for (i, entry) in sp.get_ref().entries().into_iter().enumerate() {
            let ch = RAW_NAMES[i];
            let key = format!("channels.{ch}");
            let r = match entry {
                Some(v) => self.channel_value(&key, v, iso_test, csv_file)?,
                None => match (iso_test, csv_file) {
                    (Some(t), _) => ChannelRef::IsoMme {
                        test: t.to_path_buf(),
                        code: std.get(ch).unwrap_or_default().to_string(),
                    },
                    (_, Some(f)) => ChannelRef::Column {
                        file: f.to_path_buf(),
                        column: ColumnRef::Name(ch.to_string()),
                    },
                    _ => {
                        return Err(self.err(
                            sp.span(),
                            DescriptionErrorKind::MissingChannel { channel: ch },
                        ))
                    }
                },
            };
            let span = entry.as_ref().map_or(sp.span(), |v| v.span());
            kinds.push((kind_of(&r), span));
            refs.push(r);
        }
        // One channel for two accelerometers is a slip that no later check
        // finds: the outputs would be wrong, not refused.
        for (i, r) in refs.iter().enumerate() {
            if let Some(j) = refs[..i].iter().position(|q| q == r) {
                return Err(self.err(
                    kinds[i].1.clone(),
                    DescriptionErrorKind::Toml(format!(
                        "channels.{} names the same channel as channels.{}: each of the nine \
                         accelerometers is a channel of its own",
                        RAW_NAMES[i], RAW_NAMES[j]
                    )),
                ));
            }
        }
        // Nine entries went in, so nine come out; the error cannot happen.
        let refs: [ChannelRef; 9] = refs.try_into().map_err(|_| {
            self.err(
                sp.span(),
                DescriptionErrorKind::Toml("expected nine channels".into()),
            )
        })?;
        Ok((refs, kinds))
    }

    /// `unit`: required exactly when some channel carries none.
    fn unit(
        &self,
        c: &RawChannels,
        kinds: &[(Kind, Span)],
    ) -> Result<Option<Unit>, DescriptionError> {
        let needs_unit = kinds
            .iter()
            .find(|(k, _)| matches!(k, Kind::Ascii | Kind::Column));
        match (&c.unit, needs_unit) {
            (Some(u), Some(_)) => Ok(Some(self.linear_unit("channels.unit", u)?)),
            (Some(u), None) => Err(self.err(
                u.span(),
                DescriptionErrorKind::Unused {
                    key: "channels.unit".into(),
                    why: "every channel carries its own unit (ISO-MME, UDS-1992)".into(),
                },
            )),
            (None, Some((k, span))) => {
                let what = if *k == Kind::Ascii {
                    "an ASCII channel file"
                } else {
                    "a CSV column"
                };
                let which = RAW_NAMES[kinds.iter().position(|(kk, _)| kk == k).unwrap_or(0)];
                Err(self.err(
                    span.clone(),
                    DescriptionErrorKind::Missing {
                        key: "channels.unit".into(),
                        why: format!(
                            "{which} is {what}, which carries no unit (g, m/s**2, in/s**2, ...)"
                        ),
                    },
                ))
            }
            (None, None) => Ok(None),
        }
    }

    /// A key that does nothing here.
    fn unused(&self, key: &str, v: Span, why: &str) -> DescriptionError {
        self.err(
            v,
            DescriptionErrorKind::Unused {
                key: key.to_string(),
                why: why.to_string(),
            },
        )
    }

    /// How CSV columns are read: `delimiter`, `time`, `time_unit`,
    /// `skip_lines` (each refused when no channel is a CSV column), and the
    /// channels' `unit`.
    fn delimited(
        &self,
        c: &RawChannels,
        any_column: bool,
        unit: Option<Unit>,
    ) -> Result<DelimitedOptions, DescriptionError> {
        let mut delimited = DelimitedOptions {
            unit,
            ..DelimitedOptions::default()
        };
        if let Some(d) = &c.delimiter {
            if !any_column {
                return Err(self.unused("channels.delimiter", d.span(), NO_CSV));
            }
            delimited.delimiter = Some(match d.get_ref().as_str() {
                "tab" | "\t" => b'\t',
                s if s.len() == 1 && s.is_ascii() && !s.contains(['"', '\n', '\r']) => {
                    s.as_bytes()[0]
                }
                s => {
                    return Err(self.err(
                        d.span(),
                        bad(
                            "channels.delimiter",
                            "one ASCII character (`,`, `;`, `|`, ...) or \"tab\"",
                            s,
                        ),
                    ))
                }
            });
        }
        if let Some(t) = &c.time {
            if !any_column {
                return Err(self.unused("channels.time", t.span(), NO_CSV));
            }
            let s = t.get_ref().as_str();
            delimited.time = if s == "none" {
                TimeColumn::None
            } else if let Some(k) = s.strip_prefix('#') {
                match k.parse::<usize>() {
                    Ok(k) if k >= 1 => TimeColumn::Column(ColumnRef::Index(k)),
                    _ => {
                        return Err(self.err(
                            t.span(),
                            bad(
                                "channels.time",
                                "a column name, #K (1-based) or \"none\"",
                                s,
                            ),
                        ))
                    }
                }
            } else if s.is_empty() {
                return Err(self.err(
                    t.span(),
                    bad(
                        "channels.time",
                        "a column name, #K (1-based) or \"none\"",
                        s,
                    ),
                ));
            } else {
                TimeColumn::Column(ColumnRef::Name(s.to_string()))
            };
        }
        if let Some(u) = &c.time_unit {
            if !any_column {
                return Err(self.unused("channels.time_unit", u.span(), NO_CSV));
            }
            delimited.time_unit = match Unit::parse(u.get_ref()) {
                Some(unit) if unit.quantity == Quantity::Time => unit,
                _ => {
                    return Err(self.err(
                        u.span(),
                        DescriptionErrorKind::BadUnit {
                            key: "channels.time_unit".into(),
                            found: u.get_ref().clone(),
                            expected: "a unit of time: s, ms or us".into(),
                        },
                    ))
                }
            };
        }
        if let Some(n) = &c.skip_lines {
            if !any_column {
                return Err(self.unused("channels.skip_lines", n.span(), NO_CSV));
            }
            let v = *n.get_ref();
            delimited.skip_lines = usize::try_from(v).map_err(|_| {
                self.err(
                    n.span(),
                    bad("channels.skip_lines", "a whole number >= 0", &v.to_string()),
                )
            })?;
        }
        Ok(delimited)
    }

    /// `novalue`: how NOVALUE samples are filled, for ISO-MME channels only.
    fn fill(&self, c: &RawChannels, any_iso: bool) -> Result<Fill, DescriptionError> {
        let Some(f) = &c.novalue else {
            return Ok(Fill::Refuse);
        };
        if !any_iso {
            return Err(self.unused(
                "channels.novalue",
                f.span(),
                "no channel is an ISO-MME channel (only those have NOVALUE samples)",
            ));
        }
        match f.get_ref().as_str() {
            "refuse" => Ok(Fill::Refuse),
            "linear" => Ok(Fill::Linear),
            "hold" => Ok(Fill::Hold),
            s => Err(self.err(
                f.span(),
                bad("channels.novalue", "refuse, linear or hold", s),
            )),
        }
    }

    /// `dt`: the interval of channels that state none; refused when every
    /// channel states its own, required when none does.
    fn dt(
        &self,
        sp: &Spanned<RawChannels>,
        kinds: &[(Kind, Span)],
        delimited: &DelimitedOptions,
    ) -> Result<Option<f64>, DescriptionError> {
        match &sp.get_ref().dt {
            Some(d) => {
                let v = *d.get_ref();
                if !(v.is_finite() && v > 0.0) {
                    return Err(self.err(
                        d.span(),
                        bad_number("channels.dt", "a finite sample interval > 0 (s)", v),
                    ));
                }
                if kinds
                    .iter()
                    .all(|(k, _)| matches!(k, Kind::SelfDescribed { .. }))
                {
                    return Err(self.unused(
                        "channels.dt",
                        d.span(),
                        "every channel states its own time base (ISO-MME, UDS-1992)",
                    ));
                }
                Ok(Some(v))
            }
            None => {
                // Without a time base anywhere, the channels cannot be
                // placed in time at all.
                let timed = kinds.iter().any(|(k, _)| match k {
                    Kind::SelfDescribed { .. } => true,
                    Kind::Ascii => false,
                    Kind::Column => delimited.time != TimeColumn::None,
                });
                if !timed {
                    return Err(self.err(
                        sp.span(),
                        DescriptionErrorKind::Missing {
                            key: "channels.dt".into(),
                            why: "no channel carries a time base (ASCII files, CSV without \
                                  a time column)"
                                .into(),
                        },
                    ));
                }
                Ok(None)
            }
        }
    }

    /// `samples`: the first N samples of every channel.
    fn samples(&self, c: &RawChannels) -> Result<Option<u64>, DescriptionError> {
        let Some(n) = &c.samples else {
            return Ok(None);
        };
        let v = *n.get_ref();
        match u64::try_from(v) {
            Ok(k) if k >= 1 => Ok(Some(k)),
            _ => Err(self.err(
                n.span(),
                bad("channels.samples", "a whole number >= 1", &v.to_string()),
            )),
        }
    }

    /// One channel entry: a string (a code with `isomme`, a column with
    /// `csv`, else a spec) or `{ spec = "..." }` (a spec in any case).
    fn channel_value(
        &self,
        key: &str,
        v: &Spanned<toml::Value>,
        iso: Option<&Path>,
        csv: Option<&Path>,
    ) -> Result<ChannelRef, DescriptionError> {
        const EXPECTED: &str = "a string (a code with `isomme`, a column with `csv`, else a \
                                channel spec) or { spec = \"FILE[:CODE|:NAME|:#K]\" }";
        match v.get_ref() {
            toml::Value::String(s) => match (iso, csv) {
                (Some(test), _) => match check_pattern(s) {
                    Ok(code) => Ok(ChannelRef::IsoMme {
                        test: test.to_path_buf(),
                        code,
                    }),
                    Err(error) => Err(self.err(
                        v.span(),
                        DescriptionErrorKind::Code {
                            key: key.to_string(),
                            error,
                            note: "",
                        },
                    )),
                },
                (_, Some(file)) => {
                    let column = match s.strip_prefix('#') {
                        Some(k) => match k.parse::<usize>() {
                            Ok(k) if k >= 1 => ColumnRef::Index(k),
                            _ => {
                                return Err(self.err(
                                    v.span(),
                                    bad(key, "a column's header or #K (1-based)", s),
                                ))
                            }
                        },
                        None if s.is_empty() => {
                            return Err(self
                                .err(v.span(), bad(key, "a column's header or #K (1-based)", s)))
                        }
                        None => ColumnRef::Name(s.clone()),
                    };
                    Ok(ChannelRef::Column {
                        file: file.to_path_buf(),
                        column,
                    })
                }
                _ => self.spec(key, s, v.span()),
            },
            toml::Value::Table(t) => match (t.len(), t.get("spec")) {
                (1, Some(toml::Value::String(s))) => self.spec(key, s, v.span()),
                _ => Err(self.err(
                    v.span(),
                    DescriptionErrorKind::BadValue {
                        key: key.to_string(),
                        expected: EXPECTED.to_string(),
                        found: format!(
                            "a table with keys {}",
                            t.keys()
                                .map(|k| format!("`{k}`"))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    },
                )),
            },
            other => Err(self.err(
                v.span(),
                DescriptionErrorKind::BadValue {
                    key: key.to_string(),
                    expected: EXPECTED.to_string(),
                    found: format!("a {}", other.type_str()),
                },
            )),
        }
    }

    /// A channel spec in the toolchain's syntax, its path relative to the
    /// description: [`crate::channels::parse_spec`], the tools' one parser
    /// (the whole spec as a path first; then `TEST:CODE` split at the last
    /// colon; then `FILE:NAME` at the colon whose left part is an existing
    /// file).
    fn spec(
        &self,
        key: &str,
        s: &str,
        span: std::ops::Range<usize>,
    ) -> Result<ChannelRef, DescriptionError> {
        let r = self.parse_spec(key, s, span.clone())?;
        // A FIFO or a device would block the reading of the description
        // (its first bytes tell an ASCII file from a UDS one) or never end.
        let file = match &r {
            ChannelRef::File(p) | ChannelRef::Column { file: p, .. } => Some(p),
            ChannelRef::IsoMme { .. } => None,
        };
        if let Some(p) = file {
            if !std::fs::metadata(p).is_ok_and(|m| m.is_file()) {
                return Err(self.err(
                    span,
                    bad(
                        key,
                        "a channel spec naming a regular file (not a folder, a FIFO or a device)",
                        s,
                    ),
                ));
            }
        }
        Ok(r)
    }
    /// [`crate::channels::parse_spec`] relative to the description's
    /// folder, its error under the key.
    fn parse_spec(
        &self,
        key: &str,
        s: &str,
        span: std::ops::Range<usize>,
    ) -> Result<ChannelRef, DescriptionError> {
        crate::channels::parse_spec(s, Some(self.base)).map_err(|e| {
            self.err(
                span.clone(),
                DescriptionErrorKind::BadSpec {
                    key: key.to_string(),
                    spec: quote(s),
                    reason: e.reason(),
                },
            )
        })
    }
    /// A unit of linear acceleration, in ISO-MME's spellings.
    fn linear_unit(&self, key: &str, u: &Spanned<String>) -> Result<Unit, DescriptionError> {
        match Unit::parse(u.get_ref()) {
            Some(unit) if unit.quantity == Quantity::Linear => Ok(unit),
            parsed => {
                let found = match parsed {
                    Some(p) => format!("{} ({})", u.get_ref(), p.quantity.describe()),
                    None => u.get_ref().clone(),
                };
                Err(self.err(
                    u.span(),
                    DescriptionErrorKind::BadUnit {
                        key: key.to_string(),
                        found,
                        expected: "a unit of linear acceleration: g, m/s**2, cm/s**2, mm/s**2, \
                                   ft/s**2 or in/s**2"
                            .into(),
                    },
                ))
            }
        }
    }
}
