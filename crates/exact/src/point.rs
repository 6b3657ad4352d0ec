//! Exact rational points with cached representations for fast predicates.

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, PrimInt, Signed, ToPrimitive, Zero};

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
    /// `(X, Y, W)` when each is below [`HSMALL_LIMIT`] in magnitude: rational points with
    /// short coordinates (most Steiner points) then take machine-integer exact stages.
    pub(crate) hsmall: Option<[i64; 3]>,
    /// `(X, Y, W)` when each is below [`HMID_LIMIT`] in magnitude (a superset of `hsmall`):
    /// the dot-product sign and the order then take exact `i128` differences instead of big
    /// integers.
    pub(crate) hmid: Option<[i64; 3]>,
}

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
            // |parts| < 2^63, so every value below stays under 2^126.
            let (nx, dx, ny, dy) = (nx as i128, dx as i128, ny as i128, dy as i128);
            let g = gcd_u128(dx as u128, dy as u128) as i128;
            let hw = dx / g * dy;
            let (hx, hy) = (nx * (hw / dx), ny * (hw / dy));
            return Point::from_parts(x, y, big(hx), big(hy), big(hw));
        }
        let hw = x.denom().lcm(y.denom());
        let hx = x.numer() * (&hw / x.denom());
        let hy = y.numer() * (&hw / y.denom());
        Point::from_parts(x, y, hx, hy, hw)
    }

    /// Assembles a point from its reduced coordinates and canonical homogeneous form,
    /// filling in the caches the predicates use.
    fn from_parts(x: BigRational, y: BigRational, hx: BigInt, hy: BigInt, hw: BigInt) -> Point {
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
        let below = |h: [i64; 3], limit: i64| {
            (h[0].abs() < limit && h[1].abs() < limit && h[2] < limit).then_some(h)
        };
        let (hsmall, hmid) = match (hx.to_i64(), hy.to_i64(), hw.to_i64()) {
            (Some(a), Some(b), Some(c)) => {
                (below([a, b, c], HSMALL_LIMIT), below([a, b, c], HMID_LIMIT))
            }
            _ => (None, None),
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
            hsmall,
            hmid,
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
        let rx = BigRational::new_raw(rxn.into(), rxd.into());
        let ry = BigRational::new_raw(ryn.into(), ryd.into());
        match (approx_small(rxn, rxd), approx_small(ryn, ryd)) {
            (Some(fx), Some(fy)) => Point::from_parts_i64(rx, ry, [hx, hy, hw], [fx, fy]),
            _ => Point::from_parts(rx, ry, hx.into(), hy.into(), hw.into()),
        }
    }

    /// [`Point::from_parts`] for a canonical form in `i64` whose coordinates converted to
    /// `approx` exactly as [`approx_of`] would (see [`approx_small`]): the same caches,
    /// without the big-integer round trips.
    fn from_parts_i64(
        x: BigRational,
        y: BigRational,
        [hx, hy, hw]: [i64; 3],
        approx: [f64; 2],
    ) -> Point {
        let small =
            (hw == 1 && hx.abs() < SMALL_LIMIT && hy.abs() < SMALL_LIMIT).then_some([hx, hy]);
        let below = |limit: i64| {
            (hx.abs() < limit && hy.abs() < limit && hw < limit).then_some([hx, hy, hw])
        };
        // |coordinates| <= 2^53 with denominators <= 2^53: a nonzero value lies in
        // [2^-53, 2^53], inside the (1e-250, 1e250) range `approx_of` accepts.
        Point {
            x,
            y,
            hx: hx.into(),
            hy: hy.into(),
            hw: hw.into(),
            approx,
            filter_ok: true,
            small,
            hsmall: below(HSMALL_LIMIT),
            hmid: below(HMID_LIMIT),
        }
    }

    /// The homogeneous form `(X, Y, W)`: `x = X / W`, `y = Y / W`, `W > 0`, gcd 1.
    pub fn homogeneous(&self) -> (&BigInt, &BigInt, &BigInt) {
        (&self.hx, &self.hy, &self.hw)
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
        let x = &a.hx * &b.hw + &b.hx * &a.hw;
        let y = &a.hy * &b.hw + &b.hy * &a.hw;
        let w = BigInt::from(2) * &a.hw * &b.hw;
        Point::from_homogeneous(x, y, w).expect("positive weights")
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
        Point::foot_where(p, a, b, false)
    }

    /// The foot of `p` on segment ab when it lies strictly between `a` and `b`.
    pub fn foot_inside_segment(p: &Point, a: &Point, b: &Point) -> Option<Point> {
        Point::foot_where(p, a, b, true)
    }

    /// In homogeneous integers, with d = (b − a)·Wa·Wb and e = (p − a)·Wp·Wa:
    /// t = (e·d)·Wb / ((d·d)·Wp) and foot = (A·(d·d)·Wp + (e·d)·d) / (Wa·(d·d)·Wp).
    fn foot_where(p: &Point, a: &Point, b: &Point, strict: bool) -> Option<Point> {
        if let (Some(ph), Some(ah), Some(bh)) = (p.hsmall, a.hsmall, b.hsmall)
            && let Some(r) = Point::foot_small(ph, ah, bh, strict)
        {
            return r;
        }
        let dx = &b.hx * &a.hw - &a.hx * &b.hw;
        let dy = &b.hy * &a.hw - &a.hy * &b.hw;
        let dd = &dx * &dx + &dy * &dy;
        if dd.is_zero() {
            return None;
        }
        let ex = &p.hx * &a.hw - &a.hx * &p.hw;
        let ey = &p.hy * &a.hw - &a.hy * &p.hw;
        let ed = &ex * &dx + &ey * &dy;
        let ddw = &dd * &p.hw;
        if strict && (!ed.is_positive() || &ed * &b.hw >= ddw) {
            return None;
        }
        let x = &a.hx * &ddw + &ed * &dx;
        let y = &a.hy * &ddw + &ed * &dy;
        Point::from_homogeneous(x, y, &a.hw * &ddw)
    }

    /// [`Point::foot_where`] in `i128` for entries below 2^31; `None` when an intermediate
    /// overflows (then the big-integer path decides), else the same answer.
    fn foot_small(
        [px, py, pw]: [i64; 3],
        [ax, ay, aw]: [i64; 3],
        [bx, by, bw]: [i64; 3],
        strict: bool,
    ) -> Option<Option<Point>> {
        // Differences of products of two entries fit i64; their squares and products i128.
        let w = |v: i64| i128::from(v);
        let dx = w(bx * aw - ax * bw);
        let dy = w(by * aw - ay * bw);
        let dd = (dx * dx).checked_add(dy * dy)?;
        if dd == 0 {
            return Some(None);
        }
        let ex = w(px * aw - ax * pw);
        let ey = w(py * aw - ay * pw);
        let ed = (ex * dx).checked_add(ey * dy)?;
        let ddw = dd.checked_mul(w(pw))?;
        if strict && (ed <= 0 || ed.checked_mul(w(bw))? >= ddw) {
            return Some(None);
        }
        let x = w(ax).checked_mul(ddw)?.checked_add(ed.checked_mul(dx)?)?;
        let y = w(ay).checked_mul(ddw)?.checked_add(ed.checked_mul(dy)?)?;
        let hw = w(aw).checked_mul(ddw)?;
        Some(Point::from_homogeneous(big(x), big(y), big(hw)))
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
        // The f64 images are a function of the exact value, so different bits mean different
        // points; the homogeneous form is canonical (W > 0, gcd 1), so it decides the rest
        // without the continued-fraction comparison `BigRational` equality runs.
        let bits = |p: &Point| p.approx.map(f64::to_bits);
        if bits(self) != bits(other) {
            return false;
        }
        match (self.hsmall, other.hsmall) {
            (Some(a), Some(b)) => a == b,
            (None, None) => self.hw == other.hw && self.hx == other.hx && self.hy == other.hy,
            _ => false, // canonical forms of different sizes
        }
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
        // X1/W1 against X2/W2 with W > 0: compare X1·W2 with X2·W1.
        if let (Some([ax, ay, aw]), Some([bx, by, bw])) = (self.hsmall, other.hsmall) {
            // Products of two entries below 2^31 fit i64.
            return (ax * bw)
                .cmp(&(bx * aw))
                .then_with(|| (ay * bw).cmp(&(by * aw)));
        }
        if let (Some([ax, ay, aw]), Some([bx, by, bw])) = (self.hmid, other.hmid) {
            // Products of two entries below 2^62 fit i128.
            let m = |p: i64, q: i64| i128::from(p) * i128::from(q);
            return m(ax, bw)
                .cmp(&m(bx, aw))
                .then_with(|| m(ay, bw).cmp(&m(by, aw)));
        }
        if self.hw == other.hw {
            return self.hx.cmp(&other.hx).then_with(|| self.hy.cmp(&other.hy));
        }
        (&self.hx * &other.hw)
            .cmp(&(&other.hx * &self.hw))
            .then_with(|| (&self.hy * &other.hw).cmp(&(&other.hy * &self.hw)))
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
