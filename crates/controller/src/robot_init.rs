//! `headsteer robot init ROBOT.urdf`: a commented robot config guessed from an unmodified
//! URDF, from its structure and geometry alone (no link names are looked for).
//!
//! With the robot at zero joint angles, base upright:
//! - **legs**: the two leaf bodies whose collision geometry (or, without any, link origins)
//!   is lowest, one on each side; **soles**: on each foot body, the rectangle of its lowest
//!   geometry points (within 3 mm of the lowest), at that height, axes level with the world;
//! - **head**: the body of the link whose centre of mass is highest; its frame at that CoM;
//!   the **camera** ahead of it by the head's front (geometry) or a tenth of the leg length;
//! - **chest**: the last body on the head's chain where other limbs branch off; **waist**:
//!   the root;
//! - **knees**: on each leg, the joint nearest the middle of the leg whose axis is lateral;
//!   `[ik_limits]` keeps them bent by 15° at least (hrp2c's rule);
//! - **half-sitting**: soles flat at their zero-angle spacing, the waist lowered by 8% of the
//!   leg length (hrp2c: 5.6 cm of 0.705 m), the soles shifted under the CoM, solved by Newton
//!   steps on the legs' Jacobians;
//! - **stepping**: the paper's HRP-2 values scaled by leg length (lengths along the walk) and
//!   hip width (lateral ones); the step yaw by the hip yaw range ([`crate::fit`]); the knee
//!   model measured: `knee_forward` how far the knee joint is ahead of the sole centre in
//!   half-sitting, `knee_radius` how far thigh and shin reach towards the other leg from the
//!   knee joint within a tenth of the leg length of it (collision geometry, legs straight)
//!   plus 5 mm (hrp2c: 0.121 m and 0.06 m; the defaults are 0.12 and 0.06).
//!
//! Collision meshes are read (their vertices are the geometry); a body whose meshes cannot be
//! found is placed from its link frames and inertia, and the guess says so.

use std::fmt::Write as _;

use nalgebra::{DMatrix, DVector, Isometry3, Point3, UnitQuaternion, Vector3};
use wbik::{Data, FrameId, Model, Pose};

/// hrp2c's leg length (hip to sole, straight), hip width and sole size: the scale of the
/// paper's parameters ([`crate::fit::LegGeometry`] of the built-in robot).
const HRP2C_LEG: f64 = 0.705;
const HRP2C_HIP_WIDTH: f64 = 0.19;
/// Waist drop of half-sitting, a fraction of the leg length.
const DROP: f64 = 0.08;

/// A guessed config: TOML text and what the guess could not know.
#[derive(Debug, Clone)]
pub struct Guess {
    /// The config, commented.
    pub toml: String,
    /// Warnings (also written as comments at the top of the text).
    pub notes: Vec<String>,
}

/// Why no config could be guessed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InitError {
    /// The URDF does not load.
    #[error("{0}")]
    Model(#[from] wbik::ModelError),
    /// The URDF does not look like a biped.
    #[error("no humanoid found: {0}")]
    Shape(String),
    /// The guessed config does not load (a guess the checks refuse).
    #[error("the guessed config: {0}")]
    Guessed(String),
}

/// Reads the URDF file at `path`, guesses its config ([`guess`]; meshes looked up from the
/// URDF's folder, in `package_path`, then `ROS_PACKAGE_PATH`) and loads it with the checks
/// of any config: the controller's config and the guess (its text and notes).
pub fn load_guessed(
    path: &std::path::Path,
    package_path: &[std::path::PathBuf],
) -> Result<(crate::Config, Guess), InitError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| wbik::ModelError::Io { path: path.to_path_buf(), reason: e.to_string() })?;
    let name = path.file_name().map_or("robot.urdf".into(), |n| n.to_string_lossy().to_string());
    let search = urdf_load::MeshSearch::new(path.parent(), package_path).with_ros_package_path();
    let g = guess(&text, &name, Some(&search))?;
    let robot = wbik::RobotConfig::from_toml_str(&g.toml, path.parent())
        .and_then(|c| wbik::Robot::from_parts(&text, c))
        .map_err(|e| InitError::Guessed(e.to_string()))?;
    let config = crate::Config::from_robot(robot).map_err(|e| InitError::Guessed(e.to_string()))?;
    Ok((config, g))
}

