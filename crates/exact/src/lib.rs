//! Exact rational geometry for nonobtuse.
//!
//! Everything here is exact: [`Point`] holds rational coordinates, and every predicate
//! ([`orient`], [`angle_at`], [`incircle`], …) returns the true sign for those coordinates.
//! Predicates are *filtered*: a floating-point evaluation with a proven error bound decides
//! most calls, an `i128` evaluation decides small integer inputs and short rationals, and big
//! integers decide the rest (exact zeros — collinear points, right angles, cocircular quadruples — always reach
//! an exact stage, so those stages must be fast too).
//!
//! ```
//! use nonobtuse_exact::{Point, angle_at, AngleClass};
//! let a = Point::from_i64(0, 0);
//! let b = Point::from_i64(4, 0);
//! let c = Point::from_i64(4, 3);
//! assert_eq!(angle_at(&a, &b, &c), AngleClass::Right);
//! ```
//!
//! *See also* [`number`] for the CG:SHOP `"p/q"` coordinate syntax, and [`staged`] for
//! integer formulas written once and evaluated in the cheapest exact width.

#![deny(rustdoc::broken_intra_doc_links)]
#![warn(missing_docs)]

pub mod number;
mod point;
mod predicates;
pub mod staged;

pub use num_bigint::BigInt;
pub use num_rational::BigRational;
pub use number::{ParseNumberError, format_rational, parse_rational, simplest_between};
pub use point::Point;
pub use predicates::{
    AngleClass, CircleSide, Orientation, PolygonPosition, SegmentIntersection, SegmentPosition,
    angle_at, diametral_side, incircle, on_segment, orient, point_in_polygon, polygon_area2,
    segment_intersection,
};

/// An exact rational number (`num_rational::BigRational`), the type of every coordinate.
pub type Rational = BigRational;
