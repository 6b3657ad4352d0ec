//! Point location, insertion, flips and removal.

use nonobtuse_exact::{
    CircleSide, Orientation, Point, SegmentPosition, incircle, on_segment, orient,
};

use crate::{
    Cdt, InsertError, Location, NO_OBTUSE, NONE, RemoveError, Tri, TriId, VertexId, nx, pv,
};

/// Raw result of a walk: the triangle reached and how `p` relates to its edges.
enum Walk {
    /// Outside the convex hull.
    Hull,
    /// In the closed triangle; `collinear` has bit i set when p is on the line of edge i.
    Tri { t: u32, collinear: u8 },
}

impl Cdt {
    /// Where `p` lies, walking from the last insertion point.
    pub fn locate(&self, p: &Point) -> Location {
        self.locate_from(p, self.hint)
    }

    /// Where `p` lies, walking from triangle `hint` (any id; a dead one falls back to the
    /// default start).
    pub fn locate_from(&self, p: &Point, hint: TriId) -> Location {
        let start = if self.is_triangle(hint) {
            hint
        } else {
            self.hint
        };
        match self.walk(p, start) {
            Walk::Hull => Location::Outside,
            Walk::Tri { t, collinear } => self.classify(t, collinear),
        }
    }

    fn classify(&self, t: u32, collinear: u8) -> Location {
        let tri = &self.tris[t as usize];
        match collinear.count_ones() {
            0 => {
                if tri.region() {
                    Location::Triangle(t)
                } else {
                    Location::Outside
                }
            }
            1 => {
                let i = collinear.trailing_zeros() as usize;
                if tri.region() {
                    return Location::Edge {
                        tri: t,
                        edge: i as u8,
                    };
                }
                let u = tri.n[i];
                if u != NONE && self.tris[u as usize].region() {
                    let j = self.tris[u as usize]
                        .n
                        .iter()
                        .position(|&w| w == t)
                        .expect("mutual neighbours");
                    return Location::Edge {
                        tri: u,
                        edge: j as u8,
                    };
                }
                Location::Outside
            }
            _ => {
                let k = (0..3).find(|&k| collinear & (1 << k) == 0).unwrap_or(0);
                let v = tri.v[k];
                if self.vertex_in_closed_region(v) {
                    Location::Vertex(v)
                } else {
                    Location::Outside
                }
            }
        }
    }

    /// Some triangle around `v` is in the region.
    fn vertex_in_closed_region(&self, v: u32) -> bool {
        let start = self.vtri[v as usize];
        // Rotate counter-clockwise; on reaching the hull, rotate clockwise from the start.
        for dir in [true, false] {
            let mut t = start;
            for _ in 0..=self.tris.len() {
                let tri = &self.tris[t as usize];
                if tri.region() {
                    return true;
                }
                let k = tri
                    .index_of(v)
                    .expect("vertex map points to an incident triangle");
                let next = if dir { tri.n[nx(k)] } else { tri.n[pv(k)] };
                if next == NONE {
                    break;
                }
                if next == start {
                    return false;
                }
                t = next;
            }
        }
        false
    }

    fn walk(&self, p: &Point, start: u32) -> Walk {
        let mut t = start;
        let mut came_from = NONE;
        let mut rng: u32 = 0x9e37_79b9;
        let limit = 4 * self.tris.len() + 64;
        for _ in 0..limit {
            let tri = &self.tris[t as usize];
            rng ^= rng << 13;
            rng ^= rng >> 17;
            rng ^= rng << 5;
            let off = (rng % 3) as usize;
            let mut collinear = 0u8;
            let mut next = None;
            for k in 0..3 {
                let i = (off + k) % 3;
                if tri.n[i] == came_from && came_from != NONE {
                    continue; // p is strictly on this side of the edge we crossed
                }
                let a = &self.points[tri.v[nx(i)] as usize];
                let b = &self.points[tri.v[pv(i)] as usize];
                match orient(a, b, p) {
                    Orientation::Clockwise => {
                        next = Some(i);
                        break;
                    }
                    Orientation::Collinear => collinear |= 1 << i,
                    Orientation::CounterClockwise => {}
                }
            }
            match next {
                None => return Walk::Tri { t, collinear },
                Some(i) => {
                    let u = tri.n[i];
                    if u == NONE {
                        return Walk::Hull;
                    }
                    came_from = t;
                    t = u;
                }
            }
        }
        self.scan(p)
    }

