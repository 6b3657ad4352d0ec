use super::*;
use crate::number::parse_rational;

fn p(x: i64, y: i64) -> Point {
    Point::from_i64(x, y)
}

fn q(x: &str, y: &str) -> Point {
    Point::new(parse_rational(x).unwrap(), parse_rational(y).unwrap())
}

#[test]
fn orientation_basic_and_collinear() {
    assert_eq!(
        orient(&p(0, 0), &p(1, 0), &p(0, 1)),
        Orientation::CounterClockwise
    );
    assert_eq!(orient(&p(0, 0), &p(0, 1), &p(1, 0)), Orientation::Clockwise);
    assert_eq!(orient(&p(0, 0), &p(2, 2), &p(5, 5)), Orientation::Collinear);
    // Collinear with rational coordinates: (1/3, 1/3) on the diagonal.
    assert_eq!(
        orient(&p(0, 0), &p(3, 3), &q("1/3", "1/3")),
        Orientation::Collinear
    );
    assert_eq!(
        orient(
            &p(0, 0),
            &p(3, 3),
            &q("1/3", "1000000000000001/3000000000000000")
        ),
        Orientation::CounterClockwise
    );
}

#[test]
fn orientation_near_2_pow_31_and_beyond() {
    let m = (1i64 << 31) - 1;
    assert_eq!(
        orient(&p(-m, -m), &p(m, m), &p(m - 1, m - 1)),
        Orientation::Collinear
    );
    assert_eq!(
        orient(&p(-m, -m), &p(m, m), &p(m - 1, m)),
        Orientation::CounterClockwise
    );
    assert_eq!(
        orient(&p(-m, -m), &p(m, m), &p(m, m - 1)),
        Orientation::Clockwise
    );
    // Beyond the i128 fast path: coordinates near 2^70 still exact.
    let big = |s: &str| Point::new(parse_rational(s).unwrap(), parse_rational(s).unwrap());
    let a = big("1180591620717411303424"); // 2^70
    let b = big("2361183241434822606848"); // 2^71
    assert_eq!(orient(&p(0, 0), &a, &b), Orientation::Collinear);
    let off = Point::new(
        parse_rational("2361183241434822606848").unwrap(),
        parse_rational("2361183241434822606849").unwrap(),
    );
    assert_eq!(orient(&p(0, 0), &a, &off), Orientation::CounterClockwise);
}

#[test]
fn hundred_digit_denominators() {
    let den = format!("1{}", "0".repeat(99));
    let third = format!("{}/{}", "3".repeat(99), den); // 0.333…3 (99 threes)
    let x = q(&third, &third);
    assert_eq!(orient(&p(0, 0), &p(1, 1), &x), Orientation::Collinear);
    let y = q(&third, &format!("{}4/{}0", "3".repeat(99), den));
    assert_eq!(
        orient(&p(0, 0), &p(1, 1), &y),
        Orientation::CounterClockwise
    );
    // A foot of perpendicular with a huge denominator still makes an exact right angle.
    let a = q(&format!("1/{den}"), "0");
    let b = q("7", &format!("3/{den}"));
    let c = q("2", "5");
    let f = Point::foot(&c, &a, &b).unwrap();
    assert_eq!(angle_at(&c, &f, &a), AngleClass::Right);
    assert_eq!(on_segment(&f, &a, &b), SegmentPosition::Interior);
}

#[test]
fn exact_right_angles() {
    assert_eq!(angle_at(&p(4, 0), &p(0, 0), &p(0, 3)), AngleClass::Right);
    assert_eq!(angle_at(&p(4, 0), &p(0, 0), &p(-1, 3)), AngleClass::Obtuse);
    assert_eq!(angle_at(&p(4, 0), &p(0, 0), &p(1, 3)), AngleClass::Acute);
    // Foot of the altitude from (2,5) onto the segment (0,0)-(7,3): denominator 58.
    let f = Point::foot(&p(2, 5), &p(0, 0), &p(7, 3)).unwrap();
    assert!(!f.is_integral());
    assert_eq!(angle_at(&p(2, 5), &f, &p(7, 3)), AngleClass::Right);
    assert_eq!(angle_at(&p(2, 5), &f, &p(0, 0)), AngleClass::Right);
    let m = (1i64 << 31) - 1;
    assert_eq!(angle_at(&p(m, 0), &p(0, 0), &p(0, m)), AngleClass::Right);
    assert_eq!(angle_at(&p(m, 2), &p(0, 0), &p(-1, m)), AngleClass::Acute);
    assert_eq!(angle_at(&p(m, 1), &p(0, 0), &p(-1, m)), AngleClass::Right);
}

