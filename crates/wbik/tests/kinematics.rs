//! Kinematics checked against independent computations: closed forms on a hand-checkable
//! chain, finite differences of forward kinematics, a per-link mass-weighted CoM sum, and
//! rigid-motion properties.

use nalgebra::{Isometry3, Matrix3xX, Matrix6xX, Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use wbik::{Data, JointKind, Model, Pose};

const TEST_URDFS: [&str; 4] =
    ["two_link.urdf", "fixed_mid_chain.urdf", "prismatic_continuous.urdf", "branching_tree.urdf"];

fn urdf_path(name: &str) -> String {
    format!("{}/tests/urdf/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn load(name: &str) -> Model {
    Model::from_urdf_file(urdf_path(name)).expect("test URDF loads")
}

/// Deterministic pseudo-random numbers in [-1, 1) (no dependency, reproducible).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

fn random_config(model: &Model, rng: &mut Lcg) -> (Pose, Vec<f64>) {
    let base = Isometry3::from_parts(
        Translation3::new(rng.next(), rng.next(), rng.next() + 1.0),
        UnitQuaternion::from_scaled_axis(Vector3::new(rng.next(), rng.next(), rng.next()) * 1.5),
    );
    let q = model
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
            lo + (hi - lo) * (rng.next() + 1.0) / 2.0
        })
        .collect();
    (base, q)
}

fn all_models() -> Vec<(String, Model)> {
    let mut v: Vec<(String, Model)> = TEST_URDFS.iter().map(|n| (n.to_string(), load(n))).collect();
    v.push(("hrp2c".into(), wbik::builtin::hrp2c().unwrap().model));
    v
}

#[test]
fn two_link_matches_hand_computation() {
    let model = load("two_link.urdf");
    assert_eq!(model.nq(), 2);
    assert_eq!(model.joint_names().collect::<Vec<_>>(), ["shoulder", "elbow"]);
    assert!((model.total_mass() - 4.0).abs() < 1e-15);
    let tip = model.frame_id("tip").unwrap();
    let mut data = Data::new(&model);
    let mut jac = Matrix6xX::zeros(model.nv());
    let mut jcom = Matrix3xX::zeros(model.nv());
    for (t1, t2) in [(0.0, 0.0), (0.3, -0.7), (1.2, 2.0), (-2.5, 0.4)] {
        model.forward_kinematics(&mut data, &Pose::identity(), &[t1, t2]).unwrap();
        let (c1, s1, c12, s12) = (f64::cos(t1), f64::sin(t1), f64::cos(t1 + t2), f64::sin(t1 + t2));
        let p = data.frame_pose(tip).translation.vector;
        let expect = Vector3::new(c1 + 0.5 * c12, s1 + 0.5 * s12, 1.0);
        assert!((p - expect).norm() < 1e-14, "tip {p} vs {expect}");
        let yaw = data.frame_pose(tip).rotation.euler_angles().2;
        assert!((yaw - (t1 + t2)).sin().abs() < 1e-14);
        // CoM: base 2 kg at origin, 1 kg at the upper link's middle, 1 kg a quarter down the lower.
        let com = (Vector3::new(0.5 * c1, 0.5 * s1, 1.0)
            + Vector3::new(c1 + 0.25 * c12, s1 + 0.25 * s12, 1.0))
            / 4.0;
        assert!((data.com() - com).norm() < 1e-14);
        model.frame_jacobian(&data, tip, &mut jac).unwrap();
        let d1 = Vector3::new(-s1 - 0.5 * s12, c1 + 0.5 * c12, 0.0);
        let d2 = Vector3::new(-0.5 * s12, 0.5 * c12, 0.0);
        assert!((jac.fixed_view::<3, 1>(0, 6) - d1).norm() < 1e-14);
        assert!((jac.fixed_view::<3, 1>(0, 7) - d2).norm() < 1e-14);
        assert!((jac.fixed_view::<3, 1>(3, 6) - Vector3::z()).norm() < 1e-14);
        model.com_jacobian(&data, &mut jcom).unwrap();
        let dc1 = (Vector3::new(-0.5 * s1, 0.5 * c1, 0.0)
            + Vector3::new(-s1 - 0.25 * s12, c1 + 0.25 * c12, 0.0))
            / 4.0;
        let dc2 = Vector3::new(-0.25 * s12, 0.25 * c12, 0.0) / 4.0;
        assert!((jcom.fixed_view::<3, 1>(0, 6) - dc1).norm() < 1e-14);
        assert!((jcom.fixed_view::<3, 1>(0, 7) - dc2).norm() < 1e-14);
    }
}

