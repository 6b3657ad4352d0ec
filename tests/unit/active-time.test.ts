import { describe, expect, it } from 'vitest';
import { ActiveTime } from '../../web/src/worker/active-time';

describe('ActiveTime', () => {
  it('counts wall time while running and nothing while paused', () => {
    const t = new ActiveTime(100, false);
    expect(t.paused).toBe(false);
    expect(t.elapsed(130)).toBe(30);
    t.pause(150);
    expect(t.paused).toBe(true);
    expect(t.elapsed(500)).toBe(50);
    t.resume(1000);
    expect(t.elapsed(1010)).toBe(60);
  });

  it('ignores a second pause or resume', () => {
    const t = new ActiveTime(0, false);
    t.pause(10);
    t.pause(40);
    expect(t.elapsed(40)).toBe(10);
    t.resume(50);
    t.resume(70);
    expect(t.elapsed(80)).toBe(40);
  });

  it('adds single steps taken while paused, not those taken while running', () => {
    const t = new ActiveTime(0, true);
    expect(t.elapsed(1000)).toBe(0);
    t.addWhilePaused(7);
    expect(t.elapsed(2000)).toBe(7);
    t.resume(2000);
    t.addWhilePaused(5);
    expect(t.elapsed(2010)).toBe(17);
  });
});
