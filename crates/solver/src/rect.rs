//! Owns the rectangle construction for orthogonal polygons: a non-obtuse triangulation that
//! cannot stall. Horizontal cuts from every reflex vertex (and interior point) split the
//! polygon into rectangles; a vertical chord through every cut endpoint and vertex removes
//! the T-junctions, so each cell of the arrangement is a rectangle whose only vertices are
//! its corners. Its four corners are cocircular and every other vertex lies outside their
//! circle, so the CDT splits each cell by a diagonal into two right triangles. All points
//! are intersections of input coordinates: integers, never long rationals.

use std::collections::BTreeSet;

use nonobtuse_exact::Point;
use nonobtuse_model::Instance;

/// Coordinates up to this magnitude (the point-in-polygon test doubles them).
const MAX_COORD: i64 = 1 << 60;

/// A horizontal segment `y, x0 <= x1` or a vertical one `x, y0 <= y1`.
type Seg = (i64, i64, i64);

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
    let inside_h = |x2: i64, y2: i64| -> bool {
        hor.iter()
            .filter(|&&(hy, x0, x1)| 2 * hy > y2 && 2 * x0 < x2 && x2 < 2 * x1)
            .count()
            % 2
            == 1
    };
    // Horizontal cuts: from a point, along a direction where the region lies on both sides,
    // to the nearest vertical edge.
    let mut segs: Vec<Seg> = hor.clone();
    for &(x, y) in &pts {
        for dx in [-1i64, 1] {
            if !(inside(2 * x + dx, 2 * y + 1) && inside(2 * x + dx, 2 * y - 1)) {
                continue;
            }
            let hit = ver
                .iter()
                .filter(|&&(vx, y0, y1)| (vx - x) * dx > 0 && y0 <= y && y <= y1)
                .map(|&(vx, _, _)| vx)
                .min_by_key(|&vx| (vx - x).abs())?;
            segs.push((y, x.min(hit), x.max(hit)));
        }
    }
    // Vertical chords through every segment endpoint, to the nearest horizontal edge.
    let mut ends: BTreeSet<(i64, i64)> = BTreeSet::new();
    for &(y, x0, x1) in &segs {
        ends.insert((x0, y));
        ends.insert((x1, y));
    }
    let mut chords: BTreeSet<Seg> = BTreeSet::new();
    for &(x, y) in &ends {
        for dy in [-1i64, 1] {
            if !(inside_h(2 * x + 1, 2 * y + dy) && inside_h(2 * x - 1, 2 * y + dy)) {
                continue;
            }
            let hit = hor
                .iter()
                .filter(|&&(hy, x0, x1)| (hy - y) * dy > 0 && x0 <= x && x <= x1)
                .map(|&(hy, _, _)| hy)
                .min_by_key(|&hy| (hy - y).abs())?;
            chords.insert((x, y.min(hit), y.max(hit)));
        }
    }
    // Every crossing of a chord with a horizontal segment is a vertex of the arrangement.
    segs.sort_unstable();
    let mut out: BTreeSet<(i64, i64)> = ends;
    for &(x, y0, y1) in &chords {
        let from = segs.partition_point(|s| s.0 < y0);
        for &(y, x0, x1) in segs[from..].iter().take_while(|s| s.0 <= y1) {
            if x0 <= x && x <= x1 {
                out.insert((x, y));
            }
        }
    }
    let input: BTreeSet<(i64, i64)> = pts.iter().copied().collect();
    Some(
        out.into_iter()
            .filter(|p| !input.contains(p))
            .map(|(x, y)| Point::from_i64(x, y))
            .collect(),
    )
}
