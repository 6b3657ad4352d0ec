//! Owns the candidates that fix one obtuse triangle: one generator, [`candidates`], for both
//! phases. It proposes the altitude foot of the obtuse vertex, points on the long edge when
//! it is a constrained segment, fan centres of the triangle with its neighbours, feet on the
//! other constrained edges, a grid point on axis-parallel inputs, axis projections of its
//! neighbourhood (when the effort asks for them), the circumcentre, the
//! midpoint of the long edge and the centroid, in that order. A [`LocalEffort`] (the values
//! per phase are written once in [`crate::strategy`]) says how each kind is built and
//! screened; the two phases' values differ because each was tuned with its own phase, and
//! unifying them would change the search, so that is left to a measured change.

use nonobtuse_cdt::{Cdt, TriId, VertexId};
use nonobtuse_exact::Point;

use super::axis;
use super::center::{CentreEffort, center_candidates};
use super::hole::boundary_cycle;
use super::segment::{SegmentEffort, segment_candidates};
use crate::geom::{MAX_CANDIDATE_BITS, circumcenter, foot_inside};
use crate::ortho::grid_candidate;
use crate::screen::{Disk, circumcentre_f64, foot_f, in_all_f, tri_disk};
use crate::snap::{inner_point, snap};

/// How [`candidates`] builds and screens each kind of proposal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LocalEffort {
    /// Also drop proposals outside the triangle's own float circumdisk (a point there leaves
    /// the triangle as it is) before they are built exactly; the caller's `need` disks are
    /// always applied.
    pub own_disk: bool,
    /// The chain seen from a constrained long edge reaches one triangle further across each
    /// unconstrained side (the segment edge's one-ring) instead of stopping at the sides of
    /// the triangle and of its neighbour.
    pub ring_chains: bool,
    /// Which polygons around the triangle get fan centres.
    pub polygons: Polygons,
    /// The fan-centre generator's effort on each polygon.
    pub centres: CentreEffort,
    /// The segment generator's effort on a constrained long edge.
    pub segment: SegmentEffort,
    /// The circumcentre candidate is snapped near the float circumcentre computed from the
    /// obtuse vertex, falling back to the exact circumcentre, and capped at
    /// [`MAX_CANDIDATE_BITS`]; otherwise it is only snapped near the float circumdisk's centre
    /// (the exact centre costs more than it helps in repairs).
    pub exact_circumcentre: bool,
    /// Propose the grid point when the input is axis-parallel.
    pub grid: bool,
    /// At most this many axis projections `(u.x, v.y)` over the triangle and its
    /// neighbours' far vertices, inside its own circumdisk ([`super::axis`]); 0: none.
    pub axis_pairs: usize,
}

/// The polygons around an obtuse triangle `t` whose fan centres are proposed (when its long
/// edge is not constrained). Only centres with at most one fan violation are kept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Polygons {
    /// Grown from `t`'s cycle (starting at the obtuse vertex): across the long edge (the
    /// quad), then across every unconstrained edge of the quad whose far vertex keeps the
    /// cycle simple (the hex); both are used.
    Grown,
    /// The boundary cycles of `{t, n}` (`n` across the long edge, in the region) and of the
    /// two with all their unconstrained in-region neighbours; the larger is skipped when the
    /// quad has an exact fan centre. Nothing without `n`.
    NeighbourSets,
}

