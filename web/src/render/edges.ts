// Triangle edges for drawing, each undirected edge once.

/**
 * Calls `f(a, b)` once per undirected edge of a triangulation given as CCW id triples.
 * An inner edge is (a, b) in one triangle and (b, a) in its neighbour, so a < b keeps one
 * copy. An edge with a single triangle lies on the region's boundary, which is constrained:
 * `constrained` lists it as (a, b) in its triangle's orientation (as solver snapshots do), so
 * a > b adds exactly the edges the first rule skipped. Without `constrained` every directed
 * edge is reported (inner edges twice).
 */
export function forEachEdgeOnce(
  triangles: Uint32Array,
  constrained: Uint32Array | undefined,
  f: (a: number, b: number) => void,
): void {
  const all = constrained === undefined;
  for (let i = 0; i + 2 < triangles.length; i += 3) {
    const a = triangles[i] as number;
    const b = triangles[i + 1] as number;
    const c = triangles[i + 2] as number;
    if (all || a < b) f(a, b);
    if (all || b < c) f(b, c);
    if (all || c < a) f(c, a);
  }
  if (constrained) {
    for (let i = 0; i + 1 < constrained.length; i += 2) {
      const a = constrained[i] as number;
      const b = constrained[i + 1] as number;
      if (a > b) f(a, b);
    }
  }
}
