//! Exact rational points with cached representations for fast predicates.

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, OnceLock};

use num_bigint::{BigInt, Sign};
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, PrimInt, Signed, ToPrimitive, Zero};

use crate::number::format_rational;
use crate::staged::{self, Formula, Int};

/// Integers below this magnitude take the `i128` fast path: differences stay below 2^63 and
/// products of two differences below 2^126.
const SMALL_LIMIT: i64 = 1 << 61;

/// An exact point with rational coordinates.
///
/// A point is *short* when its canonical homogeneous form `(X, Y, W)` (`x = X/W`, `y = Y/W`,
/// `W > 0`, gcd 1) has entries below [`HMID_LIMIT`]: most Steiner points. A short point keeps
/// that form and its reduced coordinates inline as machine integers, and builds the
/// big-integer forms ([`Point::x`], [`Point::y`], [`Point::homogeneous`]) only when asked
/// (each in a cell shared by clones), so constructing, cloning, comparing and hashing it
/// allocate nothing. A long point holds both big forms from the start. Either way it caches
/// what the predicates need: an f64 approximation (with a flag saying whether its relative
/// error is bounded, i.e. no overflow or underflow), the size in bits, and which
/// machine-integer stages apply. Equality, hashing and ordering use the exact value.
#[derive(Clone)]
pub struct Point {
    pub(crate) approx: [f64; 2],
    /// The canonical `(X, Y, W)` when short (else zeros).
    h: [i64; 3],
    /// The reduced coordinates `[x numerator, x denominator, y numerator, y denominator]`
    /// (denominators positive) when short (else zeros).
    r: [i64; 4],
    /// [`Point::bit_size`].
    bits: u64,
    /// [`FILTER_OK`], [`SHORT`], [`HSMALL`], [`SMALL`].
    flags: u8,
    /// `[x, y]`; always filled for a long point.
    rat: OnceLock<Arc<[BigRational; 2]>>,
    /// `[X, Y, W]`; always filled for a long point.
    hom: OnceLock<Arc<[BigInt; 3]>>,
}

/// The f64 image has a bounded relative error (no overflow or underflow).
const FILTER_OK: u8 = 1;
/// Short: `h` and `r` hold the point; entries of `h` are below [`HMID_LIMIT`].
const SHORT: u8 = 2;
/// Short with entries of `h` below [`HSMALL_LIMIT`].
const HSMALL: u8 = 4;
/// An integer point (`W = 1`) with coordinates below [`SMALL_LIMIT`].
const SMALL: u8 = 8;

/// Homogeneous coordinates below this magnitude take the `i128` stages of [`Point`]'s order
/// and of the dot-product sign: a product of two is below 2^124, a difference of two such
/// products below 2^125.
pub(crate) const HMID_LIMIT: i64 = 1 << 62;

/// Homogeneous coordinates below this magnitude take the `i64`/`i128` exact stages: a
/// product of two is below 2^62, a 2×2 minor below 2^63, and a product of two minors (or of
/// a minor and an entry) fits `i128` with room for the sums.
pub(crate) const HSMALL_LIMIT: i64 = 1 << 31;

/// Integers that fit here take the machine-integer normalisation in
/// [`Point::from_homogeneous`] and [`Point::new`]: negation and the exact divisions below
/// cannot overflow.
const NORM_LIMIT: u128 = 1 << 126;

/// gcd by the binary algorithm: no division, which for `u128` is a library call on wasm32;
/// `gcd(0, b) = b`. Callers take `u64` where the values fit, because on wasm32 every `u128`
/// shift and compare is a multi-word sequence.
fn binary_gcd<T: PrimInt>(mut a: T, mut b: T) -> T {
    if a.is_zero() {
        return b;
    }
    if b.is_zero() {
        return a;
    }
    let shift = (a | b).trailing_zeros() as usize;
    a = a >> a.trailing_zeros() as usize;
    loop {
        b = b >> b.trailing_zeros() as usize;
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b = b - a;
        if b.is_zero() {
            return a << shift;
        }
    }
}

/// [`binary_gcd`] on `u128`.
pub(crate) fn gcd_u128(a: u128, b: u128) -> u128 {
    binary_gcd(a, b)
}

/// [`binary_gcd`] on `u64`.
pub(crate) fn gcd_u64(a: u64, b: u64) -> u64 {
    binary_gcd(a, b)
}

/// Integers of magnitude at most this convert to `f64` exactly (53-bit significand).
const F64_EXACT: u64 = 1 << 53;

/// `n / d` (reduced, `d > 0`) as `f64`, the same value `BigRational::to_f64` gives: for
/// `|n|, d <= 2^53` that is the quotient of the two exact conversions (num-rational's own
/// fast track, one correctly rounded division); otherwise `None`.
fn approx_small(n: i64, d: i64) -> Option<f64> {
    (n.unsigned_abs() <= F64_EXACT && d.unsigned_abs() <= F64_EXACT).then(|| n as f64 / d as f64)
}

/// `v` as an `i128` of magnitude below [`NORM_LIMIT`].
fn norm_small(v: &BigInt) -> Option<i128> {
    v.to_i128().filter(|x| x.unsigned_abs() < NORM_LIMIT)
}

