//! `[processing]` (zero-offset window, CFC and its standard, `omega0`,
//! method, interpolation) and `[point]` (the point of `napfld --at`).
use super::{bad, numbers, Cx};
use crate::description::raw::{RawPoint, RawProcessing};
use crate::description::{CfcStandard, DescriptionError, DescriptionErrorKind, Processing};
use nap_core::{Interp, Method, Vec3};

impl Cx<'_> {
    /// The `[processing]` table.
    pub(super) fn processing(&self, p: &RawProcessing) -> Result<Processing, DescriptionError> {
        let mut out = Processing::default();
        if let Some(z) = &p.zero {
            match z.get_ref()[..] {
                [t0, t1] if t0.is_finite() && t1.is_finite() && t0 < t1 => {
                    out.zero = Some([t0, t1])
                }
                _ => {
                    return Err(self.err(
                        z.span(),
                        DescriptionErrorKind::BadValue {
                            key: "processing.zero".into(),
                            expected: "[T0, T1] in s, finite, T0 < T1".into(),
                            found: numbers(z.get_ref()),
                        },
                    ))
                }
            }
        }
        if let Some(c) = &p.cfc {
            out.cfc = Some(self.cfc("processing.cfc", c)?);
        }
        if let Some(s) = &p.standard {
            // nap-core's names (napcfc's `--standard`).
            out.standard = match s.get_ref().parse::<CfcStandard>() {
                Ok(standard) => standard,
                Err(_) => {
                    return Err(self.err(
                        s.span(),
                        bad("processing.standard", "j211 or iso6487", s.get_ref()),
                    ))
                }
            };
        }
        if let Some(w) = &p.omega0 {
            out.omega0 = self.vec3("processing.omega0", w, "[WX, WY, WZ] in rad/s, finite")?;
        }
        if let Some(m) = &p.method {
            out.method = match m.get_ref().as_str() {
                "rk4" => Method::Rk4,
                "euler" => Method::Euler,
                "rk4-frozen" => Method::Rk4Frozen,
                s => {
                    return Err(self.err(
                        m.span(),
                        bad("processing.method", "rk4, euler or rk4-frozen", s),
                    ))
                }
            };
        }
        if let Some(i) = &p.interp {
            out.interp = match i.get_ref().as_str() {
                "linear" => Interp::Linear,
                "cubic" => Interp::Cubic,
                "quintic" => Interp::Quintic,
                s => {
                    return Err(self.err(
                        i.span(),
                        bad("processing.interp", "linear, cubic or quintic", s),
                    ))
                }
            };
        }
        Ok(out)
    }

    /// The `[point]` table: `napfld --at`'s point, in inches.
    pub(super) fn point(&self, p: &RawPoint) -> Result<Vec3, DescriptionError> {
        let per_in = self.length_unit("point.unit", &p.unit)?;
        let at = self.vec3("point.at", &p.at, "[X, Y, Z] in point.unit, finite")?;
        Ok(at / per_in)
    }
}
