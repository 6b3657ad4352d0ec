"""Join orthogonal polygons side by side into one polygon, for bench/scaling-composite.sh.

Usage: python3 bench/compose_ortho.py UID PART.instance.json... > OUT.instance.json

Each part is an orthogonal polygon (its region boundary, CCW). The parts are placed left to
right, each GAP to the right of the previous one's extreme vertical edge and centred on it in
y, and joined by a horizontal corridor a third as high as the two edges' common span: the
corridor leaves the previous part's rightmost (upward) edge and enters the next part's leftmost
(downward) edge, so each join adds four vertices and the result is one simple orthogonal
polygon with the parts' geometry unchanged. The CLI's validation (simple boundary) checks it.
"""

import json
import sys

GAP = 200_000


def load(path):
    d = json.load(open(path))
    return [(d["points_x"][i], d["points_y"][i]) for i in d["region_boundary"]]


def area2(poly):
    m = len(poly)
    return sum(poly[i][0] * poly[(i + 1) % m][1] - poly[(i + 1) % m][0] * poly[i][1] for i in range(m))


def extreme_vertical_edge(poly, upward):
    """Index i of the vertical edge poly[i] -> poly[i+1] with the largest x among upward edges
    (the rightmost: a CCW polygon goes up its right side), or the smallest x among downward ones."""
    best = None
    for i, a in enumerate(poly):
        b = poly[(i + 1) % len(poly)]
        if a[0] != b[0] or (b[1] > a[1]) != upward:
            continue
        if best is None or (a[0] > poly[best][0] if upward else a[0] < poly[best][0]):
            best = i
    return best


def join(left, right):
    i = extreme_vertical_edge(left, upward=True)
    a0, a1 = left[i], left[(i + 1) % len(left)]  # a0 below a1
    j = extreme_vertical_edge(right, upward=False)
    b0, b1 = right[j], right[(j + 1) % len(right)]  # b0 above b1
    dx = a0[0] + GAP - b0[0]
    dy = (a0[1] + a1[1]) // 2 - (b0[1] + b1[1]) // 2
    right = [(x + dx, y + dy) for x, y in right]
    b0, b1 = right[j], right[(j + 1) % len(right)]
    lo, hi = max(a0[1], b1[1]), min(a1[1], b0[1])
    if hi - lo < 3:
        sys.exit("compose_ortho: the extreme edges do not overlap enough for a corridor")
    c1, c2 = lo + (hi - lo) // 3, lo + 2 * (hi - lo) // 3
    # Around the right part from its edge's lower end back to its upper end.
    around = right[j + 1 :] + right[: j + 1]
    return left[: i + 1] + [(a0[0], c1), (b0[0], c1)] + around + [(b0[0], c2), (a0[0], c2)] + left[i + 1 :]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__.split("\n\n")[1])
    parts = [load(p) for p in sys.argv[2:]]
    for path, poly in zip(sys.argv[2:], parts):
        if area2(poly) <= 0:
            sys.exit(f"compose_ortho: {path}: the boundary is not counter-clockwise")
    poly = parts[0]
    for part in parts[1:]:
        poly = join(poly, part)
    if len(set(poly)) != len(poly):
        sys.exit("compose_ortho: a corridor end coincides with a vertex")
    x0, y0 = min(x for x, _ in poly), min(y for _, y in poly)
    n = len(poly)
    json.dump(
        {
            "instance_uid": sys.argv[1],
            "num_points": n,
            "points_x": [x - x0 for x, _ in poly],
            "points_y": [y - y0 for _, y in poly],
            "region_boundary": list(range(n)),
            "num_constraints": 0,
            "additional_constraints": [],
        },
        sys.stdout,
    )


if __name__ == "__main__":
    main()
