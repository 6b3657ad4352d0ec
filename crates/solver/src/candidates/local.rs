//! Owns the candidates that fix one obtuse triangle, in two efforts:
//! [`for_construction`] (Phase A: many kinds, exact circumcentre fallback, threat-driven
//! fallbacks) and [`for_repair`] (Phase B repairs: the same kinds with cheap snaps, each
//! dropped in floating point unless it lies in every circumdisk a useful point must meet).
//! They differ in detail because each was tuned with its own phase; unifying them changes
//! the search, so it is left to a measured change.

use nonobtuse_cdt::{Cdt, TriId, VertexId};
use nonobtuse_exact::Point;

use super::center::{center_candidates, polygon_center_candidates};
use super::hole::boundary_cycle;
use super::segment::{seg_candidates, segment_candidates};
use crate::geom::{MAX_CANDIDATE_BITS, circumcenter, foot_inside};
use crate::ortho::grid_candidate;
use crate::screen::{Disk, circumcentre_f64, foot_f, in_all_f, tri_disk};
use crate::snap::{fast_inner_point, fast_snap, inner_point, snap};

/// The constructor's candidates for fixing triangle `t`, in order of preference. `threat`
/// counts earlier attempts at `t`'s obtuse vertex: from 10 on only the circumcentre, foot,
/// midpoint and centroid are proposed, from 20 on only the centroid (fallbacks that always
/// make progress). `axis`: add the grid point of axis-parallel inputs.
pub(crate) fn for_construction(cdt: &Cdt, t: TriId, threat: u32, axis: bool) -> Vec<Point> {
    let Some(k) = cdt.obtuse_corner(t) else {
        return Vec::new();
    };
    let tri = cdt.triangle(t);
    let ku = k as usize;
    let q = cdt.point(tri[ku]);
    let a = cdt.point(tri[(ku + 1) % 3]);
    let b = cdt.point(tri[(ku + 2) % 3]);
    let mut out: Vec<Point> = Vec::new();
    let centroid = inner_point(q, a, b);
    if threat >= 20 {
        out.push(centroid);
        return out;
    }
    let cc = {
        // A simple point near the float circumcentre, else the exact one.
        let qf = q.to_f64();
        circumcentre_f64(qf, a.to_f64(), b.to_f64())
            .and_then(|((cx, cy), _)| {
                let r = ((cx - qf.0).powi(2) + (cy - qf.1).powi(2)).sqrt();
                snap(cx, cy, r / 64.0)
            })
            .or_else(|| circumcenter(q, a, b))
    };
    if threat >= 10 {
        if let Some(c) = cc
            && c.bit_size() <= MAX_CANDIDATE_BITS
        {
            out.push(c);
        }
        if let Some(f) = foot_inside(q, a, b) {
            out.push(f);
        }
        out.push(Point::midpoint(a, b));
        out.push(centroid);
        return out;
    }
    // 1. Altitude foot of the obtuse vertex on its long edge.
    if let Some(f) = foot_inside(q, a, b) {
        out.push(f);
    }
    // 2. Points on the long edge when it is a constrained segment.
    if cdt.is_constrained(t, k) {
        let mut chain = side_chain(cdt, t, k);
        if let Some(n) = cdt.neighbor(t, k)
            && cdt.in_region(n)
            && let Some(j) = (0..3u8).find(|&j| cdt.neighbor(n, j) == Some(t))
        {
            chain.extend(side_chain(cdt, n, j));
        }
        out.extend(segment_candidates(a, b, &chain));
    } else {
        // 3. Polygon centres of T with its neighbour(s).
        let tc = tri_cycle(cdt, t, k);
        let mut used = vec![t];
        // tri_cycle starts at q: edge 1 (a -> b) is the long edge.
        let quad = expand(cdt, &tc, &mut used, &|i| i == 1);
        let hex = expand(cdt, &quad, &mut used, &|_| true);
        for poly in [&quad, &hex] {
            let pts = cycle_points(cdt, poly);
            for (v, x) in polygon_center_candidates(&pts, 4) {
                if v <= 1 {
                    out.push(x);
                }
            }
        }
    }
    // 4. Other constrained edges of T: feet of the opposite vertex.
    for e in 0..3u8 {
        if e != k && cdt.is_constrained(t, e) {
            let p = cdt.point(tri[e as usize]);
            let u = cdt.point(tri[(e as usize + 1) % 3]);
            let w = cdt.point(tri[(e as usize + 2) % 3]);
            if let Some(f) = foot_inside(p, u, w) {
                out.push(f);
            }
        }
    }
    // 5. Grid point on axis-parallel inputs.
    if axis && let Some(g) = grid_candidate(cdt, t, k) {
        out.push(g);
    }
    // 6. Circumcentre, midpoint of the long edge, centroid.
    if let Some(c) = cc
        && c.bit_size() <= MAX_CANDIDATE_BITS
    {
        out.push(c);
    }
    out.push(Point::midpoint(a, b));
    out.push(centroid);
    out
}

