//! Owns the candidate generators: where a new Steiner point might go. Candidates are only
//! *proposals*: the search inserts each on trial into the exact CDT and keeps it only if the
//! exact result is good, so floats may steer (and screen) proposals but never decide.
//!
//! - [`local`]: points that fix one obtuse triangle (altitude foot, points on a constrained
//!   long edge, fan centres of the triangle with its neighbours, feet on other constrained
//!   edges, grid points on axis-parallel inputs, circumcentre, midpoint, centroid), in two
//!   efforts: the constructor's (threat-driven fallbacks, exact snaps) and the repair's
//!   (screened against the circumdisks every useful point must lie in);
//! - [`center`]: fan centres of a polygon (the first-place team's polygon-centre
//!   conditions);
//! - [`segment`]: points on a constrained segment from which a fan over a chain is
//!   non-obtuse;
//! - [`hole`]: single points that re-solve a hole left by removed Steiner points;
//! - [`axis`]: axis projections `(u.x, v.y)` of nearby vertex pairs (exact right angles that
//!   continue axis-parallel lines of points).

pub(crate) mod axis;
pub(crate) mod center;
pub(crate) mod global;
pub(crate) mod hole;
pub(crate) mod local;
pub(crate) mod segment;

use nonobtuse_exact::Point;

use crate::geom::MAX_CANDIDATE_BITS;

/// Drops oversized candidates, sorts by bit size (stable, deterministic) and removes
/// duplicates.
pub(crate) fn tidy(mut cands: Vec<Point>) -> Vec<Point> {
    cands.retain(|p| p.bit_size() <= MAX_CANDIDATE_BITS);
    cands.sort_by(|a, b| a.bit_size().cmp(&b.bit_size()).then(a.cmp(b)));
    cands.dedup();
    cands
}
