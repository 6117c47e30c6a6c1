//! The hierarchy against an independent brute-force solver on a small problem: a three-link
//! arm on a floating base (base held by the top level), the tip pulled far away against tight
//! velocity limits, a posture below. The reference enumerates every joint's bound state
//! (free, at lower, at upper) per level, solves each equality-constrained least-squares
//! problem by its KKT system, and keeps the best feasible one: exact, and sharing no code with
//! the library's null-space or Clarabel paths.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Matrix6xX, Vector3};
use wbik::ik::{IkSettings, Method, Task, WholeBodyIk};
use wbik::{Data, Model, Pose};

const DAMPING: [f64; 3] = [1e-3, 0.05, 1e-2];
const GAIN: f64 = 20.0;

struct Level {
    a: DMatrix<f64>,
    b: DVector<f64>,
    mu: f64,
}

/// Lexicographic solve by enumeration of active bounds; damping metric `diag(w)`.
fn brute_force(levels: &[Level], lb: &[f64], ub: &[f64], w: &[f64]) -> DVector<f64> {
    let n = levels[0].a.ncols();
    let nj = n - 6;
    let wm = DMatrix::from_diagonal(&DVector::from_column_slice(w));
    let mut fixed: Vec<(DVector<f64>, f64)> = Vec::new();
    let mut prev = DVector::zeros(n);
    for lev in levels {
        let h = lev.a.transpose() * &lev.a + &wm * lev.mu.powi(2);
        let g = lev.a.transpose() * &lev.b + &wm * &prev * lev.mu.powi(2);
        let mut best: Option<(f64, DVector<f64>)> = None;
        for combo in 0..3usize.pow(nj as u32) {
            let state: Vec<usize> = (0..nj).map(|j| combo / 3usize.pow(j as u32) % 3).collect();
            let mut rows: Vec<(DVector<f64>, f64)> = fixed.clone();
            for (j, &s) in state.iter().enumerate() {
                if s > 0 {
                    let mut r = DVector::zeros(n);
                    r[6 + j] = 1.0;
                    rows.push((r, if s == 1 { lb[6 + j] } else { ub[6 + j] }));
                }
            }
            let m = rows.len();
            let mut kkt = DMatrix::zeros(n + m, n + m);
            kkt.view_mut((0, 0), (n, n)).copy_from(&h);
            let mut rhs = DVector::zeros(n + m);
            rhs.rows_mut(0, n).copy_from(&g);
            for (k, (r, c)) in rows.iter().enumerate() {
                for j in 0..n {
                    kkt[(n + k, j)] = r[j];
                    kkt[(j, n + k)] = r[j];
                }
                rhs[n + k] = *c;
            }
            // Rank-deficient constraint sets (redundant rows) are solved in the least-squares
            // sense and then checked.
            let Ok(sol) = kkt.clone().svd(true, true).solve(&rhs, 1e-12) else { continue };
            if (&kkt * &sol - &rhs).amax() > 1e-9 {
                continue;
            }
            let v = sol.rows(0, n).into_owned();
            if (0..nj).any(|j| v[6 + j] < lb[6 + j] - 1e-10 || v[6 + j] > ub[6 + j] + 1e-10) {
                continue;
            }
            let d = &v - &prev;
            let f = (&lev.a * &v - &lev.b).norm_squared() + lev.mu.powi(2) * d.dot(&(&wm * &d));
            if best.as_ref().is_none_or(|(bf, _)| f < *bf - 1e-15) {
                best = Some((f, v));
            }
        }
        let v = best.expect("some active set is feasible").1;
        for r in 0..lev.a.nrows() {
            let row = lev.a.row(r).transpose();
            let c = row.dot(&v);
            fixed.push((row, c));
        }
        prev = v;
    }
    prev
}

