//! The batch kernels (`s2l2::batch`) against the scalar kernels, item by item and
//! bit for bit, at every dispatch level this CPU has, in both layouts, at lengths
//! 0, 1, 7, 4097 (and split across rayon's pool when the feature is on), on random and hard
//! inputs: poles, ±0, NaN, ±∞, subnormals, non-normalized and zero quaternions,
//! huge angles. NaN outputs must be NaN in both (payloads are not compared).

mod common;

use common::Rng;
use glam::{DQuat, DVec3, Quat, Vec3};
use s2l2::batch::{Batch, BatchError, Level};
use s2l2::table::Entry;
use s2l2::{raw, representation as rep, FrameField};

/// Lengths; with rayon also one above 2 × `PAR_CHUNK`, so that calls are split. 64 is
/// two array-of-structs blocks, the second with no item after it (where the block
/// transposes that read or write past an item may not run).
fn lengths() -> Vec<usize> {
    #[cfg_attr(not(feature = "rayon"), allow(unused_mut))]
    let mut v = vec![0, 1, 7, 64, 4097];
    #[cfg(feature = "rayon")]
    v.push(2 * s2l2::batch::PAR_CHUNK + 3);
    v
}

/// Hard values mixed into every input component.
const HARD: [f64; 12] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e-310,
    1e15,
    -3.0,
    1e-20,
    std::f64::consts::PI,
];

/// `n` items of `k` components: random in [−1, 1], every 5th item a unit
/// direction at a pole or on the equator, every 7th with one hard component.
fn items(n: usize, k: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng(seed);
    (0..n)
        .map(|i| {
            let mut v: Vec<f64> = (0..k).map(|_| rng.next()).collect();
            if i % 5 == 1 && k >= 3 {
                let poles = [
                    [0.0, 0.0, 1.0],
                    [0.0, 0.0, -1.0],
                    [1.0, 0.0, 0.0],
                    [0.0, -1.0, -0.0],
                    [-0.0, 0.0, -1.0],
                ];
                v[..3].copy_from_slice(&poles[(i / 5) % poles.len()]);
            }
            if i % 7 == 3 {
                v[(i / 7) % k] = HARD[(i / 7) % HARD.len()];
            }
            if i % 11 == 4 && k == 4 {
                // A non-normalized quaternion, or zero.
                let s = [0.0, 1e-3, 7.0, 1e20][(i / 11) % 4];
                v.iter_mut().for_each(|x| *x *= s);
            }
            v
        })
        .collect()
}

fn same<T: Copy + Into<f64>>(a: T, b: T) -> bool {
    let (a, b): (f64, f64) = (a.into(), b.into());
    (a.is_nan() && b.is_nan()) || a.to_bits() == b.to_bits()
}

fn handles<T>() -> Vec<Batch<T>> {
    #[cfg_attr(not(feature = "rayon"), allow(unused_mut))]
    let mut v: Vec<Batch<T>> = Level::ALL
        .into_iter()
        .filter(|l| l.is_supported())
        .map(|l| Batch::with_level(l).unwrap())
        .collect();
    #[cfg(feature = "rayon")]
    {
        let par: Vec<Batch<T>> = v.iter().map(|b| b.parallel(true)).collect();
        v.extend(par);
    }
    v
}