/// One body's geometry points (world, zero angles) and its links' CoMs.
#[derive(Default, Clone)]
struct BodyGeometry {
    points: Vec<Point3<f64>>,
    /// (link name, CoM in world).
    coms: Vec<(String, Point3<f64>)>,
    meshes: usize,
}

fn pose_of(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Isometry3::from_parts(
        nalgebra::Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    )
}

/// Sample points of a primitive shape, in its own frame (`None` for a mesh).
fn shape_points(g: &urdf_rs::Geometry) -> Option<Vec<Point3<f64>>> {
    use urdf_rs::Geometry as G;
    let ring = |r: f64, z: f64| {
        (0..16).map(move |k| {
            let a = k as f64 * std::f64::consts::TAU / 16.0;
            Point3::new(r * a.cos(), r * a.sin(), z)
        })
    };
    match g {
        G::Box { size } => {
            let [a, b, c] = size.0.map(|v| v / 2.0);
            let mut p = Vec::new();
            for sx in [-a, a] {
                for sy in [-b, b] {
                    for sz in [-c, c] {
                        p.push(Point3::new(sx, sy, sz));
                    }
                }
            }
            Some(p)
        }
        G::Sphere { radius } => {
            let r = *radius;
            let mut p = vec![Point3::origin()];
            for a in [Vector3::x(), Vector3::y(), Vector3::z()] {
                p.push(Point3::from(a * r));
                p.push(Point3::from(-a * r));
            }
            Some(p)
        }
        G::Cylinder { radius, length } => {
            Some(ring(*radius, -length / 2.0).chain(ring(*radius, length / 2.0)).collect())
        }
        G::Capsule { radius, length } => {
            let mut p: Vec<_> =
                ring(*radius, -length / 2.0).chain(ring(*radius, length / 2.0)).collect();
            p.push(Point3::new(0.0, 0.0, -length / 2.0 - radius));
            p.push(Point3::new(0.0, 0.0, length / 2.0 + radius));
            Some(p)
        }
        G::Mesh { .. } => None,
    }
}

/// Height of a leg's hip (its first joint) in `data`.
fn hip_z_of(data: &Data, joints: &[usize]) -> f64 {
    data.body_pose(joints[0] + 1).translation.z
}

fn fmt3(v: &Vector3<f64>) -> String {
    let c = |x: f64| {
        let r = (x * 1e6).round() / 1e6;
        if r == 0.0 { "0.0".to_string() } else { format!("{r}") }
    };
    format!("[{}, {}, {}]", c(v.x), c(v.y), c(v.z))
}

