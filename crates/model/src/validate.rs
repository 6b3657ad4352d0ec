//! Geometric validation of instances: every problem is reported, with indices and points.

use nonobtuse_exact::{
    AngleClass, Orientation, Point, PolygonPosition, SegmentIntersection, angle_at, orient,
    segment_intersection,
};
use num_traits::Signed;

use crate::Instance;
use crate::error::InstanceError;
use crate::geom::{Aabb, PolygonLocator, overlapping_pairs, overlapping_pairs_between};

/// Checks an instance: indices in range, ≥ 3 distinct boundary vertices, no duplicate points,
/// a simple counter-clockwise boundary, and constraints that are proper segments, pairwise
/// non-crossing and non-overlapping, not crossing the boundary and inside the region, and
/// every input point in the closed region.
///
/// Returns every problem found. Pairs of segments are pre-filtered with float bounding boxes
/// (see [`crate::geom`]) and decided exactly, so large instances stay fast.
pub fn validate_instance(inst: &Instance) -> Result<(), Vec<InstanceError>> {
    let mut errors = Vec::new();
    let n = inst.points.len();
    let pts = &inst.points;

    // Indices first: later checks only look at items whose indices are valid.
    let mut boundary_ok = true;
    for (pos, &i) in inst.boundary.iter().enumerate() {
        if i >= n {
            boundary_ok = false;
            errors.push(InstanceError::IndexOutOfRange {
                location: format!("region_boundary[{pos}]"),
                index: i,
                num_points: n,
            });
        }
    }
    let mut constraint_ok = vec![true; inst.constraints.len()];
    for (pos, c) in inst.constraints.iter().enumerate() {
        for (end, &i) in c.iter().enumerate() {
            if i >= n {
                constraint_ok[pos] = false;
                errors.push(InstanceError::IndexOutOfRange {
                    location: format!("additional_constraints[{pos}][{end}]"),
                    index: i,
                    num_points: n,
                });
            }
        }
        if c[0] == c[1] && c[0] < n {
            constraint_ok[pos] = false;
            errors.push(InstanceError::DegenerateConstraint {
                position: pos,
                index: c[0],
            });
        }
    }
    if inst.boundary.len() < 3 {
        boundary_ok = false;
        errors.push(InstanceError::TooFewBoundaryVertices {
            count: inst.boundary.len(),
        });
    }
    let mut seen = vec![usize::MAX; n];
    for (pos, &i) in inst.boundary.iter().enumerate() {
        if i < n {
            if seen[i] != usize::MAX {
                boundary_ok = false;
                errors.push(InstanceError::RepeatedBoundaryIndex {
                    index: i,
                    first: seen[i],
                    second: pos,
                });
            } else {
                seen[i] = pos;
            }
        }
    }

    // Duplicate points: sort exactly, compare neighbours.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| pts[a].cmp(&pts[b]).then(a.cmp(&b)));
    let mut has_duplicates = false;
    for w in order.windows(2) {
        if pts[w[0]] == pts[w[1]] {
            has_duplicates = true;
            errors.push(InstanceError::DuplicatePoints {
                first: w[0].min(w[1]),
                second: w[0].max(w[1]),
                point: pts[w[0]].clone(),
            });
        }
    }
    // Zero-length segments (between duplicates) would confuse the segment predicates.
    let proper = |a: usize, b: usize| pts[a] != pts[b];

    let bsegs: Vec<[usize; 2]> = if boundary_ok {
        let k = inst.boundary.len();
        (0..k)
            .map(|i| [inst.boundary[i], inst.boundary[(i + 1) % k]])
            .collect()
    } else {
        Vec::new()
    };
    let bboxes: Vec<Aabb> = bsegs
        .iter()
        .map(|s| Aabb::of_segment(&pts[s[0]], &pts[s[1]]))
        .collect();
    let simple_before = errors.len();
    if boundary_ok && !has_duplicates {
        check_boundary_simple(pts, &bsegs, &bboxes, &mut errors);
    }
    let boundary_simple = boundary_ok && !has_duplicates && errors.len() == simple_before;
    if boundary_simple {
        let poly: Vec<Point> = inst.boundary.iter().map(|&i| pts[i].clone()).collect();
        let area2 = nonobtuse_exact::polygon_area2(&poly);
        if !area2.is_positive() {
            errors.push(InstanceError::BoundaryNotCcw { area2 });
        }
    }

    let cidx: Vec<usize> = (0..inst.constraints.len())
        .filter(|&c| constraint_ok[c] && proper(inst.constraints[c][0], inst.constraints[c][1]))
        .collect();
    let csegs: Vec<[usize; 2]> = cidx.iter().map(|&c| inst.constraints[c]).collect();
    let cboxes: Vec<Aabb> = csegs
        .iter()
        .map(|s| Aabb::of_segment(&pts[s[0]], &pts[s[1]]))
        .collect();
    check_constraints_pairwise(pts, &cidx, &csegs, &cboxes, &mut errors);
    if boundary_simple {
        check_constraints_in_region(inst, &cidx, &csegs, &cboxes, &bsegs, &bboxes, &mut errors);
    }

    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}

