//! Owns the construction's tunable weights: one [`Strategy`] per construction attempt. Each
//! restart or reset of Phase A moves to the next attempt, and the attempt number picks the
//! weights below (the constants are the only place each default is written).

/// Obtuse triangles targeted per construction step.
pub(crate) const MAX_TARGETS: usize = 8;

/// Cost per halving of the distance below the crowding limit.
pub(crate) const CROWD_WEIGHT: f64 = 0.3;

/// Cost per needle triangle a move creates (net of the needles it destroys).
pub(crate) const SLIVER_WEIGHT: f64 = 0.7;

/// Cost per bit of a candidate's coordinates (a tie-breaker that keeps numbers small).
pub(crate) const BIT_WEIGHT: f64 = 0.004;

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