/// The CCW cycle of triangle `t` starting at corner `k`, with the owner (triangle, edge
/// index) of each cycle edge `cycle[i] -> cycle[i + 1]`.
fn tri_cycle(cdt: &Cdt, t: TriId, k: u8) -> Vec<(VertexId, Option<(TriId, u8)>)> {
    let tri = cdt.triangle(t);
    let k = k as usize;
    (0..3)
        .map(|j| (tri[(k + j) % 3], Some((t, ((k + j + 2) % 3) as u8))))
        .collect()
}

/// Grows a CCW cycle across its unconstrained edges (those selected by `pick`) by the
/// triangle on the other side, keeping the cycle simple.
fn expand(
    cdt: &Cdt,
    cycle: &[(VertexId, Option<(TriId, u8)>)],
    used: &mut Vec<TriId>,
    pick: &dyn Fn(usize) -> bool,
) -> Vec<(VertexId, Option<(TriId, u8)>)> {
    let mut next: Vec<(VertexId, Option<(TriId, u8)>)> = Vec::new();
    let m = cycle.len();
    for (i, &(v, e)) in cycle.iter().enumerate() {
        next.push((v, e));
        if !pick(i) {
            continue;
        }
        let Some((owner, ei)) = e else {
            continue;
        };
        if cdt.is_constrained(owner, ei) {
            continue;
        }
        let Some(n) = cdt.neighbor(owner, ei) else {
            continue;
        };
        if !cdt.in_region(n) || used.contains(&n) {
            continue;
        }
        let w = cycle[(i + 1) % m].0;
        let nt = cdt.triangle(n);
        let Some(r) = nt.iter().copied().find(|&x| x != v && x != w) else {
            continue;
        };
        if cycle.iter().any(|c| c.0 == r) || next.iter().any(|c| c.0 == r) {
            continue;
        }
        let idx = |x: VertexId| (0..3).find(|&j| nt[j] == x).map(|j| j as u8);
        let (Some(iv), Some(iw)) = (idx(v), idx(w)) else {
            continue;
        };
        used.push(n);
        // edge v -> r is opposite w; edge r -> w is opposite v.
        let last = next.len() - 1;
        next[last].1 = Some((n, iw));
        next.push((r, Some((n, iv))));
    }
    next
}

fn cycle_points(cdt: &Cdt, cycle: &[(VertexId, Option<(TriId, u8)>)]) -> Vec<Point> {
    cycle.iter().map(|c| cdt.point(c.0).clone()).collect()
}

/// Chain edges (p, q) bounding the one-ring of segment edge `i` of triangle `t`.
fn side_chain(cdt: &Cdt, t: TriId, i: u8) -> Vec<(Point, Point)> {
    let tri = cdt.triangle(t);
    let i = i as usize;
    let apex = tri[i];
    let u = tri[(i + 1) % 3];
    let w = tri[(i + 2) % 3];
    let mut out = Vec::new();
    // edges w -> apex (opposite u) and apex -> u (opposite w)
    for (p, q, e) in [(w, apex, (i + 1) % 3), (apex, u, (i + 2) % 3)] {
        let e = e as u8;
        let mut expanded = false;
        if !cdt.is_constrained(t, e)
            && let Some(n) = cdt.neighbor(t, e)
            && cdt.in_region(n)
        {
            let nt = cdt.triangle(n);
            if let Some(r) = nt.iter().copied().find(|&x| x != p && x != q) {
                out.push((cdt.point(p).clone(), cdt.point(r).clone()));
                out.push((cdt.point(r).clone(), cdt.point(q).clone()));
                expanded = true;
            }
        }
        if !expanded {
            out.push((cdt.point(p).clone(), cdt.point(q).clone()));
        }
    }
    out
}

