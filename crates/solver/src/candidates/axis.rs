//! Owns the axis projections: the points `(u.x, v.y)` for pairs of nearby vertices `u`, `v`
//! (the corners of their axis-parallel bounding box). Such a point sees `u` straight above or
//! below and `v` straight left or right, so the angle `u p v` is exactly 90°, and it shares a
//! coordinate with each: where input points line up on axis-parallel lines (most challenge
//! point sets), it continues those lines, so the neighbourhood becomes rectangles that split
//! into right triangles (the Hanan grid of the neighbourhood). The other generators place
//! points from the polygon-centre and foot conditions of one hole or triangle and never
//! propose these (a fan centre is snapped to the simplest nearby rational, not to another
//! vertex's coordinate). Proposals only: the caller inserts each and reads the exact result.

use nonobtuse_cdt::{Cdt, TriId, VertexId};
use nonobtuse_exact::Point;

use crate::screen::{Disk, in_all_f};

/// Axis projections `(u.x, v.y)` over ordered pairs of distinct `verts` where `u` lies on a
/// vertical line of points or `v` on a horizontal one (a Delaunay neighbour with the same x,
/// resp. y), each in every disk
/// of `need` and strictly inside at least one disk of `any` (a point outside every circumdisk
/// of the triangles it should destroy leaves them as they are; empty `any`: no such filter).
/// Pairs sharing a coordinate are skipped (the projection would be `u` or `v`). The screens
/// are in floating point with the slack of [`in_all_f`] (they only drop proposals); the
/// result is ranked by how many disks of `any` contain it (more first), then by the pair
/// order, and holds at most `max` exact points, without duplicates and none of them one of
/// `verts`.
pub(crate) fn axis_candidates(
    cdt: &Cdt,
    verts: &[VertexId],
    need: &[Disk],
    any: &[Disk],
    max: usize,
) -> Vec<Point> {
    let mut vs = verts.to_vec();
    vs.sort_unstable();
    vs.dedup();
    let fs: Vec<(f64, f64)> = vs.iter().map(|&v| cdt.point(v).to_f64()).collect();
    let lines: Vec<[bool; 2]> = vs.iter().map(|&v| axis_lines(cdt, v)).collect();
    let mut scored: Vec<(usize, usize, usize)> = Vec::new();
    for (i, &(ux, _)) in fs.iter().enumerate() {
        for (j, &(_, vy)) in fs.iter().enumerate() {
            // Only projections that continue a line of points: u on a vertical one or v on
            // a horizontal one (elsewhere a right angle is as easy to get from a foot).
            if i == j || !(lines[i][0] || lines[j][1]) {
                continue;
            }
            let p = (ux, vy);
            if !in_all_f(p, need) {
                continue;
            }
            let hits = any
                .iter()
                .filter(|&&(c, r2)| (p.0 - c.0).powi(2) + (p.1 - c.1).powi(2) < r2 * (1.0 + 1e-6))
                .count();
            if any.is_empty() || hits > 0 {
                scored.push((hits, i, j));
            }
        }
    }
    scored.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut out: Vec<Point> = Vec::new();
    for (_, i, j) in scored {
        if out.len() >= max {
            break;
        }
        let (u, v) = (cdt.point(vs[i]), cdt.point(vs[j]));
        // Exact: a shared coordinate makes the projection one of the two vertices.
        if u.x() == v.x() || u.y() == v.y() {
            continue;
        }
        let p = Point::new(u.x().clone(), v.y().clone());
        // A corner of the box may be a third vertex of the set (one more failed insertion).
        if !out.contains(&p) && vs.iter().all(|&w| cdt.point(w) != &p) {
            out.push(p);
        }
    }
    out
}

/// Whether `v` has a neighbour straight above or below it (`[0]`: a vertical line of
/// points through `v`) and one straight left or right of it (`[1]`).
fn axis_lines(cdt: &Cdt, v: VertexId) -> [bool; 2] {
    let p = cdt.point(v);
    let pf = p.to_f64();
    let mut out = [false; 2];
    for u in cdt.vertex_neighbors(v) {
        let q = cdt.point(u);
        let qf = q.to_f64();
        // Equal rationals have equal float images: the float test only filters.
        if !out[0] && qf.0 == pf.0 && q.x() == p.x() {
            out[0] = true;
        }
        if !out[1] && qf.1 == pf.1 && q.y() == p.y() {
            out[1] = true;
        }
    }
    out
}

/// The vertices of triangle `t` and the far vertices of its in-region neighbours across
/// unconstrained edges: the pairs [`axis_candidates`] draws from for one obtuse triangle.
pub(crate) fn triangle_neighbourhood(cdt: &Cdt, t: TriId) -> Vec<VertexId> {
    let tri = cdt.triangle(t);
    let mut out = tri.to_vec();
    for i in 0..3u8 {
        if cdt.is_constrained(t, i) {
            continue;
        }
        if let Some(n) = cdt.neighbor(t, i)
            && cdt.in_region(n)
        {
            out.extend(cdt.triangle(n).iter().copied().filter(|v| !tri.contains(v)));
        }
    }
    out
}

