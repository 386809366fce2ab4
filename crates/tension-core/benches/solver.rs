//! Solver benchmarks: sweep throughput (arc-end updates per second: each arc counts once per end,
//! so springs per second are half of it) on synthetic skin-over-bone sheets of about 1k, 10k, 100k
//! and 1M points, and time to the same position error against the prefactored sparse-Cholesky
//! local/global mass-spring solver of Liu et al. 2013 built on faer.
//!
//! `equal_error/*`: each sheet is solved once to the f32 floor (the reference, x*); the error of a
//! state is its largest point distance from x* over the largest displacement of x* from rest. Every
//! solver is timed for the iterations it needs to reach the same error, 1 % (counted once, outside
//! the timing, against x*); `tension-chebyshev-own-rule` is the tension solver as a user runs it,
//! stopped by its own rule, whose error the bench prints. The baseline is set up fairly:
//! - its prefactored solve runs sequentially (`Par::Seq`; faer's default rayon parallelism beside
//!   criterion's threads on 2 cores made a 3-RHS solve 4-17x slower);
//! - Chebyshev on both sides or neither: the tension solver with and without its Chebyshev, the
//!   baseline plain and with Wang 2015's Chebyshev over its iterations (radius measured from its
//!   own plain run);
//! - its matrix from the arcs' laws: the rest stiffness `k0` (as Liu et al. take it), and an oracle
//!   one, each arc's secant stiffness `T / (l - L0)` at x* (the compressed arcs' `c k0`), the best
//!   a prefactored matrix can know;
//! - a hardening sheet (the skin's law: stiffening to a limit, 0.2 in compression) and a Hookean
//!   one (linear, the same in compression) beside it.
//!
//! Run: `cargo bench -p tension-core --bench solver` (TENSION_BENCH_SIZES=1000,10000 to limit sizes).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Par, Side};
use glam::Vec3;
use std::hint::black_box;
use std::sync::Arc;
use tension_core::synthetic::{Sheet, SheetSpec, sheet};
use tension_core::*;

fn sizes() -> Vec<usize> {
    std::env::var("TENSION_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|t| t.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![1_000, 10_000, 100_000, 1_000_000])
}

fn label(points: usize) -> String {
    if points >= 1_000_000 {
        format!("{}M", points / 1_000_000)
    } else {
        format!("{}k", points / 1000)
    }
}

fn bench_sheet(points: usize) -> Sheet {
    sheet_with(points, false)
}

/// A sheet of about `points` points: the skin's hardening laws, or Hookean ones (linear, as stiff
/// in compression as in tension).
fn sheet_with(points: usize, hookean: bool) -> Sheet {
    let mut spec = SheetSpec::with_points(points);
    spec.muscle = false;
    if hookean {
        let linear = |law: SpringLaw| SpringLaw::new(law.stiffness, 1.0e6, 1.0);
        spec.skin = linear(spec.skin);
        spec.bending = spec.bending.map(linear);
        spec.tissue = linear(spec.tissue);
    }
    sheet(&spec).expect("synthetic sheet")
}

/// The load of the convergence benchmark: an in-plane pull on a patch at the centre.
fn load(sh: &Sheet) -> Vec<(u32, Vec3)> {
    let (cx, cy) = (sh.nx / 2, sh.ny / 2);
    let mut f = Vec::new();
    for dy in 0..3 {
        for dx in 0..3 {
            f.push((sh.skin(cx + dx - 1, cy + dy - 1), Vec3::new(0.02, 0.01, 0.0)));
        }
    }
    f
}

fn arc_updates(net: &TensionNet) -> u64 {
    net.degree()
        .iter()
        .zip(net.kinds())
        .filter(|(_, k)| k.is_free())
        .map(|(d, _)| *d as u64)
        .sum()
}

fn pool(threads: usize) -> Arc<rayon::ThreadPool> {
    Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool"),
    )
}

