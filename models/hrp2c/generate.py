#!/usr/bin/env python3
"""Generate hrp2c.urdf, headsteer's own HRP-2-class humanoid, from one table of facts.

    python3 models/hrp2c/generate.py            write hrp2c.urdf next to this script
    python3 models/hrp2c/generate.py --check    exit 1 with a one-line message if hrp2c.urdf
                                                or hrp2c.toml disagree with the table below
    python3 models/hrp2c/generate.py --summary  print mass, CoM and heights in half-sitting

Standard library only. Every number of the model lives in the TABLE section; each one says
"published: <source>" or "estimate: <reasoning>". Sources:
    [K04] Kaneko et al., "Humanoid robot HRP-2", ICRA 2004 (overall figures).
    [OH]  The HRP-2 model used by OpenHRP / jrl-walkgen (offsets, limits, z_c).
    [S09] Sreenivasa et al., "Steering a humanoid robot by its head", IROS 2009.

Frames: SI units. At q = 0 every joint frame is aligned with the world (x forward, y left,
z up): joint origins have zero rpy (only head_camera_optical is rotated, by its fixed
joint), and each axis is +x (roll), +y (pitch) or +z (yaw).
So, as on HRP-2: hip pitch < 0 swings the thigh forward, knee > 0 bends the knee, ankle
pitch < 0 lifts the toes, shoulder pitch > 0 swings the arm back, elbow < 0 bends it.
The left side is the mirror image of the right side (see `mirror`).
"""

import math
import sys
import tomllib
from pathlib import Path

# =================================================================================== TABLE
# --- Overall figures: not used to build the model, but what --summary is compared with.
TARGET_MASS = 58.0            # published [K04]: total mass about 58 kg
TARGET_HEIGHT = 1.54          # published [K04]: height about 1.54 m
TARGET_WAIST_HEIGHT = 0.6487  # published [OH], [S09]: waist height in half-sitting
TARGET_COM_HEIGHT = 0.814     # published [OH]: z_c of HRP-2's preview controller (CoM ~0.81 m)
TARGET_FEET_DISTANCE = 0.19   # published [OH]: sole centres about 0.19 m apart

# --- Kinematic dimensions (metres), each in the frame of the parent joint.
CHEST_OFFSET = (0.032, 0.0, 0.3507)  # published [OH]: waist -> chest joints
HEAD_OFFSET = (-0.007, 0.0, 0.2973)  # published [OH]: chest -> head joints
ANKLE_TO_SOLE = 0.105                # published [OH]: ankle axes -> sole plane
HIP_Y = 0.095         # estimate: half the published ~0.19 m feet distance; hip axes meet here
HIP_Z = 0.0           # estimate: hip pitch axis at the waist origin's height, which with the
                      # legs below gives the published waist height 0.6487 m in half-sitting
THIGH = 0.30          # estimate: 0.3 cos26 + 0.3 cos24 + 0.105 = 0.6487 (published waist height)
SHIN = 0.30           # estimate: see THIGH
SHOULDER = (0.008, -0.25, 0.18)  # estimate (right arm, from chest joints): ~0.5 m shoulder
                                 # span and shoulder height of a 1.54 m humanoid
UPPER_ARM = 0.25      # estimate: shoulder -> elbow; hand tips ~0.59 m high in half-sitting
FOREARM = 0.25        # estimate: elbow -> wrist
GRIPPER_HINGE = (-0.025, 0.0, -0.05)  # estimate: finger hinge on the back of the hand
GRIPPER_TOOL = (0.0, 0.0, -0.12)      # estimate: centre of the hand's lower face
CAMERA = (0.11, 0.0, 0.10)  # estimate: cyclopean eye on the face of the head box, at mid height
FOOT_LENGTH = 0.23    # estimate: sole rectangle, centred under the ankle (no published offset)
FOOT_WIDTH = 0.14     # estimate: see FOOT_LENGTH
FOOT_THICKNESS = 0.05  # estimate: foot plate; its bottom face is the sole plane

