//! JSON Schemas of the log's channels, written from the published field definitions of
//! Foxglove's schemas (docs.foxglove.dev, "Message schemas") and, for the project's own
//! messages, from the message structs re-exported by [`crate::log`].

use serde_json::{Value, json};

/// Schema names, as Foxglove recognises them (theirs) or as the project names them (ours).
pub mod names {
    /// The 6D command (ours).
    pub const INPUT: &str = "headsteer.Input";
    /// The controller's state after a tick (ours).
    pub const CONTROLLER_STATE: &str = "headsteer.ControllerState";
    /// Planned and executed footsteps (ours).
    pub const FOOTSTEPS: &str = "headsteer.Footsteps";
    /// What the simulated world measured (ours).
    pub const SIM_MEASURED: &str = "headsteer.SimMeasured";
    /// Foxglove: every link's pose.
    pub const FRAME_TRANSFORMS: &str = "foxglove.FrameTransforms";
    /// Foxglove: 3D scene entities.
    pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";
    /// Foxglove: a log line.
    pub const LOG: &str = "foxglove.Log";
    /// Foxglove: an uncompressed image.
    pub const RAW_IMAGE: &str = "foxglove.RawImage";
    /// Foxglove: a pinhole camera's calibration.
    pub const CAMERA_CALIBRATION: &str = "foxglove.CameraCalibration";
    /// The URDF text, as ROS publishes `robot_description`.
    pub const STRING: &str = "std_msgs/String";
}

fn number(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

fn integer(description: &str) -> Value {
    json!({ "type": "integer", "minimum": 0, "description": description })
}

fn boolean(description: &str) -> Value {
    json!({ "type": "boolean", "description": description })
}

fn string(description: &str) -> Value {
    json!({ "type": "string", "description": description })
}

fn array(items: Value, description: &str) -> Value {
    json!({ "type": "array", "items": items, "description": description })
}

/// An object whose listed properties are all required.
fn object(title: &str, description: &str, props: Vec<(&str, Value)>) -> Value {
    let required: Vec<&str> = props.iter().map(|(k, _)| *k).collect();
    let properties: serde_json::Map<String, Value> =
        props.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    json!({
        "title": title,
        "description": description,
        "type": "object",
        "properties": properties,
        "required": required,
    })
}

fn time(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "time",
        "description": description,
        "properties": {
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 },
        },
        "required": ["sec", "nsec"],
    })
}

fn duration(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "duration",
        "description": description,
        "properties": {
            "sec": { "type": "integer" },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 },
        },
        "required": ["sec", "nsec"],
    })
}

fn vector3(title: &str, description: &str) -> Value {
    object(
        title,
        description,
        vec![("x", number("x (m)")), ("y", number("y (m)")), ("z", number("z (m)"))],
    )
}

fn vector2(description: &str) -> Value {
    object("headsteer.Vector2", description, vec![("x", number("x (m)")), ("y", number("y (m)"))])
}

fn quaternion(description: &str) -> Value {
    object(
        "foxglove.Quaternion",
        description,
        vec![("x", number("x")), ("y", number("y")), ("z", number("z")), ("w", number("w"))],
    )
}

fn pose(description: &str) -> Value {
    object(
        "foxglove.Pose",
        description,
        vec![
            ("position", vector3("foxglove.Vector3", "position (m)")),
            ("orientation", quaternion("orientation (unit quaternion)")),
        ],
    )
}

fn color(description: &str) -> Value {
    object(
        "foxglove.Color",
        description,
        vec![
            ("r", number("red, 0 to 1")),
            ("g", number("green, 0 to 1")),
            ("b", number("blue, 0 to 1")),
            ("a", number("alpha, 0 to 1")),
        ],
    )
}

fn enumeration(title: &str, description: &str, values: &[(&str, u8)]) -> Value {
    let one_of: Vec<Value> =
        values.iter().map(|(name, v)| json!({ "title": name, "const": v })).collect();
    json!({ "title": title, "description": description, "oneOf": one_of })
}

fn axes(description: &str) -> Value {
    json!({
        "type": "array",
        "description": description,
        "items": { "type": ["number", "null"] },
        "minItems": 6,
        "maxItems": 6,
    })
}

