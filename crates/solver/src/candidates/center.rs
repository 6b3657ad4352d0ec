//! Owns fan centres: the exact polygon-centre conditions of a Steiner point over a CCW
//! polygon, the rational vertices of their arrangement ([`Recipe`]s
//! built in homogeneous integers), and the one candidate generator over them,
//! [`center_candidates`], whose [`CentreEffort`] says which arrangement vertices each phase
//! builds.

use nonobtuse_exact::staged::{self, Formula, Int};
use nonobtuse_exact::{AngleClass, Orientation, Point, angle_at, orient};

use crate::geom::{MAX_CANDIDATE_BITS, poly_scale};
use crate::screen::{Disk, dot, in_all_f, sub, violations_f64};
use crate::snap::snap_if;

/// Number of edges of the CCW polygon `poly` at which the fan from `x` fails the
/// polygon-centre conditions (a) x strictly left, (b) x in the perpendicular slab, (c) x
/// outside the open diametral disk. Zero means the fan is valid and
/// non-obtuse.
pub fn fan_violations(x: &Point, poly: &[Point]) -> usize {
    let m = poly.len();
    (0..m)
        .filter(|&i| !fan_edge_ok(x, &poly[i], &poly[(i + 1) % m]))
        .count()
}

/// The three conditions for one polygon edge (p, q).
pub fn fan_edge_ok(x: &Point, p: &Point, q: &Point) -> bool {
    orient(p, q, x) == Orientation::CounterClockwise
        && angle_at(x, p, q) != AngleClass::Obtuse
        && angle_at(x, q, p) != AngleClass::Obtuse
        && angle_at(p, x, q) != AngleClass::Obtuse
}

/// How a fan-centre candidate is constructed (exactly) from the polygon.
#[derive(Clone, Copy)]
pub(crate) enum Recipe {
    /// Intersection of slab sides `i` and `j` (slab side `2e` passes through the start of
    /// edge `e`, `2e + 1` through its end).
    Lines(usize, usize),
    /// Second intersection of slab side `l` (through vertex `v`) with the diametral circle of
    /// the edge `(u, w)` through `v`.
    LineCircle(usize, usize, usize, usize),
    /// Foot of vertex `i` on the line of its two neighbours.
    Foot(usize),
}

/// The edge `(p, q)` of slab side `s` and the vertex `at` it passes through: the start
/// (even `s`) or end (odd `s`) of edge `s / 2`.
fn slab_side(poly: &[Point], s: usize) -> (&Point, &Point, &Point) {
    let m = poly.len();
    let e = s / 2;
    let (p, q) = (&poly[e], &poly[(e + 1) % m]);
    (p, q, if s.is_multiple_of(2) { p } else { q })
}

/// The slab side through `A` normal to the edge `(P, Q)` as integers `(a, b, c)` of the line
/// `a·x + b·y = c`, from homogeneous entries: `n = Q·Wp − P·Wq`, `(n·Wa, n·A)`.
fn slab_line<T: Int>([px, py, pw, qx, qy, qw, ax, ay, aw]: [T; 9]) -> (T, T, T) {
    let nx = qx * pw.clone() - px * qw.clone();
    let ny = qy * pw - py * qw;
    let c = nx.clone() * ax + ny.clone() * ay;
    (nx * aw.clone(), ny * aw, c)
}

/// [`Recipe::Lines`]: the intersection of two slab sides by Cramer's rule. Inputs: the
/// entries of `(P, Q, A)` of each side, outputs `[X, Y, W]`.
struct SlabsMeet;
impl Formula<18, 3> for SlabsMeet {
    fn eval<T: Int>(&self, v: [T; 18]) -> [T; 3] {
        let half = |k: usize| std::array::from_fn(|i| v[9 * k + i].clone());
        let (a1, b1, c1) = slab_line(half(0));
        let (a2, b2, c2) = slab_line(half(1));
        let det = a1.clone() * b2.clone() - b1.clone() * a2.clone();
        let x = c1.clone() * b2 - b1 * c2.clone();
        let y = a1 * c2 - c1 * a2;
        [x, y, det]
    }
}

