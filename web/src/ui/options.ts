// The search options typed by the user, validated (pure, unit-tested): a bad budget or seed is
// an error that says what is wrong, never a silent default.

export interface SearchOptions {
  seed: number;
  timeLimitMs: number;
}

/** Longest budget accepted: one day (a tab left open overnight is fine, a typo of 1e9 is not). */
export const MAX_BUDGET_S = 86_400;
/** Seeds are u32 in the solver. */
export const MAX_SEED = 0xffff_ffff;

export type Parsed = { ok: true; options: SearchOptions } | { ok: false; errors: string[] };

export function parseOptions(budgetText: string, seedText: string): Parsed {
  const errors: string[] = [];
  const b = budgetText.trim();
  const budget = Number(b);
  if (b === '' || !Number.isFinite(budget)) errors.push(`budget "${budgetText}" is not a number of seconds`);
  else if (budget <= 0) errors.push(`budget ${budget} s must be more than 0 s`);
  else if (budget > MAX_BUDGET_S) errors.push(`budget ${budget} s is more than one day (${MAX_BUDGET_S} s)`);
  const s = seedText.trim();
  const seed = Number(s);
  if (s === '' || !Number.isFinite(seed)) errors.push(`seed "${seedText}" is not a number`);
  else if (!Number.isInteger(seed) || seed < 0 || seed > MAX_SEED) errors.push(`seed ${seed} must be a whole number from 0 to ${MAX_SEED}`);
  if (errors.length > 0) return { ok: false, errors };
  return { ok: true, options: { seed, timeLimitMs: Math.round(budget * 1000) } };
}
