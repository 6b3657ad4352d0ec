//! Exact constrained Delaunay triangulation over rational points: the solver's search state.
//!
//! A [`Cdt`] holds the triangulation of a region (a simple polygon given by input points)
//! together with constraint segments, and lets the solver insert and remove Steiner points
//! with exact predicates from `nonobtuse-exact`. Everything that decides geometry is exact.
//!
//! - **Structure.** Triangles are `[VertexId; 3]` in counter-clockwise order; edge `i` is the
//!   edge opposite vertex `i`; each triangle knows its three neighbours, which of its edges lie
//!   on a boundary or constraint segment, whether it lies inside the region, and its obtuse
//!   corner (cached when the triangle is created). The triangulation covers the convex hull of
//!   the input; triangles outside a non-convex boundary are kept but never count.
//! - **Initial build.** `spade` triangulates the integer input (exact for integers below 2^53);
//!   the result is imported and re-checked with exact predicates, flipping cocircular ties by
//!   the obtuse rule below.
//! - **Cocircular ties.** When the four points of an edge's quadrilateral are cocircular, the
//!   edge is flipped only if that strictly lowers the number of obtuse triangles among the
//!   two. Every flip lowers (lifted volume, obtuse count) lexicographically, so flipping stops.
//! - **Undo journal.** [`Cdt::checkpoint`] / [`Cdt::rollback`] / [`Cdt::commit`], nestable:
//!   while a checkpoint is open every change is journaled, and a rollback restores the exact
//!   prior state, ids and free lists included.
//! - **Maintained indexes** (so that a search step costs time for what it touches, not for the
//!   size of the state): the set of obtuse region triangles ([`Cdt::obtuse_slice`]), a
//!   [`Cdt::generation`] that changes with every change of state, and the vertices whose
//!   stars committed changes touched ([`Cdt::take_changed_vertices`]).
//!
//! ```
//! use nonobtuse_cdt::Cdt;
//! use nonobtuse_exact::Point;
//! let pts = vec![
//!     Point::from_i64(0, 0),
//!     Point::from_i64(4, 0),
//!     Point::from_i64(4, 3),
//!     Point::from_i64(0, 3),
//! ];
//! let mut cdt = Cdt::new(pts, &[0, 1, 2, 3], &[]).unwrap();
//! assert_eq!(cdt.region_triangles().len(), 2);
//! assert_eq!(cdt.obtuse_count(), 0);
//! let c = cdt.checkpoint();
//! cdt.insert(Point::from_i64(1, 1)).unwrap();
//! assert_eq!(cdt.region_triangles().len(), 4);
//! cdt.rollback(c);
//! assert_eq!(cdt.region_triangles().len(), 2);
//! cdt.check_invariants().unwrap();
//! ```

#![deny(rustdoc::broken_intra_doc_links)]
#![warn(missing_docs)]

mod build;
mod check;
mod error;
mod frozen;
mod journal;
mod ops;

use nonobtuse_exact::Point;

pub use error::{CdtError, InsertError, RemoveError};
pub use frozen::Frozen;
pub use journal::Checkpoint;
pub(crate) use journal::Undo;

/// Id of a vertex. Input vertices are `0..num_input`; Steiner ids follow and are reused
/// after removal.
pub type VertexId = u32;
/// Id of a triangle slot. Ids of dead triangles are reused.
pub type TriId = u32;

pub(crate) const NONE: u32 = u32::MAX;
pub(crate) const NO_OBTUSE: u8 = 3;
pub(crate) const F_REGION: u8 = 1 << 3;
pub(crate) const F_ALIVE: u8 = 1 << 4;

/// `(i + 1) % 3`.
#[inline]
pub(crate) fn nx(i: usize) -> usize {
    [1, 2, 0][i]
}
/// `(i + 2) % 3`.
#[inline]
pub(crate) fn pv(i: usize) -> usize {
    [2, 0, 1][i]
}

/// Where a point lies in the triangulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Location {
    /// The point is this vertex.
    Vertex(VertexId),
    /// The point lies in the interior of edge `edge` of triangle `tri` (a region triangle
    /// whenever one of the two sides is in the region).
    Edge {
        /// A triangle having the edge.
        tri: TriId,
        /// The edge index in `tri` (opposite vertex `edge`).
        edge: u8,
    },
    /// The point lies in the interior of this region triangle.
    Triangle(TriId),
    /// The point is not in the closed region.
    Outside,
}

