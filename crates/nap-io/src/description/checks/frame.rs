//! `package.frame`: the package's axes in the head, as napinj's `--frame`
//! takes them (a signed axis permutation or the nine numbers of R) or as a
//! TOML 3x3 array; checked to be a rotation.

use crate::description::FrameSpec;
use crate::error::quote;
use crate::numbers::fmt_f64;
use nap_core::criteria::ORTHONORMAL_TOL;

/// A frame: `x=-y,y=x,z=z` (each head axis as a signed package axis), nine
/// numbers in a string, or a 3x3 array; checked to be a rotation.
pub(super) fn parse_frame(v: &toml::Value) -> Result<FrameSpec, String> {
    let number = |x: &toml::Value| match x {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    let (text, m) = match v {
        toml::Value::String(s) if s.contains('=') => (s.clone(), permutation(s)?),
        toml::Value::String(s) => {
            let tokens: Vec<&str> = s
                .split(|c: char| c == ',' || c.is_whitespace())
                .filter(|t| !t.is_empty())
                .collect();
            if tokens.len() != 9 {
                return Err(format!(
                    "expected `x=-y,y=x,z=z` or nine numbers, found {:?}",
                    quote(s)
                ));
            }
            let mut m = [[0.0; 3]; 3];
            for (k, t) in tokens.iter().enumerate() {
                m[k / 3][k % 3] = t
                    .parse::<f64>()
                    .ok()
                    .filter(|f| f.is_finite())
                    .ok_or_else(|| format!("{:?} is not a finite number", quote(t)))?;
            }
            (canonical(&m), m)
        }
        toml::Value::Array(rows) => {
            const SHAPE: &str = "a 3x3 array [[r11, r12, r13], [r21, r22, r23], [r31, r32, r33]]";
            if rows.len() != 3 {
                return Err(format!("expected {SHAPE}, found {} rows", rows.len()));
            }
            let mut m = [[0.0; 3]; 3];
            for (i, row) in rows.iter().enumerate() {
                let toml::Value::Array(row) = row else {
                    return Err(format!(
                        "expected {SHAPE}, row {} is a {}",
                        i + 1,
                        row.type_str()
                    ));
                };
                if row.len() != 3 {
                    return Err(format!(
                        "expected {SHAPE}, row {} has {} values",
                        i + 1,
                        row.len()
                    ));
                }
                for (j, x) in row.iter().enumerate() {
                    m[i][j] = number(x)
                        .filter(|f| f.is_finite())
                        .ok_or_else(|| format!("row {} holds {}, not a finite number", i + 1, x))?;
                }
            }
            (canonical(&m), m)
        }
        other => {
            return Err(format!(
                "expected a string (`x=-y,y=x,z=z`) or a 3x3 array, found a {}",
                other.type_str()
            ))
        }
    };
    check_rotation(&m)?;
    Ok(FrameSpec { text, matrix: m })
}

/// The nine numbers of a matrix frame, row by row, as napinj's `--frame`
/// takes them.
fn canonical(m: &[[f64; 3]; 3]) -> String {
    m.iter()
        .flatten()
        .map(|x| fmt_f64(*x))
        .collect::<Vec<_>>()
        .join(",")
}

/// `x=-y,y=x,z=z`: head axis = signed package axis, each once.
fn permutation(s: &str) -> Result<[[f64; 3]; 3], String> {
    let axis = |c: &str| match c.trim() {
        "x" | "X" => Some(0),
        "y" | "Y" => Some(1),
        "z" | "Z" => Some(2),
        _ => None,
    };
    let mut m = [[0.0; 3]; 3];
    let mut head_seen = [false; 3];
    let mut pkg_seen = [false; 3];
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!(
            "expected three assignments like `x=-y,y=x,z=z`, found {:?}",
            quote(s)
        ));
    }
    for part in parts {
        let assignment_err = || {
            format!(
                "{:?} is not an assignment AXIS=[+|-]AXIS with AXIS one of x, y, z",
                quote(part.trim())
            )
        };
        let (h, p) = part.split_once('=').ok_or_else(assignment_err)?;
        let p = p.trim();
        let (sign, p) = match p.strip_prefix('-') {
            Some(rest) => (-1.0, rest),
            None => (1.0, p.strip_prefix('+').unwrap_or(p)),
        };
        let (h, p) = (
            axis(h).ok_or_else(assignment_err)?,
            axis(p).ok_or_else(assignment_err)?,
        );
        if head_seen[h] || pkg_seen[p] {
            return Err(format!("an axis appears twice in {:?}", quote(s)));
        }
        head_seen[h] = true;
        pkg_seen[p] = true;
        m[h][p] = sign;
    }
    Ok(m)
}

/// Orthonormal within [`ORTHONORMAL_TOL`] and determinant +1: a
/// mirror would flip the axial vectors (angular velocity, acceleration).
fn check_rotation(m: &[[f64; 3]; 3]) -> Result<(), String> {
    let mut dev: f64 = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            let dot: f64 = (0..3).map(|k| m[i][k] * m[j][k]).sum();
            let want = if i == j { 1.0 } else { 0.0 };
            dev = dev.max((dot - want).abs());
        }
    }
    if dev.is_nan() || dev > ORTHONORMAL_TOL {
        return Err(format!(
            "the matrix is not orthonormal: R R^T differs from I by {dev:e} (more than \
             {ORTHONORMAL_TOL:e})"
        ));
    }
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if det < 0.0 {
        return Err(format!(
            "the mapping has determinant {}: a mirror, not a rotation (both frames are \
             right-handed)",
            fmt_f64(det)
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_parse_and_refuse_mirrors() {
        let f = parse_frame(&toml::Value::String("x=-y,y=x,z=z".into())).unwrap();
        assert_eq!(
            f.matrix,
            [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
        );
        let mirror = parse_frame(&toml::Value::String("x=y,y=x,z=z".into())).unwrap_err();
        assert!(mirror.contains("mirror"), "{mirror}");
        let twice = parse_frame(&toml::Value::String("x=y,y=y,z=z".into())).unwrap_err();
        assert!(twice.contains("twice"), "{twice}");
        let nine = parse_frame(&toml::Value::String("0 -1 0, 1 0 0, 0 0 1".into())).unwrap();
        assert_eq!(nine.matrix, f.matrix);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let rows = toml::Value::Array(vec![
            toml::Value::Array(vec![h.into(), (-h).into(), 0.0.into()]),
            toml::Value::Array(vec![h.into(), h.into(), 0.0.into()]),
            toml::Value::Array(vec![0.into(), 0.into(), 1.into()]),
        ]);
        assert!(parse_frame(&rows).is_ok());
        // Six digits of 1/sqrt2 pass the tolerance; two do not.
        let six = parse_frame(&toml::Value::String(
            "0.707107 -0.707107 0 0.707107 0.707107 0 0 0 1".into(),
        ));
        assert!(six.is_ok(), "{six:?}");
        let two = parse_frame(&toml::Value::String(
            "0.71 -0.71 0 0.71 0.71 0 0 0 1".into(),
        ));
        assert!(two.unwrap_err().contains("orthonormal"));
    }
}
