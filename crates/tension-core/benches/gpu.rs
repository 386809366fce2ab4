//! GPU against CPU: sweeps per second and time to converge on synthetic sheets of 10k, 100k and 1M
//! points. Prints the adapter it runs on, so the same command serves lavapipe and a real GPU:
//!
//! ```text
//! cargo bench -p tension-core --bench gpu                        # all sizes
//! TENSION_BENCH_SIZES=10000,100000 cargo bench -p tension-core --bench gpu
//! TENSION_BENCH_CONVERGE_SIZES=10000 ...                         # sizes for time-to-converge
//! ```
//!
//! `sweeps/*` runs 64 sweeps that never converge (tolerance 0), so its throughput is sweeps per
//! second, including the GPU's reduction readbacks (every 8 sweeps) and the final read of positions.
//! `converge/*` solves an in-plane pull on a patch from rest to the default tolerance.

use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::Vec3;
use tension_core::synthetic::{Sheet, SheetSpec, sheet};
use tension_core::{Backend, GpuSolver, Solver, SolverConfig};

fn sizes(var: &str, default: &[usize]) -> Vec<usize> {
    std::env::var(var)
        .ok()
        .map(|s| s.split(',').filter_map(|t| t.trim().parse().ok()).collect())
        .unwrap_or_else(|| default.to_vec())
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

/// An in-plane pull on a 3x3 patch at the centre (the load of the CPU benchmark).
fn load(s: &mut Solver, sh: &Sheet) {
    let (cx, cy) = (sh.nx / 2, sh.ny / 2);
    for dy in 0..3 {
        for dx in 0..3 {
            s.set_external_force(sh.skin(cx + dx - 1, cy + dy - 1), Vec3::new(0.02, 0.01, 0.0))
                .unwrap();
        }
    }
}

fn gpu() -> Option<GpuSolver> {
    match GpuSolver::new() {
        Ok(g) => {
            println!("GPU adapter: {}", g.adapter_name());
            Some(g)
        }
        Err(e) => {
            println!("no GPU adapter ({e}): GPU benchmarks skipped");
            None
        }
    }
}

fn backends(gpu: &Option<GpuSolver>) -> Vec<(&'static str, Backend)> {
    let mut b = vec![("cpu-parallel", Backend::Parallel)];
    if gpu.is_some() {
        b.push(("gpu", Backend::Gpu));
    }
    b
}

fn make(sh: &Sheet, config: SolverConfig, gpu: &Option<GpuSolver>) -> Solver {
    let s = Solver::new(sh.net.clone(), config);
    match (config.backend, gpu) {
        (Backend::Gpu, Some(g)) => s.with_gpu(g.clone()),
        _ => s,
    }
}

const SWEEPS: u32 = 64;

fn sweeps(c: &mut Criterion) {
    let gpu = gpu();
    let mut group = c.benchmark_group("sweeps");
    group.sample_size(10).warm_up_time(Duration::from_millis(500));
    for points in sizes("TENSION_BENCH_SIZES", &[10_000, 100_000, 1_000_000]) {
        let sh = bench_sheet(points);
        group.throughput(Throughput::Elements(SWEEPS as u64));
        for (name, backend) in backends(&gpu) {
            let config = SolverConfig {
                tolerance: 0.0,
                backend,
                ..SolverConfig::default()
            };
            let mut s = make(&sh, config, &gpu);
            load(&mut s, &sh);
            s.solve_for(1).unwrap(); // uploads the net once
            group.bench_with_input(BenchmarkId::new(name, label(points)), &points, |b, _| {
                b.iter(|| s.solve_for(SWEEPS).unwrap())
            });
        }
    }
    group.finish();
}

fn converge(c: &mut Criterion) {
    let gpu = gpu();
    let mut group = c.benchmark_group("converge");
    group.sample_size(10).warm_up_time(Duration::from_millis(100));
    for points in sizes("TENSION_BENCH_CONVERGE_SIZES", &[10_000, 100_000, 1_000_000]) {
        let sh = bench_sheet(points);
        let rest: Vec<Vec3> = sh.net.rest_positions().to_vec();
        for (name, backend) in backends(&gpu) {
            let config = SolverConfig {
                backend,
                ..SolverConfig::default()
            };
            let mut s = make(&sh, config, &gpu);
            load(&mut s, &sh);
            let report = s.solve().unwrap();
            println!("converge/{name}/{}: {report:?}", label(points));
            group.bench_with_input(BenchmarkId::new(name, label(points)), &points, |b, _| {
                b.iter_custom(|iters| {
                    let mut total = Duration::ZERO;
                    for _ in 0..iters {
                        s.set_positions(&rest).unwrap();
                        let t = Instant::now();
                        s.solve().unwrap();
                        total += t.elapsed();
                    }
                    total
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, sweeps, converge);
criterion_main!(benches);
