//! Mapping a package's axes to the SAE J211 head axes (x forward, y right,
//! z down; SAE J211-1 sign convention, the head's anatomical frame).
//!
//! A frame is a rotation R with `head = R package`. It is written either as
//! a signed axis permutation, one assignment per head axis,
//!
//! ```text
//! x=-y,y=x,z=z        head x = -(package y), head y = package x, head z = package z
//! ```
//!
//! or as the nine numbers of R row by row (commas and/or blanks between
//! them), checked orthonormal to [`ORTHONORMAL_TOL`] with determinant +1.
//! A mirror (determinant -1) is refused in both forms: both frames are
//! right-handed, and a mirror would flip angular velocity and acceleration
//! (axial vectors) the wrong way. The same R applies to linear
//! acceleration, angular acceleration and angular velocity.

use crate::Vec3;
use nalgebra::SMatrix;
use std::str::FromStr;
use thiserror::Error;

type Mat3 = SMatrix<f64, 3, 3>;

/// The largest |R R^T - I| entry accepted for a matrix frame: six
/// significant digits (0.707107 for 1/sqrt2) pass.
pub const ORTHONORMAL_TOL: f64 = 1e-6;

/// A rotation from package axes to head axes: `head = R package`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame(Mat3);

/// Why a frame specification cannot be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FrameError {
    /// Not three assignments or nine numbers.
    #[error("a frame is three assignments like `x=-y,y=x,z=z` or nine numbers (got `{0}`)")]
    Shape(String),
    /// An assignment is not `AXIS=[+|-]AXIS`.
    #[error("`{0}` is not an assignment AXIS=[+|-]AXIS with AXIS one of x, y, z")]
    BadAssignment(String),
    /// A head axis is assigned twice, or a package axis used twice.
    #[error("axis {0} appears twice in `{1}`")]
    Repeated(char, String),
    /// A number cannot be read.
    #[error("`{0}` is not a finite number")]
    BadNumber(String),
    /// The matrix is not orthonormal.
    #[error(
        "the matrix is not orthonormal: R R^T differs from I by {0} (more than {ORTHONORMAL_TOL})"
    )]
    NotOrthonormal(f64),
    /// The mapping is a mirror, not a rotation.
    #[error(
        "the mapping has determinant {0}: a mirror, not a rotation (both frames are right-handed)"
    )]
    Mirror(f64),
}

impl Default for Frame {
    fn default() -> Self {
        Frame::identity()
    }
}

impl Frame {
    /// The package axes are the head axes.
    pub fn identity() -> Frame {
        Frame(Mat3::identity())
    }

    /// A frame from its matrix (rows = head axes in package components),
    /// checked as [`FromStr`] checks the nine-number form.
    pub fn from_matrix(r: [[f64; 3]; 3]) -> Result<Frame, FrameError> {
        for row in &r {
            for v in row {
                if !v.is_finite() {
                    return Err(FrameError::BadNumber(v.to_string()));
                }
            }
        }
        let m = Mat3::from_fn(|i, j| r[i][j]);
        // The largest deviation, a NaN passed over: entries so large that
        // a product overflows give an inf - inf off the diagonal, but then
        // their row's diagonal is inf, which is what is reported.
        let dev = (m * m.transpose() - Mat3::identity())
            .iter()
            .fold(0.0_f64, |d, x| d.max(x.abs()));
        if dev > ORTHONORMAL_TOL {
            return Err(FrameError::NotOrthonormal(dev));
        }
        let det = m.determinant();
        if det < 0.0 {
            return Err(FrameError::Mirror(det));
        }
        Ok(Frame(m))
    }