fn sweeps(c: &mut Criterion) {
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    for points in sizes() {
        let sh = bench_sheet(points);
        let updates = arc_updates(&sh.net);
        let solver = Solver::new(sh.net.clone(), SolverConfig::plain());
        eprintln!(
            "net {}: {} points, {} arcs, {} arc-updates per sweep, net {:.0} B/point, net + solver state {:.0} B/point",
            label(points),
            sh.net.point_count(),
            sh.net.arc_count(),
            updates,
            sh.net.memory_bytes() as f64 / sh.net.point_count() as f64,
            solver.memory_bytes() as f64 / sh.net.point_count() as f64
        );
        group.throughput(Throughput::Elements(updates));
        let variants: [(&str, Backend, usize); 3] = [
            ("reference-1t", Backend::Reference, 1),
            ("parallel-1t", Backend::Parallel, 1),
            ("parallel-2t", Backend::Parallel, 2),
        ];
        for (name, backend, threads) in variants {
            let mut s = Solver::new(
                sh.net.clone(),
                SolverConfig {
                    backend,
                    ..SolverConfig::plain()
                },
            )
            .with_thread_pool(pool(threads));
            for (p, f) in load(&sh) {
                s.set_external_force(p, f).expect("finite force");
            }
            group.bench_function(BenchmarkId::new(name, label(points)), |b| {
                b.iter(|| black_box(s.sweep_with(1.0, 0).expect("sweep")))
            });
        }
    }
    group.finish();
}

/// Liu et al. 2013 local/global for statics, generalised to our hardening law: the local step sets
/// each arc's target vector d = (l - T(l) / k) u, the global step solves L x = f + J k d with the
/// constant, prefactored spring Laplacian L of the arcs' constants k (bone points are Dirichlet).
/// At its fixed point k (l - |d|) = T(l): the arcs' tensions balance f, the same equilibrium as
/// force reflection, whatever k is; k decides how fast it gets there.
struct Liu2013 {
    free: Vec<u32>,
    index_of: Vec<usize>,
    /// Arcs (each once): ends, rest length, law, the matrix's constant for it.
    arcs: Vec<(u32, u32, f32, u32, f32)>,
    fixed_rhs: Vec<[f64; 3]>,
    llt: faer::sparse::linalg::solvers::Llt<usize, f64>,
}

impl Liu2013 {
    /// The solver with each arc's matrix constant `k(a, b, rest, law)`.
    fn new(net: &TensionNet, k: impl Fn(u32, u32, f32, &SpringLaw) -> f32) -> Self {
        let n = net.point_count();
        let free: Vec<u32> = (0..n as u32).filter(|&i| net.kinds()[i as usize].is_free()).collect();
        let mut index_of = vec![usize::MAX; n];
        for (j, &p) in free.iter().enumerate() {
            index_of[p as usize] = j;
        }
        let mut arcs = Vec::new();
        for i in 0..n {
            for (j, rest, law) in net.row(i) {
                if (i as u32) < j {
                    let kk = k(i as u32, j, rest, &net.laws()[law as usize]);
                    arcs.push((i as u32, j, rest, law, kk));
                }
            }
        }
        let mut trip = Vec::new();
        let mut fixed_rhs = vec![[0.0f64; 3]; free.len()];
        let x0 = net.rest_positions();
        for &(a, b, _, _, kk) in &arcs {
            let kk = kk as f64;
            let (ia, ib) = (index_of[a as usize], index_of[b as usize]);
            for (q, ip, iq) in [(b, ia, ib), (a, ib, ia)] {
                if ip == usize::MAX {
                    continue;
                }
                trip.push(Triplet::new(ip, ip, kk));
                if iq != usize::MAX {
                    trip.push(Triplet::new(ip, iq, -kk));
                } else {
                    let xq = x0[q as usize];
                    for c in 0..3 {
                        fixed_rhs[ip][c] += kk * xq[c] as f64;
                    }
                }
            }
        }
        let m = free.len();
        let lap = SparseColMat::<usize, f64>::try_new_from_triplets(m, m, &trip).expect("laplacian");
        let llt = lap.sp_cholesky(Side::Lower).expect("SPD laplacian");
        Self {
            free,
            index_of,
            arcs,
            fixed_rhs,
            llt,
        }
    }

