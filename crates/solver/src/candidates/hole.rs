//! Owns single-point candidates for a hole (the region triangles left after removing
//! Steiner points): the hole's parts cut by constraints, each part's boundary cycle, fan
//! centres of each part and points on its constrained edges.

use nonobtuse_cdt::{Cdt, TriId, VertexId};
use nonobtuse_exact::Point;

use super::center::center_candidates;
use super::segment::segment_candidates;
use crate::screen::Disk;
use crate::strategy::{HOLE_CENTRES, HOLE_SEGMENTS};

/// Splits a set of triangles into parts connected across unconstrained edges.
pub(crate) fn components(cdt: &Cdt, tris: &[TriId]) -> Vec<Vec<TriId>> {
    let mut sorted = tris.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let mut seen = vec![false; sorted.len()];
    let mut out = Vec::new();
    for start in 0..sorted.len() {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        let mut comp = vec![sorted[start]];
        let mut stack = vec![sorted[start]];
        while let Some(t) = stack.pop() {
            for i in 0..3u8 {
                if cdt.is_constrained(t, i) {
                    continue;
                }
                if let Some(n) = cdt.neighbor(t, i)
                    && let Ok(j) = sorted.binary_search(&n)
                    && !seen[j]
                {
                    seen[j] = true;
                    comp.push(n);
                    stack.push(n);
                }
            }
        }
        comp.sort_unstable();
        out.push(comp);
    }
    out
}

/// The boundary of a set of triangles as one CCW vertex cycle; `None` unless it is a single
/// simple cycle. Edges between two triangles of the set count as inner unless constrained.
pub(crate) fn boundary_cycle(cdt: &Cdt, comp: &[TriId]) -> Option<Vec<VertexId>> {
    let mut edges: Vec<(VertexId, VertexId)> = Vec::new();
    for &t in comp {
        for i in 0..3u8 {
            let inner = !cdt.is_constrained(t, i)
                && cdt
                    .neighbor(t, i)
                    .is_some_and(|n| comp.binary_search(&n).is_ok());
            if !inner {
                let [a, b] = cdt.edge(t, i);
                edges.push((a, b));
            }
        }
    }
    edges.sort_unstable();
    if edges.windows(2).any(|w| w[0].0 == w[1].0) {
        return None;
    }
    let first = edges.first()?.0;
    let mut cycle = vec![first];
    let mut cur = first;
    loop {
        let i = edges.binary_search_by(|e| e.0.cmp(&cur)).ok()?;
        let next = edges[i].1;
        if next == first {
            break;
        }
        if cycle.len() > edges.len() {
            return None;
        }
        cycle.push(next);
        cur = next;
    }
    (cycle.len() == edges.len()).then_some(cycle)
}

/// Single-point candidates for a hole (a set of region triangles): exact polygon centres of
/// each part cut by constraints, and simple points / feet on the constrained edges of the
/// parts (seen by the adjacent parts).
///
/// Only points in every disk of `need` can help (floating-point prefilter; empty: no filter).
pub(crate) fn hole_candidates(cdt: &Cdt, hole: &[TriId], need: &[Disk]) -> Vec<Point> {
    let mut out: Vec<Point> = Vec::new();
    if hole.is_empty() {
        return out;
    }
    let comps = components(cdt, hole);
    let cycles: Vec<Vec<VertexId>> = comps
        .iter()
        .filter_map(|c| boundary_cycle(cdt, c))
        .collect();
    for cyc in &cycles {
        if cyc.len() > 40 {
            continue;
        }
        let poly: Vec<Point> = cyc.iter().map(|&v| cdt.point(v).clone()).collect();
        let cands = center_candidates(&poly, need, &HOLE_CENTRES);
        let best = cands.first().map(|c| c.0).unwrap_or(0);
        for (v, x) in cands {
            if v == 0 || (v == best && v <= 1) {
                out.push(x);
            }
        }
    }
    // Constrained edges of the hole's parts.
    let mut cons: Vec<[VertexId; 2]> = Vec::new();
    for &t in hole {
        for i in 0..3u8 {
            if cdt.is_constrained(t, i) {
                let [a, b] = cdt.edge(t, i);
                cons.push([a.min(b), a.max(b)]);
            }
        }
    }
    cons.sort_unstable();
    cons.dedup();
    for [a, b] in cons {
        let mut chain: Vec<(Point, Point)> = Vec::new();
        for cyc in &cycles {
            let m = cyc.len();
            let has = (0..m).any(|i| {
                let (p, q) = (cyc[i], cyc[(i + 1) % m]);
                (p == a && q == b) || (p == b && q == a)
            });
            if !has {
                continue;
            }
            for i in 0..m {
                let (p, q) = (cyc[i], cyc[(i + 1) % m]);
                if (p == a && q == b) || (p == b && q == a) {
                    continue;
                }
                chain.push((cdt.point(p).clone(), cdt.point(q).clone()));
            }
        }
        if chain.is_empty() {
            continue;
        }
        out.extend(segment_candidates(
            cdt.point(a),
            cdt.point(b),
            &chain,
            need,
            &HOLE_SEGMENTS,
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::Signed;

    #[test]
    fn boundary_cycle_of_two_triangles() {
        let pts = vec![
            Point::from_i64(0, 0),
            Point::from_i64(4, 0),
            Point::from_i64(4, 4),
            Point::from_i64(0, 4),
        ];
        let cdt = Cdt::new(pts, &[0, 1, 2, 3], &[]).unwrap();
        let tris = cdt.region_triangles();
        let cyc = boundary_cycle(&cdt, &tris).unwrap();
        assert_eq!(cyc.len(), 4);
        let poly: Vec<Point> = cyc.iter().map(|&v| cdt.point(v).clone()).collect();
        assert!(nonobtuse_exact::polygon_area2(&poly).is_positive());
        let c = hole_candidates(&cdt, &tris, &[]);
        assert!(c.contains(&Point::from_i64(2, 2)));
    }
}