fn shares_endpoint(s: &[usize; 2], t: &[usize; 2]) -> Option<(usize, usize, usize)> {
    // Returns (shared, other end of s, other end of t).
    for (i, j) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
        if s[i] == t[j] {
            return Some((s[i], s[1 - i], t[1 - j]));
        }
    }
    None
}

/// Two segments from a common vertex `m` to `a` and `b` overlap iff they point the same way.
fn folds_back(pts: &[Point], m: usize, a: usize, b: usize) -> bool {
    orient(&pts[a], &pts[m], &pts[b]) == Orientation::Collinear
        && angle_at(&pts[a], &pts[m], &pts[b]) == AngleClass::Acute
}

fn check_boundary_simple(
    pts: &[Point],
    bsegs: &[[usize; 2]],
    bboxes: &[Aabb],
    errors: &mut Vec<InstanceError>,
) {
    for (i, j) in overlapping_pairs(bboxes) {
        let (s, t) = (&bsegs[i], &bsegs[j]);
        if let Some((m, a, b)) = shares_endpoint(s, t) {
            // Both ends shared (a 2-cycle) or folding back over each other.
            if a == b || folds_back(pts, m, a, b) {
                // Overlapping adjacent edges: report the shorter edge's far end.
                let at = if Point::distance2(&pts[m], &pts[a]) <= Point::distance2(&pts[m], &pts[b])
                {
                    pts[a].clone()
                } else {
                    pts[b].clone()
                };
                errors.push(InstanceError::BoundaryNotSimple {
                    edge1: *s,
                    edge2: *t,
                    at,
                });
            }
            continue;
        }
        let hit = segment_intersection(&pts[s[0]], &pts[s[1]], &pts[t[0]], &pts[t[1]]);
        let at = match hit {
            SegmentIntersection::None => continue,
            SegmentIntersection::Proper(p) | SegmentIntersection::Touch(p) => p,
            SegmentIntersection::Overlap => overlap_point(pts, s, t),
        };
        errors.push(InstanceError::BoundaryNotSimple {
            edge1: *s,
            edge2: *t,
            at,
        });
    }
}

/// A point of the shared piece of two overlapping collinear segments.
fn overlap_point(pts: &[Point], s: &[usize; 2], t: &[usize; 2]) -> Point {
    let (a, b) = ordered(&pts[s[0]], &pts[s[1]]);
    let (c, d) = ordered(&pts[t[0]], &pts[t[1]]);
    Point::midpoint(a.max(c), b.min(d))
}

fn ordered<'a>(p: &'a Point, q: &'a Point) -> (&'a Point, &'a Point) {
    if p <= q { (p, q) } else { (q, p) }
}

fn check_constraints_pairwise(
    pts: &[Point],
    cidx: &[usize],
    csegs: &[[usize; 2]],
    cboxes: &[Aabb],
    errors: &mut Vec<InstanceError>,
) {
    for (i, j) in overlapping_pairs(cboxes) {
        let (s, t) = (&csegs[i], &csegs[j]);
        let (first, second) = (cidx[i], cidx[j]);
        if let Some((m, a, b)) = shares_endpoint(s, t) {
            // Identical constraints are harmless repeats.
            if a != b && folds_back(pts, m, a, b) {
                let near =
                    if Point::distance2(&pts[m], &pts[a]) <= Point::distance2(&pts[m], &pts[b]) {
                        a
                    } else {
                        b
                    };
                let at = Point::midpoint(&pts[m], &pts[near]);
                errors.push(InstanceError::ConstraintsOverlap {
                    first,
                    second,
                    seg1: *s,
                    seg2: *t,
                    at,
                });
            }
            continue;
        }
        match segment_intersection(&pts[s[0]], &pts[s[1]], &pts[t[0]], &pts[t[1]]) {
            SegmentIntersection::Proper(at) => errors.push(InstanceError::ConstraintsCross {
                first,
                second,
                seg1: *s,
                seg2: *t,
                at,
            }),
            SegmentIntersection::Overlap => errors.push(InstanceError::ConstraintsOverlap {
                first,
                second,
                seg1: *s,
                seg2: *t,
                at: overlap_point(pts, s, t),
            }),
            // Touching at an endpoint just splits the other constraint there.
            SegmentIntersection::Touch(_) | SegmentIntersection::None => {}
        }
    }
}