fn big(v: i128) -> BigInt {
    BigInt::from(v)
}

fn approx_of(r: &BigRational) -> (f64, bool) {
    let f = r.to_f64().unwrap_or(f64::NAN);
    let ok = r.is_zero() || (f.is_finite() && f.abs() > 1e-250 && f.abs() < 1e250);
    (f, ok)
}

/// `BigInt::bits` of `v`.
fn bits_i64(v: i64) -> u64 {
    u64::from(64 - v.unsigned_abs().leading_zeros())
}

/// Feeds `state` exactly what `BigInt::from(v).hash(state)` feeds it (num-bigint 0.4: the
/// sign, then the magnitude's digits as a slice; `u64` digits on 64-bit targets, `u32`
/// elsewhere), so short and long points hash alike and hashes do not change with the form.
fn hash_i64<H: Hasher>(v: i64, state: &mut H) {
    let sign = match v.cmp(&0) {
        Ordering::Less => Sign::Minus,
        Ordering::Equal => Sign::NoSign,
        Ordering::Greater => Sign::Plus,
    };
    sign.hash(state);
    if v == 0 {
        return;
    }
    let m = v.unsigned_abs();
    #[cfg(target_pointer_width = "64")]
    [m].hash(state);
    #[cfg(not(target_pointer_width = "64"))]
    {
        let (lo, hi) = (m as u32, (m >> 32) as u32);
        if hi == 0 {
            [lo].hash(state);
        } else {
            [lo, hi].hash(state);
        }
    }
}

impl Point {
    /// A point from exact coordinates.
    pub fn new(x: BigRational, y: BigRational) -> Point {
        // The same canonical form in machine integers when the parts are short.
        if let (Some(nx), Some(dx), Some(ny), Some(dy)) = (
            x.numer().to_i64(),
            x.denom().to_i64(),
            y.numer().to_i64(),
            y.denom().to_i64(),
        ) && dx > 0
            && dy > 0
        {
            // W = lcm(dx, dy), X = nx·(W/dx), Y = ny·(W/dy): canonical because the
            // coordinates are reduced. In i64 while it fits, else i128 (below 2^126).
            let g = gcd_u64(dx as u64, dy as u64) as i64;
            if let Some(hw) = (dx / g).checked_mul(dy)
                && let Some(hx) = nx.checked_mul(hw / dx)
                && let Some(hy) = ny.checked_mul(hw / dy)
            {
                let (r, h) = ([nx, dx, ny, dy], [hx, hy, hw]);
                if let Some(flags) = short_flags(h) {
                    let approx = match (approx_small(nx, dx), approx_small(ny, dy)) {
                        (Some(fx), Some(fy)) => ([fx, fy], FILTER_OK),
                        _ => {
                            let ((fx, okx), (fy, oky)) = (approx_of(&x), approx_of(&y));
                            ([fx, fy], if okx && oky { FILTER_OK } else { 0 })
                        }
                    };
                    let p = Point::short(h, r, approx.0, flags | approx.1);
                    let _ = p.rat.set(Arc::new([x, y]));
                    return p;
                }
                return Point::from_parts(x, y, hx.into(), hy.into(), hw.into());
            }
            let (nx, dx, ny, dy) = (nx as i128, dx as i128, ny as i128, dy as i128);
            let g = g as i128;
            let hw = dx / g * dy;
            let (hx, hy) = (nx * (hw / dx), ny * (hw / dy));
            return Point::from_parts(x, y, big(hx), big(hy), big(hw));
        }
        let hw = x.denom().lcm(y.denom());
        let hx = x.numer() * (&hw / x.denom());
        let hy = y.numer() * (&hw / y.denom());
        Point::from_parts(x, y, hx, hy, hw)
    }

    /// A short point from its canonical form, reduced coordinates, f64 image and flags;
    /// the big forms stay unbuilt.
    fn short(h: [i64; 3], r: [i64; 4], approx: [f64; 2], flags: u8) -> Point {
        Point {
            approx,
            h,
            r,
            bits: r.iter().map(|&v| bits_i64(v)).sum(),
            flags,
            rat: OnceLock::new(),
            hom: OnceLock::new(),
        }
    }

    /// Assembles a point from its reduced coordinates and canonical homogeneous form,
    /// filling in the caches the predicates use.
    fn from_parts(x: BigRational, y: BigRational, hx: BigInt, hy: BigInt, hw: BigInt) -> Point {
        let (fx, okx) = approx_of(&x);
        let (fy, oky) = approx_of(&y);
        let filter = if okx && oky { FILTER_OK } else { 0 };
        let short = match (hx.to_i64(), hy.to_i64(), hw.to_i64()) {
            (Some(a), Some(b), Some(c)) => short_flags([a, b, c]).map(|f| ([a, b, c], f)),
            _ => None,
        };
        let (h, r, flags) = match short {
            Some((h, f)) => {
                // |reduced parts| <= |X|, W: they fit too.
                let part = |v: &BigInt| v.to_i64().expect("reduced parts of a short point");
                let r = [x.numer(), x.denom(), y.numer(), y.denom()].map(part);
                (h, r, f | filter)
            }
            None => ([0; 3], [0; 4], filter),
        };
        let bits = crate::number::bit_size(&x) + crate::number::bit_size(&y);
        Point {
            approx: [fx, fy],
            h,
            r,
            bits,
            flags,
            rat: OnceLock::from(Arc::new([x, y])),
            hom: OnceLock::from(Arc::new([hx, hy, hw])),
        }
    }