/// Compares one kernel: `scalar(a, b) -> out` per item against the SoA call and the
/// AoS call on flat buffers, for every handle and length.
macro_rules! check_kernel {
    ($t:ident, $name:expr, $na:literal, $nb:literal, $no:literal, $scalar:expr, $soa:expr, $aos:expr) => {
        check_kernel!(@items items, $t, $name, $na, $nb, $no, $scalar, $soa, $aos)
    };
    (@items $items:expr, $t:ident, $name:expr, $na:literal, $nb:literal, $no:literal, $scalar:expr, $soa:expr, $aos:expr) => {{
        let scalar = $scalar;
        for bt in handles::<$t>() {
            for n in lengths() {
                let a: Vec<Vec<$t>> = $items(n, $na, 1 + n as u64)
                    .into_iter()
                    .map(|v| v.into_iter().map(|x| x as $t).collect())
                    .collect();
                let b: Vec<Vec<$t>> = items(n, $nb.max(1), 2 + n as u64)
                    .into_iter()
                    .map(|v| v.into_iter().take($nb).map(|x| x as $t).collect())
                    .collect();
                let want: Vec<[$t; $no]> = (0..n)
                    .map(|i| scalar(a[i].clone().try_into().unwrap(), b[i].clone().try_into().unwrap()))
                    .collect();
                // SoA.
                let ac: Vec<Vec<$t>> = (0..$na).map(|c| a.iter().map(|v| v[c]).collect()).collect();
                let bc: Vec<Vec<$t>> = (0..$nb).map(|c| b.iter().map(|v| v[c]).collect()).collect();
                let mut oc: Vec<Vec<$t>> = (0..$no).map(|_| vec![0.0; n]).collect();
                {
                    let ar: [&[$t]; $na] = core::array::from_fn(|c| ac[c].as_slice());
                    let br: [&[$t]; $nb] = core::array::from_fn(|c| bc[c].as_slice());
                    let mut it = oc.iter_mut();
                    let or: [&mut [$t]; $no] = core::array::from_fn(|_| it.next().unwrap().as_mut_slice());
                    $soa(&bt, ar, br, or).unwrap();
                }
                // AoS.
                let af: Vec<[$t; $na]> = a.iter().map(|v| v.clone().try_into().unwrap()).collect();
                let bf: Vec<[$t; $nb]> = b.iter().map(|v| v.clone().try_into().unwrap()).collect();
                let mut of: Vec<[$t; $no]> = vec![[0.0; $no]; n];
                $aos(&bt, &af, &bf, &mut of).unwrap();
                for i in 0..n {
                    for c in 0..$no {
                        assert!(
                            same(oc[c][i], want[i][c]) && same(of[i][c], want[i][c]),
                            "{} {} at {:?}, n = {n}, item {i}, component {c}: soa {:e}, aos {:e}, scalar {:e} (input {:?} {:?})",
                            $name, stringify!($t), bt.level(), oc[c][i], of[i][c], want[i][c], a[i], b[i]
                        );
                    }
                }
            }
        }
    }};
}

/// Every entry of the kernel table through `Batch::soa` and `Batch::aos` (which
/// call the entry's named methods) against `Entry::eval` (the raw kernel), on the
/// items of `items`.
macro_rules! check_table {
    ($t:ident, $items:expr, $entries:expr) => {{
        for &entry in $entries {
            let (na, nb, no) = (entry.frame_len(), entry.second_len(), entry.output_len());
            for bt in handles::<$t>() {
                for n in lengths() {
                    let a: Vec<Vec<$t>> = $items(n, na, 1 + n as u64)
                        .into_iter()
                        .map(|v| v.into_iter().map(|x| x as $t).collect())
                        .collect();
                    let b: Vec<Vec<$t>> = items(n, nb.max(1), 2 + n as u64)
                        .into_iter()
                        .map(|v| v.into_iter().take(nb).map(|x| x as $t).collect())
                        .collect();
                    let want: Vec<Vec<$t>> = (0..n)
                        .map(|i| {
                            let mut o = vec![0.0; no];
                            entry.eval(&a[i], &b[i], &mut o).unwrap();
                            o
                        })
                        .collect();
                    // SoA.
                    let ac: Vec<Vec<$t>> = (0..na).map(|c| a.iter().map(|v| v[c]).collect()).collect();
                    let bc: Vec<Vec<$t>> = (0..nb).map(|c| b.iter().map(|v| v[c]).collect()).collect();
                    let mut oc: Vec<Vec<$t>> = (0..no).map(|_| vec![0.0; n]).collect();
                    {
                        let ar: Vec<&[$t]> = ac.iter().map(Vec::as_slice).collect();
                        let br: Vec<&[$t]> = bc.iter().map(Vec::as_slice).collect();
                        let mut or: Vec<&mut [$t]> = oc.iter_mut().map(Vec::as_mut_slice).collect();
                        bt.soa(entry, &ar, &br, &mut or).unwrap();
                    }
                    // AoS.
                    let af: Vec<$t> = a.concat();
                    let bf: Vec<$t> = b.concat();
                    let mut of: Vec<$t> = vec![0.0; n * no];
                    bt.aos(entry, &af, &bf, &mut of).unwrap();
                    for i in 0..n {
                        for c in 0..no {
                            assert!(
                                same(oc[c][i], want[i][c]) && same(of[i * no + c], want[i][c]),
                                "{entry} {} at {:?}, n = {n}, item {i}, component {c}: soa {:e}, aos {:e}, scalar {:e} (input {:?} {:?})",
                                stringify!($t), bt.level(), oc[c][i], of[i * no + c], want[i][c], a[i], b[i]
                            );
                        }
                    }
                }
            }
        }
    }};
}

