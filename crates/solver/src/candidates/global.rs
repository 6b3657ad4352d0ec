//! Owns configuration-independent candidates for the systematic search
//! ([`crate::exhaustive`]): points that do not come from the current triangles' corners and
//! edges alone, so a search can reach configurations the local generators never propose.
//!
//! - [`GlobalPool`] (built once from the input): feet of every input vertex on every input
//!   segment (boundary edge or constraint, whole, not its current sub-segments), segment
//!   midpoints, and the simple points just beside each crossing of a segment with another
//!   segment's Thales circle (a point there sees that segment at just under 90°);
//! - [`steiner_feet`]: feet of the current Steiner points on the input segments (a point
//!   that moved elsewhere still casts its foot);
//! - [`arrangement_points`]: the first-place team's circle arrangement — simple points in
//!   the cells around every crossing of two circumcircles (of the obtuse triangles and
//!   their neighbours). Which circumdisks hold a new point fixes the cavity it re-triangulates,
//!   so sampling each cell covers every distinct cavity.
//!
//! All of these are proposals: the search inserts each exactly and keeps only what the exact
//! CDT accepts. Floats only place and filter them.

use nonobtuse_cdt::{Cdt, TriId, VertexId};
use nonobtuse_exact::Point;

use crate::geom::{MAX_CANDIDATE_BITS, simplest_on_segment};
use crate::screen::{Disk, tri_disk};
use crate::snap::{rat, snap};

/// Relative slack of the float "inside the disk" filter (strict insideness is decided by
/// the exact insertion).
const DISK_SLACK: f64 = 1e-9;
/// Offset of an arrangement sample from its crossing, as a fraction of the smaller radius:
/// far enough that the snap stays in the cell, near enough to stay beside the crossing.
const CELL_OFFSET: f64 = 1e-3;
/// Arrangement samples kept per target (the deepest cells first).
pub(crate) const MAX_ARRANGEMENT: usize = 16;

/// The input segments (boundary edges and constraints, split only at input vertices).
pub(crate) fn input_segments(input: &Cdt) -> Vec<[VertexId; 2]> {
    input.constrained_edges()
}

/// Candidates that depend only on the input, with their float positions.
#[derive(Debug, Clone, Default)]
pub(crate) struct GlobalPool {
    points: Vec<(Point, (f64, f64))>,
    segments: Vec<(Point, Point)>,
}

impl GlobalPool {
    /// The pool of `input` (the CDT of the instance, without Steiner points).
    pub(crate) fn new(input: &Cdt) -> GlobalPool {
        let segs: Vec<(Point, Point)> = input_segments(input)
            .into_iter()
            .map(|[a, b]| (input.point(a).clone(), input.point(b).clone()))
            .collect();
        let verts: Vec<Point> = (0..input.num_input() as VertexId)
            .filter(|&v| input.is_vertex(v))
            .map(|v| input.point(v).clone())
            .collect();
        let mut pts: Vec<Point> = Vec::new();
        for (a, b) in &segs {
            pts.push(Point::midpoint(a, b));
            for v in &verts {
                if let Some(f) = Point::foot_inside_segment(v, a, b) {
                    pts.push(f);
                }
            }
        }
        for (i, (c, d)) in segs.iter().enumerate() {
            for (j, (a, b)) in segs.iter().enumerate() {
                if i != j {
                    pts.extend(thales_crossings(c, d, a, b));
                }
            }
        }
        pts.retain(|p| p.bit_size() <= MAX_CANDIDATE_BITS);
        pts.sort_by(|a, b| a.bit_size().cmp(&b.bit_size()).then(a.cmp(b)));
        pts.dedup();
        GlobalPool {
            points: pts
                .into_iter()
                .map(|p| {
                    let f = p.to_f64();
                    (p, f)
                })
                .collect(),
            segments: segs,
        }
    }

    /// Pool points in the closed disk `d` (float test with a tiny slack).
    pub(crate) fn in_disk(&self, d: Disk) -> impl Iterator<Item = &Point> + '_ {
        self.points
            .iter()
            .filter(move |(_, f)| inside(*f, d))
            .map(|(p, _)| p)
    }

    /// Number of pooled points.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.points.len()
    }

    /// The input segments the pool was built from.
    pub(crate) fn segments(&self) -> &[(Point, Point)] {
        &self.segments
    }
}

fn inside(p: (f64, f64), d: Disk) -> bool {
    let (dx, dy) = (p.0 - d.0.0, p.1 - d.0.1);
    dx * dx + dy * dy <= d.1 * (1.0 + DISK_SLACK)
}