/// [`Recipe::LineCircle`]: the second intersection of the line through `V` normal to the
/// edge `(P, Q)` with the circle of diameter `UW`, which passes through `V`: `x = V + t·d`
/// with `d = (−n_y, n_x)` and `t = −((V − U) + (V − W))·d / |d|²`, the other root being
/// `t = 0`. Scaling `d` leaves the point unchanged, so `n` is used unscaled. Inputs: the
/// entries of `P, Q, V, U, W`; outputs `[X, Y, W, g·d]` (no point when `g·d` or `W` is zero).
struct SlabMeetsCircle;
impl Formula<15, 4> for SlabMeetsCircle {
    fn eval<T: Int>(
        &self,
        [px, py, pw, qx, qy, qw, vx, vy, vw, ux, uy, uw, wx, wy, ww]: [T; 15],
    ) -> [T; 4] {
        let nx = qx * pw.clone() - px * qw.clone();
        let ny = qy * pw - py * qw;
        let (dx, dy) = (-ny, nx);
        let dd = dx.clone() * dx.clone() + dy.clone() * dy.clone();
        let uww = uw.clone() * ww.clone();
        let k = vw.clone() * uww.clone();
        let two = || T::from(2);
        let gx = two() * vx.clone() * uww.clone()
            - ux * vw.clone() * ww.clone()
            - wx * vw.clone() * uw.clone();
        let gy = two() * vy.clone() * uww.clone() - uy * vw.clone() * ww - wy * vw * uw;
        let gd = gx * dx.clone() + gy * dy.clone();
        let x = vx * uww.clone() * dd.clone() - gd.clone() * dx;
        let y = vy * uww * dd.clone() - gd.clone() * dy;
        [x, y, k * dd, gd]
    }
}

/// The exact point a recipe describes (homogeneous integer arithmetic in the narrowest
/// width that provably holds it, one reduction at the end); `None` when it degenerates.
pub(crate) fn build_recipe(poly: &[Point], r: Recipe) -> Option<Point> {
    build_recipe_in(poly, r, true)
}

/// [`build_recipe`], in big integers only unless `machine` (the tests' reference).
fn build_recipe_in(poly: &[Point], r: Recipe, machine: bool) -> Option<Point> {
    let m = poly.len();
    fn small<const N: usize>(machine: bool, pts: &[&Point]) -> Option<[i64; N]> {
        machine.then(|| staged::homogeneous_small(pts)).flatten()
    }
    match r {
        Recipe::Lines(i, j) => {
            let ((p1, q1, a1), (p2, q2, a2)) = (slab_side(poly, i), slab_side(poly, j));
            let pts = [p1, q1, a1, p2, q2, a2];
            staged::evaluate(&SlabsMeet, small(machine, &pts), || {
                staged::homogeneous_big(&pts)
            })
            .point(0, 1, 2)
        }
        Recipe::LineCircle(s, v, u, w) => {
            let (p, q, _) = slab_side(poly, s);
            let pts = [p, q, &poly[v], &poly[u], &poly[w]];
            let r = staged::evaluate(&SlabMeetsCircle, small(machine, &pts), || {
                staged::homogeneous_big(&pts)
            });
            if r.is_zero(3) {
                return None;
            }
            r.point(0, 1, 2)
        }
        Recipe::Foot(i) => Point::foot(&poly[i], &poly[(i + m - 1) % m], &poly[(i + 1) % m]),
    }
}

