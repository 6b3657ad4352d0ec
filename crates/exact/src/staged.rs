//! Integer formulas written once and evaluated in the cheapest exact width.
//!
//! A [`Formula`] is generic over the integer type. [`evaluate`] first runs it on [`Bound`]s,
//! upper bounds of the magnitudes computed from the actual inputs, and then runs it in `i64`
//! when every output is proved below 2^63, in `i128` when below 2^127, else in `i128` with
//! every operation checked, and in big integers when one overflows. Inputs are bounded below by 1, so the bound of a sum or product is at least
//! that of each operand: every intermediate that feeds an output is bounded by that output's
//! bound, and no machine stage can overflow. (On wasm32 this matters twice: an `i128`
//! product is a runtime call there, and so is a *checked* `i64` product, which needs the
//! high half; a proved `i64` stage is plain 64-bit instructions.)
//!
//! The stages compute the same integers, so whatever the caller builds from them (a point
//! through the canonical homogeneous form, a sign) does not depend on the stage.

use std::ops::{Add, Mul, Neg, Sub};

use num_bigint::BigInt;
use num_traits::{Signed, Zero};

use crate::Point;

/// An integer type a [`Formula`] can be evaluated in: `i64`, `i128`, [`BigInt`] and
/// [`Bound`].
pub trait Int:
    Clone
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + From<i64>
{
}
impl<T> Int for T where
    T: Clone + Add<Output = T> + Sub<Output = T> + Mul<Output = T> + Neg<Output = T> + From<i64>
{
}

/// An integer formula with `N` inputs and `M` outputs, written once for every stage. It must
/// use only `+`, `-`, `*`, negation and integer constants, and branch on nothing: every
/// value the caller tests (a determinant to compare with zero) is one of the outputs.
pub trait Formula<const N: usize, const M: usize> {
    /// The outputs for inputs `v`.
    fn eval<T: Int>(&self, v: [T; N]) -> [T; M];
}

/// An upper bound of an integer's magnitude (at least 1), rounded upwards at every step.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Bound(f64);

/// Each operation's bound is scaled by this: `fl(fl(a·b)·UP) >= a·b` (and likewise for sums),
/// since `(1 - 2^-53)^2 (1 + 2^-50) > 1`.
const UP: f64 = 1.0 + 1.0 / (1u64 << 50) as f64;

impl Bound {
    /// The bound of the integer `v`.
    pub fn of(v: i64) -> Bound {
        Bound((v.unsigned_abs() as f64).max(1.0) * UP)
    }
}

impl From<i64> for Bound {
    fn from(v: i64) -> Bound {
        Bound::of(v)
    }
}
impl Add for Bound {
    type Output = Bound;
    fn add(self, o: Bound) -> Bound {
        Bound((self.0 + o.0) * UP)
    }
}
impl Sub for Bound {
    type Output = Bound;
    fn sub(self, o: Bound) -> Bound {
        Bound((self.0 + o.0) * UP)
    }
}
impl Mul for Bound {
    type Output = Bound;
    fn mul(self, o: Bound) -> Bound {
        Bound(self.0 * o.0 * UP * UP)
    }
}
impl Neg for Bound {
    type Output = Bound;
    fn neg(self) -> Bound {
        self
    }
}

/// An `i128` whose operations are checked; `None` once one overflowed.
#[derive(Clone, Copy, Debug)]
struct Checked(Option<i128>);

impl From<i64> for Checked {
    fn from(v: i64) -> Checked {
        Checked(Some(v.into()))
    }
}
impl Add for Checked {
    type Output = Checked;
    fn add(self, o: Checked) -> Checked {
        Checked(self.0.zip(o.0).and_then(|(a, b)| a.checked_add(b)))
    }
}
impl Sub for Checked {
    type Output = Checked;
    fn sub(self, o: Checked) -> Checked {
        Checked(self.0.zip(o.0).and_then(|(a, b)| a.checked_sub(b)))
    }
}
impl Mul for Checked {
    type Output = Checked;
    fn mul(self, o: Checked) -> Checked {
        Checked(self.0.zip(o.0).and_then(|(a, b)| a.checked_mul(b)))
    }
}
impl Neg for Checked {
    type Output = Checked;
    fn neg(self) -> Checked {
        Checked(self.0.and_then(i128::checked_neg))
    }
}

/// 2^63 and 2^127 as f64 (exact).
const I64_LIMIT: f64 = 9_223_372_036_854_775_808.0;
const I128_LIMIT: f64 = I64_LIMIT * I64_LIMIT * 2.0;

/// A formula's outputs, in the width [`evaluate`] chose.
#[derive(Clone, Debug, PartialEq)]
pub enum Staged<const M: usize> {
    /// Every output below 2^63 in magnitude.
    I64([i64; M]),
    /// Every output below 2^127 in magnitude.
    I128([i128; M]),
    /// Big integers.
    Big([BigInt; M]),
}

