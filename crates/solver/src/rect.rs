//! Owns the rectangle construction for orthogonal polygons: a non-obtuse triangulation that
//! cannot stall. Horizontal cuts from every reflex vertex (and interior point) split the
//! polygon into rectangles; a vertical chord through every cut endpoint and vertex removes
//! the T-junctions, so each cell of the arrangement is a rectangle whose only vertices are
//! its corners. Its four corners are cocircular and every other vertex lies outside their
//! circle, so the CDT splits each cell by a diagonal into two right triangles. All points
//! are intersections of input coordinates: integers, never long rationals.

use std::collections::{BTreeSet, HashMap};

use nonobtuse_exact::Point;
use nonobtuse_model::Instance;

/// Coordinates up to this magnitude (the point-in-polygon test doubles them).
const MAX_COORD: i64 = 1 << 60;

/// Beyond this many points per input point the construction is declined: interior points
/// (a point set in an axis-parallel rectangle) each add a full row and column, so the
/// arrangement can be quadratic. The official orthogonal polygons need 3-6 per vertex.
const MAX_POINTS_PER_INPUT: usize = 16;

/// A horizontal segment `y, x0 <= x1` or a vertical one `x, y0 <= y1`.
type Seg = (i64, i64, i64);

/// The direction `(dx, dy)` (components in -1..=1, not both 0) in eighths of a turn.
fn octant(dx: i64, dy: i64) -> u8 {
    match (dx, dy) {
        (1, 0) => 0,
        (1, 1) => 1,
        (0, 1) => 2,
        (-1, 1) => 3,
        (-1, 0) => 4,
        (-1, -1) => 5,
        (0, -1) => 6,
        _ => 7,
    }
}

/// The bit of the open quadrant `(sx, sy)` in a quadrant mask.
fn quadrant(sx: i64, sy: i64) -> u8 {
    u8::from(sx > 0) | (u8::from(sy > 0) << 1)
}

