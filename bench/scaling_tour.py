"""A 2-opt tour that scales, for the polygon types of bench/scaling_gen.py above 2,000 points.

The official generators' polygon is a 2-opt local optimum of the TSP on the drawn points,
reached from the drawn order by a full scan over all edge pairs: fine at 1,000 points, hours at
10,000. This builds the same kind of tour by a method that scales, deterministically (no draws
from `random`, so the exterior generator's later draws are unchanged):
1. start from the points in Hilbert-curve order;
2. 2-opt with candidate lists (the K nearest neighbours) and don't-look bits;
3. a full pass over all edge pairs (vectorised, O(n^2) per pass) until no 2-opt move shortens
   the tour: the tour is then a 2-opt local optimum by the official swap test's length criterion;
4. an exact check, with integer orientation tests on a uniform grid of segments, that no two
   edges meet except consecutive ones at their shared vertex; a pair that does is fixed by a
   2-opt reversal, and 2-4 repeat until there is none.
Coordinates are integers (the generators' points are), so the check is exact; the float
lengths only steer the search.
"""

import math

import numpy as np

K_NEIGHBOURS = 10
# Gains below this (in coordinate units, lengths up to ~14,000) are float noise, not moves.
EPS = 1e-7


def _hilbert_order(xy):
    """Indices of the points sorted by their position on a Hilbert curve (ties by index)."""
    x = xy[:, 0].astype(np.int64).copy()
    y = xy[:, 1].astype(np.int64).copy()
    side = 1
    while side <= int(max(x.max(), y.max())):
        side *= 2
    d = np.zeros(len(xy), dtype=np.int64)
    s = side // 2
    while s > 0:
        rx = ((x & s) > 0).astype(np.int64)
        ry = ((y & s) > 0).astype(np.int64)
        d += s * s * ((3 * rx) ^ ry)
        # Rotate the quadrant so that the curve inside it runs the standard way.
        flip = ry == 0
        swap_xy = flip & (rx == 1)
        x = np.where(swap_xy, side - 1 - x, x)
        y = np.where(swap_xy, side - 1 - y, y)
        x, y = np.where(flip, y, x), np.where(flip, x, y)
        s //= 2
    return np.lexsort((np.arange(len(xy)), d))


def _neighbours(xy, k):
    """For each point, its k nearest others, nearest first (exact integer distances, ties by
    index): brute force in chunks of rows, each key unique so the result is well defined."""
    n = len(xy)
    k = min(k, n - 1)
    out = np.empty((n, k), dtype=np.int64)
    idx = np.arange(n, dtype=np.int64)
    for lo in range(0, n, 512):
        hi = min(n, lo + 512)
        dx = xy[lo:hi, None, 0] - xy[None, :, 0]
        dy = xy[lo:hi, None, 1] - xy[None, :, 1]
        key = (dx * dx + dy * dy) * n + idx[None, :]
        key[np.arange(hi - lo), np.arange(lo, hi)] = np.iinfo(np.int64).max  # not itself
        part = np.partition(key, k - 1, axis=1)[:, :k]
        part.sort(axis=1)
        out[lo:hi] = part % n
    return out


class _Tour:
    """A cyclic tour as an array of point indices and the position of each point."""

    def __init__(self, xy, order):
        self.xy = xy
        self.fx = [float(v) for v in xy[:, 0]]
        self.fy = [float(v) for v in xy[:, 1]]
        self.t = np.array(order, dtype=np.int64)
        self.n = len(self.t)
        self.pos = np.empty(self.n, dtype=np.int64)
        self.pos[self.t] = np.arange(self.n)

    def d(self, a, b):
        return math.hypot(self.fx[a] - self.fx[b], self.fy[a] - self.fy[b])

    def succ(self, a):
        return int(self.t[(self.pos[a] + 1) % self.n])

    def pred(self, a):
        return int(self.t[(self.pos[a] - 1) % self.n])

    def move(self, i, j):
        """The 2-opt move on the edges leaving positions i and j: (t[i], t[i+1]) and
        (t[j], t[j+1]) become (t[i], t[j]) and (t[i+1], t[j+1]). Reverses the shorter of the
        two paths between them (either gives the same cyclic tour)."""
        n = self.n
        length = (j - i) % n  # positions i+1 .. j
        if 2 * length <= n:
            seg = (i + 1 + np.arange(length)) % n
        else:
            seg = (j + 1 + np.arange(n - length)) % n
        vals = self.t[seg][::-1]
        self.t[seg] = vals
        self.pos[vals] = seg


