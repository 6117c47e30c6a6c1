//! The head camera image by ray casts, against the pinhole model in closed form: the ground's
//! horizon and distances for a pitched camera, a box's projected extent, determinism, bad
//! input.

mod common;

use common::world;
use nalgebra::{Isometry3, Point3, Vector3};
use sim_rapier::camera::{self, GROUND, SKY, is_target_colour};
use sim_rapier::{CameraSettings, Image, PropKind, Scene, SimError, SimSettings, look_at};

/// The optical-frame ray of pixel (u, v) in the camera convention (x forward, y left,
/// z up), not normalised: written from the pinhole model, not from the renderer.
fn pixel_ray(s: &CameraSettings, u: u32, v: u32) -> Vector3<f64> {
    let fx = f64::from(s.width) / 2.0 / (s.fov_x / 2.0).tan();
    let fy = f64::from(s.height) / 2.0 / (s.fov_y / 2.0).tan();
    let right = (f64::from(u) + 0.5 - f64::from(s.width) / 2.0) / fx;
    let down = (f64::from(v) + 0.5 - f64::from(s.height) / 2.0) / fy;
    Vector3::new(1.0, -right, -down)
}

#[test]
fn a_pitched_camera_sees_the_ground_below_the_horizon_at_the_closed_form_distance() {
    // Looking away from the robot (towards −x), 1.5 m up, pitched 20° down; 40 m range.
    let w = world(SimSettings::default(), &Scene::empty());
    let (h, theta, range) = (1.5, 20f64.to_radians(), 40.0);
    let eye = Point3::new(-3.0, 0.0, h);
    let cam = look_at(eye, eye + Vector3::new(-theta.cos(), 0.0, -theta.sin()));
    let s = CameraSettings::builder().range(range).build().unwrap();
    let mut img = Image::new();
    w.render(&cam, &s, &mut img).unwrap();
    assert_eq!((img.width, img.height, img.rgb.len()), (160, 120, 160 * 120 * 3));

    let mut ground = 0;
    for v in 0..s.height {
        for u in 0..s.width {
            let r = pixel_ray(&s, u, v);
            // World z of the unit ray for a camera pitched down by θ.
            let dz = (-theta.sin() + r.z * theta.cos()) / r.norm();
            let dist = if dz < 0.0 { h / -dz } else { f64::INFINITY };
            if (dist - range).abs() < 0.05 {
                continue; // at the range's edge: f32 rounding decides
            }
            let c = img.pixel(u, v).unwrap();
            if dist < range {
                ground += 1;
                let d = f64::from(img.depth_at(u, v).unwrap());
                assert!((d - dist).abs() < 1e-4 * dist + 1e-4, "({u}, {v}): {d} m, not {dist}");
                // The checker square under the hit point, lit from straight above.
                let hit = eye.coords + (cam.rotation * r).normalize() * dist;
                let (fx, fy) = (hit.x - hit.x.floor(), hit.y - hit.y.floor());
                if [fx, fy].iter().all(|f| (0.01..0.99).contains(f)) {
                    let parity = (hit.x.floor() as i64 + hit.y.floor() as i64).rem_euclid(2);
                    let want = camera::shade(GROUND[parity as usize], [0.0, 0.0, 1.0]);
                    assert_eq!(c, want, "({u}, {v}) at {hit:?}");
                }
            } else {
                assert_eq!(c, SKY, "({u}, {v}) should be sky");
                assert_eq!(img.depth_at(u, v), Some(f32::INFINITY));
            }
        }
    }
    assert!(ground > 100 * 160, "{ground} ground pixels");
    // The horizon row in the middle columns: the first row whose ray descends at least
    // asin(h / range) below the horizontal, v ≥ cy − fy·tan(θ − asin(h/R)) − ½.
    let (_, fy, _, cy) = s.intrinsics();
    let first = (cy - fy * (theta - (h / range).asin()).tan() - 0.5).ceil() as u32;
    for u in [79, 80] {
        let first_ground = (0..s.height).find(|&v| img.pixel(u, v) != Some(SKY)).unwrap();
        assert_eq!(first_ground, first, "column {u}");
    }
}

