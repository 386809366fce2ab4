//! The fuzz targets' engine (no libFuzzer on stable): seed inputs mutated by a deterministic
//! PRNG for a fixed number of iterations; each input runs under `catch_unwind`, and a panic, an
//! overlong message or an unbounded result fails the test with the input saved to reproduce it.
//! `TENSION_FUZZ_ITERS` scales the budget, `TENSION_FUZZ_SEED` explores other sequences.

#![allow(dead_code)]

use std::panic::AssertUnwindSafe;
use std::path::PathBuf;

/// xorshift64*: small, fast, the same sequence on every machine.
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub(crate) fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `0..n` (`n > 0`).
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Tokens that break parsers: edge numbers, structure, paths, encodings.
const TOKENS: &[&str] = &[
    "-1",
    "0",
    "1e308",
    "-1e308",
    "1e9",
    "NaN",
    "inf",
    "4294967295",
    "18446744073709551616",
    "0.5",
    "12.5",
    "1e23",
    "\"\"",
    "null",
    "[]",
    "{}",
    "[[[[",
    "}}}}",
    ",",
    ":",
    "\"",
    "\\",
    "\u{feff}",
    "\u{0}",
    "..",
    "../",
    "/dev/zero",
    "file:///etc/passwd",
    "data:;base64,",
    "5126",
    "5125",
    "5121",
    "4",
    "252",
    "65535",
    "+",
    "++",
    "R",
    "L",
    "E",
    "F",
    "AU",
    "\r\n",
    "\n",
    " ",
    "\t",
    "#",
    "/",
    "//",
    "v",
    "f",
    "vn",
    "vt",
    "é",
    "\u{10FFFF}",
];

/// Numbers that break readers of structured files: counts, indices, offsets, strides,
/// component types (5120-5126), targets, edge floats.
const NUMBERS: &[f64] = &[
    -1.0,
    0.0,
    1.0,
    2.0,
    3.0,
    4.0,
    7.0,
    12.5,
    36.0,
    67.0,
    68.0,
    255.0,
    65535.0,
    4294967295.0,
    1e9,
    1e23,
    1e308,
    -1e308,
    5120.0,
    5121.0,
    5122.0,
    5123.0,
    5125.0,
    5126.0,
    34962.0,
    0.1,
];

/// A random edit of `input`: a structural one (a value of the JSON tree replaced, removed or
/// duplicated, or grafted from `other`) half the time when `input` is JSON, else [`mutate_bytes`].
pub(crate) fn mutate(rng: &mut Rng, input: &[u8], other: &[u8]) -> Vec<u8> {
    if rng.below(2) == 0
        && let Ok(mut tree) = serde_json::from_slice::<serde_json::Value>(input)
    {
        let graft = serde_json::from_slice::<serde_json::Value>(other).ok();
        for _ in 0..1 + rng.below(3) {
            mutate_tree(rng, &mut tree, graft.as_ref());
        }
        return serde_json::to_vec(&tree).unwrap_or_default();
    }
    mutate_bytes(rng, input, other)
}

/// Every node of `tree`, as JSON pointers.
fn pointers(tree: &serde_json::Value, at: String, out: &mut Vec<String>) {
    match tree {
        serde_json::Value::Array(items) => {
            for (k, v) in items.iter().enumerate() {
                pointers(v, format!("{at}/{k}"), out);
            }
        }
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                pointers(v, format!("{at}/{}", k.replace('~', "~0").replace('/', "~1")), out);
            }
        }
        _ => {}
    }
    out.push(at);
}

fn mutate_tree(rng: &mut Rng, tree: &mut serde_json::Value, graft: Option<&serde_json::Value>) {
    use serde_json::Value;
    let mut all = Vec::new();
    pointers(tree, String::new(), &mut all);
    let at = all[rng.below(all.len())].clone();
    let Some(node) = tree.pointer_mut(&at) else {
        return;
    };
    match rng.below(7) {
        0 | 1 => *node = NUMBERS[rng.below(NUMBERS.len())].into(),
        2 => {
            *node = match rng.below(5) {
                0 => Value::Null,
                1 => Value::String(TOKENS[rng.below(TOKENS.len())].into()),
                2 => Value::Array(Vec::new()),
                3 => Value::Object(Default::default()),
                _ => Value::Bool(rng.below(2) == 0),
            }
        }
        3 => match node {
            Value::Array(items) if !items.is_empty() => {
                let k = rng.below(items.len());
                items.remove(k);
            }
            Value::Object(map) if !map.is_empty() => {
                let key = map.keys().nth(rng.below(map.len())).cloned().unwrap_or_default();
                map.remove(&key);
            }
            _ => *node = Value::Null,
        },
        4 => {
            if let Value::Array(items) = node
                && !items.is_empty()
            {
                let copy = items[rng.below(items.len())].clone();
                for _ in 0..1 + rng.below(4) {
                    items.push(copy.clone());
                }
            }
        }
        5 => {
            if let Some(g) = graft {
                let mut theirs = Vec::new();
                pointers(g, String::new(), &mut theirs);
                if let Some(v) = g.pointer(&theirs[rng.below(theirs.len())]) {
                    *node = v.clone();
                }
            }
        }
        _ => {
            if let Value::Number(n) = node {
                let v = n.as_f64().unwrap_or(0.0);
                *node = match rng.below(4) {
                    0 => (v + 1.0).into(),
                    1 => (v - 1.0).into(),
                    2 => (v * 2.0).into(),
                    _ => (-v).into(),
                };
            }
        }
    }
}