    /// One local/global iteration from `x` into `out` (all points, f32 records as the solver keeps
    /// them; the fixed points are copied).
    fn iterate(&self, net: &TensionNet, forces: &[(u32, Vec3)], x: &[[f32; 4]], out: &mut [[f32; 4]]) {
        let m = self.free.len();
        let mut rhs = faer::Mat::<f64>::zeros(m, 3);
        for j in 0..m {
            for c in 0..3 {
                rhs[(j, c)] = self.fixed_rhs[j][c];
            }
        }
        for &(p, f) in forces {
            let j = self.index_of[p as usize];
            for c in 0..3 {
                rhs[(j, c)] += f[c] as f64;
            }
        }
        for &(a, b, rest, law, kk) in &self.arcs {
            let law = net.laws()[law as usize];
            let e = Vec3::from_slice(&x[a as usize]) - Vec3::from_slice(&x[b as usize]);
            let l = e.length();
            let t = law.eval(l, rest).tension;
            let kd = e * (kk * (l - t / kk) / l);
            if let Some(&ia) = self.index_of.get(a as usize).filter(|&&v| v != usize::MAX) {
                for c in 0..3 {
                    rhs[(ia, c)] += kd[c] as f64;
                }
            }
            if let Some(&ib) = self.index_of.get(b as usize).filter(|&&v| v != usize::MAX) {
                for c in 0..3 {
                    rhs[(ib, c)] -= kd[c] as f64;
                }
            }
        }
        // Sequential: `equal_error` sets faer's global parallelism to `Par::Seq`.
        self.llt.solve_in_place(rhs.as_mut());
        out.copy_from_slice(x);
        for (j, &p) in self.free.iter().enumerate() {
            out[p as usize] = [rhs[(j, 0)] as f32, rhs[(j, 1)] as f32, rhs[(j, 2)] as f32, 0.0];
        }
    }
}

/// The largest distance of the points `free` of `x` from `xs`, over `disp` (cm).
fn error(free: &[u32], x: &[[f32; 4]], xs: &[[f32; 4]], disp: f32) -> f32 {
    free.iter()
        .map(|&p| (Vec3::from_slice(&x[p as usize]) - Vec3::from_slice(&xs[p as usize])).length())
        .fold(0.0f32, f32::max)
        / disp
}

/// Wang 2015's Chebyshev semi-iteration over any fixed-point map of spectral radius `rho`:
/// `x_{k+1} = omega_{k+1} (F(x_k) - x_{k-1}) + x_{k-1}` after `DELAY` plain iterations.
struct Chebyshev {
    rho: f32,
    omega: f32,
    k: u32,
}

impl Chebyshev {
    const DELAY: u32 = 10;

    fn new(rho: f32) -> Self {
        Chebyshev { rho, omega: 1.0, k: 0 }
    }

    fn next(&mut self) -> f32 {
        self.k += 1;
        let r2 = self.rho * self.rho;
        self.omega = if self.k <= Self::DELAY {
            1.0
        } else if self.k == Self::DELAY + 1 {
            2.0 / (2.0 - r2)
        } else {
            4.0 / (4.0 - r2 * self.omega)
        };
        self.omega
    }
}

/// A baseline run: Liu et al. from rest, plain or with Chebyshev at radius `rho`, for `iters`
/// iterations or (with `stop`) until `stop` says so; returns the iterations run.
fn run_liu(
    liu: &Liu2013,
    net: &TensionNet,
    forces: &[(u32, Vec3)],
    rho: Option<f32>,
    iters: u32,
    mut stop: impl FnMut(u32, &[[f32; 4]]) -> bool,
) -> u32 {
    let rest: Vec<[f32; 4]> = net.rest_positions().iter().map(|p| [p.x, p.y, p.z, 0.0]).collect();
    let (mut x, mut prev, mut next) = (rest.clone(), rest.clone(), rest);
    let mut cheb = rho.map(Chebyshev::new);
    for k in 1..=iters {
        liu.iterate(net, forces, &x, &mut next);
        if let Some(c) = cheb.as_mut() {
            let w = c.next();
            for &p in &liu.free {
                let p = p as usize;
                for i in 0..3 {
                    next[p][i] = w * (next[p][i] - prev[p][i]) + prev[p][i];
                }
            }
        }
        std::mem::swap(&mut prev, &mut x);
        std::mem::swap(&mut x, &mut next);
        if stop(k, &x) {
            return k;
        }
    }
    iters
}

