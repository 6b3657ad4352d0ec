//! SIGINT / SIGTERM: the first one asks every running search to stop and keep its best; a
//! second one ends the process at once.
//!
//! A search stops by its clock: once a signal has arrived, [`InterruptClock`] reads +∞, which
//! is past every time budget and every exchange deadline, so sessions and portfolios return
//! their best state within one solver step. The solve loop and `Portfolio::run` also ask
//! [`received`] explicitly: a step or crossover that began before the signal would measure
//! ∞ − ∞ and not stop by the clock alone. Uses `signal-hook` (its handlers only store to
//! atomics, which is all a signal handler may safely do).

use std::sync::Arc;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use cpu_time::ThreadTime;
use nonobtuse_solver::Clock;
use signal_hook::consts::{SIGINT, SIGTERM};

struct Flags {
    seen: Arc<AtomicBool>,
    which: Arc<AtomicUsize>,
}

static FLAGS: OnceLock<Flags> = OnceLock::new();

/// Exit status after SIGINT (128 + 2, as shells report it).
pub(crate) const EXIT_SIGINT: u8 = 130;
/// Exit status after SIGTERM (128 + 15), e.g. a Slurm job at its time limit.
pub(crate) const EXIT_SIGTERM: u8 = 143;

/// Installs the handlers (once; later calls do nothing).
pub(crate) fn install() -> Result<(), String> {
    if FLAGS.get().is_some() {
        return Ok(());
    }
    let flags = Flags {
        seen: Arc::new(AtomicBool::new(false)),
        which: Arc::new(AtomicUsize::new(0)),
    };
    for sig in [SIGINT, SIGTERM] {
        let err = |e: std::io::Error| format!("cannot install the signal handler: {e}");
        // Registered first, so it acts only if an earlier signal already set the flag.
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, flags.seen.clone())
            .map_err(err)?;
        signal_hook::flag::register_usize(sig, flags.which.clone(), sig as usize).map_err(err)?;
        signal_hook::flag::register(sig, flags.seen.clone()).map_err(err)?;
    }
    let _ = FLAGS.set(flags);
    Ok(())
}

/// The signal received, if any: `Some("SIGINT")` or `Some("SIGTERM")`.
pub(crate) fn received() -> Option<&'static str> {
    let f = FLAGS.get()?;
    if !f.seen.load(Ordering::SeqCst) {
        return None;
    }
    Some(match f.which.load(Ordering::SeqCst) as i32 {
        SIGINT => "SIGINT",
        _ => "SIGTERM",
    })
}

/// The documented exit status for a run cut short by `signal`.
pub(crate) fn exit_status(signal: &str) -> u8 {
    if signal == "SIGINT" {
        EXIT_SIGINT
    } else {
        EXIT_SIGTERM
    }
}

/// What a budget counts: wall-clock time, or the CPU time of the thread that solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum ClockKind {
    /// Elapsed real time (the default).
    Wall,
    /// CPU time of the solving thread: on a loaded or shared machine a run then does the work
    /// it would do on a quiet core, so benchmarks can be compared across loads.
    Cpu,
}

impl ClockKind {
    /// The name written to a solution's `meta.clock`.
    pub(crate) fn name(self) -> &'static str {
        match self {
            ClockKind::Wall => "wall",
            ClockKind::Cpu => "cpu",
        }
    }
}

/// A clock that reads +∞ once a signal has arrived (see the module docs), and can still tell
/// the real elapsed time.
pub(crate) trait StopClock: Clock {
    /// Real elapsed milliseconds, whatever the signals.
    fn real_ms(&self) -> f64;
}

/// Wall-clock [`StopClock`]; shareable between a portfolio's threads.
pub(crate) struct InterruptClock(Instant);

impl InterruptClock {
    pub(crate) fn start() -> InterruptClock {
        InterruptClock(Instant::now())
    }
}

impl StopClock for InterruptClock {
    fn real_ms(&self) -> f64 {
        self.0.elapsed().as_secs_f64() * 1000.0
    }
}

/// CPU time of the thread that made it ([`ClockKind::Cpu`]); `ThreadTime` is not `Sync`,
/// so only that thread can read it.
pub(crate) struct ThreadCpuClock(ThreadTime);

impl ThreadCpuClock {
    pub(crate) fn start() -> ThreadCpuClock {
        ThreadCpuClock(ThreadTime::now())
    }
}

impl StopClock for ThreadCpuClock {
    fn real_ms(&self) -> f64 {
        self.0.elapsed().as_secs_f64() * 1000.0
    }
}

/// What a [`StopClock`] reads: its real time, or +∞ once a signal has arrived.
fn unless_signalled(real_ms: f64) -> f64 {
    if received().is_some() {
        f64::INFINITY
    } else {
        real_ms
    }
}

impl Clock for InterruptClock {
    fn now_ms(&self) -> f64 {
        unless_signalled(self.real_ms())
    }
}

impl Clock for ThreadCpuClock {
    fn now_ms(&self) -> f64 {
        unless_signalled(self.real_ms())
    }
}

impl Clock for Box<dyn StopClock> {
    fn now_ms(&self) -> f64 {
        (**self).now_ms()
    }
}

/// A fresh clock of `kind`.
pub(crate) fn start_clock(kind: ClockKind) -> Box<dyn StopClock> {
    match kind {
        ClockKind::Wall => Box::new(InterruptClock::start()),
        ClockKind::Cpu => Box::new(ThreadCpuClock::start()),
    }
}
