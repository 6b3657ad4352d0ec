//! Mutational fuzzer for the instance parser and validator, the solution parser and the
//! exact verifier. Not run by CI; see README (Benchmarks).
//!
//! Seeds are the fixtures in `tests/fixtures` (instances, solutions, bad instances). Each
//! input is a seed mutated structurally (as JSON: replace values with hostile ones, drop or
//! duplicate array entries and keys, change types) and/or byte-wise (flips, inserts,
//! deletions, splices, hostile tokens). Every input goes through the parsers; instances that
//! parse are verified against a stored solution of theirs, solutions that parse are verified
//! against their instance and written back and re-read (the round trip must give the same
//! solution). Panics are caught and counted, and each crashing input is saved.
//!
//! `cargo run --release -p nonobtuse-cli --example fuzz -- [--iters N] [--seed S]
//!  [--threads T] [--crashes DIR]`

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use nonobtuse_model::{
    Instance, Solution, parse_instance, parse_instance_unvalidated, parse_solution,
    solution_to_json,
};
use nonobtuse_verify::verify;
use serde_json::Value;

/// xorshift64*: small, seeded, good enough to pick mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn chance(&mut self, k: usize) -> bool {
        self.below(k) == 0
    }
}

fn hostile_value(rng: &mut Rng, len_hint: usize) -> Value {
    let l = len_hint as i64;
    match rng.below(24) {
        0 => Value::Null,
        1 => Value::Bool(rng.chance(2)),
        2 => Value::from(0),
        3 => Value::from(-1),
        4 => Value::from(l),
        5 => Value::from(l - 1),
        6 => Value::from(l + 1),
        7 => Value::from(i64::MAX),
        8 => Value::from(i64::MIN),
        9 => Value::from(u64::MAX),
        10 => Value::from(1.5),
        11 => Value::from(9007199254740993u64),
        12 => Value::from("1/0"),
        13 => Value::from("-7/3"),
        14 => Value::from("123456789012345678901234567890123456789/7"),
        15 => Value::from("0/-5"),
        16 => Value::from("1e3"),
        17 => Value::from(""),
        18 => Value::from("../../x"),
        19 => Value::Array(vec![]),
        20 => Value::Array(vec![Value::from(0), Value::from(0)]),
        21 => Value::Object(serde_json::Map::new()),
        22 => Value::from(rng.below(64) as i64 - 8),
        _ => Value::from(format!("{}", rng.next())),
    }
}

/// Applies one structural mutation somewhere in `v`.
fn mutate_value(v: &mut Value, rng: &mut Rng, depth: usize) {
    let descend = depth < 4 && rng.below(3) != 0;
    match v {
        Value::Object(map) if !map.is_empty() => {
            let keys: Vec<String> = map.keys().cloned().collect();
            let key = keys[rng.below(keys.len())].clone();
            if descend {
                mutate_value(map.get_mut(&key).expect("key exists"), rng, depth + 1);
                return;
            }
            match rng.below(4) {
                0 => {
                    map.remove(&key);
                }
                1 => {
                    let val = map.remove(&key).expect("key exists");
                    map.insert(format!("{key}_"), val);
                }
                2 => {
                    map.insert("unknown".into(), hostile_value(rng, 3));
                }
                _ => {
                    map.insert(key, hostile_value(rng, 3));
                }
            }
        }
        Value::Array(items) if !items.is_empty() => {
            let n = items.len();
            if descend {
                let i = rng.below(n);
                mutate_value(&mut items[i], rng, depth + 1);
                return;
            }
            match rng.below(9) {
                0 => {
                    items.remove(rng.below(n));
                }
                1 => {
                    let i = rng.below(n);
                    let x = items[i].clone();
                    items.insert(rng.below(n + 1), x);
                }
                2 => items.swap(rng.below(n), rng.below(n)),
                3 => items.truncate(rng.below(n)),
                4 => items.reverse(),
                5 => items.push(hostile_value(rng, n)),
                6 => {
                    let i = rng.below(n);
                    items[i] = hostile_value(rng, n);
                }
                7 => {
                    // Duplicate the whole array's content (long arrays, repeated entries).
                    let copy = items.clone();
                    items.extend(copy);
                }
                _ => {
                    for i in (1..n).rev() {
                        items.swap(i, rng.below(i + 1));
                    }
                }
            }
        }
        Value::Number(num) => {
            let x = num.as_i64().unwrap_or(0);
            *v = match rng.below(6) {
                0 => Value::from(x.wrapping_add(1)),
                1 => Value::from(x.wrapping_sub(1)),
                2 => Value::from(x.wrapping_neg()),
                3 => Value::from(x.wrapping_mul(2)),
                4 => Value::from(format!("{x}/{}", rng.below(5))),
                _ => hostile_value(rng, 8),
            };
        }
        _ => *v = hostile_value(rng, 8),
    }
}