def _two_opt_neighbours(tour, nbr, active):
    """2-opt with candidate lists and don't-look bits, from the points in `active`."""
    n = tour.n
    queue = list(active)
    queued = np.zeros(n, dtype=bool)
    queued[queue] = True
    nbr_list = nbr.tolist()
    while queue:
        a = queue.pop()
        queued[a] = False
        improved = True
        while improved:
            improved = False
            for forward in (True, False):
                b = tour.succ(a) if forward else tour.pred(a)
                dab = tour.d(a, b)
                for c in nbr_list[a]:
                    dac = tour.d(a, c)
                    if dac >= dab - EPS:
                        break
                    e = tour.succ(c) if forward else tour.pred(c)
                    if c == b or e == a:
                        continue
                    gain = dab + tour.d(c, e) - dac - tour.d(b, e)
                    if gain > EPS:
                        if forward:  # (a, b), (c, e) -> (a, c), (b, e)
                            tour.move(int(tour.pos[a]), int(tour.pos[c]))
                        else:  # (b, a), (e, c) -> (b, e), (a, c)
                            tour.move(int(tour.pos[b]), int(tour.pos[e]))
                        for p in (a, b, c, e):
                            if not queued[p]:
                                queued[p] = True
                                queue.append(p)
                        improved = True
                        break
                if improved:
                    break


def _two_opt_full_pass(tour):
    """One pass over all edge pairs (i, j), j >= i + 2, applying each move that shortens the
    tour by more than EPS; returns the number applied."""
    n = tour.n
    xy = tour.xy.astype(np.float64)
    moves = 0
    stale = True
    for i in range(n - 2):
        while True:
            if stale:  # the points in tour order, their successors and the edge lengths
                p = xy[tour.t]
                q = np.roll(p, -1, axis=0)
                edge = np.hypot(*(p - q).T)
                stale = False
            js = np.arange(i + 2, n if i > 0 else n - 1)
            if len(js) == 0:
                break
            gain = (
                edge[i]
                + edge[js]
                - np.hypot(*(p[i] - p[js]).T)
                - np.hypot(*(q[i] - q[js]).T)
            )
            best = int(np.argmax(gain))
            if gain[best] <= EPS:
                break
            tour.move(i, int(js[best]))
            moves += 1
            stale = True
    return moves


def _orient(a, b, c):
    v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (v > 0) - (v < 0)


def _on_segment(a, b, p):
    return min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])


def _segments_meet(a, b, c, d):
    """The closed segments ab and cd share a point (exact on integers)."""
    o1, o2, o3, o4 = _orient(a, b, c), _orient(a, b, d), _orient(c, d, a), _orient(c, d, b)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return True
    return (
        (o1 == 0 and _on_segment(a, b, c))
        or (o2 == 0 and _on_segment(a, b, d))
        or (o3 == 0 and _on_segment(c, d, a))
        or (o4 == 0 and _on_segment(c, d, b))
    )


