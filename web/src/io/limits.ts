// Caps on hostile input, checked before any work is spent on it. These numbers mirror the caps
// in crates/model (the CLI enforces the same ones); change them in both places together.

/** Largest JSON file accepted (bytes), alone or as a zip entry. */
export const MAX_JSON_BYTES = 64 * 1024 * 1024;
/** Largest total uncompressed size of a zip (bytes): a zip bomb stops here. */
export const MAX_ZIP_UNCOMPRESSED_BYTES = 256 * 1024 * 1024;
/** Most entries in a zip (every entry counts, also the skipped ones). */
export const MAX_ZIP_ENTRIES = 10_000;
/** Most points per instance. */
export const MAX_POINTS = 200_000;
/** Most digits in one number (checked exactly by the wasm parser). */
export const MAX_DIGITS = 4_096;

export function mib(bytes: number): string {
  return `${(bytes / (1024 * 1024)).toFixed(bytes % (1024 * 1024) === 0 ? 0 : 1)} MiB`;
}