/// The vertices of a set of triangles (a hole), ascending, without duplicates.
pub(crate) fn hole_vertices(cdt: &Cdt, hole: &[TriId]) -> Vec<VertexId> {
    let mut out: Vec<VertexId> = hole.iter().flat_map(|&t| cdt.triangle(t)).collect();
    out.sort_unstable();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::screen::obtuse_disks;
    use nonobtuse_exact::{AngleClass, angle_at};

    /// Two parallel columns of points at staggered heights (the pattern of many challenge
    /// point sets), with one obtuse triangle between them.
    fn columns() -> Cdt {
        let pts = vec![
            Point::from_i64(0, 0),
            Point::from_i64(20, 0),
            Point::from_i64(20, 20),
            Point::from_i64(0, 20),
            Point::from_i64(9, 7),
            Point::from_i64(11, 9),
            Point::from_i64(9, 12),
        ];
        Cdt::new(pts, &[0, 1, 2, 3], &[]).unwrap()
    }

    #[test]
    fn projections_make_exact_right_angles_and_share_coordinates() {
        let cdt = columns();
        let verts: Vec<VertexId> = (0..cdt.max_vertex_id() as VertexId)
            .filter(|&v| cdt.is_vertex(v))
            .collect();
        let cands = axis_candidates(&cdt, &verts, &[], &[], usize::MAX);
        assert!(!cands.is_empty());
        for p in &cands {
            // Some ordered pair (u, v) has p = (u.x, v.y), with the exact right angle at p.
            let found = verts.iter().any(|&u| {
                verts.iter().any(|&v| {
                    let (pu, pv) = (cdt.point(u), cdt.point(v));
                    u != v
                        && p.x() == pu.x()
                        && p.y() == pv.y()
                        && angle_at(pu, p, pv) == AngleClass::Right
                })
            });
            assert!(found, "{p}");
            // Never an existing vertex.
            assert!(verts.iter().all(|&v| cdt.point(v) != p), "{p}");
        }
        let mut sorted = cands.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), cands.len(), "no duplicates");
    }

    #[test]
    fn projections_respect_the_disk_screens() {
        let cdt = columns();
        let disks = obtuse_disks(&cdt);
        assert!(!disks.is_empty());
        let verts: Vec<VertexId> = (0..cdt.max_vertex_id() as VertexId)
            .filter(|&v| cdt.is_vertex(v))
            .collect();
        let all = axis_candidates(&cdt, &verts, &[], &[], usize::MAX);
        let any = axis_candidates(&cdt, &verts, &[], &disks, usize::MAX);
        let need = axis_candidates(&cdt, &verts, &disks, &[], usize::MAX);
        assert!(any.len() <= all.len() && need.len() <= any.len());
        for p in &any {
            let f = p.to_f64();
            assert!(
                disks
                    .iter()
                    .any(|&(c, r2)| (f.0 - c.0).powi(2) + (f.1 - c.1).powi(2) < r2 * 1.000001)
            );
        }
        assert!(axis_candidates(&cdt, &verts, &[], &disks, 2).len() <= 2);
    }

    #[test]
    fn no_projections_without_axis_parallel_lines() {
        // No two vertices share a coordinate: nothing continues a line.
        let pts = vec![
            Point::from_i64(0, 0),
            Point::from_i64(20, 1),
            Point::from_i64(7, 19),
            Point::from_i64(9, 7),
        ];
        let cdt = Cdt::new(pts, &[0, 1, 2], &[]).unwrap();
        let verts: Vec<VertexId> = (0..4).collect();
        assert!(axis_candidates(&cdt, &verts, &[], &[], usize::MAX).is_empty());
    }

    #[test]
    fn inserting_a_projection_keeps_the_triangulation_valid() {
        let base = columns();
        let t = base.obtuse_triangles()[0];
        let verts = triangle_neighbourhood(&base, t);
        assert!(verts.len() > 3);
        let disks = vec![crate::screen::tri_disk(&base, t).unwrap()];
        for p in axis_candidates(&base, &verts, &[], &disks, usize::MAX) {
            let mut cdt = columns();
            let before = cdt.steiner_count();
            let cp = cdt.checkpoint();
            if cdt.insert(p.clone()).is_ok() {
                assert_eq!(cdt.steiner_count(), before + 1);
                cdt.check_invariants().unwrap();
            }
            cdt.rollback(cp);
            assert_eq!(cdt.steiner_count(), before);
            cdt.check_invariants().unwrap();
        }
    }
}