#[test]
fn cocircular_points() {
    // A rectangle's four corners are cocircular.
    assert_eq!(
        incircle(&p(0, 0), &p(5, 0), &p(5, 3), &p(0, 3)),
        CircleSide::On
    );
    assert_eq!(
        incircle(&p(0, 0), &p(5, 3), &p(5, 0), &p(0, 3)),
        CircleSide::On
    );
    assert_eq!(
        incircle(&p(0, 0), &p(5, 0), &p(5, 3), &p(1, 1)),
        CircleSide::Inside
    );
    assert_eq!(
        incircle(&p(0, 0), &p(5, 3), &p(5, 0), &p(1, 1)),
        CircleSide::Inside
    );
    assert_eq!(
        incircle(&p(0, 0), &p(5, 0), &p(5, 3), &p(9, 9)),
        CircleSide::Outside
    );
    // Unit circle points with rational coordinates (3/5, 4/5), (-4/5, 3/5), ...
    let c = [
        q("1", "0"),
        q("3/5", "4/5"),
        q("-4/5", "3/5"),
        q("-5/13", "-12/13"),
    ];
    assert_eq!(incircle(&c[0], &c[1], &c[2], &c[3]), CircleSide::On);
    assert_eq!(
        incircle(&c[0], &c[1], &c[2], &q("0", "0")),
        CircleSide::Inside
    );
    // Large coordinates (beyond the i128 incircle path).
    let m = (1i64 << 31) - 1;
    assert_eq!(
        incircle(&p(-m, -m), &p(m, -m), &p(m, m), &p(-m, m)),
        CircleSide::On
    );
    assert_eq!(
        incircle(&p(-m, -m), &p(m, -m), &p(m, m), &p(-m + 1, m)),
        CircleSide::Inside
    );
    assert_eq!(
        incircle(&p(-m, -m), &p(m, -m), &p(m, m), &p(-m - 1, m)),
        CircleSide::Outside
    );
}

#[test]
fn diametral_disk() {
    assert_eq!(diametral_side(&p(0, 0), &p(4, 0), &p(2, 2)), CircleSide::On);
    assert_eq!(
        diametral_side(&p(0, 0), &p(4, 0), &p(2, 1)),
        CircleSide::Inside
    );
    assert_eq!(
        diametral_side(&p(0, 0), &p(4, 0), &p(2, 3)),
        CircleSide::Outside
    );
}

#[test]
fn points_on_segments() {
    assert_eq!(
        on_segment(&p(2, 1), &p(0, 0), &p(4, 2)),
        SegmentPosition::Interior
    );
    assert_eq!(
        on_segment(&p(4, 2), &p(0, 0), &p(4, 2)),
        SegmentPosition::Endpoint
    );
    assert_eq!(
        on_segment(&p(6, 3), &p(0, 0), &p(4, 2)),
        SegmentPosition::Off
    );
    assert_eq!(
        on_segment(&p(2, 2), &p(0, 0), &p(4, 2)),
        SegmentPosition::Off
    );
    assert_eq!(
        on_segment(&q("4/3", "2/3"), &p(0, 0), &p(4, 2)),
        SegmentPosition::Interior
    );
}