    /// Exhaustive location (fallback for a walk that did not finish).
    fn scan(&self, p: &Point) -> Walk {
        for (t, tri) in self.tris.iter().enumerate() {
            if !tri.alive() {
                continue;
            }
            let mut collinear = 0u8;
            let mut inside = true;
            for i in 0..3 {
                let a = &self.points[tri.v[nx(i)] as usize];
                let b = &self.points[tri.v[pv(i)] as usize];
                match orient(a, b, p) {
                    Orientation::Clockwise => {
                        inside = false;
                        break;
                    }
                    Orientation::Collinear => collinear |= 1 << i,
                    Orientation::CounterClockwise => {}
                }
            }
            if inside {
                return Walk::Tri {
                    t: t as u32,
                    collinear,
                };
            }
        }
        Walk::Hull
    }

    /// Inserts `p` (in the closed region, not a vertex) and restores the constrained
    /// Delaunay property. A point inside a constrained edge splits it into two constrained
    /// edges.
    pub fn insert(&mut self, p: Point) -> Result<VertexId, InsertError> {
        let loc = self.locate(&p);
        self.insert_at(p, loc)
    }

    /// Like [`Cdt::insert`] but walks from `hint`.
    pub fn insert_from(&mut self, p: Point, hint: TriId) -> Result<VertexId, InsertError> {
        let loc = self.locate_from(&p, hint);
        self.insert_at(p, loc)
    }

    fn insert_at(&mut self, p: Point, loc: Location) -> Result<VertexId, InsertError> {
        self.generation = crate::fresh_generation();
        let hash = match loc {
            Location::Triangle(_) | Location::Edge { .. } => crate::point_hash(&p),
            _ => 0,
        };
        let v = match loc {
            Location::Outside => return Err(InsertError::Outside),
            Location::Vertex(v) => return Err(InsertError::Duplicate(v)),
            Location::Triangle(t) => self.split_triangle(p, t),
            Location::Edge { tri, edge } => self.split_edge(p, tri, edge as usize),
        };
        self.steiner += 1;
        self.zobrist ^= hash;
        let mut stack = std::mem::take(&mut self.stack);
        self.legalize(&mut stack, true);
        self.stack = stack;
        Ok(v)
    }

    fn split_triangle(&mut self, p: Point, t: u32) -> u32 {
        let old = self.tris[t as usize];
        let [a, b, c] = old.v;
        let region = old.region();
        let t1 = self.alloc_tri(Tri::DEAD);
        let t2 = self.alloc_tri(Tri::DEAD);
        let v = self.alloc_vertex(p, t);
        let ids = [t, t1, t2];
        let apex = [[b, c], [c, a], [a, b]];
        for i in 0..3 {
            let nt = self.make_tri(
                [v, apex[i][0], apex[i][1]],
                [old.n[i], ids[nx(i)], ids[pv(i)]],
                [old.cons(i), false, false],
                region,
            );
            self.set_tri(ids[i], nt);
        }
        self.replace_neighbor(old.n[1], t, t1);
        self.replace_neighbor(old.n[2], t, t2);
        if self.vtri[a as usize] == t {
            self.set_vtri(a, t1);
        }
        self.hint = t;
        self.stack.clear();
        self.stack.extend([(t, 0), (t1, 0), (t2, 0)]);
        v
    }

