//! Solver benchmarks: sweep throughput (arc-end updates per second: each arc counts once per end,
//! so springs per second are half of it) and time to converge, on synthetic skin-over-bone sheets
//! of about 1k, 10k, 100k and 1M points, against the prefactored
//! sparse-Cholesky local/global mass-spring solver of Liu et al. 2013 built on faer.
//!
//! Run: `cargo bench -p tension-core --bench solver` (TENSION_BENCH_SIZES=1000,10000 to limit sizes).

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use faer::Side;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use glam::Vec3;
use std::hint::black_box;
use std::sync::Arc;
use tension_core::synthetic::{Sheet, SheetSpec, sheet};
use tension_core::*;

/// Relative residual both solvers must reach in the convergence benchmark.
const TARGET_RESIDUAL: f32 = 1.0e-4;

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
    let mut spec = SheetSpec::with_points(points);
    spec.muscle = false;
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
/// each arc's target vector d = (l - T(l) / k0) u, the global step solves L x = f + J d with the
/// constant, prefactored spring Laplacian L (bone points are Dirichlet). At its fixed point the
/// arcs' tensions balance f, the same equilibrium as force reflection.
struct Liu2013 {
    free: Vec<u32>,
    index_of: Vec<usize>,
    arcs: Vec<(u32, u32, f32, u32)>,
    fixed_rhs: Vec<[f64; 3]>,
    llt: faer::sparse::linalg::solvers::Llt<usize, f64>,
}

impl Liu2013 {
    fn new(net: &TensionNet) -> Self {
        let n = net.point_count();
        let free: Vec<u32> = (0..n as u32).filter(|&i| net.kinds()[i as usize].is_free()).collect();
        let mut index_of = vec![usize::MAX; n];
        for (k, &p) in free.iter().enumerate() {
            index_of[p as usize] = k;
        }
        let mut arcs = Vec::new();
        for i in 0..n {
            for (j, rest, law) in net.row(i) {
                if (i as u32) < j {
                    arcs.push((i as u32, j, rest, law));
                }
            }
        }
        let mut trip = Vec::new();
        let mut fixed_rhs = vec![[0.0f64; 3]; free.len()];
        let x0 = net.rest_positions();
        for &(a, b, _, law) in &arcs {
            let k = net.laws()[law as usize].stiffness as f64;
            let (ia, ib) = (index_of[a as usize], index_of[b as usize]);
            for (p, q, ip, iq) in [(a, b, ia, ib), (b, a, ib, ia)] {
                let _ = p;
                if ip != usize::MAX {
                    trip.push(Triplet::new(ip, ip, k));
                    if iq != usize::MAX {
                        trip.push(Triplet::new(ip, iq, -k));
                    } else {
                        let xq = x0[q as usize];
                        for c in 0..3 {
                            fixed_rhs[ip][c] += k * xq[c] as f64;
                        }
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

    /// One local/global iteration on `x` (all points, f32 records as the solver keeps them).
    fn iterate(&self, net: &TensionNet, forces: &[(u32, Vec3)], x: &mut [[f32; 4]]) {
        let m = self.free.len();
        let mut rhs = faer::Mat::<f64>::zeros(m, 3);
        for k in 0..m {
            for c in 0..3 {
                rhs[(k, c)] = self.fixed_rhs[k][c];
            }
        }
        for &(p, f) in forces {
            let k = self.index_of[p as usize];
            for c in 0..3 {
                rhs[(k, c)] += f[c] as f64;
            }
        }
        for &(a, b, rest, law) in &self.arcs {
            let law = net.laws()[law as usize];
            let e = Vec3::from_slice(&x[a as usize]) - Vec3::from_slice(&x[b as usize]);
            let l = e.length();
            let t = law.eval(l, rest).tension;
            let d = e * ((l - t / law.stiffness) / l);
            let kd = d * law.stiffness;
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
        self.llt.solve_in_place(rhs.as_mut());
        for (k, &p) in self.free.iter().enumerate() {
            x[p as usize] = [rhs[(k, 0)] as f32, rhs[(k, 1)] as f32, rhs[(k, 2)] as f32, 0.0];
        }
    }
}

fn converge(c: &mut Criterion) {
    let mut group = c.benchmark_group("converge");
    group.sample_size(10);
    for points in sizes().into_iter().filter(|&p| p <= 100_000) {
        let sh = bench_sheet(points);
        let forces = load(&sh);
        let make = || {
            let mut s = Solver::new(
                sh.net.clone(),
                SolverConfig {
                    backend: Backend::Parallel,
                    tolerance: TARGET_RESIDUAL,
                    ..SolverConfig::default()
                },
            )
            .with_thread_pool(pool(2));
            for &(p, f) in &forces {
                s.set_external_force(p, f).expect("finite force");
            }
            s
        };
        let probe = make().solve().expect("solve");
        eprintln!(
            "tension {}: {} sweeps to residual {:.2e} (converged: {})",
            label(points),
            probe.sweeps,
            probe.residual,
            probe.converged
        );
        group.bench_function(BenchmarkId::new("tension-parallel-2t", label(points)), |b| {
            b.iter_batched(
                make,
                |mut s| black_box(s.solve().expect("solve")),
                BatchSize::LargeInput,
            )
        });

        let t0 = std::time::Instant::now();
        let liu = Liu2013::new(&sh.net);
        eprintln!(
            "liu2013 {}: factorisation {:.3} s",
            label(points),
            t0.elapsed().as_secs_f64()
        );
        let liu_run = |checker: &mut Solver| {
            let mut x = checker.positions().to_vec();
            let mut iters = 0;
            loop {
                liu.iterate(&sh.net, &forces, &mut x);
                iters += 1;
                let p: Vec<Vec3> = x.iter().map(|q| Vec3::from_slice(q)).collect();
                checker.set_positions(&p).expect("finite");
                if checker.residual() <= TARGET_RESIDUAL || iters >= 2000 {
                    return iters;
                }
            }
        };
        let mut checker = make();
        let iters = liu_run(&mut checker);
        eprintln!(
            "liu2013 {}: {} local/global iterations to residual {:.2e}",
            label(points),
            iters,
            checker.residual()
        );
        group.bench_function(BenchmarkId::new("liu2013-faer-prefactored", label(points)), |b| {
            b.iter_batched(make, |mut s| black_box(liu_run(&mut s)), BatchSize::LargeInput)
        });
    }
    group.finish();
}

criterion_group!(benches, sweeps, converge);
criterion_main!(benches);
