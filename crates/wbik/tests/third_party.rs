//! Third-party humanoids (PyPI example-robot-data 6.0.0) load as in Pinocchio, and their
//! kinematics agree with a forward kinematics written here straight from the XML.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use wbik::{Data, InertiaFault, Model, Pose};

#[path = "../../urdf_load/tests/support/robot_data.rs"]
mod data;

/// A `<joint>` as this test reads it.
struct XmlJoint {
    name: String,
    kind: String,
    parent: String,
    child: String,
    origin: Isometry3<f64>,
    axis: Vector3<f64>,
    /// The `<mimic>` offset, when the joint has one.
    mimic: Option<f64>,
}

/// What this test reads of a URDF itself (xml-rs events, no urdf-rs).
#[derive(Default)]
struct Xml {
    joints: Vec<XmlJoint>,
    /// link name → (mass, centre of mass in the link frame).
    links: BTreeMap<String, (f64, Vector3<f64>)>,
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace().map(|x| x.parse().unwrap()).collect()
}

fn origin(attrs: &[xml::attribute::OwnedAttribute]) -> Isometry3<f64> {
    let get = |k: &str| attrs.iter().find(|a| a.name.local_name == k).map(|a| numbers(&a.value));
    let xyz = get("xyz").unwrap_or(vec![0.0; 3]);
    let rpy = get("rpy").unwrap_or(vec![0.0; 3]);
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

fn read_xml(text: &str) -> Xml {
    use xml::reader::{EventReader, XmlEvent};
    let mut out = Xml::default();
    let mut path: Vec<String> = Vec::new();
    let mut cur_name = String::new();
    for e in EventReader::new(text.as_bytes()) {
        match e.unwrap() {
            XmlEvent::StartElement { name, attributes, .. } => {
                let tag = name.local_name;
                path.push(tag.clone());
                let attr = |k: &str| {
                    attributes.iter().find(|a| a.name.local_name == k).map(|a| a.value.clone())
                };
                let p: Vec<&str> = path.iter().map(String::as_str).collect();
                match p[1..] {
                    ["joint"] => {
                        cur_name = attr("name").unwrap();
                        out.joints.push(XmlJoint {
                            name: cur_name.clone(),
                            kind: attr("type").unwrap(),
                            parent: String::new(),
                            child: String::new(),
                            origin: Isometry3::identity(),
                            axis: Vector3::x(),
                            mimic: None,
                        });
                    }
                    ["link"] => {
                        cur_name = attr("name").unwrap();
                        out.links.insert(cur_name.clone(), (0.0, Vector3::zeros()));
                    }
                    ["joint", x] => {
                        let j = out.joints.last_mut().unwrap();
                        match x {
                            "parent" => j.parent = attr("link").unwrap(),
                            "child" => j.child = attr("link").unwrap(),
                            "origin" => j.origin = origin(&attributes),
                            "axis" => j.axis = Vector3::from_vec(numbers(&attr("xyz").unwrap())),
                            "mimic" => {
                                j.mimic = Some(attr("offset").map_or(0.0, |o| o.parse().unwrap()))
                            }
                            _ => {}
                        }
                    }
                    ["link", "inertial", "origin"] => {
                        out.links.get_mut(&cur_name).unwrap().1 =
                            origin(&attributes).translation.vector;
                    }
                    ["link", "inertial", "mass"] => {
                        out.links.get_mut(&cur_name).unwrap().0 =
                            attr("value").unwrap().parse().unwrap();
                    }
                    _ => {}
                }
            }
            XmlEvent::EndElement { .. } => {
                path.pop();
            }
            _ => {}
        }
    }
    out
}

/// World pose of every link with the base (root link) at `base` and the movable joints at
/// `q` by name; a joint with `<mimic>` sits at its offset (the documented lock).
fn xml_fk(x: &Xml, base: &Pose, q: &BTreeMap<String, f64>) -> BTreeMap<String, Pose> {
    let children: Vec<&str> = x.joints.iter().map(|j| j.child.as_str()).collect();
    let root = x.links.keys().find(|l| !children.contains(&l.as_str())).unwrap();
    let mut pose = BTreeMap::from([(root.clone(), *base)]);
    while pose.len() < x.links.len() {
        for j in &x.joints {
            if pose.contains_key(&j.child) || !pose.contains_key(&j.parent) {
                continue;
            }
            let a = Unit::new_normalize(j.axis);
            let v = j.mimic.unwrap_or_else(|| q.get(&j.name).copied().unwrap_or(0.0));
            let motion = match j.kind.as_str() {
                "fixed" => Isometry3::identity(),
                "prismatic" => Isometry3::translation(a.x * v, a.y * v, a.z * v),
                _ => Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&a, v),
                ),
            };
            pose.insert(j.child.clone(), pose[&j.parent] * j.origin * motion);
        }
    }
    pose
}

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn humanoids_load_and_match_an_independent_forward_kinematics() {
    // (file, actuated joints: movable joints without `<mimic>`, counted with xml.etree).
    for (rel, nq) in
        [(data::TALOS, 32), (data::G1, 29), (data::ROMEO, 33), (data::ROMEO_LAAS_SMALL, 33)]
    {
        let (path, text) = data::urdf(rel);
        let model = Model::from_urdf_file(&path).unwrap_or_else(|e| panic!("{e}"));
        let x = read_xml(&text);
        assert_eq!(model.nq(), nq, "{rel}");
        let independent =
            x.joints.iter().filter(|j| j.kind != "fixed" && j.mimic.is_none()).count();
        assert_eq!(model.nq(), independent, "{rel}");
        let xml_mass = data::xml_total_mass(&text);
        assert!((model.total_mass() - xml_mass).abs() < 1e-12 * xml_mass, "{rel}");
        assert_eq!(model.frames().len(), x.links.len(), "{rel}: every link a frame");

        let mut rng = Lcg(16);
        let mut fk = Data::new(&model);
        for _ in 0..3 {
            let base = Isometry3::from_parts(
                Translation3::new(rng.next(), rng.next(), 1.0),
                UnitQuaternion::from_euler_angles(rng.next(), rng.next(), 6.0 * rng.next()),
            );
            let mut q = vec![0.0; model.nq()];
            let mut by_name = BTreeMap::new();
            for (i, j) in model.joints().iter().enumerate() {
                let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
                q[i] = lo + (hi - lo) * rng.next();
                by_name.insert(j.name.clone(), q[i]);
            }
            model.forward_kinematics(&mut fk, &base, &q).unwrap();
            let poses = xml_fk(&x, &base, &by_name);
            let mut com = Vector3::zeros();
            for (link, (m, c)) in &x.links {
                let ours = fk.frame_pose(model.frame_id(link).unwrap());
                let err = (ours.to_homogeneous() - poses[link].to_homogeneous()).abs().max();
                assert!(err < 1e-12, "{rel}: link {link} off by {err}");
                com += (poses[link] * nalgebra::Point3::from(*c)).coords * *m;
            }
            com /= xml_mass;
            assert!((fk.com() - com).norm() < 1e-12, "{rel}: CoM {} vs {com}", fk.com());
        }
    }
}