    fn split_edge(&mut self, p: Point, t: u32, i: usize) -> u32 {
        let tt = self.tris[t as usize];
        let (a, b, c) = (tt.v[i], tt.v[nx(i)], tt.v[pv(i)]);
        let econs = tt.cons(i);
        let u = tt.n[i];
        let t1 = self.alloc_tri(Tri::DEAD);
        let (u1, uu, j) = if u != NONE {
            let uu = self.tris[u as usize];
            let j = uu.n.iter().position(|&w| w == t).expect("mutual");
            (self.alloc_tri(Tri::DEAD), uu, j)
        } else {
            (NONE, Tri::DEAD, 0)
        };
        let v = self.alloc_vertex(p, t);
        // t0 = (a, b, p), t1 = (a, p, c)
        let t0n = self.make_tri(
            [a, b, v],
            [u1, t1, tt.n[pv(i)]],
            [econs, false, tt.cons(pv(i))],
            tt.region(),
        );
        let t1n = self.make_tri(
            [a, v, c],
            [u, tt.n[nx(i)], t],
            [econs, tt.cons(nx(i)), false],
            tt.region(),
        );
        self.set_tri(t, t0n);
        self.set_tri(t1, t1n);
        self.replace_neighbor(tt.n[nx(i)], t, t1);
        if self.vtri[c as usize] == t {
            self.set_vtri(c, t1);
        }
        self.stack.clear();
        self.stack.extend([(t, 2), (t1, 1)]);
        if u != NONE {
            let d = uu.v[j];
            // u0 = (d, c, p), u1 = (d, p, b)
            let u0n = self.make_tri(
                [d, c, v],
                [t1, u1, uu.n[pv(j)]],
                [econs, false, uu.cons(pv(j))],
                uu.region(),
            );
            let u1n = self.make_tri(
                [d, v, b],
                [t, uu.n[nx(j)], u],
                [econs, uu.cons(nx(j)), false],
                uu.region(),
            );
            self.set_tri(u, u0n);
            self.set_tri(u1, u1n);
            self.replace_neighbor(uu.n[nx(j)], u, u1);
            if self.vtri[b as usize] == u {
                self.set_vtri(b, u1);
            }
            self.stack.extend([(u, 2), (u1, 1)]);
        }
        self.hint = t;
        v
    }

    /// Lawson flips from the edges on `stack`. With `insertion`, only the edges opposite the
    /// apex of each flipped edge are pushed (the new vertex's link); otherwise all four.
    pub(crate) fn legalize(&mut self, stack: &mut Vec<(u32, u8)>, insertion: bool) {
        while let Some((t, i)) = stack.pop() {
            let i = i as usize;
            let tri = self.tris[t as usize];
            if !tri.alive() || tri.cons(i) || tri.n[i] == NONE {
                continue;
            }
            let u = tri.n[i];
            let uu = self.tris[u as usize];
            let Some(j) = uu.n.iter().position(|&w| w == t) else {
                continue;
            };
            let d = uu.v[j];
            let pt = |v: u32| &self.points[v as usize];
            let side = incircle(pt(tri.v[0]), pt(tri.v[1]), pt(tri.v[2]), pt(d));
            let (a, b, c) = (tri.v[i], tri.v[nx(i)], tri.v[pv(i)]);
            let flip = match side {
                CircleSide::Inside => true,
                CircleSide::Outside => false,
                CircleSide::On => {
                    let before = (tri.obtuse != NO_OBTUSE) as u8 + (uu.obtuse != NO_OBTUSE) as u8;
                    if before == 0 {
                        false
                    } else {
                        let o1 = self.obtuse_of([a, b, d]);
                        let o2 = self.obtuse_of([d, c, a]);
                        let after = (o1 != NO_OBTUSE) as u8 + (o2 != NO_OBTUSE) as u8;
                        after < before
                    }
                }
            };
            if !flip {
                continue;
            }
            self.flip(t, i, u, j);
            // t = (a, b, d), u = (d, c, a)
            if insertion {
                stack.push((t, 0));
                stack.push((u, 2));
            } else {
                stack.extend([(t, 0), (t, 2), (u, 0), (u, 2)]);
            }
        }
    }

    /// Flips edge `i` of `t` (shared with edge `j` of `u`): t = (a,b,c), u = (d,c,b) become
    /// t = (a,b,d), u = (d,c,a).
    pub(crate) fn flip(&mut self, t: u32, i: usize, u: u32, j: usize) {
        let tt = self.tris[t as usize];
        let uu = self.tris[u as usize];
        let (a, b, c) = (tt.v[i], tt.v[nx(i)], tt.v[pv(i)]);
        let d = uu.v[j];
        let region = tt.region();
        let nt = self.make_tri(
            [a, b, d],
            [uu.n[nx(j)], u, tt.n[pv(i)]],
            [uu.cons(nx(j)), false, tt.cons(pv(i))],
            region,
        );
        let nu = self.make_tri(
            [d, c, a],
            [tt.n[nx(i)], t, uu.n[pv(j)]],
            [tt.cons(nx(i)), false, uu.cons(pv(j))],
            region,
        );
        self.set_tri(t, nt);
        self.set_tri(u, nu);
        self.replace_neighbor(uu.n[nx(j)], u, t);
        self.replace_neighbor(tt.n[nx(i)], t, u);
        if self.vtri[b as usize] == u {
            self.set_vtri(b, t);
        }
        if self.vtri[c as usize] == t {
            self.set_vtri(c, u);
        }
    }

