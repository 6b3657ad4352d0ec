//! Disk crossover between two solutions of the same instance (the "SolutionMerger" of the
//! CG:SHOP 2025 winners, `JacobusTheSecond/nonObtuseTri`).
//!
//! Given the best solution `B` and another solution `J` (or none, for a pure removal), pick a
//! disk `D` centred at a Steiner point `x` of `B` with radius `|xy|` for another Steiner
//! point `y` of `B`, such that `B` has at least 3 Steiner points in `D` (and, if more than 15,
//! at most a third of all its Steiner points). Replace `B`'s points in `D` by `J`'s (which
//! must be fewer), rebuild the exact CDT and repair it with the engine's construction
//! ([`Engine::from_cdt`](crate::internals::Engine::from_cdt) and a small step budget). The result is accepted if the exact CDT
//! has no obtuse triangle and fewer Steiner points than `B` (an equal count with a small
//! probability, for plateau walks).
//!
//! Everything is exact: disk membership compares exact squared distances, and acceptance
//! reads only the exact CDT's obtuse count.
//!
//! ```no_run
//! # fn demo(instance: &nonobtuse_model::Instance, b: &nonobtuse_model::Solution,
//! #         j: &nonobtuse_model::Solution) {
//! use nonobtuse_solver::crossover::{crossover, CrossoverOptions};
//! use rand_core::SeedableRng;
//! let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
//! let out = crossover(instance, b, Some(j), &mut rng, &CrossoverOptions::default());
//! if let Some(better) = out.accepted {
//!     assert!(better.steiner.len() <= b.steiner.len());
//! }
//! # }
//! ```

use nonobtuse_cdt::{Cdt, Location};
use nonobtuse_exact::Point;
use nonobtuse_model::{Instance, Solution};
use rand_core::RngCore;

use crate::Engine;
use crate::rng::below;
use crate::warm_start::{input_cdt, solution_from_cdt};

/// Disks with more Steiner points of `B` than this may hold at most a third of them.
const SMALL_DISK: usize = 15;
/// Random (x, y) pairs drawn per try to find an admissible disk.
const DISK_SAMPLES: usize = 24;

/// Parameters of [`crossover`].
#[derive(Debug, Clone, PartialEq)]
pub struct CrossoverOptions {
    /// Disks tried (each is one repair); the first accepted result is returned.
    pub tries: usize,
    /// Construction steps allowed per repair; 0 means `20 + 8·k` for `k` removed points.
    pub repair_steps: u64,
    /// Improvement steps run after a successful repair (they only ever remove points).
    pub improve_steps: u64,
    /// Probability (in 1/1000) of accepting a result with as many points as `B`.
    pub equal_per_mille: u32,
}

impl Default for CrossoverOptions {
    fn default() -> Self {
        CrossoverOptions {
            tries: 4,
            repair_steps: 0,
            improve_steps: 0,
            equal_per_mille: 50,
        }
    }
}

/// What [`crossover`] did.
#[derive(Debug, Clone, Default)]
pub struct CrossoverOutcome {
    /// The accepted solution (non-obtuse in the exact CDT, with at most as many Steiner
    /// points as `B`), if any.
    pub accepted: Option<Solution>,
    /// Disks tried.
    pub tries: usize,
    /// Engine steps spent on repairs (deterministic work units).
    pub steps: u64,
}

/// Indices of `b`'s Steiner points in a random admissible disk, with the disk, or `None` if
/// no admissible disk was found in [`DISK_SAMPLES`] draws.
fn pick_disk(
    b: &[Point],
    rng: &mut dyn RngCore,
) -> Option<(Vec<usize>, Point, nonobtuse_exact::BigRational)> {
    if b.len() < 3 {
        return None;
    }
    for _ in 0..DISK_SAMPLES {
        let xi = below(rng, b.len());
        let mut yi = below(rng, b.len() - 1);
        if yi >= xi {
            yi += 1;
        }
        let x = &b[xi];
        let r2 = Point::distance2(x, &b[yi]);
        let inside: Vec<usize> = (0..b.len())
            .filter(|&i| Point::distance2(x, &b[i]) <= r2)
            .collect();
        let k = inside.len();
        if k >= 3 && (k <= SMALL_DISK || 3 * k <= b.len()) {
            return Some((inside, x.clone(), r2));
        }
    }
    None
}