    /// The point `(x / w, y / w)` from homogeneous integers; `None` when `w` is zero.
    /// Cheaper than building the two rationals first: one common reduction instead of one
    /// per arithmetic step, which is what makes the constructions below fast.
    pub fn from_homogeneous(x: BigInt, y: BigInt, w: BigInt) -> Option<Point> {
        if w.is_zero() {
            return None;
        }
        let (x, y, w) = if w.is_negative() {
            (-x, -y, -w)
        } else {
            (x, y, w)
        };
        if let (Some(x), Some(y), Some(w)) = (norm_small(&x), norm_small(&y), norm_small(&w)) {
            return Some(Point::from_homogeneous_small(x, y, w));
        }
        // Reduce each coordinate once; gcd(X, Y, W) = gcd(gx, gy) then comes cheaply, and
        // with it divided out W is the lcm of the reduced denominators: canonical.
        let gx = x.gcd(&w);
        let gy = y.gcd(&w);
        let rx = BigRational::new_raw(&x / &gx, &w / &gx);
        let ry = BigRational::new_raw(&y / &gy, &w / &gy);
        let g = gx.gcd(&gy);
        let (hx, hy, hw) = if g.is_one() {
            (x, y, w)
        } else {
            (x / &g, y / &g, w / &g)
        };
        Some(Point::from_parts(rx, ry, hx, hy, hw))
    }

    /// [`Point::from_homogeneous`] on `i128` entries: the machine-integer reductions when
    /// they fit, without building big integers first; the same point.
    pub fn from_homogeneous_i128(x: i128, y: i128, w: i128) -> Option<Point> {
        if w == 0 {
            return None;
        }
        let (x, y, w) = match (x.unsigned_abs(), y.unsigned_abs(), w.unsigned_abs()) {
            (a, b, c) if a < NORM_LIMIT && b < NORM_LIMIT && c < NORM_LIMIT => {
                if w < 0 {
                    (-x, -y, -w)
                } else {
                    (x, y, w)
                }
            }
            _ => return Point::from_homogeneous(big(x), big(y), big(w)),
        };
        Some(Point::from_homogeneous_small(x, y, w))
    }

    /// [`Point::from_homogeneous`] on `i64` entries (any sign of `w`); `None` when `w` is
    /// zero. The same point, without building big integers.
    pub(crate) fn from_homogeneous_i64_signed(x: i64, y: i64, w: i64) -> Option<Point> {
        if w == 0 {
            return None;
        }
        if x == i64::MIN || y == i64::MIN || w == i64::MIN {
            return Point::from_homogeneous_i128(x.into(), y.into(), w.into());
        }
        Some(if w < 0 {
            Point::from_homogeneous_i64(-x, -y, -w)
        } else {
            Point::from_homogeneous_i64(x, y, w)
        })
    }

    /// [`Point::from_homogeneous`] for `w > 0` and magnitudes below [`NORM_LIMIT`]: the same
    /// reductions in machine integers, so the result is the same canonical point.
    fn from_homogeneous_small(x: i128, y: i128, w: i128) -> Point {
        if let (Ok(x), Ok(y), Ok(w)) = (i64::try_from(x), i64::try_from(y), i64::try_from(w))
            && x != i64::MIN
            && y != i64::MIN
        {
            return Point::from_homogeneous_i64(x, y, w);
        }
        let gx = gcd_u128(x.unsigned_abs(), w as u128) as i128;
        let gy = gcd_u128(y.unsigned_abs(), w as u128) as i128;
        let rx = BigRational::new_raw(big(x / gx), big(w / gx));
        let ry = BigRational::new_raw(big(y / gy), big(w / gy));
        let g = gcd_u128(gx as u128, gy as u128) as i128;
        Point::from_parts(rx, ry, big(x / g), big(y / g), big(w / g))
    }

    /// [`Point::from_homogeneous_small`] for entries that fit `i64` (`|x|, |y| < 2^63`,
    /// `0 < w < 2^63`): the same reductions in 64-bit integers, so the same canonical point.
    fn from_homogeneous_i64(x: i64, y: i64, w: i64) -> Point {
        let gx = gcd_u64(x.unsigned_abs(), w as u64) as i64;
        let gy = gcd_u64(y.unsigned_abs(), w as u64) as i64;
        let (rxn, rxd, ryn, ryd) = (x / gx, w / gx, y / gy, w / gy);
        let g = gcd_u64(gx as u64, gy as u64) as i64;
        let (hx, hy, hw) = (x / g, y / g, w / g);
        // |coordinates| <= 2^53 with denominators <= 2^53: a nonzero value lies in
        // [2^-53, 2^53], inside the (1e-250, 1e250) range `approx_of` accepts.
        if let (Some(fx), Some(fy), Some(flags)) = (
            approx_small(rxn, rxd),
            approx_small(ryn, ryd),
            short_flags([hx, hy, hw]),
        ) {
            return Point::short(
                [hx, hy, hw],
                [rxn, rxd, ryn, ryd],
                [fx, fy],
                flags | FILTER_OK,
            );
        }
        let rx = BigRational::new_raw(rxn.into(), rxd.into());
        let ry = BigRational::new_raw(ryn.into(), ryd.into());
        Point::from_parts(rx, ry, hx.into(), hy.into(), hw.into())
    }