# --- Half-sitting, degrees. published [S09]: legs (0, 0, -26, 50, -24, 0), chest and head 0,
# right arm (15, -10, 0, -30, 0, 0, gripper 10), left arm the same with +10 shoulder roll
# (the left side is derived by `mirror`, which flips the sign of roll and yaw angles).
HALF_SITTING_RLEG = (0.0, 0.0, -26.0, 50.0, -24.0, 0.0)
HALF_SITTING_CHEST = (0.0, 0.0)
HALF_SITTING_HEAD = (0.0, 0.0)
HALF_SITTING_RARM = (15.0, -10.0, 0.0, -30.0, 0.0, 0.0, 10.0)
MIN_LIMIT_MARGIN_DEG = 3.0  # project rule: half-sitting at least this far inside every limit

# --- Joints of the right leg, chest, head and right arm.
# (suffix, axis, lower deg, upper deg, velocity rad/s, effort N m, note)
# Velocities and efforts are all estimates sized for a 58 kg humanoid (HRP-2's are not
# published per joint): legs 200-300 N m, torso 150, arms 50-80, head 20.
RLEG_JOINTS = (
    ("JOINT0", "z", -45.0, 30.0, 4.0, 200.0,
     "estimate: HRP-2-like hip yaw; less toe-in than toe-out so the feet do not meet"),
    ("JOINT1", "x", -35.0, 20.0, 4.0, 300.0,
     "estimate: HRP-2-like hip roll; more abduction (negative on the right) than adduction"),
    ("JOINT2", "y", -125.0, 42.0, 4.0, 300.0, "estimate: HRP-2-like hip pitch"),
    ("JOINT3", "y", -2.0, 150.0, 4.0, 300.0,
     "estimate: HRP-2-like knee; -2 deg keeps straight legs (q = 0) inside the limits"),
    ("JOINT4", "y", -75.0, 42.0, 4.0, 250.0, "estimate: HRP-2-like ankle pitch"),
    ("JOINT5", "x", -20.0, 35.0, 4.0, 200.0,
     "estimate: HRP-2-like ankle roll; mirrors hip roll so an abducted foot can stay flat"),
)
CHEST_JOINTS = (
    ("JOINT0", "z", -45.0, 45.0, 3.0, 150.0, "published [OH]: chest yaw +-45 deg"),
    ("JOINT1", "y", -5.0, 60.0, 3.0, 150.0, "published [OH]: chest pitch -5..60 deg"),
)
HEAD_JOINTS = (
    ("JOINT0", "z", -45.0, 45.0, 4.0, 20.0, "published [OH]: head yaw +-45 deg"),
    ("JOINT1", "y", -30.0, 45.0, 4.0, 20.0, "published [OH]: head pitch -30..45 deg"),
)
RARM_JOINTS = (
    ("JOINT0", "y", -180.0, 60.0, 4.0, 80.0, "estimate: HRP-2-like shoulder pitch"),
    ("JOINT1", "x", -95.0, 10.0, 4.0, 80.0,
     "estimate: HRP-2-like shoulder roll; abduction is negative on the right"),
    ("JOINT2", "z", -90.0, 90.0, 4.0, 60.0, "estimate: shoulder yaw"),
    ("JOINT3", "y", -135.0, 2.0, 4.0, 60.0,
     "estimate: elbow; +2 deg keeps a straight arm (q = 0) inside the limits"),
    ("JOINT4", "z", -90.0, 90.0, 4.0, 50.0, "estimate: wrist yaw"),
    ("JOINT5", "y", -90.0, 90.0, 4.0, 50.0, "estimate: wrist pitch"),
    ("JOINT6", "y", -16.0, 60.0, 2.0, 20.0,
     "estimate: one-finger gripper, pitch hinge so both hands open with positive angles"),
)

