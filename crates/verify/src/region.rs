//! Faces against the region: which faces are inside, that those are all triangles, that
//! nothing lies outside, and that the triangles' areas add up to the region's area exactly.

use nonobtuse_exact::{
    AngleClass, BigRational, Orientation, Point, PolygonPosition, angle_at, format_rational,
    orient, polygon_area2,
};
use nonobtuse_model::Instance;
use nonobtuse_model::geom::{ExactSum, PolygonLocator, cross};
use num_traits::{Signed, ToPrimitive, Zero};

use crate::faces::{Faces, head, tail};
use crate::graph::Graph;
use crate::order::cmp_points;
use crate::report::{Issue, IssueKind, issue};

/// What the face analysis counted.
pub(crate) struct Counts {
    pub triangles: usize,
    pub obtuse: Vec<[usize; 3]>,
    /// The triangles inside the region (CCW vertex triples, vertex `k`'s angle class at `k`)
    /// with the face's half-edges (half-edge `k` runs from vertex `k` to vertex `k + 1`).
    pub faces: Vec<([usize; 3], [AngleClass; 3], [usize; 3])>,
}

/// Twice the signed area of a face cycle.
fn area2(g: &Graph, cycle: &[usize]) -> BigRational {
    let mut s = ExactSum::default();
    for &h in cycle {
        s.add(cross(&g.pts[tail(g, h)], &g.pts[head(g, h)]));
    }
    s.total()
}

/// The face cycle encloses positive area (a bounded face, traced counter-clockwise).
///
/// At the lexicographically smallest vertex, visited once, the turn of the cycle has the sign
/// of its area; only when that vertex repeats or the turn is flat is the exact area summed.
fn is_bounded(g: &Graph, cycle: &[usize]) -> bool {
    let vs: Vec<usize> = cycle.iter().map(|&h| tail(g, h)).collect();
    let k = vs.len();
    let min = (0..k)
        .min_by(|&a, &b| cmp_points(&g.pts[vs[a]], &g.pts[vs[b]]))
        .unwrap_or(0);
    if k >= 3 && vs.iter().filter(|&&v| v == vs[min]).count() == 1 {
        let (prev, next) = (vs[(min + k - 1) % k], vs[(min + 1) % k]);
        match orient(&g.pts[prev], &g.pts[vs[min]], &g.pts[next]) {
            Orientation::CounterClockwise => return true,
            Orientation::Clockwise => return false,
            Orientation::Collinear => {}
        }
    }
    area2(g, cycle).is_positive()
}

fn list(vs: &[usize]) -> String {
    const SHOWN: usize = 12;
    let mut s: Vec<String> = vs.iter().take(SHOWN).map(|v| v.to_string()).collect();
    if vs.len() > SHOWN {
        s.push(format!("… {} more", vs.len() - SHOWN));
    }
    s.join(", ")
}

/// Union-find root with path halving.
fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// Average of a face's vertices: a marker for drawing (not necessarily inside the face).
fn marker(g: &Graph, vs: &[usize]) -> Point {
    let k = BigRational::from_integer((vs.len() as i64).into());
    let mut x = BigRational::zero();
    let mut y = BigRational::zero();
    for &v in vs {
        x += g.pts[v].x();
        y += g.pts[v].y();
    }
    Point::new(x / &k, y / k)
}