/// Simple points on segment ab just beside its crossings with the Thales circle of cd (the
/// circle with diameter cd): one on each side of each crossing, strictly inside ab.
fn thales_crossings(c: &Point, d: &Point, a: &Point, b: &Point) -> Vec<Point> {
    let (cf, df, af, bf) = (c.to_f64(), d.to_f64(), a.to_f64(), b.to_f64());
    let m = ((cf.0 + df.0) / 2.0, (cf.1 + df.1) / 2.0);
    let r2 = ((cf.0 - df.0).powi(2) + (cf.1 - df.1).powi(2)) / 4.0;
    // |a + t (b − a) − m|² = r²  ⇔  A t² + 2 B t + C = 0.
    let (ux, uy) = (bf.0 - af.0, bf.1 - af.1);
    let (wx, wy) = (af.0 - m.0, af.1 - m.1);
    let qa = ux * ux + uy * uy;
    let qb = ux * wx + uy * wy;
    let qc = wx * wx + wy * wy - r2;
    let disc = qb * qb - qa * qc;
    if qa <= 0.0 || disc <= 0.0 || !disc.is_finite() {
        return Vec::new();
    }
    let s = disc.sqrt();
    let len = qa.sqrt();
    // Parameter width of a small step along ab: 1e-4 of the shorter of the two segments.
    let step = 1e-4 * len.min(2.0 * r2.sqrt()) / len;
    let mut out = Vec::new();
    for t in [(-qb - s) / qa, (-qb + s) / qa] {
        for (lo, hi) in [(t - step, t - step / 8.0), (t + step / 8.0, t + step)] {
            if lo <= 0.0 || hi >= 1.0 {
                continue;
            }
            if let (Some(l), Some(h)) = (rat(lo), rat(hi))
                && let Some(p) = simplest_on_segment(a, b, &l, &h)
            {
                out.push(p);
            }
        }
    }
    out
}

/// Feet of the current Steiner points on the input `segments` that lie in disk `d`.
pub(crate) fn steiner_feet(cdt: &Cdt, segments: &[(Point, Point)], d: Disk) -> Vec<Point> {
    let mut out = Vec::new();
    for v in cdt.steiner_vertices() {
        let p = cdt.point(v);
        let pf = p.to_f64();
        for (a, b) in segments {
            let (af, bf) = (a.to_f64(), b.to_f64());
            let (ux, uy) = (bf.0 - af.0, bf.1 - af.1);
            let l2 = ux * ux + uy * uy;
            if l2 <= 0.0 {
                continue;
            }
            let t = ((pf.0 - af.0) * ux + (pf.1 - af.1) * uy) / l2;
            if t <= 0.0 || t >= 1.0 || !inside((af.0 + t * ux, af.1 + t * uy), d) {
                continue;
            }
            if let Some(f) = Point::foot_inside_segment(p, a, b) {
                out.push(f);
            }
        }
    }
    out
}

/// The crossings of two circles (f64).
fn crossings(a: Disk, b: Disk) -> Vec<(f64, f64)> {
    let ((x0, y0), r0s) = a;
    let ((x1, y1), r1s) = b;
    let (r0, r1) = (r0s.sqrt(), r1s.sqrt());
    let (dx, dy) = (x1 - x0, y1 - y0);
    let d = (dx * dx + dy * dy).sqrt();
    if d.is_nan() || d <= 0.0 || d >= r0 + r1 || d <= (r0 - r1).abs() || !d.is_finite() {
        return Vec::new();
    }
    let l = (r0s - r1s + d * d) / (2.0 * d);
    let h2 = r0s - l * l;
    if h2 <= 0.0 {
        return Vec::new();
    }
    let h = h2.sqrt();
    let (bx, by) = (x0 + l * dx / d, y0 + l * dy / d);
    let (px, py) = (-dy / d, dx / d);
    vec![(bx + h * px, by + h * py), (bx - h * px, by - h * py)]
}

/// Circumdisks of the obtuse region triangles and of the region triangles next to them.
fn arrangement_disks(cdt: &Cdt) -> Vec<Disk> {
    let mut tris: Vec<TriId> = Vec::new();
    for t in cdt.obtuse_triangles() {
        tris.push(t);
        for i in 0..3u8 {
            if let Some(n) = cdt.neighbor(t, i)
                && cdt.in_region(n)
            {
                tris.push(n);
            }
        }
    }
    tris.sort_unstable();
    tris.dedup();
    tris.into_iter().filter_map(|t| tri_disk(cdt, t)).collect()
}

