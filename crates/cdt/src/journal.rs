//! The undo journal ([`Cdt::checkpoint`], [`Cdt::rollback`], [`Cdt::commit`]) and the
//! low-level mutations that write to it: every change of a triangle slot, a vertex or a
//! free list goes through here, so a rollback restores the exact prior state.

use nonobtuse_exact::{AngleClass, Point, angle_at};

use crate::{Cdt, F_ALIVE, F_REGION, NO_OBTUSE, NONE, Tri, TriId, nx, pv};

#[derive(Debug, Clone)]
pub(crate) enum Undo {
    Tri(u32, Tri),
    TriPush,
    FreeTriPop(u32),
    FreeTriPush,
    VTri(u32, u32),
    VPoint(u32, Box<Point>),
    VertPush,
    FreeVertPop(u32),
    FreeVertPush,
}

/// A mark in the undo journal; pass it back to [`Cdt::rollback`] or [`Cdt::commit`].
#[derive(Debug)]
#[must_use = "a checkpoint must be rolled back or committed"]
pub struct Checkpoint {
    mark: usize,
    depth: usize,
    obtuse: usize,
    steiner: usize,
    hint: u32,
    zobrist: u64,
}

impl Cdt {
    // ---------------------------------------------------------------- journal

    /// Opens a checkpoint. While any checkpoint is open, every change is journaled.
    pub fn checkpoint(&mut self) -> Checkpoint {
        self.depth += 1;
        Checkpoint {
            mark: self.journal.len(),
            depth: self.depth,
            obtuse: self.obtuse,
            steiner: self.steiner,
            hint: self.hint,
            zobrist: self.zobrist,
        }
    }

    /// Undoes everything since `c` (which must be the innermost open checkpoint), restoring
    /// the exact prior state including ids and free lists.
    pub fn rollback(&mut self, c: Checkpoint) {
        assert_eq!(
            c.depth, self.depth,
            "rollback of a checkpoint that is not the innermost open one"
        );
        while self.journal.len() > c.mark {
            match self.journal.pop().expect("journal entry") {
                Undo::Tri(t, old) => {
                    let now = self.tris[t as usize].counts();
                    self.index_obtuse(t, now, old.counts());
                    self.tris[t as usize] = old;
                }
                Undo::TriPush => {
                    let t = self.tris.len() as u32 - 1;
                    let now = self.tris[t as usize].counts();
                    self.index_obtuse(t, now, false);
                    self.tris.pop();
                }
                Undo::FreeTriPop(t) => self.free_tris.push(t),
                Undo::FreeTriPush => {
                    self.free_tris.pop();
                }
                Undo::VTri(v, old) => self.vtri[v as usize] = old,
                Undo::VPoint(v, p) => self.points[v as usize] = *p,
                Undo::VertPush => {
                    self.points.pop();
                    self.vtri.pop();
                }
                Undo::FreeVertPop(v) => self.free_verts.push(v),
                Undo::FreeVertPush => {
                    self.free_verts.pop();
                }
            }
        }
        self.obtuse = c.obtuse;
        self.steiner = c.steiner;
        self.hint = c.hint;
        self.zobrist = c.zobrist;
        self.depth -= 1;
        self.generation = crate::fresh_generation();
    }

    /// Keeps everything since `c` (which must be the innermost open checkpoint). Changes
    /// stay journaled for enclosing checkpoints.
    pub fn commit(&mut self, c: Checkpoint) {
        assert_eq!(
            c.depth, self.depth,
            "commit of a checkpoint that is not the innermost open one"
        );
        self.depth -= 1;
        if self.depth == 0 {
            // The changes are now permanent: their triangles' vertices changed stars.
            let slots = self.touched_since(&c);
            for t in slots {
                let tri = self.tris[t as usize];
                if tri.alive() {
                    self.note_changed(tri.v);
                }
            }
            self.journal.clear();
        }
    }