#[test]
fn segment_intersections() {
    use SegmentIntersection as S;
    assert_eq!(
        segment_intersection(&p(0, 0), &p(4, 4), &p(0, 4), &p(4, 0)),
        S::Proper(p(2, 2))
    );
    assert_eq!(
        segment_intersection(&p(0, 0), &p(3, 0), &p(1, 1), &p(2, -2)),
        S::Proper(q("4/3", "0"))
    );
    assert_eq!(
        segment_intersection(&p(0, 0), &p(4, 4), &p(4, 4), &p(8, 0)),
        S::Touch(p(4, 4))
    );
    assert_eq!(
        segment_intersection(&p(0, 0), &p(4, 0), &p(2, 0), &p(2, 5)),
        S::Touch(p(2, 0))
    );
    assert_eq!(
        segment_intersection(&p(0, 0), &p(4, 0), &p(2, 0), &p(6, 0)),
        S::Overlap
    );
    assert_eq!(
        segment_intersection(&p(0, 0), &p(4, 0), &p(4, 0), &p(6, 0)),
        S::Touch(p(4, 0))
    );
    assert_eq!(
        segment_intersection(&p(0, 0), &p(4, 0), &p(5, 0), &p(6, 0)),
        S::None
    );
    assert_eq!(
        segment_intersection(&p(0, 0), &p(4, 0), &p(0, 1), &p(4, 1)),
        S::None
    );
    assert_eq!(
        segment_intersection(&p(0, 0), &p(4, 0), &p(5, -1), &p(5, 1)),
        S::None
    );
}