macro_rules! all_kernels {
    ($t:ident, $v:ty) => {{
        // Every raw kernel of the table.
        check_table!($t, items, Entry::ALL);
        // The typed API's frame fields and direction-plus-field forms.
        for field in [
            FrameField::ThetaPhi,
            FrameField::PhiTheta,
            FrameField::Geodesic,
            FrameField::Duff,
            FrameField::Perspective {
                up: [0.3, -1.0, 2.0],
            },
            FrameField::CubeMap,
        ] {
            check_kernel!(
                $t,
                format!("frame_field {field:?}"),
                3,
                0,
                9,
                |w: [$t; 3], _: [$t; 0]| {
                    let c = field.columns(w);
                    let f: [$t; 9] = c.as_flattened().try_into().unwrap();
                    f
                },
                |bt: &Batch<$t>, a, _b: [&[$t]; 0], o| bt.frame_field_soa(field, a, o),
                |bt: &Batch<$t>, a: &[[$t; 3]], _b: &[[$t; 0]], o: &mut [[$t; 9]]| bt.frame_field(
                    field,
                    a,
                    o.as_flattened_mut()
                        .as_chunks_mut::<3>()
                        .0
                        .as_chunks_mut::<3>()
                        .0
                )
            );
            check_kernel!(
                $t,
                format!("frame_field_x {field:?}"),
                3,
                0,
                3,
                |w: [$t; 3], _: [$t; 0]| field.columns(w)[0],
                |bt: &Batch<$t>, a, _b: [&[$t]; 0], o| bt.frame_field_x_soa(field, a, o),
                |bt: &Batch<$t>, a: &[[$t; 3]], _b: &[[$t; 0]], o: &mut [[$t; 3]]| bt
                    .frame_field_x(field, a, o)
            );
            check_kernel!(
                $t,
                format!("encode_direction {field:?}"),
                3,
                4,
                12,
                |w: [$t; 3], s| rep::encode_direction(<$v>::from_array(w), field, s),
                |bt: &Batch<$t>, a, b, o| bt.encode_direction_soa(field, a, b, o),
                |bt: &Batch<$t>, a: &[[$t; 3]], b: &[[$t; 4]], o: &mut [[$t; 12]]| bt
                    .encode_direction(field, a, b, o)
            );
            check_kernel!(
                $t,
                format!("decode_direction {field:?}"),
                3,
                12,
                4,
                |w: [$t; 3], r| rep::decode_direction(<$v>::from_array(w), field, r),
                |bt: &Batch<$t>, a, b, o| bt.decode_direction_soa(field, a, b, o),
                |bt: &Batch<$t>, a: &[[$t; 3]], b: &[[$t; 12]], o: &mut [[$t; 4]]| bt
                    .decode_direction(field, a, b, o)
            );
        }
    }};
}

#[test]
fn every_kernel_matches_the_scalar_kernel_f32() {
    all_kernels!(f32, Vec3);
}

#[test]
fn every_kernel_matches_the_scalar_kernel_f64() {
    all_kernels!(f64, DVec3);
}

/// Angles where the batch loops' sin_cos polynomial does not apply or is at its
/// edge: ±0, subnormals, `SIN_COS_POLY_LIMIT` and its neighbours in f64 and f32
/// (±1 ulp, ±0.125), huge, ±∞, NaN, multiples of π/2.
fn hard_angles() -> Vec<f64> {
    let l = s2l2::math::SIN_COS_POLY_LIMIT;
    let up = f64::from_bits(l.to_bits() + 1);
    let down = f64::from_bits(l.to_bits() - 1);
    vec![
        0.0,
        -0.0,
        5e-324,
        -1e-310,
        1e-40,
        l,
        -l,
        up,
        -up,
        down,
        l + 0.125,
        -(l + 0.125),
        l - 0.0625,
        1e6,
        -1e15,
        1e300,
        1e39,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        std::f64::consts::FRAC_PI_2,
        -std::f64::consts::PI,
        1e5 * std::f64::consts::FRAC_PI_2,
    ]
}

