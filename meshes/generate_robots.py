#!/usr/bin/env python3
"""Generate the two robots of the dissertation (Tables 7-1, 7-2) as URDF + binary STL meshes.

    python3 meshes/generate_robots.py              # writes meshes/{small,adult}/*.urdf, *.stl
    python3 meshes/generate_robots.py --check      # regenerate in memory, fail if files differ
    python3 meshes/generate_robots.py --markdown   # link / joint tables for docs/ROBOTS.md

Every link is a union of simple solids (boxes, cylinders) in the link frame. A link's mass is
given (the mass budget below); its density is that mass over the solids' volume, so the inertia
is the exact inertia of a uniform-density body of that shape: positive definite and satisfying
the triangle inequality by construction. Overlapping solids count their overlap twice, which is
still a physical (denser) body.

Conventions: x forward, y left, z up; zero posture = standing straight, arms down; the link frame
is the joint frame (URDF). The leg chain is hip_yaw -> hip_roll -> hip_pitch -> knee_pitch ->
ankle_pitch -> ankle_roll (Fig. 2-4); the foot is the ankle-roll link with a massless sole frame
(l_sole / r_sole) at the bottom of the foot, under the ankle. Pitch joints turn about +y, roll
about +x, yaw about +z on both sides, so a crouch is hip pitch < 0, knee > 0, ankle pitch < 0.

Standard library only; output is byte-for-byte deterministic.
"""
import math
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
CYL_SEGMENTS = 16


# ----------------------------------------------------------------------------- solids

class Box:
    def __init__(self, center, size):
        self.center, self.size = tuple(center), tuple(size)

    def volume(self):
        a, b, c = self.size
        return a * b * c

    def inertia_unit_mass(self):
        """Diagonal inertia about the centre, per kg, in the link axes."""
        a, b, c = self.size
        return ((b * b + c * c) / 12.0, (a * a + c * c) / 12.0, (a * a + b * b) / 12.0)

    def mirrored(self):
        x, y, z = self.center
        return Box((x, -y, z), self.size)

    def triangles(self):
        cx, cy, cz = self.center
        hx, hy, hz = (s / 2.0 for s in self.size)
        v = [(cx + sx * hx, cy + sy * hy, cz + sz * hz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
        # vertex index = 4*ix + 2*iy + iz; faces as outward-wound quads
        quads = [(0, 1, 3, 2), (4, 6, 7, 5),   # -x, +x
                 (0, 4, 5, 1), (2, 3, 7, 6),   # -y, +y
                 (0, 2, 6, 4), (1, 5, 7, 3)]   # -z, +z
        tris = []
        for a, b, c, d in quads:
            tris.append((v[a], v[b], v[c]))
            tris.append((v[a], v[c], v[d]))
        return tris


class Cylinder:
    """Solid cylinder of radius r and length h along a principal axis ('x', 'y' or 'z')."""

    def __init__(self, center, radius, length, axis):
        self.center, self.radius, self.length, self.axis = tuple(center), radius, length, axis

    def volume(self):
        return math.pi * self.radius ** 2 * self.length

    def inertia_unit_mass(self):
        r, h = self.radius, self.length
        along, across = r * r / 2.0, (3.0 * r * r + h * h) / 12.0
        return tuple(along if ax == self.axis else across for ax in "xyz")

    def mirrored(self):
        x, y, z = self.center
        return Cylinder((x, -y, z), self.radius, self.length, self.axis)

    def triangles(self):
        k = "xyz".index(self.axis)
        u, w = (k + 1) % 3, (k + 2) % 3   # (u, w, k) right-handed: outward winding

        def point(a, t):
            p = list(self.center)
            p[k] += t
            p[u] += self.radius * math.cos(a)
            p[w] += self.radius * math.sin(a)
            return tuple(p)

        h = self.length / 2.0
        top = list(self.center)
        top[k] += h
        bottom = list(self.center)
        bottom[k] -= h
        tris = []
        for i in range(CYL_SEGMENTS):
            a0 = 2.0 * math.pi * i / CYL_SEGMENTS
            a1 = 2.0 * math.pi * (i + 1) / CYL_SEGMENTS
            b0, b1, t0, t1 = point(a0, -h), point(a1, -h), point(a0, h), point(a1, h)
            tris += [(b0, b1, t1), (b0, t1, t0), (tuple(top), t0, t1), (tuple(bottom), b1, b0)]
        return tris


def box(cx, cy, cz, sx, sy, sz):
    return Box((cx, cy, cz), (sx, sy, sz))


def cyl(cx, cy, cz, r, h, axis):
    return Cylinder((cx, cy, cz), r, h, axis)


def rigid_body(mass, solids):
    """Mass, COM and inertia about the COM (3x3, link axes) of uniform-density solids."""
    volume = sum(s.volume() for s in solids)
    density = mass / volume
    com = [0.0, 0.0, 0.0]
    for s in solids:
        m = density * s.volume()
        for i in range(3):
            com[i] += m * s.center[i] / mass
    inertia = [[0.0] * 3 for _ in range(3)]
    for s in solids:
        m = density * s.volume()
        d = [s.center[i] - com[i] for i in range(3)]
        d2 = sum(x * x for x in d)
        own = s.inertia_unit_mass()
        for i in range(3):
            for j in range(3):
                parallel = m * ((d2 if i == j else 0.0) - d[i] * d[j])   # parallel-axis theorem
                inertia[i][j] += parallel + (m * own[i] if i == j else 0.0)
    return com, inertia


def symmetric_eigenvalues(a):
    """Eigenvalues of a symmetric 3x3 matrix (trigonometric method), ascending."""
    p1 = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2
    q = (a[0][0] + a[1][1] + a[2][2]) / 3.0
    if p1 == 0.0:
        return sorted([a[0][0], a[1][1], a[2][2]])
    p2 = sum((a[i][i] - q) ** 2 for i in range(3)) + 2.0 * p1
    p = math.sqrt(p2 / 6.0)
    b = [[(a[i][j] - (q if i == j else 0.0)) / p for j in range(3)] for i in range(3)]
    det_b = (b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
             + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]))
    r = max(-1.0, min(1.0, det_b / 2.0))
    phi = math.acos(r) / 3.0
    e1 = q + 2.0 * p * math.cos(phi)
    e3 = q + 2.0 * p * math.cos(phi + 2.0 * math.pi / 3.0)
    return sorted([e1, 3.0 * q - e1 - e3, e3])