#[test]
fn hierarchy_matches_brute_force_enumeration() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/urdf/three_link.urdf");
    let model = Arc::new(Model::from_urdf_file(path).unwrap());
    let settings = IkSettings::default();
    let (dt, xi) = (settings.dt, settings.limit_gain);
    let base_id = model.frame_id("base").unwrap();
    let tip_id = model.frame_id("tip").unwrap();
    let mut data = Data::new(&model);
    let mut jac = Matrix6xX::zeros(model.nv());
    let mut compared = 0;
    let mut bounded = 0;
    for (case, (q, target, posture)) in [
        ([0.0, 0.3, -0.8], Vector3::new(1.5, 0.8, 1.2), [0.5, 0.0, -1.0]),
        ([0.4, -0.2, -1.5], Vector3::new(-0.2, 0.9, 0.1), [0.0, 0.5, -0.5]),
        ([-1.0, 1.0, -0.2], Vector3::new(0.5, -0.5, 0.6), [1.0, -1.0, -2.0]),
        ([0.1, 0.05, 0.05], Vector3::new(0.72, 0.05, 0.38), [0.1, 0.05, 0.05]),
        ([1.9, -1.45, -2.4], Vector3::new(0.0, 0.0, 2.0), [2.5, 1.0, 0.5]),
    ]
    .into_iter()
    .enumerate()
    {
        let base = Pose::translation(0.1, -0.2, 0.3);
        let mut ik = WholeBodyIk::new(
            model.clone(),
            IkSettings { method: Method::NullSpace, ..settings.clone() },
        )
        .unwrap();
        let l0 = ik.add_level(DAMPING[0]).unwrap();
        let l1 = ik.add_level(DAMPING[1]).unwrap();
        let l2 = ik.add_level(DAMPING[2]).unwrap();
        ik.add_task(l0, Task::frame_pose(base_id, base).with_gain(GAIN)).unwrap();
        ik.add_task(l1, Task::frame_position(tip_id, target).with_gain(GAIN)).unwrap();
        ik.add_task(l2, Task::posture(posture.to_vec()).with_gain(GAIN)).unwrap();
        // Odd cases use a non-uniform damping metric (the paper stack's arm weighting).
        let w: Vec<f64> = if case % 2 == 1 {
            vec![1.0, 2.0, 1.0, 3.0, 1.0, 0.5, 1.0, 4.0, 9.0]
        } else {
            vec![1.0; 9]
        };
        ik.set_velocity_weights(&w).unwrap();
        ik.solve(&base, &q).unwrap();
        let v_ik = DVector::from_column_slice(ik.velocity());

        // The same levels, built from the public kinematics only.
        model.forward_kinematics(&mut data, &base, &q).unwrap();
        model.frame_jacobian(&data, base_id, &mut jac).unwrap();
        let a0 = DMatrix::from_fn(6, 9, |r, c| jac[(r, c)]);
        let b0 = DVector::zeros(6);
        model.frame_jacobian(&data, tip_id, &mut jac).unwrap();
        let a1 = DMatrix::from_fn(3, 9, |r, c| jac[(r, c)]);
        let b1 = (target - data.frame_pose(tip_id).translation.vector) * GAIN;
        let a2 = DMatrix::from_fn(3, 9, |r, c| if c == 6 + r { 1.0 } else { 0.0 });
        let b2 = DVector::from_fn(3, |r, _| (posture[r] - q[r]) * GAIN);
        let b1 = DVector::from_column_slice(b1.as_slice());
        let (mut lb, mut ub) = (vec![f64::NEG_INFINITY; 9], vec![f64::INFINITY; 9]);
        for (j, joint) in model.joints().iter().enumerate() {
            let l = joint.limits;
            lb[6 + j] = (-l.velocity).max(xi * (l.lower - q[j]) / dt);
            ub[6 + j] = l.velocity.min(xi * (l.upper - q[j]) / dt);
        }
        let levels = [
            Level { a: a0, b: b0, mu: DAMPING[0] },
            Level { a: a1, b: b1, mu: DAMPING[1] },
            Level { a: a2, b: b2, mu: DAMPING[2] },
        ];
        let v_ref = brute_force(&levels, &lb, &ub, &w);
        let err = (&v_ik - &v_ref).amax();
        println!("case {case}: |v| {:.3}, error {err:.2e}", v_ref.amax());
        assert!(err < 1e-8, "case {case}: IK {v_ik} vs brute force {v_ref}");
        compared += 1;
        if ik.reports().iter().any(|r| r.constrained) {
            bounded += 1;
        }
        // The reference path agrees too.
        ik.set_method(Method::Clarabel);
        ik.solve(&base, &q).unwrap();
        let v_cl = DVector::from_column_slice(ik.velocity());
        assert!((&v_cl - &v_ref).amax() < 1e-6, "case {case}: Clarabel path {v_cl}");
    }
    assert_eq!(compared, 5);
    assert!(bounded >= 3, "most cases have active bounds ({bounded})");
}