/// Candidates for fixing one obtuse triangle `t`: the altitude foot of the obtuse vertex,
/// points on the long edge when it is constrained, polygon centres of `t` with its
/// neighbours, feet on other constrained edges, the circumcentre and the midpoint.
///
/// A point outside `t`'s circumdisk leaves `t` as it is, and only points in every disk of
/// `need` can help the caller: others are dropped in floating point before they are built
/// exactly (the exact construction dominates the cost of a failed move).
pub(crate) fn for_repair(cdt: &Cdt, t: TriId, need: &[Disk]) -> Vec<Point> {
    let mut out = Vec::new();
    let Some(k) = cdt.obtuse_corner(t) else {
        return out;
    };
    let own = tri_disk(cdt, t);
    let mut disks: Vec<Disk> = need.to_vec();
    disks.extend(own);
    let ok = |x: (f64, f64)| in_all_f(x, &disks);
    let tri = cdt.triangle(t);
    let ku = k as usize;
    let q = cdt.point(tri[ku]);
    let a = cdt.point(tri[(ku + 1) % 3]);
    let b = cdt.point(tri[(ku + 2) % 3]);
    let (qf, af, bf) = (q.to_f64(), a.to_f64(), b.to_f64());
    if ok(foot_f(qf, af, bf))
        && let Some(f) = foot_inside(q, a, b)
    {
        out.push(f);
    }
    let across = cdt.neighbor(t, k).filter(|&n| cdt.in_region(n));
    if cdt.is_constrained(t, k) {
        {
            let mut chain = vec![(b.clone(), q.clone()), (q.clone(), a.clone())];
            if let Some(n) = across
                && let Some(j) = (0..3u8).find(|&j| cdt.neighbor(n, j) == Some(t))
            {
                let nt = cdt.triangle(n);
                let ju = j as usize;
                let (r, u, w) = (
                    cdt.point(nt[ju]),
                    cdt.point(nt[(ju + 1) % 3]),
                    cdt.point(nt[(ju + 2) % 3]),
                );
                chain.push((w.clone(), r.clone()));
                chain.push((r.clone(), u.clone()));
            }
            out.extend(seg_candidates(a, b, &chain, &disks));
        }
    } else if let Some(n) = across {
        let mut quad = vec![t, n];
        quad.sort_unstable();
        let mut hex = quad.clone();
        for tt in [t, n] {
            for i in 0..3u8 {
                if !cdt.is_constrained(tt, i)
                    && let Some(m) = cdt.neighbor(tt, i)
                    && cdt.in_region(m)
                    && !hex.contains(&m)
                {
                    hex.push(m);
                }
            }
        }
        hex.sort_unstable();
        for set in [&quad, &hex] {
            if let Some(cyc) = boundary_cycle(cdt, set) {
                let poly: Vec<Point> = cyc.iter().map(|&v| cdt.point(v).clone()).collect();
                let cands = center_candidates(&poly, 6, &disks);
                let clean = cands.first().is_some_and(|c| c.0 == 0);
                for (v, x) in cands {
                    if v <= 1 {
                        out.push(x);
                    }
                }
                if clean {
                    // The quad already has an exact fan centre: skip the larger polygon.
                    break;
                }
            }
        }
    }
    for e in 0..3u8 {
        if e != k && cdt.is_constrained(t, e) {
            let eu = e as usize;
            let (p0, p1, p2) = (
                cdt.point(tri[eu]),
                cdt.point(tri[(eu + 1) % 3]),
                cdt.point(tri[(eu + 2) % 3]),
            );
            if ok(foot_f(p0.to_f64(), p1.to_f64(), p2.to_f64()))
                && let Some(f) = foot_inside(p0, p1, p2)
            {
                out.push(f);
            }
        }
    }
    // A simple point near the circumcentre (the exact centre costs more than it helps).
    if let Some((cf, r2)) = own
        && ok(cf)
        && let Some(s) = fast_snap(cf.0, cf.1, r2.sqrt() / 64.0)
    {
        out.push(s);
    }
    if ok(((af.0 + bf.0) / 2.0, (af.1 + bf.1) / 2.0)) {
        out.push(Point::midpoint(a, b));
    }
    if ok(((qf.0 + af.0 + bf.0) / 3.0, (qf.1 + af.1 + bf.1) / 3.0)) {
        out.push(fast_inner_point(q, a, b));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_candidates_lie_in_the_circumdisk() {
        // An obtuse triangle (obtuse at (5, 1)) inside a square region.
        let pts = vec![
            Point::from_i64(0, 0),
            Point::from_i64(10, 0),
            Point::from_i64(10, 10),
            Point::from_i64(0, 10),
            Point::from_i64(5, 1),
        ];
        let cdt = Cdt::new(pts, &[0, 1, 2, 3], &[]).unwrap();
        let obt = cdt.obtuse_triangles();
        assert!(!obt.is_empty());
        for t in obt {
            let ((cx, cy), r2) = tri_disk(&cdt, t).unwrap();
            let c = for_repair(&cdt, t, &[]);
            assert!(!c.is_empty());
            for x in c {
                let (fx, fy) = x.to_f64();
                assert!(
                    (fx - cx).powi(2) + (fy - cy).powi(2) <= r2 * (1.0 + 1e-6),
                    "{x}"
                );
            }
        }
    }
}