/// The float positions of the rational vertices of a polygon's fan-centre arrangement (slab
/// sides pairwise, slab side with a diametral circle through its vertex, vertex feet on the
/// line of its neighbours), each with the recipe that builds it exactly (for
/// [`center_candidates`]).
pub(crate) fn center_recipes(pf: &[(f64, f64)]) -> Vec<(Recipe, (f64, f64))> {
    let m = pf.len();
    // slab side s: through vertex sv(s), normal = direction of its edge.
    let sv = |s: usize| {
        if s.is_multiple_of(2) {
            s / 2
        } else {
            (s / 2 + 1) % m
        }
    };
    let snormal = |s: usize| {
        let e = s / 2;
        sub(pf[(e + 1) % m], pf[e])
    };
    let ns = 2 * m;
    // Every pair of slab sides, two circles per side, one foot per vertex: no regrowth.
    let mut recipes: Vec<(Recipe, (f64, f64))> =
        Vec::with_capacity(ns * ns.saturating_sub(1) / 2 + 2 * ns + m);
    for i in 0..ns {
        for j in i + 1..ns {
            let (n1, n2) = (snormal(i), snormal(j));
            let (p1, p2) = (pf[sv(i)], pf[sv(j)]);
            let c1 = dot(n1, p1);
            let c2 = dot(n2, p2);
            let det = n1.0 * n2.1 - n1.1 * n2.0;
            if det.abs() <= 1e-12 * dot(n1, n1).sqrt() * dot(n2, n2).sqrt() {
                continue;
            }
            let x = (c1 * n2.1 - n1.1 * c2) / det;
            let y = (n1.0 * c2 - c1 * n2.0) / det;
            recipes.push((Recipe::Lines(i, j), (x, y)));
        }
    }
    for s in 0..ns {
        let v = sv(s);
        let n = snormal(s);
        let d = (-n.1, n.0);
        let d2 = dot(d, d);
        let prev = (v + m - 1) % m;
        let next = (v + 1) % m;
        for (u, w) in [(prev, v), (v, next)] {
            let sx = sub(pf[v], pf[u]);
            let sw = sub(pf[v], pf[w]);
            let t = -dot((sx.0 + sw.0, sx.1 + sw.1), d) / d2;
            if t.abs() > 1e-12 {
                recipes.push((
                    Recipe::LineCircle(s, v, u, w),
                    (pf[v].0 + t * d.0, pf[v].1 + t * d.1),
                ));
            }
        }
    }
    for i in 0..m {
        let a = pf[(i + m - 1) % m];
        let b = pf[(i + 1) % m];
        let e = sub(b, a);
        let t = dot(sub(pf[i], a), e) / dot(e, e);
        recipes.push((Recipe::Foot(i), (a.0 + t * e.0, a.1 + t * e.1)));
    }
    recipes
}

/// How much work [`center_candidates`] spends on a polygon (the values per phase are written
/// once in [`crate::strategy`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CentreEffort {
    /// Arrangement vertices (best first by float violation count) turned into exact points.
    pub keep: usize,
    /// Only vertices no worse than the best group and with at most one violation (when the
    /// best has at most one) are turned into points: the rest break off the loop.
    pub promising_only: bool,
    /// Snap radii near each vertex, as divisors of the polygon's shortest edge, tried in
    /// order until a snap keeps the vertex's violation count.
    pub snap_divs: &'static [f64],
    /// Whether a snap may land on a polygon vertex (such a point fails the fan conditions,
    /// but it still ends the search for a snap).
    pub snap_on_vertex: bool,
    /// The exact vertex is built for the first `exact_ranks` vertices only.
    pub exact_ranks: usize,
    /// Whether the exact vertex is built even when a snap kept the violation count
    /// (right angles where the cell degenerates; a snap is simpler).
    pub exact_after_snap: bool,
    /// Drop points over [`MAX_CANDIDATE_BITS`] here (else the caller's `tidy` does).
    pub cap_bits: bool,
}

