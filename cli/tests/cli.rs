//! Runs the built `s2l2` binary.

mod common;

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::thread;

use common::run_with_input as s2l2;
use std::time::Duration;

/// The rows of a successful run, as numbers.
fn rows(args: &[&str], stdin: &str) -> Vec<Vec<f64>> {
    let run = s2l2(args, stdin);
    assert_eq!(run.status, 0, "stderr: {}", run.stderr);
    assert_eq!(run.stderr, "");
    run.stdout
        .lines()
        .map(|row| row.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

fn assert_close(a: &[Vec<f64>], b: &[Vec<f64>], tol: f64) {
    assert_eq!(a.len(), b.len());
    for (a, b) in a.iter().zip(b) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= tol, "{a:?}\n{b:?}");
        }
    }
}

type Mat = [[f64; 3]; 3];

fn mul(a: Mat, b: Mat) -> Mat {
    let mut c = [[0.0; 3]; 3];
    for (r, row) in c.iter_mut().enumerate() {
        for (k, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|j| a[r][j] * b[j][k]).sum();
        }
    }
    c
}

fn rz(a: f64) -> Mat {
    let (s, c) = a.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

fn ry(a: f64) -> Mat {
    let (s, c) = a.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

/// The active rotation of a unit quaternion `[w, x, y, z]`.
fn rotation([w, x, y, z]: [f64; 4]) -> Mat {
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// F row by row, as a `matrix` input row.
fn matrix_row(f: Mat) -> String {
    f.iter()
        .flatten()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn unit(q: [f64; 4]) -> [f64; 4] {
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    q.map(|x| x / n)
}

const QUATERNIONS: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.5, 0.5, 0.5, 0.5],
    [0.3, -0.2, 0.7, 0.4],
    [-0.1, 0.9, 0.2, -0.35],
];

#[test]
fn sh2_at_the_identity() {
    let y = rows(&["eval", "sh2", "--form", "quaternion"], "1,0,0,0\n");
    assert_eq!(y.len(), 1);
    assert_eq!(y[0].len(), 10);
    assert!((y[0][0] - 0.6307831305050401).abs() < 1e-15);
    assert!(y[0][1..].iter().all(|&x| x == 0.0));
}

#[test]
fn wigner_d2_at_the_identity_is_the_identity() {
    let d = rows(&["eval", "wigner_d2", "--form", "quaternion"], "1 0 0 0\n");
    let kebab = rows(&["eval", "wigner-d2", "--form", "quaternion"], "1 0 0 0\n");
    assert_eq!(d, kebab, "wigner-d2 is an alias of wigner_d2");
    assert_eq!(d[0].len(), 50);
    for (i, x) in d[0].iter().enumerate() {
        let (row, col, im) = (i / 10, i % 10 / 2, i % 2);
        let want = if row == col && im == 0 { 1.0 } else { 0.0 };
        assert!((x - want).abs() < 1e-15, "D[{row}][{col}] part {im} = {x}");
    }
}

#[test]
fn matrix_form_equals_quaternion_form() {
    let qs: Vec<[f64; 4]> = QUATERNIONS.iter().map(|&q| unit(q)).collect();
    let by_q: String = qs
        .iter()
        .map(|q| format!("{:?}, {:?}, {:?}, {:?}\n", q[0], q[1], q[2], q[3]))
        .collect();
    let by_m: String = qs.iter().map(|&q| matrix_row(rotation(q)) + "\n").collect();
    for kernel in ["sh2", "wigner_d2"] {
        let a = rows(&["eval", kernel, "--form", "quaternion"], &by_q);
        let b = rows(&["eval", kernel, "--form", "matrix"], &by_m);
        assert_eq!(a[0].len(), if kernel == "sh2" { 10 } else { 50 });
        assert_close(&a, &b, 1e-14);
    }
}

#[test]
fn euler_form_equals_matrix_form() {
    let angles = [
        [0.0, 0.0, 0.0],
        [0.3, 1.1, -0.7],
        [2.5, 2.9, 1.3],
        [-1.2, 0.4, 3.0],
    ];
    let by_e: String = angles
        .iter()
        .map(|[a, b, c]| format!("{a:?}\t{b:?}\t{c:?}\n"))
        .collect();
    let by_m: String = angles
        .iter()
        .map(|&[a, b, c]| matrix_row(mul(mul(rz(a), ry(b)), rz(c))) + "\n")
        .collect();
    for kernel in ["sh2", "wigner_d2"] {
        let a = rows(&["eval", kernel, "--form", "euler"], &by_e);
        let b = rows(&["eval", kernel, "--form", "matrix"], &by_m);
        assert_close(&a, &b, 1e-14);
    }
}

#[test]
fn theta_phi_form_equals_euler_form_with_zero_psi() {
    let a = rows(
        &["eval", "sh2", "--form", "theta_phi"],
        "0.4 1.3\n2.0,-0.5\n",
    );
    let b = rows(
        &["eval", "sh2", "--form", "euler"],
        "1.3 0.4 0\n-0.5,2.0,0\n",
    );
    assert_close(&a, &b, 1e-15);
}

#[test]
fn f32_output_parses_as_f32() {
    let input = "0.3 -0.2 0.7 0.4\n1 0 0 0\n";
    for kernel in ["sh2", "wigner_d2"] {
        let args = ["eval", kernel, "--form", "quaternion", "--precision", "f32"];
        let run = s2l2(&args, input);
        assert_eq!(run.status, 0, "{}", run.stderr);
        let f32s: Vec<Vec<f64>> = run
            .stdout
            .lines()
            .map(|row| {
                row.split(',')
                    .map(|x| f64::from(x.parse::<f32>().expect("an f32")))
                    .collect()
            })
            .collect();
        let f64s = rows(&args[..4], input);
        assert_close(&f32s, &f64s, 1e-6);
    }
}

#[test]
fn bad_row_on_line_3() {
    let run = s2l2(
        &["eval", "sh2", "--form", "quaternion"],
        "1,0,0,0\n0,1,0,0\n1,0,abc,0\n1,0,0,0\n",
    );
    assert_eq!(run.status, 2);
    assert!(
        run.stderr
            .contains("line 3, column 5: \"abc\" is not a number (field 3 of 4, q2)"),
        "{}",
        run.stderr
    );
    assert_eq!(run.stdout.lines().count(), 2);
    assert!(run.stdout.ends_with('\n'));
}

#[test]
fn bad_rows_name_line_and_column() {
    let q = ["eval", "sh2", "--form", "quaternion"];
    let cases = [
        (
            "1,0,0\n",
            "line 1: expected 4 numbers for quaternion input, found 3",
        ),
        (
            "# comment\n\n1,0,0,0,\n",
            "line 3, column 8: field 5 is empty",
        ),
        ("1,,0,0,0\n", "line 1, column 3: field 2 is empty"),
    ];
    for (input, want) in cases {
        let run = s2l2(&q, input);
        assert_eq!(run.status, 2);
        assert!(run.stderr.contains(want), "{input:?}: {}", run.stderr);
        assert_eq!(run.stdout, "");
    }
}

#[test]
fn usage_errors_exit_2() {
    let cases: [&[&str]; 9] = [
        &["eval", "sh3", "--form", "quaternion"],
        &["eval", "wigner_d2", "--form", "theta_phi"],
        &["eval", "sh2"],
        &["eval", "sh2", "--form", "polar"],
        &["eval", "sh2", "--form", "euler", "--precision", "f16"],
        &["eval", "sh2", "--form", "euler", "--verbose"],
        &["eval", "sh2", "euler", "--form", "euler"],
        &["validate", "--directions", "0"],
        &[],
    ];
    for args in cases {
        let run = s2l2(args, "1,0,0,0\n");
        assert_eq!(run.status, 2, "{args:?}");
        assert!(run.stderr.starts_with("s2l2: "), "{args:?}: {}", run.stderr);
        assert!(
            run.stderr.contains("Usage: s2l2"),
            "{args:?}: {}",
            run.stderr
        );
        assert_eq!(run.stdout, "");
    }
    let run = s2l2(cases[0], "");
    assert!(run.stderr.contains("unknown kernel \"sh3\""));
    let run = s2l2(cases[1], "");
    assert!(run.stderr.contains("theta_phi is not valid for wigner_d2"));
}

#[test]
fn help_goes_to_stdout() {
    for (args, want) in [
        (&["--help"][..], "Commands:"),
        (&["eval", "--help"], "Usage: s2l2 eval [OPTIONS] [KERNEL]"),
    ] {
        let run = s2l2(args, "");
        assert_eq!(run.status, 0);
        assert!(run.stdout.contains(want), "{}", run.stdout);
        assert_eq!(run.stderr, "");
    }
}

#[test]
fn many_rows_stream() {
    let n = 20_000;
    let input = "0.3 -0.2 0.7 0.4\n".repeat(n);
    let run = s2l2(&["eval", "wigner_d2", "--form", "quaternion"], &input);
    assert_eq!(run.status, 0);
    assert_eq!(run.stdout.lines().count(), n);
}

/// Each row's result arrives while stdin is still open.
#[test]
fn answers_each_row_before_the_input_ends() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_s2l2"))
        .args(["eval", "sh2", "--form", "theta_phi"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let (tx, rx) = mpsc::channel();
    let reader = thread::spawn(move || {
        for _ in 0..2 {
            let mut line = String::new();
            stdout.read_line(&mut line).unwrap();
            tx.send(line).unwrap();
        }
    });
    for row in ["0 0\n", "1 2\n"] {
        stdin.write_all(row.as_bytes()).unwrap();
        stdin.flush().unwrap();
        match rx.recv_timeout(Duration::from_secs(20)) {
            Ok(line) => assert_eq!(line.split(',').count(), 10),
            Err(_) => {
                let _ = child.kill();
                panic!("no answer to {row:?} while stdin is open");
            }
        }
    }
    drop(stdin);
    reader.join().unwrap();
    assert!(child.wait().unwrap().success());
}

#[test]
fn broken_pipe_ends_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_s2l2"))
        .args(["eval", "wigner_d2", "--form", "euler"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let mut stdin = child.stdin.take().unwrap();
    let writer = thread::spawn(move || {
        let row = "0.1 0.2 0.3\n".repeat(1000);
        for _ in 0..1000 {
            if stdin.write_all(row.as_bytes()).is_err() {
                break;
            }
        }
    });
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    let status = child.wait().unwrap();
    writer.join().unwrap();
    assert!(!status.success());
    assert_eq!(status.code(), Some(1));
    assert_eq!(stderr, "");
}

/// Unit directions from a fixed-seed generator (xorshift64*), uniform on the sphere.
fn random_directions(n: usize, mut seed: u64) -> Vec<[f64; 3]> {
    let mut next = move || {
        seed ^= seed >> 12;
        seed ^= seed << 25;
        seed ^= seed >> 27;
        (seed.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let z = 2.0 * next() - 1.0;
            let phi = 2.0 * std::f64::consts::PI * next();
            let rho = (1.0 - z * z).sqrt();
            let w = [rho * phi.cos(), rho * phi.sin(), z];
            let n = w.iter().map(|c| c * c).sum::<f64>().sqrt();
            w.map(|c| c / n)
        })
        .collect()
}

fn direction_rows(ws: &[[f64; 3]]) -> String {
    ws.iter()
        .map(|[x, y, z]| format!("{x:?} {y:?} {z:?}\n"))
        .collect()
}

/// A printed row of 9 numbers as F, `f[row][column]`.
fn as_matrix(row: &[f64]) -> Mat {
    assert_eq!(row.len(), 9);
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| row[3 * r + c]))
}

const FIELDS: [&str; 6] = s2l2::FrameField::NAMES;

#[test]
fn geodesic_frame_at_the_north_pole_is_the_identity() {
    let f = rows(&["eval", "frame", "--field", "geodesic"], "0 0 1\n");
    assert_eq!(f.len(), 1);
    assert_eq!(
        as_matrix(&f[0]),
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    );
}

/// Mitsuba's `coordinate_system`: the sign of z, even of a zero, picks the branch.
#[test]
fn duff_frame_follows_the_sign_of_zero() {
    let f = rows(&["eval", "frame", "--field", "duff"], "1,0,0\n1,0,-0\n");
    let x_hat = |f: &[f64]| [f[0], f[3], f[6]].map(f64::to_bits);
    assert_eq!(x_hat(&f[0]), [0.0, -0.0, -1.0].map(f64::to_bits));
    assert_eq!(x_hat(&f[1]), [0.0, -0.0, 1.0].map(f64::to_bits));
    for row in &f {
        assert_eq!([row[2], row[5], row[8]], [1.0, 0.0, 0.0]);
    }
}

#[test]
fn perspective_with_up_z_is_phi_theta() {
    let input = direction_rows(&random_directions(16, 7));
    let a = rows(
        &["eval", "frame", "--field", "perspective", "--up", "0,0,1"],
        &input,
    );
    let b = rows(&["eval", "frame", "--field", "phi_theta"], &input);
    let kebab = rows(&["eval", "frame", "--field", "phi-theta"], &input);
    assert_eq!(b, kebab, "phi-theta is an alias of phi_theta");
    assert_close(&a, &b, 1e-15);
    let c = rows(&["eval", "frame", "--field=perspective"], &input);
    assert_eq!(a, c, "--up defaults to 0,0,1");
}

#[test]
fn frames_are_rotations_whose_third_column_is_the_direction() {
    let mut ws = random_directions(32, 3);
    let r = std::f64::consts::FRAC_1_SQRT_2;
    ws.extend([
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
        [1.0, 0.0, 0.0],
        [1.0, 0.0, -0.0],
        [0.0, -1.0, 0.0],
        [r, 0.0, r],
        [0.0, r, -r],
        [0.6, 0.0, 0.8],
    ]);
    let input = direction_rows(&ws);
    let mut args: Vec<Vec<&str>> = FIELDS
        .iter()
        .map(|&field| vec!["eval", "frame", "--field", field])
        .collect();
    args.push(vec![
        "eval",
        "frame",
        "--field",
        "perspective",
        "--up",
        "0.3,-2,0.5",
    ]);
    for args in args {
        let frames = rows(&args, &input);
        assert_eq!(frames.len(), ws.len());
        for (row, w) in frames.iter().zip(&ws) {
            let f = as_matrix(row);
            assert_eq!([f[0][2], f[1][2], f[2][2]], *w, "{args:?}");
            let mut ft = [[0.0; 3]; 3];
            for (i, row) in f.iter().enumerate() {
                for (j, &x) in row.iter().enumerate() {
                    ft[j][i] = x;
                }
            }
            let ftf = mul(ft, f);
            for (i, row) in ftf.iter().enumerate() {
                for (j, x) in row.iter().enumerate() {
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((x - want).abs() < 1e-15, "{args:?} at {w:?}: {f:?}");
                }
            }
            let det = f[0][0] * (f[1][1] * f[2][2] - f[1][2] * f[2][1])
                - f[0][1] * (f[1][0] * f[2][2] - f[1][2] * f[2][0])
                + f[0][2] * (f[1][0] * f[2][1] - f[1][1] * f[2][0]);
            assert!((det - 1.0).abs() < 1e-15, "{args:?} at {w:?}");
        }
    }
}

fn join(x: &[f64]) -> String {
    x.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(" ")
}

const STOKES: [[f64; 4]; 4] = [
    [1.0, 0.3, -0.4, 0.2],
    [1.0, 0.0, 0.0, 0.0],
    [2.5, -1.2, 0.5, -0.9],
    [0.7, 0.0, 0.7, 0.0],
];

#[test]
fn decode_inverts_encode_in_every_form() {
    let q = unit([0.3, -0.2, 0.7, 0.4]);
    let ws = random_directions(2, 11);
    let frames: Vec<(Vec<&str>, Vec<f64>)> = vec![
        (vec!["--form", "theta_phi"], vec![0.4, 1.3]),
        (vec!["--form", "euler"], vec![0.3, 1.1, -0.7]),
        (vec!["--form", "quaternion"], q.to_vec()),
        (
            vec!["--form", "matrix"],
            rotation(q).iter().flatten().copied().collect(),
        ),
        (
            vec!["--form", "direction", "--field", "geodesic"],
            ws[0].to_vec(),
        ),
        (
            vec!["--form", "direction", "--field", "duff"],
            vec![0.0, 0.6, -0.8],
        ),
        (
            vec!["--form", "direction", "--field", "cubemap"],
            ws[1].to_vec(),
        ),
        (
            vec![
                "--form",
                "direction",
                "--field",
                "perspective",
                "--up",
                "1,1,0",
            ],
            ws[1].to_vec(),
        ),
    ];
    for (form, frame) in frames {
        let encode_input: String = STOKES
            .iter()
            .map(|s| format!("{} {}\n", join(&frame), join(s)))
            .collect();
        let r = rows(&[&["eval", "encode"], &form[..]].concat(), &encode_input);
        assert_eq!(r.len(), STOKES.len());
        let decode_input: String = r
            .iter()
            .map(|r| {
                assert_eq!(r.len(), 12);
                format!("{}, {}\n", join(&frame), join(r))
            })
            .collect();
        let s = rows(&[&["eval", "decode"], &form[..]].concat(), &decode_input);
        let want: Vec<Vec<f64>> = STOKES.iter().map(|s| s.to_vec()).collect();
        assert_close(&s, &want, 1e-15);
        for (r, s) in r.iter().zip(&STOKES) {
            assert_eq!((r[0], r[11]), (s[0], s[3]), "{form:?}");
            let polarized = r[1..11].iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((polarized - s[1].hypot(s[2])).abs() < 1e-15, "{form:?}");
        }
    }
}

/// `encode --form direction --field duff` equals `encode --form matrix` with
/// the matrix that `frame --field duff` prints.
#[test]
fn direction_form_equals_matrix_form_of_the_printed_frame() {
    let mut ws = random_directions(12, 5);
    ws.extend([
        [1.0, 0.0, 0.0],
        [1.0, 0.0, -0.0],
        [0.0, 0.0, -1.0],
        [0.0, 0.0, 1.0],
    ]);
    let s = STOKES[0];
    for field in ["duff", "geodesic", "cubemap"] {
        let frames = rows(&["eval", "frame", "--field", field], &direction_rows(&ws));
        let by_matrix: String = frames
            .iter()
            .map(|f| format!("{}, {}\n", join(f), join(&s)))
            .collect();
        let by_direction: String = ws
            .iter()
            .map(|w| format!("{}, {}\n", join(w), join(&s)))
            .collect();
        let a = rows(&["eval", "encode", "--form", "matrix"], &by_matrix);
        let b = rows(
            &["eval", "encode", "--form", "direction", "--field", field],
            &by_direction,
        );
        assert_close(&a, &b, 1e-14);
    }
}

/// Turning the frame by psi about omega multiplies s1 + i s2 by e^{-2 i psi}
/// and leaves r unchanged (and `theta_phi` is `euler` with psi = 0).
#[test]
fn the_same_light_in_two_frames_has_the_same_s2l2_vector() {
    let (phi, theta) = (0.8, 2.2);
    let s = STOKES[2];
    let mut a_input = String::new();
    let mut b_input = String::new();
    for psi in [0.4f64, -1.3, 2.9] {
        let (sin, cos) = (-2.0 * psi).sin_cos();
        let turned = [s[0], s[1] * cos - s[2] * sin, s[1] * sin + s[2] * cos, s[3]];
        a_input += &format!("{phi:?} {theta:?} 0 {}\n", join(&s));
        b_input += &format!("{phi:?} {theta:?} {psi:?} {}\n", join(&turned));
    }
    let a = rows(&["eval", "encode", "--form", "euler"], &a_input);
    let b = rows(&["eval", "encode", "--form", "euler"], &b_input);
    assert_close(&a, &b, 1e-14);
    let c = rows(
        &["eval", "encode", "--form", "theta_phi"],
        &format!("{theta:?} {phi:?} {}\n", join(&s)),
    );
    assert_close(&a[..1], &c, 1e-15);
}

#[test]
fn f32_frame_and_encode() {
    let w = "0.48 -0.6 0.64\n";
    let args = ["eval", "frame", "--field", "cubemap", "--precision", "f32"];
    let run = s2l2(&args, w);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run
        .stdout
        .trim_end()
        .split(',')
        .all(|x| x.parse::<f32>().is_ok()));
    let f32s: Vec<f64> = run
        .stdout
        .trim_end()
        .split(',')
        .map(|x| f64::from(x.parse::<f32>().unwrap()))
        .collect();
    let f64s = rows(&args[..4], w);
    assert_close(&[f32s], &f64s, 1e-6);
    let input = "0.48 -0.6 0.64 1 0.3 -0.4 0.2\n";
    let encode = ["eval", "encode", "--form", "direction", "--field", "duff"];
    let a = rows(&[&encode[..], &["--precision", "f32"]].concat(), input);
    let b = rows(&encode, input);
    assert_close(&a, &b, 1e-6);
    // f32 directions may be off unit length by up to 1e-5.
    let run = s2l2(&args, "0 0 1.000005\n0 0 1.00002\n");
    assert_eq!(run.status, 2);
    assert_eq!(run.stdout.lines().count(), 1);
    assert!(run.stderr.contains("line 2, column 1:"), "{}", run.stderr);
}

#[test]
fn non_unit_direction_on_line_2() {
    for args in [
        &["eval", "frame", "--field", "geodesic"][..],
        &["eval", "encode", "--form", "direction", "--field", "duff"],
        &[
            "eval",
            "decode",
            "--form",
            "direction",
            "--field",
            "theta_phi",
        ],
    ] {
        let n = if args[1] == "frame" {
            0
        } else if args[1] == "encode" {
            4
        } else {
            12
        };
        let tail = " 0".repeat(n);
        let input = format!("0 0 1{tail}\n0.6 0.8 0.1{tail}\n0 0 1{tail}\n");
        let run = s2l2(args, &input);
        assert_eq!(run.status, 2, "{args:?}");
        assert!(
            run.stderr.starts_with(
                "s2l2: line 2, column 1: the direction (x, y, z) = (0.6, 0.8, 0.1) is not a unit vector"
            ),
            "{args:?}: {}",
            run.stderr
        );
        assert_eq!(run.stdout.lines().count(), 1, "{args:?}");
    }
    let run = s2l2(&["eval", "frame", "--field", "duff"], "0,0,1\n0,0,NaN\n");
    assert_eq!(run.status, 2);
    assert!(
        run.stderr
            .contains("line 2, column 5: z = NaN is not finite"),
        "{}",
        run.stderr
    );
    assert_eq!(run.stdout.lines().count(), 1);
}

#[test]
fn encode_and_decode_count_the_frame_and_the_stokes_columns() {
    let run = s2l2(
        &["eval", "encode", "--form", "quaternion"],
        "1 0 0 0 1 0 0 0\n1 0 0 0 1 0 0\n",
    );
    assert_eq!(run.status, 2);
    assert!(
        run.stderr
            .contains("line 2: expected 8 numbers for encode --form quaternion input, found 7"),
        "{}",
        run.stderr
    );
    assert_eq!(run.stdout.lines().count(), 1);
    let run = s2l2(
        &["eval", "decode", "--form", "matrix"],
        "1 0 0 0 1 0 0 0 1 1\n",
    );
    assert!(run.stderr.contains("expected 21 numbers"), "{}", run.stderr);
    let run = s2l2(&["eval", "frame", "--field", "duff"], "1 0\n");
    assert!(
        run.stderr
            .contains("expected 3 numbers for frame input, found 2"),
        "{}",
        run.stderr
    );
}

#[test]
fn field_and_up_usage_errors_exit_2() {
    let cases: [(&[&str], &str); 12] = [
        (
            &["eval", "frame", "--field", "duff", "--up", "0,0,1"],
            "--up is only valid with --field perspective, not with --field duff",
        ),
        (
            &["eval", "wigner_d2", "--form", "direction"],
            "form direction is not valid for wigner_d2",
        ),
        (
            &[
                "eval",
                "wigner_d2",
                "--form",
                "direction",
                "--field",
                "duff",
            ],
            "form direction is not valid for wigner_d2",
        ),
        (
            &["eval", "encode", "--form", "direction"],
            "--form direction needs --field FIELD",
        ),
        (
            &["eval", "sh2", "--form", "euler", "--field", "duff"],
            "--field is only valid with the frame kernel (without --form) or with --form direction",
        ),
        (
            &["eval", "decode", "--form", "matrix", "--field", "geodesic"],
            "--field is only valid with the frame kernel (without --form) or with --form direction",
        ),
        (
            &["eval", "encode", "--form", "euler", "--up", "0,0,1"],
            "--up is only valid with --field perspective",
        ),
        (&["eval", "frame"], "missing --field FIELD"),
        (
            &["eval", "frame", "--field", "perspective", "--up", "0,0,0"],
            "--up must not be the zero vector",
        ),
        (
            &["eval", "frame", "--field", "perspective", "--up", "0,inf,1"],
            "--up must be finite",
        ),
        (
            &["eval", "frame", "--field", "perspective", "--up", "0 0 1"],
            "--up needs three numbers separated by commas",
        ),
        (
            &["eval", "frame", "--field", "mitsuba"],
            "unknown field \"mitsuba\"",
        ),
    ];
    for (args, want) in cases {
        let run = s2l2(args, "0,0,1\n");
        assert_eq!(run.status, 2, "{args:?}");
        assert!(
            run.stderr.starts_with(&format!("s2l2: {want}")),
            "{args:?}: {}",
            run.stderr
        );
        assert!(run.stderr.contains("Usage: s2l2 eval"), "{args:?}");
        assert_eq!(run.stdout, "");
    }
}

#[test]
fn help_names_the_new_kernels_forms_and_fields() {
    let run = s2l2(&["eval", "--help"], "");
    assert_eq!(run.status, 0);
    for word in [
        "frame",
        "encode",
        "decode",
        "direction",
        "--field <FIELD>",
        "--up <X,Y,Z>",
        "r0 .. r11",
        "s0, s1, s2",
    ]
    .into_iter()
    .chain(FIELDS)
    {
        assert!(run.stdout.contains(word), "{word}");
    }
}

#[test]
fn emit_writes_a_c_header_and_rejects_bad_options() {
    let dir = std::env::temp_dir().join(format!("s2l2-emit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("k.h");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_s2l2"))
        .args([
            "emit",
            "--lang",
            "c",
            "--kernels",
            "sh2:quaternion,encode:upper",
            "--precision",
            "f32",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("s2l2_sh2_quaternion_f32") && text.contains("s2l2_encode_upper_f32"));
    assert!(!text.contains("wigner"));
    // stdout, and the shader precision rule.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_s2l2"))
        .args(["emit", "--lang", "wgsl", "--kernels", "sh2:matrix"])
        .output()
        .unwrap();
    assert!(
        o.status.success() && String::from_utf8_lossy(&o.stdout).contains("fn s2l2_sh2_matrix")
    );
    // The frame-field kernels, by CLI names.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_s2l2"))
        .args([
            "emit",
            "--lang",
            "numpy",
            "--kernels",
            "frame:duff_lower+upper",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success()
            && text.contains("def frame_duff_lower(")
            && text.contains("def frame_upper(")
    );
    assert!(!text.contains("def frame_geodesic_lower("));
    for args in [
        vec![
            "emit",
            "--lang",
            "glsl",
            "--kernels",
            "sh2",
            "--precision",
            "f64",
        ],
        vec!["emit", "--lang", "fortran", "--kernels", "sh2"],
        vec!["emit", "--kernels", "sh2"],
        vec!["emit", "--lang", "c", "--kernels", "wigner_d2:theta_phi"],
        vec!["emit", "--lang", "c", "--kernels", "frame:matrix"],
        vec!["emit", "--lang", "c", "--lang", "c", "--kernels", "sh2"],
    ] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_s2l2"))
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("s2l2 emit"),
            "{args:?}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn version_completions_and_man_page_go_to_stdout() {
    let run = s2l2(&["--version"], "");
    assert_eq!(run.status, 0);
    assert_eq!(run.stdout, format!("s2l2 {}\n", env!("CARGO_PKG_VERSION")));
    for shell in ["bash", "zsh", "fish"] {
        let run = s2l2(&["completions", shell], "");
        assert_eq!(run.status, 0, "{shell}: {}", run.stderr);
        assert_eq!(run.stderr, "");
        for command in ["eval", "validate", "emit", "bench", "envmap", "precision"] {
            assert!(run.stdout.contains(command), "{shell} lacks {command}");
        }
    }
    let run = s2l2(&["completions", "csh"], "");
    assert_eq!(run.status, 2);
    assert!(
        run.stderr.starts_with("s2l2: unknown SHELL \"csh\""),
        "{}",
        run.stderr
    );
    for name in ["manpage", "man"] {
        let run = s2l2(&[name], "");
        assert_eq!(run.status, 0, "{}", run.stderr);
        assert!(run.stdout.contains(".TH s2l2"), "{}", run.stdout);
        assert!(run.stdout.contains("eval") && run.stdout.contains("envmap"));
    }
}

#[test]
fn every_command_takes_flag_equals_value() {
    let a = rows(
        &["eval", "sh2", "--form=quaternion", "--precision=f32"],
        "1,0,0,0\n",
    );
    let b = rows(
        &["eval", "sh2", "--form", "quaternion", "--precision", "f32"],
        "1,0,0,0\n",
    );
    assert_eq!(a, b);
    let run = s2l2(&["emit", "--lang=c", "--kernels=sh2:matrix"], "");
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(run.stdout.contains("s2l2_sh2_matrix_f64"));
    // The up vector in the library's spelling of the field.
    let w = "0.48,-0.6,0.64\n";
    assert_eq!(
        rows(&["eval", "frame", "--field=perspective=0,1,0"], w),
        rows(
            &["eval", "frame", "--field", "perspective", "--up", "0,1,0"],
            w
        )
    );
}