pub(crate) fn check(g: &Graph, f: &Faces, inst: &Instance, errors: &mut Vec<Issue>) -> Counts {
    let nv = g.pts.len();
    let nf = f.cycles.len();
    let locator = PolygonLocator::new(inst.boundary.iter().map(|&i| g.pts[i].clone()).collect());

    // Isolated points and connected components.
    let mut parent: Vec<usize> = (0..nv).collect();
    for e in &g.edges {
        let (a, b) = (find(&mut parent, e.u), find(&mut parent, e.v));
        if a != b {
            parent[a.max(b)] = a.min(b);
        }
    }
    let comp: Vec<usize> = (0..nv).map(|v| find(&mut parent, v)).collect();
    for v in 0..nv {
        if g.canon[v] == v && f.degree[v] == 0 {
            let what = if v < g.n {
                "input point"
            } else {
                "Steiner point"
            };
            errors.push(
                issue(
                    IssueKind::IsolatedPoint,
                    format!("{what} {v} at {} is on no edge", g.pts[v]),
                )
                .points([v])
                .at(&g.pts[v]),
            );
        }
    }
    let main = comp[g.canon[inst.boundary[0]]];
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); nv];
    for v in 0..nv {
        if f.degree[v] > 0 && comp[v] != main {
            members[comp[v]].push(v);
        }
    }
    let mut hole_inside = vec![false; nv];
    for (root, vs) in members.iter().enumerate() {
        if vs.is_empty() {
            continue;
        }
        let pos = locator.locate(&g.pts[vs[0]]);
        hole_inside[root] = pos == PolygonPosition::Inside;
        let place = if hole_inside[root] {
            "inside"
        } else {
            "outside"
        };
        errors.push(
            issue(
                IssueKind::Hole,
                format!(
                    "{} points ({}) {place} the region are not connected to the boundary: \
                     the face around them has a hole",
                    vs.len(),
                    list(vs)
                ),
            )
            .points(vs.iter().copied())
            .at(&g.pts[vs[0]]),
        );
    }

    // Inside faces: flood from the left of the boundary, never crossing it.
    let mut inside = vec![false; nf];
    let mut stack = Vec::new();
    for &(a, b) in &g.ccw_boundary {
        if let Some(e) = g.find(a, b) {
            let h = if g.edges[e].u == a { 2 * e } else { 2 * e + 1 };
            let face = f.face_of[h];
            if !inside[face] {
                inside[face] = true;
                stack.push(face);
            }
        }
    }
    while let Some(face) = stack.pop() {
        for &h in &f.cycles[face] {
            if !g.edges[h / 2].boundary {
                let other = f.face_of[h ^ 1];
                if !inside[other] {
                    inside[other] = true;
                    stack.push(other);
                }
            }
        }
    }
    // Bounded faces of components floating inside the region are inside too.
    let mut bounded_outside = vec![false; nf];
    for face in 0..nf {
        let root = comp[tail(g, f.cycles[face][0])];
        if root != main && hole_inside[root] {
            inside[face] = is_bounded(g, &f.cycles[face]);
        } else if !inside[face] {
            bounded_outside[face] = is_bounded(g, &f.cycles[face]);
        }
    }

    let mut counts = Counts {
        triangles: 0,
        obtuse: Vec::new(),
        faces: Vec::new(),
    };
    let mut is_triangle = vec![false; nf];
    for face in 0..nf {
        let cycle = &f.cycles[face];
        let vs: Vec<usize> = cycle.iter().map(|&h| tail(g, h)).collect();
        if bounded_outside[face] {
            errors.push(
                issue(
                    IssueKind::OutsideRegion,
                    format!("face ({}) lies outside the region", list(&vs)),
                )
                .points(vs.iter().copied())
                .at(&marker(g, &vs)),
            );
            continue;
        }
        if !inside[face] {
            continue;
        }
        for &h in cycle {
            if h & 1 == 0 && f.face_of[h ^ 1] == face {
                let e = &g.edges[h / 2];
                errors.push(
                    issue(
                        IssueKind::DanglingEdge,
                        format!("edge ({}, {}) has the same face on both sides", e.u, e.v),
                    )
                    .edges([[e.u, e.v]])
                    .at(&Point::midpoint(&g.pts[e.u], &g.pts[e.v])),
                );
            }
        }
        if vs.len() != 3 {
            errors.push(
                issue(
                    IssueKind::NonTriangularFace,
                    format!(
                        "non-triangular face with {} corners: ({})",
                        vs.len(),
                        list(&vs)
                    ),
                )
                .points(vs.iter().copied())
                .at(&marker(g, &vs)),
            );
            continue;
        }
        let (a, b, c) = (&g.pts[vs[0]], &g.pts[vs[1]], &g.pts[vs[2]]);
        if orient(a, b, c) != Orientation::CounterClockwise {
            errors.push(
                issue(
                    IssueKind::DegenerateTriangle,
                    format!(
                        "triangle ({}, {}, {}) has no positive area",
                        vs[0], vs[1], vs[2]
                    ),
                )
                .points(vs.iter().copied())
                .at(a),
            );
            continue;
        }
        is_triangle[face] = true;
        counts.triangles += 1;
        let angles = [angle_at(c, a, b), angle_at(a, b, c), angle_at(b, c, a)];
        if angles.contains(&AngleClass::Obtuse) {
            counts.obtuse.push([vs[0], vs[1], vs[2]]);
        }
        counts.faces.push((
            [vs[0], vs[1], vs[2]],
            angles,
            [cycle[0], cycle[1], cycle[2]],
        ));
    }

    // Edges with no inside face on either side (and not already part of an outside face).
    for (e, edge) in g.edges.iter().enumerate() {
        let (l, r) = (f.face_of[2 * e], f.face_of[2 * e + 1]);
        let floating_inside = comp[edge.u] != main && hole_inside[comp[edge.u]];
        if !inside[l]
            && !inside[r]
            && !bounded_outside[l]
            && !bounded_outside[r]
            && !edge.boundary
            && !floating_inside
        {
            errors.push(
                issue(
                    IssueKind::OutsideRegion,
                    format!("edge ({}, {}) lies outside the region", edge.u, edge.v),
                )
                .edges([[edge.u, edge.v]])
                .at(&Point::midpoint(&g.pts[edge.u], &g.pts[edge.v])),
            );
        }
    }
    for v in g.n..g.total {
        if g.canon[v] == v && locator.locate(&g.pts[v]) == PolygonPosition::Outside {
            errors.push(
                issue(
                    IssueKind::OutsideRegion,
                    format!("Steiner point {v} at {} is outside the region", g.pts[v]),
                )
                .points([v])
                .at(&g.pts[v]),
            );
        }
    }

    check_area(g, f, &is_triangle, locator.vertices(), errors);
    counts
}

