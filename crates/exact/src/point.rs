//! Exact rational points with cached representations for fast predicates.

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, ToPrimitive, Zero};

use crate::number::format_rational;

/// Integers below this magnitude take the `i128` fast path: differences stay below 2^63 and
/// products of two differences below 2^126.
const SMALL_LIMIT: i64 = 1 << 61;

/// An exact point with rational coordinates.
///
/// Besides `x` and `y` it caches what the predicates need: an f64 approximation (with a flag
/// saying whether its relative error is bounded, i.e. no overflow or underflow), the
/// homogeneous form `(X, Y, W)` with `x = X/W`, `y = Y/W`, `W > 0`, and an `i64` pair when
/// both coordinates are small integers. Equality, hashing and ordering use the exact value.
#[derive(Clone)]
pub struct Point {
    x: BigRational,
    y: BigRational,
    pub(crate) hx: BigInt,
    pub(crate) hy: BigInt,
    pub(crate) hw: BigInt,
    pub(crate) approx: [f64; 2],
    pub(crate) filter_ok: bool,
    pub(crate) small: Option<[i64; 2]>,
}

fn approx_of(r: &BigRational) -> (f64, bool) {
    let f = r.to_f64().unwrap_or(f64::NAN);
    let ok = r.is_zero() || (f.is_finite() && f.abs() > 1e-250 && f.abs() < 1e250);
    (f, ok)
}

impl Point {
    /// A point from exact coordinates.
    pub fn new(x: BigRational, y: BigRational) -> Point {
        let hw = x.denom().lcm(y.denom());
        let hx = x.numer() * (&hw / x.denom());
        let hy = y.numer() * (&hw / y.denom());
        let (fx, okx) = approx_of(&x);
        let (fy, oky) = approx_of(&y);
        let small = if hw.is_one() {
            match (hx.to_i64(), hy.to_i64()) {
                (Some(a), Some(b)) if a.abs() < SMALL_LIMIT && b.abs() < SMALL_LIMIT => {
                    Some([a, b])
                }
                _ => None,
            }
        } else {
            None
        };
        Point {
            x,
            y,
            hx,
            hy,
            hw,
            approx: [fx, fy],
            filter_ok: okx && oky,
            small,
        }
    }

    /// A point with integer coordinates.
    pub fn from_i64(x: i64, y: i64) -> Point {
        Point::new(
            BigRational::from_integer(x.into()),
            BigRational::from_integer(y.into()),
        )
    }

    /// A point with big-integer coordinates.
    pub fn from_ints(x: BigInt, y: BigInt) -> Point {
        Point::new(BigRational::from_integer(x), BigRational::from_integer(y))
    }

    /// The exact x coordinate.
    pub fn x(&self) -> &BigRational {
        &self.x
    }

    /// The exact y coordinate.
    pub fn y(&self) -> &BigRational {
        &self.y
    }

    /// A floating-point approximation, for drawing and heuristics only.
    pub fn to_f64(&self) -> (f64, f64) {
        (self.approx[0], self.approx[1])
    }

    /// Both coordinates are integers.
    pub fn is_integral(&self) -> bool {
        self.hw.is_one()
    }

    /// Bits of all numerators and denominators: a size measure (smaller is simpler).
    pub fn bit_size(&self) -> u64 {
        crate::number::bit_size(&self.x) + crate::number::bit_size(&self.y)
    }

    /// The midpoint of `a` and `b`.
    pub fn midpoint(a: &Point, b: &Point) -> Point {
        let two = BigRational::from_integer(2.into());
        Point::new((&a.x + &b.x) / &two, (&a.y + &b.y) / &two)
    }

    /// `a + t (b - a)`.
    pub fn lerp(a: &Point, b: &Point, t: &BigRational) -> Point {
        Point::new(&a.x + t * (&b.x - &a.x), &a.y + t * (&b.y - &a.y))
    }