    /// Live triangles created or changed (new vertex triple) since `c`, ascending.
    pub fn created_since(&self, c: &Checkpoint) -> Vec<TriId> {
        let mut old: Vec<(u32, Option<[u32; 3]>)> = Vec::new();
        let mut len = self.tris.len() as u32;
        // Walk backwards so that the earliest entry per triangle wins (it holds the state at c).
        let entries = &self.journal[c.mark.min(self.journal.len())..];
        // Count pushes to know which ids were pushed.
        let pushes = entries
            .iter()
            .filter(|e| matches!(e, Undo::TriPush))
            .count() as u32;
        let base = len - pushes;
        for e in entries.iter() {
            if let Undo::Tri(t, tri) = e
                && *t < base
            {
                old.push((*t, tri.alive().then_some(tri.v)));
            }
        }
        // Keep the first record per id.
        let mut seen: Vec<(u32, Option<[u32; 3]>)> = Vec::with_capacity(old.len());
        old.sort_by_key(|&(t, _)| t); // stable: first record first
        for (t, v) in old {
            if seen.last().map(|&(s, _)| s) != Some(t) {
                seen.push((t, v));
            }
        }
        let mut out = Vec::new();
        for (t, v) in seen {
            let now = &self.tris[t as usize];
            if now.alive() && v != Some(now.v) {
                out.push(t);
            }
        }
        while len > base {
            len -= 1;
            if self.tris[len as usize].alive() {
                out.push(len);
            }
        }
        out.sort_unstable();
        out
    }

