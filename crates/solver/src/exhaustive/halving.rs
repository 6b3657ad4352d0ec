//! Restarts with diverse seeds for small instances, as successive halving: the session's
//! engine and [`MEMBERS`]` − 1` more engines with derived seeds each run [`STAGE_STEPS`]
//! steps in turn (the session's own first, so a budget below that is the plain engine's run);
//! after each stage the better half (by best non-obtuse count, then current obtuse count,
//! then index, so the session's own engine wins full ties) runs on, until one engine is left. On small
//! instances the engine stalls in a seed-dependent state and more steps do not get it out,
//! while another seed often starts in a better basin; halving keeps the long run that some
//! instances need for the best of the seeds. The schedule depends only on the steps done,
//! never on the budget, so a longer budget extends the same run.

use super::*;

/// Engines that start (the session's own included).
pub(crate) const MEMBERS: usize = 4;
/// Steps of each surviving engine per stage before the worse half stops.
pub(crate) const STAGE_STEPS: u64 = 2500;

/// Multiplier of the member index in a member's seed (an odd 64-bit constant).
const SEED_MIX: u64 = 0xd1b5_4a32_d192_ed03;

/// The members of a halving run besides the session's engine, and the schedule's state.
pub(crate) struct Halving {
    /// Engines 1.. (engine 0 is the session's); created at the first step from the session
    /// engine's start state, so a warm start is shared.
    extra: Vec<Engine>,
    /// Indices of the members still running, in order.
    alive: Vec<usize>,
    /// The member running now (index into `alive`).
    next: usize,
    /// Steps the running member has done in the current stage.
    stage_done: u64,
    seed: u64,
}

impl Halving {
    pub(crate) fn new(seed: u64) -> Halving {
        Halving {
            extra: Vec::new(),
            alive: (0..MEMBERS).collect(),
            next: 0,
            stage_done: 0,
            seed,
        }
    }

    /// Steps of the extra engines.
    pub(crate) fn steps(&self) -> u64 {
        self.extra.iter().map(Engine::steps).sum()
    }

    /// One step of the running member; returns the member stepped (`engine` is member 0).
    /// `None` when nothing could step (every alive member finished).
    pub(crate) fn step<'a>(
        &'a mut self,
        instance: &Instance,
        engine: &'a mut Engine,
    ) -> Option<&'a Engine> {
        if self.extra.is_empty() && MEMBERS > 1 {
            for i in 1..MEMBERS as u64 {
                let seed = self.seed ^ i.wrapping_mul(SEED_MIX);
                let e = Engine::from_cdt(instance, seed, engine.cdt().clone()).ok()?;
                self.extra.push(e);
            }
        }
        // Drop finished members (they cannot improve); keep at least the first one.
        let extra = &self.extra;
        let finished = |m: usize| {
            if m == 0 {
                engine.finished()
            } else {
                extra[m - 1].finished()
            }
        };
        if self.alive.iter().all(|&m| finished(m)) {
            return None;
        }
        let current = self.alive.get(self.next).copied();
        self.alive.retain(|&m| !finished(m));
        // The running member finished: the next one takes over.
        if current.is_some_and(|c| !self.alive.contains(&c)) {
            self.next = self.alive.partition_point(|&m| m < current.unwrap_or(0));
            self.stage_done = 0;
        }
        if self.stage_done >= STAGE_STEPS && self.alive.len() > 1 {
            self.next += 1;
            self.stage_done = 0;
        }
        if self.next >= self.alive.len() {
            self.next = 0;
            if self.alive.len() > 1 {
                self.halve(engine);
            }
        }
        self.stage_done += 1;
        let m = self.alive[self.next];
        let e = if m == 0 {
            engine
        } else {
            &mut self.extra[m - 1]
        };
        e.step();
        Some(e)
    }

    /// Keeps the better half of the alive members (rounded up).
    fn halve(&mut self, engine: &Engine) {
        let score = |m: usize| {
            let e = if m == 0 { engine } else { &self.extra[m - 1] };
            (
                e.best_feasible_steiner().unwrap_or(usize::MAX),
                e.obtuse(),
                m,
            )
        };
        let mut ranked = self.alive.clone();
        ranked.sort_by_key(|&m| score(m));
        ranked.truncate(ranked.len().div_ceil(2));
        ranked.sort_unstable();
        // Stopped engines stay in memory (a few small states) so their steps stay counted.
        self.alive = ranked;
        self.stage_done = 0;
        self.next = 0;
    }
}

/// The seed of extra member `i` (1-based) of a halving run with `seed`.
#[cfg(test)]
fn member_seed(seed: u64, i: u64) -> u64 {
    seed ^ i.wrapping_mul(SEED_MIX)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn challenge(uid: &str) -> Instance {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/fixtures/challenge")
            .join(format!("{uid}.instance.json"));
        nonobtuse_model::parse_instance(&std::fs::read_to_string(path).unwrap()).unwrap()
    }

    #[test]
    fn first_stage_runs_each_member_alone_and_keeps_the_best_of_all() {
        let inst = challenge("point-set_10_c04b0024");
        let seed = 3;
        // Each member alone for one stage, as a plain engine with its seed.
        let mut alone = Vec::new();
        for i in 0..MEMBERS as u64 {
            let s = if i == 0 { seed } else { member_seed(seed, i) };
            let mut e = Engine::new(&inst, s).unwrap();
            for _ in 0..STAGE_STEPS {
                e.step();
            }
            alone.push(e.best_feasible_steiner().unwrap_or(usize::MAX));
        }
        let mut engine = Engine::new(&inst, seed).unwrap();
        let mut h = Halving::new(seed);
        let mut best = usize::MAX;
        for _ in 0..MEMBERS as u64 * STAGE_STEPS {
            let e = h.step(&inst, &mut engine).expect("a member steps");
            best = best.min(e.best_feasible_steiner().unwrap_or(usize::MAX));
        }
        // Every member ran exactly its stage, the session's engine first.
        assert_eq!(engine.steps(), STAGE_STEPS);
        assert_eq!(h.steps(), (MEMBERS as u64 - 1) * STAGE_STEPS);
        assert_eq!(best, *alone.iter().min().unwrap());
        // The next step halves: the better half (by best count) runs on.
        h.step(&inst, &mut engine);
        assert_eq!(h.alive.len(), MEMBERS.div_ceil(2));
        let kept: Vec<usize> = h.alive.iter().map(|&m| alone[m]).collect();
        let dropped_best = (0..MEMBERS)
            .filter(|m| !h.alive.contains(m))
            .map(|m| alone[m])
            .min()
            .unwrap();
        assert!(
            kept.iter().all(|&k| k <= dropped_best),
            "{kept:?} vs {dropped_best}"
        );
    }
}