    /// A point from two fractions of machine integers, `(xn / xd, yn / yd)` (any signs, not
    /// necessarily reduced); `None` when a denominator is zero. The same point as
    /// [`Point::new`] on the two rationals, without building them when it is short.
    pub fn from_ratios(xn: i64, xd: i64, yn: i64, yd: i64) -> Option<Point> {
        if xd == 0 || yd == 0 {
            return None;
        }
        // (xn·yd, yn·xd) / (xd·yd): below 2^126, exactly what `from_homogeneous` reduces.
        let (xn, xd, yn, yd) = (
            i128::from(xn),
            i128::from(xd),
            i128::from(yn),
            i128::from(yd),
        );
        Point::from_homogeneous_i128(xn * yd, yn * xd, xd * yd)
    }

    /// The homogeneous form `(X, Y, W)`: `x = X / W`, `y = Y / W`, `W > 0`, gcd 1.
    pub fn homogeneous(&self) -> (&BigInt, &BigInt, &BigInt) {
        let [x, y, w] = &**self.hom();
        (x, y, w)
    }

    /// The big-integer homogeneous form, built on first use for a short point.
    fn hom(&self) -> &Arc<[BigInt; 3]> {
        self.hom.get_or_init(|| Arc::new(self.h.map(BigInt::from)))
    }

    /// The exact coordinates, built on first use for a short point.
    fn rat(&self) -> &Arc<[BigRational; 2]> {
        self.rat.get_or_init(|| {
            let [xn, xd, yn, yd] = self.r.map(BigInt::from);
            Arc::new([BigRational::new_raw(xn, xd), BigRational::new_raw(yn, yd)])
        })
    }

    pub(crate) fn hx(&self) -> &BigInt {
        &self.hom()[0]
    }

    pub(crate) fn hy(&self) -> &BigInt {
        &self.hom()[1]
    }

    pub(crate) fn hw(&self) -> &BigInt {
        &self.hom()[2]
    }

    /// The f64 image has a bounded relative error.
    #[inline]
    pub(crate) fn filter_ok(&self) -> bool {
        self.flags & FILTER_OK != 0
    }

    /// `(X, Y)` when the point is an integer point with coordinates below 2^61.
    #[inline]
    pub(crate) fn small(&self) -> Option<[i64; 2]> {
        (self.flags & SMALL != 0).then_some([self.h[0], self.h[1]])
    }

    /// `(X, Y, W)` when each is below [`HSMALL_LIMIT`] in magnitude: rational points with
    /// short coordinates (most Steiner points) then take machine-integer exact stages.
    #[inline]
    pub(crate) fn hsmall(&self) -> Option<[i64; 3]> {
        (self.flags & HSMALL != 0).then_some(self.h)
    }

    /// `(X, Y, W)` when each is below [`HMID_LIMIT`] in magnitude (a superset of `hsmall`):
    /// the dot-product sign and the order then take exact `i128` differences instead of big
    /// integers.
    #[inline]
    pub(crate) fn hmid(&self) -> Option<[i64; 3]> {
        (self.flags & SHORT != 0).then_some(self.h)
    }

    /// `(X, Y, W)` as machine integers when the point is short (entries below 2^62).
    pub fn homogeneous_i64(&self) -> Option<[i64; 3]> {
        self.hmid()
    }

    /// A point with integer coordinates.
    pub fn from_i64(x: i64, y: i64) -> Point {
        Point::from_ratios(x, 1, y, 1).expect("unit denominators")
    }

    /// A point with big-integer coordinates.
    pub fn from_ints(x: BigInt, y: BigInt) -> Point {
        Point::new(BigRational::from_integer(x), BigRational::from_integer(y))
    }

    /// The exact x coordinate.
    pub fn x(&self) -> &BigRational {
        &self.rat()[0]
    }

    /// The exact y coordinate.
    pub fn y(&self) -> &BigRational {
        &self.rat()[1]
    }

    /// A floating-point approximation, for drawing and heuristics only.
    pub fn to_f64(&self) -> (f64, f64) {
        (self.approx[0], self.approx[1])
    }

    /// Both coordinates are integers.
    pub fn is_integral(&self) -> bool {
        if self.flags & SHORT != 0 {
            self.h[2] == 1
        } else {
            self.hw().is_one()
        }
    }

    /// Bits of all numerators and denominators: a size measure (smaller is simpler).
    pub fn bit_size(&self) -> u64 {
        self.bits
    }

    /// The midpoint of `a` and `b`.
    pub fn midpoint(a: &Point, b: &Point) -> Point {
        staged::evaluate(&Midpoint, staged::homogeneous_small(&[a, b]), || {
            staged::homogeneous_big(&[a, b])
        })
        .point(0, 1, 2)
        .expect("positive weights")
    }

