//! Owns the search's tunable defaults: one [`Strategy`] per construction attempt (each
//! restart or reset of Phase A moves to the next attempt, and the attempt number picks the
//! weights below), and the candidate generators' effort in each phase. These constants are
//! the only place each default is written.

use crate::candidates::center::CentreEffort;
use crate::candidates::local::{LocalEffort, Polygons};
use crate::candidates::segment::SegmentEffort;

/// Obtuse triangles targeted per construction step.
pub(crate) const MAX_TARGETS: usize = 8;

/// Cost per halving of the distance below the crowding limit.
pub(crate) const CROWD_WEIGHT: f64 = 0.3;

/// Cost per needle triangle a move creates (net of the needles it destroys).
pub(crate) const SLIVER_WEIGHT: f64 = 0.7;

/// Cost per bit of a candidate's coordinates (a tie-breaker that keeps numbers small).
pub(crate) const BIT_WEIGHT: f64 = 0.004;

/// Phase A (construction): every kind of local candidate, including the exact circumcentre
/// and the grid point, over polygons grown from the triangle's cycle and the one-ring chains of
/// a constrained long edge; fan centres are snapped once near each of the best four
/// arrangement vertices, and the best two are also built exactly. Nothing is screened by
/// disks (the construction prices every candidate by trial).
pub(crate) const CONSTRUCTION_CANDIDATES: LocalEffort = LocalEffort {
    own_disk: false,
    ring_chains: true,
    polygons: Polygons::Grown,
    centres: CentreEffort {
        keep: 4,
        promising_only: false,
        snap_divs: &[1000.0],
        snap_on_vertex: false,
        exact_ranks: 2,
        exact_after_snap: true,
        cap_bits: false,
    },
    segment: SegmentEffort { screen_feet: false },
    exact_circumcentre: true,
    grid: true,
    axis_pairs: 0,
};

/// Phase B (repairs after a removal): cheaper candidates, each dropped in floating point
/// unless it lies in the triangle's own circumdisk and every disk the caller needs; fan
/// centres of the quad and the hex of neighbours, from the six best arrangement vertices with
/// at most one violation, snapped coarse to fine and built exactly only where no snap keeps
/// the count.
pub(crate) const REPAIR_CANDIDATES: LocalEffort = LocalEffort {
    own_disk: true,
    ring_chains: false,
    polygons: Polygons::NeighbourSets,
    centres: CentreEffort {
        keep: 6,
        promising_only: true,
        snap_divs: &[50.0, 1000.0, 50000.0],
        snap_on_vertex: true,
        exact_ranks: usize::MAX,
        exact_after_snap: false,
        cap_bits: true,
    },
    segment: SegmentEffort { screen_feet: true },
    exact_circumcentre: false,
    grid: false,
    axis_pairs: REPAIR_AXIS_PAIRS,
};

/// Axis projections per obtuse triangle in repairs (see `candidates::axis`).
pub(crate) const REPAIR_AXIS_PAIRS: usize = 2;

/// Axis projections over a hole's vertices tried per hole re-solve and relocation, after the
/// hole's other candidates.
pub(crate) const HOLE_AXIS_TRIALS: usize = 16;

/// Hole re-solves (Phase B): fan centres of a whole hole part, as in repairs but from the 24
/// best arrangement vertices (a hole has many more).
pub(crate) const HOLE_CENTRES: CentreEffort = CentreEffort {
    keep: 24,
    ..REPAIR_CANDIDATES.centres
};

/// Hole re-solves: points on the hole's constrained edges, screened as in repairs.
pub(crate) const HOLE_SEGMENTS: SegmentEffort = REPAIR_CANDIDATES.segment;

/// The weights of one construction attempt. Attempts cycle through three needle charges and
/// target counts (attempt mod 3) and, more slowly, three bit weights ((attempt / 2) mod 3),
/// so consecutive restarts of a stalled construction try different trade-offs.
///
/// | attempt mod 3 | needle weight | targets |
/// |---|---|---|
/// | 0 | `SLIVER_WEIGHT` | `MAX_TARGETS` |
/// | 1 | 2 × `SLIVER_WEIGHT` | `MAX_TARGETS / 2` |
/// | 2 | `SLIVER_WEIGHT / 2` | `3 × MAX_TARGETS / 2` |
///
/// Bit weight by (attempt / 2) mod 3: `BIT_WEIGHT`, 0, 5 × `BIT_WEIGHT`. On axis-parallel
/// inputs the needle and crowding charges are off (the grid method's thin rectangles split
/// into needles that are right-angled and final, and grid points sit close together).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Strategy {
    /// Cost per bit of a candidate's coordinates (a tie-breaker that keeps numbers small).
    pub bit_weight: f64,
    /// Cost per needle triangle a move creates (net).
    pub sliver_weight: f64,
    /// Cost per halving of a new point's distance below the crowding limit.
    pub crowd_weight: f64,
    /// Obtuse triangles targeted per construction step.
    pub max_targets: usize,
}

impl Strategy {
    /// The strategy of construction attempt `attempt` (0 for the first).
    pub(crate) fn for_attempt(attempt: u32, axis: bool) -> Strategy {
        let a = attempt as usize;
        Strategy {
            bit_weight: [BIT_WEIGHT, 0.0, 5.0 * BIT_WEIGHT][(a / 2) % 3],
            sliver_weight: if axis {
                0.0
            } else {
                [SLIVER_WEIGHT, 2.0 * SLIVER_WEIGHT, 0.5 * SLIVER_WEIGHT][a % 3]
            },
            crowd_weight: if axis { 0.0 } else { CROWD_WEIGHT },
            max_targets: [MAX_TARGETS, MAX_TARGETS / 2, MAX_TARGETS * 3 / 2][a % 3],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attempts_cycle_through_the_tables() {
        let s0 = Strategy::for_attempt(0, false);
        assert_eq!(
            (s0.bit_weight, s0.sliver_weight, s0.max_targets),
            (BIT_WEIGHT, SLIVER_WEIGHT, 8)
        );
        let s1 = Strategy::for_attempt(1, false);
        assert_eq!((s1.bit_weight, s1.max_targets), (BIT_WEIGHT, 4));
        let s2 = Strategy::for_attempt(2, false);
        assert_eq!((s2.bit_weight, s2.max_targets), (0.0, 12));
        assert_eq!(
            Strategy::for_attempt(3, false),
            Strategy::for_attempt(3 + 6, false)
        );
        let axis = Strategy::for_attempt(1, true);
        assert_eq!((axis.sliver_weight, axis.crowd_weight), (0.0, 0.0));
    }
}
