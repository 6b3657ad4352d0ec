//! Caps on hostile input: every reader (CLI and browser) refuses more than this with a clear
//! error instead of running out of memory or time. The web app mirrors these numbers in
//! `web/src/io/limits.ts`; change both together.

/// Largest JSON file (or zip entry) read: 64 MiB.
pub const MAX_JSON_BYTES: u64 = 64 * 1024 * 1024;

/// Largest total of uncompressed bytes read from one zip: 256 MiB (zip bombs).
pub const MAX_ZIP_TOTAL_BYTES: u64 = 256 * 1024 * 1024;

/// Most entries in one zip (files and folders, read or not): 10,000.
pub const MAX_ZIP_ENTRIES: usize = 10_000;

/// Most input points per instance, and most Steiner points per solution: 200,000.
pub const MAX_POINTS: usize = 200_000;

/// Most digits in one number (each of numerator and denominator): 4,096.
pub const MAX_DIGITS: usize = nonobtuse_exact::number::MAX_DIGITS;

/// Most boundary indices, constraints or edges in one file. A plane straight-line graph on
/// `n` points has fewer than `3n` edges; solutions add their Steiner points to the input's.
pub const MAX_EDGES: usize = 6 * MAX_POINTS;