/// World pose of every frame after moving along generalised velocity direction `k` by `h`.
fn perturbed(model: &Model, base: &Pose, q: &[f64], k: usize, h: f64) -> (Vec<Pose>, Vector3<f64>) {
    let mut v = vec![0.0; model.nv()];
    v[k] = 1.0;
    let (mut b, mut qq) = (*base, q.to_vec());
    model.integrate(&mut b, &mut qq, &v, h).unwrap();
    let mut data = Data::new(model);
    model.forward_kinematics(&mut data, &b, &qq).unwrap();
    (data.frame_poses().to_vec(), data.com())
}

#[test]
fn jacobians_match_finite_differences() {
    let h = 1e-6;
    let mut rng = Lcg(7);
    for (name, model) in all_models() {
        let mut data = Data::new(&model);
        let mut jac = Matrix6xX::zeros(model.nv());
        let mut jcom = Matrix3xX::zeros(model.nv());
        for _ in 0..5 {
            let (base, q) = random_config(&model, &mut rng);
            model.forward_kinematics(&mut data, &base, &q).unwrap();
            let fd: Vec<_> = (0..model.nv())
                .map(|k| (perturbed(&model, &base, &q, k, h), perturbed(&model, &base, &q, k, -h)))
                .collect();
            model.com_jacobian(&data, &mut jcom).unwrap();
            for (k, ((_, cp), (_, cm))) in fd.iter().enumerate() {
                let col = (cp - cm) / (2.0 * h);
                let err = (jcom.column(k) - col).norm();
                assert!(err < 1e-7, "{name}: CoM Jacobian column {k} off by {err}");
            }
            for f in 0..model.frames().len() {
                let id = wbik::FrameId(f);
                model.frame_jacobian(&data, id, &mut jac).unwrap();
                for (k, ((pp, _), (pm, _))) in fd.iter().enumerate() {
                    let lin = (pp[f].translation.vector - pm[f].translation.vector) / (2.0 * h);
                    let ang = (pp[f].rotation * pm[f].rotation.inverse()).scaled_axis() / (2.0 * h);
                    let el = (jac.fixed_view::<3, 1>(0, k) - lin).norm();
                    let ea = (jac.fixed_view::<3, 1>(3, k) - ang).norm();
                    assert!(
                        el < 1e-7 && ea < 1e-7,
                        "{name}: frame {} column {k}: linear {el}, angular {ea}",
                        model.frames()[f].name
                    );
                }
            }
        }
    }
}

#[test]
fn com_equals_mass_weighted_sum_of_link_coms() {
    let mut rng = Lcg(11);
    for (name, model) in all_models() {
        let text = if name == "hrp2c" {
            wbik::builtin::HRP2C_URDF.to_string()
        } else {
            std::fs::read_to_string(urdf_path(&name)).unwrap()
        };
        let robot = urdf_rs::read_from_string(&text).unwrap();
        let mut data = Data::new(&model);
        for _ in 0..5 {
            let (base, q) = random_config(&model, &mut rng);
            model.forward_kinematics(&mut data, &base, &q).unwrap();
            let (mut m, mut mc) = (0.0, Vector3::zeros());
            for link in &robot.links {
                let pose = data.frame_pose(model.frame_id(&link.name).unwrap());
                let [x, y, z] = link.inertial.origin.xyz.0;
                let c = pose * Point3::new(x, y, z);
                m += link.inertial.mass.value;
                mc += c.coords * link.inertial.mass.value;
            }
            assert!((m - model.total_mass()).abs() < 1e-12 * m, "{name}: mass");
            let err = (data.com() - mc / m).norm();
            assert!(err < 1e-12, "{name}: CoM differs by {err}");
        }
    }
}