# ----------------------------------------------------------------------------- robot description

class Link:
    def __init__(self, name, mass=0.0, solids=()):
        self.name, self.mass, self.solids = name, mass, list(solids)


class Joint:
    """A joint and its child link. kind: 'revolute' or 'fixed'. limits = (lower, upper, effort, velocity)."""

    def __init__(self, name, kind, parent, child, xyz, axis=None, limits=None, canonical_axis=True):
        self.name, self.kind, self.parent, self.child = name, kind, parent, child
        self.xyz, self.axis, self.limits, self.canonical_axis = tuple(xyz), axis, limits, canonical_axis


class Robot:
    def __init__(self, name, target_mass_kg, target_height_m):
        self.name, self.target_mass_kg, self.target_height_m = name, target_mass_kg, target_height_m
        self.links, self.joints = [], []

    def link(self, name, mass=0.0, solids=()):
        self.links.append(Link(name, mass, solids))
        return name

    def revolute(self, name, parent, child, xyz, axis, limits, canonical_axis=True):
        self.joints.append(Joint(name, "revolute", parent, child, xyz, axis, limits, canonical_axis))

    def fixed(self, name, parent, child, xyz):
        self.joints.append(Joint(name, "fixed", parent, child, xyz))

    def mirror_left(self):
        """Append the right side (r_*) as the mirror image (y -> -y) of every l_* link and joint."""
        def rname(n):
            return "r_" + n[2:] if n.startswith("l_") else n

        def mirror_link(link):
            return Link(rname(link.name), link.mass, [s.mirrored() for s in link.solids])

        def mirror_joint(j):
            x, y, z = j.xyz
            axis, limits = j.axis, j.limits
            if j.kind == "revolute":
                # A rotation axis is a pseudo-vector: mirrored axis = -M a with M = diag(1, -1, 1).
                axis = (-axis[0], axis[1], -axis[2])
                lo, hi, effort, velocity = limits
                if j.canonical_axis and min(axis) < 0.0:   # keep +x / +z; the limits flip instead
                    axis = tuple(-a for a in axis)
                    lo, hi = -hi, -lo
                limits = (lo, hi, effort, velocity)
            return Joint(rname(j.name), j.kind, rname(j.parent), rname(j.child), (x, -y, z), axis, limits,
                         j.canonical_axis)

        # Each run of consecutive l_* items is followed by its mirror image, so that in the
        # depth-first order the right leg follows the left leg and the right arm the left arm.
        def with_mirrors(items, mirror):
            out, run = [], []
            for item in items + [None]:
                if item is not None and item.name.startswith("l_"):
                    run.append(item)
                    continue
                out += run + [mirror(i) for i in run]
                run = []
                if item is not None:
                    out.append(item)
            return out

        self.links = with_mirrors(self.links, mirror_link)
        self.joints = with_mirrors(self.joints, mirror_joint)