/// Simple points in the cells of the circumcircle arrangement around obtuse triangles that
/// lie in `target` (the circumdisk of the triangle to destroy), the cells inside the most
/// obtuse circumdisks (`obtuse`) first, at most [`MAX_ARRANGEMENT`].
pub(crate) fn arrangement_points(cdt: &Cdt, target: Disk, obtuse: &[Disk]) -> Vec<Point> {
    let disks: Vec<Disk> = arrangement_disks(cdt)
        .into_iter()
        .filter(|&d| disks_overlap(d, target))
        .collect();
    let mut samples: Vec<(usize, (f64, f64), f64)> = Vec::new();
    for i in 0..disks.len() {
        for j in i + 1..disks.len() {
            let (a, b) = (disks[i], disks[j]);
            let eps = CELL_OFFSET * a.1.min(b.1).sqrt();
            for x in crossings(a, b) {
                let n0 = unit((x.0 - a.0.0, x.1 - a.0.1));
                let n1 = unit((x.0 - b.0.0, x.1 - b.0.1));
                for (s0, s1) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
                    let dir = unit((s0 * n0.0 + s1 * n1.0, s0 * n0.1 + s1 * n1.1));
                    if !(dir.0.is_finite() && dir.1.is_finite()) {
                        continue;
                    }
                    let p = (x.0 + eps * dir.0, x.1 + eps * dir.1);
                    if !inside_strict(p, target) {
                        continue;
                    }
                    let depth = obtuse.iter().filter(|&&o| inside_strict(p, o)).count();
                    samples.push((depth, p, eps));
                }
            }
        }
    }
    // Deepest first; ties by position, so the order is deterministic.
    samples.sort_by(|a, b| {
        b.0.cmp(&a.0)
            .then(a.1.0.total_cmp(&b.1.0))
            .then(a.1.1.total_cmp(&b.1.1))
    });
    let mut out: Vec<Point> = Vec::new();
    for (_, p, eps) in samples {
        if out.len() >= MAX_ARRANGEMENT {
            break;
        }
        if let Some(q) = snap(p.0, p.1, eps / 8.0)
            && q.bit_size() <= MAX_CANDIDATE_BITS
            && !out.contains(&q)
        {
            out.push(q);
        }
    }
    out
}

fn unit(v: (f64, f64)) -> (f64, f64) {
    let l = (v.0 * v.0 + v.1 * v.1).sqrt();
    (v.0 / l, v.1 / l)
}

fn inside_strict(p: (f64, f64), d: Disk) -> bool {
    let (dx, dy) = (p.0 - d.0.0, p.1 - d.0.1);
    dx * dx + dy * dy < d.1
}

fn disks_overlap(a: Disk, b: Disk) -> bool {
    let (dx, dy) = (a.0.0 - b.0.0, a.0.1 - b.0.1);
    let r = a.1.sqrt() + b.1.sqrt();
    dx * dx + dy * dy < r * r
}

#[cfg(test)]
mod tests {
    use super::*;
    use nonobtuse_exact::{AngleClass, angle_at};

    fn p(x: i64, y: i64) -> Point {
        Point::from_i64(x, y)
    }

    #[test]
    fn pool_holds_feet_and_midpoints_of_input_segments() {
        // A square with one inner point: its feet on all four sides are pooled.
        let pts = vec![p(0, 0), p(10, 0), p(10, 10), p(0, 10), p(3, 7)];
        let cdt = Cdt::new(pts, &[0, 1, 2, 3], &[]).unwrap();
        let pool = GlobalPool::new(&cdt);
        let all: Vec<Point> = pool.in_disk(((5.0, 5.0), 1e6)).cloned().collect();
        assert_eq!(all.len(), pool.len());
        for q in [p(3, 0), p(10, 7), p(3, 10), p(0, 7), p(5, 0)] {
            assert!(all.contains(&q), "{q:?} missing");
        }
        // A small disk holds only the points near it.
        let near: Vec<Point> = pool.in_disk(((3.0, 0.0), 0.25)).cloned().collect();
        assert_eq!(near, vec![p(3, 0)]);
    }

    #[test]
    fn thales_samples_lie_on_the_segment_beside_the_right_angle() {
        // Thales circle of (0,0)-(4,0) (centre (2,0), r 2) crosses x = 3 at y = ±√3.
        let (c, d) = (p(0, 0), p(4, 0));
        let (a, b) = (p(3, 0), p(3, 5));
        let s = thales_crossings(&c, &d, &a, &b);
        assert_eq!(s.len(), 2, "{s:?}");
        let mut classes: Vec<AngleClass> = s.iter().map(|x| angle_at(&c, x, &d)).collect();
        classes.sort_by_key(|k| format!("{k:?}"));
        // One sample sees cd at just over 90°, the other at just under.
        assert!(classes.contains(&AngleClass::Acute), "{classes:?}");
        assert!(classes.contains(&AngleClass::Obtuse), "{classes:?}");
        for x in &s {
            assert_eq!(x.x(), a.x());
            let y = x.to_f64().1;
            assert!((y - 3f64.sqrt()).abs() < 1e-3, "{y}");
        }
    }

    #[test]
    fn circle_crossings_are_on_both_circles() {
        let a: Disk = ((0.0, 0.0), 25.0);
        let b: Disk = ((6.0, 0.0), 25.0);
        let x = crossings(a, b);
        assert_eq!(x.len(), 2);
        for q in x {
            assert!((q.0 - 3.0).abs() < 1e-12 && (q.1.abs() - 4.0).abs() < 1e-12);
        }
        assert!(crossings(a, ((20.0, 0.0), 1.0)).is_empty());
        assert!(crossings(a, ((0.5, 0.0), 1.0)).is_empty());
    }
}
