//! `[outputs]`: the csv trace and the ISO-MME test, the outputs' CFCs, the
//! codes of the ISO-MME test's channels (checked whole as they will be
//! written).
use super::{bad, Cx};
use crate::description::raw::RawOutputs;
use crate::description::{DescriptionError, DescriptionErrorKind, OutputCfc, Outputs};
use crate::isomme::{CodeMap, MapError, OUTPUT_NAMES};
use toml::Spanned;

impl Cx<'_> {
    /// The `[outputs]` table, its codes at the point of `--at` when one is
    /// given.
    pub(super) fn outputs(
        &self,
        o: Option<&Spanned<RawOutputs>>,
        at_point: bool,
    ) -> Result<Outputs, DescriptionError> {
        let mut codes = CodeMap::standard();
        if at_point {
            codes = codes.at_point();
        }
        let Some(o) = o else {
            return Ok(Outputs {
                csv: None,
                isomme: None,
                cfc: OutputCfc::default(),
                codes,
            });
        };
        let o = o.get_ref();
        let path = |v: &Spanned<String>, key: &str| {
            if v.get_ref().is_empty() {
                Err(self.err(v.span(), bad(key, "a path", "")))
            } else {
                Ok(self.resolve(v.get_ref()))
            }
        };
        let csv = o.csv.as_ref().map(|v| path(v, "outputs.csv")).transpose()?;
        let isomme = o
            .isomme
            .as_ref()
            .map(|v| path(v, "outputs.isomme"))
            .transpose()?;
        if let (Some(a), Some(b), Some(v)) = (&csv, &isomme, &o.isomme) {
            if a == b {
                return Err(self.err(
                    v.span(),
                    DescriptionErrorKind::Conflict {
                        first: "outputs.csv".into(),
                        second: "outputs.isomme (the same path)".into(),
                    },
                ));
            }
        }
        let mut cfc = OutputCfc::default();
        if let Some(c) = &o.cfc {
            let c = c.get_ref();
            let one = |v: &Option<Spanned<i64>>, key: &str| {
                v.as_ref().map(|v| self.cfc(key, v)).transpose()
            };
            cfc.linear = one(&c.linear, "outputs.cfc.linear")?;
            cfc.angular_acceleration =
                one(&c.angular_acceleration, "outputs.cfc.angular_acceleration")?;
            cfc.angular_velocity = one(&c.angular_velocity, "outputs.cfc.angular_velocity")?;
        }
        if let Some(sp) = &o.codes {
            if isomme.is_none() {
                return Err(self.err(
                    sp.span(),
                    DescriptionErrorKind::Unused {
                        key: "outputs.codes".into(),
                        why: "no ISO-MME output (outputs.isomme) to name channels in".into(),
                    },
                ));
            }
            for (i, v) in sp.get_ref().entries().into_iter().enumerate() {
                let Some(v) = v else { continue };
                let name = OUTPUT_NAMES[i];
                let code_err = |e: MapError, note: &'static str| {
                    let key = format!("outputs.codes.{name}");
                    let kind = match e {
                        MapError::Code { error, .. } => {
                            DescriptionErrorKind::Code { key, error, note }
                        }
                        // The names are the map's own: no other error.
                        other => DescriptionErrorKind::Toml(format!("{key}: {other}")),
                    };
                    self.err(v.span(), kind)
                };
                codes.set(name, v.get_ref()).map_err(|e| code_err(e, ""))?;
                // A written code must be whole: `?` only as the filter
                // letter, which the CFC fills in.
                codes.output_code(name, cfc.of(name)).map_err(|e| {
                    code_err(
                        e,
                        " (an output's code is written whole: `?` may stand only for the \
                         filter letter, which the output's CFC fills in)",
                    )
                })?;
            }
        }
        Ok(Outputs {
            csv,
            isomme,
            cfc,
            codes,
        })
    }
}
