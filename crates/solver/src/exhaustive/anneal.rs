//! Position annealing for small instances: a search over where `m` free Steiner points
//! sit, continuously, instead of over which candidate points to insert. The candidate
//! generators propose points that fix one obtuse triangle at a time; on small instances
//! the best-known configurations often use interior points that fix nothing alone and only
//! work together (found by `examples/discover`, which this module productises).
//!
//! A configuration is `m` free points (interior ones on a fine dyadic grid, segment ones
//! at a dyadic parameter of their segment or at the exact foot of a vertex). Its state is
//! the exact CDT of the input plus those points plus the *forced feet*: while an obtuse
//! corner faces a constrained edge, the exact foot of its altitude on that edge is
//! inserted (a point on a segment with one inner neighbour needs two right angles there,
//! so such feet are where a solution puts them). The energy is the summed excess over 90°
//! of the obtuse angles (floats steer the walk), half a point per obtuse triangle, and three
//! per point above the target. A state counts only when its exact CDT has no obtuse triangle
//! and at most `target` Steiner points.
//!
//! The walk only succeeds with the right split between free points and forced feet, which
//! is not known in advance: restarts try `m` around the target minus the best state's points
//! on segments ([`split_order`]), starting from random points or from the best state's
//! interior points. Everything is drawn from the seed and counted in iterations, so a seed
//! and an iteration count reproduce a run.

use nonobtuse_cdt::Cdt;
use nonobtuse_exact::{BigInt, BigRational, Point, SegmentPosition, on_segment};
use rand_core::SeedableRng;
use rand_pcg::Pcg64;

use crate::rng::{below, unit};

/// Iterations of one restart's cooling schedule. The 7-point configuration of a 10-point
/// challenge set was found after 161,000 and 263,000 iterations of two 300,000-iteration
/// runs.
const RESTART_ITERS: u64 = 300_000;
/// Start temperature of the geometric cooling (degrees of angle excess).
const T_HI: f64 = 5.0;
/// `ln(T_LO / T_HI)` for the end temperature `T_LO` = 0.02: a literal, so that no libm
/// function enters the walk.
const LN_COOLING: f64 = -5.521_460_917_862_246;
/// Other free-point counts tried per target, around the likely one.
const MAX_FEET_SPLIT: usize = 4;
/// Probability that a move re-places a point at random instead of nudging it.
const JUMP: f64 = 0.03;
/// Probability that a segment point jumps to the foot of a random vertex.
const FOOT_JUMP: f64 = 0.22;
/// Probability that a fresh random point is put on an input segment.
const ON_SEGMENT: f64 = 0.4;

/// A free Steiner point of a configuration.
#[derive(Clone)]
struct Free {
    p: Point,
    /// The input segment the point lies on (None: interior).
    seg: Option<usize>,
}

/// Simulated annealing over Steiner positions for one target count.
pub struct Anneal {
    /// The CDT of the input alone; every evaluation inserts into it and rolls back.
    base: Cdt,
    /// Input points (feet of them are segment moves).
    inputs: Vec<Point>,
    /// Constrained segments of the input (boundary and constraints).
    segs: Vec<(Point, Point)>,
    /// Region triangles of `base`, where random interior points are drawn.
    region: Vec<u32>,
    /// Diagonal of the input's bounding box: the scale of every move.
    diam: f64,
    /// Grid of interior points: multiples of `2^-grid_bits`.
    grid_bits: u32,
    rng: Pcg64,
    /// A state with at most this many points added to `base` is sought.
    target: usize,
    /// Iterations of one restart's cooling schedule.
    restart_iters: u64,
    /// Restarts for this target so far.
    restart: u64,
    cur: Vec<Free>,
    energy: f64,
    iter: u64,
    /// Interior points of the best state (some restarts start from them).
    start: Vec<Point>,
    /// Free points the restart cycle starts from (see [`Anneal::begin_restart`]).
    m0: usize,
    /// Random points of this restart may lie on segments.
    mixed: bool,
    /// Iterations done over all targets.
    iterations: u64,
}

