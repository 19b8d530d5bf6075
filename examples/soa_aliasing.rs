//! The 4K-aliasing trap of the struct-of-arrays layout (`s2l2::batch` module docs):
//! `cargo run --release --example soa_aliasing`.
//!
//! Times `wigner_d2_quaternion_soa` (`f32`, N = 4096 items, 50 output slices) with its
//! outputs cut from one buffer at a stride of N floats (16 KiB: every output slice starts a
//! multiple of 4 KiB after the others) and at N + 16 floats (one cache line of padding),
//! the two alternating three times; median ns per item over 200 calls each. The outputs are
//! checked equal.

use s2l2::batch::Batch;
use std::time::Instant;

const N: usize = 4096;

/// Median ns per item of the call with outputs at `stride` floats, and the outputs.
fn time(bt: &Batch<f32>, q: &[Vec<f32>; 4], stride: usize) -> (f64, Vec<f32>) {
    let mut buf = vec![0.0f32; 50 * stride];
    let mut ts: Vec<f64> = (0..200)
        .map(|_| {
            let mut slices = buf.chunks_mut(stride).map(|c| &mut c[..N]);
            let out: [&mut [f32]; 50] = core::array::from_fn(|_| slices.next().unwrap());
            let t = Instant::now();
            bt.wigner_d2_quaternion_soa(q.each_ref().map(|v| &v[..]), out)
                .expect("equal lengths");
            t.elapsed().as_secs_f64()
        })
        .collect();
    ts.sort_by(f64::total_cmp);
    let flat = buf.chunks(stride).flat_map(|c| c[..N].to_vec()).collect();
    (ts[ts.len() / 2] * 1e9 / N as f64, flat)
}

fn main() {
    // Unit quaternions, scalar first, spread over the sphere of rotations.
    let q: [Vec<f32>; 4] = {
        let items: Vec<[f32; 4]> = (0..N)
            .map(|i| {
                let t = i as f32 * 0.618_034;
                let v = [t.cos(), (1.3 * t).sin(), (0.7 * t).cos(), (2.1 * t).sin()];
                let n = v.iter().map(|x| x * x).sum::<f32>().sqrt();
                v.map(|x| x / n)
            })
            .collect();
        core::array::from_fn(|k| items.iter().map(|v| v[k]).collect())
    };
    let bt = Batch::<f32>::new();
    println!(
        "wigner_d2_quaternion_soa, f32, N = {N}, level {:?}",
        bt.level()
    );
    for _ in 0..3 {
        let (aliased, a) = time(&bt, &q, N);
        let (padded, b) = time(&bt, &q, N + 16);
        assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
        println!(
            "stride N: {aliased:.2} ns/item; stride N + 16: {padded:.2} ns/item; ratio {:.2}",
            aliased / padded
        );
    }
}