    /// Removes Steiner vertex `v` and re-triangulates its star (constrained Delaunay). If
    /// `v` split a segment, the two halves become one constrained edge again.
    pub fn remove(&mut self, v: VertexId) -> Result<(), RemoveError> {
        self.generation = crate::fresh_generation();
        if !self.is_vertex(v) {
            return Err(RemoveError::NoSuchVertex(v));
        }
        if !self.is_steiner(v) {
            return Err(RemoveError::NotSteiner(v));
        }
        let star = self.vertex_triangles(v);
        let d = star.len();
        // Link: for star triangle m = (v, x_m, y_m), the link edge (x_m, y_m).
        let mut xs = Vec::with_capacity(d + 1);
        let mut link = Vec::with_capacity(d); // (x, y, outer tri, cons)
        let mut cons_at = Vec::new(); // positions in xs of constrained neighbours
        for (m, &t) in star.iter().enumerate() {
            let tri = &self.tris[t as usize];
            let k = tri.index_of(v).expect("star");
            let (x, y) = (tri.v[nx(k)], tri.v[pv(k)]);
            xs.push(x);
            link.push((x, y, tri.n[k], tri.cons(k)));
            if tri.cons(pv(k)) {
                // edge (v, x)
                cons_at.push(m);
            }
        }
        let last = &self.tris[star[d - 1] as usize];
        let kl = last.index_of(v).expect("star");
        let open = last.n[nx(kl)] == NONE;
        if open {
            xs.push(last.v[pv(kl)]);
            if last.cons(nx(kl)) {
                cons_at.push(d);
            }
        }
        let not = |reason: &str| RemoveError::NotRemovable {
            v,
            reason: reason.to_string(),
        };
        let pt = |w: u32| &self.points[w as usize];
        // Sub-polygons (CCW vertex lists), each with its region flag; plus the joined segment.
        let mut polys: Vec<(Vec<u32>, bool)> = Vec::new();
        let mut joined: Option<(u32, u32)> = None;
        match (cons_at.len(), open) {
            (0, false) => {
                polys.push((xs.clone(), self.tris[star[0] as usize].region()));
            }
            (2, _) => {
                let (p, q) = (cons_at[0], cons_at[1]);
                let (a, b) = (xs[p], xs[q]);
                if on_segment(pt(v), pt(a), pt(b)) != SegmentPosition::Interior {
                    return Err(not("its two constrained edges are not collinear"));
                }
                joined = Some((a, b));
                if open {
                    if p != 0 || q != d {
                        return Err(not("unexpected hull configuration"));
                    }
                    polys.push((xs.clone(), self.tris[star[0] as usize].region()));
                } else {
                    let side_a: Vec<u32> = xs[p..=q].to_vec();
                    let mut side_b: Vec<u32> = xs[q..].to_vec();
                    side_b.extend_from_slice(&xs[..=p]);
                    polys.push((side_a, self.tris[star[p] as usize].region()));
                    polys.push((side_b, self.tris[star[q] as usize].region()));
                }
            }
            (0, true) => return Err(not("it lies on the convex hull but on no segment")),
            _ => {
                return Err(not(
                    "it is an endpoint of a constrained edge that does not continue through it",
                ));
            }
        }
        // Triangulate each polygon before changing anything.
        let mut new_tris: Vec<([u32; 3], bool)> = Vec::new();
        let mut scratch = Vec::new();
        for (poly, region) in &polys {
            if poly.len() < 3 {
                return Err(not("degenerate link polygon"));
            }
            scratch.clear();
            if !self.ear_clip(poly, &mut scratch) {
                return Err(not("its link polygon could not be triangulated"));
            }
            new_tris.extend(scratch.iter().map(|&tr| (tr, *region)));
        }
        // Mutate.
        for &t in &star {
            self.kill_tri(t);
        }
        self.kill_vertex(v);
        let mut ids = Vec::with_capacity(new_tris.len());
        for &(tv, region) in &new_tris {
            let tri = self.make_tri(tv, [NONE; 3], [false; 3], region);
            ids.push(self.alloc_tri(tri));
        }
        for (ni, &id) in ids.iter().enumerate() {
            for e in 0..3 {
                let tv = new_tris[ni].0;
                let (p, q) = (tv[nx(e)], tv[pv(e)]);
                let mut tri = self.tris[id as usize];
                if tri.n[e] != NONE {
                    continue;
                }
                if let Some(&(_, _, outer, cons)) = link.iter().find(|l| l.0 == p && l.1 == q) {
                    tri.n[e] = outer;
                    tri.set_cons(e, cons);
                    self.set_tri(id, tri);
                    if outer != NONE {
                        let ot = self.tris[outer as usize];
                        let oe = (0..3)
                            .find(|&oe| ot.v[nx(oe)] == q && ot.v[pv(oe)] == p)
                            .expect("outer triangle has the link edge");
                        self.set_neighbor(outer, oe, id);
                    }
                    continue;
                }
                let is_joined =
                    joined.is_some_and(|(a, b)| (p == a && q == b) || (p == b && q == a));
                let mate = (0..new_tris.len()).find_map(|nj| {
                    let ov = new_tris[nj].0;
                    (0..3)
                        .find(|&oe| ov[nx(oe)] == q && ov[pv(oe)] == p)
                        .map(|oe| (nj, oe))
                });
                match mate {
                    Some((nj, oe)) => {
                        tri.n[e] = ids[nj];
                        tri.set_cons(e, is_joined);
                        self.set_tri(id, tri);
                        let mut other = self.tris[ids[nj] as usize];
                        other.n[oe] = id;
                        other.set_cons(oe, is_joined);
                        self.set_tri(ids[nj], other);
                    }
                    None => {
                        // Only the closing hull edge of an open star has no mate.
                        tri.set_cons(e, is_joined);
                        self.set_tri(id, tri);
                    }
                }
            }
        }
        for &id in &ids {
            let tv = self.tris[id as usize].v;
            for w in tv {
                let cur = self.vtri[w as usize];
                if cur == NONE
                    || !self.tris[cur as usize].alive()
                    || self.tris[cur as usize].index_of(w).is_none()
                {
                    self.set_vtri(w, id);
                }
            }
        }
        self.steiner -= 1;
        self.zobrist ^= crate::point_hash(&self.points[v as usize]);
        self.hint = ids[0];
        let mut stack = std::mem::take(&mut self.stack);
        stack.clear();
        for &id in &ids {
            stack.extend([(id, 0), (id, 1), (id, 2)]);
        }
        self.legalize(&mut stack, false);
        self.stack = stack;
        Ok(())
    }