/// The CDT of `instance` with `points` inserted; points that cannot be inserted (outside the
/// region or on an existing vertex) are skipped.
fn build(instance: &Instance, base: &Cdt, points: &[Point]) -> Cdt {
    let mut cdt = base.clone();
    for p in points {
        if cdt.locate(p) != Location::Outside {
            let _ = cdt.insert(p.clone());
        }
    }
    debug_assert_eq!(cdt.num_input(), instance.points.len());
    cdt
}

/// One crossover of `b` with `j` (`None`: pure removal). Both must be solutions of
/// `instance` (only their Steiner points are used). Returns a solution only if the exact
/// CDT of its points is non-obtuse and it has fewer points than `b` (or as many, with
/// probability `equal_per_mille / 1000`). Never panics on bad solutions: points that do
/// not fit are skipped, and a result is accepted only by the exact check.
pub fn crossover(
    instance: &Instance,
    b: &Solution,
    j: Option<&Solution>,
    rng: &mut dyn RngCore,
    options: &CrossoverOptions,
) -> CrossoverOutcome {
    crossover_until(instance, None, b, j, rng, options, &|| false)
}

/// [`crossover`] that gives up (returning what it has) as soon as `stop()` says so, on
/// `base`, the CDT of `instance` alone, if the caller has it (callers that cross many times
/// build it once; `None` builds it here). `stop()` is asked before each try and before each
/// engine step, so a caller can cap the steps (the rebuild lane keeps a step budget exact
/// that way); a run that never stops is deterministic.
pub fn crossover_until(
    instance: &Instance,
    base: Option<&Cdt>,
    b: &Solution,
    j: Option<&Solution>,
    rng: &mut dyn RngCore,
    options: &CrossoverOptions,
    stop: &dyn Fn() -> bool,
) -> CrossoverOutcome {
    let built;
    let base = match base {
        Some(base) => base,
        None => match input_cdt(instance) {
            Ok(cdt) => {
                built = cdt;
                &built
            }
            Err(_) => return CrossoverOutcome::default(),
        },
    };
    let mut out = CrossoverOutcome::default();
    let b_count = b.steiner.len();
    for _ in 0..options.tries {
        if stop() {
            break;
        }
        let Some((inside, x, r2)) = pick_disk(&b.steiner, rng) else {
            break;
        };
        out.tries += 1;
        let k = inside.len();
        let mut points: Vec<Point> = Vec::with_capacity(b_count);
        let mut in_d = vec![false; b_count];
        for &i in &inside {
            in_d[i] = true;
        }
        points.extend(
            b.steiner
                .iter()
                .zip(&in_d)
                .filter(|(_, d)| !**d)
                .map(|(p, _)| p.clone()),
        );
        if let Some(j) = j {
            let from_j: Vec<&Point> = j
                .steiner
                .iter()
                .filter(|p| Point::distance2(&x, p) <= r2)
                .collect();
            if from_j.len() >= k {
                continue;
            }
            points.extend(from_j.into_iter().cloned());
        }
        let cdt = build(instance, base, &points);
        let Ok(mut engine) = Engine::from_cdt(instance, rng.next_u64(), cdt) else {
            continue;
        };
        let budget = if options.repair_steps > 0 {
            options.repair_steps
        } else {
            20 + 8 * k as u64
        };
        while engine.obtuse() > 0
            && engine.steps() < budget
            && !engine.finished()
            && engine.steiner() <= b_count + 2
            && !stop()
        {
            engine.step();
        }
        if engine.cdt().obtuse_count() > 0 {
            out.steps += engine.steps();
            continue;
        }
        let repaired = engine.steps();
        while engine.steps() < repaired + options.improve_steps && !engine.finished() && !stop() {
            engine.step();
        }
        out.steps += engine.steps();
        let cdt = engine.cdt();
        // The final state is non-obtuse (the improver only keeps non-obtuse states), but
        // check the exact count again rather than trust the engine's bookkeeping.
        if cdt.obtuse_count() > 0 {
            continue;
        }
        let count = cdt.steiner_count();
        let equal_ok = count == b_count && below(rng, 1000) < options.equal_per_mille as usize;
        if count < b_count || equal_ok {
            out.accepted = Some(solution_from_cdt(cdt, &instance.uid));
            return out;
        }
    }
    out
}