const TOKENS: [&[u8]; 14] = [
    b"\"",
    b"[",
    b"]",
    b"{",
    b"}",
    b",",
    b":",
    b"-",
    b"/",
    b"0",
    b"99999999999999999999999",
    b"\\u0000",
    b"1e308",
    b"null",
];

fn mutate_bytes(bytes: &mut Vec<u8>, rng: &mut Rng, other: &[u8]) {
    let n = bytes.len().max(1);
    match rng.below(7) {
        0 => {
            let i = rng.below(n).min(bytes.len().saturating_sub(1));
            if let Some(b) = bytes.get_mut(i) {
                *b ^= 1 << rng.below(8);
            }
        }
        1 => {
            let i = rng.below(bytes.len() + 1);
            bytes.insert(i, rng.next() as u8);
        }
        2 => {
            let i = rng.below(n);
            let j = (i + 1 + rng.below(16)).min(bytes.len());
            if i < j {
                bytes.drain(i..j);
            }
        }
        3 => {
            let i = rng.below(bytes.len() + 1);
            let t = TOKENS[rng.below(TOKENS.len())];
            bytes.splice(i..i, t.iter().copied());
        }
        4 => {
            // Splice a piece of another seed.
            if !other.is_empty() {
                let a = rng.below(other.len());
                let b = (a + rng.below(64)).min(other.len());
                let i = rng.below(bytes.len() + 1);
                bytes.splice(i..i, other[a..b].iter().copied());
            }
        }
        5 => {
            let i = rng.below(n);
            let j = (i + rng.below(32)).min(bytes.len());
            if i < j {
                let piece = bytes[i..j].to_vec();
                bytes.splice(j..j, piece);
            }
        }
        _ => bytes.truncate(rng.below(n)),
    }
}

fn mutate(seed: &str, rng: &mut Rng, other: &str) -> String {
    let mut text = seed.to_string();
    if rng.below(4) != 0
        && let Ok(mut v) = serde_json::from_str::<Value>(seed)
    {
        for _ in 0..1 + rng.below(4) {
            mutate_value(&mut v, rng, 0);
        }
        text = v.to_string();
    }
    if rng.below(3) == 0 {
        let mut bytes = text.into_bytes();
        for _ in 0..1 + rng.below(3) {
            mutate_bytes(&mut bytes, rng, other.as_bytes());
        }
        text = String::from_utf8_lossy(&bytes).into_owned();
    }
    text
}

struct Seeds {
    instances: Vec<String>,
    solutions: Vec<String>,
    /// uid -> (instance, its stored solutions)
    pairs: BTreeMap<String, (Instance, Vec<Solution>)>,
}

fn read_dir(dir: &Path, max_bytes: u64) -> Vec<String> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    files.sort();
    files
        .into_iter()
        .filter(|p| std::fs::metadata(p).is_ok_and(|m| m.len() <= max_bytes))
        .filter_map(|p| std::fs::read_to_string(p).ok())
        .collect()
}

