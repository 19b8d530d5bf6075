//! The kernel prover refuses wrong programs. Every kernel × form program is
//! mutated — a flipped sign, swapped operands of a subtraction, a dropped term,
//! a constant one ulp off, a live angle input, a sin/cos the form does not
//! define — at every live node where the mutation applies (about 5,300 mutants,
//! ~5 s in release), and `kernel_proofs::check` must refuse each mutant with an
//! error that names what changed: an output computed from the mutated node, the
//! reciprocal or square root it feeds, or the node that uses an angle outside
//! sin/cos.

use s2l2_codegen::exact::Rational;
use s2l2_codegen::ir::{Id, Node, Program};
use s2l2_codegen::kernel_proofs::{check, prove};
use s2l2_codegen::kernels::KernelProgram;
use s2l2_codegen::{Form, Kernel};

/// The operands of a node.
fn operands(n: &Node) -> Vec<Id> {
    match *n {
        Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) => vec![a, b],
        Node::Neg(a) | Node::Recip(a) | Node::Sqrt(a) | Node::Sin(a) | Node::Cos(a) => vec![a],
        _ => vec![],
    }
}

/// Whether `id` is `root` or one of the nodes `root` is computed from.
fn depends(p: &Program, root: Id, id: Id) -> bool {
    let mut seen = vec![false; p.nodes.len()];
    let mut stack = vec![root];
    while let Some(n) = stack.pop() {
        if n == id {
            return true;
        }
        if !std::mem::replace(&mut seen[n], true) {
            stack.extend(operands(&p.nodes[n]));
        }
    }
    false
}

/// The errors `check` may give when the value of node `id` changes: the
/// reciprocal (or, in the square-root frames, the square root) that `id` feeds,
/// or an output computed from `id`. (Which one depends on values: an output or
/// a reciprocal may depend on `id` only through its square, which a swap or a
/// sign flip leaves unchanged.)
fn value_errors(kp: &KernelProgram, id: Id) -> Vec<String> {
    let p = &kp.program;
    let live = p.live();
    let sqrt_frame = kp.kernel == Kernel::Frame && Form::SQRT_FIELDS.contains(&kp.form);
    let feeds = |pred: fn(&Node) -> Option<Id>| {
        (0..p.nodes.len()).any(|n| live[n] && pred(&p.nodes[n]).is_some_and(|a| depends(p, a, id)))
    };
    let mut errors = Vec::new();
    if sqrt_frame {
        if feeds(|n| match *n {
            Node::Sqrt(a) => Some(a),
            _ => None,
        }) {
            errors.push(if kp.form == Form::Perspective {
                "the square root is not √|u × ω|²".to_string()
            } else {
                "the square root is not √(x² + y²)".to_string()
            });
        }
    } else if feeds(|n| match *n {
        Node::Recip(a) => Some(a),
        _ => None,
    }) {
        errors.push(if kp.kernel == Kernel::Frame {
            "the reciprocal is not 1/(q·q)".to_string()
        } else {
            "the reciprocal is not 1/(q·q)²".to_string()
        });
    }
    for (i, &o) in p.outputs.iter().enumerate() {
        if depends(p, o, id) {
            errors.push(match (kp.kernel, kp.form) {
                (Kernel::Frame, Form::Perspective) => format!("output {i} is not Eq. 33's frame"),
                (Kernel::Frame, f) if Form::SQRT_FIELDS.contains(&f) => {
                    format!("output {i} is not the field's frame")
                }
                (Kernel::Frame, _) => format!("output {i} is not R(q)/(q·q)"),
                _ => format!("output {i} differs from the derivation"),
            });
        }
    }
    assert!(!errors.is_empty(), "node {id} feeds nothing");
    errors
}

/// Applies `f` to every operand of the nodes from `start` on, and to the outputs.
fn map_ids(p: &mut Program, start: Id, f: impl Fn(Id) -> Id) {
    for n in &mut p.nodes[start..] {
        match n {
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) => {
                *a = f(*a);
                *b = f(*b);
            }
            Node::Neg(a) | Node::Recip(a) | Node::Sqrt(a) | Node::Sin(a) | Node::Cos(a) => {
                *a = f(*a)
            }
            _ => {}
        }
    }
    p.outputs.iter_mut().for_each(|o| *o = f(*o));
}

/// Makes every use of node `from` a use of `to` (`to < from`).
fn redirect(p: &mut Program, from: Id, to: Id) {
    map_ids(p, from + 1, |x| if x == from { to } else { x });
}