    /// `a + t (b - a)`.
    ///
    /// In homogeneous integers, with t = n/d (d > 0) and D = B·Wa − A·Wb:
    /// `(A·Wb·d + n·D) / (Wa·Wb·d)`; one reduction at the end instead of one per rational
    /// operation.
    pub fn lerp(a: &Point, b: &Point, t: &BigRational) -> Point {
        let (n, d) = (t.numer(), t.denom());
        let small = match (a.hmid(), b.hmid(), n.to_i64(), d.to_i64()) {
            (Some([ax, ay, aw]), Some([bx, by, bw]), Some(n), Some(d)) => {
                Some([ax, ay, aw, bx, by, bw, n, d])
            }
            _ => None,
        };
        staged::evaluate(&Lerp, small, || {
            let [ax, ay, aw, bx, by, bw] = staged::homogeneous_big(&[a, b]);
            [ax, ay, aw, bx, by, bw, n.clone(), d.clone()]
        })
        .point(0, 1, 2)
        .expect("positive weights")
    }

    /// The parameter `t` of the orthogonal projection of `p` onto the line through `a` and `b`
    /// (`a + t (b - a)`); `None` when `a == b`.
    pub fn projection_parameter(p: &Point, a: &Point, b: &Point) -> Option<BigRational> {
        let dx = b.x() - a.x();
        let dy = b.y() - a.y();
        let len2 = &dx * &dx + &dy * &dy;
        if len2.is_zero() {
            return None;
        }
        Some(((p.x() - a.x()) * &dx + (p.y() - a.y()) * &dy) / len2)
    }

    /// The foot of the perpendicular from `p` onto the line through `a` and `b`.
    pub fn foot(p: &Point, a: &Point, b: &Point) -> Option<Point> {
        Point::foot_where(p, a, b, false)
    }

    /// The foot of `p` on segment ab when it lies strictly between `a` and `b`.
    pub fn foot_inside_segment(p: &Point, a: &Point, b: &Point) -> Option<Point> {
        Point::foot_where(p, a, b, true)
    }

    /// In homogeneous integers, with d = (b − a)·Wa·Wb and e = (p − a)·Wp·Wa:
    /// t = (e·d)·Wb / ((d·d)·Wp) and foot = (A·(d·d)·Wp + (e·d)·d) / (Wa·(d·d)·Wp).
    fn foot_where(p: &Point, a: &Point, b: &Point, strict: bool) -> Option<Point> {
        let pts = [p, a, b];
        let r = staged::evaluate(&Foot, staged::homogeneous_small(&pts), || {
            staged::homogeneous_big(&pts)
        });
        // W = Wa·(d·d)·Wp is zero exactly when a == b.
        if r.is_zero(2) || (strict && (r.signum(3) <= 0 || r.signum(4) >= 0)) {
            return None;
        }
        r.point(0, 1, 2)
    }

    /// Squared Euclidean distance, exactly.
    pub fn distance2(a: &Point, b: &Point) -> BigRational {
        let dx = a.x() - b.x();
        let dy = a.y() - b.y();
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
        if self.flags & SHORT != 0 {
            return self.h.iter().all(|&v| bits_i64(v) <= bits);
        }
        self.hx().bits() <= bits && self.hy().bits() <= bits && self.hw().bits() <= bits
    }
}

/// The flags of a canonical form `h` (`W > 0`) whose entries are all below [`HMID_LIMIT`],
/// or `None` when it is not short.
fn short_flags([x, y, w]: [i64; 3]) -> Option<u8> {
    let below = |limit: i64| {
        let l = limit as u64;
        x.unsigned_abs() < l && y.unsigned_abs() < l && w.unsigned_abs() < l
    };
    if !below(HMID_LIMIT) {
        return None;
    }
    let mut f = SHORT;
    if below(HSMALL_LIMIT) {
        f |= HSMALL;
    }
    if w == 1 && x.unsigned_abs() < SMALL_LIMIT as u64 && y.unsigned_abs() < SMALL_LIMIT as u64 {
        f |= SMALL;
    }
    Some(f)
}

impl PartialEq for Point {
    fn eq(&self, other: &Point) -> bool {
        // The f64 images are a function of the exact value, so different bits mean different
        // points; the homogeneous form is canonical (W > 0, gcd 1), so it decides the rest
        // without the continued-fraction comparison `BigRational` equality runs.
        let bits = |p: &Point| p.approx.map(f64::to_bits);
        if bits(self) != bits(other) {
            return false;
        }
        match (self.hmid(), other.hmid()) {
            (Some(a), Some(b)) => a == b,
            (None, None) => self.hom() == other.hom(),
            _ => false, // canonical forms of different sizes
        }
    }
}
impl Eq for Point {}