fn check_constraints_in_region(
    inst: &Instance,
    cidx: &[usize],
    csegs: &[[usize; 2]],
    cboxes: &[Aabb],
    bsegs: &[[usize; 2]],
    bboxes: &[Aabb],
    errors: &mut Vec<InstanceError>,
) {
    let pts = &inst.points;
    // Points where each constraint meets the boundary split it into pieces that are each
    // entirely inside or entirely outside; one interior point per piece decides.
    let mut cuts: Vec<Vec<Point>> = csegs
        .iter()
        .map(|s| vec![pts[s[0]].clone(), pts[s[1]].clone()])
        .collect();
    let mut crossed = vec![false; csegs.len()];
    for (i, j) in overlapping_pairs_between(cboxes, bboxes) {
        let (s, t) = (&csegs[i], &bsegs[j]);
        let (a, b, c, d) = (&pts[s[0]], &pts[s[1]], &pts[t[0]], &pts[t[1]]);
        match segment_intersection(a, b, c, d) {
            SegmentIntersection::Proper(at) => {
                crossed[i] = true;
                errors.push(InstanceError::ConstraintCrossesBoundary {
                    constraint: cidx[i],
                    seg: *s,
                    boundary_edge: *t,
                    at,
                });
            }
            SegmentIntersection::Touch(p) => cuts[i].push(p),
            SegmentIntersection::Overlap => {
                cuts[i].push(c.clone());
                cuts[i].push(d.clone());
            }
            SegmentIntersection::None => {}
        }
    }
    let locator = PolygonLocator::new(inst.boundary.iter().map(|&i| pts[i].clone()).collect());
    for (index, point) in pts.iter().enumerate() {
        if locator.locate(point) == PolygonPosition::Outside {
            errors.push(InstanceError::PointOutsideRegion {
                index,
                point: point.clone(),
            });
        }
    }
    for (i, cut) in cuts.iter_mut().enumerate() {
        if crossed[i] {
            continue;
        }
        let s = &csegs[i];
        let (lo, hi) = ordered(&pts[s[0]], &pts[s[1]]);
        // Along a line, lexicographic order is the order along the segment.
        cut.retain(|p| p >= lo && p <= hi);
        cut.sort();
        cut.dedup();
        let mut probes: Vec<Point> = vec![pts[s[0]].clone(), pts[s[1]].clone()];
        probes.extend(cut.windows(2).map(|w| Point::midpoint(&w[0], &w[1])));
        if let Some(at) = probes
            .into_iter()
            .find(|p| locator.locate(p) == PolygonPosition::Outside)
        {
            errors.push(InstanceError::ConstraintOutsideRegion {
                constraint: cidx[i],
                seg: *s,
                at,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inst(coords: &[(i64, i64)], boundary: &[usize], constraints: &[[usize; 2]]) -> Instance {
        Instance {
            uid: "t".into(),
            points: coords.iter().map(|&(x, y)| Point::from_i64(x, y)).collect(),
            boundary: boundary.to_vec(),
            constraints: constraints.to_vec(),
            warnings: vec![],
        }
    }

    const SQ: [(i64, i64); 4] = [(0, 0), (10, 0), (10, 10), (0, 10)];

    #[test]
    fn valid_square_with_constraint() {
        let mut c = SQ.to_vec();
        c.push((5, 5));
        assert_eq!(
            validate_instance(&inst(&c, &[0, 1, 2, 3], &[[0, 4], [4, 2]])),
            Ok(())
        );
    }

    #[test]
    fn clockwise_and_bowtie() {
        let e = validate_instance(&inst(&SQ, &[0, 3, 2, 1], &[])).unwrap_err();
        assert!(
            matches!(e[..], [InstanceError::BoundaryNotCcw { .. }]),
            "{e:?}"
        );
        let e = validate_instance(&inst(&SQ, &[0, 1, 3, 2], &[])).unwrap_err();
        match &e[..] {
            [InstanceError::BoundaryNotSimple { at, .. }] => assert_eq!(*at, Point::from_i64(5, 5)),
            _ => panic!("{e:?}"),
        }
    }

    #[test]
    fn constraint_problems() {
        let mut c = SQ.to_vec();
        c.extend([(2, 2), (8, 8), (2, 8), (8, 2), (20, 20), (12, 5)]);
        // 4-5 and 6-7 cross at (5,5); 4-8 leaves the region through the corner (10,10)... and
        // 9 is outside, so 4-9 crosses the right edge.
        let e = validate_instance(&inst(&c, &[0, 1, 2, 3], &[[4, 5], [6, 7], [4, 9]])).unwrap_err();
        assert!(
            e.iter().any(|x| matches!(
                x,
                InstanceError::ConstraintsCross {
                    first: 0,
                    second: 1,
                    ..
                }
            )),
            "{e:?}"
        );
        assert!(
            e.iter().any(|x| matches!(
                x,
                InstanceError::ConstraintCrossesBoundary { constraint: 2, .. }
            )),
            "{e:?}"
        );
        let e = validate_instance(&inst(&c, &[0, 1, 2, 3], &[[2, 8]])).unwrap_err();
        assert!(
            e.iter().any(|x| matches!(
                x,
                InstanceError::ConstraintOutsideRegion { constraint: 0, .. }
            )),
            "{e:?}"
        );
        assert!(
            e.iter()
                .any(|x| matches!(x, InstanceError::PointOutsideRegion { index: 8, .. })),
            "{e:?}"
        );
    }

    #[test]
    fn constraint_through_reflex_corner_is_outside() {
        // An L-shaped region; the constraint from (2,8) to (8,2) passes outside near (5,5)
        // while touching the boundary only at the reflex corner region.
        let c = [
            (0, 0),
            (10, 0),
            (10, 4),
            (4, 4),
            (4, 10),
            (0, 10),
            (2, 8),
            (8, 2),
        ];
        let e = validate_instance(&inst(&c, &[0, 1, 2, 3, 4, 5], &[[6, 7]])).unwrap_err();
        assert!(!e.is_empty());
    }

    #[test]
    fn point_outside_region() {
        let mut c = SQ.to_vec();
        c.push((11, 5));
        let e = validate_instance(&inst(&c, &[0, 1, 2, 3], &[])).unwrap_err();
        assert!(
            matches!(e[..], [InstanceError::PointOutsideRegion { index: 4, .. }]),
            "{e:?}"
        );
    }

    #[test]
    fn index_duplicate_and_repeat_errors() {
        let mut c = SQ.to_vec();
        c.push((10, 10));
        let e = validate_instance(&inst(&c, &[0, 1, 2, 3, 1, 9], &[[0, 0]])).unwrap_err();
        assert!(
            e.iter()
                .any(|x| matches!(x, InstanceError::IndexOutOfRange { index: 9, .. }))
        );
        assert!(e.iter().any(|x| matches!(
            x,
            InstanceError::RepeatedBoundaryIndex {
                index: 1,
                first: 1,
                second: 4
            }
        )));
        assert!(e.iter().any(|x| matches!(
            x,
            InstanceError::DuplicatePoints {
                first: 2,
                second: 4,
                ..
            }
        )));
        assert!(e.iter().any(|x| matches!(
            x,
            InstanceError::DegenerateConstraint {
                position: 0,
                index: 0
            }
        )));
    }

    #[test]
    fn collinear_boundary_vertex_is_fine_but_spike_is_not() {
        let c = [(0, 0), (5, 0), (10, 0), (10, 10), (0, 10)];
        assert_eq!(validate_instance(&inst(&c, &[0, 1, 2, 3, 4], &[])), Ok(()));
        // 0 -> 2 -> 1 -> 3 -> 4: edge (2,1) folds back over (0,2).
        let e = validate_instance(&inst(&c, &[0, 2, 1, 3, 4], &[])).unwrap_err();
        assert!(
            e.iter()
                .any(|x| matches!(x, InstanceError::BoundaryNotSimple { .. })),
            "{e:?}"
        );
    }
}