def leg(robot, hip_xyz, hip_yaw_to_roll, thigh, shank, ankle_height, masses, solids, limits):
    """Left leg of Fig. 2-4: hip yaw above coincident hip roll/pitch axes, coincident ankle axes."""
    names = ["l_hip_yaw_link", "l_hip_roll_link", "l_thigh", "l_shank", "l_ankle_link", "l_foot"]
    for n in names:
        robot.link(n, masses[n], solids[n])
    chain = [("l_hip_yaw", "pelvis", names[0], hip_xyz, Z),
             ("l_hip_roll", names[0], names[1], (0, 0, -hip_yaw_to_roll), X),
             ("l_hip_pitch", names[1], names[2], (0, 0, 0), Y),
             ("l_knee_pitch", names[2], names[3], (0, 0, -thigh), Y),
             ("l_ankle_pitch", names[3], names[4], (0, 0, -shank), Y),
             ("l_ankle_roll", names[4], names[5], (0, 0, 0), X)]
    for name, parent, child, xyz, axis in chain:
        robot.revolute(name, parent, child, xyz, axis, limits[name])
    robot.link("l_sole")
    robot.fixed("l_sole_joint", "l_foot", "l_sole", (0, 0, -ankle_height))


# ----------------------------------------------------------------------------- small robot (0.43 m, 1.8 kg, 24 DOF)