/// A deterministic 64-bit hash of an exact point (the same for equal points in every run).
pub fn point_hash(p: &Point) -> u64 {
    use std::hash::Hash;
    let mut h = WordHasher(0x243f_6a88_85a3_08d3);
    p.hash(&mut h);
    // Final avalanche (splitmix64) so that XOR combinations stay well mixed.
    let mut z = std::hash::Hasher::finish(&h).wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A multiply-rotate hasher over whole words with fixed constants: deterministic (unlike a
/// `RandomState` hasher) and a few times cheaper than SipHash, which was 2% of a search's
/// profile (every insertion and removal hashes its point for the Zobrist key). The hashes
/// only key sets and equality checks, and [`point_hash`]'s avalanche mixes the result.
struct WordHasher(u64);

impl std::hash::Hasher for WordHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut w = [0u8; 8];
            w[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(w));
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(26) ^ x).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
    fn write_u8(&mut self, x: u8) {
        self.write_u64(x as u64);
    }
    fn write_u32(&mut self, x: u32) {
        self.write_u64(x as u64);
    }
    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }
    fn write_isize(&mut self, x: isize) {
        self.write_u64(x as u64);
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Tri {
    pub(crate) v: [u32; 3],
    pub(crate) n: [u32; 3],
    /// bits 0..3: edge constrained; bit 3: region; bit 4: alive.
    pub(crate) flags: u8,
    /// Index of the obtuse corner, or `NO_OBTUSE`.
    pub(crate) obtuse: u8,
}

impl Tri {
    pub(crate) const DEAD: Tri = Tri {
        v: [NONE; 3],
        n: [NONE; 3],
        flags: 0,
        obtuse: NO_OBTUSE,
    };
    #[inline]
    pub(crate) fn alive(&self) -> bool {
        self.flags & F_ALIVE != 0
    }
    #[inline]
    pub(crate) fn region(&self) -> bool {
        self.flags & F_REGION != 0
    }
    #[inline]
    pub(crate) fn cons(&self, i: usize) -> bool {
        self.flags & (1 << i) != 0
    }
    #[inline]
    pub(crate) fn set_cons(&mut self, i: usize, c: bool) {
        if c {
            self.flags |= 1 << i;
        } else {
            self.flags &= !(1 << i);
        }
    }
    #[inline]
    pub(crate) fn counts(&self) -> bool {
        self.alive() && self.region() && self.obtuse != NO_OBTUSE
    }
    /// Index of vertex `v` in this triangle.
    #[inline]
    pub(crate) fn index_of(&self, v: u32) -> Option<usize> {
        self.v.iter().position(|&w| w == v)
    }
}

/// The exact constrained Delaunay triangulation (see the crate documentation).
#[derive(Debug, Clone)]
pub struct Cdt {
    pub(crate) points: Vec<Point>,
    /// One incident live triangle per live vertex; `NONE` for dead vertices.
    pub(crate) vtri: Vec<u32>,
    pub(crate) num_input: usize,
    pub(crate) tris: Vec<Tri>,
    pub(crate) free_tris: Vec<u32>,
    pub(crate) free_verts: Vec<u32>,
    pub(crate) obtuse: usize,
    pub(crate) steiner: usize,
    pub(crate) hint: u32,
    /// XOR of [`point_hash`] over live Steiner vertices.
    pub(crate) zobrist: u64,
    pub(crate) journal: Vec<Undo>,
    pub(crate) depth: usize,
    pub(crate) stack: Vec<(u32, u8)>,
    /// The obtuse region triangles, in no particular order (`obtuse` of them).
    pub(crate) obt_list: Vec<u32>,
    /// Per triangle slot: its index in `obt_list`, or `NONE` (may be shorter than `tris`).
    pub(crate) obt_pos: Vec<u32>,
    /// See [`Cdt::generation`].
    pub(crate) generation: u64,
    /// Vertices of live triangles written by committed changes since the last
    /// [`Cdt::take_changed_vertices`] (with repeats); `None` once it grew past its cap.
    pub(crate) changed: Option<Vec<u32>>,
}

/// Source of [`Cdt::generation`] numbers: process-wide, so that no two states that ever
/// differed share one (clones share the number of the state they copy).
static NEXT_GENERATION: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

pub(crate) fn fresh_generation() -> u64 {
    NEXT_GENERATION.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

impl Cdt {
    /// Number of input vertices; they have ids `0..num_input`.
    pub fn num_input(&self) -> usize {
        self.num_input
    }

    /// The exact position of vertex `v` (of a removed vertex: its last position).
    pub fn point(&self, v: VertexId) -> &Point {
        &self.points[v as usize]
    }

    /// `v` is not an input vertex.
    pub fn is_steiner(&self, v: VertexId) -> bool {
        v as usize >= self.num_input
    }

    /// `v` is a live vertex.
    pub fn is_vertex(&self, v: VertexId) -> bool {
        (v as usize) < self.vtri.len() && self.vtri[v as usize] != NONE
    }

    /// One more than the largest vertex id ever used (live or dead).
    pub fn max_vertex_id(&self) -> usize {
        self.points.len()
    }

    /// Number of triangle slots (live or dead); triangle ids are below this.
    pub fn num_triangle_slots(&self) -> usize {
        self.tris.len()
    }

    /// `t` is a live triangle.
    pub fn is_triangle(&self, t: TriId) -> bool {
        (t as usize) < self.tris.len() && self.tris[t as usize].alive()
    }

    /// Live Steiner vertex ids, ascending.
    pub fn steiner_vertices(&self) -> Vec<VertexId> {
        (self.num_input..self.vtri.len())
            .filter(|&v| self.vtri[v] != NONE)
            .map(|v| v as VertexId)
            .collect()
    }

    /// Number of live Steiner vertices.
    pub fn steiner_count(&self) -> usize {
        self.steiner
    }

    /// Live triangles inside the region, ascending.
    pub fn region_triangles(&self) -> Vec<TriId> {
        (0..self.tris.len())
            .filter(|&t| self.tris[t].alive() && self.tris[t].region())
            .map(|t| t as TriId)
            .collect()
    }

    /// All live triangles (inside or outside the region), ascending.
    pub fn live_triangles(&self) -> Vec<TriId> {
        (0..self.tris.len())
            .filter(|&t| self.tris[t].alive())
            .map(|t| t as TriId)
            .collect()
    }

    /// The vertices of triangle `t`, counter-clockwise.
    pub fn triangle(&self, t: TriId) -> [VertexId; 3] {
        self.tris[t as usize].v
    }

    /// The three corner points of triangle `t`.
    pub fn triangle_points(&self, t: TriId) -> [&Point; 3] {
        let v = self.tris[t as usize].v;
        [
            &self.points[v[0] as usize],
            &self.points[v[1] as usize],
            &self.points[v[2] as usize],
        ]
    }

    /// The neighbour across edge `i` (opposite vertex `i`); `None` on the convex hull.
    pub fn neighbor(&self, t: TriId, i: u8) -> Option<TriId> {
        let n = self.tris[t as usize].n[i as usize];
        (n != NONE).then_some(n)
    }

    /// The index of the shared edge as seen from the neighbour across edge `i` of `t`.
    pub fn mirror_edge(&self, t: TriId, i: u8) -> Option<u8> {
        let u = self.neighbor(t, i)?;
        self.tris[u as usize]
            .n
            .iter()
            .position(|&w| w == t)
            .map(|j| j as u8)
    }

    /// The endpoints of edge `i` of `t`, in the triangle's counter-clockwise order.
    pub fn edge(&self, t: TriId, i: u8) -> [VertexId; 2] {
        let tri = &self.tris[t as usize];
        let i = i as usize;
        [tri.v[nx(i)], tri.v[pv(i)]]
    }

    /// Edge `i` of `t` lies on a boundary or constraint segment.
    pub fn is_constrained(&self, t: TriId, i: u8) -> bool {
        self.tris[t as usize].cons(i as usize)
    }

    /// Edge `i` of `t` lies on the region boundary: it is constrained and exactly one side is
    /// in the region.
    pub fn edge_is_boundary(&self, t: TriId, i: u8) -> bool {
        let tri = &self.tris[t as usize];
        if !tri.cons(i as usize) {
            return false;
        }
        let other = match self.neighbor(t, i) {
            Some(u) => self.tris[u as usize].region(),
            None => false,
        };
        tri.region() != other
    }

    /// `t` lies inside the region.
    pub fn in_region(&self, t: TriId) -> bool {
        self.tris[t as usize].region()
    }

    /// The obtuse corner of `t` (0, 1 or 2), if any.
    pub fn obtuse_corner(&self, t: TriId) -> Option<u8> {
        let o = self.tris[t as usize].obtuse;
        (o != NO_OBTUSE).then_some(o)
    }

    /// Number of region triangles with an obtuse corner.
    pub fn obtuse_count(&self) -> usize {
        self.obtuse
    }

    /// Region triangles with an obtuse corner, in no particular order (the order depends on
    /// the history of changes; deterministic for a deterministic history). O(1): the set is
    /// maintained by every change and every rollback.
    pub fn obtuse_slice(&self) -> &[TriId] {
        &self.obt_list
    }

    /// A number that changes whenever the state changes (insertions, removals, rollbacks);
    /// equal numbers mean equal states (a clone keeps its original's number until either
    /// changes). For caches of quantities derived from the whole state.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The live vertices whose star changed by committed changes (insertions and removals
    /// outside any checkpoint, or under a checkpoint later committed to depth 0) since the
    /// last call, each once, ascending; `None` if more changed than it keeps track of (then
    /// treat every vertex as changed). Rolled-back trials leave nothing here. A change of
    /// the triangle across a star's link edge shows up as a change of the two link vertices.
    pub fn take_changed_vertices(&mut self) -> Option<Vec<VertexId>> {
        let out = self.changed.replace(Vec::new());
        out.map(|mut v| {
            v.retain(|&w| self.is_vertex(w));
            v.sort_unstable();
            v.dedup();
            v
        })
    }

    /// An order-independent hash of the set of live Steiner points (XOR of [`point_hash`]),
    /// maintained incrementally and restored by rollback: equal Steiner sets give equal
    /// hashes. For transposition tables.
    pub fn steiner_hash(&self) -> u64 {
        self.zobrist
    }

    /// Region triangles with an obtuse corner, ascending (from the maintained set: time
    /// for the obtuse triangles, not for the whole triangulation).
    pub fn obtuse_triangles(&self) -> Vec<TriId> {
        let mut out = self.obt_list.clone();
        out.sort_unstable();
        out
    }

    /// Edges of region triangles, each once as `[min, max]`, sorted.
    pub fn region_edges(&self) -> Vec<[VertexId; 2]> {
        self.sorted_region_edges(|_, _| true)
    }

    /// Constrained edges (boundary and constraint sub-segments) of region triangles, each once
    /// as `[min, max]`, sorted.
    pub fn constrained_edges(&self) -> Vec<[VertexId; 2]> {
        self.sorted_region_edges(|t, i| t.cons(i))
    }

    fn sorted_region_edges(&self, keep: impl Fn(&Tri, usize) -> bool) -> Vec<[VertexId; 2]> {
        sorted_region_edges(&self.tris, self.points.len(), keep)
    }

    /// The star of `v`: its incident live triangles in counter-clockwise order (for a vertex
    /// on the convex hull, starting at the hull). Empty for a dead vertex.
    pub fn vertex_triangles(&self, v: VertexId) -> Vec<TriId> {
        let mut out = Vec::new();
        self.star_into(v, &mut out);
        out
    }

    /// The vertices adjacent to `v`, counter-clockwise (for a hull vertex, from one hull
    /// neighbour to the other).
    pub fn vertex_neighbors(&self, v: VertexId) -> Vec<VertexId> {
        let star = self.vertex_triangles(v);
        let mut out = Vec::with_capacity(star.len() + 1);
        for (m, &t) in star.iter().enumerate() {
            let tri = &self.tris[t as usize];
            let k = tri.index_of(v).expect("star triangle contains v");
            out.push(tri.v[nx(k)]);
            if m + 1 == star.len() && tri.n[nx(k)] == NONE {
                out.push(tri.v[pv(k)]);
            }
        }
        out
    }

    /// One live triangle incident to `v`, if `v` is live.
    pub fn vertex_triangle(&self, v: VertexId) -> Option<TriId> {
        let t = *self.vtri.get(v as usize)?;
        (t != NONE).then_some(t)
    }

    /// For a constrained edge `i` of `t`: the endpoints of the whole boundary/constraint
    /// segment containing it, found by walking through collinear Steiner vertices with two
    /// constrained edges. Ordered like [`Cdt::edge`].
    pub fn segment_endpoints(&self, t: TriId, i: u8) -> Option<[VertexId; 2]> {
        if !self.is_constrained(t, i) {
            return None;
        }
        let [a, b] = self.edge(t, i);
        let end_b = self.walk_segment(a, b);
        let end_a = self.walk_segment(b, a);
        Some([end_a, end_b])
    }

    /// Walks from edge `from → to` along the segment beyond `to` while `to` is Steiner.
    fn walk_segment(&self, mut from: VertexId, mut to: VertexId) -> VertexId {
        let mut star = Vec::new();
        while self.is_steiner(to) {
            self.star_into(to, &mut star);
            let mut next = None;
            for &s in &star {
                let tri = &self.tris[s as usize];
                let k = tri.index_of(to).expect("star");
                for e in [nx(k), pv(k)] {
                    if tri.cons(e) {
                        // edge e connects `to` and the vertex other than to and tri.v[e]
                        let w = if tri.v[nx(e)] == to {
                            tri.v[pv(e)]
                        } else {
                            tri.v[nx(e)]
                        };
                        if w != from
                            && nonobtuse_exact::orient(
                                &self.points[from as usize],
                                &self.points[to as usize],
                                &self.points[w as usize],
                            ) == nonobtuse_exact::Orientation::Collinear
                        {
                            next = Some(w);
                        }
                    }
                }
            }
            match next {
                Some(w) => {
                    from = to;
                    to = w;
                }
                None => break,
            }
        }
        to
    }

    pub(crate) fn star_into(&self, v: VertexId, out: &mut Vec<TriId>) {
        out.clear();
        let Some(start) = self.vertex_triangle(v) else {
            return;
        };
        // Rotate clockwise to the hull (or back to start).
        let mut t = start;
        loop {
            let tri = &self.tris[t as usize];
            let k = tri
                .index_of(v)
                .expect("vertex map points to an incident triangle");
            let prev = tri.n[pv(k)];
            if prev == NONE || prev == start {
                break;
            }
            t = prev;
        }
        let first = t;
        loop {
            out.push(t);
            let tri = &self.tris[t as usize];
            let k = tri.index_of(v).expect("star triangle contains v");
            let next = tri.n[nx(k)];
            if next == NONE || next == first {
                break;
            }
            t = next;
            if out.len() > self.tris.len() {
                break; // corrupted structure; check_invariants reports it
            }
        }
    }
}

/// The edges `keep` selects of the region triangles among `tris` (vertex ids below
/// `num_ids`), each once as `[min, max]`, in lexicographic order. Bucketed by the smaller
/// vertex (buckets hold a vertex's few neighbours), so it takes time linear in the
/// triangulation: a comparison sort of all edges dominated writing a solution on states of
/// tens of thousands of points.
pub(crate) fn sorted_region_edges(
    tris: &[Tri],
    num_ids: usize,
    keep: impl Fn(&Tri, usize) -> bool,
) -> Vec<[VertexId; 2]> {
    let mut start = vec![0u32; num_ids + 1];
    let each = |f: &mut dyn FnMut(VertexId, VertexId)| {
        for t in tris.iter().filter(|t| t.alive() && t.region()) {
            for i in 0..3 {
                if keep(t, i) {
                    let (a, b) = (t.v[nx(i)], t.v[pv(i)]);
                    f(a.min(b), a.max(b));
                }
            }
        }
    };
    each(&mut |a, _| start[a as usize + 1] += 1);
    for v in 1..start.len() {
        start[v] += start[v - 1];
    }
    let mut fill = start.clone();
    let mut high = vec![0 as VertexId; *start.last().unwrap_or(&0) as usize];
    each(&mut |a, b| {
        high[fill[a as usize] as usize] = b;
        fill[a as usize] += 1;
    });
    let mut out = Vec::with_capacity(high.len() / 2 + 1);
    for a in 0..num_ids {
        let bucket = &mut high[start[a] as usize..start[a + 1] as usize];
        bucket.sort_unstable();
        let mut last = None;
        for &b in bucket.iter() {
            if last != Some(b) {
                out.push([a as VertexId, b]);
                last = Some(b);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests;
