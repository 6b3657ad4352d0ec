//! Developer tool (issue #12): runs the solver's position annealing
//! ([`nonobtuse_solver::exhaustive::Anneal`]) alone for one target count and describes every
//! state it finds relative to the input (on which segment, foot of which vertex, right
//! angles at them), to see what kind of point a general generator should propose. Each
//! found state is checked by the independent verifier and written as a solution file.
//!
//! `cargo run --release -p nonobtuse-solver --example discover -- INSTANCE K [--from SOL]
//! [--iters N] [--seed S] [--out DIR]` (`--from`: the best state known, whose points on
//! segments set the split between free points and forced feet; default: the input alone).

use nonobtuse_cdt::{Cdt, VertexId};
use nonobtuse_exact::{AngleClass, Point, SegmentPosition, angle_at, on_segment};
use nonobtuse_model::{Instance, Solution};
use nonobtuse_solver::exhaustive::Anneal;
use nonobtuse_solver::internals::cdt_from_solution;
use nonobtuse_solver::{Session, SolverOptions};

fn main() {
    let mut args = std::env::args().skip(1);
    let inst_path = args.next().expect("INSTANCE");
    let k: usize = args.next().expect("K").parse().expect("K: a count");
    let (mut from, mut iters, mut seed, mut out) =
        (None, 3_000_000u64, 1u64, "/tmp/discover".to_string());
    while let Some(a) = args.next() {
        let v = args.next().expect("value");
        match a.as_str() {
            "--from" => from = Some(v),
            "--iters" => iters = v.parse().expect("--iters: a count"),
            "--seed" => seed = v.parse().expect("--seed: a number"),
            "--out" => out = v,
            _ => panic!("unknown option {a}"),
        }
    }
    let inst: Instance =
        nonobtuse_model::parse_instance(&std::fs::read_to_string(&inst_path).unwrap()).unwrap();
    let base = Cdt::new(inst.points.clone(), &inst.boundary, &inst.constraints).unwrap();
    let best = match &from {
        Some(f) => {
            let sol: Solution =
                nonobtuse_model::parse_solution(&std::fs::read_to_string(f).unwrap()).unwrap();
            cdt_from_solution(&inst, &sol).unwrap()
        }
        None => {
            let options = SolverOptions {
                seed,
                time_limit_ms: f64::INFINITY,
                max_steps: Some(500),
            };
            let mut session = Session::new(&inst, options).unwrap();
            while !session.step_units(100).done {}
            match session.best_solution() {
                Some(sol) if session.progress().best_steiner.is_some() => {
                    cdt_from_solution(&inst, &sol).unwrap()
                }
                _ => base.clone(),
            }
        }
    };
    println!("start: {} Steiner points", best.steiner_count());
    let segs: Vec<(Point, Point)> = base
        .constrained_edges()
        .into_iter()
        .map(|[a, b]| (base.point(a).clone(), base.point(b).clone()))
        .collect();
    let mut anneal = Anneal::new(base, inst.points.clone(), seed);
    anneal.set_target(k, &best);
    std::fs::create_dir_all(&out).unwrap();
    let mut found = 0;
    while anneal.iterations() < iters {
        if let Some(state) = anneal.run(10_000) {
            found += 1;
            report(&inst, &state, &segs, &out, found, anneal.iterations());
        }
    }
    println!("found {found} in {} iterations", anneal.iterations());
}

fn report(inst: &Instance, cdt: &Cdt, segs: &[(Point, Point)], out: &str, nth: usize, it: u64) {
    let sol = nonobtuse_solver::internals::solution_from_cdt(cdt, &inst.uid);
    let rep = nonobtuse_verify::verify(inst, &sol);
    println!(
        "FOUND #{nth} after {it} iterations: {} Steiner, verifier non-obtuse: {}",
        sol.steiner.len(),
        rep.non_obtuse()
    );
    let path = format!("{out}/{}.{nth}.solution.json", inst.uid);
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