/// Fan-centre candidates for the CCW polygon `poly`: the rational vertices of the arrangement
/// of slab sides and diametral circles (pairwise intersections of slab sides, second
/// intersections of a slab side through a vertex with a diametral circle through that
/// vertex, feet of each vertex on the line of its neighbours), screened in floating point
/// (those outside a disk of `need` are dropped before anything is built); the best
/// `effort.keep` become simple points snapped close by and/or the exact vertex, each with its
/// exact number of fan violations, together with a simple rational snapped into the middle
/// of the best group. Sorted by (violations, bit size), no duplicates.
pub(crate) fn center_candidates(
    poly: &[Point],
    need: &[Disk],
    effort: &CentreEffort,
) -> Vec<(usize, Point)> {
    let m = poly.len();
    let mut out: Vec<(usize, Point)> = Vec::new();
    if m < 3 {
        return out;
    }
    let pf: Vec<(f64, f64)> = poly.iter().map(|p| p.to_f64()).collect();
    let scale = poly_scale(poly);
    let recipes = center_recipes(&pf);
    // Sized once: most recipes pass the screen, and regrowth is a large share of the
    // allocator's work here.
    let mut scored: Vec<(usize, usize)> = Vec::with_capacity(recipes.len());
    scored.extend(
        recipes
            .iter()
            .enumerate()
            .filter(|(_, (_, x))| x.0.is_finite() && x.1.is_finite() && in_all_f(*x, need))
            .map(|(k, (_, x))| (violations_f64(*x, &pf, 1e-9), k)),
    );
    // The recipe indices are distinct, so the order is total.
    scored.sort_unstable();
    let Some(&(best, _)) = scored.first() else {
        return out;
    };
    // A simple point inside the best group's cell.
    let group: Vec<(f64, f64)> = scored
        .iter()
        .take_while(|s| s.0 == best)
        .map(|s| recipes[s.1].1)
        .collect();
    if group.len() >= 2 {
        let k = group.len() as f64;
        let cx = group.iter().map(|p| p.0).sum::<f64>() / k;
        let cy = group.iter().map(|p| p.1).sum::<f64>() / k;
        for div in [20.0, 500.0] {
            if let Some(x) = snap_if(cx, cy, scale / div, &pf, best) {
                let v = fan_violations(&x, poly);
                if v <= best {
                    out.push((v, x));
                    break;
                }
            }
        }
    }
    let fits = |x: &Point| !effort.cap_bits || x.bit_size() <= MAX_CANDIDATE_BITS;
    let limit = best.max(1);
    for (rank, &(fv, k)) in scored.iter().take(effort.keep).enumerate() {
        if effort.promising_only && fv > limit {
            break;
        }
        // A simple point next to the arrangement vertex (cheap, usually inside its cell).
        let (fx, fy) = recipes[k].1;
        let mut snapped = false;
        for &div in effort.snap_divs {
            if let Some(s) = snap_if(fx, fy, scale / div, &pf, fv)
                && fits(&s)
                && (effort.snap_on_vertex || !poly.contains(&s))
            {
                let v = fan_violations(&s, poly);
                if v <= fv {
                    out.push((v, s));
                    snapped = true;
                    break;
                }
            }
        }
        if rank >= effort.exact_ranks || (snapped && !effort.exact_after_snap) {
            continue;
        }
        // The exact vertex (needed where the feasible cell is a single point, e.g. an exact
        // right angle).
        let Some(x) = build_recipe(poly, recipes[k].0) else {
            continue;
        };
        if !fits(&x) || poly.contains(&x) {
            continue;
        }
        out.push((fan_violations(&x, poly), x));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.bit_size().cmp(&b.1.bit_size())));
    out.dedup_by(|a, b| a.1 == b.1);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::{CONSTRUCTION_CANDIDATES, REPAIR_CANDIDATES};
    use nonobtuse_exact::BigRational;
    use num_traits::Zero;

    fn p(x: i64, y: i64) -> Point {
        Point::from_i64(x, y)
    }

    fn rq(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    /// Every recipe's exact point satisfies the equations that define it: on both slab
    /// sides; on the slab side and the diametral circle (a right angle); on the neighbours'
    /// line at a right angle.
    #[test]
    fn recipes_build_points_on_their_defining_curves() {
        let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
        let poly = vec![
            p(0, 0),
            Point::new(q(17, 2), q(-1, 3)),
            p(11, 6),
            Point::new(q(9, 4), q(29, 5)),
            p(-2, 3),
        ];
        let m = poly.len();
        let pf: Vec<(f64, f64)> = poly.iter().map(|x| x.to_f64()).collect();
        let dot =
            |u: (BigRational, BigRational), v: (BigRational, BigRational)| u.0 * v.0 + u.1 * v.1;
        let d = |a: &Point, b: &Point| (b.x() - a.x(), b.y() - a.y());
        // Slab side s: through vertex at(s), normal to edge s / 2.
        let on_side = |x: &Point, s: usize| {
            let e = s / 2;
            let at = if s.is_multiple_of(2) { e } else { (e + 1) % m };
            dot(d(&poly[at], x), d(&poly[e], &poly[(e + 1) % m])).is_zero()
        };
        let mut built = 0;
        for (r, approx) in center_recipes(&pf) {
            let Some(x) = build_recipe(&poly, r) else {
                continue;
            };
            built += 1;
            let (fx, fy) = x.to_f64();
            assert!(
                (fx - approx.0).abs() + (fy - approx.1).abs() < 1e-6,
                "float screen agrees"
            );
            match r {
                Recipe::Lines(i, j) => assert!(on_side(&x, i) && on_side(&x, j)),
                Recipe::LineCircle(s, _, u, w) => {
                    assert!(on_side(&x, s));
                    assert_eq!(angle_at(&poly[u], &x, &poly[w]), AngleClass::Right);
                }
                Recipe::Foot(i) => {
                    let (a, b) = (&poly[(i + m - 1) % m], &poly[(i + 1) % m]);
                    assert_eq!(orient(a, b, &x), Orientation::Collinear);
                    assert!(dot(d(&x, &poly[i]), d(a, b)).is_zero());
                }
            }
        }
        assert!(built > 2 * m, "most recipes are non-degenerate: {built}");
    }

    /// The machine-integer stages build the same points as big integers alone, for vertices
    /// from small integers to rationals whose entries reach 2^62 (every stage and the
    /// overflow fallbacks; debug builds check every machine operation for overflow).
    #[test]
    fn machine_stages_build_the_big_integer_points() {
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut next = |m: i64| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % (2 * m as u64)) as i64 - m
        };
        let sizes = [40, 1 << 12, 1 << 24, 1 << 40, 1 << 61];
        let dens = [1, 1, 7, 1 << 16, 1 << 40];
        let (mut built, mut none) = (0, 0);
        for i in 0..300 {
            let (m, dm) = (sizes[i % 5], dens[i / 5 % 5]);
            let mut pt = || {
                let d = |v: i64| v.abs().max(1);
                Point::from_ratios(next(m), d(next(dm)), next(m), d(next(dm))).unwrap()
            };
            let mut poly: Vec<Point> = (0..4).map(|_| pt()).collect();
            if i % 4 == 0 {
                // A triangle with a repeated vertex: degenerate recipes.
                poly[2] = poly[1].clone();
                poly.truncate(3);
            }
            let pf: Vec<(f64, f64)> = poly.iter().map(|x| x.to_f64()).collect();
            for (r, _) in center_recipes(&pf) {
                let got = build_recipe(&poly, r);
                assert_eq!(got, build_recipe_in(&poly, r, false), "{poly:?}");
                if got.is_some() {
                    built += 1;
                } else {
                    none += 1;
                }
            }
        }
        assert!(built > 1000 && none > 0, "{built} built, {none} degenerate");
    }

    #[test]
    fn fan_conditions() {
        // Unit square: its centre is a valid fan centre (four right isosceles triangles).
        let sq = [p(0, 0), p(2, 0), p(2, 2), p(0, 2)];
        assert_eq!(fan_violations(&p(1, 1), &sq), 0);
        // A point near a corner makes obtuse angles.
        assert!(fan_violations(&Point::new(rq(1, 10), rq(1, 10)), &sq) > 0);
        let cands = center_candidates(&sq, &[], &CONSTRUCTION_CANDIDATES.centres);
        assert_eq!(cands[0].0, 0);
        assert_eq!(fan_violations(&cands[0].1, &sq), 0);
    }

    #[test]
    fn obtuse_quad_gets_a_centre() {
        // Triangle obtuse at q = (5, 1) over ab, plus the apex w below: the quad q a w b.
        let quad = [p(5, 1), p(0, 0), p(5, -6), p(10, 0)];
        // reorder CCW: a(0,0), w(5,-6), b(10,0), q(5,1)
        let ccw = [
            quad[1].clone(),
            quad[2].clone(),
            quad[3].clone(),
            quad[0].clone(),
        ];
        let cands = center_candidates(
            &ccw,
            &[],
            &CentreEffort {
                keep: 8,
                ..CONSTRUCTION_CANDIDATES.centres
            },
        );
        assert!(!cands.is_empty());
        for (v, x) in &cands {
            assert_eq!(*v, fan_violations(x, &ccw));
        }
    }

    #[test]
    fn center_candidates_of_a_square() {
        let sq = [
            Point::from_i64(0, 0),
            Point::from_i64(2, 0),
            Point::from_i64(2, 2),
            Point::from_i64(0, 2),
        ];
        let c = center_candidates(&sq, &[], &REPAIR_CANDIDATES.centres);
        assert_eq!(c[0], (0, Point::from_i64(1, 1)));
        for (v, x) in &c {
            assert_eq!(*v, fan_violations(x, &sq));
        }
    }
}
