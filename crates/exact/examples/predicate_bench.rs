//! Prints the cost of one predicate call on typical inputs, per evaluation stage.
//!
//! `cargo run --release -p nonobtuse-exact --example predicate_bench`

use std::hint::black_box;
use std::time::Instant;

use nonobtuse_exact::{Point, angle_at, incircle, orient, parse_rational};

fn q(x: &str, y: &str) -> Point {
    Point::new(parse_rational(x).unwrap(), parse_rational(y).unwrap())
}

/// Median nanoseconds per call over several rounds.
fn time(label: &str, mut f: impl FnMut() -> u8) {
    let rounds = 7;
    let calls = 200_000;
    let mut per_call: Vec<f64> = (0..rounds)
        .map(|_| {
            let start = Instant::now();
            let mut acc = 0u32;
            for _ in 0..calls {
                acc = acc.wrapping_add(u32::from(f()));
            }
            black_box(acc);
            start.elapsed().as_secs_f64() * 1e9 / f64::from(calls)
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    println!("{label:<58} {:>9.1} ns", per_call[rounds / 2]);
}

fn main() {
    let (a, b, c) = (
        Point::from_i64(3, 7),
        Point::from_i64(1_000, 20),
        Point::from_i64(400, 900),
    );
    let (ra, rb, rc) = (q("7/3", "11/5"), q("1000/7", "20"), q("400", "9001/10"));
    // Exact zeros: a foot of perpendicular (right angle), a collinear rational, cocircular corners.
    let foot = Point::foot(&c, &a, &b).unwrap();
    let on_line = Point::lerp(&a, &b, &parse_rational("3/7").unwrap());
    let (r0, r1, r2, r3) = (
        Point::from_i64(0, 0),
        Point::from_i64(500, 0),
        Point::from_i64(500, 300),
        Point::from_i64(0, 300),
    );
    let collinear = Point::from_i64(1997, 33);
    let d = Point::from_i64(500, 500);
    let m = (1i64 << 31) - 1;
    let (g0, g1, g2, g3) = (
        Point::from_i64(-m, -m),
        Point::from_i64(m, -m),
        Point::from_i64(m, m),
        Point::from_i64(-m, m),
    );

    println!("{:<58} {:>12}", "predicate (inputs)", "median/call");
    time("orient, integers (float filter decides)", || {
        orient(&a, &b, &c) as u8
    });
    time("orient, short rationals (float filter decides)", || {
        orient(&ra, &rb, &rc) as u8
    });
    time("orient, collinear integers (exact i128 stage)", || {
        orient(&a, &b, &collinear) as u8
    });
    time(
        "orient, collinear rational (exact big-integer stage)",
        || orient(&a, &b, &on_line) as u8,
    );
    time("angle_at, integers (float filter decides)", || {
        angle_at(&a, &b, &c) as u8
    });
    time(
        "angle_at, right angle at an altitude foot (big-integer)",
        || angle_at(&c, &foot, &a) as u8,
    );
    time("incircle, integers (float filter decides)", || {
        incircle(&a, &b, &c, &d) as u8
    });
    time("incircle, cocircular rectangle (exact i128 stage)", || {
        incircle(&r0, &r1, &r2, &r3) as u8
    });
    time("incircle, cocircular near 2^31 (big-integer stage)", || {
        incircle(&g0, &g1, &g2, &g3) as u8
    });
}
