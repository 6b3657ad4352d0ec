//! Owns the disk-rebuild lane of sessions of at most 100 points: destroy and repair with
//! the whole engine.
//!
//! Phase B's moves re-solve a hole with at most a few new points chosen by its own
//! candidate searches, so a state can be a local optimum for all of them and stay there
//! for the rest of the budget (on many challenge instances the last improvement of a 60 s
//! run came in its first second). A *rebuild* removes every Steiner point in a random disk
//! (a pure-removal [`crossover`](crate::crossover): centred at a Steiner point, through
//! another, holding at least 3 of them), rebuilds the exact CDT and repairs it with a
//! fresh engine: its construction, then a short run of its improver. That reaches
//! configurations no single move does.
//!
//! The lane walks on its own solution: a rebuild with fewer points, or now and then with as
//! many (the crossover's plateau probability), replaces it. A rebuild with fewer points
//! than the main engine's best also becomes the main engine's start (warm start), and a
//! better best of the main engine becomes the walk's. Everything is drawn from the seed
//! and counted in engine steps, so a seed and a step budget reproduce a run. In a session
//! of at most 20 points the lane takes turns of the main engine in the small-instance
//! schedule ([`SmallDriver`](crate::exhaustive::SmallDriver)).

use nonobtuse_cdt::Cdt;
use nonobtuse_model::{Instance, Solution};
use rand_core::SeedableRng;
use rand_pcg::Pcg64;

use crate::Engine;
use crate::crossover::{CrossoverOptions, crossover_until};
use crate::warm_start::input_cdt;

/// Improvement steps a rebuild runs after its repair.
const IMPROVE_STEPS: u64 = 200;

/// Share of the steps that go to rebuilds while the lane is open (numerator, denominator).
const SHARE: (u64, u64) = (1, 2);

/// [`SHARE`] in sessions of at most 20 points, where the lane only gets the main engine's
/// turns of the small-instance schedule (half of them while open), so the short restarts
/// and the annealing keep theirs. Measured with `solve --steps 16000`, seeds 1-16 of
/// `bench/small-near-set.txt`: Σ 3,630 → 3,607, runs at the best known 59 → 63 of 224
/// (README, "Disk rebuilds").
const SMALL_SHARE: (u64, u64) = (1, 4);

/// Session steps without a new best of the main engine before the lane opens. Phase B's
/// improvements come in bursts; a rebuild is worth its time once they stop. Measured on 42
/// challenge instances above 20 points at 60 s CPU against the same lane open from the first
/// non-obtuse state (README, "Disk rebuilds").
const STALL_STEPS: u64 = 4000;

/// Largest input with rebuilds. Above it (the challenge's 150 and 250 points) the engine
/// still improves through a 60 s budget and the lane cost as much as it gained (15 such
/// instances: 4 points fewer on four, 12 more on four). A longer wait there, 60 steps per
/// input point, did not help: 1,493 → 1,499 on 18 of them (README, "Disk rebuilds").
pub(crate) const REBUILD_MAX_POINTS: usize = 100;

/// The disk-rebuild lane of a [`Session`](crate::Session) (see the module docs).
pub(crate) struct RebuildLane {
    instance: Instance,
    /// The CDT of the input alone, which every rebuild starts from.
    base: Cdt,
    rng: Pcg64,
    seed: u64,
    /// The walk's solution and its count.
    walk: Option<(usize, Solution)>,
    /// The best solution the lane found that the main engine could not take over.
    best: Option<(usize, Solution)>,
    /// Engine steps of the rebuilds so far.
    steps: u64,
    /// Steps of main engines retired by takeovers.
    retired: u64,
    /// Takeovers so far (their engines' seeds' index).
    takeovers: u64,
    /// The main engine's best count when last seen, and the session step it changed.
    seen: (Option<usize>, u64),
    /// The session's step count at the last [`RebuildLane::due`].
    last_total: Option<u64>,
    /// Session steps while the lane was open: `share` of them are the lane's.
    open: u64,
    /// [`SHARE`], or [`SMALL_SHARE`] in a small session.
    share: (u64, u64),
}

impl RebuildLane {
    /// A lane for `instance` (at most [`REBUILD_MAX_POINTS`] points), seeded; `None` for
    /// larger ones or if its CDT cannot be built.
    pub(crate) fn for_instance(instance: &Instance, seed: u64) -> Option<RebuildLane> {
        let n = instance.points.len();
        if n > REBUILD_MAX_POINTS {
            return None;
        }
        let small = n <= crate::exhaustive::SMALL_SESSION_MAX_POINTS;
        let base = input_cdt(instance).ok()?;
        Some(RebuildLane {
            instance: instance.clone(),
            base,
            rng: Pcg64::seed_from_u64(seed ^ 0x2545_f491_4f6c_dd1d),
            seed,
            walk: None,
            best: None,
            steps: 0,
            retired: 0,
            takeovers: 0,
            seen: (None, 0),
            last_total: None,
            open: 0,
            share: if small { SMALL_SHARE } else { SHARE },
        })
    }