/// `n` items of `k` angles: random in [−4, 4], every 3rd item with one hard angle,
/// every 17th with all of them hard.
fn angle_items(n: usize, k: usize, seed: u64) -> Vec<Vec<f64>> {
    let hard = hard_angles();
    let mut rng = Rng(seed);
    (0..n)
        .map(|i| {
            let mut v: Vec<f64> = (0..k).map(|_| 4.0 * rng.next()).collect();
            if i % 3 == 1 {
                v[(i / 3) % k] = hard[(i / 3 / k) % hard.len()];
            }
            if i % 17 == 5 {
                v.iter_mut()
                    .enumerate()
                    .for_each(|(c, x)| *x = hard[(i / 17 + 5 * c) % hard.len()]);
            }
            v
        })
        .collect()
}

macro_rules! angle_kernels {
    ($t:ident) => {{
        let angles: Vec<Entry> = Entry::ALL
            .iter()
            .copied()
            .filter(|e| e.has_angles())
            .collect();
        assert_eq!(
            angles.len(),
            7,
            "θφ and Euler forms of sh2, D², encode, decode"
        );
        check_table!($t, angle_items, &angles);
    }};
}

/// The angle forms (whose batch loops use the sin_cos polynomial and recompute
/// items with an angle outside its range by the scalar kernel) on hard angles.
#[test]
fn hard_angles_match_the_scalar_kernels_f32() {
    angle_kernels!(f32);
}

/// See [`hard_angles_match_the_scalar_kernels_f32`].
#[test]
fn hard_angles_match_the_scalar_kernels_f64() {
    angle_kernels!(f64);
}

#[test]
fn glam_items_read_as_arrays() {
    let mut rng = Rng(9);
    let n = 37;
    let q: Vec<Quat> = (0..n)
        .map(|_| {
            Quat::from_xyzw(
                rng.next() as f32,
                rng.next() as f32,
                rng.next() as f32,
                rng.next() as f32,
            )
        })
        .collect();
    let s: Vec<[f32; 4]> = (0..n)
        .map(|_| [1.0, rng.next() as f32, rng.next() as f32, 0.1])
        .collect();
    let qa: Vec<[f32; 4]> = q.iter().map(|q| [q.w, q.x, q.y, q.z]).collect();
    let (mut r1, mut r2) = (vec![[0.0f32; 12]; n], vec![[0.0f32; 12]; n]);
    let bt = Batch::<f32>::new();
    bt.encode_quaternion(&q, &s, &mut r1).unwrap();
    bt.encode_quaternion(&qa, &s, &mut r2).unwrap();
    assert_eq!(r1, r2);
    for i in 0..n {
        assert_eq!(r1[i], rep::encode_quaternion(q[i], s[i]));
    }
    // f32 Mat3 and Vec3 (n > 32: the block transposes of the AVX levels read them).
    let m: Vec<glam::Mat3> = q
        .iter()
        .map(|q| glam::Mat3::from_quat(q.normalize()))
        .collect();
    let mut y = vec![[[0.0f32; 2]; 5]; n];
    bt.sh2_matrix(&m, &mut y).unwrap();
    for i in 0..n {
        assert_eq!(y[i], raw::f32::sh2_matrix(m[i].to_cols_array_2d()));
    }
    let w: Vec<Vec3> = m.iter().map(|m| m.z_axis).collect();
    let mut f = vec![[[0.0f32; 3]; 3]; n];
    bt.frame_field(FrameField::Duff, &w, &mut f).unwrap();
    for i in 0..n {
        assert_eq!(f[i], FrameField::Duff.columns(w[i].to_array()));
    }
    // f64: DQuat, DMat3, DVec3.
    let dq: Vec<DQuat> = q.iter().map(|q| q.as_dquat().normalize()).collect();
    // D², whose f64 array-of-structs blocks are transposed too.
    let dqa: Vec<[f64; 4]> = dq.iter().map(|q| [q.w, q.x, q.y, q.z]).collect();
    let (mut d1, mut d2) = (
        vec![[[[0.0f64; 2]; 5]; 5]; n],
        vec![[[[0.0f64; 2]; 5]; 5]; n],
    );
    Batch::<f64>::new()
        .wigner_d2_quaternion(&dq, &mut d1)
        .unwrap();
    Batch::<f64>::new()
        .wigner_d2_quaternion(&dqa, &mut d2)
        .unwrap();
    assert_eq!(d1, d2);
    for i in 0..n {
        assert_eq!(d1[i], raw::f64::wigner_d2_quaternion(dqa[i]));
    }
    let m: Vec<glam::DMat3> = dq.iter().map(|q| glam::DMat3::from_quat(*q)).collect();
    let mut y = vec![[[0.0f64; 2]; 5]; n];
    Batch::<f64>::new().sh2_matrix(&m, &mut y).unwrap();
    for i in 0..n {
        assert_eq!(y[i], raw::f64::sh2_matrix(m[i].to_cols_array_2d()));
    }
    let w: Vec<DVec3> = dq.iter().map(|q| *q * DVec3::Z).collect();
    let mut f = vec![[[0.0f64; 3]; 3]; n];
    Batch::<f64>::new()
        .frame_field(FrameField::Duff, &w, &mut f)
        .unwrap();
    for i in 0..n {
        assert_eq!(f[i], FrameField::Duff.columns(w[i].to_array()));
    }
}