/// The Steiner points of the rectangle construction (sorted, none an input point), or
/// `None` when the instance is not an orthogonal polygon with integer coordinates and no
/// constraints.
pub fn rectangle_points(instance: &Instance) -> Option<Vec<Point>> {
    if !instance.constraints.is_empty() || instance.boundary.len() < 4 {
        return None;
    }
    let mut pts: Vec<(i64, i64)> = Vec::with_capacity(instance.points.len());
    for p in &instance.points {
        let [x, y, w] = p.homogeneous_i64()?;
        if w == 0 || x % w != 0 || y % w != 0 {
            return None;
        }
        let (x, y) = (x / w, y / w);
        if x.abs() > MAX_COORD || y.abs() > MAX_COORD {
            return None;
        }
        pts.push((x, y));
    }
    let m = instance.boundary.len();
    let mut hor: Vec<Seg> = Vec::new();
    let mut ver: Vec<Seg> = Vec::new();
    for k in 0..m {
        let a = *pts.get(instance.boundary[k])?;
        let b = *pts.get(instance.boundary[(k + 1) % m])?;
        if a.1 == b.1 {
            hor.push((a.1, a.0.min(b.0), a.0.max(b.0)));
        } else if a.0 == b.0 {
            ver.push((a.0, a.1.min(b.1), a.1.max(b.1)));
        } else {
            return None;
        }
    }
    // Even-odd test of a point in doubled coordinates with both odd (never on an edge).
    let inside = |x2: i64, y2: i64| -> bool {
        ver.iter()
            .filter(|&&(vx, y0, y1)| 2 * vx > x2 && 2 * y0 < y2 && y2 < 2 * y1)
            .count()
            % 2
            == 1
    };
    // Which of the four open quadrants around a point belong to the region (bit
    // `quadrant(sx, sy)`): from the two edges at a boundary vertex, by the even-odd test at
    // an input point off the boundary (local at vertices: a test per vertex was quadratic).
    let ccw = (0..m)
        .map(|k| {
            let a = pts[instance.boundary[k]];
            let b = pts[instance.boundary[(k + 1) % m]];
            a.0 as i128 * b.1 as i128 - b.0 as i128 * a.1 as i128
        })
        .sum::<i128>()
        > 0;
    let mut masks: HashMap<(i64, i64), u8> = HashMap::with_capacity(m);
    for k in 0..m {
        let v = pts[instance.boundary[k]];
        let mut u = pts[instance.boundary[(k + m - 1) % m]];
        let mut w = pts[instance.boundary[(k + 1) % m]];
        if !ccw {
            std::mem::swap(&mut u, &mut w);
        }
        let out = octant((w.0 - v.0).signum(), (w.1 - v.1).signum());
        let back = octant((u.0 - v.0).signum(), (u.1 - v.1).signum());
        let sweep = (back + 8 - out) % 8;
        if sweep == 0 || masks.contains_key(&v) {
            return None;
        }
        let mut mask = 0u8;
        for (sx, sy) in [(1, 1), (-1, 1), (-1, -1), (1, -1)] {
            let rel = (octant(sx, sy) + 8 - out) % 8;
            if rel < sweep {
                mask |= 1 << quadrant(sx, sy);
            }
        }
        masks.insert(v, mask);
    }
    let off_boundary = |p: (i64, i64)| -> u8 {
        let mut mask = 0u8;
        for (sx, sy) in [(1, 1), (-1, 1), (-1, -1), (1, -1)] {
            if inside(2 * p.0 + sx, 2 * p.1 + sy) {
                mask |= 1 << quadrant(sx, sy);
            }
        }
        mask
    };
    let has = |mask: u8, a: (i64, i64), b: (i64, i64)| -> bool {
        mask & (1 << quadrant(a.0, a.1)) != 0 && mask & (1 << quadrant(b.0, b.1)) != 0
    };
    // Horizontal cuts: from a point, along a direction where the region lies on both sides,
    // to the nearest vertical edge.
    let mut segs: Vec<Seg> = hor.clone();
    let mut mask_of: HashMap<(i64, i64), u8> = masks.clone();
    let mut rays: [Vec<(i64, i64)>; 2] = [Vec::new(), Vec::new()];
    for &(x, y) in &pts {
        let mask = match masks.get(&(x, y)) {
            Some(&mask) => mask,
            None => *mask_of
                .entry((x, y))
                .or_insert_with(|| off_boundary((x, y))),
        };
        for (k, dx) in [-1i64, 1].into_iter().enumerate() {
            if has(mask, (dx, 1), (dx, -1)) {
                rays[k].push((x, y));
            }
        }
    }
    for (k, dx) in [-1i64, 1].into_iter().enumerate() {
        for (&(x, y), hit) in rays[k].iter().zip(first_hits(&ver, &rays[k], dx)) {
            let hit = hit?;
            segs.push((y, x.min(hit), x.max(hit)));
        }
    }
    // Vertical chords through every segment endpoint, to the nearest horizontal edge.
    let mut ends: BTreeSet<(i64, i64)> = BTreeSet::new();
    for &(y, x0, x1) in &segs {
        ends.insert((x0, y));
        ends.insert((x1, y));
    }
    // Rays as (position along the ray, position across): (y, x).
    let mut rays: [Vec<(i64, i64)>; 2] = [Vec::new(), Vec::new()];
    for &(x, y) in &ends {
        // An end that is neither a vertex nor an input point is a cut's end inside a
        // vertical edge: the region lies on one side of it only, so no chord.
        let Some(&mask) = mask_of.get(&(x, y)) else {
            continue;
        };
        for (k, dy) in [-1i64, 1].into_iter().enumerate() {
            if has(mask, (1, dy), (-1, dy)) {
                rays[k].push((y, x));
            }
        }
    }
    let mut chords: Vec<Seg> = Vec::new();
    for (k, dy) in [-1i64, 1].into_iter().enumerate() {
        for (&(y, x), hit) in rays[k].iter().zip(first_hits(&hor, &rays[k], dy)) {
            let hit = hit?;
            chords.push((x, y.min(hit), y.max(hit)));
        }
    }
    // Every crossing of a chord with a horizontal segment is a vertex of the arrangement.
    let cap = MAX_POINTS_PER_INPUT * pts.len() + 64;
    let out = crossings(ends, &chords, &segs, cap)?;
    let input: BTreeSet<(i64, i64)> = pts.iter().copied().collect();
    Some(
        out.into_iter()
            .filter(|p| !input.contains(p))
            .map(|(x, y)| Point::from_i64(x, y))
            .collect(),
    )
}

