//! Faces of the planar graph: an exact rotation system and face tracing.
//!
//! Half-edge `2e` runs `u → v` of edge `e`, `2e + 1` runs back. Faces lie to the left of
//! their half-edges, so bounded faces are traced counter-clockwise.

use std::cmp::Ordering;

use nonobtuse_exact::{Orientation, Point, orient};

use crate::graph::Graph;
use crate::order::cmp_coord;

/// The traced faces.
pub(crate) struct Faces {
    /// Face of each half-edge.
    pub face_of: Vec<usize>,
    /// Half-edges of each face, in cycle order.
    pub cycles: Vec<Vec<usize>>,
    /// Degree of each vertex.
    pub degree: Vec<usize>,
}

pub(crate) fn tail(g: &Graph, h: usize) -> usize {
    let e = &g.edges[h / 2];
    if h & 1 == 0 { e.u } else { e.v }
}

pub(crate) fn head(g: &Graph, h: usize) -> usize {
    tail(g, h ^ 1)
}

/// Upper half-plane (angle in [0, π)) before the lower one.
fn half(p: &Point, q: &Point) -> u8 {
    let ((px, py), (qx, qy)) = (p.to_f64(), q.to_f64());
    match cmp_coord(q.y(), qy, p.y(), py) {
        Ordering::Greater => 0,
        Ordering::Less => 1,
        Ordering::Equal => u8::from(cmp_coord(q.x(), qx, p.x(), px) == Ordering::Less),
    }
}

/// Counter-clockwise angular order of directions `p → q1`, `p → q2` starting at +x, decided
/// exactly by half-plane and orientation (a pseudo-angle, no trigonometry).
fn by_angle(p: &Point, q1: &Point, q2: &Point) -> Ordering {
    half(p, q1)
        .cmp(&half(p, q2))
        .then_with(|| match orient(p, q1, q2) {
            Orientation::CounterClockwise => Ordering::Less,
            Orientation::Clockwise => Ordering::Greater,
            // Same direction (only with T-junctions, already reported): nearer first.
            Orientation::Collinear => Point::distance2(p, q1).cmp(&Point::distance2(p, q2)),
        })
}

/// Sorts the edges around every vertex and traces all faces.
pub(crate) fn trace(g: &Graph) -> Faces {
    let nv = g.pts.len();
    let nh = 2 * g.edges.len();
    let mut degree = vec![0usize; nv];
    for e in &g.edges {
        degree[e.u] += 1;
        degree[e.v] += 1;
    }
    // Outgoing half-edges per vertex in one flat array (CSR).
    let mut start = vec![0usize; nv + 1];
    for v in 0..nv {
        start[v + 1] = start[v] + degree[v];
    }
    let mut fill = start.clone();
    let mut rot = vec![0usize; nh];
    for h in 0..nh {
        let t = tail(g, h);
        rot[fill[t]] = h;
        fill[t] += 1;
    }
    let mut pos = vec![0usize; nh];
    for v in 0..nv {
        let p = &g.pts[v];
        let slice = &mut rot[start[v]..start[v + 1]];
        slice.sort_by(|&a, &b| by_angle(p, &g.pts[head(g, a)], &g.pts[head(g, b)]).then(a.cmp(&b)));
        for (i, &h) in slice.iter().enumerate() {
            pos[h] = i;
        }
    }
    // Arriving at v along h, leave by the edge just clockwise of the way back.
    let next = |h: usize| {
        let t = h ^ 1;
        let v = tail(g, t);
        let d = degree[v];
        rot[start[v] + (pos[t] + d - 1) % d]
    };
    let mut face_of = vec![usize::MAX; nh];
    let mut cycles = Vec::new();
    for h0 in 0..nh {
        if face_of[h0] != usize::MAX {
            continue;
        }
        let f = cycles.len();
        let mut cycle = Vec::new();
        let mut h = h0;
        while face_of[h] == usize::MAX {
            face_of[h] = f;
            cycle.push(h);
            h = next(h);
        }
        cycles.push(cycle);
    }
    Faces {
        face_of,
        cycles,
        degree,
    }
}
