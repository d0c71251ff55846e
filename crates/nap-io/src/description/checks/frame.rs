//! `package.frame`: the package's axes in the head, as napinj's `--frame`
//! takes them (a signed axis permutation or the nine numbers of R) or as a
//! TOML 3x3 array. Reading the text and checking the rotation are
//! [`nap_core::criteria::Frame`]'s, napinj's own; here are the TOML array
//! and the description's words for nap-core's errors.

use crate::description::FrameSpec;
use crate::error::quote;
use crate::numbers::fmt_f64;
use nap_core::criteria::{Frame, FrameError, ORTHONORMAL_TOL};

/// A frame: `x=-y,y=x,z=z` (each head axis as a signed package axis), nine
/// numbers in a string, or a 3x3 array; checked to be a rotation.
pub(super) fn parse_frame(v: &toml::Value) -> Result<FrameSpec, String> {
    let (text, frame) = match v {
        toml::Value::String(s) => {
            let frame = s.parse::<Frame>().map_err(|e| message(&e, s))?;
            let text = if s.contains('=') {
                s.clone()
            } else {
                canonical(&frame.matrix())
            };
            (text, frame)
        }
        toml::Value::Array(rows) => {
            let m = array(rows)?;
            let frame = Frame::from_matrix(m).map_err(|e| message(&e, ""))?;
            (canonical(&m), frame)
        }
        other => {
            return Err(format!(
                "expected a string (`x=-y,y=x,z=z`) or a 3x3 array, found a {}",
                other.type_str()
            ))
        }
    };
    Ok(FrameSpec {
        text,
        matrix: frame.matrix(),
    })
}

/// The nine finite numbers of a TOML 3x3 array, row by row.
fn array(rows: &[toml::Value]) -> Result<[[f64; 3]; 3], String> {
    const SHAPE: &str = "a 3x3 array [[r11, r12, r13], [r21, r22, r23], [r31, r32, r33]]";
    let number = |x: &toml::Value| match x {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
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
    Ok(m)
}

/// nap-core's refusal of the frame `text` (the string as written; empty
/// for an array, which only the matrix checks can refuse) in the
/// description's words, as `package.frame` has always said it.
fn message(e: &FrameError, text: &str) -> String {
    match e {
        FrameError::Shape(_) if text.contains('=') => format!(
            "expected three assignments like `x=-y,y=x,z=z`, found {:?}",
            quote(text)
        ),
        FrameError::Shape(_) => format!(
            "expected `x=-y,y=x,z=z` or nine numbers, found {:?}",
            quote(text)
        ),
        FrameError::BadAssignment(part) => format!(
            "{:?} is not an assignment AXIS=[+|-]AXIS with AXIS one of x, y, z",
            quote(part)
        ),
        FrameError::Repeated(..) => format!("an axis appears twice in {:?}", quote(text)),
        FrameError::BadNumber(t) => format!("{:?} is not a finite number", quote(t)),
        FrameError::NotOrthonormal(dev) => format!(
            "the matrix is not orthonormal: R R^T differs from I by {dev:e} (more than \
             {ORTHONORMAL_TOL:e})"
        ),
        FrameError::Mirror(det) => format!(
            "the mapping has determinant {}: a mirror, not a rotation (both frames are \
             right-handed)",
            fmt_f64(*det)
        ),
    }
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