fn load_seeds() -> Seeds {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
    let mut instances = read_dir(&root.join("instances"), 20_000);
    instances.extend(read_dir(&root.join("bad-instances"), 20_000));
    let solutions = read_dir(&root.join("solutions"), 20_000);
    let mut pairs: BTreeMap<String, (Instance, Vec<Solution>)> = BTreeMap::new();
    for t in &instances {
        if let Ok(i) = parse_instance(t) {
            pairs.insert(i.uid.clone(), (i, Vec::new()));
        }
    }
    for t in &solutions {
        if let Ok(s) = parse_solution(t)
            && let Some(p) = pairs.get_mut(&s.instance_uid)
        {
            p.1.push(s);
        }
    }
    // The hand-made defect fixtures are solutions of fixture-square unless they say otherwise.
    Seeds {
        instances,
        solutions,
        pairs,
    }
}

#[derive(Default)]
struct Counts {
    inputs: AtomicU64,
    instance_inputs: AtomicU64,
    solution_inputs: AtomicU64,
    parsed_instances: AtomicU64,
    valid_instances: AtomicU64,
    parsed_solutions: AtomicU64,
    verified: AtomicU64,
    verified_ok: AtomicU64,
    panics: AtomicU64,
    roundtrip_mismatches: AtomicU64,
}

/// `Err((true, input))` for a panic, `Err((false, input))` for a round-trip mismatch.
fn one_input(seeds: &Seeds, rng: &mut Rng, c: &Counts) -> Result<(), (bool, String)> {
    let pick = |rng: &mut Rng, v: &[String]| v[rng.below(v.len())].clone();
    if rng.chance(2) {
        c.instance_inputs.fetch_add(1, Ordering::Relaxed);
        let seed = pick(rng, &seeds.instances);
        let other = pick(rng, &seeds.solutions);
        let text = mutate(&seed, rng, &other);
        let run = || {
            if parse_instance_unvalidated(&text).is_ok() {
                c.parsed_instances.fetch_add(1, Ordering::Relaxed);
            }
            if let Ok(inst) = parse_instance(&text) {
                c.valid_instances.fetch_add(1, Ordering::Relaxed);
                // A stored solution of the instance it came from, against the mutated instance.
                if let Some((_, sols)) = seeds.pairs.get(&inst.uid)
                    && !sols.is_empty()
                {
                    let sol = &sols[rng.below(sols.len())];
                    c.verified.fetch_add(1, Ordering::Relaxed);
                    if verify(&inst, sol).non_obtuse() {
                        c.verified_ok.fetch_add(1, Ordering::Relaxed);
                    }
                }
            }
        };
        catch_unwind(AssertUnwindSafe(run)).map_err(|_| (true, text.clone()))?;
    } else {
        c.solution_inputs.fetch_add(1, Ordering::Relaxed);
        let seed = pick(rng, &seeds.solutions);
        let other = pick(rng, &seeds.instances);
        let text = mutate(&seed, rng, &other);
        let mut mismatch = false;
        let run = || {
            if let Ok(sol) = parse_solution(&text) {
                c.parsed_solutions.fetch_add(1, Ordering::Relaxed);
                if parse_solution(&solution_to_json(&sol)).as_ref() != Ok(&sol) {
                    mismatch = true;
                }
                // Against its own instance, or (wrong uid) any instance: the verifier must
                // cope with both.
                let inst = match seeds.pairs.get(&sol.instance_uid) {
                    Some((i, _)) => i,
                    None => {
                        let all: Vec<&Instance> = seeds.pairs.values().map(|p| &p.0).collect();
                        all[rng.below(all.len())]
                    }
                };
                c.verified.fetch_add(1, Ordering::Relaxed);
                if verify(inst, &sol).non_obtuse() {
                    c.verified_ok.fetch_add(1, Ordering::Relaxed);
                }
            }
        };
        catch_unwind(AssertUnwindSafe(run)).map_err(|_| (true, text.clone()))?;
        if mismatch {
            c.roundtrip_mismatches.fetch_add(1, Ordering::Relaxed);
            return Err((false, text));
        }
    }
    Ok(())
}