# --- Links: mass (kg), collision/visual shape, shape centre and CoM in the link frame.
# Shapes: ("box", (x, y, z) sizes), ("cylinder", (radius, length along z)), ("sphere", (r,)).
# Inertia: the uniform solid shape's, about the CoM. All estimates: the published ~58 kg
# [K04] spread as a heavy chest (computers) with a battery backpack, legs ~10 kg, arms
# ~3.5 kg, head ~2.6 kg; then the chest mass and CoM were tuned so that the half-sitting CoM
# is ~0.814 m high (published z_c) and above the middle of the feet (x within 1 cm).
# Shapes are sized to the kinematics above and keep ~1 cm clear of non-adjacent links in
# half-sitting; only the foot boxes touch the ground.
# name: (mass, shape, dims, shape centre, CoM or None for the shape centre, colour)
GREY, BLUE, DARK, RED = "grey", "blue", "dark", "red"
COLOURS = {GREY: (0.75, 0.76, 0.78, 1.0), BLUE: (0.2, 0.35, 0.7, 1.0),
           DARK: (0.25, 0.25, 0.28, 1.0), RED: (0.8, 0.25, 0.2, 1.0)}
LINKS = {
    # waist: pelvis with the hip yaw motors (CoM low, near them), IMU, lower trunk
    "BODY": (7.6, "box", (0.18, 0.25, 0.215), (0.0, 0.0, 0.1825), (0.0, 0.0, 0.16), BLUE),
    # right leg (the left one is its mirror). Hip yaw and hip roll housings are small:
    # their motors sit in BODY and the thigh
    "RLEG_LINK0": (0.6, "cylinder", (0.045, 0.03), (0.0, 0.0, 0.05), None, GREY),
    "RLEG_LINK1": (1.0, "sphere", (0.035,), (0.0, 0.0, 0.0), None, GREY),
    # thigh (hip pitch and knee motors) and shin: boxes along the 0.30 m segments
    "RLEG_LINK2": (4.0, "box", (0.12, 0.11, 0.22), (0.0, 0.0, -0.15), None, GREY),
    "RLEG_LINK3": (2.4, "box", (0.10, 0.10, 0.22), (0.0, 0.0, -0.15), None, GREY),
    # ankle pitch/roll block, then the foot: a plate with the sole rectangle as its bottom
    "RLEG_LINK4": (0.7, "box", (0.09, 0.09, 0.06), (0.0, 0.0, 0.0), None, GREY),
    "RLEG_LINK5": (1.4, "box", (FOOT_LENGTH, FOOT_WIDTH, FOOT_THICKNESS),
                   (0.0, 0.0, FOOT_THICKNESS / 2 - ANKLE_TO_SOLE), None, DARK),
    # chest yaw block, chest (computers; CoM tuned), battery backpack (fixed to the chest)
    "CHEST_LINK0": (1.0, "cylinder", (0.07, 0.05), (0.0, 0.0, -0.03), None, GREY),
    "CHEST_LINK1": (14.2, "box", (0.22, 0.30, 0.26), (0.0, 0.0, 0.14), (-0.025, 0.0, 0.14), BLUE),
    "backpack": (5.3, "box", (0.12, 0.24, 0.22), (-0.17, 0.0, 0.14), None, DARK),
    # neck (head yaw) block and head: box reaching 0.215 m above the head pitch axis, which
    # puts the published 1.54 m between the half-sitting and straight-legged heights
    "HEAD_LINK0": (0.4, "cylinder", (0.035, 0.03), (0.0, 0.0, -0.015), None, GREY),
    "HEAD_LINK1": (2.2, "box", (0.20, 0.18, 0.21), (0.01, 0.0, 0.11), (0.01, 0.0, 0.10), DARK),
    # right arm (the left one is its mirror): shoulder pitch block beside the chest, shoulder
    # roll ball, upper arm, forearm, wrist yaw disc, hand, gripper finger (behind the hand)
    "RARM_LINK0": (0.6, "box", (0.08, 0.07, 0.08), (0.0, 0.065, 0.0), None, GREY),
    "RARM_LINK1": (0.6, "sphere", (0.045,), (0.0, 0.0, 0.0), None, GREY),
    "RARM_LINK2": (0.9, "box", (0.08, 0.08, 0.17), (0.0, 0.0, -0.14), None, GREY),
    "RARM_LINK3": (0.6, "box", (0.07, 0.07, 0.18), (0.0, 0.0, -0.13), None, GREY),
    "RARM_LINK4": (0.3, "cylinder", (0.03, 0.03), (0.0, 0.0, 0.0), None, GREY),
    "RARM_LINK5": (0.4, "box", (0.05, 0.09, 0.10), (0.0, 0.0, -0.07), None, DARK),
    "RARM_LINK6": (0.15, "box", (0.015, 0.06, 0.08), (-0.0075, 0.0, -0.04), None, RED),
}
# =============================================================================== END TABLE