fn foot_name() -> Value {
    json!({ "type": "string", "enum": ["left", "right"], "description": "which foot" })
}

/// `headsteer.Input`.
pub fn input() -> Value {
    object(
        names::INPUT,
        "A 6D mouse command: x, y, z, roll, pitch, yaw, each in [-1, 1], in the head's own frame",
        vec![
            ("timestamp", time("simulated time of the tick")),
            ("tick", integer("control tick (1 is the first command)")),
            (
                "axes",
                axes(
                    "x y z roll pitch yaw; null where the given value was not a finite number \
                     (such a command is refused)",
                ),
            ),
            ("buttons", integer("button flags (bit 0 left, bit 1 right)")),
        ],
    )
}

fn foot_pose() -> Value {
    object(
        "headsteer.FootPose",
        "a sole frame on the ground",
        vec![
            ("position", vector3("foxglove.Vector3", "sole centre, world frame (m)")),
            ("yaw", number("yaw about world z (rad)")),
        ],
    )
}

/// `headsteer.ControllerState`.
pub fn controller_state() -> Value {
    object(
        names::CONTROLLER_STATE,
        "The controller's state after a tick. World frame, SI units, radians",
        vec![
            ("timestamp", time("simulated time")),
            ("tick", integer("control tick (0 is the initial state)")),
            ("time", number("simulated time (s)")),
            (
                "phase",
                json!({
                    "type": "string",
                    "enum": ["steering", "stopping", "straightening", "stepping", "recovering"],
                    "description": "stepping phase",
                }),
            ),
            (
                "support",
                json!({
                    "type": "string",
                    "enum": ["double", "left", "right"],
                    "description": "feet on the ground: both, or only the named one",
                }),
            ),
            ("steps", integer("steps executed so far")),
            ("com", vector3("foxglove.Vector3", "centre of mass (m)")),
            ("zmp", vector2("ZMP of the cart-table model (m)")),
            ("base", pose("base (waist) pose")),
            ("head", pose("head frame pose")),
            ("head_target", pose("head target pose")),
            (
                "feet",
                object(
                    "headsteer.Feet",
                    "sole poses",
                    vec![("left", foot_pose()), ("right", foot_pose())],
                ),
            ),
            (
                "support_polygon",
                array(vector2("a vertex (m)"), "support polygon, counter-clockwise"),
            ),
            (
                "q",
                array(
                    json!({ "type": "number" }),
                    "joint positions (rad), model order (channel metadata joint_names)",
                ),
            ),
            ("refused", boolean("whether this tick's command was refused")),
            ("refused_total", integer("commands refused so far")),
            ("failures", integer("ticks whose IK or stepper failed so far")),
        ],
    )
}

/// `headsteer.Footsteps`.
pub fn footsteps() -> Value {
    let step = object(
        "headsteer.Footstep",
        "a footstep: the swing foot lands at the pose",
        vec![
            ("foot", foot_name()),
            ("position", vector3("foxglove.Vector3", "landing sole centre (m)")),
            ("yaw", number("landing yaw (rad)")),
        ],
    );
    object(
        names::FOOTSTEPS,
        "Every footstep planned so far; the first `executed` of them have touched down",
        vec![
            ("timestamp", time("simulated time")),
            ("tick", integer("control tick")),
            ("planned", array(step, "planned footsteps, in order")),
            ("executed", integer("how many of the planned footsteps have touched down")),
        ],
    )
}

/// `headsteer.SimMeasured`.
pub fn sim_measured() -> Value {
    let contact = object(
        "headsteer.FootContact",
        "contact of one sole with the ground",
        vec![
            ("foot", foot_name()),
            ("force", vector3("foxglove.Vector3", "total contact force on the sole (N)")),
            (
                "cop",
                json!({
                    "anyOf": [vector2("centre of pressure (m)"), { "type": "null" }],
                    "description": "centre of pressure; null without contact",
                }),
            ),
        ],
    );
    object(
        names::SIM_MEASURED,
        "What the simulated world measured after a tick. World frame, SI units, radians",
        vec![
            ("timestamp", time("simulated time")),
            ("tick", integer("control tick")),
            ("q", array(json!({ "type": "number" }), "measured joint positions (rad)")),
            ("base", pose("measured base pose")),
            ("feet", array(contact, "left, then right")),
            (
                "cop",
                json!({
                    "anyOf": [vector2("combined centre of pressure (m)"), { "type": "null" }],
                    "description": "combined centre of pressure; null without contact",
                }),
            ),
            ("fell", boolean("whether the robot has fallen")),
        ],
    )
}