#[test]
fn a_box_projects_to_the_pinhole_extent() {
    // A target box face-on 1.95 m ahead of a level camera: its front face (0.6 m × 0.4 m)
    // covers |u + ½ − cx| ≤ fx·0.3/1.95, |v + ½ − cy| ≤ fy·0.2/1.95, nothing else.
    let scene = Scene::builder()
        .prop(
            "object",
            PropKind::Target,
            Vector3::new(0.05, 0.3, 0.2),
            Isometry3::translation(-4.0, 0.0, 1.5),
        )
        .build()
        .unwrap();
    let w = world(SimSettings::default(), &scene);
    let eye = Point3::new(-2.0, 0.0, 1.5);
    let cam = look_at(eye, Point3::new(-10.0, 0.0, 1.5));
    let s = CameraSettings::default();
    let mut img = Image::new();
    w.render(&cam, &s, &mut img).unwrap();
    let (fx, fy, cx, cy) = s.intrinsics();
    let d = 1.95;
    let (hu, hv) = (fx * 0.3 / d, fy * 0.2 / d);
    let mut inside = 0;
    for v in 0..s.height {
        for u in 0..s.width {
            let (du, dv) = ((f64::from(u) + 0.5 - cx).abs(), (f64::from(v) + 0.5 - cy).abs());
            if (du - hu).abs() < 1e-3 || (dv - hv).abs() < 1e-3 {
                continue;
            }
            let want = du < hu && dv < hv;
            let c = img.pixel(u, v).unwrap();
            assert_eq!(is_target_colour(c), want, "({u}, {v}) colour {c:?}");
            if want {
                inside += 1;
                let r = pixel_ray(&s, u, v);
                let depth = f64::from(img.depth_at(u, v).unwrap());
                assert!((depth - d * r.norm()).abs() < 1e-4, "({u}, {v}) depth {depth}");
                // The face looks towards +x (the camera): lit by the light's x component.
                let lit = camera::shade(camera::prop_colour(PropKind::Target), [1.0, 0.0, 0.0]);
                assert_eq!(c, lit);
            }
        }
    }
    let cols = (0..s.width).filter(|&u| (f64::from(u) + 0.5 - cx).abs() < hu).count();
    let rows = (0..s.height).filter(|&v| (f64::from(v) + 0.5 - cy).abs() < hv).count();
    assert_eq!(inside, cols * rows);
    assert!(cols > 30 && rows > 20, "{cols} × {rows}");
}

#[test]
fn the_same_world_renders_bit_identical_images() {
    let a = world(SimSettings::default(), &Scene::hidden_object());
    let b = world(SimSettings::default(), &Scene::hidden_object());
    let s = CameraSettings::default();
    let (mut ia, mut ib, mut ic) = (Image::new(), Image::new(), Image::new());
    a.render_link("head_camera", &s, &mut ia).unwrap();
    b.render_link("head_camera", &s, &mut ib).unwrap();
    a.render_link("head_camera", &s, &mut ic).unwrap();
    assert_eq!(ia.rgb, ib.rgb);
    assert_eq!(ia.rgb, ic.rgb);
    let bits = |i: &Image| i.depth.iter().map(|d| d.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&ia), bits(&ib));
    // Not a blank image: sky and both squares of the ground's checkerboard.
    let colours: std::collections::BTreeSet<_> =
        ia.rgb.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    assert!(colours.len() >= 3, "{} colours", colours.len());
}

#[test]
fn the_head_camera_does_not_see_its_own_head() {
    // From the head camera, the head's collider (the camera sits on its face) is not drawn;
    // rendering from the same pose with it included covers the view at distance ~0.
    let w = world(SimSettings::default(), &Scene::empty());
    let s = CameraSettings::default();
    let mut own = Image::new();
    w.render_link("head_camera", &s, &mut own).unwrap();
    let centre = own.depth_at(80, 60).unwrap();
    assert!(centre > 1.0, "centre pixel sees {centre} m");
    // Behind the head: the camera pose moved 0.3 m back sees the head box up close.
    let pose = w.link_pose("head_camera").unwrap();
    let back = pose * Isometry3::translation(-0.3, 0.0, 0.0);
    let mut img = Image::new();
    w.render(&back, &s, &mut img).unwrap();
    let d = img.depth_at(80, 60).unwrap();
    assert!(d < 0.3, "the head is {d} m ahead");
}

