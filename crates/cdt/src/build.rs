//! Initial build: spade's CDT of the integer input, imported and re-checked exactly.

use std::collections::{BTreeSet, HashMap};

use nonobtuse_exact::{Orientation, Point, SegmentPosition, on_segment, orient};
use num_traits::ToPrimitive;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::{Cdt, CdtError, NONE, Tri, nx, pv};

/// Largest magnitude accepted for the spade build (integers exact in f64).
const MAX_COORD: f64 = 9_007_199_254_740_992.0; // 2^53

fn to_f64_exact(p: &Point) -> Option<(f64, f64)> {
    if !p.is_integral() {
        return None;
    }
    let x = p.x().to_integer().to_i64()?;
    let y = p.y().to_integer().to_i64()?;
    let (fx, fy) = (x as f64, y as f64);
    if fx.abs() >= MAX_COORD || fy.abs() >= MAX_COORD {
        return None;
    }
    Some((fx, fy))
}

impl Cdt {
    /// The constrained Delaunay triangulation of the input points with all boundary and
    /// constraint segments (an input point inside a segment splits it), with the triangles
    /// inside the boundary polygon marked as the region.
    ///
    /// Needs integer coordinates below 2^53 in magnitude, distinct points, a boundary of at
    /// least three points and segments that meet only at input points.
    pub fn new(
        points: Vec<Point>,
        boundary: &[usize],
        constraints: &[[usize; 2]],
    ) -> Result<Cdt, CdtError> {
        let n = points.len();
        if boundary.len() < 3 {
            return Err(CdtError::BoundaryTooShort(boundary.len()));
        }
        let mut fpts = Vec::with_capacity(n);
        for (i, p) in points.iter().enumerate() {
            match to_f64_exact(p) {
                Some(f) => fpts.push(f),
                None => {
                    return Err(CdtError::UnsupportedCoordinates {
                        index: i,
                        point: p.to_string(),
                    });
                }
            }
        }
        {
            let mut order: Vec<usize> = (0..n).collect();
            order.sort_by(|&a, &b| points[a].cmp(&points[b]).then(a.cmp(&b)));
            for w in order.windows(2) {
                if points[w[0]] == points[w[1]] {
                    return Err(CdtError::DuplicatePoint {
                        first: w[0].min(w[1]),
                        second: w[0].max(w[1]),
                        point: points[w[0]].to_string(),
                    });
                }
            }
        }
        let check = |what: &str, i: usize| {
            if i >= n {
                Err(CdtError::IndexOutOfRange {
                    what: what.to_string(),
                    index: i,
                    count: n,
                })
            } else {
                Ok(())
            }
        };
        // Segments: (a, b, label) before splitting.
        let mut segs: Vec<(usize, usize, bool)> = Vec::new();
        for k in 0..boundary.len() {
            let (a, b) = (boundary[k], boundary[(k + 1) % boundary.len()]);
            let what = format!("boundary edge {k}");
            check(&what, a)?;
            check(&what, b)?;
            if a == b {
                return Err(CdtError::DegenerateSegment { what, index: a });
            }
            segs.push((a, b, true));
        }
        for (k, &[a, b]) in constraints.iter().enumerate() {
            let what = format!("constraint {k}");
            check(&what, a)?;
            check(&what, b)?;
            if a == b {
                return Err(CdtError::DegenerateSegment { what, index: a });
            }
            segs.push((a, b, false));
        }
        // Split at input points on segments; keep sub-segments as sorted pairs.
        let mut sub: BTreeSet<(u32, u32)> = BTreeSet::new();
        let mut sub_of: Vec<(usize, usize, usize, usize, bool)> = Vec::new(); // (lo, hi, seg a, seg b, boundary)
        for &(a, b, is_b) in &segs {
            let mut on: Vec<usize> = (0..n)
                .filter(|&w| {
                    w != a
                        && w != b
                        && on_segment(&points[w], &points[a], &points[b])
                            == SegmentPosition::Interior
                })
                .collect();
            // Lexicographic order is monotone along a line.
            on.sort_by(|&u, &w| points[u].cmp(&points[w]));
            if points[a] > points[b] {
                on.reverse();
            }
            let mut chain = vec![a];
            chain.extend(on);
            chain.push(b);
            for w in chain.windows(2) {
                let (lo, hi) = (w[0].min(w[1]) as u32, w[0].max(w[1]) as u32);
                if sub.insert((lo, hi)) {
                    sub_of.push((lo as usize, hi as usize, a, b, is_b));
                }
            }
        }
        // Spade.
        let mut sp: ConstrainedDelaunayTriangulation<Point2<f64>> =
            ConstrainedDelaunayTriangulation::new();
        let mut handles = Vec::with_capacity(n);
        let mut to_input: HashMap<usize, u32> = HashMap::with_capacity(n);
        for (i, &(x, y)) in fpts.iter().enumerate() {
            let h = sp
                .insert(Point2::new(x, y))
                .map_err(|e| CdtError::Internal(format!("spade rejected point {i}: {e:?}")))?;
            if to_input.insert(h.index(), i as u32).is_some() {
                return Err(CdtError::Internal(format!(
                    "spade merged point {i} with another point"
                )));
            }
            handles.push(h);
        }
        for &(lo, hi, a, b, _) in &sub_of {
            let (hl, hh) = (handles[lo], handles[hi]);
            if sp.exists_constraint(hl, hh) {
                continue;
            }
            if !sp.can_add_constraint(hl, hh) {
                return Err(CdtError::CrossingSegments { a, b });
            }
            let added = sp.try_add_constraint(hl, hh);
            if added.is_empty() {
                return Err(CdtError::CrossingSegments { a, b });
            }
        }
        // Import.
        let mut tv: Vec<[u32; 3]> = Vec::with_capacity(sp.num_inner_faces());
        for f in sp.inner_faces() {
            let hv = f.vertices();
            let mut v = [0u32; 3];
            for k in 0..3 {
                v[k] = *to_input
                    .get(&hv[k].fix().index())
                    .ok_or_else(|| CdtError::Internal("unknown spade vertex".into()))?;
            }
            match orient(
                &points[v[0] as usize],
                &points[v[1] as usize],
                &points[v[2] as usize],
            ) {
                Orientation::CounterClockwise => {}
                Orientation::Clockwise => v.swap(1, 2),
                Orientation::Collinear => {
                    return Err(CdtError::Internal("spade produced a flat triangle".into()));
                }
            }
            tv.push(v);
        }
        if tv.is_empty() {
            return Err(CdtError::Collinear);
        }
        let mut edge_map: HashMap<(u32, u32), (u32, usize)> = HashMap::with_capacity(3 * tv.len());
        for (t, v) in tv.iter().enumerate() {
            for i in 0..3 {
                if edge_map
                    .insert((v[nx(i)], v[pv(i)]), (t as u32, i))
                    .is_some()
                {
                    return Err(CdtError::Internal("spade produced a repeated edge".into()));
                }
            }
        }
        let mut tris: Vec<Tri> = Vec::with_capacity(tv.len());
        for v in &tv {
            let mut nb = [NONE; 3];
            let mut flags = crate::F_ALIVE;
            for i in 0..3 {
                let (a, b) = (v[nx(i)], v[pv(i)]);
                if let Some(&(u, _)) = edge_map.get(&(b, a)) {
                    nb[i] = u;
                }
                if sub.contains(&(a.min(b), a.max(b))) {
                    flags |= 1 << i;
                }
            }
            tris.push(Tri {
                v: *v,
                n: nb,
                flags,
                obtuse: crate::NO_OBTUSE,
            });
        }
        for &(lo, hi) in &sub {
            if !edge_map.contains_key(&(lo, hi)) && !edge_map.contains_key(&(hi, lo)) {
                return Err(CdtError::Internal(format!(
                    "segment piece {lo}-{hi} is missing from the triangulation"
                )));
            }
        }
        // Region: flood from hull edges that are not boundary pieces, across non-boundary edges.
        let mut boundary_piece: BTreeSet<(u32, u32)> = BTreeSet::new();
        for &(lo, hi, _, _, is_b) in &sub_of {
            if is_b {
                boundary_piece.insert((lo as u32, hi as u32));
            }
        }
        let is_bnd = |a: u32, b: u32| boundary_piece.contains(&(a.min(b), a.max(b)));
        let mut outside = vec![false; tris.len()];
        let mut queue: Vec<usize> = Vec::new();
        for (t, tri) in tris.iter().enumerate() {
            for i in 0..3 {
                if tri.n[i] == NONE && !is_bnd(tri.v[nx(i)], tri.v[pv(i)]) && !outside[t] {
                    outside[t] = true;
                    queue.push(t);
                }
            }
        }
        while let Some(t) = queue.pop() {
            let tri = tris[t];
            for i in 0..3 {
                let u = tri.n[i];
                if u != NONE && !outside[u as usize] && !is_bnd(tri.v[nx(i)], tri.v[pv(i)]) {
                    outside[u as usize] = true;
                    queue.push(u as usize);
                }
            }
        }
        let mut cdt = Cdt {
            points,
            vtri: vec![NONE; n],
            num_input: n,
            tris: Vec::with_capacity(tris.len() * 4),
            free_tris: Vec::new(),
            free_verts: Vec::new(),
            obtuse: 0,
            steiner: 0,
            hint: 0,
            journal: Vec::new(),
            depth: 0,
            stack: Vec::new(),
        };
        for (t, mut tri) in tris.into_iter().enumerate() {
            if !outside[t] {
                tri.flags |= crate::F_REGION;
            }
            tri.obtuse = cdt.obtuse_of(tri.v);
            if tri.counts() {
                cdt.obtuse += 1;
            }
            for &w in &tri.v {
                if cdt.vtri[w as usize] == NONE {
                    cdt.vtri[w as usize] = t as u32;
                }
            }
            cdt.tris.push(tri);
        }
        if !cdt.tris.iter().any(|t| t.region()) {
            return Err(CdtError::EmptyRegion);
        }
        if let Some(v) = cdt.vtri.iter().position(|&t| t == NONE) {
            return Err(CdtError::Internal(format!("point {v} is in no triangle")));
        }
        cdt.hint = cdt
            .tris
            .iter()
            .position(|t| t.region())
            .map(|t| t as u32)
            .unwrap_or(0);
        // Exact re-check: flip whatever spade's float ties left (cocircular rule).
        let mut stack: Vec<(u32, u8)> = Vec::with_capacity(cdt.tris.len() * 3);
        for t in 0..cdt.tris.len() as u32 {
            stack.extend([(t, 0), (t, 1), (t, 2)]);
        }
        cdt.legalize(&mut stack, false);
        Ok(cdt)
    }
}