/// `foxglove.FrameTransforms`.
pub fn frame_transforms() -> Value {
    let transform = object(
        "foxglove.FrameTransform",
        "A transform between two reference frames in 3D space",
        vec![
            ("timestamp", time("Timestamp of transform")),
            ("parent_frame_id", string("Name of the parent frame")),
            ("child_frame_id", string("Name of the child frame")),
            ("translation", vector3("foxglove.Vector3", "Translation component of the transform")),
            ("rotation", quaternion("Rotation component of the transform")),
        ],
    );
    object(
        names::FRAME_TRANSFORMS,
        "An array of FrameTransform messages",
        vec![("transforms", array(transform, "Array of transforms"))],
    )
}

/// `foxglove.SceneUpdate` (the primitives this log uses are spelled out; the others are arrays
/// of objects).
pub fn scene_update() -> Value {
    let any = || json!({ "type": "object" });
    let sphere = object(
        "foxglove.SpherePrimitive",
        "A primitive representing a sphere or ellipsoid",
        vec![
            ("pose", pose("Position of the center of the sphere and orientation of the sphere")),
            ("size", vector3("foxglove.Vector3", "Size (diameter) of the sphere along each axis")),
            ("color", color("Color of the sphere")),
        ],
    );
    let cube = object(
        "foxglove.CubePrimitive",
        "A primitive representing a cube or rectangular prism",
        vec![
            ("pose", pose("Position of the center of the cube and orientation of the cube")),
            ("size", vector3("foxglove.Vector3", "Size of the cube along each axis")),
            ("color", color("Color of the cube")),
        ],
    );
    let line = object(
        "foxglove.LinePrimitive",
        "A primitive representing a series of points connected by lines",
        vec![
            (
                "type",
                enumeration(
                    "foxglove.LineType",
                    "Drawing primitive to use for lines",
                    &[("LINE_STRIP", 0), ("LINE_LOOP", 1), ("LINE_LIST", 2)],
                ),
            ),
            ("pose", pose("Origin of lines relative to reference frame")),
            ("thickness", number("Line thickness")),
            ("scale_invariant", boolean("Whether thickness is in screen pixels (true) or m")),
            ("points", array(vector3("foxglove.Point3", "a point"), "Points along the line")),
            ("color", color("Solid color to use for the whole line")),
            ("colors", array(color("a color"), "Per-point colors")),
            ("indices", array(json!({ "type": "integer", "minimum": 0 }), "Indices into points")),
        ],
    );
    let triangles = object(
        "foxglove.TriangleListPrimitive",
        "A primitive representing a set of triangles or a surface tiled by triangles",
        vec![
            ("pose", pose("Origin of triangles relative to reference frame")),
            ("points", array(vector3("foxglove.Point3", "a point"), "Vertices")),
            ("color", color("Solid color to use for the whole shape")),
            ("colors", array(color("a color"), "Per-vertex colors")),
            ("indices", array(json!({ "type": "integer", "minimum": 0 }), "Indices into points")),
        ],
    );
    let text = object(
        "foxglove.TextPrimitive",
        "A primitive representing a text label",
        vec![
            ("pose", pose("Position of the center of the text box and orientation of the text")),
            ("billboard", boolean("Whether the text should respect pose.orientation")),
            ("font_size", number("Font size (height of one line of text)")),
            ("scale_invariant", boolean("Whether font_size is in screen pixels")),
            ("color", color("Color of the text")),
            ("text", string("Text")),
        ],
    );
    let key_value = object(
        "foxglove.KeyValuePair",
        "A key with its associated value",
        vec![("key", string("Key")), ("value", string("Value"))],
    );
    let entity = object(
        "foxglove.SceneEntity",
        "A visual element in a 3D scene",
        vec![
            ("timestamp", time("Timestamp of the entity")),
            ("frame_id", string("Frame of reference")),
            ("id", string("Identifier for the entity")),
            ("lifetime", duration("Time after which the entity is removed; zero: never")),
            ("frame_locked", boolean("Whether the entity follows frame_id as it moves")),
            ("metadata", array(key_value, "Additional user-provided metadata")),
            ("arrows", array(any(), "Arrow primitives")),
            ("cubes", array(cube, "Cube primitives")),
            ("spheres", array(sphere, "Sphere primitives")),
            ("cylinders", array(any(), "Cylinder primitives")),
            ("lines", array(line, "Line primitives")),
            ("triangles", array(triangles, "Triangle list primitives")),
            ("texts", array(text, "Text primitives")),
            ("models", array(any(), "Model primitives")),
        ],
    );
    let deletion = object(
        "foxglove.SceneEntityDeletion",
        "Command to remove previously published entities",
        vec![
            ("timestamp", time("Only matching entities earlier than this are deleted")),
            (
                "type",
                enumeration(
                    "foxglove.SceneEntityDeletionType",
                    "Type of deletion action to perform",
                    &[("MATCHING_ID", 0), ("ALL", 1)],
                ),
            ),
            ("id", string("Identifier which must match if type is MATCHING_ID")),
        ],
    );
    object(
        names::SCENE_UPDATE,
        "An update to the entities displayed in a 3D scene",
        vec![
            ("deletions", array(deletion, "Scene entities to delete")),
            ("entities", array(entity, "Scene entities to add or replace")),
        ],
    )
}