def small_robot():
    r = Robot("small", 1.8, 0.43)
    hip_y, thigh, shank, ankle_h = 0.040, 0.090, 0.090, 0.025
    servo = 7.0      # rad/s: an RC servo at about 0.15 s / 60 deg
    legs = 2.5       # N m: the high-torque servos of the legs
    r.link("pelvis", 0.18, [box(0, 0, -0.005, 0.060, 0.110, 0.030)])
    r.link("imu")
    r.fixed("imu_joint", "pelvis", "imu", (0, 0, 0))
    leg(r, (0, hip_y, -0.020), 0.025, thigh, shank, ankle_h,
        masses={"l_hip_yaw_link": 0.03, "l_hip_roll_link": 0.08, "l_thigh": 0.09, "l_shank": 0.08,
                "l_ankle_link": 0.07, "l_foot": 0.07},
        solids={"l_hip_yaw_link": [box(0, 0, -0.0125, 0.030, 0.025, 0.020)],
                "l_hip_roll_link": [box(0, 0, 0, 0.035, 0.030, 0.025)],
                "l_thigh": [box(0, 0, -0.045, 0.035, 0.030, 0.065)],
                "l_shank": [box(0, 0, -0.045, 0.035, 0.030, 0.065)],
                "l_ankle_link": [box(0, 0, 0, 0.035, 0.030, 0.025)],
                "l_foot": [box(0.010, 0, -ankle_h + 0.004, 0.100, 0.060, 0.008),
                           box(0, 0, -0.010, 0.030, 0.030, 0.014)]},
        limits={"l_hip_yaw": (-0.8, 0.8, 1.8, servo), "l_hip_roll": (-0.5, 0.5, legs, servo),
                "l_hip_pitch": (-1.6, 0.6, legs, servo), "l_knee_pitch": (0.0, 2.3, legs, servo),
                "l_ankle_pitch": (-1.0, 1.0, legs, servo), "l_ankle_roll": (-0.5, 0.5, legs, servo)})
    # Torso: 2 DOF.
    r.link("waist_yaw_link", 0.04, [cyl(0, 0, 0.0075, 0.020, 0.015, "z")])
    r.revolute("waist_yaw", "pelvis", "waist_yaw_link", (0, 0, 0.020), Z, (-1.0, 1.0, 1.8, servo))
    r.link("torso", 0.26, [box(0, 0, 0.045, 0.070, 0.100, 0.080)])
    r.revolute("waist_pitch", "waist_yaw_link", "torso", (0, 0, 0.015), Y, (-0.3, 1.0, legs, servo))
    # Head: 2 DOF; the top of the head is the top of the robot.
    r.link("neck_yaw_link", 0.02, [cyl(0, 0, 0.0075, 0.012, 0.015, "z")])
    r.revolute("neck_yaw", "torso", "neck_yaw_link", (0, 0, 0.085), Z, (-1.6, 1.6, 0.8, servo))
    r.link("head", 0.06, [box(0.005, 0, 0.0175, 0.050, 0.055, 0.055)])
    r.revolute("neck_pitch", "neck_yaw_link", "head", (0, 0, 0.015), Y, (-0.6, 0.9, 0.8, servo))
    # Arms: 4 DOF each.
    arm = 1.2
    r.link("l_shoulder_pitch_link", 0.03, [box(0, 0.010, 0, 0.025, 0.020, 0.025)])
    r.revolute("l_shoulder_pitch", "torso", "l_shoulder_pitch_link", (0, 0.055, 0.065), Y, (-3.1, 1.0, arm, servo))
    r.link("l_shoulder_roll_link", 0.06, [box(0, 0, -0.0175, 0.025, 0.025, 0.035)])
    r.revolute("l_shoulder_roll", "l_shoulder_pitch_link", "l_shoulder_roll_link", (0, 0.020, 0), X,
               (-0.3, 2.8, arm, servo))
    r.link("l_upper_arm", 0.05, [box(0, 0, -0.0175, 0.025, 0.025, 0.035)])
    r.revolute("l_elbow_yaw", "l_shoulder_roll_link", "l_upper_arm", (0, 0, -0.035), Z, (-1.6, 1.6, arm, servo))
    r.link("l_forearm", 0.06, [box(0, 0, -0.0375, 0.022, 0.022, 0.075)])
    r.revolute("l_elbow_pitch", "l_upper_arm", "l_forearm", (0, 0, -0.035), Y, (-2.4, 0.0, arm, servo))
    r.link("l_hand")
    r.fixed("l_hand_joint", "l_forearm", "l_hand", (0, 0, -0.075))
    r.mirror_left()
    return r


# ----------------------------------------------------------------------------- adult robot (1.45 m, 68 kg, 50 DOF)

