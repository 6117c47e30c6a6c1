//! The QP solver against brute-force enumeration of active sets.

use super::*;
use nalgebra::{DMatrix, DVector};

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

/// Exact solution by enumerating active sets (small problems only): for each subset of
/// inequality rows held as equalities, solve the KKT system; keep the feasible one with
/// the lowest objective.
fn brute_force(qp: &DenseQp) -> DVector<f64> {
    let n = qp.n;
    let p = DMatrix::from_column_slice(n, n, &qp.p);
    let q = DVector::from_column_slice(&qp.q);
    let neq = qp.e.len();
    let nin = qp.h.len();
    let mut best: Option<(f64, DVector<f64>)> = None;
    for mask in 0u32..(1 << nin) {
        let act: Vec<usize> = (0..nin).filter(|i| mask >> i & 1 == 1).collect();
        let m = neq + act.len();
        let mut kkt = DMatrix::zeros(n + m, n + m);
        let mut rhs = DVector::zeros(n + m);
        kkt.view_mut((0, 0), (n, n)).copy_from(&p);
        rhs.rows_mut(0, n).copy_from(&(-&q));
        let mut put = |r: usize, row: &[f64], b: f64| {
            for j in 0..n {
                kkt[(n + r, j)] = row[j];
                kkt[(j, n + r)] = row[j];
            }
            rhs[n + r] = b;
        };
        for k in 0..neq {
            put(k, &qp.eq[k * n..(k + 1) * n], qp.e[k]);
        }
        for (r, &k) in act.iter().enumerate() {
            put(neq + r, &qp.g[k * n..(k + 1) * n], qp.h[k]);
        }
        let Some(sol) = kkt.clone().lu().solve(&rhs) else { continue };
        if (&kkt * &sol - &rhs).amax() > 1e-9 {
            continue; // singular KKT: this active set has no unique point
        }
        let x = sol.rows(0, n).into_owned();
        let feasible = (0..nin).all(|k| {
            let gx: f64 = (0..n).map(|j| qp.g[k * n + j] * x[j]).sum();
            gx <= qp.h[k] + 1e-9
        });
        if feasible {
            let f = 0.5 * x.dot(&(&p * &x)) + q.dot(&x);
            if best.as_ref().is_none_or(|(bf, _)| f < *bf) {
                best = Some((f, x));
            }
        }
    }
    best.expect("a feasible active set").1
}

#[test]
fn least_distance_form_matches_active_set_enumeration() {
    let mut seed = 3;
    let mut cache = QpCache::new(&QpSettings::default());
    let mut worst: f64 = 0.0;
    for case in 0..40 {
        let n = 2 + case % 5;
        let nin = 1 + case % 6;
        let neq = case % 3 % n.min(2);
        let mut qp = DenseQp::default();
        qp.reset(n);
        // Ill-conditioned SPD P: curvatures from 1e-6 to 1, as in a damped IK level.
        let a = DMatrix::from_fn(n, n, |_, _| lcg(&mut seed));
        let (qr_q, _) = a.qr().unpack();
        let diag = DVector::from_fn(n, |i, _| 10f64.powf(-6.0 * i as f64 / (n - 1) as f64));
        let p = &qr_q * DMatrix::from_diagonal(&diag) * qr_q.transpose();
        qp.p.copy_from_slice(p.as_slice());
        // q = −P x*: the unconstrained optimum x* is O(1), as a damped IK level's is.
        let xs = DVector::from_fn(n, |_, _| 3.0 * lcg(&mut seed));
        let qv = -(&p * &xs);
        qp.q.copy_from_slice(qv.as_slice());
        for _ in 0..neq {
            qp.eq.extend((0..n).map(|_| lcg(&mut seed)));
            qp.e.push(0.2 * lcg(&mut seed));
        }
        for _ in 0..nin {
            qp.g.extend((0..n).map(|_| lcg(&mut seed)));
            qp.h.push(0.5 + 0.5 * lcg(&mut seed));
        }
        // Keep the problem feasible: start from a point satisfying the equalities.
        let mut x = vec![0.0; n];
        cache.solve(&qp, &mut x).unwrap();
        let exact = brute_force(&qp);
        let err = (0..n).map(|i| (x[i] - exact[i]).abs()).fold(0.0, f64::max);
        // The Clarabel route (the fallback), polished, on the same problem.
        let mut y = vec![0.0; n];
        cache.clarabel_only = true;
        cache.solve(&qp, &mut y).unwrap();
        cache.clarabel_only = false;
        let err = (0..n).map(|i| (y[i] - exact[i]).abs()).fold(err, f64::max);
        let scale = exact.amax().max(1.0);
        worst = worst.max(err / scale);
    }
    assert!(worst < 1e-8, "worst relative error {worst}");
}
