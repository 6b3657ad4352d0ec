//! Exact comparisons that let floats decide when they provably can.
//!
//! Sorting rational points compares big integers (cross-multiplied fractions); most pairs are
//! far apart, and then the f64 approximations (relative error ≤ 2^-52) already give the
//! exact answer.

use std::cmp::Ordering;

use nonobtuse_exact::{BigRational, Point};

/// Floats decide only when the gap is far beyond their rounding error.
const REL_GAP: f64 = 1e-9;

/// Exact `a.cmp(b)` given their approximations `fa`, `fb`.
pub(crate) fn cmp_coord(a: &BigRational, fa: f64, b: &BigRational, fb: f64) -> Ordering {
    if fa.is_finite() && fb.is_finite() {
        let gap = REL_GAP * (fa.abs() + fb.abs()) + f64::MIN_POSITIVE * 1e10;
        if fa < fb - gap {
            return Ordering::Less;
        }
        if fa > fb + gap {
            return Ordering::Greater;
        }
    }
    a.cmp(b)
}

/// Exact lexicographic order of points (by x, then y), as `Point::cmp`.
pub(crate) fn cmp_points(p: &Point, q: &Point) -> Ordering {
    let ((px, py), (qx, qy)) = (p.to_f64(), q.to_f64());
    cmp_coord(p.x(), px, q.x(), qx).then_with(|| cmp_coord(p.y(), py, q.y(), qy))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nonobtuse_exact::parse_rational;

    #[test]
    fn agrees_with_exact_order() {
        let vals = [
            "0",
            "1/3",
            "333333333333/1000000000000",
            "-5",
            "1000000000000000000001",
            "1e0",
        ];
        let pts: Vec<Point> = vals
            .iter()
            .filter_map(|v| parse_rational(v).ok())
            .flat_map(|x| {
                vals.iter()
                    .filter_map(|v| parse_rational(v).ok())
                    .map(move |y| Point::new(x.clone(), y))
            })
            .collect();
        for p in &pts {
            for q in &pts {
                assert_eq!(cmp_points(p, q), p.cmp(q), "{p:?} {q:?}");
            }
        }
    }
}