#[test]
fn length_mismatch_is_an_error_and_writes_nothing() {
    let bt = Batch::<f64>::new();
    let q = vec![[1.0, 0.0, 0.0, 0.0]; 5];
    let s = vec![[1.0, 0.5, 0.0, 0.0]; 4];
    let mut r = vec![[7.0; 12]; 5];
    assert_eq!(
        bt.encode_quaternion(&q, &s, &mut r),
        Err(BatchError::Length {
            argument: "s",
            component: 0,
            expected: 5,
            found: 4
        })
    );
    assert!(r.iter().all(|x| x.iter().all(|&v| v == 7.0)));
    let mut short = vec![[0.0; 12]; 6];
    assert!(matches!(
        bt.encode_quaternion(&q, &q, &mut short),
        Err(BatchError::Length {
            argument: "r",
            expected: 5,
            found: 6,
            ..
        })
    ));
    // SoA: one short component.
    let (c, c3) = (vec![0.0; 5], vec![0.0; 3]);
    let mut o: Vec<Vec<f64>> = (0..10).map(|_| vec![0.0; 5]).collect();
    let mut it = o.iter_mut();
    let or: [&mut [f64]; 10] = core::array::from_fn(|_| it.next().unwrap().as_mut_slice());
    let e = bt.sh2_quaternion_soa([&c, &c, &c3, &c], or).unwrap_err();
    assert_eq!(
        e,
        BatchError::Length {
            argument: "q",
            component: 2,
            expected: 5,
            found: 3
        }
    );
    assert!(e.to_string().contains("q[2] has 3 items, expected 5"));
    // Empty is fine.
    bt.encode_quaternion(&q[..0], &s[..0], &mut r[..0]).unwrap();
}

#[test]
fn levels() {
    assert!(Level::Portable.is_supported());
    assert!(Level::detect().is_supported());
    for l in Level::ALL {
        match Batch::<f32>::with_level(l) {
            Ok(b) => assert_eq!(b.level(), l),
            Err(e) => {
                assert_eq!(e, BatchError::Unsupported(l));
                assert!(!l.is_supported());
            }
        }
    }
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
        assert!(Level::Avx2Fma.is_supported());
    }
}

#[test]
fn stream_floor_reads_and_writes_every_slice() {
    for bt in handles::<f64>() {
        for (na, nb, no) in [(4, 4, 12), (9, 12, 4), (3, 0, 50), (5, 1, 2), (1, 0, 3)] {
            let n = 1000;
            let a: Vec<Vec<f64>> = (0..na)
                .map(|j| (0..n).map(|i| (i * 100 + j) as f64).collect())
                .collect();
            let b: Vec<Vec<f64>> = (0..nb)
                .map(|j| (0..n).map(|i| (i * 100 + na + j) as f64).collect())
                .collect();
            let mut o: Vec<Vec<f64>> = (0..no).map(|_| vec![0.0; n]).collect();
            let ar: Vec<&[f64]> = a.iter().map(Vec::as_slice).collect();
            let br: Vec<&[f64]> = b.iter().map(Vec::as_slice).collect();
            let mut or: Vec<&mut [f64]> = o.iter_mut().map(Vec::as_mut_slice).collect();
            bt.stream_floor(&ar, &br, &mut or).unwrap();
            let all = na + nb;
            for (k, ok) in o.iter().enumerate() {
                for (i, &v) in ok.iter().enumerate() {
                    let x = |j: usize| (i * 100 + j) as f64;
                    let mut want = x(k % all);
                    let mut j = k + no;
                    while j < all {
                        want += x(j);
                        j += no;
                    }
                    assert_eq!(v, want, "({na}, {nb}, {no}) output {k} item {i}");
                }
            }
        }
    }
}

