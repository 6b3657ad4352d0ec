//! Owns the coordinate polish (Phase C): moving Steiner points to simpler rationals (fewer
//! bits) while the state stays non-obtuse with the same number of points.

use nonobtuse_cdt::{Cdt, Location, VertexId};
use nonobtuse_exact::{BigRational, Point, SegmentPosition, on_segment};
use num_traits::{One, Signed};

use crate::moves::insert_hint;
use crate::snap::fast_snap;

/// If `v` lies inside a boundary/constraint segment: that segment's endpoints and the
/// nearest vertices on it on either side.
fn segment_of(cdt: &Cdt, v: VertexId) -> Option<([VertexId; 2], [VertexId; 2])> {
    let mut ends: Vec<VertexId> = Vec::new();
    let mut whole: Option<[VertexId; 2]> = None;
    for t in cdt.vertex_triangles(v) {
        let tri = cdt.triangle(t);
        let k = (0..3).find(|&j| tri[j] == v)?;
        // The two edges at v: opposite (k+1) and (k+2).
        for e in [(k + 1) % 3, (k + 2) % 3] {
            if cdt.is_constrained(t, e as u8) {
                let other = tri[3 - k - e];
                if !ends.contains(&other) {
                    ends.push(other);
                }
                if whole.is_none() {
                    whole = cdt.segment_endpoints(t, e as u8);
                }
            }
        }
    }
    if ends.len() != 2 {
        return None;
    }
    Some((whole?, [ends[0], ends[1]]))
}

/// Simpler positions for Steiner point `v`, simplest first.
fn simpler_positions(cdt: &Cdt, v: VertexId) -> Vec<Point> {
    let p = cdt.point(v);
    let mut out: Vec<Point> = Vec::new();
    if let Some(([a, b], [u, w])) = segment_of(cdt, v) {
        let (pa, pb) = (cdt.point(a), cdt.point(b));
        let (Some(t0), Some(tu), Some(tw)) = (
            Point::projection_parameter(p, pa, pb),
            Point::projection_parameter(cdt.point(u), pa, pb),
            Point::projection_parameter(cdt.point(w), pa, pb),
        ) else {
            return out;
        };
        let (lo, hi) = if tu < tw { (tu, tw) } else { (tw, tu) };
        if let Some(x) = crate::geom::simplest_on_segment(pa, pb, &lo, &hi) {
            out.push(x);
        }
        // Narrowing windows around the current parameter.
        let span = &hi - &lo;
        let mut frac = BigRational::new(1.into(), 4.into());
        for _ in 0..12 {
            let half = &span * &frac;
            let l = (&t0 - &half).max(lo.clone());
            let h = (&t0 + &half).min(hi.clone());
            if let Some(t) = nonobtuse_exact::simplest_between(&l, &h)
                && t.is_positive()
                && t < BigRational::one()
            {
                let x = Point::lerp(pa, pb, &t);
                if on_segment(&x, pa, pb) == SegmentPosition::Interior {
                    out.push(x);
                }
            }
            frac /= BigRational::from_integer(8.into());
        }
    } else {
        let (x, y) = p.to_f64();
        let scale = cdt
            .vertex_neighbors(v)
            .into_iter()
            .map(|u| Point::distance2_f64(p, cdt.point(u)).sqrt())
            .fold(f64::INFINITY, f64::min);
        if !scale.is_finite() || scale <= 0.0 {
            return out;
        }
        let mut r = scale / 4.0;
        for _ in 0..14 {
            if let Some(s) = fast_snap(x, y, r) {
                out.push(s);
            }
            r /= 4.0;
        }
    }
    let size = p.bit_size();
    out.retain(|x| x.bit_size() < size && x != p);
    out.sort_by(|a, b| a.bit_size().cmp(&b.bit_size()).then(a.cmp(b)));
    out.dedup();
    out
}

/// Coordinate polish: moves each Steiner point to a simpler rational (fewer bits) that
/// keeps the state non-obtuse with the same number of points; a point on a segment stays on
/// that segment. Does nothing if the state has obtuse triangles. Returns the number of
/// points simplified.
pub fn polish(cdt: &mut Cdt) -> usize {
    if cdt.obtuse_count() != 0 {
        return 0;
    }
    let mut moved = 0;
    let mut order: Vec<(VertexId, Point)> = cdt
        .steiner_vertices()
        .into_iter()
        .map(|v| (v, cdt.point(v).clone()))
        .collect();
    // Largest first: they gain most.
    order.sort_by(|a, b| b.1.bit_size().cmp(&a.1.bit_size()).then(a.0.cmp(&b.0)));
    for (v, p0) in order {
        // The id may have been reused by an earlier move; find the point again.
        let v = if cdt.is_vertex(v) && *cdt.point(v) == p0 {
            v
        } else {
            match cdt.locate(&p0) {
                Location::Vertex(u) if cdt.is_steiner(u) => u,
                _ => continue,
            }
        };
        if cdt.point(v).is_integral() && cdt.point(v).bit_size() <= 24 {
            continue;
        }
        let cands = simpler_positions(cdt, v);
        let count = cdt.steiner_count();
        let hint = cdt.vertex_triangle(v);
        for x in cands {
            let cp = cdt.checkpoint();
            if cdt.remove(v).is_ok()
                && insert_hint(cdt, x, hint.filter(|&t| cdt.is_triangle(t)))
                && cdt.obtuse_count() == 0
                && cdt.steiner_count() == count
            {
                cdt.commit(cp);
                moved += 1;
                break;
            }
            cdt.rollback(cp);
        }
    }
    moved
}
