//! Static props around the robot: screens, tables, objects to find, obstacles.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::SimError;

/// What a prop is for (all props are static boxes that the robot can touch).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PropKind {
    /// A screen that hides something behind it.
    Screen,
    /// A table (top or leg).
    Table,
    /// An object the user looks for.
    Target,
    /// Anything else in the way.
    Obstacle,
}

/// A static box in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Prop {
    /// Unique name, used by [`crate::World::is_visible`].
    pub name: String,
    /// What it is.
    pub kind: PropKind,
    /// Half sizes of the box along its own x, y, z, m.
    pub half_extents: Vector3<f64>,
    /// Pose of the box centre in the world (z up).
    pub pose: Isometry3<f64>,
}

/// Factors on the preset scenes' sizes, for a robot other than the built-in hrp2c (whose
/// scenes are [`SceneScale::ONE`]): x lengths (along the walk) times `forward`, y lengths
/// times `lateral`, heights times `height`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneScale {
    /// Along x.
    pub forward: f64,
    /// Along y.
    pub lateral: f64,
    /// Along z.
    pub height: f64,
}

impl SceneScale {
    /// The built-in robot's scenes, unscaled.
    pub const ONE: SceneScale = SceneScale { forward: 1.0, lateral: 1.0, height: 1.0 };

    fn v(&self, x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x * self.forward, y * self.lateral, z * self.height)
    }

    fn at(&self, x: f64, y: f64, z: f64) -> Isometry3<f64> {
        let v = self.v(x, y, z);
        at(v.x, v.y, v.z)
    }
}

/// The props of a world. An empty scene is just the ground.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scene {
    props: Vec<Prop>,
}

impl Scene {
    /// No props.
    pub fn empty() -> Scene {
        Scene::default()
    }

    /// A builder with no props.
    pub fn builder() -> SceneBuilder {
        SceneBuilder { props: Vec::new() }
    }

    /// The props, in the order they were added.
    pub fn props(&self) -> &[Prop] {
        &self.props
    }

    /// The prop called `name`.
    pub fn prop(&self, name: &str) -> Option<&Prop> {
        self.props.iter().find(|p| p.name == name)
    }

    /// Paper scenario "find the hidden object" (Sreenivasa et al. 2009, Sec. VI-B: walk, then
    /// turn around to look behind a screen): a screen 1.2 m wide and 1.8 m tall (above the
    /// robot's 1.51 m) stands beside the start, along the walking direction, 0.5 m to the
    /// left of the origin (x from −0.5 to 0.7 m); a 0.2 m cube, `"object"`, sits on a 0.9 m
    /// stand behind it (centre (0.3, 0.8, 1.0) m). From the start the screen hides it (even a
    /// camera looking straight at it); after walking about 1.7 m ahead and turning around,
    /// the robot looks back past the end of the screen and sees it (about 1.5 m away, 30° to
    /// the right of straight back). The geometry was checked against the head camera's path
    /// in the `find-hidden-object` scenario (see the root package's `docs/rapier.md`).
    pub fn hidden_object() -> Scene {
        Scene::hidden_object_scaled(SceneScale::ONE)
    }

    /// [`Scene::hidden_object`] sized for another robot.
    pub fn hidden_object_scaled(k: SceneScale) -> Scene {
        let (x, y, z) = (0.3, 0.8, 1.0);
        let half = 0.1;
        let stand = (z - half) / 2.0;
        Scene::builder()
            .prop("screen", PropKind::Screen, k.v(0.6, 0.025, 0.9), k.at(0.1, 0.5, 0.9))
            .prop("object", PropKind::Target, k.v(half, half, half), k.at(x, y, z))
            .prop("stand", PropKind::Obstacle, k.v(0.05, 0.05, stand), k.at(x, y, stand))
            .build()
            .expect("preset scene is valid")
    }

    /// Paper scenario "look under the table": a high table (top 0.8 × 1.0 × 0.04 m, its
    /// underside 1.10 m above the floor, near edge 0.6 m ahead of the origin, four legs) and
    /// an 8 cm box, `"object"`, fixed under the top 0.21 m behind the near edge. A camera
    /// above the table top never sees it (the top is in the way): from half-sitting (head
    /// camera at about (0.14, 0, 1.40) m) it is hidden; the head camera has to come down to
    /// about 1.30 m (for a camera 0.14 m ahead of the origin; lower when closer to the
    /// table) to see it under the near edge.
    pub fn under_table() -> Scene {
        Scene::under_table_scaled(SceneScale::ONE)
    }

    /// [`Scene::under_table`] sized for another robot.
    pub fn under_table_scaled(k: SceneScale) -> Scene {
        let (near, depth, width, underside, top) = (0.6, 0.8, 1.0, 1.10, 0.04);
        let cx = near + depth / 2.0;
        let leg_h = underside / 2.0;
        let mut b = Scene::builder().prop(
            "table",
            PropKind::Table,
            k.v(depth / 2.0, width / 2.0, top / 2.0),
            k.at(cx, 0.0, underside + top / 2.0),
        );
        for (name, sx, sy) in
            [("fl", 1.0, 1.0), ("fr", 1.0, -1.0), ("bl", -1.0, 1.0), ("br", -1.0, -1.0)]
        {
            b = b.prop(
                &format!("table_leg_{name}"),
                PropKind::Table,
                k.v(0.02, 0.02, leg_h),
                k.at(cx - sx * (depth / 2.0 - 0.04), sy * (width / 2.0 - 0.04), leg_h),
            );
        }
        b.prop(
            "object",
            PropKind::Target,
            k.v(0.04, 0.04, 0.04),
            k.at(near + 0.21, 0.0, underside - 0.04),
        )
        .build()
        .expect("preset scene is valid")
    }

    /// Checks names (unique, non-empty), sizes (finite, positive) and poses (finite).
    pub fn validate(&self) -> Result<(), SimError> {
        for (i, p) in self.props.iter().enumerate() {
            if p.name.is_empty() {
                return Err(SimError::Scene(format!("prop {i} has an empty name")));
            }
            if self.props[..i].iter().any(|q| q.name == p.name) {
                return Err(SimError::Scene(format!("two props are called '{}'", p.name)));
            }
            if !p.half_extents.iter().all(|h| h.is_finite() && *h > 0.0) {
                return Err(SimError::Scene(format!(
                    "prop '{}' half extents must be finite and positive",
                    p.name
                )));
            }
            let t = &p.pose.translation.vector;
            let r = p.pose.rotation.coords;
            if !t.iter().chain(r.iter()).all(|v| v.is_finite()) {
                return Err(SimError::Scene(format!("prop '{}' has a non-finite pose", p.name)));
            }
        }
        Ok(())
    }
}

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
}

/// Builder of a [`Scene`].
#[derive(Debug, Clone)]
pub struct SceneBuilder {
    props: Vec<Prop>,
}

impl SceneBuilder {
    /// Adds a box prop: half extents (m) and the pose of its centre.
    pub fn prop(
        mut self,
        name: &str,
        kind: PropKind,
        half_extents: Vector3<f64>,
        pose: Isometry3<f64>,
    ) -> Self {
        self.props.push(Prop { name: name.into(), kind, half_extents, pose });
        self
    }

    /// The validated scene.
    pub fn build(self) -> Result<Scene, SimError> {
        let scene = Scene { props: self.props };
        scene.validate()?;
        Ok(scene)
    }
}