URDF_PATH = Path(__file__).with_name("hrp2c.urdf")
TOML_PATH = Path(__file__).with_name("hrp2c.toml")
AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
ORDER = ([f"RLEG_JOINT{i}" for i in range(6)] + [f"LLEG_JOINT{i}" for i in range(6)]
         + ["CHEST_JOINT0", "CHEST_JOINT1", "HEAD_JOINT0", "HEAD_JOINT1"]
         + [f"RARM_JOINT{i}" for i in range(7)] + [f"LARM_JOINT{i}" for i in range(7)])


class Model:
    """Links and joints in file order; joints are dicts, links name -> dict or None (frame)."""

    def __init__(self):
        self.links = {}
        self.joints = []

    def link(self, name, spec):
        if name in self.links:
            raise ValueError(f"duplicate link {name}")
        self.links[name] = spec

    def joint(self, **j):
        if j["parent"] not in self.links:
            raise ValueError(f"joint {j['name']}: parent {j['parent']} not defined yet")
        self.joints.append(j)

    def revolute(self, name, parent, xyz, spec, hs_deg, link):
        """Actuated joint `name` and its child link, named by HRP-2's JOINTk -> LINKk rule."""
        _, axis, lo, hi, vel, effort, _note = spec
        child = name.replace("JOINT", "LINK")
        self.joint(name=name, type="revolute", parent=parent, child=child, xyz=xyz,
                   rpy=(0.0, 0.0, 0.0), axis=axis, lower=lo, upper=hi, velocity=vel,
                   effort=effort, half_sitting=hs_deg)
        self.link(child, link)
        return child

    def fixed(self, name, parent, child, xyz, rpy=(0.0, 0.0, 0.0), spec=None):
        self.joint(name=name, type="fixed", parent=parent, child=child, xyz=xyz, rpy=rpy)
        self.link(child, spec)


def link_spec(row, mirrored=False):
    mass, shape, dims, centre, com, colour = row
    com = centre if com is None else com
    if mirrored:
        centre, com = flip_y(centre), flip_y(com)
    return dict(mass=mass, shape=shape, dims=dims, centre=centre, com=com, colour=colour,
                inertia=inertia(mass, shape, dims))


def flip_y(v):
    return (v[0], -v[1], v[2])


def mirror(spec, hs_deg):
    """Right-side joint -> left side: mirror about the sagittal plane (y -> -y).

    Pitch (y) axes are unchanged by the mirror; roll (x) and yaw (z) angles change sign, so
    their limits (lo, hi) become (-hi, -lo) and their half-sitting angle is negated."""
    suffix, axis, lo, hi, vel, effort, note = spec
    if axis == "y":
        return spec, hs_deg
    return (suffix, axis, -hi, -lo, vel, effort, note), 0.0 - hs_deg  # 0.0 - x: no -0.0


def inertia(mass, shape, dims):
    """Principal moments (ixx, iyy, izz) of a uniform solid about its centre."""
    if shape == "box":
        x, y, z = dims
        return (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12,
                mass * (x * x + y * y) / 12)
    if shape == "cylinder":
        r, length = dims
        side = mass * (3 * r * r + length * length) / 12
        return (side, side, mass * r * r / 2)
    if shape == "sphere":
        i = 2 * mass * dims[0] ** 2 / 5
        return (i, i, i)
    raise ValueError(f"unknown shape {shape}")