#[test]
fn fixed_links_merge_into_parent_bodies_and_keep_their_frames() {
    let model = load("fixed_mid_chain.urdf");
    // pelvis, a(+b_bracket+b), c(+d_sensor+e_tool), g: 3 actuated joints, 4 bodies.
    assert_eq!(model.nq(), 3);
    assert_eq!(model.bodies().len(), 4);
    assert_eq!(model.frames().len(), 8);
    let body_a = &model.bodies()[1];
    assert!((body_a.mass - (1.5 + 0.7 + 2.0)).abs() < 1e-12);
    let e_tool = model.frame_id("e_tool").unwrap();
    assert_eq!(model.frames()[e_tool.0].body, 2);
    assert_eq!(model.support(e_tool), &[0, 1]);
    // Merged inertia: the body's rotational inertia about its CoM, checked by a second route
    // (each link's inertia carried to the CoM, from the URDF directly).
    let robot = urdf_rs::read_file(urdf_path("fixed_mid_chain.urdf")).unwrap();
    let mut data = Data::new(&model);
    model.forward_kinematics(&mut data, &Pose::identity(), &[0.0; 3]).unwrap();
    let body_pose = *data.body_pose(1);
    let mut inertia_world = nalgebra::Matrix3::zeros();
    let com_world = body_pose * Point3::from(body_a.com);
    for name in ["a", "b_bracket", "b"] {
        let link = robot.links.iter().find(|l| l.name == name).unwrap();
        let fp = data.frame_pose(model.frame_id(name).unwrap());
        let o = &link.inertial.origin;
        let local = Isometry3::from_parts(
            Translation3::new(o.xyz.0[0], o.xyz.0[1], o.xyz.0[2]),
            UnitQuaternion::from_euler_angles(o.rpy.0[0], o.rpy.0[1], o.rpy.0[2]),
        );
        let w = fp * local;
        let i = &link.inertial.inertia;
        let il =
            nalgebra::Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
        let r = w.rotation.to_rotation_matrix();
        let d = w.translation.vector - com_world.coords;
        let m = link.inertial.mass.value;
        inertia_world += r.matrix() * il * r.matrix().transpose()
            + (nalgebra::Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m;
    }
    let r = body_pose.rotation.to_rotation_matrix();
    let ours = r.matrix() * body_a.inertia * r.matrix().transpose();
    assert!((ours - inertia_world).norm() < 1e-12, "{ours} vs {inertia_world}");
}

#[test]
fn joint_kinds_and_limits_are_read() {
    let model = load("prismatic_continuous.urdf");
    let kinds: Vec<JointKind> = model.joints().iter().map(|j| j.kind).collect();
    assert_eq!(
        kinds,
        [JointKind::Prismatic, JointKind::Continuous, JointKind::Revolute, JointKind::Prismatic]
    );
    let wheel = &model.joints()[model.joint_index("wheel_spin").unwrap()];
    assert!(wheel.limits.lower.is_infinite() && wheel.limits.upper.is_infinite());
    let slide = &model.joints()[0];
    assert!((slide.axis.into_inner() - Vector3::new(1.0, 1.0, 0.0).normalize()).norm() < 1e-15);
    // A prismatic joint moves its child along the axis, in the parent's rotated frame.
    let mut data = Data::new(&model);
    let carriage = model.frame_id("carriage").unwrap();
    model.forward_kinematics(&mut data, &Pose::identity(), &[0.0; 4]).unwrap();
    let p0 = data.frame_pose(carriage).translation.vector;
    model.forward_kinematics(&mut data, &Pose::identity(), &[0.2, 0.0, 0.0, 0.0]).unwrap();
    let p1 = data.frame_pose(carriage).translation.vector;
    let dir =
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3) * Vector3::new(1.0, 1.0, 0.0).normalize();
    assert!((p1 - p0 - dir * 0.2).norm() < 1e-15);
}

#[test]
fn actuated_order_is_file_order_when_topological_else_parents_first() {
    let model = load("branching_tree.urdf");
    let text = std::fs::read_to_string(urdf_path("branching_tree.urdf")).unwrap();
    let robot = urdf_rs::read_from_string(&text).unwrap();
    let file_order: Vec<&str> = robot
        .joints
        .iter()
        .filter(|j| j.joint_type != urdf_rs::JointType::Fixed)
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(model.joint_names().collect::<Vec<_>>(), file_order);
    assert_eq!(model.nq(), 62);
    // Reverse the joint list: the loader still puts every parent before its children.
    let mut reversed = robot.clone();
    reversed.joints.reverse();
    let rev = Model::from_urdf(&reversed).unwrap();
    for (i, j) in rev.joints().iter().enumerate() {
        assert!(j.parent <= i, "joint {} placed before its parent body", j.name);
    }
    assert_eq!(rev.nq(), 62);
    let mut a = Data::new(&model);
    let mut b = Data::new(&rev);
    let mut rng = Lcg(3);
    let (base, q) = random_config(&model, &mut rng);
    let q_rev: Vec<f64> = rev.joint_names().map(|n| q[model.joint_index(n).unwrap()]).collect();
    model.forward_kinematics(&mut a, &base, &q).unwrap();
    rev.forward_kinematics(&mut b, &base, &q_rev).unwrap();
    for f in model.frames() {
        let pa = a.frame_pose(model.frame_id(&f.name).unwrap());
        let pb = b.frame_pose(rev.frame_id(&f.name).unwrap());
        assert!((pa.translation.vector - pb.translation.vector).norm() < 1e-12);
    }
}