impl Hash for Point {
    fn hash<H: Hasher>(&self, state: &mut H) {
        // Not `BigRational::hash`: it recurses over the continued fraction, one stack frame
        // per term, and overflows the stack on long coordinates. The reduced numerator and
        // positive denominator are canonical, so hashing them agrees with `Eq`; a short
        // point feeds the same words its big integers would.
        if self.flags & SHORT != 0 {
            for v in self.r {
                hash_i64(v, state);
            }
            return;
        }
        let [x, y] = &**self.rat();
        x.numer().hash(state);
        x.denom().hash(state);
        y.numer().hash(state);
        y.denom().hash(state);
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
        // X1/W1 against X2/W2 with W > 0: compare X1·W2 with X2·W1.
        if let (Some([ax, ay, aw]), Some([bx, by, bw])) = (self.hsmall(), other.hsmall()) {
            // Products of two entries below 2^31 fit i64.
            return (ax * bw)
                .cmp(&(bx * aw))
                .then_with(|| (ay * bw).cmp(&(by * aw)));
        }
        if let (Some([ax, ay, aw]), Some([bx, by, bw])) = (self.hmid(), other.hmid()) {
            // Products of two entries below 2^62 fit i128.
            let m = |p: i64, q: i64| i128::from(p) * i128::from(q);
            return m(ax, bw)
                .cmp(&m(bx, aw))
                .then_with(|| m(ay, bw).cmp(&m(by, aw)));
        }
        let ([ax, ay, aw], [bx, by, bw]) = (&**self.hom(), &**other.hom());
        if aw == bw {
            return ax.cmp(bx).then_with(|| ay.cmp(by));
        }
        (ax * bw)
            .cmp(&(bx * aw))
            .then_with(|| (ay * bw).cmp(&(by * aw)))
    }
}

impl fmt::Debug for Point {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "({}, {})",
            format_rational(self.x()),
            format_rational(self.y())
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
            format_rational(self.x()),
            format_rational(self.y())
        )?;
        if !self.is_integral() {
            write!(f, " ≈ ({:.6}, {:.6})", self.approx[0], self.approx[1])?;
        }
        Ok(())
    }
}

/// `2·midpoint(a, b)` over `2·Wa·Wb`: inputs `[Xa, Ya, Wa, Xb, Yb, Wb]`, outputs `[X, Y, W]`.
struct Midpoint;
impl Formula<6, 3> for Midpoint {
    fn eval<T: Int>(&self, [ax, ay, aw, bx, by, bw]: [T; 6]) -> [T; 3] {
        [
            ax * bw.clone() + bx * aw.clone(),
            ay * bw.clone() + by * aw.clone(),
            T::from(2) * aw * bw,
        ]
    }
}

/// [`Point::foot_where`]'s formula: inputs `[Xp, Yp, Wp, Xa, Ya, Wa, Xb, Yb, Wb]`, outputs
/// `[X, Y, W, e·d, (e·d)·Wb − (d·d)·Wp]` (the last two: `t > 0` and `t < 1`).
struct Foot;
impl Formula<9, 5> for Foot {
    fn eval<T: Int>(&self, [px, py, pw, ax, ay, aw, bx, by, bw]: [T; 9]) -> [T; 5] {
        let dx = bx * aw.clone() - ax.clone() * bw.clone();
        let dy = by * aw.clone() - ay.clone() * bw.clone();
        let dd = dx.clone() * dx.clone() + dy.clone() * dy.clone();
        let ex = px * aw.clone() - ax.clone() * pw.clone();
        let ey = py * aw.clone() - ay.clone() * pw.clone();
        let ed = ex * dx.clone() + ey * dy.clone();
        let ddw = dd * pw;
        [
            ax * ddw.clone() + ed.clone() * dx,
            ay * ddw.clone() + ed.clone() * dy,
            aw * ddw.clone(),
            ed.clone(),
            ed * bw - ddw,
        ]
    }
}

