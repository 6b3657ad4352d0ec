"""Scaling instances from the official CG:SHOP 2025 generators (cgshop2025-pyutils 0.0.11).

Usage: python scaling_gen.py KIND N SEED OUT.instance.json [TOUR]   (the verifier venv's python)
KIND: point-set | simple-polygon | exterior | exterior-20 | ortho
TOUR (polygon types): scan | local | auto (default: scan up to 2,000 points, local above)

Draws go through Python's `random`, seeded with SEED, so a (KIND, N, SEED) always gives the
same file. The generators are called as they are, with two of their helpers swapped for
equivalents that scale (the official ones are quadratic through CGAL bindings: 500 points of a
simple polygon take about a minute, 10,000 would take hours):
- `_n_random_points` draws the same integers in the same order and accepts exactly the same
  ones (a point closer than the spacing to an earlier one is redrawn), with a grid of buckets
  instead of a scan over all earlier points. The official spacing (200 in a 10,000 square) fits
  only about 1,700 points, so above 1,000 points the spacing shrinks as 200 * sqrt(1000 / N):
  the same density as at N = 1,000.
- `_connect_via_tsp` is, with TOUR scan, the same 2-opt (the same scan order, the same swap
  test: closed segments that meet, else the shorter pair of float lengths) with the inner loop
  vectorised. It starts from the drawn order and still does not finish at 10,000 points
  (hours), so above 2,000 points (TOUR auto) or with TOUR local it is `scaling_tour.py`'s 2-opt
  local optimum of the same points by a method that scales (Hilbert-curve start, candidate
  lists, full passes, and an exact check that the polygon is simple): another tour of the same
  kind, not the scan's tour (0.6% longer at 1,000 points, 0.1% at 2,000; README).
Up to 1,000 points the patched generators (TOUR scan) give byte-identical instances to the
unpatched ones. The orthogonal generator is used unpatched (about 20 s at 2,000 vertices,
quadratic).
"-exterior-20" is `SimplePolygonWithExterior()(n, edge_del_prob=0.2)`. That generator leaves
`num_constraints` unset (its instances then fail their own validation), so it is set to the
number of constraints here.
"""

import json
import math
import random
import sys

import numpy as np
from cgshop2025_pyutils.generators import orthogonal, point_set, simple_polygons
from cgshop2025_pyutils.geometry import Point

from scaling_tour import connect_two_opt

# Above this many points the scan's tour (from the drawn order) takes too long: see the docstring.
SCAN_MAX_POINTS = 2000


def fast_random_points(num_points, min_dist=1.0):
    if num_points > 1000:
        min_dist = min_dist * math.sqrt(1000 / num_points)
    d2 = min_dist * min_dist
    cell = max(1, int(min_dist))
    grid = {}
    out = []
    while len(out) < num_points:
        x = random.randint(0, 10_000)
        y = random.randint(0, 10_000)
        cx, cy = x // cell, y // cell
        reach = int(min_dist // cell) + 1
        close = False
        for gx in range(cx - reach, cx + reach + 1):
            for gy in range(cy - reach, cy + reach + 1):
                for px, py in grid.get((gx, gy), ()):
                    if (px - x) ** 2 + (py - y) ** 2 < d2:
                        close = True
                        break
                if close:
                    break
            if close:
                break
        if out and close:
            continue
        grid.setdefault((cx, cy), []).append((x, y))
        out.append((x, y))
    return [Point(x, y) for x, y in out]


def _orient(a, b, c):
    return np.sign(
        (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1])
        - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])
    )


def _on_segment(a, b, p):
    """p (collinear with a, b) lies on the closed segment ab."""
    return (
        (np.minimum(a[..., 0], b[..., 0]) <= p[..., 0])
        & (p[..., 0] <= np.maximum(a[..., 0], b[..., 0]))
        & (np.minimum(a[..., 1], b[..., 1]) <= p[..., 1])
        & (p[..., 1] <= np.maximum(a[..., 1], b[..., 1]))
    )


def _contains(a, b, p):
    return (_orient(a, b, p) == 0) & _on_segment(a, b, p)