def adult_hand(r):
    """Left hand: 12 DOF (thumb 3, index 3, middle 2, ring 2, little 2). The arm hangs with the palm
    facing the body (-y for the left hand); fingers point down and flex toward the palm."""
    flex = (-1.0, 0.0, 0.0)          # left hand: +angle curls the finger toward -y (the palm)
    finger = (0.0, 1.6, 1.0, 5.0)    # flexion limits, effort 1 N m, 5 rad/s
    seg = 0.018                      # finger cross-section
    palm_bottom = -0.095

    def segment(name, length, mass, width=seg):
        return r.link(name, mass, [box(0, 0, -length / 2.0, width, width, length)])

    # Thumb: opposition (about z), then two flexion joints curling across the palm (about +y).
    segment("l_thumb_base", 0.030, 0.040, 0.020)
    r.revolute("l_thumb_rotate", "l_palm", "l_thumb_base", (0.050, -0.012, -0.030), Z, (0.0, 1.6, 1.0, 5.0),
               canonical_axis=False)
    segment("l_thumb_proximal", 0.035, 0.035)
    r.revolute("l_thumb_proximal", "l_thumb_base", "l_thumb_proximal", (0, 0, -0.030), Y, (0.0, 1.2, 1.0, 5.0),
               canonical_axis=False)
    segment("l_thumb_distal", 0.030, 0.025, 0.016)
    r.revolute("l_thumb_distal", "l_thumb_proximal", "l_thumb_distal", (0, 0, -0.035), Y, (0.0, 1.4, 1.0, 5.0),
               canonical_axis=False)
    # Index: spread (about y), then two flexion joints.
    r.link("l_index_base", 0.020, [box(0, 0, -0.006, seg, seg, 0.012)])
    r.revolute("l_index_abduct", "l_palm", "l_index_base", (0.030, 0, palm_bottom), Y, (-0.3, 0.3, 1.0, 5.0),
               canonical_axis=False)
    segment("l_index_proximal", 0.045, 0.035)
    r.revolute("l_index_proximal", "l_index_base", "l_index_proximal", (0, 0, -0.012), flex, finger,
               canonical_axis=False)
    segment("l_index_distal", 0.035, 0.025, 0.016)
    r.revolute("l_index_distal", "l_index_proximal", "l_index_distal", (0, 0, -0.045), flex, finger,
               canonical_axis=False)
    for name, x, proximal, distal, m_proximal, m_distal in [("middle", 0.010, 0.050, 0.040, 0.040, 0.030),
                                                            ("ring", -0.010, 0.045, 0.035, 0.035, 0.025),
                                                            ("little", -0.030, 0.038, 0.030, 0.030, 0.020)]:
        segment("l_%s_proximal" % name, proximal, m_proximal)
        r.revolute("l_%s_proximal" % name, "l_palm", "l_%s_proximal" % name, (x, 0, palm_bottom), flex, finger,
                   canonical_axis=False)
        segment("l_%s_distal" % name, distal, m_distal, 0.016)
        r.revolute("l_%s_distal" % name, "l_%s_proximal" % name, "l_%s_distal" % name, (0, 0, -proximal), flex,
                   finger, canonical_axis=False)


def adult_robot():
    r = Robot("adult", 68.0, 1.45)
    hip_y, thigh, shank, ankle_h = 0.090, 0.320, 0.320, 0.080
    v = 6.0      # rad/s: DC motors through harmonic drives
    r.link("pelvis", 7.5, [box(0, 0, 0.0, 0.200, 0.320, 0.120)])
    r.link("imu")
    r.fixed("imu_joint", "pelvis", "imu", (0, 0, 0))
    leg(r, (0, hip_y, -0.060), 0.080, thigh, shank, ankle_h,
        masses={"l_hip_yaw_link": 1.5, "l_hip_roll_link": 2.5, "l_thigh": 5.5, "l_shank": 3.8,
                "l_ankle_link": 1.0, "l_foot": 1.7},
        solids={"l_hip_yaw_link": [box(0, 0, -0.035, 0.100, 0.080, 0.050)],
                "l_hip_roll_link": [box(0, 0, 0, 0.100, 0.090, 0.050)],
                "l_thigh": [box(0, 0, -0.160, 0.110, 0.100, 0.220)],
                "l_shank": [box(0, 0, -0.160, 0.100, 0.090, 0.220)],
                "l_ankle_link": [box(0, 0, 0, 0.080, 0.070, 0.050)],
                "l_foot": [box(0.030, 0, -ankle_h + 0.015, 0.240, 0.120, 0.030),
                           box(0, 0, -0.035, 0.080, 0.080, 0.030)]},
        limits={"l_hip_yaw": (-0.8, 0.8, 150.0, v), "l_hip_roll": (-0.5, 0.5, 250.0, v),
                "l_hip_pitch": (-1.6, 0.6, 300.0, v), "l_knee_pitch": (0.0, 2.3, 300.0, v),
                "l_ankle_pitch": (-1.0, 1.0, 250.0, v), "l_ankle_roll": (-0.5, 0.5, 150.0, v)})
    # Torso: 2 DOF. The head has no joint (an LED array, Table 7-2): a fixed, massive link.
    r.link("waist_yaw_link", 2.0, [cyl(0, 0, 0.0, 0.070, 0.080, "z")])
    r.revolute("waist_yaw", "pelvis", "waist_yaw_link", (0, 0, 0.100), Z, (-1.0, 1.0, 150.0, v))
    r.link("torso", 11.88, [box(0, 0, 0.130, 0.220, 0.340, 0.240)])
    r.revolute("waist_pitch", "waist_yaw_link", "torso", (0, 0, 0.060), Y, (-0.3, 1.0, 250.0, v))
    r.link("head", 3.0, [cyl(0, 0, 0.015, 0.040, 0.030, "z"), box(0, 0, 0.105, 0.180, 0.160, 0.150)])
    r.fixed("head_joint", "torso", "head", (0, 0, 0.250))
    # Arms: 6 DOF each.
    r.link("l_shoulder_pitch_link", 1.0, [box(0, 0.025, 0, 0.080, 0.050, 0.080)])
    r.revolute("l_shoulder_pitch", "torso", "l_shoulder_pitch_link", (0, 0.170, 0.220), Y, (-3.1, 1.0, 100.0, v))
    r.link("l_shoulder_roll_link", 1.0, [box(0, 0, -0.030, 0.080, 0.080, 0.060)])
    r.revolute("l_shoulder_roll", "l_shoulder_pitch_link", "l_shoulder_roll_link", (0, 0.050, 0), X,
               (-0.3, 2.8, 100.0, v))
    r.link("l_upper_arm", 1.6, [box(0, 0, -0.110, 0.080, 0.080, 0.200)])
    r.revolute("l_shoulder_yaw", "l_shoulder_roll_link", "l_upper_arm", (0, 0, -0.060), Z, (-1.6, 1.6, 60.0, v))
    r.link("l_forearm", 0.9, [box(0, 0, -0.060, 0.070, 0.070, 0.100)])
    r.revolute("l_elbow_pitch", "l_upper_arm", "l_forearm", (0, 0, -0.220), Y, (-2.4, 0.0, 60.0, v))
    r.link("l_wrist_link", 0.5, [box(0, 0, -0.060, 0.060, 0.060, 0.100)])
    r.revolute("l_wrist_yaw", "l_forearm", "l_wrist_link", (0, 0, -0.120), Z, (-1.6, 1.6, 20.0, v))
    r.link("l_palm", 0.45, [box(0, 0, -0.050, 0.090, 0.030, 0.090)])
    r.revolute("l_wrist_pitch", "l_wrist_link", "l_palm", (0, 0, -0.120), Y, (-1.0, 1.0, 20.0, v))
    r.link("l_hand")
    r.fixed("l_hand_joint", "l_palm", "l_hand", (0, 0, -0.050))
    adult_hand(r)
    r.mirror_left()
    return r