/// [`Point::lerp`]'s formula: inputs `[Xa, Ya, Wa, Xb, Yb, Wb, n, d]`, outputs `[X, Y, W]`.
struct Lerp;
impl Formula<8, 3> for Lerp {
    fn eval<T: Int>(&self, [ax, ay, aw, bx, by, bw, n, d]: [T; 8]) -> [T; 3] {
        let dx = bx * aw.clone() - ax.clone() * bw.clone();
        let dy = by * aw.clone() - ay.clone() * bw.clone();
        let s = bw * d;
        [
            ax * s.clone() + n.clone() * dx,
            ay * s.clone() + n * dy,
            aw * s,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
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

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn homogeneous_form_is_canonical_and_round_trips() {
        let p = Point::from_homogeneous(6.into(), (-4).into(), (-8).into()).expect("w != 0");
        assert_eq!(p, Point::new(q(-3, 4), q(1, 2)));
        let (x, y, w) = p.homogeneous();
        assert_eq!(
            (x.clone(), y.clone(), w.clone()),
            ((-3).into(), 2.into(), 4.into())
        );
        let z = Point::from_homogeneous(10.into(), 20.into(), 5.into()).expect("w != 0");
        assert!(z.is_integral());
        assert_eq!(z, Point::from_i64(2, 4));
        assert!(Point::from_homogeneous(1.into(), 1.into(), 0.into()).is_none());
        let m = Point::midpoint(&Point::new(q(1, 3), q(-1, 2)), &Point::from_i64(1, 1));
        assert_eq!(m, Point::new(q(2, 3), q(1, 4)));
        assert_eq!(m.homogeneous().2, &BigInt::from(12));
    }

    #[test]
    fn feet_agree_with_the_rational_formula() {
        let pts = [
            Point::from_i64(0, 0),
            Point::from_i64(7, 1),
            Point::new(q(5, 3), q(-2, 7)),
            Point::new(q(11, 2), q(13, 5)),
            Point::from_i64(3, 3),
        ];
        for p in &pts {
            for a in &pts {
                for b in &pts {
                    if a == b {
                        continue;
                    }
                    let t = Point::projection_parameter(p, a, b).expect("a != b");
                    let f = Point::lerp(a, b, &t);
                    assert_eq!(Point::foot(p, a, b), Some(f.clone()));
                    let inside = t > BigRational::zero() && t < BigRational::one();
                    assert_eq!(Point::foot_inside_segment(p, a, b), inside.then_some(f));
                }
            }
        }
        assert_eq!(Point::foot(&pts[1], &pts[0], &pts[0]), None);
    }

    /// Records every call a `Hash` impl makes, so two impls can be compared call for call
    /// (then they agree under every hasher).
    #[derive(Default, PartialEq, Debug)]
    struct Log(Vec<(&'static str, Vec<u8>)>);
    impl Hasher for Log {
        fn finish(&self) -> u64 {
            0
        }
        fn write(&mut self, b: &[u8]) {
            self.0.push(("bytes", b.to_vec()));
        }
        fn write_u8(&mut self, v: u8) {
            self.0.push(("u8", v.to_le_bytes().to_vec()));
        }
        fn write_u16(&mut self, v: u16) {
            self.0.push(("u16", v.to_le_bytes().to_vec()));
        }
        fn write_u32(&mut self, v: u32) {
            self.0.push(("u32", v.to_le_bytes().to_vec()));
        }
        fn write_u64(&mut self, v: u64) {
            self.0.push(("u64", v.to_le_bytes().to_vec()));
        }
        fn write_u128(&mut self, v: u128) {
            self.0.push(("u128", v.to_le_bytes().to_vec()));
        }
        fn write_usize(&mut self, v: usize) {
            self.0.push(("usize", v.to_le_bytes().to_vec()));
        }
        fn write_i8(&mut self, v: i8) {
            self.0.push(("i8", v.to_le_bytes().to_vec()));
        }
        fn write_i16(&mut self, v: i16) {
            self.0.push(("i16", v.to_le_bytes().to_vec()));
        }
        fn write_i32(&mut self, v: i32) {
            self.0.push(("i32", v.to_le_bytes().to_vec()));
        }
        fn write_i64(&mut self, v: i64) {
            self.0.push(("i64", v.to_le_bytes().to_vec()));
        }
        fn write_i128(&mut self, v: i128) {
            self.0.push(("i128", v.to_le_bytes().to_vec()));
        }
        fn write_isize(&mut self, v: isize) {
            self.0.push(("isize", v.to_le_bytes().to_vec()));
        }
    }

    fn log_of(f: impl FnOnce(&mut Log)) -> Log {
        let mut log = Log::default();
        f(&mut log);
        log
    }

    /// What hashing the big-integer coordinates feeds a hasher (the definition).
    fn big_hash_log(p: &Point) -> Log {
        log_of(|h| {
            p.x().numer().hash(h);
            p.x().denom().hash(h);
            p.y().numer().hash(h);
            p.y().denom().hash(h);
        })
    }

    #[test]
    fn machine_integers_hash_like_big_integers() {
        let mut vals = vec![0, 1, -1, 2, i64::MAX, i64::MIN, i64::MIN + 1];
        for k in 0..63 {
            vals.extend([1i64 << k, -(1i64 << k), (1i64 << k) - 1, -(1i64 << k) + 1]);
        }
        for v in vals {
            let ours = log_of(|h| hash_i64(v, h));
            assert_eq!(ours, log_of(|h| BigInt::from(v).hash(h)), "{v}");
        }
    }

    /// Short (machine-integer) and long parts, signs mixed, denominators possibly zero.
    fn part() -> impl Strategy<Value = i64> {
        prop_oneof![
            -50i64..50,
            -(1i64 << 31)..(1i64 << 31),
            any::<i64>(),
            (any::<i64>(), 0u32..63).prop_map(|(v, s)| v >> s),
        ]
    }

    proptest! {
        #[test]
        fn short_points_match_their_big_forms(xn in part(), xd in part(), yn in part(), yd in part()) {
            // `from_ratios` builds no big integers for short points; every lazily built form,
            // the hash, the size and the caches must be what the rationals give.
            prop_assume!(xd != 0 && yd != 0);
            let (x, y) = (BigRational::new(xn.into(), xd.into()), BigRational::new(yn.into(), yd.into()));
            let p = Point::from_ratios(xn, xd, yn, yd).expect("nonzero denominators");
            let r = Point::new(x.clone(), y.clone());
            prop_assert!(p == r && p.cmp(&r) == Ordering::Equal);
            prop_assert_eq!(p.approx.map(f64::to_bits), r.approx.map(f64::to_bits));
            // The f64 image is num-rational's, whichever shortcut built it.
            let ((fx, okx), (fy, oky)) = (approx_of(&x), approx_of(&y));
            prop_assert_eq!(p.approx.map(f64::to_bits), [fx.to_bits(), fy.to_bits()]);
            prop_assert_eq!(p.filter_ok(), okx && oky);
            prop_assert_eq!((p.flags, p.h, p.r, p.bits), (r.flags, r.h, r.r, r.bits));
            // Hash first, while `p`'s big forms are unbuilt (when it is short).
            prop_assert_eq!(log_of(|h| p.hash(h)), big_hash_log(&r));
            prop_assert_eq!(log_of(|h| r.hash(h)), big_hash_log(&r));
            prop_assert_eq!(p.bit_size(), crate::number::bit_size(&x) + crate::number::bit_size(&y));
            prop_assert_eq!(p.is_integral(), x.is_integer() && y.is_integer());
            for bits in [0, 1, 31, 62, 63, 64, 65, 127] {
                let (hx, hy, hw) = r.homogeneous();
                prop_assert_eq!(p.fits_bits(bits), hx.bits() <= bits && hy.bits() <= bits && hw.bits() <= bits);
            }
            let c = p.clone();
            prop_assert_eq!(c.x(), &x);
            prop_assert_eq!(p.y(), &y);
            prop_assert_eq!(p.homogeneous(), r.homogeneous());
            prop_assert_eq!(c.homogeneous(), r.homogeneous());
            let (hx, hy, hw) = r.homogeneous();
            prop_assert_eq!(p.homogeneous_i64(), (r.flags & SHORT != 0).then(|| [hx, hy, hw].map(|v| v.to_i64().expect("short"))));
        }

        #[test]
        fn lerp_matches_the_rationals(a in proptest::collection::vec(part(), 4), b in proptest::collection::vec(part(), 4), tn in part(), td in part()) {
            // The i128 stage, its overflow fallback and the big-integer one.
            let d = |v: i64| if v == 0 { 1 } else { v };
            let pa = Point::from_ratios(a[0], d(a[1]), a[2], d(a[3])).expect("nonzero");
            let pb = Point::from_ratios(b[0], d(b[1]), b[2], d(b[3])).expect("nonzero");
            let t = BigRational::new(tn.into(), d(td).into());
            let want = Point::new(pa.x() + &t * (pb.x() - pa.x()), pa.y() + &t * (pb.y() - pa.y()));
            let got = Point::lerp(&pa, &pb, &t);
            prop_assert_eq!(&got, &want);
            prop_assert_eq!((got.flags, got.h, got.r, got.bits), (want.flags, want.h, want.r, want.bits));
            let big_t = &t * BigRational::from_integer(BigInt::from(1u64 << 40) * BigInt::from(1u64 << 40)) + BigRational::new(1.into(), 3.into());
            let want = Point::new(pa.x() + &big_t * (pb.x() - pa.x()), pa.y() + &big_t * (pb.y() - pa.y()));
            prop_assert_eq!(Point::lerp(&pa, &pb, &big_t), want);
        }

        #[test]
        fn feet_match_the_rationals(v in proptest::collection::vec(part(), 12)) {
            // Every stage (proved i64/i128, checked i128, big integers) against BigRational.
            let d = |x: i64| if x == 0 { 1 } else { x };
            let pt = |k: usize| Point::from_ratios(v[k], d(v[k + 1]), v[k + 2], d(v[k + 3])).expect("nonzero");
            let (p, a, b) = (pt(0), pt(4), pt(8));
            let want = Point::projection_parameter(&p, &a, &b).map(|t| {
                let f = Point::new(a.x() + &t * (b.x() - a.x()), a.y() + &t * (b.y() - a.y()));
                (f, t > BigRational::zero() && t < BigRational::one())
            });
            prop_assert_eq!(Point::foot(&p, &a, &b), want.clone().map(|w| w.0));
            prop_assert_eq!(Point::foot_inside_segment(&p, &a, &b), want.and_then(|(f, inside)| inside.then_some(f)));
            // A foot on a segment of nearby points (cancellation in the differences).
            let near = Point::midpoint(&a, &p);
            let want = Point::projection_parameter(&b, &a, &near).map(|t| {
                Point::new(a.x() + &t * (near.x() - a.x()), a.y() + &t * (near.y() - a.y()))
            });
            prop_assert_eq!(Point::foot(&b, &a, &near), want);
        }

        #[test]
        fn midpoints_match_the_rationals(a in proptest::collection::vec(part(), 4), b in proptest::collection::vec(part(), 4)) {
            // Both machine-integer stages (entries below 2^31 and 2^62) and the big one.
            let d = |v: i64| if v == 0 { 1 } else { v };
            let pa = Point::from_ratios(a[0], d(a[1]), a[2], d(a[3])).expect("nonzero");
            let pb = Point::from_ratios(b[0], d(b[1]), b[2], d(b[3])).expect("nonzero");
            let half = BigRational::new(1.into(), 2.into());
            let m = Point::new((pa.x() + pb.x()) * &half, (pa.y() + pb.y()) * &half);
            let got = Point::midpoint(&pa, &pb);
            prop_assert_eq!(&got, &m);
            prop_assert_eq!((got.flags, got.h, got.r, got.bits), (m.flags, m.h, m.r, m.bits));
        }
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