#[test]
fn polygons() {
    // An L-shaped (non-convex) polygon, CCW.
    let l = [p(0, 0), p(4, 0), p(4, 1), p(1, 1), p(1, 4), p(0, 4)];
    assert_eq!(polygon_area2(&l), BigRational::from_integer(14.into()));
    assert_eq!(
        point_in_polygon(&q("1/2", "1/2"), &l),
        PolygonPosition::Inside
    );
    assert_eq!(point_in_polygon(&p(2, 2), &l), PolygonPosition::Outside);
    assert_eq!(point_in_polygon(&p(1, 2), &l), PolygonPosition::Boundary);
    assert_eq!(point_in_polygon(&p(4, 0), &l), PolygonPosition::Boundary);
    assert_eq!(point_in_polygon(&p(0, 5), &l), PolygonPosition::Outside);
    assert_eq!(
        point_in_polygon(&q("1/2", "4"), &l),
        PolygonPosition::Boundary
    );
    // Ray through a vertex: (-1, 1) is left of the polygon on the line y = 1 through (4,1),(1,1).
    assert_eq!(point_in_polygon(&p(-1, 1), &l), PolygonPosition::Outside);
    assert_eq!(
        point_in_polygon(&q("1/2", "1"), &l),
        PolygonPosition::Inside
    );
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    fn slow_orient(a: &Point, b: &Point, c: &Point) -> i8 {
        let v = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
        if v.is_positive() {
            1
        } else if v.is_negative() {
            -1
        } else {
            0
        }
    }

    fn rat() -> impl Strategy<Value = BigRational> {
        (-1_000_000i64..1_000_000, 1i64..1000)
            .prop_map(|(n, d)| BigRational::new(n.into(), d.into()))
    }

    fn slow_dot(a: &Point, b: &Point, c: &Point) -> i8 {
        let v = (a.x() - b.x()) * (c.x() - b.x()) + (a.y() - b.y()) * (c.y() - b.y());
        if v.is_positive() {
            1
        } else if v.is_negative() {
            -1
        } else {
            0
        }
    }

    /// Short rationals (machine-integer stages) and long ones (beyond 2^63: big integers).
    fn any_rat() -> impl Strategy<Value = BigRational> {
        prop_oneof![
            rat(),
            (-40i64..40, 1i64..12).prop_map(|(n, d)| BigRational::new(n.into(), d.into())),
            (any::<i64>(), 1u32..40, any::<i64>()).prop_map(|(n, shift, d)| {
                let n = BigInt::from(n) << shift;
                let d = BigInt::from(d.unsigned_abs().max(1)) << (shift / 2);
                BigRational::new(n, d)
            }),
        ]
    }

    /// Every field of two points agrees, caches included (f64 images bit for bit).
    fn same_caches(a: &Point, b: &Point) -> bool {
        a.x() == b.x()
            && a.y() == b.y()
            && a.homogeneous() == b.homogeneous()
            && a.approx.map(f64::to_bits) == b.approx.map(f64::to_bits)
            && a.filter_ok() == b.filter_ok()
            && a.small() == b.small()
            && a.hsmall() == b.hsmall()
            && a.hmid() == b.hmid()
            && a.bit_size() == b.bit_size()
            && a.is_integral() == b.is_integral()
    }

    fn exact_sign(v: &BigRational) -> i8 {
        if v.is_positive() {
            1
        } else if v.is_negative() {
            -1
        } else {
            0
        }
    }

    /// A point `(X/W, Y/W)`; with entries below 2^62 it takes the `i128` stages.
    fn hpoint(x: i64, y: i64, w: i64) -> Point {
        Point::from_homogeneous(x.into(), y.into(), w.into()).expect("w != 0")
    }

    fn big_sum_of_products_sign(p: i128, q: i128, r: i128, s: i128) -> i8 {
        let v = BigInt::from(p) * BigInt::from(q) + BigInt::from(r) * BigInt::from(s);
        exact_sign(&BigRational::from_integer(v))
    }

    /// Entries of up to 61 bits: the `hmid` range beyond `hsmall`.
    fn mid() -> impl Strategy<Value = i64> {
        prop_oneof![
            -(1i64 << 61)..(1i64 << 61),
            -(1i64 << 33)..(1i64 << 33),
            -4i64..4
        ]
    }

    proptest! {
        #[test]
        fn wide_products_match_big_integers(a in any::<u128>(), b in any::<u128>()) {
            let (hi, lo) = mul_wide(a, b);
            let wide = (BigInt::from(hi) << 128u32) + BigInt::from(lo);
            prop_assert_eq!(wide, BigInt::from(a) * BigInt::from(b));
        }

        #[test]
        fn sum_of_products_sign_is_exact(p in any::<i128>(), q in any::<i128>(), r in any::<i128>(), s in any::<i128>(), shift in 2u32..100, cancel in 0u8..3) {
            // Below 2^126, with exact cancellations (r·s = −p·q) and near ones (±1).
            let cut = |v: i128| v >> shift.max(2);
            let (p, q) = (cut(p), cut(q));
            let (r, s) = match cancel {
                0 => (cut(r), cut(s)),
                1 => (-q, p),
                _ => (-q, p.saturating_add(if s & 1 == 0 { 1 } else { -1 }) >> 1 << 1),
            };
            prop_assert_eq!(sum_of_products_sign(p, q, r, s), big_sum_of_products_sign(p, q, r, s));
        }

        #[test]
        fn mid_range_dot_and_order_are_exact(bx in mid(), by in mid(), w in 1i64..(1i64 << 61), dx in mid(), dy in mid(), k in -3i64..4, nudge in -1i64..=1, wa in 1i64..4) {
            // a − b = (dx, dy)/w and c − b = k·(−dy, dx)/w: an exact right angle at b (then
            // nudged by 1/w), with entries up to 2^62 so that the i128 stage decides.
            let lim = 1i64 << 62;
            let (ax, ay) = (bx / 2 + dx / 4, by / 2 + dy / 4);
            let (bx, by) = (bx / 2, by / 2);
            let (cx, cy) = (bx - k * (dy / 4) + nudge, by + k * (dx / 4));
            prop_assume!([ax, ay, cx, cy].iter().all(|v| v.abs() < lim));
            let a = hpoint(ax * wa, ay * wa, w * wa);
            let b = hpoint(bx, by, w);
            let c = hpoint(cx, cy, w);
            prop_assert_eq!(dot_sign(&a, &b, &c), slow_dot(&a, &b, &c));
            prop_assert_eq!(dot_sign(&c, &b, &a), slow_dot(&c, &b, &a));
            prop_assert_eq!(dot_sign(&b, &a, &c), slow_dot(&b, &a, &c));
            let expected = a.x().cmp(c.x()).then_with(|| a.y().cmp(c.y()));
            prop_assert_eq!(a.cmp(&c), expected);
            prop_assert_eq!(b.cmp(&b.clone()), std::cmp::Ordering::Equal);
        }

        #[test]
        fn point_equality_and_order_match_the_coordinates(ax in any_rat(), ay in any_rat(), bx in any_rat(), by in any_rat(), same_x: bool) {
            // `Eq`/`Ord` decide on the canonical homogeneous form; they must agree with
            // comparing the exact coordinates lexicographically.
            let bx = if same_x { ax.clone() } else { bx };
            let a = Point::new(ax.clone(), ay.clone());
            let b = Point::new(bx.clone(), by.clone());
            let expected = ax.cmp(&bx).then_with(|| ay.cmp(&by));
            prop_assert_eq!(a.cmp(&b), expected);
            prop_assert_eq!(a == b, expected == std::cmp::Ordering::Equal);
            let a2 = Point::new(ax, ay);
            prop_assert!(a == a2);
            prop_assert_eq!(a.cmp(&a2), std::cmp::Ordering::Equal);
        }

        #[test]
        fn homogeneous_points_are_canonical_on_every_path(x in any::<i64>(), y in any::<i64>(), w in any::<i64>(), shift in 0u32..80) {
            // Short inputs take the machine-integer reduction, shifted ones the big-integer
            // one: both must give the point the rationals give, in canonical form.
            prop_assume!(w != 0);
            let (x, y, w) = (BigInt::from(x) << shift, BigInt::from(y) << shift, BigInt::from(w) << (shift / 3));
            let p = Point::from_homogeneous(x.clone(), y.clone(), w.clone()).expect("w != 0");
            let r = Point::new(BigRational::new(x, w.clone()), BigRational::new(y, w));
            prop_assert_eq!(p.x(), r.x());
            prop_assert_eq!(p.y(), r.y());
            prop_assert_eq!(p.homogeneous(), r.homogeneous());
            let (hx, hy, hw) = p.homogeneous();
            prop_assert!(hw.is_positive());
            prop_assert!(num_integer::Integer::gcd(&num_integer::Integer::gcd(hx, hy), hw) == BigInt::from(1));
            prop_assert!(same_caches(&p, &r));
        }

        #[test]
        fn short_homogeneous_points_have_the_caches_of_the_rationals(x in -(1i64 << 55)..(1i64 << 55), y in -(1i64 << 55)..(1i64 << 55), w in -(1i64 << 55)..(1i64 << 55), small in 0u32..3) {
            // Around the i64 path's limits: entries below 2^31 (hsmall), below 2^53 (the
            // f64 shortcut) and beyond it; every cache must be what `Point::new` computes.
            prop_assume!(w != 0);
            let cut = [31, 53, 55][small as usize];
            let m = |v: i64| v % (1i64 << cut);
            let (x, y, w) = (m(x), m(y), if m(w) == 0 { 1 } else { m(w) });
            let p = Point::from_homogeneous(x.into(), y.into(), w.into()).expect("w != 0");
            let r = Point::new(BigRational::new(x.into(), w.into()), BigRational::new(y.into(), w.into()));
            prop_assert!(same_caches(&p, &r));
        }

        #[test]
        fn dot_and_orient_match_rational_arithmetic_at_exact_zeros(ax in any_rat(), ay in any_rat(), bx in any_rat(), by in any_rat(), t in any_rat(), nudge in -2i64..=2) {
            // c makes an exact right angle at b (and then a slightly nudged one), and the
            // collinear point e an exact zero of orient: the filter cannot decide these.
            let a = Point::new(ax, ay);
            let b = Point::new(bx, by);
            let (ux, uy) = (a.x() - b.x(), a.y() - b.y());
            let eps = BigRational::new(nudge.into(), 1_000_003.into());
            let c = Point::new(b.x() - &uy * &t + &eps, b.y() + &ux * &t);
            prop_assert_eq!(dot_sign(&a, &b, &c), slow_dot(&a, &b, &c));
            prop_assert_eq!(dot_sign(&c, &b, &a), slow_dot(&c, &b, &a));
            let e = Point::new(a.x() + &ux * &t, a.y() + &uy * &t + &eps);
            prop_assert_eq!(orient_sign(&a, &b, &e), slow_orient(&a, &b, &e));
            prop_assert_eq!(orient_sign(&e, &a, &b), slow_orient(&e, &a, &b));
            prop_assert_eq!(exact_sign(&Point::distance2(&a, &e)) == 0, a == e);
        }

        #[test]
        fn feet_match_the_rational_projection(pts in proptest::collection::vec((any_rat(), any_rat()), 3)) {
            // Short points take the i128 construction (or fall back on overflow), long ones
            // big integers: each must give the rational formula's point.
            let [p, a, b] = [0, 1, 2].map(|i| Point::new(pts[i].0.clone(), pts[i].1.clone()));
            match Point::projection_parameter(&p, &a, &b) {
                None => prop_assert!(Point::foot(&p, &a, &b).is_none()),
                Some(t) => {
                    let f = Point::lerp(&a, &b, &t);
                    prop_assert_eq!(Point::foot(&p, &a, &b), Some(f.clone()));
                    let inside = t.is_positive() && t < BigRational::from_integer(1.into());
                    prop_assert_eq!(Point::foot_inside_segment(&p, &a, &b), inside.then_some(f));
                }
            }
        }

        #[test]
        fn filtered_orient_matches_rational_arithmetic(ax in rat(), ay in rat(), bx in rat(), by in rat(), t in rat()) {
            let a = Point::new(ax, ay);
            let b = Point::new(bx, by);
            // c on the line through a and b (exact zero) or nudged off it.
            let c = Point::lerp(&a, &b, &t);
            prop_assert_eq!(orient_sign(&a, &b, &c), slow_orient(&a, &b, &c));
            let c2 = Point::new(c.x().clone(), c.y() + BigRational::new(1.into(), 1_000_000_007.into()));
            prop_assert_eq!(orient_sign(&a, &b, &c2), slow_orient(&a, &b, &c2));
        }

        #[test]
        fn incircle_agrees_with_integer_path(pts in proptest::collection::vec((-50i64..50, -50i64..50), 4)) {
            let [a, b, c, d] = [0, 1, 2, 3].map(|i| p(pts[i].0, pts[i].1));
            // Same points scaled by 1/7 take the big-integer path; the answer must not change.
            let s = |pt: &Point| Point::new(pt.x() / BigRational::from_integer(7.into()), pt.y() / BigRational::from_integer(7.into()));
            prop_assert_eq!(incircle(&a, &b, &c, &d), incircle(&s(&a), &s(&b), &s(&c), &s(&d)));
            prop_assert_eq!(angle_at(&a, &b, &c), angle_at(&s(&a), &s(&b), &s(&c)));
        }
    }
}