/// Evaluates `f` exactly: in `i64` or `i128` when `small` holds the inputs and their bounds
/// prove the outputs fit, else in big integers on `big()` (the same inputs).
pub fn evaluate<F, const N: usize, const M: usize>(
    f: &F,
    small: Option<[i64; N]>,
    big: impl FnOnce() -> [BigInt; N],
) -> Staged<M>
where
    F: Formula<N, M>,
{
    if let Some(v) = small {
        let bound = f
            .eval(v.map(Bound::of))
            .iter()
            .fold(0.0f64, |m, b| m.max(b.0));
        if bound < I64_LIMIT {
            return Staged::I64(f.eval(v));
        }
        if bound < I128_LIMIT {
            return Staged::I128(f.eval(v.map(i128::from)));
        }
        // The bound ignores cancellation (differences of nearby points are small): checked
        // `i128` still often holds the values.
        let checked = f.eval(v.map(|x| Checked(Some(i128::from(x)))));
        if checked.iter().all(|c| c.0.is_some()) {
            return Staged::I128(checked.map(|c| c.0.expect("checked above")));
        }
        return Staged::Big(f.eval(v.map(BigInt::from)));
    }
    Staged::Big(f.eval(big()))
}

impl<const M: usize> Staged<M> {
    /// Output `i` is zero.
    pub fn is_zero(&self, i: usize) -> bool {
        match self {
            Staged::I64(v) => v[i] == 0,
            Staged::I128(v) => v[i] == 0,
            Staged::Big(v) => v[i].is_zero(),
        }
    }

    /// The sign of output `i` (-1, 0 or 1).
    pub fn signum(&self, i: usize) -> i32 {
        match self {
            Staged::I64(v) => v[i].signum() as i32,
            Staged::I128(v) => v[i].signum() as i32,
            Staged::Big(v) => {
                if v[i].is_zero() {
                    0
                } else if v[i].is_negative() {
                    -1
                } else {
                    1
                }
            }
        }
    }

    /// The point with homogeneous coordinates outputs `(x, y, w)` (any sign of `w`); `None`
    /// when `w` is zero. The same canonical point whatever the stage.
    pub fn point(&self, x: usize, y: usize, w: usize) -> Option<Point> {
        match self {
            Staged::I64(v) => Point::from_homogeneous_i64_signed(v[x], v[y], v[w]),
            Staged::I128(v) => Point::from_homogeneous_i128(v[x], v[y], v[w]),
            Staged::Big(v) => Point::from_homogeneous(v[x].clone(), v[y].clone(), v[w].clone()),
        }
    }
}

/// The homogeneous entries `(X, Y, W)` of `K` points, flattened (`N = 3K`), as machine
/// integers when every point is short (entries below 2^62).
pub fn homogeneous_small<const N: usize>(points: &[&Point]) -> Option<[i64; N]> {
    assert_eq!(3 * points.len(), N, "three entries per point");
    let mut out = [0i64; N];
    for (k, p) in points.iter().enumerate() {
        out[3 * k..3 * k + 3].copy_from_slice(&p.homogeneous_i64()?);
    }
    Some(out)
}

/// The same entries as big integers.
pub fn homogeneous_big<const N: usize>(points: &[&Point]) -> [BigInt; N] {
    assert_eq!(3 * points.len(), N, "three entries per point");
    std::array::from_fn(|i| {
        let (x, y, w) = points[i / 3].homogeneous();
        [x, y, w][i % 3].clone()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// (a·b − c)² · d + a: degree 5 with a cancellation.
    struct Poly;
    impl Formula<4, 2> for Poly {
        fn eval<T: Int>(&self, [a, b, c, d]: [T; 4]) -> [T; 2] {
            let e = a.clone() * b - c;
            [e.clone() * e * d + a.clone(), -a * T::from(3)]
        }
    }

    fn input() -> impl Strategy<Value = i64> {
        prop_oneof![
            -20i64..20,
            (any::<i64>(), 0u32..64).prop_map(|(v, s)| v >> s),
            any::<i64>(),
        ]
    }

    proptest! {
        #[test]
        fn every_stage_gives_the_big_integer_values(v in proptest::array::uniform4(input())) {
            // Debug builds check every machine operation for overflow: a wrong bound panics.
            let want = Poly.eval(v.map(BigInt::from));
            let got = evaluate(&Poly, Some(v), || unreachable!("small inputs given"));
            let values: [BigInt; 2] = match &got {
                Staged::I64(r) => r.map(BigInt::from),
                Staged::I128(r) => r.map(BigInt::from),
                Staged::Big(r) => r.clone(),
            };
            prop_assert_eq!(&values, &want);
            for (i, w) in want.iter().enumerate() {
                prop_assert_eq!(got.is_zero(i), w.is_zero());
                prop_assert_eq!(got.signum(i), i32::from(w.signum().is_positive()) - i32::from(w.is_negative()));
            }
            prop_assert_eq!(evaluate(&Poly, None, || v.map(BigInt::from)), Staged::Big(want));
        }
    }

    #[test]
    fn stages_follow_the_bounds() {
        let stage = |v: [i64; 4]| match evaluate(&Poly, Some(v), || unreachable!()) {
            Staged::I64(_) => 64,
            Staged::I128(_) => 128,
            Staged::Big(_) => 0,
        };
        assert_eq!(stage([3, 4, 5, 6]), 64);
        assert_eq!(stage([1 << 10, 1 << 10, 1, 1 << 10]), 64);
        assert_eq!(stage([1 << 20, 1 << 20, 1, 1 << 20]), 128);
        assert_eq!(stage([1 << 40, 1 << 40, 1, 1 << 40]), 0);
        // A zero input does not hide the size of what it multiplies.
        assert_eq!(stage([1 << 40, 1 << 40, 0, 0]), 0);
        // Cancellation: the bound is above 2^127, the values are small (checked i128).
        assert_eq!(stage([1 << 31, 1 << 31, (1 << 62) - 5, 4]), 128);
    }
}