#[test]
fn bad_camera_input_is_an_error() {
    let w = world(SimSettings::default(), &Scene::empty());
    let mut img = Image::new();
    let ok = CameraSettings::default();
    let nan = Isometry3::translation(f64::NAN, 0.0, 1.0);
    assert!(matches!(w.render(&nan, &ok, &mut img), Err(SimError::NonFinite(_))));
    assert!(matches!(w.render_link("nose", &ok, &mut img), Err(SimError::UnknownLink(_))));
    for bad in [
        CameraSettings::builder().size(0, 120).build(),
        CameraSettings::builder().size(160, 5000).build(),
        CameraSettings::builder().fov(0.0, 0.5).build(),
        CameraSettings::builder().fov(1.0, std::f64::consts::PI).build(),
        CameraSettings::builder().fov(f64::NAN, 0.5).build(),
        CameraSettings::builder().range(-1.0).build(),
        CameraSettings::builder().range(f64::INFINITY).build(),
    ] {
        assert!(matches!(bad, Err(SimError::Settings(_))), "{bad:?}");
    }
    let mut s = ok.clone();
    s.width = 0;
    assert!(w.render(&Isometry3::identity(), &s, &mut img).is_err());
    assert!(img.rgb.is_empty(), "a refused render leaves the image as it was");
}

#[test]
fn k_matches_the_fields_of_view() {
    let s = CameraSettings::default();
    let k = s.k();
    // 60° across 160 pixels: the edge of the image is at atan(80 / fx) = 30°.
    assert!(((80.0 / k[0]).atan().to_degrees() - 30.0).abs() < 1e-9);
    assert!(((60.0 / k[4]).atan().to_degrees() - 22.5).abs() < 1e-9);
    assert_eq!((k[2], k[5], k[8]), (80.0, 60.0, 1.0));
}

#[test]
fn a_snapshot_renders_what_the_world_renders_on_another_thread() {
    // Two methods: Rapier's query pipeline (World::render_link) and one ray against every
    // collider's box and shape (CameraSnapshot::render). The same picture, pixel for pixel,
    // looking at the screen and at the hidden object from the side.
    let mut w = world(SimSettings::default(), &Scene::hidden_object());
    let s = CameraSettings::default();
    let snapshot = w.camera_snapshot("head_camera").unwrap();
    let (mut direct, mut snap) = (Image::new(), Image::new());
    w.render_link("head_camera", &s, &mut direct).unwrap();
    let settings = s.clone();
    let moved = std::thread::spawn(move || {
        snapshot.render(&settings, &mut snap).unwrap();
        snap
    })
    .join()
    .unwrap();
    let differ = direct.rgb.chunks(3).zip(moved.rgb.chunks(3)).filter(|(a, b)| a != b).count();
    assert_eq!(differ, 0, "{differ} pixels differ");
    for (a, b) in direct.depth.iter().zip(&moved.depth) {
        assert!(a == b || (a - b).abs() < 1e-5, "{a} vs {b}");
    }
    // The snapshot is frozen: the world steps on (the robot shifts its weight), the old
    // snapshot's camera stays where it was, and a new one renders the new view as the world
    // does.
    let old = *w.camera_snapshot("head_camera").unwrap().camera();
    let q0 = w.measurement().q.clone();
    for k in 0..200 {
        let command = common::shift_and_lift(&w, &q0, k as f64 * 0.005, 0.1, 0.0);
        w.step(&command).unwrap();
    }
    let later = w.camera_snapshot("head_camera").unwrap();
    assert!((later.camera().translation.vector - old.translation.vector).norm() > 1e-3);
    let (mut direct, mut snap) = (Image::new(), Image::new());
    w.render_link("head_camera", &s, &mut direct).unwrap();
    later.render(&s, &mut snap).unwrap();
    assert_eq!(direct.rgb, snap.rgb);
    assert!(w.camera_snapshot("no_such_link").is_err());
}
