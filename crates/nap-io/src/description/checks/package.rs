//! `[package]`: the moment arms and their unit, the error-term or
//! coefficient file (and the model that turns error terms into
//! coefficients), the frame of the package's axes in the head.
use super::frame::parse_frame;
use super::{bad, Cx};
use crate::description::raw::RawPackage;
use crate::description::{Calibration, DescriptionError, DescriptionErrorKind, FrameSpec, Package};
use crate::numbers::fmt_f64;
use nap_core::{Arms, Model};
use toml::Spanned;

impl Cx<'_> {
    /// The `[package]` table.
    pub(super) fn package(&self, sp: &Spanned<RawPackage>) -> Result<Package, DescriptionError> {
        let p = sp.get_ref();
        let per_in = self.length_unit("package.arms_unit", &p.arms_unit)?;
        let arms = self.arms(&p.arms, per_in)?;
        let calibration = match (&p.errors, &p.coefficients) {
            (Some(_), Some(c)) => {
                return Err(self.err(
                    c.span(),
                    DescriptionErrorKind::Conflict {
                        first: "package.errors".into(),
                        second: "package.coefficients".into(),
                    },
                ))
            }
            (None, None) => {
                return Err(self.err(
                    sp.span(),
                    DescriptionErrorKind::Missing {
                        key: "package.errors".into(),
                        why: "give the package's error-term file (errors) or its coefficient \
                              file (coefficients)"
                            .into(),
                    },
                ))
            }
            (Some(e), None) => {
                let model = match &p.model {
                    Some(m) => match m.get_ref().as_str() {
                        "exact" => Model::Exact,
                        "first-order" => Model::FirstOrder,
                        "report" => Model::Report,
                        s => {
                            return Err(self.err(
                                m.span(),
                                bad("package.model", "exact, first-order or report", s),
                            ))
                        }
                    },
                    None => Model::Exact,
                };
                Calibration::ErrorTerms {
                    path: self.input_file("package.errors", e)?,
                    model,
                }
            }
            (None, Some(c)) => {
                if let Some(m) = &p.model {
                    return Err(self.err(
                        m.span(),
                        DescriptionErrorKind::Unused {
                            key: "package.model".into(),
                            why: "the coefficients are given; model turns error terms into \
                                  coefficients"
                                .into(),
                        },
                    ));
                }
                Calibration::Coefficients(self.input_file("package.coefficients", c)?)
            }
        };
        let frame = match &p.frame {
            Some(f) => parse_frame(f.get_ref())
                .map_err(|why| self.err(f.span(), DescriptionErrorKind::BadFrame(why)))?,
            None => FrameSpec::identity(),
        };
        Ok(Package {
            arms,
            calibration,
            frame,
        })
    }

    /// `arms`: one moment arm for all three locations, or three, in
    /// inches.
    fn arms(&self, v: &Spanned<toml::Value>, per_in: f64) -> Result<Arms, DescriptionError> {
        const EXPECTED: &str = "a moment arm > 0 for all three locations, or [rho_1, rho_2, rho_3]";
        let fail = |found: String| {
            self.err(
                v.span(),
                DescriptionErrorKind::BadValue {
                    key: "package.arms".into(),
                    expected: EXPECTED.into(),
                    found,
                },
            )
        };
        let number = |x: &toml::Value| match x {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        };
        let values: Vec<f64> = match v.get_ref() {
            toml::Value::Array(a) => {
                let mut out = Vec::with_capacity(3);
                for x in a {
                    out.push(
                        number(x)
                            .ok_or_else(|| fail(format!("a {} in the array", x.type_str())))?,
                    );
                }
                out
            }
            x => vec![number(x).ok_or_else(|| fail(format!("a {}", x.type_str())))?],
        };
        let arms = match values[..] {
            [r] => [r, r, r],
            [a, b, c] => [a, b, c],
            _ => return Err(fail(format!("{} numbers", values.len()))),
        };
        for r in arms {
            if !(r.is_finite() && r > 0.0) {
                return Err(fail(fmt_f64(r)));
            }
        }
        Ok(Arms(arms.map(|r| r / per_in)))
    }
}
