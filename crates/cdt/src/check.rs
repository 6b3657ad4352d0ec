//! Full structural and geometric self-check.

use nonobtuse_exact::{CircleSide, Orientation, incircle, orient};

use crate::{Cdt, NONE, nx, pv};

impl Cdt {
    /// Checks every invariant of the structure and returns the first violation found:
    /// mutual neighbours with matching edges, positive orientation, symmetric constraint
    /// bits, locally Delaunay non-constrained edges (ties allowed), consistent region bits
    /// (they change only across constrained edges), the obtuse cache and count, the
    /// vertex → triangle map, free lists and the Steiner count.
    pub fn check_invariants(&self) -> Result<(), String> {
        let pt = |v: u32| &self.points[v as usize];
        let mut obtuse = 0usize;
        let mut used = vec![false; self.points.len()];
        for (t, tri) in self.tris.iter().enumerate() {
            if !tri.alive() {
                continue;
            }
            let t = t as u32;
            for &v in &tri.v {
                if v as usize >= self.points.len() || self.vtri[v as usize] == NONE {
                    return Err(format!("triangle {t} uses dead or unknown vertex {v}"));
                }
                used[v as usize] = true;
            }
            let [a, b, c] = tri.v;
            if orient(pt(a), pt(b), pt(c)) != Orientation::CounterClockwise {
                return Err(format!("triangle {t} {:?} is not counter-clockwise", tri.v));
            }
            let o = self.obtuse_of(tri.v);
            if o != tri.obtuse {
                return Err(format!(
                    "triangle {t}: cached obtuse corner {} but actual {}",
                    tri.obtuse, o
                ));
            }
            if tri.counts() {
                obtuse += 1;
            }
            for i in 0..3 {
                let (p, q) = (tri.v[nx(i)], tri.v[pv(i)]);
                let u = tri.n[i];
                if u == NONE {
                    if tri.region() && !tri.cons(i) {
                        return Err(format!(
                            "hull edge {p}-{q} of a region triangle is not constrained"
                        ));
                    }
                    continue;
                }
                let Some(ut) = self.tris.get(u as usize).filter(|x| x.alive()) else {
                    return Err(format!("triangle {t} edge {i}: neighbour {u} is dead"));
                };
                let Some(j) = (0..3).find(|&j| ut.n[j] == t) else {
                    return Err(format!(
                        "triangle {t} edge {i}: neighbour {u} does not point back"
                    ));
                };
                if ut.v[nx(j)] != q || ut.v[pv(j)] != p {
                    return Err(format!(
                        "triangle {t} edge {i}: neighbour {u} has another edge"
                    ));
                }
                if ut.cons(j) != tri.cons(i) {
                    return Err(format!(
                        "edge {p}-{q}: constrained bit differs between sides"
                    ));
                }
                if !tri.cons(i) {
                    if ut.region() != tri.region() {
                        return Err(format!(
                            "edge {p}-{q}: region changes across a non-constrained edge"
                        ));
                    }
                    let d = ut.v[j];
                    if incircle(pt(a), pt(b), pt(c), pt(d)) == CircleSide::Inside {
                        return Err(format!(
                            "edge {p}-{q} (triangles {t}, {u}) is not locally Delaunay"
                        ));
                    }
                }
            }
        }
        if obtuse != self.obtuse {
            return Err(format!(
                "obtuse count {} but {} obtuse region triangles",
                self.obtuse, obtuse
            ));
        }
        if self.obt_list.len() != obtuse {
            return Err(format!(
                "obtuse set has {} triangles but there are {obtuse}",
                self.obt_list.len()
            ));
        }
        for (i, &t) in self.obt_list.iter().enumerate() {
            let tri = self.tris.get(t as usize);
            if !tri.is_some_and(|x| x.counts()) || self.obt_pos.get(t as usize) != Some(&(i as u32))
            {
                return Err(format!("obtuse set entry {i} (triangle {t}) is stale"));
            }
        }
        let mut steiner = 0;
        for (v, &t) in self.vtri.iter().enumerate() {
            if t == NONE {
                if v < self.num_input {
                    return Err(format!("input vertex {v} is dead"));
                }
                if !self.free_verts.contains(&(v as u32)) {
                    return Err(format!("dead vertex {v} is not on the free list"));
                }
                continue;
            }
            if v >= self.num_input {
                steiner += 1;
            }
            let Some(tri) = self.tris.get(t as usize).filter(|x| x.alive()) else {
                return Err(format!("vertex {v} maps to dead triangle {t}"));
            };
            if tri.index_of(v as u32).is_none() {
                return Err(format!("vertex {v} maps to triangle {t} which lacks it"));
            }
            if !used[v] {
                return Err(format!("vertex {v} is in no triangle"));
            }
        }
        let zobrist = (self.num_input..self.vtri.len())
            .filter(|&v| self.vtri[v] != NONE)
            .fold(0u64, |h, v| h ^ crate::point_hash(&self.points[v]));
        if zobrist != self.zobrist {
            return Err("Steiner hash differs from the live Steiner set".to_string());
        }
        if steiner != self.steiner {
            return Err(format!(
                "Steiner count {} but {} live Steiner vertices",
                self.steiner, steiner
            ));
        }
        for &t in &self.free_tris {
            if self.tris.get(t as usize).is_none_or(|x| x.alive()) {
                return Err(format!("free triangle {t} is live or unknown"));
            }
        }
        let dead = self.tris.iter().filter(|t| !t.alive()).count();
        if dead != self.free_tris.len() {
            return Err(format!(
                "{dead} dead triangle slots but {} on the free list",
                self.free_tris.len()
            ));
        }
        if !self.is_triangle(self.hint) {
            return Err(format!("walk start {} is not a live triangle", self.hint));
        }
        Ok(())
    }
}