impl Anneal {
    /// An annealer for the input CDT `base` (no Steiner points), seeded.
    pub fn new(base: Cdt, inputs: Vec<Point>, seed: u64) -> Anneal {
        let segs = base
            .constrained_edges()
            .into_iter()
            .map(|[a, b]| (base.point(a).clone(), base.point(b).clone()))
            .collect();
        let region = base.region_triangles();
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in &inputs {
            let (x, y) = p.to_f64();
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        let diam = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt().max(1.0);
        // A grid 10^-7 of the diameter fine, coarse enough that grid coordinates times its
        // denominator stay below 2^62 (inputs are below 2^31).
        let grid_bits = (1e7 / diam).log2().ceil().clamp(0.0, 30.0) as u32;
        Anneal {
            base,
            inputs,
            segs,
            region,
            diam,
            grid_bits,
            rng: Pcg64::seed_from_u64(seed),
            target: 0,
            restart_iters: RESTART_ITERS,
            restart: 0,
            cur: Vec::new(),
            energy: f64::INFINITY,
            iter: u64::MAX,
            start: Vec::new(),
            m0: 1,
            mixed: false,
            iterations: 0,
        }
    }

    /// A local annealer: `base` is a state from which the Steiner points `removed` were
    /// taken out; it looks for at most `removed.len() − 1` points (with their forced feet)
    /// that leave `base` non-obtuse, drawn and moved within a disk around the removed
    /// points, restarts of `restart_iters` iterations starting from them or at random.
    pub fn around(
        base: Cdt,
        inputs: Vec<Point>,
        seed: u64,
        removed: &[Point],
        restart_iters: u64,
    ) -> Anneal {
        let pts: Vec<(f64, f64)> = removed.iter().map(Point::to_f64).collect();
        let k = pts.len().max(1) as f64;
        let cx = pts.iter().map(|p| p.0).sum::<f64>() / k;
        let cy = pts.iter().map(|p| p.1).sum::<f64>() / k;
        let spread = pts
            .iter()
            .map(|p| (p.0 - cx).hypot(p.1 - cy))
            .fold(0.0, f64::max);
        let radius = (1.5 * spread).max(1.0);
        let mut a = Anneal::new(base, inputs, seed);
        a.diam = 2.0 * radius;
        let inside = |x: f64, y: f64| (x - cx).hypot(y - cy) <= radius;
        let near = |t: u32| {
            let [p, q, r] = a.base.triangle_points(t).map(|p| p.to_f64());
            inside((p.0 + q.0 + r.0) / 3.0, (p.1 + q.1 + r.1) / 3.0)
                || [p, q, r].iter().any(|v| inside(v.0, v.1))
        };
        let region: Vec<u32> = a.region.iter().copied().filter(|&t| near(t)).collect();
        if !region.is_empty() {
            a.region = region;
        }
        a.segs.retain(|(p, q)| {
            let ((x0, y0), (x1, y1)) = (p.to_f64(), q.to_f64());
            inside(x0, y0) || inside(x1, y1) || inside((x0 + x1) / 2.0, (y0 + y1) / 2.0)
        });
        a.restart_iters = restart_iters;
        a.target = removed.len().saturating_sub(1);
        a.start_from(removed.to_vec());
        a
    }

    /// Looks for states with at most `target` Steiner points from now on; `best` is the
    /// best state known (its interior points seed every other restart). A new target starts
    /// the restart cycle afresh.
    pub fn set_target(&mut self, target: usize, best: &Cdt) {
        if target == self.target {
            return;
        }
        self.target = target;
        self.restart = 0;
        self.iter = u64::MAX;
        let points = best.steiner_vertices().into_iter();
        self.start_from(points.map(|v| best.point(v).clone()).collect());
    }

    /// Takes the restarts' start from the Steiner points of the best state known: its
    /// interior points, and `m0`, the target minus its points on segments.
    fn start_from(&mut self, points: Vec<Point>) {
        let total = points.len();
        self.start = points
            .into_iter()
            .filter(|p| !self.on_any_segment(p))
            .collect();
        let on_segments = total - self.start.len();
        self.m0 = self
            .target
            .saturating_sub(on_segments)
            .clamp(1, self.target.max(2) - 1);
    }

    /// Iterations done over all targets (the annealing's deterministic clock).
    pub fn iterations(&self) -> u64 {
        self.iterations
    }

    /// Energy of the current configuration.
    pub fn energy(&self) -> f64 {
        self.energy
    }

    /// The target count being sought (0 before the first [`Anneal::set_target`]).
    pub fn target(&self) -> usize {
        self.target
    }

    fn on_any_segment(&self, p: &Point) -> bool {
        self.segs
            .iter()
            .any(|(a, b)| on_segment(p, a, b) == SegmentPosition::Interior)
    }

    /// Runs up to `n` iterations; returns a non-obtuse state with at most `target` Steiner
    /// points if one is reached (the next call goes on with a new restart).
    pub fn run(&mut self, n: u64) -> Option<Cdt> {
        if self.target == 0 {
            return None;
        }
        for _ in 0..n {
            if self.iter >= self.restart_iters {
                self.begin_restart();
                continue;
            }
            self.iterations += 1;
            if self.iterate() {
                self.iter = u64::MAX;
                return self.state();
            }
        }
        None
    }

    /// Starts the next restart. The free-point count `m` follows [`split_order`] around
    /// `m0`, the target minus the best state's points on segments (its likely forced feet);
    /// each block of three restarts has its own start, in turn: random interior points, the
    /// best state's interior points (topped up at random), random points of which some lie
    /// on segments.
    fn begin_restart(&mut self) {
        let order = split_order(self.m0, self.target);
        let splits = order.len() as u64;
        let m = order[(self.restart % splits) as usize];
        // The start changes every three restarts (one block of `split_order`).
        let variant = (self.restart / 3) % 3;
        self.restart += 1;
        self.iter = 0;
        self.mixed = variant == 2;
        self.cur.clear();
        if variant == 1 {
            let mut pool = self.start.clone();
            while pool.len() > m {
                let i = below(&mut self.rng, pool.len());
                pool.swap_remove(i);
            }
            self.cur
                .extend(pool.into_iter().map(|p| Free { p, seg: None }));
        }
        while self.cur.len() < m {
            let f = self.random_point();
            self.cur.push(f);
        }
        self.energy = self.evaluate().map_or(f64::INFINITY, |(e, _, _)| e);
    }

    /// One Metropolis move; true when it reached a state that counts.
    fn iterate(&mut self) -> bool {
        let t = self.iter as f64 / self.restart_iters as f64;
        self.iter += 1;
        let temp = T_HI * exp(t * LN_COOLING);
        let i = below(&mut self.rng, self.cur.len());
        let old = self.cur[i].clone();
        let r = unit(&mut self.rng);
        if r < JUMP {
            self.cur[i] = self.random_point();
        } else if let Some(s) = old.seg {
            let (a, b) = self.segs[s].clone();
            if r < JUMP + FOOT_JUMP {
                let pool = self.inputs.len() + self.cur.len();
                let j = below(&mut self.rng, pool);
                let v = if j < self.inputs.len() {
                    self.inputs[j].clone()
                } else {
                    self.cur[j - self.inputs.len()].p.clone()
                };
                match Point::foot_inside_segment(&v, &a, &b) {
                    Some(f) => self.cur[i].p = f,
                    None => return false,
                }
            } else {
                let tp = Point::projection_parameter(&old.p, &a, &b)
                    .and_then(|t| num_traits::ToPrimitive::to_f64(&t))
                    .unwrap_or(0.5);
                let len = Point::distance2_f64(&a, &b).sqrt().max(1e-300);
                let sigma = self.step_size() / len;
                let n = self.normal();
                self.cur[i].p = on_segment_at(&a, &b, tp + sigma * n);
            }
        } else {
            let (x, y) = old.p.to_f64();
            let sigma = self.step_size();
            let (nx, ny) = (self.normal(), self.normal());
            match self.snap(x + sigma * nx, y + sigma * ny) {
                Some(p) => self.cur[i].p = p,
                None => return false,
            }
        }
        match self.evaluate() {
            Some((e, obtuse, total)) => {
                if e <= self.energy || unit(&mut self.rng) < exp(-(e - self.energy) / temp) {
                    self.energy = e;
                    return obtuse == 0 && total <= self.target;
                }
                self.cur[i] = old;
            }
            None => self.cur[i] = old,
        }
        false
    }

    /// A move's scale: log-uniform between 10^-4 and 10^-1 of the diameter.
    fn step_size(&mut self) -> f64 {
        self.diam * 1e-4 * exp(3.0 * std::f64::consts::LN_10 * unit(&mut self.rng))
    }

    /// A deviate of mean 0 and variance 1, close to normal: the centred sum of four uniform
    /// ones (Irwin–Hall), scaled.
    fn normal(&mut self) -> f64 {
        let sum: f64 = (0..4).map(|_| unit(&mut self.rng)).sum();
        (sum - 2.0) * 3f64.sqrt()
    }

    /// The grid point nearest `(x, y)` (None if it is not finite or too large).
    fn snap(&self, x: f64, y: f64) -> Option<Point> {
        let scale = (1u64 << self.grid_bits) as f64;
        let (gx, gy) = ((x * scale).round(), (y * scale).round());
        let limit = (1u64 << 62) as f64;
        if !(gx.abs() < limit && gy.abs() < limit) {
            return None;
        }
        let d = 1i64 << self.grid_bits;
        Point::from_ratios(gx as i64, d, gy as i64, d)
    }

    /// A random point: on a random segment, or uniformly in a random region triangle.
    fn random_point(&mut self) -> Free {
        if self.mixed && !self.segs.is_empty() && unit(&mut self.rng) < ON_SEGMENT {
            let s = below(&mut self.rng, self.segs.len());
            let t = unit(&mut self.rng);
            let (a, b) = &self.segs[s];
            return Free {
                p: on_segment_at(a, b, t),
                seg: Some(s),
            };
        }
        let t = self.region[below(&mut self.rng, self.region.len())];
        let [a, b, c] = self.base.triangle_points(t).map(|p| p.to_f64());
        let (mut u, mut v) = (unit(&mut self.rng), unit(&mut self.rng));
        if u + v > 1.0 {
            u = 1.0 - u;
            v = 1.0 - v;
        }
        let x = a.0 + u * (b.0 - a.0) + v * (c.0 - a.0);
        let y = a.1 + u * (b.1 - a.1) + v * (c.1 - a.1);
        // The vertices of a region triangle are finite and below 2^31: the snap succeeds.
        let p = self
            .snap(x, y)
            .unwrap_or_else(|| self.base.point(0).clone());
        Free { p, seg: None }
    }

    /// Energy, obtuse count and Steiner count of the current configuration (None if a point
    /// could not be inserted: outside the region, or on a vertex).
    fn evaluate(&mut self) -> Option<(f64, usize, usize)> {
        let cp = self.base.checkpoint();
        let result = self.build().map(|total| {
            let over = total.saturating_sub(self.target) as f64;
            let obtuse = self.base.obtuse_count();
            (
                angle_excess(&self.base) + 0.5 * obtuse as f64 + 3.0 * over,
                obtuse,
                total,
            )
        });
        self.base.rollback(cp);
        result
    }

    /// Inserts the configuration and its forced feet into `base`; the Steiner count.
    fn build(&mut self) -> Option<usize> {
        for f in &self.cur {
            self.base.insert(f.p.clone()).ok()?;
        }
        let cap = (self.target + 4).saturating_sub(self.cur.len());
        Some(self.cur.len() + forced_feet(&mut self.base, cap))
    }

    /// The current configuration's state, if it counts (built on a copy of the base, so
    /// it carries no journal).
    fn state(&self) -> Option<Cdt> {
        let mut s = self.base.clone();
        for f in &self.cur {
            s.insert(f.p.clone()).ok()?;
        }
        let cap = (self.target + 4).saturating_sub(self.cur.len());
        let total = self.cur.len() + forced_feet(&mut s, cap);
        (total <= self.target && s.obtuse_count() == 0).then_some(s)
    }
}

/// Free-point counts in the order restarts try them: `m0` two restarts in three (on the
/// 10-point set of the tests every success came from `m0`, in about a third of its
/// restarts), the third `m0 − 1, m0 + 1, m0 − 2, m0 + 2` in turn, where within `1..target`.
fn split_order(m0: usize, target: usize) -> Vec<usize> {
    let top = target.saturating_sub(1).max(1);
    let m0 = m0.clamp(1, top);
    let mut order = Vec::new();
    for d in 1..=MAX_FEET_SPLIT as i64 {
        let m = m0 as i64 + if d % 2 == 1 { -(d + 1) / 2 } else { d / 2 };
        if m >= 1 && m <= top as i64 {
            order.extend([m0, m0, m as usize]);
        }
    }
    if order.is_empty() {
        order.push(m0);
    }
    order
}

/// The point at parameter `t` (clamped inside, on a 2^-16 grid) of segment `a b`.
fn on_segment_at(a: &Point, b: &Point, t: f64) -> Point {
    let q = 1i64 << 16;
    let k = (t.clamp(1e-6, 1.0 - 1e-6) * q as f64).round() as i64;
    let k = k.clamp(1, q - 1);
    Point::lerp(a, b, &BigRational::new(BigInt::from(k), BigInt::from(q)))
}

/// Inserts the exact foot of the altitude from an obtuse corner onto the constrained edge
/// it faces, while there is one and fewer than `cap` went in; the number inserted.
fn forced_feet(cdt: &mut Cdt, cap: usize) -> usize {
    let mut added = 0;
    while added < cap {
        let foot = cdt.obtuse_triangles().into_iter().find_map(|t| {
            let c = cdt.obtuse_corner(t)?;
            if !cdt.is_constrained(t, c) {
                return None;
            }
            let [a, b] = cdt.edge(t, c);
            let v = cdt.triangle(t)[c as usize];
            Point::foot_inside_segment(cdt.point(v), cdt.point(a), cdt.point(b))
        });
        let Some(f) = foot else { break };
        if cdt.insert(f).is_err() {
            break;
        }
        added += 1;
    }
    added
}

/// Summed excess over 90° of the obtuse angles (degrees, floats; only obtuse triangles
/// have one, and the CDT indexes them).
fn angle_excess(cdt: &Cdt) -> f64 {
    let mut e = 0.0;
    for t in cdt.obtuse_triangles() {
        let [a, b, c] = cdt.triangle_points(t).map(|p| p.to_f64());
        for (p, q, r) in [(a, b, c), (b, c, a), (c, a, b)] {
            let u = (q.0 - p.0, q.1 - p.1);
            let v = (r.0 - p.0, r.1 - p.1);
            let dot = u.0 * v.0 + u.1 * v.1;
            if dot < 0.0 {
                let cos = dot / ((u.0 * u.0 + u.1 * u.1).sqrt() * (v.0 * v.0 + v.1 * v.1).sqrt());
                // The angle is 90° + asin(−cos).
                e += asin((-cos).clamp(0.0, 1.0)).to_degrees();
            }
        }
    }
    e
}

// The walk's float steps use only the IEEE basic operations and square roots (correctly
// rounded on every platform) and these two functions built from them, not libm's `exp`,
// `ln`, `cos` or `acos`, which may differ in the last bit between the native build and wasm:
// a seed gives the same walk in the CLI and in the page.

/// `e^x` for `|x| <= 700` (0 below): a Taylor polynomial at `x / 2^20`, squared 20 times
/// (relative error about 1e-10).
fn exp(x: f64) -> f64 {
    if x < -700.0 {
        return 0.0;
    }
    let y = x.min(700.0) / (1u64 << 20) as f64;
    let mut p = 1.0 + y * (1.0 + y * (0.5 + y * (1.0 / 6.0 + y / 24.0)));
    for _ in 0..20 {
        p *= p;
    }
    p
}

/// `asin(s)` for `s` in `[0, 1]`: three half-angle reductions
/// (`asin s = 2 asin(s / sqrt(2 (1 + sqrt(1 − s²))))`) to below 0.2, then its Taylor series.
fn asin(s: f64) -> f64 {
    let mut z = s;
    for _ in 0..3 {
        z /= (2.0 * (1.0 + (1.0 - z * z).max(0.0).sqrt())).sqrt();
    }
    let z2 = z * z;
    let series = z
        * (1.0
            + z2 * (1.0 / 6.0
                + z2 * (3.0 / 40.0
                    + z2 * (5.0 / 112.0 + z2 * (35.0 / 1152.0 + z2 * (63.0 / 2816.0))))));
    8.0 * series
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_portable_exp_and_asin_match_libm() {
        for i in 0..=1400 {
            let x = -700.0 + i as f64;
            let rel = (exp(x) - x.exp()).abs() / x.exp();
            assert!(rel < 1e-9, "exp({x}): {} vs {}", exp(x), x.exp());
        }
        for i in 0..=1000 {
            let s = i as f64 / 1000.0;
            assert!(
                (asin(s) - s.asin()).abs() < 1e-10,
                "asin({s}): {} vs {}",
                asin(s),
                s.asin()
            );
        }
    }
}
