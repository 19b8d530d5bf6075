//! Adaptive subdivision of the analysis boxes: a box is bisected (along its
//! widest constrained input, each half contracted to the norm shell) while one of
//! its outputs' bounds exceeds `(1 + tol)` times the largest bound yet found at a
//! single point of the constrained inputs (the boxes' centres): a target no
//! subdivision can beat. Best first (the box whose bound is furthest above the
//! target), up to a depth and a number of evaluations. Every box that is not
//! bisected is kept, so the union of the final boxes always covers the domain and
//! their largest bound is sound whatever the limits cut short.

use super::domain::{above_floor, constrain, Domain};
use super::forward::{Fail, Forward, State};
use super::interval::Interval;
use crate::ir::Id;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The limits of the subdivision.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Refine while a bound exceeds `(1 + tol)` times the point estimate.
    pub tol: f64,
    /// Most bisections of one box of the initial grid.
    pub depth: u32,
    /// Most box evaluations (the initial grid included).
    pub evals: usize,
}

/// The result: per output the largest bound over the final boxes, and the
/// number of boxes evaluated.
pub struct Refined {
    /// Per output.
    pub abs: Vec<f64>,
    /// Boxes evaluated.
    pub evals: usize,
}

/// The bounds of `outputs` over the boxes (`initial`, refined).
pub fn refine(
    fwd: &Forward,
    d: &Domain,
    outputs: &[Id],
    initial: Vec<Vec<Interval>>,
    limits: Limits,
) -> Result<Refined, (Fail, Vec<Interval>)> {
    let split: Vec<usize> = (0..d.inputs.len()).filter(|&i| d.parts[i] > 1).collect();
    let mut states: Vec<State> = Vec::new();
    let mut point = vec![0.0f64; outputs.len()];
    let mut abs = vec![0.0f64; outputs.len()];
    let mut evals = 0;
    let mut eval = |b: &[Interval], point: &mut Vec<f64>| -> Result<Vec<f64>, Fail> {
        // A box that holds no point of the domain needs no bound.
        match fwd.run(b, &mut states) {
            Err(Fail::Outside(_)) => return Ok(vec![0.0; outputs.len()]),
            r => r?,
        }
        let e: Vec<f64> = outputs.iter().map(|&o| states[o].e).collect();
        // The centre of the constrained inputs (a lower target).
        let mut c = b.to_vec();
        for &i in &split {
            c[i] = Interval::point(0.5 * b[i].lo + 0.5 * b[i].hi);
        }
        if above_floor(d, &c) {
            match fwd.run(&c, &mut states) {
                Err(Fail::Outside(_)) => {}
                r => {
                    r?;
                    for (p, &o) in point.iter_mut().zip(outputs) {
                        *p = p.max(states[o].e);
                    }
                }
            }
        }
        Ok(e)
    };
    // (excess over the target, box, bounds, depth), largest excess first.
    struct Item(f64, Vec<Interval>, Vec<f64>, u32);
    impl PartialEq for Item {
        fn eq(&self, o: &Item) -> bool {
            self.0.total_cmp(&o.0) == Ordering::Equal
        }
    }
    impl Eq for Item {}
    impl PartialOrd for Item {
        fn partial_cmp(&self, o: &Item) -> Option<Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Item {
        fn cmp(&self, o: &Item) -> Ordering {
            self.0.total_cmp(&o.0)
        }
    }
    let excess = |e: &[f64], point: &[f64]| {
        e.iter()
            .zip(point)
            .map(|(&x, &p)| {
                if x == 0.0 {
                    0.0
                } else {
                    x / p.max(f64::MIN_POSITIVE)
                }
            })
            .fold(0.0, crate::accuracy::worst)
    };
    let mut heap = BinaryHeap::new();
    let mut first = Vec::new();
    for b in initial {
        let e = eval(&b, &mut point).map_err(|f| (f, b.clone()))?;
        evals += 1;
        first.push((b, e));
    }
    for (b, e) in first {
        heap.push(Item(excess(&e, &point), b, e, 0));
    }
    while let Some(Item(_, b, e, depth)) = heap.pop() {
        // The targets have grown since the box was queued: re-rank it once.
        let x = excess(&e, &point);
        if let Some(top) = heap.peek() {
            if x < top.0 {
                heap.push(Item(x, b, e, depth));
                continue;
            }
        }
        if x <= 1.0 + limits.tol
            || depth >= limits.depth
            || evals + 2 > limits.evals
            || split.is_empty()
        {
            // Done (the largest excess left is below the tolerance) or out of
            // budget: every box left is final.
            for (a, &v) in abs.iter_mut().zip(&e) {
                *a = a.max(v);
            }
            if x <= 1.0 + limits.tol || evals + 2 > limits.evals || split.is_empty() {
                for Item(_, _, e, _) in heap.drain() {
                    for (a, &v) in abs.iter_mut().zip(&e) {
                        *a = a.max(v);
                    }
                }
            }
            continue;
        }
        let &k = split
            .iter()
            .max_by(|&&i, &&j| {
                (b[i].hi - b[i].lo)
                    .partial_cmp(&(b[j].hi - b[j].lo))
                    .expect("finite widths")
            })
            .expect("a constrained input");
        let mid = 0.5 * b[k].lo + 0.5 * b[k].hi;
        for half in [Interval::new(b[k].lo, mid), Interval::new(mid, b[k].hi)] {
            let mut c = b.clone();
            c[k] = half;
            if constrain(d, &mut c).is_none() {
                continue;
            }
            let e = eval(&c, &mut point).map_err(|f| (f, c.clone()))?;
            evals += 1;
            heap.push(Item(excess(&e, &point), c, e, depth + 1));
        }
    }
    Ok(Refined { abs, evals })
}