# ----------------------------------------------------------------------------- output

def num(v):
    """Deterministic, round-trippable number text (9 significant digits, no negative zero)."""
    s = "%.9g" % v
    return "0" if s in ("-0", "0") else s


def vec(v):
    return " ".join(num(c) for c in v)


def stl_bytes(name, triangles):
    out = bytearray(struct.pack("<80s", ("walk robot mesh: " + name).encode()[:80]))
    out += struct.pack("<I", len(triangles))
    for a, b, c in triangles:
        u = [b[i] - a[i] for i in range(3)]
        w = [c[i] - a[i] for i in range(3)]
        n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
        length = math.sqrt(sum(x * x for x in n)) or 1.0
        out += struct.pack("<3f", *(x / length for x in n))
        for p in (a, b, c):
            out += struct.pack("<3f", *p)
        out += struct.pack("<H", 0)
    return bytes(out)


def check_inertia(link, inertia):
    ev = symmetric_eigenvalues(inertia)
    if not ev[0] > 0.0:
        raise SystemExit("link %s: inertia not positive definite %s" % (link, ev))
    if ev[0] + ev[1] < ev[2] * (1.0 - 1e-9):
        raise SystemExit("link %s: principal moments %s violate the triangle inequality" % (link, ev))


def urdf_text(robot):
    lines = ['<?xml version="1.0"?>',
             '<!-- Generated by meshes/generate_robots.py: edit the script, not this file. -->',
             '<robot name="%s">' % robot.name]
    for link in robot.links:
        if not link.solids:
            lines.append('  <link name="%s"/>' % link.name)
            continue
        com, inertia = rigid_body(link.mass, link.solids)
        rounded = [[float(num(inertia[i][j])) for j in range(3)] for i in range(3)]
        check_inertia(link.name, rounded)
        mesh = "package://walk/meshes/%s/%s.stl" % (robot.name, link.name)
        lines += ['  <link name="%s">' % link.name,
                  '    <inertial>',
                  '      <origin xyz="%s" rpy="0 0 0"/>' % vec(com),
                  '      <mass value="%s"/>' % num(link.mass),
                  '      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/>' % tuple(
                      num(inertia[i][j]) for i, j in [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]),
                  '    </inertial>']
        for tag in ("visual", "collision"):
            lines += ['    <%s>' % tag,
                      '      <origin xyz="0 0 0" rpy="0 0 0"/>',
                      '      <geometry><mesh filename="%s"/></geometry>' % mesh,
                      '    </%s>' % tag]
        lines.append('  </link>')
    for j in robot.joints:
        lines += ['  <joint name="%s" type="%s">' % (j.name, j.kind),
                  '    <parent link="%s"/>' % j.parent,
                  '    <child link="%s"/>' % j.child,
                  '    <origin xyz="%s" rpy="0 0 0"/>' % vec(j.xyz)]
        if j.kind == "revolute":
            lo, hi, effort, velocity = j.limits
            lines += ['    <axis xyz="%s"/>' % vec(j.axis),
                      '    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>' % (
                          num(lo), num(hi), num(effort), num(velocity))]
        lines.append('  </joint>')
    lines.append('</robot>')
    return "\n".join(lines) + "\n"