/// For each ray `(c, p)` (position along the ray's axis, position across it), the first
/// segment `(sc, lo, hi)` (at `sc` along the axis, spanning `lo..=hi` across) it meets going
/// in direction `dir` (±1): the nearest `sc` strictly beyond `c` with `lo <= p <= hi`, or
/// `None`. A sweep from the far end: segments enter a segment tree over the positions across
/// (a range minimum of the signed distance) before the rays they can stop, so it takes
/// O((segments + rays) log) time where a scan of all segments per ray was quadratic.
fn first_hits(segs: &[Seg], rays: &[(i64, i64)], dir: i64) -> Vec<Option<i64>> {
    let mut across: Vec<i64> = segs
        .iter()
        .flat_map(|s| [s.1, s.2])
        .chain(rays.iter().map(|r| r.1))
        .collect();
    across.sort_unstable();
    across.dedup();
    let slot = |p: i64| across.partition_point(|&q| q < p);
    let k = across.len();
    // tree[k + i]: leaf of position `across[i]`; a node holds the least `dir * sc` of the
    // segments covering its whole range (bottom-up segment tree, any k).
    let mut tree = vec![i64::MAX; 2 * k];
    let mut by_seg: Vec<&Seg> = segs.iter().collect();
    by_seg.sort_unstable_by_key(|s| std::cmp::Reverse(dir * s.0));
    let mut by_ray: Vec<usize> = (0..rays.len()).collect();
    by_ray.sort_unstable_by_key(|&r| std::cmp::Reverse(dir * rays[r].0));
    let mut out = vec![None; rays.len()];
    let mut next = 0;
    for r in by_ray {
        let (c, p) = rays[r];
        while next < by_seg.len() && dir * by_seg[next].0 > dir * c {
            let &(sc, lo, hi) = by_seg[next];
            let (mut l, mut h) = (slot(lo) + k, slot(hi) + 1 + k);
            while l < h {
                if l & 1 == 1 {
                    tree[l] = tree[l].min(dir * sc);
                    l += 1;
                }
                if h & 1 == 1 {
                    h -= 1;
                    tree[h] = tree[h].min(dir * sc);
                }
                l /= 2;
                h /= 2;
            }
            next += 1;
        }
        let mut i = slot(p) + k;
        let mut best = tree[i];
        while i > 1 {
            i /= 2;
            best = best.min(tree[i]);
        }
        out[r] = (best != i64::MAX).then_some(dir * best);
    }
    out
}