/// Directions on and near every field's singular set and case boundary: the
/// poles with every sign of zero, the south pole approached down to subnormal
/// distances (where the geodesic kernel leaves the emitted lower-hemisphere
/// formula), the equator z = ±0, the cube-map face edges and corners (exact ties
/// of |x|, |y|, |z|), ω ∥ ±u and nearly so, non-unit, zero, NaN and ±∞ inputs.
fn hard_directions(ups: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let mut v: Vec<[f64; 3]> = Vec::new();
    for sx in [0.0, -0.0] {
        for sy in [0.0, -0.0] {
            for z in [1.0, -1.0, 0.0, -0.0] {
                v.push([sx, sy, z]);
            }
        }
    }
    for rho in [
        1e-3f64, 1e-5, 1e-9, 3e-10, 1e-10, 1e-12, 1e-20, 1e-30, 1e-40, 1e-45, 1e-160, 1e-300,
        1e-320,
    ] {
        for a in [0.0f64, 0.7, 2.0, -2.5] {
            let z = (1.0 - rho * rho).sqrt();
            v.push([rho * a.cos(), rho * a.sin(), -z]);
            v.push([rho * a.cos(), rho * a.sin(), z]);
        }
    }
    for a in [0.0f64, 0.3, 1.0, 2.0, -1.2] {
        v.push([a.cos(), a.sin(), 0.0]);
        v.push([a.cos(), a.sin(), -0.0]);
    }
    let r2 = std::f64::consts::FRAC_1_SQRT_2;
    let r3 = 1.0 / 3f64.sqrt();
    for s in [1.0, -1.0] {
        for t in [1.0, -1.0] {
            v.push([s * r2, 0.0, t * r2]);
            v.push([0.0, s * r2, t * r2]);
            v.push([s * r3, s * t * r3, t * r3]);
            v.push([s * r3, -s * r3, t * r3]);
            // One ulp either side of a face edge.
            v.push([s * r2, 0.0, t * f64::from_bits(r2.to_bits() + 1)]);
            v.push([s * r2, 0.0, t * f64::from_bits(r2.to_bits() - 1)]);
            v.push([s * 0.5, t * 0.5, 0.5]);
            v.push([s * 0.5, t * 0.5, -0.5]);
        }
    }
    for u in ups {
        let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
        if n > 0.0 && n.is_finite() {
            let w = u.map(|c| c / n);
            v.push(w);
            v.push(w.map(|c| -c));
            v.push(*u);
            for e in [1e-4, 1e-8, 1e-12, 1e-17] {
                let p = [w[0] + e, w[1] - e, w[2]];
                let m = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                v.push(p.map(|c| c / m));
            }
        }
    }
    for s in [2.0, 1e-20, 1e20, 1e-40, 1e-310, 1e200] {
        v.push([0.3 * s, -0.5 * s, 0.8 * s]);
        v.push([0.0, 0.0, -s]);
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        v.push([bad, 0.1, 0.2]);
        v.push([0.1, bad, -0.2]);
        v.push([0.1, 0.2, bad]);
    }
    v
}