def outputs(robot):
    """{relative path: bytes} of every file generated for the robot."""
    files = {os.path.join(robot.name, robot.name + ".urdf"): urdf_text(robot).encode()}
    for link in robot.links:
        if link.solids:
            tris = [t for s in link.solids for t in s.triangles()]
            files[os.path.join(robot.name, link.name + ".stl")] = stl_bytes(link.name, tris)
    return files


def check_budget(robot):
    total = sum(l.mass for l in robot.links)
    if abs(total - robot.target_mass_kg) > 1e-9:
        raise SystemExit("%s: link masses sum to %.6f kg, Table 7-1 says %.3f kg" % (
            robot.name, total, robot.target_mass_kg))
    dof = sum(1 for j in robot.joints if j.kind == "revolute")
    for l in robot.links:
        if l.solids and l.mass < 0.005:
            raise SystemExit("link %s: mass below 5 g" % l.name)
    return total, dof


def markdown(robot):
    total, dof = check_budget(robot)
    out = ["### %s (%d DOF, %.2f kg)" % (robot.name, dof, total), "",
           "| link | mass kg | COM (link frame) m | principal moments kg m^2 |", "|---|---|---|---|"]
    for link in robot.links:
        if link.solids:
            com, inertia = rigid_body(link.mass, link.solids)
            ev = symmetric_eigenvalues(inertia)
            out.append("| %s | %s | %s | %s |" % (link.name, num(link.mass), vec(round(c, 4) for c in com),
                                                   ", ".join("%.3g" % e for e in ev)))
        else:
            out.append("| %s | 0 (frame) | | |" % link.name)
    out += ["", "| joint | parent -> child | axis | lower rad | upper rad | effort N m | velocity rad/s |",
            "|---|---|---|---|---|---|---|"]
    for j in robot.joints:
        if j.kind == "revolute":
            out.append("| %s | %s -> %s | %s | %s | %s | %s | %s |" % ((j.name, j.parent, j.child, vec(j.axis)) +
                                                                     tuple(num(x) for x in j.limits)))
    return "\n".join(out) + "\n"


def main(argv):
    robots = [small_robot(), adult_robot()]
    if "--markdown" in argv:
        for r in robots:
            print(markdown(r))
        return 0
    check_only = "--check" in argv
    stale = []
    for r in robots:
        check_budget(r)
        for rel, data in outputs(r).items():
            path = os.path.join(HERE, rel)
            old = None
            if os.path.exists(path):
                with open(path, "rb") as f:
                    old = f.read()
            if old == data:
                continue
            stale.append(rel)
            if not check_only:
                os.makedirs(os.path.dirname(path), exist_ok=True)
                with open(path, "wb") as f:
                    f.write(data)
    if check_only:
        if stale:
            print("out of date: " + ", ".join(stale))
            return 1
        print("all generated robot files are up to date")
        return 0
    print("wrote %d files" % len(stale) if stale else "nothing changed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