/// `foxglove.Log`.
pub fn log() -> Value {
    object(
        names::LOG,
        "A log message",
        vec![
            ("timestamp", time("Timestamp of log message")),
            (
                "level",
                enumeration(
                    "foxglove.LogLevel",
                    "Log level",
                    &[
                        ("UNKNOWN", 0),
                        ("DEBUG", 1),
                        ("INFO", 2),
                        ("WARNING", 3),
                        ("ERROR", 4),
                        ("FATAL", 5),
                    ],
                ),
            ),
            ("message", string("Log message")),
            ("name", string("Process or node name")),
            ("file", string("Filename")),
            ("line", integer("Line number in the file")),
        ],
    )
}

/// `std_msgs/String`.
pub fn string_msg() -> Value {
    object(names::STRING, "A string (here: the robot's URDF)", vec![("data", string("the text"))])
}

/// `foxglove.RawImage`.
pub fn raw_image() -> Value {
    object(
        names::RAW_IMAGE,
        "A raw image",
        vec![
            ("timestamp", time("Timestamp of image")),
            (
                "frame_id",
                string("Frame of reference for the image (optical: x right, y down, z forward)"),
            ),
            ("width", integer("Image width")),
            ("height", integer("Image height")),
            ("encoding", string("Encoding of the raw image data (rgb8)")),
            ("step", integer("Byte length of a single row")),
            (
                "data",
                json!({ "type": "string", "contentEncoding": "base64", "description": "Raw image data" }),
            ),
        ],
    )
}

/// `foxglove.CameraCalibration`.
pub fn camera_calibration() -> Value {
    let numbers = |n: usize, d: &str| json!({ "type": "array", "items": { "type": "number" }, "minItems": n, "maxItems": n, "description": d });
    object(
        names::CAMERA_CALIBRATION,
        "Camera calibration parameters",
        vec![
            ("timestamp", time("Timestamp of calibration data")),
            ("frame_id", string("Frame of reference for the camera (optical)")),
            ("width", integer("Image width")),
            ("height", integer("Image height")),
            ("distortion_model", string("Name of distortion model")),
            (
                "D",
                json!({ "type": "array", "items": { "type": "number" }, "description": "Distortion parameters" }),
            ),
            ("K", numbers(9, "Intrinsic camera matrix (3x3 row-major matrix)")),
            ("R", numbers(9, "Rectification matrix (3x3 row-major matrix)")),
            ("P", numbers(12, "Projection/camera matrix (3x4 row-major matrix)")),
        ],
    )
}