/// Inserts `node` at `pos`, renumbering the nodes from `pos` on.
fn insert(p: &mut Program, pos: Id, node: Node) {
    map_ids(p, 0, |x| if x >= pos { x + 1 } else { x });
    p.nodes.insert(pos, node);
}

/// Inserts `leaves` at the front (the last of them the value `x`) and makes
/// every use of node `t` a use of a new node `t + x`.
fn add_leaves(p: &mut Program, t: Id, leaves: &[Node]) {
    for (k, n) in leaves.iter().enumerate() {
        insert(p, k, n.clone());
    }
    let (t, x) = (t + leaves.len(), leaves.len() - 1);
    insert(p, t + 1, Node::Add(t, x));
    map_ids(p, t + 2, |y| if y == t { t + 1 } else { y });
    p.outputs
        .iter_mut()
        .for_each(|o| *o = if *o == t { t + 1 } else { *o });
}

/// A mutation kind: the sites where it applies, and the mutant with the
/// error `check` must give for it.
struct Mutation {
    name: &'static str,
    sites: fn(&KernelProgram, &[bool]) -> Vec<Id>,
    apply: fn(&KernelProgram, Id) -> (KernelProgram, Vec<String>),
}

fn live_sites(kp: &KernelProgram, live: &[bool], pred: fn(&Node) -> bool) -> Vec<Id> {
    (0..kp.program.nodes.len())
        .filter(|&i| live[i] && pred(&kp.program.nodes[i]))
        .collect()
}

/// The angle inputs of a form (θ, φ, ψ), which enter only through sin/cos.
fn angle_inputs(kp: &KernelProgram) -> Vec<usize> {
    match kp.form {
        Form::ThetaPhi => vec![0, 1],
        Form::Euler => vec![0, 1, 2],
        _ => vec![],
    }
}

const MUTATIONS: [Mutation; 8] = [
    Mutation {
        name: "flipped sign (a + b → a − b, a − b → a + b)",
        sites: |kp, live| live_sites(kp, live, |n| matches!(n, Node::Add(..) | Node::Sub(..))),
        apply: |kp, id| {
            let mut m = kp.clone();
            m.program.nodes[id] = match m.program.nodes[id] {
                Node::Add(a, b) => Node::Sub(a, b),
                Node::Sub(a, b) => Node::Add(a, b),
                _ => unreachable!(),
            };
            (m, value_errors(kp, id))
        },
    },
    Mutation {
        name: "flipped sign (−a → a)",
        sites: |kp, live| live_sites(kp, live, |n| matches!(n, Node::Neg(_))),
        apply: |kp, id| {
            let mut m = kp.clone();
            let Node::Neg(a) = m.program.nodes[id] else {
                unreachable!()
            };
            redirect(&mut m.program, id, a);
            (m, value_errors(kp, id))
        },
    },
    Mutation {
        name: "swapped operands (a − b → b − a)",
        sites: |kp, live| live_sites(kp, live, |n| matches!(n, Node::Sub(a, b) if a != b)),
        apply: |kp, id| {
            let mut m = kp.clone();
            let Node::Sub(a, b) = m.program.nodes[id] else {
                unreachable!()
            };
            m.program.nodes[id] = Node::Sub(b, a);
            (m, value_errors(kp, id))
        },
    },
    Mutation {
        name: "dropped term (a ± b → a)",
        sites: |kp, live| live_sites(kp, live, |n| matches!(n, Node::Add(..) | Node::Sub(..))),
        apply: |kp, id| {
            let mut m = kp.clone();
            let (Node::Add(a, _) | Node::Sub(a, _)) = m.program.nodes[id] else {
                unreachable!()
            };
            redirect(&mut m.program, id, a);
            (m, value_errors(kp, id))
        },
    },
    Mutation {
        name: "constant one f32 ulp off (c → c·(1 + 2⁻²³))",
        sites: |kp, live| live_sites(kp, live, |n| matches!(n, Node::Const(c) if !c.c.is_zero())),
        apply: |kp, id| (scale_const(kp, id, 23), value_errors(kp, id)),
    },
    Mutation {
        name: "constant one f64 ulp off (c → c·(1 + 2⁻⁵²)), not in a (q·q)²",
        sites: |kp, live| {
            let mut s = live_sites(kp, live, |n| matches!(n, Node::Const(c) if !c.c.is_zero()));
            // In (q·q)² the constant's 2⁵² enters to the fourth power: exact
            // i128 rationals overflow there (the f32 ulp above covers it).
            if kp.kernel != Kernel::Frame && kp.normalizes {
                s.retain(|&id| !feeds_recip(kp, id));
            }
            s
        },
        apply: |kp, id| (scale_const(kp, id, 52), value_errors(kp, id)),
    },
    Mutation {
        name: "live angle input (v → v + angle)",
        sites: |kp, live| {
            if angle_inputs(kp).is_empty() {
                return vec![];
            }
            live_sites(kp, live, |n| !matches!(n, Node::SinCos { .. }))
        },
        apply: |kp, id| {
            let mut m = kp.clone();
            let angles = angle_inputs(kp);
            let k = angles[id % angles.len()];
            add_leaves(&mut m.program, id, &[Node::Input(k)]);
            let name = &kp.program.inputs[k];
            let want = format!("node 0: the angle input `{name}` is used outside sin/cos");
            (m, vec![want])
        },
    },
    Mutation {
        name: "sin/cos the form does not define (v → v + sin x, sin θ unhalved)",
        sites: |kp, live| live_sites(kp, live, |n| !matches!(n, Node::SinCos { .. })),
        apply: |kp, id| {
            let mut m = kp.clone();
            // θ enters θφ and Euler programs only halved; the other forms have no angle.
            let k = if kp.form == Form::Euler { 1 } else { 0 };
            let leaves = [
                Node::SinCos {
                    input: k,
                    half: false,
                },
                Node::Sin(0),
            ];
            add_leaves(&mut m.program, id, &leaves);
            let name = &kp.program.inputs[k];
            let want = format!("node 1: sin/cos of `{name}` is not an angle of the form");
            (m, vec![want])
        },
    },
];