/// The candidates for fixing obtuse triangle `t`, in order of preference (see the module
/// header), built and screened as `effort` says. Only points in every disk of `need` can help
/// the caller: others are dropped in floating point before they are built exactly (the
/// exact construction dominates the cost of a failed move). `threat` counts earlier attempts
/// at `t`'s obtuse vertex: from 10 on only the circumcentre, foot, midpoint and centroid are
/// proposed, from 20 on only the centroid (fallbacks that always make progress). `axis`: the
/// input is axis-parallel.
pub(crate) fn candidates(
    cdt: &Cdt,
    t: TriId,
    need: &[Disk],
    threat: u32,
    axis: bool,
    effort: &LocalEffort,
) -> Vec<Point> {
    let mut out = Vec::new();
    let Some(k) = cdt.obtuse_corner(t) else {
        return out;
    };
    let own = tri_disk(cdt, t);
    let mut disks: Vec<Disk> = need.to_vec();
    if effort.own_disk {
        disks.extend(own);
    }
    let ok = |x: (f64, f64)| in_all_f(x, &disks);
    let tri = cdt.triangle(t);
    let ku = k as usize;
    let q = cdt.point(tri[ku]);
    let a = cdt.point(tri[(ku + 1) % 3]);
    let b = cdt.point(tri[(ku + 2) % 3]);
    let (qf, af, bf) = (q.to_f64(), a.to_f64(), b.to_f64());
    let centroid =
        ok(((qf.0 + af.0 + bf.0) / 3.0, (qf.1 + af.1 + bf.1) / 3.0)).then(|| inner_point(q, a, b));
    if threat >= 20 {
        out.extend(centroid);
        return out;
    }
    let circumcentre = || -> Option<Point> {
        if effort.exact_circumcentre {
            // A simple point near the float circumcentre, else the exact one.
            circumcentre_f64(qf, af, bf)
                .and_then(|((cx, cy), _)| {
                    let r = ((cx - qf.0).powi(2) + (cy - qf.1).powi(2)).sqrt();
                    snap(cx, cy, r / 64.0)
                })
                .or_else(|| circumcenter(q, a, b))
                .filter(|c| c.bit_size() <= MAX_CANDIDATE_BITS && ok(c.to_f64()))
        } else {
            let (cf, r2) = own?;
            if !ok(cf) {
                return None;
            }
            snap(cf.0, cf.1, r2.sqrt() / 64.0)
        }
    };
    let foot = || {
        if ok(foot_f(qf, af, bf)) {
            foot_inside(q, a, b)
        } else {
            None
        }
    };
    let midpoint = ok(((af.0 + bf.0) / 2.0, (af.1 + bf.1) / 2.0)).then(|| Point::midpoint(a, b));
    if threat >= 10 {
        out.extend(circumcentre());
        out.extend(foot());
        out.extend(midpoint);
        out.extend(centroid);
        return out;
    }
    // 1. Altitude foot of the obtuse vertex on its long edge.
    out.extend(foot());
    let across = cdt.neighbor(t, k).filter(|&n| cdt.in_region(n));
    if cdt.is_constrained(t, k) {
        // 2. Points on the long edge when it is a constrained segment.
        let mut chain = side_chain(cdt, t, k, effort.ring_chains);
        if let Some(n) = across
            && let Some(j) = (0..3u8).find(|&j| cdt.neighbor(n, j) == Some(t))
        {
            chain.extend(side_chain(cdt, n, j, effort.ring_chains));
        }
        out.extend(segment_candidates(a, b, &chain, &disks, &effort.segment));
    } else {
        // 3. Fan centres of polygons around t.
        let mut centres = |poly: &[Point]| {
            let cands = center_candidates(poly, &disks, &effort.centres);
            let clean = cands.first().is_some_and(|c| c.0 == 0);
            out.extend(cands.into_iter().filter(|c| c.0 <= 1).map(|c| c.1));
            clean
        };
        match effort.polygons {
            Polygons::Grown => {
                let tc = tri_cycle(cdt, t, k);
                let mut used = vec![t];
                // tri_cycle starts at q: edge 1 (a -> b) is the long edge.
                let quad = expand(cdt, &tc, &mut used, &|i| i == 1);
                let hex = expand(cdt, &quad, &mut used, &|_| true);
                for poly in [&quad, &hex] {
                    centres(&cycle_points(cdt, poly));
                }
            }
            Polygons::NeighbourSets => {
                if let Some(n) = across {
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
                            let poly: Vec<Point> =
                                cyc.iter().map(|&v| cdt.point(v).clone()).collect();
                            if centres(&poly) {
                                // The quad already has an exact fan centre.
                                break;
                            }
                        }
                    }
                }
            }
        }
    }
    // 4. Other constrained edges of t: feet of the opposite vertex.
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
    // 5. Grid point on axis-parallel inputs.
    if effort.grid
        && axis
        && let Some(g) = grid_candidate(cdt, t, k)
        && ok(g.to_f64())
    {
        out.push(g);
    }
    // 5b. Axis projections of the neighbourhood (exact right angles on its lines).
    if effort.axis_pairs > 0 {
        let verts = axis::triangle_neighbourhood(cdt, t);
        let own_disks: Vec<Disk> = own.into_iter().collect();
        out.extend(axis::axis_candidates(
            cdt,
            &verts,
            &disks,
            &own_disks,
            effort.axis_pairs,
        ));
    }
    // 6. Circumcentre, midpoint of the long edge, centroid.
    out.extend(circumcentre());
    out.extend(midpoint);
    out.extend(centroid);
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

/// Chain edges (p, q) of triangle `t` seen from its segment edge `i` (the two other sides,
/// apex last then first); with `ring`, each unconstrained side is replaced by the two far
/// sides of the in-region triangle across it (the one-ring of the segment edge).
fn side_chain(cdt: &Cdt, t: TriId, i: u8, ring: bool) -> Vec<(Point, Point)> {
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
        if ring
            && !cdt.is_constrained(t, e)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::REPAIR_CANDIDATES;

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
            let c = candidates(&cdt, t, &[], 0, false, &REPAIR_CANDIDATES);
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