#[test]
fn what_loading_reports() {
    let load = |rel| Model::from_urdf_file(data::robots_dir().join(rel)).unwrap();
    // TALOS: 12 `<mimic>` on fixed gripper joints, ignored; no bad inertia.
    let talos = load(data::TALOS);
    assert!(talos.locked_mimic_joints().is_empty() && talos.inertia_issues().is_empty());
    // Romeo with hands: the 22 finger followers locked at their offset 0, leaders in q.
    let romeo = load(data::ROMEO);
    let locked = romeo.locked_mimic_joints();
    assert_eq!(locked.len(), 22);
    for l in locked {
        assert!(romeo.joint_index(&l.joint).is_err(), "{} is not in q", l.joint);
        assert!(romeo.joint_index(&l.leader).is_ok(), "{} is", l.leader);
        assert_eq!(l.position, 0.0);
    }
    // Romeo (LAAS small): empty textures ignored, five bad inertias all listed.
    let small = load(data::ROMEO_LAAS_SMALL);
    let issues = small.inertia_issues();
    assert_eq!(issues.len(), 5);
    let body = issues.iter().find(|i| i.link == "body").unwrap();
    assert_eq!(body.fault, InertiaFault::NotPositive);
    let text = wbik::InertiaIssue::to_string(body);
    assert!(text.starts_with("link 'body' (line "), "{text}");
}