def _need_to_be_swapped(p1, p2, p3, p4):
    """The official `_need_to_be_swapped`, for one (p1, p2) against arrays p3, p4."""
    p1 = np.broadcast_to(p1, p3.shape)
    p2 = np.broadcast_to(p2, p3.shape)
    o1, o2 = _orient(p1, p2, p3), _orient(p1, p2, p4)
    o3, o4 = _orient(p3, p4, p1), _orient(p3, p4, p2)
    meet = (
        ((o1 * o2 < 0) & (o3 * o4 < 0))
        | ((o1 == 0) & _on_segment(p1, p2, p3))
        | ((o2 == 0) & _on_segment(p1, p2, p4))
        | ((o3 == 0) & _on_segment(p3, p4, p1))
        | ((o4 == 0) & _on_segment(p3, p4, p2))
    )
    length = lambda a, b: np.sqrt(((a - b) ** 2).sum(axis=-1).astype(np.float64))
    longer = length(p1, p2) + length(p3, p4) > length(p1, p3) + length(p2, p4)
    # p2 == p3 cannot happen (j >= i + 2, distinct points); p1 == p4 closes the tour.
    closing = (p1 == p4).all(axis=-1)
    closing_hit = _contains(p1, p2, p3) | _contains(p3, p4, p2)
    return np.where(closing, closing_hit, meet | longer)


def _integer_xy(points):
    xy = np.array([[round(float(p.x())), round(float(p.y()))] for p in points], dtype=np.int64)
    assert all(Point(int(x), int(y)) == p for (x, y), p in zip(xy, points))
    return xy


def local_connect_via_tsp(points):
    xy = _integer_xy(points)
    return [Point(int(xy[i, 0]), int(xy[i, 1])) for i in connect_two_opt(xy)]


def fast_connect_via_tsp(points):
    xy = _integer_xy(points)
    pts = np.vstack([xy, xy[:1]])
    m = len(pts)
    swaps = True
    while swaps:
        swaps = False
        for i in range(m - 1):
            j0 = i + 2
            while j0 < m - 1:
                js = np.arange(j0, m - 1)
                hit = _need_to_be_swapped(pts[i], pts[i + 1], pts[js], pts[js + 1])
                if not hit.any():
                    break
                j = int(js[int(np.argmax(hit))])
                pts[i + 1 : j + 1] = pts[i + 1 : j + 1][::-1].copy()
                swaps = True
                j0 = j + 1
    return [Point(int(x), int(y)) for x, y in pts[:-1]]


_Instance = simple_polygons.Cgshop2025Instance


def with_constraint_count(**fields):
    """The instance type, with `num_constraints` set (the exterior generator leaves it out,
    and the instance then fails its own validation)."""
    fields.setdefault("num_constraints", len(fields.get("additional_constraints") or []))
    return _Instance(**fields)


def main():
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__.split("\n\n")[1])
    kind, n, seed, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    tour = sys.argv[5] if len(sys.argv) == 6 else "auto"
    if tour == "auto":
        tour = "scan" if n <= SCAN_MAX_POINTS else "local"
    if tour not in ("scan", "local"):
        sys.exit(f"unknown tour {tour!r}: scan, local, auto")
    for mod in (point_set, simple_polygons):
        mod._n_random_points = fast_random_points
    simple_polygons._connect_via_tsp = (
        fast_connect_via_tsp if tour == "scan" else local_connect_via_tsp
    )
    simple_polygons.Cgshop2025Instance = with_constraint_count
    random.seed(seed)
    if kind == "point-set":
        inst = point_set.PointSetGenerator()(n)
    elif kind == "simple-polygon":
        inst = simple_polygons.SimplePolygonGenerator()(n)
    elif kind == "exterior":
        inst = simple_polygons.SimplePolygonWithExterior()(n)
    elif kind == "exterior-20":
        inst = simple_polygons.SimplePolygonWithExterior()(n, edge_del_prob=0.2)
    elif kind == "ortho":
        inst = orthogonal.SplitBasedOrthogonalGenerator()(n)
    else:
        sys.exit(f"unknown kind {kind!r}: point-set, simple-polygon, exterior, exterior-20, ortho")
    data = json.loads(inst.model_dump_json())
    data["num_constraints"] = len(data.get("additional_constraints") or [])
    # A uid that names the kind, size and seed (the generators' own repeat across seeds).
    data["instance_uid"] = f"official-{kind}_{n}_s{seed}"
    with open(out, "w") as f:
        json.dump(data, f)


if __name__ == "__main__":
    main()