#[test]
fn integrate_stays_on_se3() {
    let model = load("two_link.urdf");
    let mut base = Pose::identity();
    let mut q = vec![0.0, 0.0];
    let v = [0.1, 0.0, 0.0, 0.0, 0.0, 1.0, 0.5, -0.5];
    for _ in 0..1000 {
        model.integrate(&mut base, &mut q, &v, 0.005).unwrap();
    }
    // Pure rotation about z at 1 rad/s for 5 s, translation 0.1 m/s along x.
    assert!((base.rotation.angle() - (5.0f64 - 2.0 * std::f64::consts::PI).abs()).abs() < 1e-9);
    assert!((base.translation.vector - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-12);
    assert!((base.rotation.norm() - 1.0).abs() < 1e-12);
    assert!((q[0] - 2.5).abs() < 1e-12);
    assert!(model.integrate(&mut base, &mut q, &[f64::NAN; 8], 0.005).is_err());
    assert!((q[0] - 2.5).abs() < 1e-12, "a refused step leaves q unchanged");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Moving the base by T moves every frame and the CoM rigidly by T.
    #[test]
    fn base_transform_moves_everything_rigidly(
        seed in 0u64..10_000,
        tx in -2.0..2.0f64, ty in -2.0..2.0f64, tz in -2.0..2.0f64,
        rx in -3.0..3.0f64, ry in -3.0..3.0f64, rz in -3.0..3.0f64,
        which in 0usize..4,
    ) {
        let model = load(TEST_URDFS[which]);
        let mut rng = Lcg(seed);
        let (base, q) = random_config(&model, &mut rng);
        let t = Isometry3::from_parts(
            Translation3::new(tx, ty, tz),
            UnitQuaternion::from_scaled_axis(Vector3::new(rx, ry, rz)),
        );
        let mut a = Data::new(&model);
        let mut b = Data::new(&model);
        model.forward_kinematics(&mut a, &base, &q).unwrap();
        model.forward_kinematics(&mut b, &(t * base), &q).unwrap();
        for (pa, pb) in a.frame_poses().iter().zip(b.frame_poses()) {
            let moved = t * pa;
            prop_assert!((moved.translation.vector - pb.translation.vector).norm() < 1e-12);
            prop_assert!(moved.rotation.angle_to(&pb.rotation) < 1e-12);
        }
        let com_moved = t * Point3::from(a.com());
        prop_assert!((com_moved.coords - b.com()).norm() < 1e-12);
    }

    /// Joint motion never changes link-to-link distances inside a body.
    #[test]
    fn frames_on_one_body_stay_rigid(seed in 0u64..10_000) {
        let model = load("fixed_mid_chain.urdf");
        let mut rng = Lcg(seed);
        let (base, q) = random_config(&model, &mut rng);
        let mut d = Data::new(&model);
        model.forward_kinematics(&mut d, &base, &q).unwrap();
        let dist = |d: &Data, a: &str, b: &str| {
            (d.frame_pose(model.frame_id(a).unwrap()).translation.vector
                - d.frame_pose(model.frame_id(b).unwrap()).translation.vector)
                .norm()
        };
        let mut z = Data::new(&model);
        model.forward_kinematics(&mut z, &Pose::identity(), &[0.0; 3]).unwrap();
        prop_assert!((dist(&d, "c", "e_tool") - dist(&z, "c", "e_tool")).abs() < 1e-12);
        prop_assert!((dist(&d, "a", "b") - dist(&z, "a", "b")).abs() < 1e-12);
    }
}