    /// Steps done outside the current main engine.
    pub(crate) fn steps(&self) -> u64 {
        self.steps + self.retired
    }

    /// The best solution the lane holds beyond the main engine's, with its count.
    pub(crate) fn best(&self) -> Option<&(usize, Solution)> {
        self.best.as_ref()
    }

    /// Whether the next session step (`total` done so far) is the lane's. The lane is open
    /// once the main engine has a non-obtuse state and has not improved it for
    /// [`STALL_STEPS`]; while open it takes its share of the steps (all once the engine
    /// finished). Only steps and counts enter, so the schedule is deterministic.
    pub(crate) fn due(&mut self, engine: &Engine, total: u64) -> bool {
        let best = engine.best_feasible_steiner();
        if best != self.seen.0 {
            self.seen = (best, total);
        }
        let delta = total - self.last_total.unwrap_or(total);
        self.last_total = Some(total);
        if best.is_none() || total - self.seen.1 < STALL_STEPS {
            return false;
        }
        self.open += delta;
        engine.finished() || self.steps * self.share.1 < self.share.0 * self.open
    }

    /// One rebuild from the walk's solution (re-synced to the main engine's best first if
    /// that is better), of at most `left` steps (the session's step budget left). Returns
    /// the steps it counted, at least one, so a step budget runs out.
    pub(crate) fn step(&mut self, engine: &mut Engine, left: u64) -> u64 {
        let engine_best = engine.best_feasible_steiner();
        if let Some(k) = engine_best
            && self.walk.as_ref().is_none_or(|w| k < w.0)
            && let Some(sol) = engine.best_solution()
        {
            self.walk = Some((k, sol));
        }
        let Some((count, walk)) = &self.walk else {
            self.steps += 1;
            return 1;
        };
        let asked = std::cell::Cell::new(0u64);
        let options = CrossoverOptions {
            tries: 1,
            improve_steps: IMPROVE_STEPS,
            ..CrossoverOptions::default()
        };
        let out = crossover_until(
            &self.instance,
            Some(&self.base),
            walk,
            None,
            &mut self.rng,
            &options,
            // Asked once before each engine step of the repair and the improvement.
            &|| {
                asked.set(asked.get() + 1);
                asked.get() > left
            },
        );
        let spent = out.steps.max(1);
        self.steps += spent;
        let Some(found) = out.accepted else {
            return spent;
        };
        let k = found.steiner.len();
        let count = *count;
        self.walk = Some((k, found.clone()));
        if k < count && engine_best.is_none_or(|b| k < b) {
            self.take_over(engine, k, found);
        }
        spent
    }

    /// Makes `found` (with `k` points, fewer than the main engine's best) the main engine's
    /// start; if no engine can be built from it, the lane keeps it as its best.
    fn take_over(&mut self, engine: &mut Engine, k: usize, found: Solution) {
        self.takeovers += 1;
        let seed = self
            .seed
            .wrapping_add(self.takeovers.wrapping_mul(0xd1b5_4a32_d192_ed03));
        match Engine::from_solution(&self.instance, seed, &found) {
            Ok(e) if e.best_feasible_steiner() == Some(k) => {
                self.retired += engine.steps();
                *engine = e;
            }
            _ => {
                if self.best.as_ref().is_none_or(|b| k < b.0) {
                    self.best = Some((k, found));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::engine::tests::challenge;
    use crate::{Session, SolverOptions};

    /// Best count of a session on `uid` after `steps` steps with `seed`, with or without
    /// its rebuild lane.
    fn best_after(uid: &str, seed: u64, steps: u64, lane: bool) -> Option<usize> {
        let options = SolverOptions {
            seed,
            time_limit_ms: f64::INFINITY,
            max_steps: Some(steps),
        };
        let mut s = Session::new(&challenge(uid), options).unwrap();
        assert!(s.rebuild.is_some(), "{uid} has no rebuild lane");
        if !lane {
            s.rebuild = None;
        }
        while !s.step_units(500).done {}
        s.progress().best_steiner
    }

    /// A small session gets a rebuild lane beside its schedule of restarts and annealing,
    /// and it pays: on `simple-polygon-exterior-20_20_1e719235` (20 points, best known 19),
    /// seed 4 stays at 23 points for 8,000 steps without the lane and gets lower with it.
    #[test]
    fn a_small_session_gains_from_its_rebuilds() {
        const UID: &str = "simple-polygon-exterior-20_20_1e719235";
        assert_eq!(best_after(UID, 4, 8_000, false), Some(23));
        let with = best_after(UID, 4, 8_000, true).expect("non-obtuse");
        assert!(with < 23, "with the lane: {with}");
    }
}
