//! The built-in HRP-2-class model against HRP-2's published figures (see models/README.md).

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use wbik::{Data, Model, Pose, builtin};

fn half_sitting() -> (wbik::Robot, Data, Pose, Vec<f64>) {
    let robot = builtin::hrp2c().unwrap();
    let (base, q) = robot.config.half_sitting(&robot.model).unwrap();
    let mut data = Data::new(&robot.model);
    robot.model.forward_kinematics(&mut data, &base, &q).unwrap();
    (robot, data, base, q)
}

fn within(value: f64, published: f64, rel: f64) -> bool {
    ((value - published) / published).abs() <= rel
}

#[test]
fn thirty_joints_in_hrp2_order() {
    let robot = builtin::hrp2c().unwrap();
    let names: Vec<&str> = robot.model.joint_names().collect();
    let mut expect = Vec::new();
    for (chain, n) in
        [("RLEG", 6), ("LLEG", 6), ("CHEST", 2), ("HEAD", 2), ("RARM", 7), ("LARM", 7)]
    {
        for k in 0..n {
            expect.push(format!("{chain}_JOINT{k}"));
        }
    }
    assert_eq!(names, expect);
    assert_eq!(robot.model.nq(), 30);
    assert_eq!(robot.model.bodies()[0].name, "BODY");
}

#[test]
fn totals_match_published_figures() {
    let (robot, data, base, _) = half_sitting();
    let m = &robot.model;
    // Mass about 58 kg [Kaneko 2004].
    assert!(within(m.total_mass(), 58.0, 0.03), "mass {}", m.total_mass());
    // Waist 0.6487 m above the ground in half-sitting.
    assert!((base.translation.z - 0.6487).abs() < 1e-3, "waist {}", base.translation.z);
    // CoM about 0.81 m (z_c 0.814 m of HRP-2's pattern generator), over the feet.
    let com = data.com();
    assert!(within(com.z, 0.814, 0.02), "CoM height {}", com.z);
    assert!(com.x.abs() < 0.01 && com.y.abs() < 1e-9, "CoM over the feet centre: {com}");
    // Feet about 0.19 m apart, flat on the ground.
    let (l, r) = robot.config.sole_ids(m).unwrap();
    let (pl, pr) = (data.frame_pose(l), data.frame_pose(r));
    let spacing = (pl.translation.vector - pr.translation.vector).norm();
    assert!((spacing - 0.19).abs() < 0.005, "feet {spacing}");
    for p in [pl, pr] {
        assert!(p.translation.z.abs() < 1e-12);
        assert!(p.rotation.angle() < 1e-12, "soles flat and facing x");
    }
    assert!(pl.translation.y > 0.0, "left foot on the left (+y)");
    // Chest joint 0.3507 m above the waist, head joint 0.2973 m above the chest.
    let chest = data.frame_pose(m.frame_id("CHEST_LINK0").unwrap()).translation.vector;
    let head = data.frame_pose(m.frame_id("HEAD_LINK0").unwrap()).translation.vector;
    assert!((chest - base.translation.vector - Vector3::new(0.032, 0.0, 0.3507)).norm() < 1e-9);
    assert!((head - chest - Vector3::new(-0.007, 0.0, 0.2973)).norm() < 1e-9);
}

#[test]
fn height_is_about_1_54_m() {
    // The top of the collision geometry, straight legs (q = 0) and half-sitting bracket 1.54 m.
    let robot = builtin::hrp2c().unwrap();
    let urdf = urdf_rs::read_from_string(builtin::HRP2C_URDF).unwrap();
    let top = |q: &[f64]| {
        let mut data = Data::new(&robot.model);
        robot.model.forward_kinematics(&mut data, &Pose::identity(), q).unwrap();
        let (mut hi, mut lo) = (f64::MIN, f64::MAX);
        for link in &urdf.links {
            let frame = data.frame_pose(robot.model.frame_id(&link.name).unwrap());
            for c in &link.collision {
                if let urdf_rs::Geometry::Box { size } = &c.geometry {
                    let o = &c.origin;
                    let local = Isometry3::from_parts(
                        Translation3::new(o.xyz.0[0], o.xyz.0[1], o.xyz.0[2]),
                        UnitQuaternion::from_euler_angles(o.rpy.0[0], o.rpy.0[1], o.rpy.0[2]),
                    );
                    for corner in 0..8 {
                        let s = |k: usize| if corner >> k & 1 == 1 { 0.5 } else { -0.5 };
                        let p = frame
                            * local
                            * Point3::new(s(0) * size.0[0], s(1) * size.0[1], s(2) * size.0[2]);
                        hi = hi.max(p.z);
                        lo = lo.min(p.z);
                    }
                }
            }
        }
        hi - lo
    };
    let straight = top(&vec![0.0; robot.model.nq()]);
    let hs = top(&robot.config.half_sitting_q(&robot.model).unwrap());
    assert!(hs < 1.54 && 1.54 < straight, "half-sitting {hs}, straight {straight}");
    assert!(within(hs, 1.54, 0.03) && within(straight, 1.54, 0.03));
}

#[test]
fn half_sitting_is_inside_every_limit() {
    let robot = builtin::hrp2c().unwrap();
    let q = robot.config.half_sitting_q(&robot.model).unwrap();
    for (j, v) in robot.model.joints().iter().zip(&q) {
        assert!(j.limits.lower + 0.05 < *v && *v < j.limits.upper - 0.05, "{}", j.name);
        assert!(j.limits.velocity.is_finite() && j.limits.effort.is_finite(), "{}", j.name);
    }
}

#[test]
fn config_file_on_disk_loads_the_same_robot() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/hrp2c/hrp2c.toml");
    let a = wbik::Robot::load(path).unwrap();
    let b = builtin::hrp2c().unwrap();
    assert_eq!(a.model.nq(), b.model.nq());
    assert_eq!(a.urdf, b.urdf);
    assert_eq!(a.config.frames, b.config.frames);
    let m2 = Model::from_urdf_file(&a.config.urdf).unwrap();
    assert_eq!(m2.total_mass(), b.model.total_mass());
}