    /// Every triangle slot written since `c` (live or dead now, including slots pushed
    /// since), ascending. A slot not listed holds the same triangle as at `c`, so a
    /// quantity summed over triangles can be updated from these slots and their
    /// neighbours alone.
    pub fn touched_since(&self, c: &Checkpoint) -> Vec<TriId> {
        let entries = &self.journal[c.mark.min(self.journal.len())..];
        let pushes = entries
            .iter()
            .filter(|e| matches!(e, Undo::TriPush))
            .count() as u32;
        let len = self.tris.len() as u32;
        let base = len - pushes;
        let mut out: Vec<TriId> = entries
            .iter()
            .filter_map(|e| match e {
                Undo::Tri(t, _) if *t < base => Some(*t),
                _ => None,
            })
            .chain(base..len)
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    // ---------------------------------------------------------------- low-level mutation

    #[inline]
    pub(crate) fn log(&mut self, u: Undo) {
        if self.depth > 0 {
            self.journal.push(u);
        }
    }

    /// Overwrites triangle slot `t`, keeping the obtuse count and set, the changed
    /// vertices and the journal.
    #[inline]
    pub(crate) fn set_tri(&mut self, t: u32, new: Tri) {
        let old = self.tris[t as usize];
        if old.counts() {
            self.obtuse -= 1;
        }
        if new.counts() {
            self.obtuse += 1;
        }
        self.index_obtuse(t, old.counts(), new.counts());
        if self.depth == 0 && new.alive() {
            self.note_changed(new.v);
        }
        self.log(Undo::Tri(t, old));
        self.tris[t as usize] = new;
    }

    /// Moves slot `t` into or out of the obtuse set when its status changes.
    #[inline]
    pub(crate) fn index_obtuse(&mut self, t: u32, was: bool, now: bool) {
        if was == now {
            return;
        }
        if now {
            if self.obt_pos.len() <= t as usize {
                self.obt_pos.resize(t as usize + 1, NONE);
            }
            self.obt_pos[t as usize] = self.obt_list.len() as u32;
            self.obt_list.push(t);
        } else {
            let i = self.obt_pos[t as usize] as usize;
            let last = self
                .obt_list
                .pop()
                .expect("an obtuse triangle is in the set");
            if last != t {
                self.obt_list[i] = last;
                self.obt_pos[last as usize] = i as u32;
            }
            self.obt_pos[t as usize] = NONE;
        }
    }

    /// The obtuse set from scratch (after a build wrote the slots directly).
    pub(crate) fn rebuild_obtuse_index(&mut self) {
        self.obt_list.clear();
        self.obt_pos = vec![NONE; self.tris.len()];
        for t in 0..self.tris.len() {
            if self.tris[t].counts() {
                self.obt_pos[t] = self.obt_list.len() as u32;
                self.obt_list.push(t as u32);
            }
        }
    }

    /// Records the vertices of a triangle written by a permanent change (bounded: past
    /// the cap the record says "everything", see [`Cdt::take_changed_vertices`]).
    #[inline]
    pub(crate) fn note_changed(&mut self, v: [u32; 3]) {
        let cap = 4 * self.points.len() + 1024;
        if let Some(list) = &mut self.changed {
            if list.len() + 3 > cap {
                self.changed = None;
            } else {
                list.extend_from_slice(&v);
            }
        }
    }

    #[inline]
    pub(crate) fn set_neighbor(&mut self, t: u32, i: usize, n: u32) {
        let mut tri = self.tris[t as usize];
        tri.n[i] = n;
        self.set_tri(t, tri);
    }

    /// In triangle `t`, replaces the neighbour pointer `old` by `new`.
    #[inline]
    pub(crate) fn replace_neighbor(&mut self, t: u32, old: u32, new: u32) {
        if t == NONE {
            return;
        }
        let tri = &self.tris[t as usize];
        let i = tri
            .n
            .iter()
            .position(|&w| w == old)
            .expect("neighbour relation is mutual");
        self.set_neighbor(t, i, new);
    }

    /// A new live triangle with its obtuse corner computed.
    pub(crate) fn make_tri(&self, v: [u32; 3], n: [u32; 3], cons: [bool; 3], region: bool) -> Tri {
        let mut flags = F_ALIVE;
        for (i, &c) in cons.iter().enumerate() {
            if c {
                flags |= 1 << i;
            }
        }
        if region {
            flags |= F_REGION;
        }
        Tri {
            v,
            n,
            flags,
            obtuse: self.obtuse_of(v),
        }
    }

    pub(crate) fn obtuse_of(&self, v: [u32; 3]) -> u8 {
        let p = |i: usize| &self.points[v[i] as usize];
        for i in 0..3 {
            if angle_at(p(nx(i)), p(i), p(pv(i))) == AngleClass::Obtuse {
                return i as u8;
            }
        }
        NO_OBTUSE
    }

    pub(crate) fn alloc_tri(&mut self, tri: Tri) -> u32 {
        if let Some(t) = self.free_tris.pop() {
            self.log(Undo::FreeTriPop(t));
            self.set_tri(t, tri);
            t
        } else {
            let t = self.tris.len() as u32;
            self.log(Undo::TriPush);
            self.tris.push(tri);
            if tri.counts() {
                self.obtuse += 1;
            }
            self.index_obtuse(t, false, tri.counts());
            if self.depth == 0 && tri.alive() {
                self.note_changed(tri.v);
            }
            t
        }
    }

    pub(crate) fn kill_tri(&mut self, t: u32) {
        self.set_tri(t, Tri::DEAD);
        self.free_tris.push(t);
        self.log(Undo::FreeTriPush);
    }

    #[inline]
    pub(crate) fn set_vtri(&mut self, v: u32, t: u32) {
        let old = self.vtri[v as usize];
        if old != t {
            self.log(Undo::VTri(v, old));
            self.vtri[v as usize] = t;
        }
    }

    pub(crate) fn alloc_vertex(&mut self, p: Point, t: u32) -> u32 {
        if let Some(v) = self.free_verts.pop() {
            self.log(Undo::FreeVertPop(v));
            let old = std::mem::replace(&mut self.points[v as usize], p);
            if self.depth > 0 {
                self.journal.push(Undo::VPoint(v, Box::new(old)));
            }
            self.set_vtri(v, t);
            v
        } else {
            let v = self.points.len() as u32;
            self.log(Undo::VertPush);
            self.points.push(p);
            self.vtri.push(t);
            v
        }
    }

    pub(crate) fn kill_vertex(&mut self, v: u32) {
        self.set_vtri(v, NONE);
        self.free_verts.push(v);
        self.log(Undo::FreeVertPush);
    }
}