fn main() {
    let mut iters: u64 = 100_000;
    let mut seed: u64 = 1;
    let mut threads: usize = 1;
    let mut crashes = PathBuf::from("target/fuzz-crashes");
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < args.len() {
        let val = args.get(i + 1).cloned().unwrap_or_default();
        match args[i].as_str() {
            "--iters" => iters = val.parse().expect("--iters N"),
            "--seed" => seed = val.parse().expect("--seed S"),
            "--threads" => threads = val.parse().expect("--threads T"),
            "--crashes" => crashes = PathBuf::from(val),
            other => {
                eprintln!("unknown argument {other}; see the doc comment of examples/fuzz.rs");
                std::process::exit(2);
            }
        }
        i += 2;
    }
    let seeds = load_seeds();
    eprintln!(
        "seeds: {} instances, {} solutions, {} instances with stored solutions",
        seeds.instances.len(),
        seeds.solutions.len(),
        seeds.pairs.values().filter(|p| !p.1.is_empty()).count()
    );
    // Panics are counted, not printed one by one.
    let last_panic: Mutex<Option<String>> = Mutex::new(None);
    std::panic::set_hook(Box::new(|info| {
        eprintln!("panic: {info}");
    }));
    let counts = Counts::default();
    let start = Instant::now();
    let next = AtomicU64::new(0);
    std::thread::scope(|scope| {
        for t in 0..threads.max(1) {
            let (seeds, counts, next, crashes, last_panic) =
                (&seeds, &counts, &next, &crashes, &last_panic);
            scope.spawn(move || {
                let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ (t as u64 + 1) | 1);
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    if k >= iters {
                        break;
                    }
                    counts.inputs.fetch_add(1, Ordering::Relaxed);
                    if let Err((panicked, text)) = one_input(seeds, &mut rng, counts) {
                        if panicked {
                            counts.panics.fetch_add(1, Ordering::Relaxed);
                        }
                        let _ = std::fs::create_dir_all(crashes);
                        let path = crashes.join(format!("crash-{seed}-{t}-{k}.json"));
                        let _ = std::fs::write(&path, &text);
                        *last_panic.lock().unwrap() = Some(path.display().to_string());
                    }
                    if k > 0 && k % 100_000 == 0 {
                        eprintln!(
                            "{k} inputs, {} panics, {:.0} s",
                            counts.panics.load(Ordering::Relaxed),
                            start.elapsed().as_secs_f64()
                        );
                    }
                }
            });
        }
    });
    let g = |a: &AtomicU64| a.load(Ordering::Relaxed);
    let secs = start.elapsed().as_secs_f64();
    println!("inputs tried        {}", g(&counts.inputs));
    println!(
        "  instance inputs   {} (parsed {}, valid {})",
        g(&counts.instance_inputs),
        g(&counts.parsed_instances),
        g(&counts.valid_instances)
    );
    println!(
        "  solution inputs   {} (parsed {})",
        g(&counts.solution_inputs),
        g(&counts.parsed_solutions)
    );
    println!(
        "verifier runs       {} (non-obtuse {})",
        g(&counts.verified),
        g(&counts.verified_ok)
    );
    println!("panics              {}", g(&counts.panics));
    println!("round-trip mismatch {}", g(&counts.roundtrip_mismatches));
    println!(
        "time                {secs:.1} s ({:.0} inputs/s, {threads} threads, seed {seed})",
        g(&counts.inputs) as f64 / secs
    );
    if let Some(p) = last_panic.lock().unwrap().as_ref() {
        println!(
            "failing inputs saved under {} (last: {p})",
            crashes.display()
        );
    }
}