/// The sum of the cross products, term by term in rationals: the definition
/// `polygon_area2` computes faster.
fn area2_by_definition(poly: &[Point]) -> BigRational {
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (u, v) = (&poly[i], &poly[(i + 1) % n]);
            u.x() * v.y() - v.x() * u.y()
        })
        .sum()
}

#[test]
fn polygon_area2_matches_its_definition() {
    // Small integers, integers past the i128 path, fractions, and terms near 2^123 whose
    // sum overflows i128.
    let big = (1i64 << 61) - 1;
    let vals = [
        "0",
        "7",
        "-3",
        "7/3",
        "-5/2",
        "123456789012345678901234567890",
        "1/3",
    ];
    let mut poly: Vec<Point> = (0..vals.len())
        .map(|i| q(vals[i], vals[(i * 3 + 1) % vals.len()]))
        .collect();
    for k in 3..=poly.len() {
        assert_eq!(polygon_area2(&poly[..k]), area2_by_definition(&poly[..k]));
    }
    poly = (0..40)
        .map(|i| {
            let s = if i % 2 == 0 { 1 } else { -1 };
            p(s * (big - i), -s * (big - 2 * i))
        })
        .collect();
    assert_eq!(polygon_area2(&poly), area2_by_definition(&poly));
    let sq = [p(0, 0), p(big, 0), p(big, big), p(0, big)];
    let side = BigRational::from_integer(big.into());
    assert_eq!(
        polygon_area2(&sq),
        &side * &side * BigRational::from_integer(2.into())
    );
}