/// `points` with every crossing `(x, y)` of a vertical chord `(x, y0, y1)` and a horizontal
/// segment `(y, x0, x1)` added, or `None` once there are more than `cap`. A sweep upwards
/// with the chords that span the current height ordered by x: time for the segments,
/// chords and crossings.
fn crossings(
    mut points: BTreeSet<(i64, i64)>,
    chords: &[Seg],
    segs: &[Seg],
    cap: usize,
) -> Option<BTreeSet<(i64, i64)>> {
    let mut starts: Vec<&Seg> = chords.iter().collect();
    starts.sort_unstable_by_key(|c| c.1);
    let mut stops: Vec<&Seg> = chords.iter().collect();
    stops.sort_unstable_by_key(|c| c.2);
    let mut rows: Vec<&Seg> = segs.iter().collect();
    rows.sort_unstable();
    let mut active: std::collections::BTreeMap<i64, u32> = std::collections::BTreeMap::new();
    let (mut i, mut j) = (0, 0);
    for &(y, x0, x1) in rows {
        while i < starts.len() && starts[i].1 <= y {
            *active.entry(starts[i].0).or_insert(0) += 1;
            i += 1;
        }
        while j < stops.len() && stops[j].2 < y {
            let x = stops[j].0;
            if let Some(c) = active.get_mut(&x) {
                *c -= 1;
                if *c == 0 {
                    active.remove(&x);
                }
            }
            j += 1;
        }
        for (&x, _) in active.range(x0..=x1) {
            points.insert((x, y));
        }
        if points.len() > cap {
            return None;
        }
    }
    Some(points)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nonobtuse_cdt::Cdt;

    /// A random orthogonal polygon with about `4 * columns` vertices: columns of random
    /// widths reaching random heights above and depths below the x-axis (neighbouring
    /// columns differ, so every vertex is a corner and half the corners are reflex).
    pub(crate) fn histogram(columns: usize, seed: u64) -> Instance {
        let mut s = seed.wrapping_mul(6_364_136_223_846_793_005) | 1;
        let mut next = |m: i64| -> i64 {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            1 + ((s >> 33) % m as u64) as i64
        };
        let mut xs = vec![0i64];
        let (mut top, mut bottom): (Vec<i64>, Vec<i64>) = (Vec::new(), Vec::new());
        for c in 0..columns {
            xs.push(xs[c] + next(40));
            let pick = |prev: Option<&i64>, next: &mut dyn FnMut(i64) -> i64| loop {
                let h = next(50);
                if prev != Some(&h) {
                    break h;
                }
            };
            let t = pick(top.last(), &mut next);
            let b = pick(bottom.last(), &mut next);
            top.push(t);
            bottom.push(b);
        }
        let mut pts: Vec<(i64, i64)> = Vec::new();
        for c in 0..columns {
            pts.push((xs[c], -bottom[c]));
            pts.push((xs[c + 1], -bottom[c]));
        }
        for c in (0..columns).rev() {
            pts.push((xs[c + 1], top[c]));
            pts.push((xs[c], top[c]));
        }
        Instance {
            uid: "histogram".into(),
            points: pts.iter().map(|&(x, y)| Point::from_i64(x, y)).collect(),
            boundary: (0..pts.len()).collect(),
            constraints: Vec::new(),
            warnings: Vec::new(),
        }
    }

    fn cdt_with(instance: &Instance, extra: &[Point]) -> Cdt {
        let mut c = Cdt::new(
            instance.points.clone(),
            &instance.boundary,
            &instance.constraints,
        )
        .unwrap();
        for p in extra {
            c.insert(p.clone()).unwrap();
        }
        c
    }

    #[test]
    fn histograms_get_integer_points_and_only_right_triangles() {
        for seed in 0..12 {
            let inst = histogram(15, seed);
            assert!(cdt_with(&inst, &[]).obtuse_count() > 0, "seed {seed}");
            let pts = rectangle_points(&inst).unwrap();
            assert!(pts.iter().all(Point::is_integral));
            let c = cdt_with(&inst, &pts);
            assert_eq!(c.steiner_count(), pts.len(), "seed {seed}");
            assert_eq!(c.obtuse_count(), 0, "seed {seed}");
            // The same polygon listed clockwise gets the same points.
            let mut cw = inst.clone();
            cw.boundary.reverse();
            assert_eq!(rectangle_points(&cw).unwrap(), pts, "seed {seed}");
        }
    }

    /// The ray shooting and crossing sweeps against a scan of every segment, on the edges
    /// of random histogram polygons with rays from their vertices and random points.
    #[test]
    fn sweeps_match_the_scans() {
        for seed in 0..20 {
            let inst = histogram(3 + 4 * seed as usize, seed);
            let pts: Vec<(i64, i64)> = inst
                .points
                .iter()
                .map(|p| {
                    let [x, y, _] = p.homogeneous_i64().unwrap();
                    (x, y)
                })
                .collect();
            let (mut hor, mut ver): (Vec<Seg>, Vec<Seg>) = (Vec::new(), Vec::new());
            for k in 0..pts.len() {
                let (a, b) = (pts[k], pts[(k + 1) % pts.len()]);
                if a.1 == b.1 {
                    hor.push((a.1, a.0.min(b.0), a.0.max(b.0)));
                } else {
                    ver.push((a.0, a.1.min(b.1), a.1.max(b.1)));
                }
            }
            let mut s = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
            let mut next = |m: i64| -> i64 {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s % m as u64) as i64 - m / 2
            };
            let mut queries = pts.clone();
            queries.extend((0..200).map(|_| (next(800), next(120))));
            for (segs, rays) in [
                (&ver, queries.clone()),
                (&hor, queries.iter().map(|&(x, y)| (y, x)).collect()),
            ] {
                for dir in [-1, 1] {
                    let scan: Vec<Option<i64>> = rays
                        .iter()
                        .map(|&(c, p)| {
                            segs.iter()
                                .filter(|s| (s.0 - c) * dir > 0 && s.1 <= p && p <= s.2)
                                .map(|s| s.0)
                                .min_by_key(|&sc| (sc - c).abs())
                        })
                        .collect();
                    assert_eq!(first_hits(segs, &rays, dir), scan, "seed {seed} dir {dir}");
                }
            }
            // Random vertical chords against the horizontal edges and random cuts.
            let mut rows = hor.clone();
            rows.extend((0..40).map(|_| {
                let (y, a, b) = (next(120), next(800), next(800));
                (y, a.min(b), a.max(b))
            }));
            let chords: Vec<Seg> = (0..60)
                .map(|_| {
                    let (x, a, b) = (next(800), next(120), next(120));
                    (x, a.min(b), a.max(b))
                })
                .collect();
            let start: BTreeSet<(i64, i64)> = pts.iter().copied().collect();
            let mut scan = start.clone();
            for &(x, y0, y1) in &chords {
                for &(y, x0, x1) in &rows {
                    if y0 <= y && y <= y1 && x0 <= x && x <= x1 {
                        scan.insert((x, y));
                    }
                }
            }
            let swept = crossings(start.clone(), &chords, &rows, usize::MAX);
            assert_eq!(swept.as_ref(), Some(&scan), "seed {seed}");
            if scan.len() > start.len() {
                assert_eq!(crossings(start, &chords, &rows, scan.len() - 1), None);
            }
        }
    }

    #[test]
    fn interior_points_get_chords_through_them() {
        // A 10 x 4 rectangle with two interior points: neither is on a cut from the boundary.
        let mut inst = histogram(1, 0);
        let p = [(0, 0), (10, 0), (10, 4), (0, 4), (3, 1), (7, 3)];
        inst.points = p.iter().map(|&(x, y)| Point::from_i64(x, y)).collect();
        inst.boundary = vec![0, 1, 2, 3];
        let pts = rectangle_points(&inst).unwrap();
        assert!(pts.contains(&Point::from_i64(3, 3)) && pts.contains(&Point::from_i64(7, 1)));
        assert!(pts.contains(&Point::from_i64(0, 1)) && pts.contains(&Point::from_i64(10, 3)));
        assert_eq!(cdt_with(&inst, &pts).obtuse_count(), 0);
    }

    #[test]
    fn quadratic_arrangements_are_declined() {
        // A diagonal row of interior points in a square: a full grid of rows and columns.
        let mut inst = histogram(1, 0);
        let k = 40i64;
        let mut p = vec![(0, 0), (k + 1, 0), (k + 1, k + 1), (0, k + 1)];
        p.extend((1..=k).map(|i| (i, i)));
        inst.points = p.iter().map(|&(x, y)| Point::from_i64(x, y)).collect();
        inst.boundary = vec![0, 1, 2, 3];
        assert!(rectangle_points(&inst).is_none());
    }

    #[test]
    fn other_inputs_are_declined() {
        let mut inst = histogram(4, 1);
        inst.constraints.push([0, 2]);
        assert!(rectangle_points(&inst).is_none());
        let mut inst = histogram(4, 1);
        inst.points[0] = Point::from_ratios(1, 2, 0, 1).unwrap();
        assert!(rectangle_points(&inst).is_none());
    }
}
