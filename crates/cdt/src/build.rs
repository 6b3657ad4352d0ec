//! Initial build: the CDT of the input, by spade (integers below 2^53) or by exact
//! incremental construction (any rational input), then re-checked and tie-flipped exactly.

use std::collections::{BTreeSet, HashMap, VecDeque};

use nonobtuse_exact::{Orientation, Point, SegmentPosition, on_segment, orient};
use num_traits::ToPrimitive;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::{Cdt, CdtError, F_ALIVE, F_REGION, NO_OBTUSE, NONE, Tri, nx, pv};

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

/// A piece of a boundary or constraint segment between consecutive input points on it.
struct Piece {
    lo: u32,
    hi: u32,
    /// The whole segment it belongs to (input indices), for error messages.
    seg: (usize, usize),
    boundary: bool,
}

struct Pieces {
    list: Vec<Piece>,
    set: BTreeSet<(u32, u32)>,
    boundary: BTreeSet<(u32, u32)>,
}

/// Validates the input and splits every segment at the input points inside it.
fn prepare(
    points: &[Point],
    boundary: &[usize],
    constraints: &[[usize; 2]],
) -> Result<Pieces, CdtError> {
    let n = points.len();
    if boundary.len() < 3 {
        return Err(CdtError::BoundaryTooShort(boundary.len()));
    }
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
    let mut pieces = Pieces {
        list: Vec::new(),
        set: BTreeSet::new(),
        boundary: BTreeSet::new(),
    };
    // A float bounding-box test first: the exact test against every point of every segment
    // was quadratic in exact arithmetic (seconds at 10,000 points). Rounding is monotone and
    // the box is widened, so no point on a segment is dropped.
    let fpts: Vec<(f64, f64)> = points.iter().map(Point::to_f64).collect();
    // The points in x order and in y order: each segment tests only the points of the
    // narrower of its two coordinate ranges (a scan of all points per segment was 10-15% of
    // solving an orthogonal polygon of 10,000 vertices for one step). Points with an
    // approximation that is not finite are tested by every segment.
    let finite: Vec<usize> = (0..n)
        .filter(|&w| fpts[w].0.is_finite() && fpts[w].1.is_finite())
        .collect();
    let wild: Vec<usize> = (0..n)
        .filter(|&w| !(fpts[w].0.is_finite() && fpts[w].1.is_finite()))
        .collect();
    let sorted_by = |key: fn((f64, f64)) -> f64| -> (Vec<usize>, Vec<f64>) {
        let mut ids = finite.clone();
        ids.sort_by(|&u, &w| key(fpts[u]).total_cmp(&key(fpts[w])));
        let keys = ids.iter().map(|&w| key(fpts[w])).collect();
        (ids, keys)
    };
    let by_x = sorted_by(|p| p.0);
    let by_y = sorted_by(|p| p.1);
    // The finite points with key in lo..=hi, or `None` if the range is not comparable.
    fn within(sorted: &(Vec<usize>, Vec<f64>), lo: f64, hi: f64) -> Option<&[usize]> {
        if lo.is_nan() || hi.is_nan() {
            return None;
        }
        let from = sorted.1.partition_point(|&k| k < lo);
        let to = sorted.1.partition_point(|&k| k <= hi).max(from);
        Some(&sorted.0[from..to])
    }
    for &(a, b, is_b) in &segs {
        let (fa, fb) = (fpts[a], fpts[b]);
        let slack = 1e-9 * (fa.0.abs() + fa.1.abs() + fb.0.abs() + fb.1.abs() + 1.0);
        let slack = if slack.is_finite() {
            slack
        } else {
            f64::INFINITY
        };
        let (x0, x1) = (fa.0.min(fb.0) - slack, fa.0.max(fb.0) + slack);
        let (y0, y1) = (fa.1.min(fb.1) - slack, fa.1.max(fb.1) + slack);
        let candidates = match (within(&by_x, x0, x1), within(&by_y, y0, y1)) {
            (Some(cx), Some(cy)) => {
                let mut c = if cx.len() <= cy.len() { cx } else { cy }.to_vec();
                c.extend_from_slice(&wild);
                c
            }
            _ => (0..n).collect(),
        };
        let mut on: Vec<usize> = candidates
            .into_iter()
            .filter(|&w| {
                let (x, y) = fpts[w];
                w != a
                    && w != b
                    // written so that NaN or infinite approximations never drop a point
                    && !(x < x0 || x > x1 || y < y0 || y > y1)
                    && on_segment(&points[w], &points[a], &points[b]) == SegmentPosition::Interior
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
            if is_b {
                pieces.boundary.insert((lo, hi));
            }
            if pieces.set.insert((lo, hi)) {
                pieces.list.push(Piece {
                    lo,
                    hi,
                    seg: (a, b),
                    boundary: is_b,
                });
            }
        }
    }
    Ok(pieces)
}

fn empty_cdt(points: Vec<Point>) -> Cdt {
    let n = points.len();
    Cdt {
        points,
        vtri: vec![NONE; n],
        num_input: n,
        tris: Vec::with_capacity(8 * n + 8),
        free_tris: Vec::new(),
        free_verts: Vec::new(),
        obtuse: 0,
        steiner: 0,
        hint: 0,
        zobrist: 0,
        journal: Vec::new(),
        depth: 0,
        stack: Vec::new(),
        obt_list: Vec::new(),
        obt_pos: Vec::new(),
        generation: crate::fresh_generation(),
        changed: Some(Vec::new()),
    }
}

impl Cdt {
    /// The constrained Delaunay triangulation of the input points with all boundary and
    /// constraint segments (an input point inside a segment splits it), with the triangles
    /// inside the boundary polygon marked as the region.
    ///
    /// Needs distinct points, a boundary of at least three points and segments that meet
    /// only at input points. Integer input below 2^53 in magnitude is triangulated by spade
    /// (exact for such input); anything else by the exact incremental builder.
    pub fn new(
        points: Vec<Point>,
        boundary: &[usize],
        constraints: &[[usize; 2]],
    ) -> Result<Cdt, CdtError> {
        let pieces = prepare(&points, boundary, constraints)?;
        let fpts: Option<Vec<(f64, f64)>> = points.iter().map(to_f64_exact).collect();
        match fpts {
            Some(f) => build_spade(points, &f, &pieces),
            None => build_exact(points, &pieces),
        }
    }

    /// Like [`Cdt::new`] but always uses the exact incremental builder (no spade): works for
    /// any rational coordinates.
    pub fn new_exact(
        points: Vec<Point>,
        boundary: &[usize],
        constraints: &[[usize; 2]],
    ) -> Result<Cdt, CdtError> {
        let pieces = prepare(&points, boundary, constraints)?;
        build_exact(points, &pieces)
    }
}

fn build_spade(points: Vec<Point>, fpts: &[(f64, f64)], pieces: &Pieces) -> Result<Cdt, CdtError> {
    let n = points.len();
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
    for pc in &pieces.list {
        let (hl, hh) = (handles[pc.lo as usize], handles[pc.hi as usize]);
        if sp.exists_constraint(hl, hh) {
            continue;
        }
        if !sp.can_add_constraint(hl, hh) || sp.try_add_constraint(hl, hh).is_empty() {
            return Err(CdtError::CrossingSegments {
                a: pc.seg.0,
                b: pc.seg.1,
            });
        }
    }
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
    let mut edge_map: HashMap<(u32, u32), u32> = HashMap::with_capacity(3 * tv.len());
    for (t, v) in tv.iter().enumerate() {
        for i in 0..3 {
            if edge_map.insert((v[nx(i)], v[pv(i)]), t as u32).is_some() {
                return Err(CdtError::Internal("spade produced a repeated edge".into()));
            }
        }
    }
    let mut cdt = empty_cdt(points);
    for v in &tv {
        let mut nb = [NONE; 3];
        for i in 0..3 {
            if let Some(&u) = edge_map.get(&(v[pv(i)], v[nx(i)])) {
                nb[i] = u;
            }
        }
        cdt.tris.push(Tri {
            v: *v,
            n: nb,
            flags: F_ALIVE,
            obtuse: NO_OBTUSE,
        });
    }
    finish(cdt, pieces)
}

/// Exact incremental construction: lexicographic sweep insertion (every new point lies
/// outside the current hull), then segment insertion by flipping crossing edges (Sloan).
fn build_exact(points: Vec<Point>, pieces: &Pieces) -> Result<Cdt, CdtError> {
    let n = points.len();
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.sort_by(|&a, &b| points[a as usize].cmp(&points[b as usize]));
    let mut cdt = empty_cdt(points);
    let pt = |c: &Cdt, v: u32| c.points[v as usize].clone();
    // Initial fan: a collinear run c_0..c_{k-1} and the first point off its line.
    let mut k = 2;
    while k < n
        && orient(
            &cdt.points[order[0] as usize],
            &cdt.points[order[1] as usize],
            &cdt.points[order[k] as usize],
        ) == Orientation::Collinear
    {
        k += 1;
    }
    if k >= n {
        return Err(CdtError::Collinear);
    }
    let q = order[k];
    let ccw = orient(&pt(&cdt, order[0]), &pt(&cdt, order[1]), &pt(&cdt, q))
        == Orientation::CounterClockwise;
    // Triangle m: (c_m, c_{m+1}, q) if CCW else (c_{m+1}, c_m, q).
    let first = cdt.tris.len() as u32;
    for m in 0..k - 1 {
        let (a, b) = (order[m], order[m + 1]);
        let t = first + m as u32;
        let (prev, next) = (
            if m == 0 { NONE } else { t - 1 },
            if m + 2 == k { NONE } else { t + 1 },
        );
        let tri = if ccw {
            // v = [a, b, q]: edge 0 (b,q) -> next, edge 1 (q,a) -> prev, edge 2 (a,b) hull
            Tri {
                v: [a, b, q],
                n: [next, prev, NONE],
                flags: F_ALIVE,
                obtuse: NO_OBTUSE,
            }
        } else {
            // v = [b, a, q]: edge 0 (a,q) -> prev, edge 1 (q,b) -> next, edge 2 hull
            Tri {
                v: [b, a, q],
                n: [prev, next, NONE],
                flags: F_ALIVE,
                obtuse: NO_OBTUSE,
            }
        };
        cdt.tris.push(tri);
        for &w in &tri.v {
            cdt.vtri[w as usize] = t;
        }
    }
    let mut last = q;
    for &p in &order[k + 1..] {
        add_outside(&mut cdt, p, last)?;
        last = p;
    }
    // Segments.
    for pc in &pieces.list {
        insert_segment(&mut cdt, pc)?;
    }
    finish(cdt, pieces)
}

/// Hull edge (a → b) of triangle t at index i, interior on the left.
type HullEdge = (u32, usize);

fn hull_ends(c: &Cdt, (t, i): HullEdge) -> (u32, u32) {
    let tri = &c.tris[t as usize];
    (tri.v[nx(i)], tri.v[pv(i)])
}

/// The hull edge that starts where (t, i) ends.
fn next_hull(c: &Cdt, (t, i): HullEdge) -> HullEdge {
    let b = c.tris[t as usize].v[pv(i)];
    let mut t = t;
    loop {
        let tri = &c.tris[t as usize];
        let k = tri.index_of(b).expect("b in triangle");
        let prev = tri.n[pv(k)];
        if prev == NONE {
            return (t, pv(k));
        }
        t = prev;
    }
}

/// The hull edge that ends where (t, i) starts.
fn prev_hull(c: &Cdt, (t, i): HullEdge) -> HullEdge {
    let a = c.tris[t as usize].v[nx(i)];
    let mut t = t;
    loop {
        let tri = &c.tris[t as usize];
        let k = tri.index_of(a).expect("a in triangle");
        let next = tri.n[nx(k)];
        if next == NONE {
            return (t, nx(k));
        }
        t = next;
    }
}

fn visible(c: &Cdt, e: HullEdge, p: u32) -> bool {
    let (a, b) = hull_ends(c, e);
    orient(
        &c.points[a as usize],
        &c.points[b as usize],
        &c.points[p as usize],
    ) == Orientation::Clockwise
}

/// Adds `p`, which lies outside the hull, connecting it to every visible hull edge.
/// `last` is a hull vertex (the previous lexicographic maximum).
fn add_outside(c: &mut Cdt, p: u32, last: u32) -> Result<(), CdtError> {
    // The two hull edges at `last`.
    let t0 = c.vtri[last as usize];
    let mut t = t0;
    let out_edge = loop {
        let tri = &c.tris[t as usize];
        let k = tri.index_of(last).expect("last in triangle");
        if tri.n[pv(k)] == NONE {
            break (t, pv(k));
        }
        t = tri.n[pv(k)];
    };
    let in_edge = prev_hull(c, out_edge);
    let start = if visible(c, out_edge, p) {
        out_edge
    } else if visible(c, in_edge, p) {
        in_edge
    } else {
        return Err(CdtError::Internal(format!(
            "point {p} sees no hull edge at vertex {last}"
        )));
    };
    // Extend the visible chain both ways.
    let mut chain: VecDeque<HullEdge> = VecDeque::from([start]);
    let limit = c.tris.len() + 3;
    loop {
        let e = prev_hull(c, *chain.front().expect("chain"));
        if chain.len() > limit || e == *chain.back().expect("chain") || !visible(c, e, p) {
            break;
        }
        chain.push_front(e);
    }
    loop {
        let e = next_hull(c, *chain.back().expect("chain"));
        if chain.len() > limit || e == *chain.front().expect("chain") || !visible(c, e, p) {
            break;
        }
        chain.push_back(e);
    }
    // New triangles T_k = [p, h_k, h_{k-1}] for chain edge (h_{k-1} -> h_k).
    let base = c.tris.len() as u32;
    let m = chain.len();
    for (idx, &(t, i)) in chain.iter().enumerate() {
        let (a, b) = hull_ends(c, (t, i));
        let id = base + idx as u32;
        let prev = if idx == 0 { NONE } else { id - 1 };
        let next = if idx + 1 == m { NONE } else { id + 1 };
        c.tris.push(Tri {
            v: [p, b, a],
            n: [t, prev, next],
            flags: F_ALIVE,
            obtuse: NO_OBTUSE,
        });
        c.tris[t as usize].n[i] = id;
    }
    c.vtri[p as usize] = base;
    let mut stack: Vec<(u32, u8)> = (0..m as u32).map(|k| (base + k, 0)).collect();
    c.legalize(&mut stack, true);
    Ok(())
}

/// The triangle and index of the edge from `a` to `b` (either direction), if it exists.
fn find_edge(c: &Cdt, a: u32, b: u32) -> Option<(u32, usize)> {
    let mut star = Vec::new();
    c.star_into(a, &mut star);
    for &t in &star {
        let tri = &c.tris[t as usize];
        let k = tri.index_of(a).expect("star");
        if tri.v[nx(k)] == b {
            return Some((t, pv(k)));
        }
        if tri.v[pv(k)] == b {
            return Some((t, nx(k)));
        }
    }
    None
}

fn set_constrained(c: &mut Cdt, t: u32, i: usize) {
    c.tris[t as usize].set_cons(i, true);
    let u = c.tris[t as usize].n[i];
    if u != NONE {
        let j = c.tris[u as usize]
            .n
            .iter()
            .position(|&w| w == t)
            .expect("mutual neighbours");
        c.tris[u as usize].set_cons(j, true);
    }
}

/// Sign of the orientation of (a, b, w) as -1, 0, 1.
fn side(c: &Cdt, a: u32, b: u32, w: u32) -> i8 {
    match orient(
        &c.points[a as usize],
        &c.points[b as usize],
        &c.points[w as usize],
    ) {
        Orientation::Clockwise => -1,
        Orientation::Collinear => 0,
        Orientation::CounterClockwise => 1,
    }
}

/// Makes the piece an edge by flipping the edges that cross it, and marks it constrained.
fn insert_segment(c: &mut Cdt, pc: &Piece) -> Result<(), CdtError> {
    let (a, b) = (pc.lo, pc.hi);
    let crossing_err = || CdtError::CrossingSegments {
        a: pc.seg.0,
        b: pc.seg.1,
    };
    if let Some((t, i)) = find_edge(c, a, b) {
        set_constrained(c, t, i);
        return Ok(());
    }
    // Edges crossing the open segment ab, as vertex pairs.
    let mut star = Vec::new();
    c.star_into(a, &mut star);
    let mut cur = None;
    for &t in &star {
        let tri = &c.tris[t as usize];
        let k = tri.index_of(a).expect("star");
        let (x, y) = (tri.v[nx(k)], tri.v[pv(k)]);
        if side(c, a, b, x) < 0 && side(c, a, b, y) > 0 {
            cur = Some((t, k));
            break;
        }
    }
    let (mut t, mut i) = cur.ok_or_else(|| CdtError::Internal("segment start not found".into()))?;
    let mut crossing: VecDeque<(u32, u32)> = VecDeque::new();
    loop {
        let tri = c.tris[t as usize];
        if tri.cons(i) {
            return Err(crossing_err());
        }
        let (x, y) = (tri.v[nx(i)], tri.v[pv(i)]);
        crossing.push_back((x, y));
        let u = tri.n[i];
        if u == NONE {
            return Err(CdtError::Internal("segment leaves the hull".into()));
        }
        let ut = c.tris[u as usize];
        let j = ut.n.iter().position(|&w| w == t).expect("mutual");
        let d = ut.v[j];
        if d == b {
            break;
        }
        match side(c, a, b, d) {
            // u = [d, y, x]: d right -> crossing edge (d, y) is opposite x = pv(j)
            -1 => i = pv(j),
            1 => i = nx(j),
            _ => return Err(crossing_err()), // a vertex inside the segment
        }
        t = u;
    }
    // Sloan's flipping.
    let mut guard = 0usize;
    let limit = 64 + 16 * crossing.len() * crossing.len();
    while let Some((x, y)) = crossing.pop_front() {
        guard += 1;
        if guard > limit {
            return Err(CdtError::Internal(
                "segment insertion did not converge".into(),
            ));
        }
        let (t, i) =
            find_edge(c, x, y).ok_or_else(|| CdtError::Internal("crossing edge lost".into()))?;
        let tri = c.tris[t as usize];
        let u = tri.n[i];
        let ut = c.tris[u as usize];
        let j = ut.n.iter().position(|&w| w == t).expect("mutual");
        let (p, q) = (tri.v[i], ut.v[j]);
        // Strictly convex quadrilateral iff pq separates x and y.
        if side(c, p, q, x) * side(c, p, q, y) < 0 {
            c.flip(t, i, u, j);
            let crosses =
                p != a && p != b && q != a && q != b && side(c, a, b, p) * side(c, a, b, q) < 0;
            if crosses {
                crossing.push_back((p, q));
            }
        } else {
            crossing.push_back((x, y));
        }
    }
    let (t, i) = find_edge(c, a, b).ok_or_else(crossing_err)?;
    set_constrained(c, t, i);
    Ok(())
}

/// Marks constrained pieces, classifies the region by flood fill from the hull edges that
/// are not boundary pieces, fills the caches and flips to the exact constrained Delaunay
/// triangulation (with the cocircular rule).
fn finish(mut cdt: Cdt, pieces: &Pieces) -> Result<Cdt, CdtError> {
    let mut found: BTreeSet<(u32, u32)> = BTreeSet::new();
    for tri in cdt.tris.iter_mut() {
        for i in 0..3 {
            let (a, b) = (tri.v[nx(i)], tri.v[pv(i)]);
            let key = (a.min(b), a.max(b));
            if pieces.set.contains(&key) {
                tri.set_cons(i, true);
                found.insert(key);
            }
        }
    }
    if let Some(pc) = pieces
        .list
        .iter()
        .find(|pc| !found.contains(&(pc.lo, pc.hi)))
    {
        return Err(if pc.boundary {
            CdtError::Internal(format!(
                "boundary piece {}-{} is missing from the triangulation",
                pc.lo, pc.hi
            ))
        } else {
            CdtError::CrossingSegments {
                a: pc.seg.0,
                b: pc.seg.1,
            }
        });
    }
    let is_bnd = |a: u32, b: u32| pieces.boundary.contains(&(a.min(b), a.max(b)));
    let nt = cdt.tris.len();
    let mut outside = vec![false; nt];
    let mut queue: Vec<usize> = Vec::new();
    for (t, tri) in cdt.tris.iter().enumerate() {
        for i in 0..3 {
            if tri.n[i] == NONE && !is_bnd(tri.v[nx(i)], tri.v[pv(i)]) && !outside[t] {
                outside[t] = true;
                queue.push(t);
            }
        }
    }
    while let Some(t) = queue.pop() {
        let tri = cdt.tris[t];
        for i in 0..3 {
            let u = tri.n[i];
            if u != NONE && !outside[u as usize] && !is_bnd(tri.v[nx(i)], tri.v[pv(i)]) {
                outside[u as usize] = true;
                queue.push(u as usize);
            }
        }
    }
    cdt.obtuse = 0;
    cdt.vtri.iter_mut().for_each(|v| *v = NONE);
    for (t, &out) in outside.iter().enumerate() {
        let mut tri = cdt.tris[t];
        if out {
            tri.flags &= !F_REGION;
        } else {
            tri.flags |= F_REGION;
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
        cdt.tris[t] = tri;
    }
    cdt.rebuild_obtuse_index();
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
    let mut stack: Vec<(u32, u8)> = Vec::with_capacity(nt * 3);
    for t in 0..nt as u32 {
        stack.extend([(t, 0), (t, 1), (t, 2)]);
    }
    cdt.legalize(&mut stack, false);
    Ok(cdt)
}