/// One to four random byte edits of `input`, sometimes spliced with `other`.
pub(crate) fn mutate_bytes(rng: &mut Rng, input: &[u8], other: &[u8]) -> Vec<u8> {
    let mut out = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let len = out.len();
        let at = rng.below(len + 1);
        match rng.below(9) {
            0 if len > 0 => {
                let k = rng.below(len);
                out[k] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let k = rng.below(len);
                out[k] = b"\x00\xff\"{}[],-9.e\n+/:"[rng.below(16)];
            }
            2 if len > 0 => {
                let end = (at + 1 + rng.below(16)).min(len);
                out.drain(at.min(end)..end);
            }
            3 if len > 0 => {
                let start = rng.below(len);
                let end = (start + 1 + rng.below(64)).min(len);
                let copy = out[start..end].to_vec();
                for _ in 0..1 + rng.below(3) {
                    out.splice(at..at, copy.iter().copied());
                }
            }
            4 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                out.splice(at..at, t.iter().copied());
            }
            5 => {
                // Replace a run of digits (a number in the text) with an edge number.
                if let Some(start) = (at..len).chain(0..at).find(|&k| out[k].is_ascii_digit()) {
                    let mut end = start;
                    while end < len && (out[end].is_ascii_digit() || out[end] == b'.') {
                        end += 1;
                    }
                    let t = TOKENS[rng.below(12)].as_bytes();
                    out.splice(start..end, t.iter().copied());
                }
            }
            6 if len > 0 => out.truncate(rng.below(len)),
            7 if !other.is_empty() => {
                let from = rng.below(other.len());
                let end = (from + 1 + rng.below(256)).min(other.len());
                out.splice(at..at, other[from..end].iter().copied());
            }
            _ => {
                let end = (at + rng.below(8)).min(len);
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                out.splice(at..end, t.iter().copied());
            }
        }
    }
    out
}

thread_local! {
    static FUZZING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Installs (once) a panic hook that is silent on a thread that is fuzzing (its panics are
/// caught and reported with the input) and the default hook elsewhere.
fn quiet_panics_while_fuzzing() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !FUZZING.with(|f| f.get()) {
                default(info);
            }
        }));
    });
}

/// What a target says about one input: `Ok(size)` (a size to bound, e.g. a vertex count) or
/// `Err(message)` (a typed error's text).
pub(crate) type Outcome = Result<usize, String>;

/// Iterations for a target whose default budget is `default`, scaled by `TENSION_FUZZ_ITERS`
/// (a factor, e.g. `10` for a long run).
pub(crate) fn budget(default: usize) -> usize {
    let factor: f64 = std::env::var("TENSION_FUZZ_ITERS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1.0);
    ((default as f64) * factor).max(1.0) as usize
}

/// Runs `target` on the seeds and on `iterations` mutants of them. Fails on a panic, an error
/// message over 1,000 bytes, or an `Ok` size over `max_size`; the failing input is written to
/// `CARGO_TARGET_TMPDIR/fuzz-NAME-failure.bin`.
pub(crate) fn fuzz(
    name: &str,
    seeds: &[Vec<u8>],
    iterations: usize,
    max_size: usize,
    target: impl Fn(&[u8]) -> Outcome,
) {
    let seed: u64 = std::env::var("TENSION_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(14);
    let mut rng = Rng::new(
        seed ^ name
            .bytes()
            .fold(0u64, |h, b| h.wrapping_mul(31).wrapping_add(b as u64)),
    );
    let mut errors = 0usize;
    quiet_panics_while_fuzzing();
    FUZZING.with(|f| f.set(true));
    let mut failure: Option<(Vec<u8>, String)> = None;
    for k in 0..seeds.len() + iterations {
        let input = if k < seeds.len() {
            seeds[k].clone()
        } else {
            let a = &seeds[rng.below(seeds.len())];
            let b = &seeds[rng.below(seeds.len())];
            mutate(&mut rng, a, b)
        };
        match std::panic::catch_unwind(AssertUnwindSafe(|| target(&input))) {
            Ok(Ok(size)) if size > max_size => {
                failure = Some((input, format!("result of size {size} > {max_size}")));
            }
            Ok(Ok(_)) => {}
            Ok(Err(message)) if message.len() > 1000 || message.is_empty() => {
                failure = Some((input, format!("message of {} bytes: {:.300}", message.len(), message)));
            }
            Ok(Err(_)) => errors += 1,
            Err(panic) => {
                let what = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                failure = Some((input, format!("panic: {what}")));
            }
        }
        if failure.is_some() {
            break;
        }
    }
    FUZZING.with(|f| f.set(false));
    if let Some((input, why)) = failure {
        let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz-{name}-failure.bin"));
        let _ = std::fs::write(&path, &input);
        panic!("fuzz {name}: {why}; input saved to {}", path.display());
    }
    println!(
        "fuzz {name}: {} inputs, {errors} typed errors, no panic",
        seeds.len() + iterations
    );
    assert!(
        errors > 0,
        "fuzz {name}: the mutations never produced an error: the engine is not mutating"
    );
}