    /// The matrix R (head = R package).
    pub fn matrix(&self) -> [[f64; 3]; 3] {
        let m = &self.0;
        [
            [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
            [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
            [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
        ]
    }

    /// A package-axes vector in head axes.
    pub fn apply(&self, v: &Vec3) -> Vec3 {
        self.0 * v
    }

    /// Whether this is the identity (nothing to map).
    pub fn is_identity(&self) -> bool {
        self.0 == Mat3::identity()
    }
}

/// 0, 1, 2 for x, y, z.
fn axis(c: &str) -> Option<usize> {
    match c {
        "x" | "X" => Some(0),
        "y" | "Y" => Some(1),
        "z" | "Z" => Some(2),
        _ => None,
    }
}

impl FromStr for Frame {
    type Err = FrameError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.contains('=') {
            parse_permutation(s)
        } else {
            let tokens: Vec<&str> = s
                .split(|c: char| c == ',' || c.is_whitespace())
                .filter(|t| !t.is_empty())
                .collect();
            if tokens.len() != 9 {
                return Err(FrameError::Shape(s.to_string()));
            }
            let mut r = [[0.0; 3]; 3];
            for (k, t) in tokens.iter().enumerate() {
                let v: f64 = t
                    .parse()
                    .map_err(|_| FrameError::BadNumber(t.to_string()))?;
                if !v.is_finite() {
                    return Err(FrameError::BadNumber(t.to_string()));
                }
                r[k / 3][k % 3] = v;
            }
            Frame::from_matrix(r)
        }
    }
}

/// `x=-y,y=x,z=z`: each head axis once, each package axis once.
fn parse_permutation(s: &str) -> Result<Frame, FrameError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(FrameError::Shape(s.to_string()));
    }
    let mut m = Mat3::zeros();
    let (mut head_seen, mut pkg_seen) = ([false; 3], [false; 3]);
    for part in parts {
        let bad = || FrameError::BadAssignment(part.to_string());
        let (lhs, rhs) = part.split_once('=').ok_or_else(bad)?;
        let h = axis(lhs.trim()).ok_or_else(bad)?;
        let rhs = rhs.trim();
        let (sign, name) = match rhs.strip_prefix('-') {
            Some(rest) => (-1.0, rest.trim()),
            None => (1.0, rhs.strip_prefix('+').unwrap_or(rhs).trim()),
        };
        let p = axis(name).ok_or_else(bad)?;
        if head_seen[h] {
            return Err(FrameError::Repeated(['x', 'y', 'z'][h], s.to_string()));
        }
        if pkg_seen[p] {
            return Err(FrameError::Repeated(['x', 'y', 'z'][p], s.to_string()));
        }
        head_seen[h] = true;
        pkg_seen[p] = true;
        m[(h, p)] = sign;
    }
    let det = m.determinant();
    if det < 0.0 {
        return Err(FrameError::Mirror(det));
    }
    Ok(Frame(m))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_signed_permutation_maps_components() {
        let f: Frame = "x=-y,y=x,z=z".parse().unwrap();
        let v = Vec3::new(1.0, 2.0, 3.0);
        assert_eq!(f.apply(&v), Vec3::new(-2.0, 1.0, 3.0));
        assert_eq!(
            f.matrix(),
            [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
        );
        // Blanks, capitals and an explicit plus are fine; order is free.
        let g: Frame = " Z = +z , y = X , x = - Y ".parse().unwrap();
        assert_eq!(g, f);
        assert!("x=x,y=y,z=z".parse::<Frame>().unwrap().is_identity());
        // Upside down and backwards: x=-x, y=y, z=-z is a rotation (det +1).
        let u: Frame = "x=-x,y=y,z=-z".parse().unwrap();
        assert_eq!(u.apply(&v), Vec3::new(-1.0, 2.0, -3.0));
    }

    #[test]
    fn a_rotation_matrix_is_checked() {
        let c = std::f64::consts::FRAC_1_SQRT_2;
        let f: Frame = "0.707107 -0.707107 0, 0.707107 0.707107 0, 0 0 1"
            .parse()
            .unwrap();
        let v = f.apply(&Vec3::new(1.0, 0.0, 0.0));
        assert!((v - Vec3::new(c, c, 0.0)).norm() < 1e-6);
        assert!(matches!(
            "0.7071 -0.7071 0 0.7071 0.7071 0 0 0 1".parse::<Frame>(),
            Err(FrameError::NotOrthonormal(_))
        ));
        assert!(matches!(
            "1 0 0 0 1 0 0 0 -1".parse::<Frame>(),
            Err(FrameError::Mirror(_))
        ));
        // Entries so large that R R^T overflows (an inf - inf off the
        // diagonal): the deviation is the infinite diagonal's, not the NaN's
        // nor a later entry's (199).
        assert_eq!(
            "1e308 1e308 0 10 -10 0 0 0 1".parse::<Frame>(),
            Err(FrameError::NotOrthonormal(f64::INFINITY))
        );
        assert!(matches!(
            "1 0 0 0 1 0 0 0".parse::<Frame>(),
            Err(FrameError::Shape(_))
        ));
        assert!(matches!(
            "1 0 0 0 1 0 0 0 one".parse::<Frame>(),
            Err(FrameError::BadNumber(_))
        ));
        assert!(matches!(
            "1 0 0 0 1 0 0 0 inf".parse::<Frame>(),
            Err(FrameError::BadNumber(_))
        ));
    }

    #[test]
    fn bad_permutations_are_refused() {
        for (s, want) in [
            ("x=-y,y=x", "shape"),
            ("x=-y,y=x,z=z,x=x", "shape"),
            ("x=-y,y=x,z=w", "assignment"),
            ("x=-y,y=x,zz", "assignment"),
            ("x=-y,x=x,z=z", "repeated"),
            ("x=y,y=y,z=z", "repeated"),
            ("x=y,y=x,z=z", "mirror"),
        ] {
            let e = s.parse::<Frame>().unwrap_err();
            let ok = match want {
                "shape" => matches!(e, FrameError::Shape(_)),
                "assignment" => matches!(e, FrameError::BadAssignment(_)),
                "repeated" => matches!(e, FrameError::Repeated(..)),
                _ => matches!(e, FrameError::Mirror(_)),
            };
            assert!(ok, "{s}: {e}");
        }
    }
}