    /// The parameter `t` of the orthogonal projection of `p` onto the line through `a` and `b`
    /// (`a + t (b - a)`); `None` when `a == b`.
    pub fn projection_parameter(p: &Point, a: &Point, b: &Point) -> Option<BigRational> {
        let dx = &b.x - &a.x;
        let dy = &b.y - &a.y;
        let len2 = &dx * &dx + &dy * &dy;
        if len2.is_zero() {
            return None;
        }
        Some(((&p.x - &a.x) * &dx + (&p.y - &a.y) * &dy) / len2)
    }

    /// The foot of the perpendicular from `p` onto the line through `a` and `b`.
    pub fn foot(p: &Point, a: &Point, b: &Point) -> Option<Point> {
        Point::projection_parameter(p, a, b).map(|t| Point::lerp(a, b, &t))
    }

    /// Squared Euclidean distance, exactly.
    pub fn distance2(a: &Point, b: &Point) -> BigRational {
        let dx = &a.x - &b.x;
        let dy = &a.y - &b.y;
        &dx * &dx + &dy * &dy
    }

    /// Squared distance in floating point, for heuristics.
    pub fn distance2_f64(a: &Point, b: &Point) -> f64 {
        let dx = a.approx[0] - b.approx[0];
        let dy = a.approx[1] - b.approx[1];
        dx * dx + dy * dy
    }

    /// The point with the largest absolute coordinate value is below 2^bits.
    pub fn fits_bits(&self, bits: u64) -> bool {
        self.hx.bits() <= bits && self.hy.bits() <= bits && self.hw.bits() <= bits
    }
}

impl PartialEq for Point {
    fn eq(&self, other: &Point) -> bool {
        self.x == other.x && self.y == other.y
    }
}
impl Eq for Point {}

impl Hash for Point {
    fn hash<H: Hasher>(&self, state: &mut H) {
        // Not `BigRational::hash`: it recurses over the continued fraction, one stack frame
        // per term, and overflows the stack on long coordinates. The reduced numerator and
        // positive denominator are canonical, so hashing them agrees with `Eq`.
        self.x.numer().hash(state);
        self.x.denom().hash(state);
        self.y.numer().hash(state);
        self.y.denom().hash(state);
    }
}

impl PartialOrd for Point {
    fn partial_cmp(&self, other: &Point) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Point {
    /// Lexicographic: by x, then by y.
    fn cmp(&self, other: &Point) -> Ordering {
        self.x.cmp(&other.x).then_with(|| self.y.cmp(&other.y))
    }
}

impl fmt::Debug for Point {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "({}, {})",
            format_rational(&self.x),
            format_rational(&self.y)
        )
    }
}

impl fmt::Display for Point {
    /// Exact coordinates followed by a float approximation when they are not integers:
    /// `(7/3, 1) ≈ (2.333333, 1)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "({}, {})",
            format_rational(&self.x),
            format_rational(&self.y)
        )?;
        if !self.is_integral() {
            write!(f, " ≈ ({:.6}, {:.6})", self.approx[0], self.approx[1])?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::hash_map::DefaultHasher;

    /// F(k+1)/F(k) has a continued fraction of k ones: the worst case for recursive hashing.
    fn fibonacci_ratio(k: usize) -> BigRational {
        let (mut a, mut b) = (BigInt::one(), BigInt::one());
        for _ in 0..k {
            let next = &a + &b;
            a = b;
            b = next;
        }
        BigRational::new(b, a)
    }

    #[test]
    fn hashing_long_coordinates_does_not_recurse() {
        // A small stack, as on a solver worker thread; the hash must not need one frame per term.
        let handle = std::thread::Builder::new()
            .stack_size(128 * 1024)
            .spawn(|| {
                let x = fibonacci_ratio(4000);
                let p = Point::new(x.clone(), x.clone());
                let q = Point::new(x.clone(), x);
                let h = |pt: &Point| {
                    let mut s = DefaultHasher::new();
                    pt.hash(&mut s);
                    s.finish()
                };
                assert_eq!(h(&p), h(&q));
                assert_ne!(h(&p), h(&Point::from_i64(1, 1)));
            })
            .expect("spawn");
        handle.join().expect("hashing must not overflow the stack");
    }
}
