//! Runs the built `s2l2` binary.

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::thread;
use std::time::Duration;

struct Run {
    status: i32,
    stdout: String,
    stderr: String,
}

fn s2l2(args: &[&str], stdin: &str) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_s2l2"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("s2l2 starts");
    let mut input = child.stdin.take().unwrap();
    let stdin = stdin.to_owned();
    // The child may stop reading early (bad input): ignore write errors.
    let writer = thread::spawn(move || {
        let _ = input.write_all(stdin.as_bytes());
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    Run {
        status: out.status.code().expect("exits normally"),
        stdout: String::from_utf8(out.stdout).unwrap(),
        stderr: String::from_utf8(out.stderr).unwrap(),
    }
}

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
    let d = rows(&["eval", "wigner-d2", "--form", "quaternion"], "1 0 0 0\n");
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
    for kernel in ["sh2", "wigner-d2"] {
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
    for kernel in ["sh2", "wigner-d2"] {
        let a = rows(&["eval", kernel, "--form", "euler"], &by_e);
        let b = rows(&["eval", kernel, "--form", "matrix"], &by_m);
        assert_close(&a, &b, 1e-14);
    }
}

#[test]
fn theta_phi_form_equals_euler_form_with_zero_psi() {
    let a = rows(
        &["eval", "sh2", "--form", "theta-phi"],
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
    for kernel in ["sh2", "wigner-d2"] {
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
        &["eval", "wigner-d2", "--form", "theta-phi"],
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
    assert!(run.stderr.contains("theta-phi is not valid for wigner-d2"));
}

#[test]
fn help_goes_to_stdout() {
    for (args, want) in [
        (&["--help"][..], "Commands:"),
        (&["eval", "--help"], "Usage: s2l2 eval KERNEL --form FORM"),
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
    let run = s2l2(&["eval", "wigner-d2", "--form", "quaternion"], &input);
    assert_eq!(run.status, 0);
    assert_eq!(run.stdout.lines().count(), n);
}

/// Each row's result arrives while stdin is still open.
#[test]
fn answers_each_row_before_the_input_ends() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_s2l2"))
        .args(["eval", "sh2", "--form", "theta-phi"])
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
        .args(["eval", "wigner-d2", "--form", "euler"])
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