def bad_pairs(tour):
    """Pairs of tour positions (i, j), i < j, whose edges (t[i], t[i+1]) and (t[j], t[j+1])
    meet where they must not: non-consecutive edges that share any point, or consecutive ones
    that overlap beyond their shared vertex. Exact; a uniform grid of segments finds the
    candidate pairs (each edge goes into every cell its bounding box touches)."""
    n = tour.n
    pts = [(int(x), int(y)) for x, y in tour.xy[tour.t]]
    seg = [(pts[i], pts[(i + 1) % n]) for i in range(n)]
    xs = [p[0] for p in pts]
    ys = [p[1] for p in pts]
    span = max(max(xs) - min(xs), max(ys) - min(ys), 1)
    cell = max(1, span // max(1, int(math.sqrt(n))))
    x0, y0 = min(xs), min(ys)
    grid = {}
    for i, (a, b) in enumerate(seg):
        for gx in range((min(a[0], b[0]) - x0) // cell, (max(a[0], b[0]) - x0) // cell + 1):
            for gy in range((min(a[1], b[1]) - y0) // cell, (max(a[1], b[1]) - y0) // cell + 1):
                grid.setdefault((gx, gy), []).append(i)
    bad = set()
    seen = set()
    for members in grid.values():
        for u in range(len(members)):
            for v in range(u + 1, len(members)):
                i, j = min(members[u], members[v]), max(members[u], members[v])
                if (i, j) in seen:
                    continue
                seen.add((i, j))
                (a, b), (c, d) = seg[i], seg[j]
                if j == i + 1 or (i == 0 and j == n - 1):
                    # Consecutive: they share one vertex; they must not run back along each other.
                    if j == i + 1:
                        p, m, r = a, b, d  # a -> b -> d
                    else:
                        p, m, r = c, a, b  # c -> a(=d) -> b
                    ox = (p[0] - m[0]) * (r[1] - m[1]) - (p[1] - m[1]) * (r[0] - m[0])
                    dot = (p[0] - m[0]) * (r[0] - m[0]) + (p[1] - m[1]) * (r[1] - m[1])
                    if n > 2 and ox == 0 and dot > 0:
                        bad.add((i, j))
                elif _segments_meet(a, b, c, d):
                    bad.add((i, j))
    return sorted(bad)


def _fix(tour, i, j):
    """Undo one bad pair by a 2-opt reversal; returns the points whose edges changed."""
    n = tour.n
    t = tour.t
    if j == i + 1 or (i == 0 and j == n - 1):
        # Consecutive edges p -> m -> r folding back: the shorter one's far end lies on the
        # longer one; reverse it out (p, r, m order along the longer edge).
        if i == 0 and j == n - 1:
            i, j = n - 1, 0
        p, m, r = int(t[i]), int(t[(i + 1) % n]), int(t[(i + 2) % n])
        if tour.d(m, r) < tour.d(p, m):  # r on segment pm: p r m ...
            tour.move(i, (i + 2) % n)
        else:  # p on segment mr: ... m p r
            tour.move((i - 1) % n, (i + 1) % n)
        return [p, m, r]
    touched = [int(t[i]), int(t[(i + 1) % n]), int(t[j]), int(t[(j + 1) % n])]
    tour.move(i, j)
    return touched


def connect_two_opt(xy):
    """A simple polygon through the integer points `xy` (an (n, 2) array), as a list of indices
    starting at 0: a 2-opt local optimum of the TSP (see the module docstring)."""
    xy = np.asarray(xy, dtype=np.int64)
    n = len(xy)
    if n <= 3:
        return list(range(n))
    tour = _Tour(xy, _hilbert_order(xy))
    nbr = _neighbours(xy, K_NEIGHBOURS)
    active = range(n)
    for _ in range(100):
        _two_opt_neighbours(tour, nbr, active)
        while _two_opt_full_pass(tour):
            _two_opt_neighbours(tour, nbr, range(n))
        bad = bad_pairs(tour)
        if not bad:
            break
        # One at a time: a reversal renumbers the positions of the others.
        active = _fix(tour, *bad[0])
    else:
        raise RuntimeError("2-opt tour still has meeting edges after 100 rounds")
    start = int(tour.pos[0])
    return [int(v) for v in np.roll(tour.t, -start)]


def _self_test(n, seed, side):
    """Checks connect_two_opt against brute force on n seeded random points of a side x side
    square (a small side gives many collinear points and duplicates dropped): a permutation
    starting at 0, no two edges meeting but consecutive ones at their vertex (all pairs), and
    no 2-opt move shortening the tour by more than EPS (all pairs)."""
    rng = np.random.default_rng(seed)
    xy = np.unique(rng.integers(0, side + 1, size=(n, 2)), axis=0)
    xy = xy[rng.permutation(len(xy))]
    n = len(xy)
    order = connect_two_opt(xy)
    assert sorted(order) == list(range(n)) and order[0] == 0
    p = [tuple(int(v) for v in xy[i]) for i in order]
    for i in range(n):
        a, b = p[i], p[(i + 1) % n]
        for j in range(i + 2, n - (i == 0)):
            assert not _segments_meet(a, b, p[j], p[(j + 1) % n]), (i, j)
        c = p[(i + 2) % n]  # consecutive edges a -> b -> c do not run back along each other
        ox = (a[0] - b[0]) * (c[1] - b[1]) - (a[1] - b[1]) * (c[0] - b[0])
        assert ox != 0 or (a[0] - b[0]) * (c[0] - b[0]) + (a[1] - b[1]) * (c[1] - b[1]) < 0
    f = xy[order].astype(np.float64)
    g = np.roll(f, -1, axis=0)
    edge = np.hypot(*(f - g).T)
    gain = (
        edge[:, None]
        + edge[None, :]
        - np.hypot(*(f[:, None] - f[None, :]).transpose(2, 0, 1))
        - np.hypot(*(g[:, None] - g[None, :]).transpose(2, 0, 1))
    )
    ii, jj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    pair = (jj >= ii + 2) & ~((ii == 0) & (jj == n - 1))  # two edges that are not consecutive
    assert gain[pair].max() <= EPS, gain[pair].max()
    length = edge.sum()
    print(f"n={n} side={side} seed={seed}: simple, 2-opt optimal, length {length:.1f}")


if __name__ == "__main__":
    import sys

    # python scaling_tour.py [N [SEEDS [SIDE]]]: the self-test (brute force, O(N^2)); e.g.
    # `300 3` (defaults) and `80 20 12` (a 13 x 13 grid: collinear points everywhere).
    size = int(sys.argv[1]) if len(sys.argv) > 1 else 300
    seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    side = int(sys.argv[3]) if len(sys.argv) > 3 else 10_000
    for s in range(1, 1 + seeds):
        _self_test(size, s, side)