/// The program with constant `id` multiplied by `1 + 2⁻ᵏ` (one ulp of a
/// `k + 1`-bit significand, or less).
fn scale_const(kp: &KernelProgram, id: Id, k: u32) -> KernelProgram {
    let mut m = kp.clone();
    let Node::Const(c) = &mut m.program.nodes[id] else {
        unreachable!()
    };
    c.c = c.c * Rational::new((1 << k) + 1, 1 << k);
    m
}

/// Whether node `id` feeds a reciprocal.
fn feeds_recip(kp: &KernelProgram, id: Id) -> bool {
    let p = &kp.program;
    let live = p.live();
    (0..p.nodes.len()).any(|n| live[n] && matches!(p.nodes[n], Node::Recip(a) if depends(p, a, id)))
}

#[test]
fn every_mutant_of_every_kernel_is_refused() {
    let v = s2l2_codegen::verified().unwrap_or_else(|e| panic!("{e}"));
    let mut failures = Vec::new();
    let mut counts = vec![(0usize, 0usize); MUTATIONS.len()];
    for kp in &v.kernels {
        // The unmutated program proves.
        check(kp, &v.forms).unwrap_or_else(|e| panic!("{}: {e}", kp.fn_name()));
        let live = kp.program.live();
        for (mi, mu) in MUTATIONS.iter().enumerate() {
            let sites = (mu.sites)(kp, &live);
            if !sites.is_empty() {
                counts[mi].0 += 1;
            }
            for (n, id) in sites.into_iter().enumerate() {
                let (mutant, want) = (mu.apply)(kp, id);
                counts[mi].1 += 1;
                // The proof the build runs (`verified()`) fails too: once per kind and program.
                if n == 0 {
                    let p = prove(&mutant, &v.forms);
                    assert!(!p.holds && !p.ok(), "{}: {} proves", kp.fn_name(), mu.name);
                }
                match check(&mutant, &v.forms) {
                    Err(e) if want.contains(&e) => {}
                    got => failures.push(format!(
                        "{} / {} at node {id} ({:?}): want one of {want:?}, got {got:?}",
                        kp.fn_name(),
                        mu.name,
                        kp.program.nodes[id]
                    )),
                }
            }
        }
    }
    for (mu, (programs, mutants)) in MUTATIONS.iter().zip(&counts) {
        println!("{}: {mutants} mutants in {programs} programs", mu.name);
    }
    assert!(
        failures.is_empty(),
        "{} mutants not refused as expected:\n{}",
        failures.len(),
        failures.join("\n")
    );
    // Each kind applies where it should: sums, constants and sin/cos everywhere,
    // angles in the θφ and Euler programs (sh2, wigner_d2, encode, decode).
    let n = v.kernels.len();
    let angle_programs = v
        .kernels
        .iter()
        .filter(|kp| !angle_inputs(kp).is_empty())
        .count();
    assert_eq!(counts[0].0, n, "a program without a sum");
    assert_eq!(counts[6].0, angle_programs);
    assert_eq!(angle_programs, 7);
    assert_eq!(counts[7].0, n);
    assert!(counts.iter().all(|&(p, _)| p > 0));
}