def build():
    m = Model()
    m.link("BODY", link_spec(LINKS["BODY"]))
    for side in ("R", "L"):
        parent = "BODY"
        offsets = [(0.0, -HIP_Y, HIP_Z), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0),
                   (0.0, 0.0, -THIGH), (0.0, 0.0, -SHIN), (0.0, 0.0, 0.0)]
        for spec, hs, xyz in zip(RLEG_JOINTS, HALF_SITTING_RLEG, offsets):
            if side == "L":
                spec, hs = mirror(spec, hs)
                xyz = flip_y(xyz)
            row = LINKS[f"RLEG_LINK{spec[0][-1]}"]
            parent = m.revolute(f"{side}LEG_{spec[0]}", parent, xyz, spec, hs,
                                link_spec(row, mirrored=side == "L"))
        m.fixed(f"{side.lower()}_sole_joint", parent, f"{side.lower()}_sole",
                (0.0, 0.0, -ANKLE_TO_SOLE))
    m.revolute("CHEST_JOINT0", "BODY", CHEST_OFFSET, CHEST_JOINTS[0], HALF_SITTING_CHEST[0],
               link_spec(LINKS["CHEST_LINK0"]))
    m.revolute("CHEST_JOINT1", "CHEST_LINK0", (0.0, 0.0, 0.0), CHEST_JOINTS[1],
               HALF_SITTING_CHEST[1], link_spec(LINKS["CHEST_LINK1"]))
    # The one fixed link with mass: a loader must merge it into CHEST_LINK1.
    m.fixed("backpack_joint", "CHEST_LINK1", "backpack", (0.0, 0.0, 0.0),
            spec=link_spec(LINKS["backpack"]))
    m.revolute("HEAD_JOINT0", "CHEST_LINK1", HEAD_OFFSET, HEAD_JOINTS[0], HALF_SITTING_HEAD[0],
               link_spec(LINKS["HEAD_LINK0"]))
    m.revolute("HEAD_JOINT1", "HEAD_LINK0", (0.0, 0.0, 0.0), HEAD_JOINTS[1],
               HALF_SITTING_HEAD[1], link_spec(LINKS["HEAD_LINK1"]))
    m.fixed("head_camera_joint", "HEAD_LINK1", "head_camera", CAMERA)
    # Optical convention: z forward, x right, y down.
    m.fixed("head_camera_optical_joint", "head_camera", "head_camera_optical", (0.0, 0.0, 0.0),
            rpy=(-math.pi / 2, 0.0, -math.pi / 2))
    for side in ("R", "L"):
        parent = "CHEST_LINK1"
        offsets = [SHOULDER, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, -UPPER_ARM),
                   (0.0, 0.0, -FOREARM), (0.0, 0.0, 0.0), GRIPPER_HINGE]
        for spec, hs, xyz in zip(RARM_JOINTS, HALF_SITTING_RARM, offsets):
            if side == "L":
                spec, hs = mirror(spec, hs)
                xyz = flip_y(xyz)
            row = LINKS[f"RARM_LINK{spec[0][-1]}"]
            parent = m.revolute(f"{side}ARM_{spec[0]}", parent, xyz, spec, hs,
                                link_spec(row, mirrored=side == "L"))
        hand = f"{side}ARM_LINK5"
        tool = GRIPPER_TOOL if side == "R" else flip_y(GRIPPER_TOOL)
        m.fixed(f"{side.lower()}_gripper_joint", hand, f"{side.lower()}_gripper", tool)
    validate(m)
    return m


def validate(m):
    """Refuse to write a model that breaks the contract in models/README.md."""
    names = [j["name"] for j in m.joints if j["type"] == "revolute"]
    if names != ORDER:
        raise ValueError(f"actuated joints out of order: {names}")
    for j in m.joints:
        if j["type"] != "revolute":
            continue
        margin = min(j["half_sitting"] - j["lower"], j["upper"] - j["half_sitting"])
        if margin < MIN_LIMIT_MARGIN_DEG:
            raise ValueError(f"{j['name']}: half-sitting only {margin} deg inside its limits")
        if not (j["lower"] <= 0.0 <= j["upper"]):
            raise ValueError(f"{j['name']}: q = 0 outside its limits")
    for name, spec in m.links.items():
        if spec is None:
            continue
        a, b, c = spec["inertia"]
        if spec["mass"] <= 0 or min(a, b, c) <= 0 or a + b < c or b + c < a or a + c < b:
            raise ValueError(f"{name}: invalid mass or inertia")