/// The spectral radius of a plain iteration from its errors: the mean contraction over the second
/// half of a run of `errors` (one per iteration).
fn radius(errors: &[f32]) -> f32 {
    let n = errors.len();
    if n < 8 {
        return 0.9;
    }
    let (a, b) = (errors[n / 2], errors[n - 1]);
    ((b / a).powf(1.0 / (n - 1 - n / 2) as f32)).clamp(0.0, 0.9999)
}

fn equal_error(c: &mut Criterion) {
    // The baseline's prefactored solves run sequentially: faer's rayon parallelism on 2 cores,
    // beside criterion's threads, slowed a 3-RHS solve 4-17x.
    faer::set_global_parallelism(Par::Seq);
    let mut group = c.benchmark_group("equal_error");
    group.sample_size(10);
    for (case, hookean) in [("hardening", false), ("hookean", true)] {
        for points in sizes().into_iter().filter(|&p| (10_000..=100_000).contains(&p)) {
            let sh = sheet_with(points, hookean);
            let net = &sh.net;
            let forces = load(&sh);
            let tag = format!("{case}-{}", label(points));
            let make = |config: SolverConfig| {
                let mut s = Solver::new(
                    net.clone(),
                    SolverConfig {
                        backend: Backend::Parallel,
                        ..config
                    },
                )
                .with_thread_pool(pool(2));
                for &(p, f) in &forces {
                    s.set_external_force(p, f).expect("finite force");
                }
                s
            };
            // The reference: solved to the f32 floor (a residual of about 1.7e-6 of the mean arc).
            let mut r = make(SolverConfig {
                tolerance: 2.0e-6,
                accuracy: 0.0,
                max_sweeps: 200_000,
                ..SolverConfig::default()
            });
            let rr = r.solve().expect("reference");
            let xs = r.positions().to_vec();
            let free: Vec<u32> = (0..net.point_count() as u32)
                .filter(|&i| net.kinds()[i as usize].is_free())
                .collect();
            let rest = net.rest_positions();
            let disp = free
                .iter()
                .map(|&p| (Vec3::from_slice(&xs[p as usize]) - rest[p as usize]).length())
                .fold(0.0f32, f32::max);
            let err = |x: &[[f32; 4]]| error(&free, x, &xs, disp);
            eprintln!(
                "{tag}: reference {} sweeps to residual {:.1e}; largest displacement {disp:.4} cm; its error from rest {:.3}",
                rr.sweeps,
                rr.residual,
                err(&rest.iter().map(|p| [p.x, p.y, p.z, 0.0]).collect::<Vec<_>>())
            );

            // The tension solver as a user runs it: its default rule (1 % of the displacement),
            // and the error it reaches that way.
            let user = SolverConfig::default();
            let mut probe = make(user);
            let report = probe.solve().expect("solve");
            eprintln!(
                "{tag}: tension (Chebyshev, its stopping rule): {} sweeps, error {:.3} % (estimate {:.3} %)",
                report.sweeps,
                100.0 * err(probe.positions()),
                100.0 * report.error_estimate_cm / disp
            );
            group.bench_function(BenchmarkId::new("tension-chebyshev-own-rule-2t", &tag), |b| {
                b.iter_batched(
                    || make(user),
                    |mut s| black_box(s.solve().expect("solve")),
                    criterion::BatchSize::LargeInput,
                )
            });
            // Everyone to the same error, 1 % of the displacement, each stopped when it gets
            // there (counted against x*): the tension solver's Chebyshev sweeps without its stop
            // rule (tolerance 0 runs exactly the sweeps asked for).
            let target = DEFAULT_ACCURACY;
            let exact = SolverConfig {
                tolerance: 0.0,
                accuracy: 0.0,
                ..user
            };
            let error_after = |n: u32| {
                let mut s = make(exact);
                s.solve_for(n).expect("solve");
                err(s.positions())
            };
            let (mut lo, mut hi) = (1u32, 64u32);
            while error_after(hi) > target && hi < 100_000 {
                (lo, hi) = (hi, hi * 2);
            }
            while lo + 1 < hi {
                let mid = (lo + hi) / 2;
                if error_after(mid) > target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let n_tension = hi;
            eprintln!(
                "{tag}: tension (Chebyshev): {n_tension} sweeps to error {:.3} %",
                100.0 * error_after(n_tension)
            );
            group.bench_function(BenchmarkId::new("tension-chebyshev-2t", &tag), |b| {
                b.iter_batched(
                    || make(exact),
                    |mut s| black_box(s.solve_for(n_tension).expect("solve")),
                    criterion::BatchSize::LargeInput,
                )
            });

            // Neither side accelerated, at 10k points only (at 100k plain sweeps and plain
            // local/global iterations run for minutes a solve).
            let neither = points <= 10_000;
            // The tension solver without Chebyshev: plain sweeps to the same error.
            let plain = SolverConfig {
                tolerance: 0.0,
                accuracy: 0.0,
                ..SolverConfig::plain()
            };
            let mut s = make(plain);
            let mut sweeps = 0u32;
            while neither && err(s.positions()) > target && sweeps < 100_000 {
                s.sweep_with(1.0, sweeps).expect("sweep");
                sweeps += 1;
            }
            if neither {
                eprintln!(
                    "{tag}: tension plain (no Chebyshev): {sweeps} sweeps to error {:.3} %",
                    100.0 * err(s.positions())
                );
            }
            if neither && sweeps < 100_000 {
                group.bench_function(BenchmarkId::new("tension-plain-2t", &tag), |b| {
                    b.iter_batched(
                        || make(plain),
                        |mut s| {
                            for k in 0..sweeps {
                                black_box(s.sweep_with(1.0, k).expect("sweep"));
                            }
                        },
                        criterion::BatchSize::LargeInput,
                    )
                });
            }

            // The baseline with the rest stiffness and with the oracle secant stiffness at x*.
            let secant = |a: u32, b: u32, rest_len: f32, law: &SpringLaw| {
                let l = (Vec3::from_slice(&xs[a as usize]) - Vec3::from_slice(&xs[b as usize])).length();
                let ext = l - rest_len;
                if ext.abs() < 1.0e-6 * rest_len {
                    law.stiffness * if ext < 0.0 { law.compression } else { 1.0 }
                } else {
                    law.eval(l, rest_len).tension / ext
                }
            };
            let timed = |name: &str, make: &dyn Fn() -> Liu2013| {
                let t = std::time::Instant::now();
                let liu = make();
                eprintln!(
                    "{tag}: liu2013 ({name}): factorisation {:.3} s",
                    t.elapsed().as_secs_f64()
                );
                liu
            };
            for (matrix, liu) in [
                ("k0", timed("k0", &|| Liu2013::new(net, |_, _, _, law| law.stiffness))),
                ("secant", timed("secant", &|| Liu2013::new(net, secant))),
            ] {
                // The plain run measures the radius Chebyshev needs (at 100k, its first 400
                // iterations).
                let mut errors = Vec::new();
                let cap = if neither { 20_000 } else { 400 };
                let n_plain = run_liu(&liu, net, &forces, None, cap, |_, x| {
                    let e = err(x);
                    errors.push(e);
                    e <= target
                });
                let rho = radius(&errors);
                let n_cheb = run_liu(&liu, net, &forces, Some(rho), 20_000, |_, x| err(x) <= target);
                let plain_count = if neither {
                    n_plain.to_string()
                } else {
                    "(not run)".into()
                };
                eprintln!(
                    "{tag}: liu2013 ({matrix}): {plain_count} iterations plain, {n_cheb} with Chebyshev (radius {rho:.4}) to error {:.3} %",
                    100.0 * target
                );
                for (name, rho, n) in [("plain", None, n_plain), ("chebyshev", Some(rho), n_cheb)] {
                    if n >= 20_000 || (rho.is_none() && !neither) {
                        continue;
                    }
                    group.bench_function(BenchmarkId::new(format!("liu2013-{matrix}-{name}-seq"), &tag), |b| {
                        b.iter(|| black_box(run_liu(&liu, net, &forces, rho, n, |_, _| false)))
                    });
                }
            }
        }
    }
    group.finish();
}

criterion_group!(benches, sweeps, equal_error);
criterion_main!(benches);