/// Guesses a config for the URDF `text`; `urdf_name` is what the config's `urdf` key says.
/// Collision meshes are read through `meshes` (relative to the URDF's folder, package
/// folders, `ROS_PACKAGE_PATH`); without it, or when one is missing, a body is placed from
/// its primitive shapes and frames, and the guess says so.
pub fn guess(
    text: &str,
    urdf_name: &str,
    meshes: Option<&urdf_load::MeshSearch>,
) -> Result<Guess, InitError> {
    let parsed = urdf_load::read(text).map_err(|e| wbik::ModelError::Urdf(e.to_string()))?;
    let model = Model::from_urdf_str(text)?;
    let mut notes = Vec::new();
    let nb = model.bodies().len();
    let zero = vec![0.0; model.nq()];
    let mut data = Data::new(&model);
    model.forward_kinematics(&mut data, &Pose::identity(), &zero)?;

    // Geometry by body.
    let mut geo = vec![BodyGeometry::default(); nb];
    for link in &parsed.robot.links {
        let f = model.frame_id(&link.name)?;
        let body = model.frames()[f.0].body;
        let at = *data.frame_pose(f);
        for c in &link.collision {
            let o = at * pose_of(&c.origin);
            match (shape_points(&c.geometry), &c.geometry, meshes) {
                (Some(pts), _, _) => geo[body].points.extend(pts.iter().map(|p| o * p)),
                (None, urdf_rs::Geometry::Mesh { filename, scale }, Some(search)) => {
                    let scale = scale.map_or([1.0; 3], |s| s.0);
                    match urdf_load::mesh::load(filename, scale, search, None) {
                        Ok(m) => geo[body]
                            .points
                            .extend(m.vertices.iter().map(|v| o * Point3::from(Vector3::from(*v)))),
                        Err(e) => {
                            notes.push(format!("link '{}': {e}", link.name));
                            geo[body].meshes += 1;
                        }
                    }
                }
                _ => geo[body].meshes += 1,
            }
        }
        if link.inertial.mass.value > 0.0 {
            let local = Point3::from(Vector3::from(link.inertial.origin.xyz.0));
            geo[body].coms.push((link.name.clone(), at * local));
        }
    }
    let low_point = |b: usize| -> f64 {
        let g = &geo[b];
        if g.points.is_empty() {
            // No primitive geometry: the body's frames (a sole link hangs there).
            model
                .frames()
                .iter()
                .enumerate()
                .filter(|(_, f)| f.body == b)
                .map(|(i, _)| data.frame_pose(FrameId(i)).translation.z)
                .fold(f64::INFINITY, f64::min)
        } else {
            g.points.iter().map(|p| p.z).fold(f64::INFINITY, f64::min)
        }
    };

    // Body tree.
    let mut children = vec![Vec::new(); nb];
    for (i, j) in model.joints().iter().enumerate() {
        children[j.parent].push(i + 1);
    }
    let parent_of = |b: usize| (b > 0).then(|| model.joints()[b - 1].parent);
    let leaves: Vec<usize> = (1..nb).filter(|&b| children[b].is_empty()).collect();
    let side = |b: usize| data.body_pose(b).translation.y;
    let mut by_height: Vec<usize> = leaves.clone();
    by_height.sort_by(|&a, &b| low_point(a).total_cmp(&low_point(b)));
    let left = by_height.iter().copied().find(|&b| side(b) > 1e-3);
    let right = by_height.iter().copied().find(|&b| side(b) < -1e-3);
    let (Some(left), Some(right)) = (left, right) else {
        return Err(InitError::Shape("no pair of feet, one on each side of the base".into()));
    };
    let ground = low_point(left).min(low_point(right));
    if low_point(left).max(low_point(right)) - ground > 0.02 {
        return Err(InitError::Shape(format!(
            "the lowest bodies on each side are {:.3} m apart in height at zero angles",
            (low_point(left) - low_point(right)).abs()
        )));
    }
    let chain = |mut b: usize| {
        let mut c = vec![b];
        while let Some(p) = parent_of(b) {
            c.push(p);
            b = p;
        }
        c.reverse();
        c
    };

    // Soles.
    let mut out = String::new();
    let mut soles = Vec::new();
    for (key, foot) in [("left_sole", left), ("right_sole", right)] {
        let g = &geo[foot];
        let z0 = low_point(foot);
        let pts: Vec<Point3<f64>> = if g.points.is_empty() {
            notes.push(format!(
                "{key}: the foot body '{}' has no primitive collision shape (meshes: {}): the sole \
                 is placed at its lowest frame; check the sole size in [feet]",
                model.bodies()[foot].name,
                g.meshes
            ));
            vec![Point3::new(
                data.body_pose(foot).translation.x,
                data.body_pose(foot).translation.y,
                z0,
            )]
        } else {
            g.points.iter().filter(|p| p.z < z0 + 3e-3).copied().collect()
        };
        let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
        for p in &pts {
            lo = lo.inf(&p.coords);
            hi = hi.sup(&p.coords);
        }
        let centre = Point3::new((lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0, z0);
        soles.push((key, foot, centre, hi.x - lo.x, hi.y - lo.y));
    }
    let mut length = soles[0].3.min(soles[1].3);
    let mut width = soles[0].4.min(soles[1].4);
    if length < 0.05 || width < 0.03 {
        notes.push(format!(
            "the soles' contact rectangle measured {length:.3} × {width:.3} m: set to 0.15 × 0.08 \
             m, measure the real sole"
        ));
        length = length.max(0.15);
        width = width.max(0.08);
    }

    // Head: the body of the link whose CoM is highest (a camera or the skull on top); its
    // frame at the body's centre of mass; chest: the last branching body on its chain.
    let head_body = geo
        .iter()
        .enumerate()
        .flat_map(|(b, g)| g.coms.iter().map(move |c| (b, c.1.z)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(b, _)| b)
        .ok_or_else(|| InitError::Shape("no link has mass".into()))?;
    let head_link = model.bodies()[head_body].name.clone();
    let head_local = Point3::from(model.bodies()[head_body].com);
    let head_world = data.body_pose(head_body) * head_local;
    let head_chain = chain(head_body);
    // From the head towards the root, the first body where limbs branch (arms and neck).
    let chest = head_chain
        .iter()
        .copied()
        .rev()
        .find(|&b| b != 0 && children[b].len() >= 2)
        .unwrap_or(head_body);
    let leg_chains = [chain(left), chain(right)];
    if leg_chains.iter().any(|c| c.contains(&head_body)) {
        return Err(InitError::Shape("the highest link is on a leg".into()));
    }
    let front =
        geo[head_body].points.iter().map(|p| p.x - head_world.x).fold(f64::NEG_INFINITY, f64::max);
    // The camera at the head geometry's front; without geometry, a tenth of the leg ahead.
    let head_front = (front.is_finite() && front > 0.0).then_some(front);
    if head_front.is_none() {
        notes.push(
            "head_camera: no primitive head geometry: placed a tenth of the leg length ahead of \
             the head's centre of mass; put it where the camera is"
                .into(),
        );
    }

    // Knees: per leg, the lateral-axis joint nearest mid-leg.
    let base_link = model.bodies()[0].name.clone();
    let mut knees = Vec::new();
    let mut leg_joints = Vec::new();
    for (k, c) in leg_chains.iter().enumerate() {
        let joints: Vec<usize> = c.iter().skip(1).map(|&b| b - 1).collect();
        let hip = data.body_pose(joints[0] + 1).translation.vector;
        let foot_z = soles[k].2.z;
        let mid = (hip.z + foot_z) / 2.0;
        let knee = joints
            .iter()
            .copied()
            .filter(|&j| data.joint_axis(j).y.abs() > 0.9)
            .min_by(|&a, &b| {
                let d = |j: usize| (data.body_pose(j + 1).translation.z - mid).abs();
                d(a).total_cmp(&d(b))
            })
            .ok_or_else(|| InitError::Shape("a leg has no pitch joint (no knee)".into()))?;
        knees.push(knee);
        leg_joints.push(joints);
    }
    // Knee radius: how far thigh and shin reach towards the other leg from the knee joint,
    // near it (within a tenth of the leg's length above or below, legs straight), plus 5 mm;
    // hrp2c's 0.11 m thigh gives its 0.06 m.
    let knee_at = |k: usize| data.body_pose(knees[k] + 1).translation.vector;
    let mid_y = (knee_at(0).y + knee_at(1).y) / 2.0;
    let band = 0.1 * (hip_z_of(&data, &leg_joints[0]) - soles[0].2.z);
    let knee_width = (0..2)
        .filter_map(|k| {
            let at = knee_at(k);
            let inwards = (mid_y - at.y).signum();
            [model.joints()[knees[k]].parent, knees[k] + 1]
                .iter()
                .flat_map(|&b| geo[b].points.iter())
                .filter(|p| (p.z - at.z).abs() <= band)
                .map(|p| (p.y - at.y) * inwards)
                .reduce(f64::max)
        })
        .reduce(f64::max)
        .filter(|w| *w > 0.0);
    // Leg geometry and the stepping scale.
    let hip = |k: usize| data.body_pose(leg_joints[k][0] + 1).translation.vector;
    let hip_width = (hip(0) - hip(1)).xy().norm();
    let leg = (0..2).map(|k| (hip(k) - soles[k].2.coords).norm()).fold(f64::INFINITY, f64::min);
    let s_len = leg / HRP2C_LEG;
    let s_lat = hip_width / HRP2C_HIP_WIDTH;
    let cam_ahead = head_front.unwrap_or(0.1 * leg);

    // Half-sitting: each sole frame on its target by Newton steps on its leg's joints.
    let sole_frames: Vec<(String, Isometry3<f64>)> = soles
        .iter()
        .map(|(_, foot, centre, _, _)| {
            let link_pose = *data.body_pose(*foot);
            let local = link_pose.inverse() * Isometry3::translation(centre.x, centre.y, centre.z);
            (model.bodies()[*foot].name.clone(), local)
        })
        .collect();
    let mut q = zero.clone();
    // Start with the knees bent their own way, so Newton finds the natural branch.
    for &knee in &knees {
        let lim = model.joints()[knee].limits;
        q[knee] = if lim.upper.abs() >= lim.lower.abs() { 0.4 } else { -0.4 };
    }
    // The soles move under the CoM (a few fixed-point rounds: the legs' own mass moves too).
    let mut shift = nalgebra::Vector2::zeros();
    let mut com_err = nalgebra::Vector2::zeros();
    for _round in 0..12 {
        for k in 0..2 {
            let target = Isometry3::translation(
                soles[k].2.x + shift.x,
                soles[k].2.y + shift.y,
                soles[k].2.z + DROP * leg,
            );
            solve_leg(
                &model,
                &mut data,
                &mut q,
                &leg_joints[k],
                soles[k].1,
                &sole_frames[k].1,
                &target,
            )?;
        }
        model.forward_kinematics(&mut data, &Pose::identity(), &q)?;
        let mid = (soles[0].2.coords + soles[1].2.coords).xy() / 2.0 + shift;
        com_err = data.com().xy() - mid;
        if com_err.norm() < 1e-5 {
            break;
        }
        shift += com_err;
    }
    if com_err.norm() > 1e-3 {
        notes.push(format!(
            "half-sitting: the CoM is {:.4} m off the feet's centre",
            com_err.norm()
        ));
    }

    // Knee point: how far ahead of its sole centre the knee joint is in half-sitting.
    let knee_ahead = (0..2)
        .map(|k| {
            let sole = data.body_pose(soles[k].1) * sole_frames[k].1;
            let knee = data.body_pose(knees[k] + 1).translation.vector;
            (sole.rotation.inverse() * (knee - sole.translation.vector)).x
        })
        .sum::<f64>()
        / 2.0;

    // The text.
    writeln!(out, "# Robot config guessed by `headsteer robot init` from {urdf_name}.").ok();
    writeln!(out, "# Review every value: the guess reads the URDF's structure, not its names.")
        .ok();
    for n in &notes {
        writeln!(out, "# NOTE: {n}").ok();
    }
    writeln!(out, "\nname = \"{}\"", model.name).ok();
    writeln!(out, "urdf = \"{urdf_name}\"").ok();
    writeln!(out, "\n[frames]").ok();
    writeln!(out, "base = \"{base_link}\"                 # the URDF root").ok();
    writeln!(out, "waist = \"{base_link}\"").ok();
    writeln!(
        out,
        "chest = \"{}\"                # where the arms and the head branch",
        model.bodies()[chest].name
    )
    .ok();
    let cam = head_local.coords + {
        let link_rot = data.body_pose(head_body).rotation;
        link_rot.inverse() * Vector3::new(cam_ahead, 0.0, 0.0)
    };
    writeln!(
        out,
        "head = {{ link = \"{head_link}\",{} xyz = {} }}   # at the head's centre of mass",
        name_field(&model, "head"),
        fmt3(&head_local.coords)
    )
    .ok();
    writeln!(
        out,
        "head_camera = {{ link = \"{head_link}\",{} xyz = {} }}   # ahead of it (x forward, z up)",
        name_field(&model, "head_camera"),
        fmt3(&cam)
    )
    .ok();
    for (k, (key, _, _, _, _)) in soles.iter().enumerate() {
        let (link, local) = &sole_frames[k];
        let rpy = local.rotation.euler_angles();
        writeln!(
            out,
            "{key} = {{ link = \"{link}\",{} xyz = {}, rpy = {} }}   # lowest contact plane",
            name_field(&model, key),
            fmt3(&local.translation.vector),
            fmt3(&Vector3::new(rpy.0, rpy.1, rpy.2))
        )
        .ok();
    }
    writeln!(out, "\n[half_sitting]                  # degrees; the legs solved, the rest at 0")
        .ok();
    for joints in &leg_joints {
        for &j in joints {
            let deg = (q[j].to_degrees() * 1e6).round() / 1e6;
            if deg != 0.0 {
                writeln!(out, "{} = {deg}", model.joints()[j].name).ok();
            }
        }
    }
    writeln!(
        out,
        "\n[ik_limits]                     # degrees: knees stay bent (a straight knee is singular)"
    )
    .ok();
    for &knee in &knees {
        let lim = model.joints()[knee].limits;
        let name = &model.joints()[knee].name;
        if lim.upper.abs() >= lim.lower.abs() {
            writeln!(out, "{name} = {{ lower = 15.0 }}").ok();
        } else {
            writeln!(out, "{name} = {{ upper = -15.0 }}").ok();
        }
    }
    writeln!(out, "\n[feet]                          # the soles' contact rectangle, m").ok();
    writeln!(out, "length = {:.4}", length).ok();
    writeln!(out, "width = {:.4}", width).ok();
    let r = |v: f64| (v * 1e4).round() / 1e4;
    writeln!(
        out,
        "\n[stepping]                      # the paper's HRP-2 values scaled: lengths by leg length \
         ({leg:.3} m / 0.705), lateral by hip width ({hip_width:.3} m / 0.19)"
    )
    .ok();
    writeln!(out, "safe_radius = {}", r(0.07 * s_len.min(length / 0.23))).ok();
    writeln!(out, "alpha_x = {}", r(0.15 * s_len)).ok();
    let min_apart = width + 0.01;
    writeln!(out, "alpha_y = {}", r((0.20 * s_lat).max(min_apart + 0.01))).ok();
    writeln!(out, "beta_x = 0.05\nbeta_y = 0.05").ok();
    writeln!(out, "recovery_feet_distance = {}", r((0.20 * s_lat).max(min_apart + 0.01))).ok();
    let knee_radius = knee_width.map(|w| r(w + 0.005));
    let hip_yaw = leg_joints
        .iter()
        .map(|js| crate::fit::hip_yaw_range_of(&model, &data, js, &[]))
        .fold(f64::INFINITY, f64::min);
    let step_yaw = 40f64.min((2.0 * hip_yaw).to_degrees() - 2.0).max(5.0);
    writeln!(out, "turn_width = {}", r((0.24 * s_lat).max(min_apart + 0.05))).ok();
    writeln!(out, "side_step = {}", r(0.12 * s_lat)).ok();
    writeln!(out, "max_reach = {}", r(0.32 * s_len)).ok();
    writeln!(
        out,
        "knee_forward = {}                # the knee joint ahead of the sole, half-sitting",
        r(knee_ahead)
    )
    .ok();
    let why = if knee_radius.is_some() {
        "thigh and shin inwards of the knee + 5 mm"
    } else {
        "no knee geometry: HRP-2's, scaled"
    };
    let knee_radius = knee_radius.unwrap_or(r(0.06 * s_len));
    writeln!(out, "knee_radius = {knee_radius}                 # {why}").ok();
    writeln!(out, "max_step_yaw_deg = {:.1}             # ≤ 2 × the hip yaw range", step_yaw).ok();
    writeln!(out, "yaw_limit_deg = {:.1}", step_yaw.min(40.0)).ok();
    writeln!(out, "\n[controller]").ok();
    writeln!(out, "step_height = {}", r(0.05 * s_len)).ok();
    let base_h = -(soles[0].2.z + DROP * leg).min(soles[1].2.z + DROP * leg);
    writeln!(out, "\n[simulation]                    # the Rapier world: feet and PD gains derived from the robot").ok();
    writeln!(out, "fall_base_height = {}          # m: 54% of the waist height in half-sitting (hrp2c's 0.35 of 0.65)", r(0.54 * base_h)).ok();
    writeln!(out, "# flat_soles = true              # (the default) a mesh foot also stands on a plate of [feet] at its sole").ok();
    Ok(Guess { toml: out, notes })
}

/// ` name = "..",` when the URDF already has a link named `key` (the frame is then named
/// `key` with `_frame` appended, and more `_frame`s while that is taken too), else nothing.
fn name_field(model: &Model, key: &str) -> String {
    if model.frame_id(key).is_err() {
        return String::new();
    }
    let mut name = format!("{key}_frame");
    while model.frame_id(&name).is_ok() {
        name.push_str("_frame");
    }
    format!(" name = \"{name}\",")
}

/// Moves the leg `joints` so that the frame at `local` on body `foot` reaches `target`
/// (base fixed at the identity): damped Newton steps on the 6 × n Jacobian.
fn solve_leg(
    model: &Model,
    data: &mut Data,
    q: &mut [f64],
    joints: &[usize],
    foot: usize,
    local: &Isometry3<f64>,
    target: &Isometry3<f64>,
) -> Result<(), InitError> {
    let n = 6 + model.nq();
    let mut jac = nalgebra::Matrix6xX::zeros(n);
    let body_frame = model
        .frames()
        .iter()
        .position(|f| f.body == foot && f.name == model.bodies()[foot].name)
        .map(FrameId)
        .ok_or_else(|| InitError::Shape("foot body has no frame".into()))?;
    for _ in 0..100 {
        model.forward_kinematics(data, &Pose::identity(), q)?;
        let at = data.frame_pose(body_frame) * local;
        let dp = target.translation.vector - at.translation.vector;
        let dr = (target.rotation * at.rotation.inverse()).scaled_axis();
        if dp.norm() < 1e-10 && dr.norm() < 1e-10 {
            return Ok(());
        }
        model.frame_jacobian(data, body_frame, &mut jac)?;
        // The body frame's Jacobian moved to the sole point: v_sole = v_body + ω × r.
        let r = at.translation.vector - data.frame_pose(body_frame).translation.vector;
        let mut a = DMatrix::zeros(6, joints.len());
        for (c, &j) in joints.iter().enumerate() {
            let lin = jac.fixed_view::<3, 1>(0, 6 + j).into_owned();
            let ang = jac.fixed_view::<3, 1>(3, 6 + j).into_owned();
            let v = lin + ang.cross(&r);
            for i in 0..3 {
                a[(i, c)] = v[i];
                a[(3 + i, c)] = ang[i];
            }
        }
        let e = DVector::from_iterator(6, dp.iter().chain(dr.iter()).copied());
        let damp = 1e-6;
        let at_a = a.transpose() * &a + DMatrix::identity(joints.len(), joints.len()) * damp;
        let Some(step) = at_a.cholesky().map(|c| c.solve(&(a.transpose() * e))) else {
            return Err(InitError::Shape("a leg's Jacobian is singular".into()));
        };
        for (c, &j) in joints.iter().enumerate() {
            let l = model.joints()[j].limits;
            q[j] = (q[j] + step[c].clamp(-0.2, 0.2)).clamp(l.lower, l.upper);
        }
    }
    Err(InitError::Shape("the legs cannot reach half-sitting (Newton did not converge)".into()))
}