# ------------------------------------------------------------------------------ URDF text
def num(x):
    """Fixed float formatting: 9 significant digits, no negative zero."""
    s = "%.9g" % x
    return "0" if s in ("-0", "0") else s


def vec(v):
    return " ".join(num(x) for x in v)


def geometry(spec):
    if spec["shape"] == "box":
        return f'<box size="{vec(spec["dims"])}"/>'
    if spec["shape"] == "cylinder":
        r, length = spec["dims"]
        return f'<cylinder radius="{num(r)}" length="{num(length)}"/>'
    return f'<sphere radius="{num(spec["dims"][0])}"/>'


def link_xml(name, spec):
    if spec is None:
        return [f'  <link name="{name}"/>']
    ixx, iyy, izz = spec["inertia"]
    rgba = vec(COLOURS[spec["colour"]])
    geo = geometry(spec)
    origin = f'<origin xyz="{vec(spec["centre"])}" rpy="0 0 0"/>'
    return [
        f'  <link name="{name}">',
        "    <inertial>",
        f'      <origin xyz="{vec(spec["com"])}" rpy="0 0 0"/>',
        f'      <mass value="{num(spec["mass"])}"/>',
        f'      <inertia ixx="{num(ixx)}" ixy="0" ixz="0" iyy="{num(iyy)}" iyz="0"'
        f' izz="{num(izz)}"/>',
        "    </inertial>",
        "    <visual>",
        f"      {origin}",
        f"      <geometry>{geo}</geometry>",
        f'      <material name="hrp2c_{spec["colour"]}"><color rgba="{rgba}"/></material>',
        "    </visual>",
        "    <collision>",
        f"      {origin}",
        f"      <geometry>{geo}</geometry>",
        "    </collision>",
        "  </link>",
    ]


def joint_xml(j):
    out = [
        f'  <joint name="{j["name"]}" type="{j["type"]}">',
        f'    <parent link="{j["parent"]}"/>',
        f'    <child link="{j["child"]}"/>',
        f'    <origin xyz="{vec(j["xyz"])}" rpy="{vec(j["rpy"])}"/>',
    ]
    if j["type"] == "revolute":
        out += [
            f'    <axis xyz="{vec(AXES[j["axis"]])}"/>',
            f'    <limit lower="{num(math.radians(j["lower"]))}"'
            f' upper="{num(math.radians(j["upper"]))}"'
            f' velocity="{num(j["velocity"])}" effort="{num(j["effort"])}"/>',
        ]
    return out + ["  </joint>"]


def urdf_text(m):
    out = [
        '<?xml version="1.0"?>',
        "<!-- Generated by models/hrp2c/generate.py; do not edit: change the table there and",
        "     run `python3 models/hrp2c/generate.py`. Sources and estimates: models/README.md. -->",
        '<robot name="hrp2c">',
    ]
    out += link_xml("BODY", m.links["BODY"])
    for j in m.joints:
        out += joint_xml(j)
        out += link_xml(j["child"], m.links[j["child"]])
    out.append("</robot>")
    return "\n".join(out) + "\n"


# ------------------------------------------------------------------- forward kinematics
def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def apply(r, v):
    return [sum(r[i][k] * v[k] for k in range(3)) for i in range(3)]


