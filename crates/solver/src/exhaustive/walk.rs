//! The cluster walk: [`Search::improve`] one cluster at a time, so a caller can stop
//! between clusters.

use super::*;

/// What one [`Walk::step`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WalkStep {
    /// A cluster re-solve saved a point (or made a plateau move).
    Improved,
    /// One cluster was tried without success.
    Tried,
    /// No cluster is left to try (or the search's node budget ran out).
    Done,
}

/// The cluster walk of [`Search::improve`] one cluster at a time, so a caller can stop
/// between clusters (anytime): passes over the clusters of 1 to `max_cluster` nearby
/// Steiner points, keeping the first re-solve with one point fewer; when a pass finds
/// none, up to `plateau_moves` passes that keep the count but end in a state not visited
/// before (clusters of 2 and more), each followed by improving passes again.
#[derive(Debug, Clone)]
pub struct Walk {
    max_cluster: usize,
    cluster_nodes: u64,
    plateau_left: usize,
    visited: Vec<u64>,
    plateau: bool,
    m: usize,
    idx: usize,
    seen: Vec<Vec<VertexId>>,
    done: bool,
}

impl Walk {
    /// A walk from the non-obtuse `cdt`.
    pub fn new(cdt: &Cdt, max_cluster: usize, cluster_nodes: u64, plateau_moves: usize) -> Walk {
        Walk {
            max_cluster,
            cluster_nodes,
            plateau_left: plateau_moves,
            visited: vec![cdt.steiner_hash()],
            plateau: false,
            m: 1,
            idx: 0,
            seen: Vec::new(),
            done: cdt.obtuse_count() != 0,
        }
    }

    fn restart_pass(&mut self, plateau: bool) {
        self.plateau = plateau;
        self.m = if plateau { 2 } else { 1 };
        self.idx = 0;
        self.seen.clear();
    }

    /// The next untried cluster of the current pass, advancing the cursor; `None` when the
    /// pass is over.
    fn next_cluster(&mut self, cdt: &Cdt) -> Option<Vec<VertexId>> {
        let steiner = cdt.steiner_vertices();
        while self.m <= self.max_cluster && steiner.len() >= self.m {
            while self.idx < steiner.len() {
                let s = steiner[self.idx];
                self.idx += 1;
                let mut cluster = nearest(cdt, s, &steiner, self.m);
                cluster.sort_unstable();
                if !self.seen.contains(&cluster) {
                    self.seen.push(cluster.clone());
                    return Some(cluster);
                }
            }
            self.m += 1;
            self.idx = 0;
            self.seen.clear();
        }
        None
    }

    /// Tries the next cluster on `cdt` (which must be the state the walk left).
    pub fn step(&mut self, search: &mut Search, cdt: &mut Cdt) -> WalkStep {
        loop {
            if self.done {
                return WalkStep::Done;
            }
            if search.stats.nodes >= search.max_nodes {
                search.stats.exhausted = true;
                self.done = true;
                return WalkStep::Done;
            }
            let Some(cluster) = self.next_cluster(cdt) else {
                // Pass over: a plateau pass follows an improving one while moves are left.
                if self.plateau || self.plateau_left == 0 {
                    self.done = true;
                    return WalkStep::Done;
                }
                self.plateau_left -= 1;
                self.restart_pass(true);
                continue;
            };
            let plateau = self.plateau;
            if search.resolve_cluster(cdt, &cluster, self.cluster_nodes, plateau, &self.visited) {
                self.visited.push(cdt.steiner_hash());
                self.restart_pass(false);
                return WalkStep::Improved;
            }
            return WalkStep::Tried;
        }
    }

    /// The walk has nothing left to try.
    pub fn is_done(&self) -> bool {
        self.done
    }
}

/// `s` and the `m − 1` Steiner points nearest to it (float distance, ties by id).
fn nearest(cdt: &Cdt, s: VertexId, steiner: &[VertexId], m: usize) -> Vec<VertexId> {
    let (sx, sy) = cdt.point(s).to_f64();
    let mut by: Vec<(f64, VertexId)> = steiner
        .iter()
        .map(|&v| {
            let (x, y) = cdt.point(v).to_f64();
            ((x - sx).powi(2) + (y - sy).powi(2), v)
        })
        .collect();
    by.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    by.into_iter().take(m).map(|b| b.1).collect()
}