    /// Ear clipping of a simple CCW polygon, preferring Delaunay ears.
    fn ear_clip(&self, poly: &[u32], out: &mut Vec<[u32; 3]>) -> bool {
        let pt = |w: u32| &self.points[w as usize];
        let mut idx: Vec<u32> = poly.to_vec();
        while idx.len() > 3 {
            let m = idx.len();
            let mut chosen = None;
            let mut fallback = None;
            for i in 0..m {
                let (a, b, c) = (idx[(i + m - 1) % m], idx[i], idx[(i + 1) % m]);
                if orient(pt(a), pt(b), pt(c)) != Orientation::CounterClockwise {
                    continue;
                }
                let blocked = idx.iter().any(|&w| {
                    w != a
                        && w != b
                        && w != c
                        && orient(pt(a), pt(b), pt(w)) != Orientation::Clockwise
                        && orient(pt(b), pt(c), pt(w)) != Orientation::Clockwise
                        && orient(pt(c), pt(a), pt(w)) != Orientation::Clockwise
                });
                if blocked {
                    continue;
                }
                let delaunay = idx.iter().all(|&w| {
                    w == a
                        || w == b
                        || w == c
                        || incircle(pt(a), pt(b), pt(c), pt(w)) != CircleSide::Inside
                });
                if delaunay {
                    chosen = Some(i);
                    break;
                }
                if fallback.is_none() {
                    fallback = Some(i);
                }
            }
            let Some(i) = chosen.or(fallback) else {
                return false;
            };
            out.push([idx[(i + m - 1) % m], idx[i], idx[(i + 1) % m]]);
            idx.remove(i);
        }
        if orient(pt(idx[0]), pt(idx[1]), pt(idx[2])) != Orientation::CounterClockwise {
            return false;
        }
        out.push([idx[0], idx[1], idx[2]]);
        true
    }
}