def axis_angle(axis, q):
    x, y, z = axis
    c, s, t = math.cos(q), math.sin(q), 1 - math.cos(q)
    return [[c + x * x * t, x * y * t - z * s, x * z * t + y * s],
            [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
            [z * x * t - y * s, z * y * t + x * s, c + z * z * t]]


def rpy_matrix(rpy):
    r, p, y = rpy
    return matmul(axis_angle((0, 0, 1), y), matmul(axis_angle((0, 1, 0), p),
                                                   axis_angle((1, 0, 0), r)))


def forward(m, q_deg):
    """World pose (R, p) of every link with BODY at the origin; q_deg: name -> degrees."""
    poses = {"BODY": ([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]], [0.0, 0.0, 0.0])}
    for j in m.joints:
        r, p = poses[j["parent"]]
        p = [a + b for a, b in zip(p, apply(r, j["xyz"]))]
        r = matmul(r, rpy_matrix(j["rpy"]))
        if j["type"] == "revolute":
            r = matmul(r, axis_angle(AXES[j["axis"]], math.radians(q_deg.get(j["name"], 0.0))))
        poses[j["child"]] = (r, p)
    return poses


def shape_min_max_z(spec, pose):
    """Lowest and highest world z of a link's collision shape."""
    r, p = pose
    c = [a + b for a, b in zip(p, apply(r, spec["centre"]))]
    if spec["shape"] == "sphere":
        h = spec["dims"][0]
    elif spec["shape"] == "box":
        h = sum(abs(r[2][k]) * spec["dims"][k] / 2 for k in range(3))
    else:
        rad, length = spec["dims"]
        az = abs(r[2][2])
        h = az * length / 2 + rad * math.sqrt(max(0.0, 1 - az * az))
    return c[2] - h, c[2] + h


def summary(m):
    hs = {j["name"]: j["half_sitting"] for j in m.joints if j["type"] == "revolute"}
    poses = forward(m, hs)
    r_sole, l_sole = poses["r_sole"][1], poses["l_sole"][1]
    mid = [(a + b) / 2 for a, b in zip(r_sole, l_sole)]
    # World frame: on the ground, midway between the sole centres; BODY upright above it.
    world = {k: (r, [a - b for a, b in zip(p, mid)]) for k, (r, p) in poses.items()}
    mass = sum(s["mass"] for s in m.links.values() if s)
    com = [0.0, 0.0, 0.0]
    for name, s in m.links.items():
        if s:
            r, p = world[name]
            c = [a + b for a, b in zip(p, apply(r, s["com"]))]
            com = [a + s["mass"] * b / mass for a, b in zip(com, c)]
    tilt = max(math.degrees(math.acos(min(1.0, world[f][0][2][2])))
               for f in ("r_sole", "l_sole"))
    clearance = min((shape_min_max_z(s, world[n])[0], n) for n, s in m.links.items()
                    if s and n not in ("RLEG_LINK5", "LLEG_LINK5"))
    head_top = shape_min_max_z(m.links["HEAD_LINK1"], world["HEAD_LINK1"])[1]
    feet_bottom = [shape_min_max_z(m.links[f], world[f])[0]
                   for f in ("RLEG_LINK5", "LLEG_LINK5")]
    straight = forward(m, {})
    straight_top = (shape_min_max_z(m.links["HEAD_LINK1"], straight["HEAD_LINK1"])[1]
                    - straight["r_sole"][1][2])
    feet = math.dist(r_sole, l_sole)
    groups = {}
    for name, s in m.links.items():
        if s:
            key = name.split("_")[0] if name[1:4] in ("LEG", "ARM") else "torso+head"
            groups[key] = groups.get(key, 0.0) + s["mass"]
    def pct(value, target):
        return f"{100 * (value / target - 1):+.2f}%"

    cam = world["head_camera"][1]
    masses = ", ".join(f"{n} {s['mass']:g}" for n, s in m.links.items()
                       if s and not n.startswith("L"))
    lines = [
        "hrp2c half-sitting (world: ground, midway between sole centres; x forward, z up)",
        f"  total mass      {mass:.3f} kg   (published ~{TARGET_MASS} kg,"
        f" {pct(mass, TARGET_MASS)})",
        f"  CoM             x {com[0]:+.4f}  y {com[1]:+.4f}  z {com[2]:.4f} m"
        f"   (z_c {TARGET_COM_HEIGHT} m, {pct(com[2], TARGET_COM_HEIGHT)})",
        f"  waist height    {world['BODY'][1][2]:.4f} m   (published {TARGET_WAIST_HEIGHT} m)",
        f"  head height     {world['HEAD_LINK1'][1][2]:.4f} m   (HEAD_LINK1 origin, pitch axis)",
        f"  camera          z {cam[2]:.4f} m, x {cam[0]:+.4f} m (head_camera)",
        f"  top of head     {head_top:.4f} m   (published ~{TARGET_HEIGHT} m,"
        f" {pct(head_top, TARGET_HEIGHT)}); straight legs {straight_top:.4f} m"
        f" ({pct(straight_top, TARGET_HEIGHT)})",
        f"  foot spacing    {feet:.4f} m   (published ~{TARGET_FEET_DISTANCE} m; sole centres)",
        f"  sole z          {r_sole[2]:+.4f} / {l_sole[2]:+.4f} m in BODY, 0 in world;"
        f" tilt {tilt:.1g} deg; foot box bottoms {feet_bottom[0]:+.1e} / {feet_bottom[1]:+.1e} m",
        f"  lowest non-foot collision point {clearance[0]:.4f} m ({clearance[1]})",
        "  mass by group   " + ", ".join(f"{k} {v:.2f}" for k, v in groups.items()) + " kg",
        f"  link masses     {masses} kg (left links mirror the right ones)",
    ]
    return "\n".join(lines)