macro_rules! hard_fields {
    ($t:ident, $v:ty) => {{
        let ups = [
            [0.3, -1.0, 2.0],
            [0.0, 0.0, 1.0],
            [0.0, -1.0, 0.0],
            [1e-30, 0.0, 1e-30],
            [1e30, 2e30, -1e30],
            [0.0, 0.0, 0.0],
            [f64::NAN, 0.0, 1.0],
        ];
        let base: Vec<[$t; 3]> = hard_directions(&ups)
            .into_iter()
            .map(|w| w.map(|c| c as $t))
            .collect();
        let mut fields: Vec<FrameField> = vec![
            FrameField::ThetaPhi,
            FrameField::PhiTheta,
            FrameField::Geodesic,
            FrameField::Duff,
            FrameField::CubeMap,
        ];
        fields.extend(ups.iter().map(|&up| FrameField::Perspective { up }));
        let s = [0.5 as $t, 0.6, -0.8, 0.25];
        let r: [$t; 12] = core::array::from_fn(|i| (i as $t - 5.5) / 7.0);
        // The list itself (the item-by-item tail of the AoS loop) and cycled past
        // both block sizes, at two offsets.
        for n in [base.len(), 1000] {
            for off in [0, 5] {
                let w: Vec<[$t; 3]> = (0..n).map(|i| base[(i + off) % base.len()]).collect();
                let wc: [Vec<$t>; 3] = core::array::from_fn(|c| w.iter().map(|x| x[c]).collect());
                for bt in handles::<$t>() {
                    for &field in &fields {
                        let mut f = vec![[[0.0 as $t; 3]; 3]; n];
                        bt.frame_field(field, &w, &mut f).unwrap();
                        let mut fc: [Vec<$t>; 9] = core::array::from_fn(|_| vec![0.0; n]);
                        {
                            let [a, b, c, d, e, g, h, i, j] = &mut fc;
                            bt.frame_field_soa(
                                field,
                                [&wc[0], &wc[1], &wc[2]],
                                [a, b, c, d, e, g, h, i, j],
                            )
                            .unwrap();
                        }
                        let ss = vec![s; n];
                        let mut e = vec![[0.0 as $t; 12]; n];
                        bt.encode_direction(field, &w, &ss, &mut e).unwrap();
                        let sc: [Vec<$t>; 4] = core::array::from_fn(|c| vec![s[c]; n]);
                        let mut ec: [Vec<$t>; 12] = core::array::from_fn(|_| vec![0.0; n]);
                        {
                            let mut it = ec.iter_mut();
                            let o: [&mut [$t]; 12] =
                                core::array::from_fn(|_| it.next().unwrap().as_mut_slice());
                            bt.encode_direction_soa(
                                field,
                                [&wc[0], &wc[1], &wc[2]],
                                [&sc[0], &sc[1], &sc[2], &sc[3]],
                                o,
                            )
                            .unwrap();
                        }
                        let mut xs = vec![[0.0 as $t; 3]; n];
                        bt.frame_field_x(field, &w, &mut xs).unwrap();
                        let mut xc: [Vec<$t>; 3] = core::array::from_fn(|_| vec![0.0; n]);
                        {
                            let [a, b, c] = &mut xc;
                            bt.frame_field_x_soa(field, [&wc[0], &wc[1], &wc[2]], [a, b, c])
                                .unwrap();
                        }
                        let rr = vec![r; n];
                        let mut d = vec![[0.0 as $t; 4]; n];
                        bt.decode_direction(field, &w, &rr, &mut d).unwrap();
                        for i in 0..n {
                            let want = field.columns(w[i]);
                            let wv = <$v>::from_array(w[i]);
                            let we = rep::encode_direction(wv, field, s);
                            let wd = rep::decode_direction(wv, field, r);
                            let ctx = format!(
                                "{field:?} {} {:?} n {n} item {i} w {:?}",
                                stringify!($t),
                                bt.level(),
                                w[i]
                            );
                            for c in 0..9 {
                                let x = want.as_flattened()[c];
                                assert!(
                                    same(f[i].as_flattened()[c], x),
                                    "frame aos {ctx} c {c}: {:?} vs {want:?}",
                                    f[i]
                                );
                                assert!(same(fc[c][i], x), "frame soa {ctx} c {c}");
                            }
                            for c in 0..3 {
                                assert!(same(xs[i][c], want[0][c]), "x̂ aos {ctx} c {c}");
                                assert!(same(xc[c][i], want[0][c]), "x̂ soa {ctx} c {c}");
                            }
                            for c in 0..12 {
                                assert!(
                                    same(e[i][c], we[c]),
                                    "encode {ctx} c {c}: {:?} vs {we:?}",
                                    e[i]
                                );
                                assert!(same(ec[c][i], we[c]), "encode soa {ctx} c {c}");
                            }
                            for c in 0..4 {
                                assert!(
                                    same(d[i][c], wd[c]),
                                    "decode {ctx} c {c}: {:?} vs {wd:?}",
                                    d[i]
                                );
                            }
                        }
                    }
                }
            }
        }
    }};
}

#[test]
fn hard_directions_match_the_scalar_fields_f32() {
    hard_fields!(f32, Vec3);
}

#[test]
fn hard_directions_match_the_scalar_fields_f64() {
    hard_fields!(f64, DVec3);
}
