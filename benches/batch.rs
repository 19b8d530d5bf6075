//! criterion benches of the batch kernels (`s2l2::batch`), for developers: every
//! kernel and form in f32 and f64, struct of arrays and array of structs, at
//! N = 4096, plus the streaming floor of the same shape. `s2l2 bench` measures the
//! same calls against the floor in one run (and their errors); `cargo bench
//! --bench batch -- encode` runs a subset.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use s2l2::batch::Batch;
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

fn aos<T: Copy, const K: usize>(soa: &[Vec<T>]) -> Vec<[T; K]> {
    (0..soa.first().map_or(0, Vec::len))
        .map(|i| core::array::from_fn(|c| soa[c][i]))
        .collect()
}

macro_rules! bench_two {
    ($c:expr, $t:ident, $name:literal, $na:literal, $nb:literal, $no:literal, $soa:ident, $aos:ident $(, $field:expr)?) => {{
        let bt = Batch::<$t>::new();
        let a = inputs::<$t>(N, $na, 1);
        let b = inputs::<$t>(N, $nb, 2);
        let mut o: Vec<Vec<$t>> = (0..$no).map(|_| vec![0.0; N]).collect();
        let (aa, ba) = (aos::<$t, $na>(&a), aos::<$t, $nb>(&b));
        let mut oa = vec![[0.0 as $t; $no]; N];
        let mut g = $c.benchmark_group(concat!($name, "/", stringify!($t)));
        g.throughput(Throughput::Elements(N as u64));
        g.bench_function(BenchmarkId::new("soa", N), |bn| {
            bn.iter(|| {
                let ar: [&[$t]; $na] = core::array::from_fn(|c| a[c].as_slice());
                let br: [&[$t]; $nb] = core::array::from_fn(|c| b[c].as_slice());
                let mut it = o.iter_mut();
                let or: [&mut [$t]; $no] = core::array::from_fn(|_| it.next().unwrap().as_mut_slice());
                bt.$soa($($field,)? black_box(ar), br, or).unwrap();
            })
        });
        g.bench_function(BenchmarkId::new("aos", N), |bn| {
            bn.iter(|| bt.$aos($($field,)? black_box(&aa), &ba, &mut oa).unwrap())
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

macro_rules! bench_one {
    ($c:expr, $t:ident, $name:literal, $na:literal, $no:literal, $soa:ident, $aos:ident, $out:ty $(, $field:expr)?) => {{
        let bt = Batch::<$t>::new();
        let a = inputs::<$t>(N, $na, 3);
        let mut o: Vec<Vec<$t>> = (0..$no).map(|_| vec![0.0; N]).collect();
        let aa = aos::<$t, $na>(&a);
        let mut oa: Vec<$out> = vec![Default::default(); N];
        let mut g = $c.benchmark_group(concat!($name, "/", stringify!($t)));
        g.throughput(Throughput::Elements(N as u64));
        g.bench_function(BenchmarkId::new("soa", N), |bn| {
            bn.iter(|| {
                let ar: [&[$t]; $na] = core::array::from_fn(|c| a[c].as_slice());
                let mut it = o.iter_mut();
                let or: [&mut [$t]; $no] = core::array::from_fn(|_| it.next().unwrap().as_mut_slice());
                bt.$soa($($field,)? black_box(ar), or).unwrap();
            })
        });
        g.bench_function(BenchmarkId::new("aos", N), |bn| {
            bn.iter(|| bt.$aos($($field,)? black_box(&aa), &mut oa).unwrap())
        });
        g.finish();
    }};
}

macro_rules! precision {
    ($c:expr, $t:ident) => {{
        bench_two!(
            $c,
            $t,
            "encode_quaternion",
            4,
            4,
            12,
            encode_quaternion_soa,
            encode_quaternion
        );
        bench_two!(
            $c,
            $t,
            "encode_theta_phi",
            2,
            4,
            12,
            encode_theta_phi_soa,
            encode_theta_phi
        );
        bench_two!(
            $c,
            $t,
            "encode_euler",
            3,
            4,
            12,
            encode_euler_soa,
            encode_euler
        );
        bench_two!(
            $c,
            $t,
            "encode_matrix",
            9,
            4,
            12,
            encode_matrix_soa,
            encode_matrix
        );
        bench_two!(
            $c,
            $t,
            "encode_upper",
            3,
            4,
            12,
            encode_upper_soa,
            encode_upper
        );
        bench_two!(
            $c,
            $t,
            "encode_geodesic_lower",
            3,
            4,
            12,
            encode_geodesic_lower_soa,
            encode_geodesic_lower
        );
        bench_two!(
            $c,
            $t,
            "encode_duff_lower",
            3,
            4,
            12,
            encode_duff_lower_soa,
            encode_duff_lower
        );
        bench_two!(
            $c,
            $t,
            "encode_direction_duff",
            3,
            4,
            12,
            encode_direction_soa,
            encode_direction,
            FrameField::Duff
        );
        bench_two!(
            $c,
            $t,
            "decode_quaternion",
            4,
            12,
            4,
            decode_quaternion_soa,
            decode_quaternion
        );
        bench_two!(
            $c,
            $t,
            "decode_theta_phi",
            2,
            12,
            4,
            decode_theta_phi_soa,
            decode_theta_phi
        );
        bench_two!(
            $c,
            $t,
            "decode_euler",
            3,
            12,
            4,
            decode_euler_soa,
            decode_euler
        );
        bench_two!(
            $c,
            $t,
            "decode_matrix",
            9,
            12,
            4,
            decode_matrix_soa,
            decode_matrix
        );
        bench_two!(
            $c,
            $t,
            "decode_upper",
            3,
            12,
            4,
            decode_upper_soa,
            decode_upper
        );
        bench_two!(
            $c,
            $t,
            "decode_geodesic_lower",
            3,
            12,
            4,
            decode_geodesic_lower_soa,
            decode_geodesic_lower
        );
        bench_two!(
            $c,
            $t,
            "decode_duff_lower",
            3,
            12,
            4,
            decode_duff_lower_soa,
            decode_duff_lower
        );
        bench_two!(
            $c,
            $t,
            "decode_direction_duff",
            3,
            12,
            4,
            decode_direction_soa,
            decode_direction,
            FrameField::Duff
        );
        bench_one!(
            $c,
            $t,
            "sh2_quaternion",
            4,
            10,
            sh2_quaternion_soa,
            sh2_quaternion,
            [[$t; 2]; 5]
        );
        bench_one!(
            $c,
            $t,
            "sh2_theta_phi",
            2,
            10,
            sh2_theta_phi_soa,
            sh2_theta_phi,
            [[$t; 2]; 5]
        );
        bench_one!(
            $c,
            $t,
            "sh2_euler",
            3,
            10,
            sh2_euler_soa,
            sh2_euler,
            [[$t; 2]; 5]
        );
        bench_one!(
            $c,
            $t,
            "sh2_matrix",
            9,
            10,
            sh2_matrix_soa,
            sh2_matrix,
            [[$t; 2]; 5]
        );
        bench_one!(
            $c,
            $t,
            "wigner_d2_quaternion",
            4,
            50,
            wigner_d2_quaternion_soa,
            wigner_d2_quaternion,
            [[[$t; 2]; 5]; 5]
        );
        bench_one!(
            $c,
            $t,
            "wigner_d2_euler",
            3,
            50,
            wigner_d2_euler_soa,
            wigner_d2_euler,
            [[[$t; 2]; 5]; 5]
        );
        bench_one!(
            $c,
            $t,
            "wigner_d2_matrix",
            9,
            50,
            wigner_d2_matrix_soa,
            wigner_d2_matrix,
            [[[$t; 2]; 5]; 5]
        );
        bench_one!(
            $c,
            $t,
            "frame_field_duff",
            3,
            9,
            frame_field_soa,
            frame_field,
            [[$t; 3]; 3],
            FrameField::Duff
        );
        bench_one!(
            $c,
            $t,
            "frame_field_geodesic",
            3,
            9,
            frame_field_soa,
            frame_field,
            [[$t; 3]; 3],
            FrameField::Geodesic
        );
    }};
}

fn batch(c: &mut Criterion) {
    precision!(c, f32);
    precision!(c, f64);
}

criterion_group!(benches, batch);
criterion_main!(benches);
