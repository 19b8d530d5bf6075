//! criterion benches of the batch kernels (`s2l2::batch`), for developers: every
//! entry of the kernel table (`s2l2::table::Entry::ALL`) in f32 and f64, struct of
//! arrays and array of structs, at N = 4096, plus the streaming floor of the same
//! shape, and two frame fields. `s2l2 bench` measures the
//! same calls against the floor in one run (and their errors); `cargo bench
//! --bench batch -- encode` runs a subset.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use s2l2::batch::Batch;
use s2l2::table::Entry;
use s2l2::FrameField;
use std::hint::black_box;

const N: usize = 4096;

/// Unit-ish inputs: every component in [−1, 1] (quaternions are normalized by the
/// kernels; directions are normalized here).
fn inputs<T: s2l2::Real>(n: usize, k: usize, seed: u64) -> Vec<Vec<T>> {
    let mut x = seed;
    let mut next = move || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((x >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let rows: Vec<Vec<f64>> = (0..n)
        .map(|_| {
            let mut v: Vec<f64> = (0..k).map(|_| next()).collect();
            if k == 3 {
                let m = v.iter().map(|c| c * c).sum::<f64>().sqrt().max(1e-3);
                v.iter_mut().for_each(|c| *c /= m);
            }
            v
        })
        .collect();
    (0..k)
        .map(|c| rows.iter().map(|r| T::from_f64(r[c])).collect())
        .collect()
}

/// Item-major copies of component-major inputs (the array-of-structs layout, flat).
fn interleave<T: Copy>(soa: &[Vec<T>]) -> Vec<T> {
    (0..soa.first().map_or(0, Vec::len))
        .flat_map(|i| soa.iter().map(move |c| c[i]))
        .collect()
}

/// One kernel-table entry in both layouts (`Batch::soa`, `Batch::aos`, which call
/// the entry's named methods), and the streaming floor of its shape.
macro_rules! bench_entry {
    ($c:expr, $t:ident, $entry:expr) => {{
        let entry: Entry = $entry;
        let (na, nb, no) = (entry.frame_len(), entry.second_len(), entry.output_len());
        let bt = Batch::<$t>::new();
        let a = inputs::<$t>(N, na, 1);
        let b = inputs::<$t>(N, nb, 2);
        let mut o: Vec<Vec<$t>> = (0..no).map(|_| vec![0.0; N]).collect();
        let (af, bf) = (interleave(&a), interleave(&b));
        let mut of = vec![0.0 as $t; N * no];
        let mut g = $c.benchmark_group(format!("{entry}/{}", stringify!($t)));
        g.throughput(Throughput::Elements(N as u64));
        g.bench_function(BenchmarkId::new("soa", N), |bn| {
            bn.iter(|| {
                let ar: Vec<&[$t]> = a.iter().map(Vec::as_slice).collect();
                let br: Vec<&[$t]> = b.iter().map(Vec::as_slice).collect();
                let mut or: Vec<&mut [$t]> = o.iter_mut().map(Vec::as_mut_slice).collect();
                bt.soa(entry, black_box(&ar), &br, &mut or).unwrap();
            })
        });
        g.bench_function(BenchmarkId::new("aos", N), |bn| {
            bn.iter(|| bt.aos(entry, black_box(&af), &bf, &mut of).unwrap())
        });
        g.bench_function(BenchmarkId::new("floor", N), |bn| {
            bn.iter(|| {
                let ar: Vec<&[$t]> = a.iter().map(Vec::as_slice).collect();
                let br: Vec<&[$t]> = b.iter().map(Vec::as_slice).collect();
                let mut or: Vec<&mut [$t]> = o.iter_mut().map(Vec::as_mut_slice).collect();
                bt.stream_floor(black_box(&ar), &br, &mut or).unwrap();
            })
        });
        g.finish();
    }};
}

/// A frame field's frames (the typed API's `frame_field`, not a table entry).
macro_rules! bench_field {
    ($c:expr, $t:ident, $field:expr) => {{
        let field: FrameField = $field;
        let bt = Batch::<$t>::new();
        let a = inputs::<$t>(N, 3, 3);
        let mut o: Vec<Vec<$t>> = (0..9).map(|_| vec![0.0; N]).collect();
        let aa: Vec<[$t; 3]> = interleave(&a).as_chunks::<3>().0.to_vec();
        let mut oa = vec![[[0.0 as $t; 3]; 3]; N];
        let mut g = $c.benchmark_group(format!(
            "frame_field_{}/{}",
            format!("{field:?}").to_lowercase(),
            stringify!($t)
        ));
        g.throughput(Throughput::Elements(N as u64));
        g.bench_function(BenchmarkId::new("soa", N), |bn| {
            bn.iter(|| {
                let ar: [&[$t]; 3] = core::array::from_fn(|c| a[c].as_slice());
                let mut it = o.iter_mut();
                let or: [&mut [$t]; 9] =
                    core::array::from_fn(|_| it.next().unwrap().as_mut_slice());
                bt.frame_field_soa(field, black_box(ar), or).unwrap();
            })
        });
        g.bench_function(BenchmarkId::new("aos", N), |bn| {
            bn.iter(|| bt.frame_field(field, black_box(&aa), &mut oa).unwrap())
        });
        g.finish();
    }};
}

macro_rules! precision {
    ($c:expr, $t:ident) => {{
        for &entry in Entry::ALL {
            bench_entry!($c, $t, entry);
        }
        bench_field!($c, $t, FrameField::Duff);
        bench_field!($c, $t, FrameField::Geodesic);
    }};
}

fn batch(c: &mut Criterion) {
    precision!(c, f32);
    precision!(c, f64);
}

criterion_group!(benches, batch);
criterion_main!(benches);
