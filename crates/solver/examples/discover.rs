//! Developer tool (issue #12): discovery of Steiner configurations that no candidate
//! generator proposes. Simulated annealing over `k` Steiner positions on the exact CDT:
//! interior points move continuously (snapped to a fine dyadic grid), points on an input
//! segment move along it or jump to the exact foot of a neighbour; the energy is the summed
//! excess over 90° of the triangles' largest angles (floats steer), and a state counts as
//! found only when the exact CDT has no obtuse triangle and the independent verifier
//! accepts it. Found solutions are written as solution files and their points described
//! relative to the input (on which segment, foot of which vertex, right angles at them), to
//! see what kind of point a general generator should propose.
//!
//! `cargo run --release -p nonobtuse-solver --example discover -- INSTANCE K [--from SOL]
//! [--iters N] [--restarts R] [--seed S] [--out DIR]`

use nonobtuse_cdt::{Cdt, VertexId};
use nonobtuse_exact::Point;
use nonobtuse_exact::{AngleClass, BigInt, BigRational, SegmentPosition, angle_at, on_segment};
use nonobtuse_model::{Instance, Solution};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn normal(&mut self) -> f64 {
        let u = self.unit().max(1e-300);
        let v = self.unit();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

#[derive(Clone)]
struct Sp {
    p: Point,
    /// Index of the input segment the point lies on (None: interior).
    seg: Option<usize>,
}

const GRID: i64 = 1 << 10;

fn snap_grid(x: f64, y: f64) -> Point {
    let g = BigInt::from(GRID);
    let rx = BigRational::new(BigInt::from((x * GRID as f64).round() as i64), g.clone());
    let ry = BigRational::new(BigInt::from((y * GRID as f64).round() as i64), g);
    Point::new(rx, ry)
}

fn on_seg(a: &Point, b: &Point, t: f64) -> Point {
    let t = t.clamp(1e-6, 1.0 - 1e-6);
    let q = 1i64 << 16;
    let tr = BigRational::new(BigInt::from((t * q as f64).round() as i64), BigInt::from(q));
    Point::lerp(a, b, &tr)
}

fn angle_excess(cdt: &Cdt) -> f64 {
    let mut e = 0.0;
    for t in cdt.region_triangles() {
        let [a, b, c] = cdt.triangle_points(t).map(|p| p.to_f64());
        for (p, q, r) in [(a, b, c), (b, c, a), (c, a, b)] {
            let u = (q.0 - p.0, q.1 - p.1);
            let v = (r.0 - p.0, r.1 - p.1);
            let cos = (u.0 * v.0 + u.1 * v.1)
                / ((u.0 * u.0 + u.1 * u.1).sqrt() * (v.0 * v.0 + v.1 * v.1).sqrt());
            if cos < 0.0 {
                e += cos.clamp(-1.0, 0.0).acos().to_degrees() - 90.0;
            }
        }
    }
    e
}

/// Inserts the foot of the obtuse corner on the constrained edge it faces, for every obtuse
/// triangle that has one, until none is left or `cap` feet went in (an altitude drop onto a
/// segment is forced there: a segment point with one inner neighbour needs two right angles).
fn auto_feet(cdt: &mut Cdt, cap: usize) -> usize {
    let mut added = 0;
    while added < cap {
        let mut foot = None;
        for t in cdt.obtuse_iter() {
            let Some(c) = cdt.obtuse_corner(t) else {
                continue;
            };
            if !cdt.is_constrained(t, c) {
                continue;
            }
            let [a, b] = cdt.edge(t, c);
            let v = cdt.triangle(t)[c as usize];
            if let Some(f) = Point::foot_inside_segment(cdt.point(v), cdt.point(a), cdt.point(b)) {
                foot = Some(f);
                break;
            }
        }
        let Some(f) = foot else { break };
        if cdt.insert(f).is_err() {
            break;
        }
        added += 1;
    }
    added
}

/// Energy of a configuration (None if a point could not be inserted): the angle excess and
/// obtuse count after the forced feet, plus a charge for every point above `k`.
fn energy(base: &mut Cdt, sps: &[Sp], k: usize) -> Option<(f64, usize, usize)> {
    let cp = base.checkpoint();
    for s in sps {
        if base.insert(s.p.clone()).is_err() {
            base.rollback(cp);
            return None;
        }
    }
    let feet = auto_feet(base, k + 4 - sps.len().min(k));
    let total = sps.len() + feet;
    let over = total.saturating_sub(k) as f64;
    let r = (
        angle_excess(base) + 0.5 * base.obtuse_count() as f64 + 3.0 * over,
        base.obtuse_count(),
        total,
    );
    base.rollback(cp);
    Some(r)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let inst_path = args.next().expect("INSTANCE");
    let k: usize = args.next().expect("K").parse().unwrap();
    let (mut from, mut iters, mut restarts, mut seed, mut out) =
        (None, 200_000u64, 20u64, 1u64, "/tmp/discover".to_string());
    let mut m: Option<usize> = None;
    let mut verbose = false;
    let mut thi = 5.0f64;
    while let Some(a) = args.next() {
        let v = args.next().expect("value");
        match a.as_str() {
            "--from" => from = Some(v),
            "--iters" => iters = v.parse().unwrap(),
            "--restarts" => restarts = v.parse().unwrap(),
            "--seed" => seed = v.parse().unwrap(),
            "--out" => out = v,
            "--thi" => thi = v.parse().unwrap(),
            "--verbose" => verbose = v != "0",
            "--m" => m = Some(v.parse().unwrap()),
            _ => panic!("unknown {a}"),
        }
    }
    let inst: Instance =
        nonobtuse_model::parse_instance(&std::fs::read_to_string(&inst_path).unwrap()).unwrap();
    let mut base = Cdt::new(inst.points.clone(), &inst.boundary, &inst.constraints).unwrap();
    let segs: Vec<(Point, Point)> = base
        .constrained_edges()
        .into_iter()
        .map(|[a, b]| (base.point(a).clone(), base.point(b).clone()))
        .collect();
    let fl: Vec<(f64, f64)> = inst.points.iter().map(|p| p.to_f64()).collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in &fl {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let diam = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
    let start: Vec<Sp> = match &from {
        Some(f) => {
            let sol: Solution =
                nonobtuse_model::parse_solution(&std::fs::read_to_string(f).unwrap()).unwrap();
            sol.steiner
                .iter()
                .map(|p| Sp {
                    p: p.clone(),
                    seg: segs
                        .iter()
                        .position(|(a, b)| on_segment(p, a, b) == SegmentPosition::Interior),
                })
                .collect()
        }
        None => Vec::new(),
    };
    let region = base.region_triangles();
    let mut rng = Rng(seed);
    std::fs::create_dir_all(&out).unwrap();
    let mut found = 0;
    for restart in 0..restarts {
        // Start: the given solution minus random points, or random points, up to k.
        let mut cur: Vec<Sp> = start.clone();
        let want = m.unwrap_or(k);
        if m.is_some() {
            cur.retain(|s| s.seg.is_none());
        }
        while cur.len() > want {
            let i = rng.below(cur.len());
            cur.swap_remove(i);
        }
        while cur.len() < want {
            cur.push(random_point(&mut rng, &base, &region, &segs, m.is_some()));
        }
        let Some((mut e, _, _)) = energy(&mut base, &cur, k) else {
            continue;
        };
        let mut best_e = e;
        let mut best_cfg = cur.clone();
        let (t_hi, t_lo) = (thi, 0.02f64);
        for it in 0..iters {
            let temp = t_hi * (t_lo / t_hi).powf(it as f64 / iters as f64);
            let i = rng.below(cur.len());
            let old = cur[i].clone();
            let r = rng.unit();
            if r < 0.03 {
                cur[i] = random_point(&mut rng, &base, &region, &segs, m.is_some());
            } else if let Some(s) = old.seg {
                let (a, b) = &segs[s];
                if r < 0.25 {
                    // Foot of a random vertex (input or Steiner) on the segment.
                    let pool = inst.points.len() + cur.len();
                    let j = rng.below(pool);
                    let v = if j < inst.points.len() {
                        inst.points[j].clone()
                    } else {
                        cur[j - inst.points.len()].p.clone()
                    };
                    match Point::foot_inside_segment(&v, a, b) {
                        Some(f) => cur[i].p = f,
                        None => continue,
                    }
                } else {
                    let tp = Point::projection_parameter(&old.p, a, b)
                        .map(|t| num_traits::ToPrimitive::to_f64(&t).unwrap_or(0.5))
                        .unwrap_or(0.5);
                    let len = Point::distance2_f64(a, b).sqrt();
                    let sig = diam * 10f64.powf(-4.0 + 3.0 * rng.unit()) / len;
                    cur[i].p = on_seg(a, b, tp + sig * rng.normal());
                }
            } else {
                let (x, y) = old.p.to_f64();
                let sig = diam * 10f64.powf(-4.0 + 3.0 * rng.unit());
                cur[i].p = snap_grid(x + sig * rng.normal(), y + sig * rng.normal());
            }
            match energy(&mut base, &cur, k) {
                Some((ne, obt, total)) => {
                    if ne <= e || rng.unit() < (-(ne - e) / temp).exp() {
                        e = ne;
                        if e < best_e {
                            best_e = e;
                            best_cfg = cur.clone();
                        }
                        if obt == 0 && total <= k {
                            found += 1;
                            report(&inst, &cur, &segs, &out, restart, it);
                            break;
                        }
                    } else {
                        cur[i] = old;
                    }
                }
                None => cur[i] = old,
            }
        }
        eprintln!("restart {restart}: best energy {best_e:.4}");
        if verbose {
            describe_best(&inst, &best_cfg);
        }
    }
    println!("found {found}");
}

fn random_point(
    rng: &mut Rng,
    base: &Cdt,
    region: &[u32],
    segs: &[(Point, Point)],
    inner: bool,
) -> Sp {
    if !inner && rng.unit() < 0.4 {
        let s = rng.below(segs.len());
        return Sp {
            p: on_seg(&segs[s].0, &segs[s].1, rng.unit()),
            seg: Some(s),
        };
    }
    let t = region[rng.below(region.len())];
    let [a, b, c] = base.triangle_points(t).map(|p| p.to_f64());
    let (mut u, mut v) = (rng.unit(), rng.unit());
    if u + v > 1.0 {
        u = 1.0 - u;
        v = 1.0 - v;
    }
    let x = a.0 + u * (b.0 - a.0) + v * (c.0 - a.0);
    let y = a.1 + u * (b.1 - a.1) + v * (c.1 - a.1);
    Sp {
        p: snap_grid(x, y),
        seg: None,
    }
}

fn report(inst: &Instance, cur: &[Sp], segs: &[(Point, Point)], out: &str, restart: u64, it: u64) {
    let mut cdt = Cdt::new(inst.points.clone(), &inst.boundary, &inst.constraints).unwrap();
    for s in cur {
        cdt.insert(s.p.clone()).unwrap();
    }
    auto_feet(&mut cdt, 64);
    let sol = nonobtuse_solver::internals::solution_from_cdt(&cdt, &inst.uid);
    let rep = nonobtuse_verify::verify(inst, &sol);
    println!(
        "FOUND restart {restart} iter {it}: {} Steiner, verifier non-obtuse: {}",
        sol.steiner.len(),
        rep.non_obtuse()
    );
    let path = format!("{out}/{}.r{restart}.solution.json", inst.uid);
    std::fs::write(&path, nonobtuse_model::solution_to_json(&sol)).unwrap();
    println!("  -> {path}");
    let n = inst.points.len();
    for v in cdt.steiner_vertices() {
        let p = cdt.point(v);
        let (x, y) = p.to_f64();
        let seg = segs
            .iter()
            .position(|(a, b)| on_segment(p, a, b) == SegmentPosition::Interior);
        let nb: Vec<VertexId> = cdt.vertex_neighbors(v);
        let mut feet = Vec::new();
        if let Some(s) = seg {
            for &u in &nb {
                if Point::foot(cdt.point(u), &segs[s].0, &segs[s].1).as_ref() == Some(p) {
                    feet.push(u);
                }
            }
        }
        let name = |u: VertexId| {
            if (u as usize) < n {
                format!("i{u}")
            } else {
                format!("s{u}")
            }
        };
        let mut rights = Vec::new();
        for t in cdt.vertex_triangles(v) {
            let tv = cdt.triangle(t);
            let k = tv.iter().position(|&w| w == v).unwrap();
            let (a, b) = (tv[(k + 1) % 3], tv[(k + 2) % 3]);
            if angle_at(cdt.point(a), p, cdt.point(b)) == AngleClass::Right {
                rights.push(format!("{}-{}", name(a), name(b)));
            }
        }
        println!(
            "  s{v} ({x:.3}, {y:.3}) deg {} seg {:?} foot-of {:?} right-angles {:?}",
            nb.len(),
            seg,
            feet.iter().map(|&u| name(u)).collect::<Vec<_>>(),
            rights
        );
    }
}

/// The obtuse triangles left in a configuration (with the forced feet), by vertex.
fn describe_best(inst: &Instance, cur: &[Sp]) {
    let mut cdt = Cdt::new(inst.points.clone(), &inst.boundary, &inst.constraints).unwrap();
    for s in cur {
        let _ = cdt.insert(s.p.clone());
    }
    let feet = auto_feet(&mut cdt, 64);
    let n = inst.points.len() as u32;
    let name = |u: VertexId| {
        if u < n {
            format!("i{u}")
        } else {
            format!("s{u}")
        }
    };
    let pts: Vec<String> = cdt
        .steiner_vertices()
        .iter()
        .map(|&v| {
            let (x, y) = cdt.point(v).to_f64();
            format!("{}({x:.1},{y:.1})", name(v))
        })
        .collect();
    eprintln!("  {} feet; points {}", feet, pts.join(" "));
    for t in cdt.obtuse_iter() {
        let tv = cdt.triangle(t);
        eprintln!(
            "  obtuse {:?} at {}",
            tv.map(name),
            name(tv[cdt.obtuse_corner(t).unwrap() as usize])
        );
    }
}
