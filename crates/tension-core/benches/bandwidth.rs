//! The machine's memory bandwidth, to read the solver tables against: a STREAM-style triad
//! `a[i] = b[i] + s * c[i]` over three arrays of `f32` too large for the caches (64 MiB each), on one
//! thread and on rayon's pool. Criterion's throughput counts the 12 bytes each element moves (two
//! reads and a write; the write-allocate read that most CPUs add is not counted, as in STREAM).
//!
//! Run: `cargo bench -p tension-core --bench bandwidth`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rayon::prelude::*;
use std::hint::black_box;

/// Elements per array: 64 MiB of `f32`, twice this machine's 32 MiB L3.
const LEN: usize = 16 << 20;
/// Elements per rayon task.
const CHUNK: usize = 1 << 16;

fn triad(c: &mut Criterion) {
    let b: Vec<f32> = (0..LEN).map(|i| (i % 1000) as f32).collect();
    let cc: Vec<f32> = (0..LEN).map(|i| (i % 777) as f32).collect();
    let mut a = vec![0.0f32; LEN];
    let s = black_box(1.5f32);
    let mut group = c.benchmark_group("triad");
    group.throughput(Throughput::Bytes((LEN * 12) as u64));
    group.sample_size(20);
    group.bench_function("1 thread", |bench| {
        bench.iter(|| {
            for ((x, y), z) in a.iter_mut().zip(&b).zip(&cc) {
                *x = y + s * z;
            }
            black_box(&a);
        })
    });
    group.bench_function(format!("{} threads", rayon::current_num_threads()), |bench| {
        bench.iter(|| {
            a.par_chunks_mut(CHUNK)
                .zip(b.par_chunks(CHUNK))
                .zip(cc.par_chunks(CHUNK))
                .for_each(|((x, y), z)| {
                    for ((x, y), z) in x.iter_mut().zip(y).zip(z) {
                        *x = y + s * z;
                    }
                });
            black_box(&a);
        })
    });
    group.finish();
}

criterion_group!(benches, triad);
criterion_main!(benches);