# ------------------------------------------------------------------------------- checks
def check_toml(m):
    """The TOML is hand-written; its model-dependent parts must agree with this table."""
    try:
        cfg = tomllib.loads(TOML_PATH.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as e:
        return f"cannot read {TOML_PATH.name}: {e}"
    if cfg.get("urdf") != URDF_PATH.name:
        return f"{TOML_PATH.name}: urdf must be \"{URDF_PATH.name}\""
    for key, frame in cfg.get("frames", {}).items():
        if frame not in m.links:
            return f"{TOML_PATH.name}: frames.{key} = \"{frame}\" is not a link of the model"
    hs = cfg.get("half_sitting", {})
    for j in m.joints:
        if j["type"] == "revolute" and float(hs.get(j["name"], 0.0)) != j["half_sitting"]:
            return (f"{TOML_PATH.name}: half_sitting.{j['name']} = {hs.get(j['name'], 0.0)},"
                    f" generator says {j['half_sitting']}")
    unknown = set(hs) - set(ORDER)
    if unknown:
        return f"{TOML_PATH.name}: half_sitting names unknown joints {sorted(unknown)}"
    feet = cfg.get("feet", {})
    if feet.get("length") != FOOT_LENGTH or feet.get("width") != FOOT_WIDTH:
        return f"{TOML_PATH.name}: feet must be length {FOOT_LENGTH}, width {FOOT_WIDTH}"
    return None


def main(argv):
    args = set(argv)
    if not args <= {"--check", "--summary"}:
        print(f"usage: {Path(__file__).name} [--check] [--summary]", file=sys.stderr)
        return 2
    try:
        model = build()
    except ValueError as e:
        print(f"hrp2c: bad table: {e}", file=sys.stderr)
        return 1
    text = urdf_text(model)
    if "--check" in args:
        try:
            on_disk = URDF_PATH.read_text(encoding="utf-8")
        except OSError as e:
            print(f"hrp2c: cannot read {URDF_PATH.name}: {e}", file=sys.stderr)
            return 1
        if on_disk != text:
            print(f"hrp2c: {URDF_PATH.name} is out of date; run python3 models/hrp2c/generate.py",
                  file=sys.stderr)
            return 1
        problem = check_toml(model)
        if problem:
            print(f"hrp2c: {problem}", file=sys.stderr)
            return 1
    elif "--summary" not in args:
        with open(URDF_PATH, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        n_fixed = sum(j["type"] == "fixed" for j in model.joints)
        print(f"wrote {URDF_PATH} ({len(model.links)} links, {len(ORDER)} revolute and"
              f" {n_fixed} fixed joints)")
    if "--summary" in args:
        print(summary(model))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