/// Sum of the triangles' areas against the region's area, exactly.
///
/// The sum of `cross(tail, head)` over all half-edges of the triangles is twice their total
/// area; the two half-edges of an edge between two triangles cancel exactly, so only
/// half-edges without a triangle on the other side are summed. They are summed in chain order,
/// so partial sums along a split boundary segment telescope and denominators stay small.
fn check_area(
    g: &Graph,
    f: &Faces,
    is_triangle: &[bool],
    boundary: &[Point],
    errors: &mut Vec<Issue>,
) {
    let mut open: Vec<usize> = (0..f.face_of.len())
        .filter(|&h| is_triangle[f.face_of[h]] && !is_triangle[f.face_of[h ^ 1]])
        .collect();
    open.sort_by_key(|&h| (tail(g, h), h));
    let mut used = vec![false; open.len()];
    let first_from = |v: usize| open.partition_point(|&h| tail(g, h) < v);
    let mut sum = ExactSum::default();
    for s in 0..open.len() {
        let mut i = s;
        while !used[i] {
            used[i] = true;
            let h = open[i];
            sum.add(cross(&g.pts[tail(g, h)], &g.pts[head(g, h)]));
            let v = head(g, h);
            let mut j = first_from(v);
            while j < open.len() && tail(g, open[j]) == v && used[j] {
                j += 1;
            }
            if j < open.len() && tail(g, open[j]) == v {
                i = j;
            }
        }
    }
    let sum = sum.total();
    let region = polygon_area2(boundary);
    if sum != region {
        let two = BigRational::from_integer(2.into());
        let (t, r) = (&sum / &two, &region / &two);
        errors.push(issue(
            IssueKind::AreaMismatch,
            format!(
                "the triangles cover area {} (≈ {:.6e}) but the region has area {} (≈ {:.6e})",
                format_rational(&t),
                t.to_f64().unwrap_or(f64::NAN),
                format_rational(&r),
                r.to_f64().unwrap_or(f64::NAN)
            ),
        ));
    }
}
