// A job's running time as the budget counts it: wall time while running, nothing while paused,
// plus the time of single steps taken while paused. Pure (the caller passes `now`), so the
// accounting is unit-tested without a worker (tests/unit/active-time.test.ts).

export class ActiveTime {
  /** running time before the current run */
  private before = 0;
  /** start of the current run, undefined while paused */
  private since: number | undefined;

  constructor(now: number, paused: boolean) {
    this.since = paused ? undefined : now;
  }

  get paused(): boolean {
    return this.since === undefined;
  }

  /** The running time at `now`. */
  elapsed(now: number): number {
    return this.before + (this.since === undefined ? 0 : now - this.since);
  }

  /** Stops the clock (pause, finish); does nothing when already stopped. */
  pause(now: number): void {
    if (this.since === undefined) return;
    this.before += now - this.since;
    this.since = undefined;
  }

  /** Starts the clock again; does nothing when it runs. */
  resume(now: number): void {
    if (this.since === undefined) this.since = now;
  }

  /** Work of `ms` done while paused (a single step) counts too; while running it is already
   * part of the wall time. */
  addWhilePaused(ms: number): void {
    if (this.since === undefined) this.before += ms;
  }
}
