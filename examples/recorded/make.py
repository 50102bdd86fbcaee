"""Writes this folder's logs: a quadrotor's flip as PX4's `ulog2csv` exports vehicle_attitude
(microseconds, q[0..3] = w, x, y, z, FRD body to NED), and a handheld camera's wobble as a TUM
trajectory. Run from anywhere: python3 examples/recorded/make.py"""

import math
import struct
from pathlib import Path

here = Path(__file__).parent


def product(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def about(axis, angle):
    s = math.sin(angle / 2)
    return (math.cos(angle / 2), *(s * c for c in axis))


def smooth(s):
    s = min(1.0, max(0.0, s))
    return s * s * (3 - 2 * s)


# The flip: hover with a slow yaw, a full roll in 0.8 s from t = 1 s, recover; 250 Hz for 3 s.
rows = ["timestamp,q[0],q[1],q[2],q[3],rollspeed,pitchspeed,yawspeed"]
for k in range(751):
    t = k / 250
    roll = 2 * math.pi * smooth((t - 1.0) / 0.8)
    yaw = 0.4 * t
    q = product(about((0, 0, 1), yaw), about((1, 0, 0), roll))
    # Body rates (FRD): the roll's rate about x′ plus the yaw rate seen in the rolled body.
    s = min(1.0, max(0.0, (t - 1.0) / 0.8))
    roll_rate = 2 * math.pi * 6 * s * (1 - s) / 0.8
    rates = (roll_rate, 0.4 * math.sin(roll), 0.4 * math.cos(roll))
    stamp = 20_000_000 + 4000 * k
    rows.append(",".join([str(stamp), *(f"{v:.9f}" for v in (*q, *rates))]))
(here / "flip.csv").write_text("\n".join(rows) + "\n")


def ulog_message(kind, payload):
    return struct.pack("<HB", len(payload), ord(kind)) + payload


# The same flip as PX4 logs it (docs.px4.io, "ULog File Format"): vehicle_attitude's q at
# 250 Hz and vehicle_angular_velocity's xyz beside it, microseconds since boot.
log = b"ULog\x01\x12\x35\x01" + struct.pack("<Q", 0) + ulog_message("B", bytes(40))
log += ulog_message("F", b"vehicle_attitude:uint64_t timestamp;float[4] q;")
log += ulog_message("F", b"vehicle_angular_velocity:uint64_t timestamp;float[3] xyz;")
log += ulog_message("A", b"\x00\x00\x00vehicle_attitude")
log += ulog_message("A", b"\x00\x01\x00vehicle_angular_velocity")
for row in rows[1:]:
    v = row.split(",")
    stamp = int(v[0])
    log += ulog_message("D", struct.pack("<HQ4f", 0, stamp, *map(float, v[1:5])))
    log += ulog_message("D", struct.pack("<HQ3f", 1, stamp, *map(float, v[5:8])))
(here / "flip.ulg").write_bytes(log)

# The camera: carried along, wobbling a few degrees about each axis; 30 Hz for 8 s.
lines = ["# timestamp tx ty tz qx qy qz qw"]
for k in range(241):
    t = 1305031102.0 + k / 30
    s = k / 30
    q = product(
        about((0, 0, 1), 0.6 * math.sin(0.5 * s)),
        product(about((0, 1, 0), 0.08 * math.sin(3.1 * s)), about((1, 0, 0), 0.05 * math.sin(4.7 * s + 1))),
    )
    w, x, y, z = q
    lines.append(f"{t:.4f} {0.3 * s:.4f} {0.1 * math.sin(s):.4f} 1.2000 {x:.8f} {y:.8f} {z:.8f} {w:.8f}")
(here / "camera.tum").write_text("\n".join(lines) + "\n")

# The slew: a spacecraft turns 120° about an axis tilted off its z in 60 s, eased, then holds;
# a CCSDS AEM (KVN) from the inertial frame to the body, one sample a second.
axis = (0.3, -0.4, math.sqrt(1 - 0.25))
lines = [
    "CCSDS_AEM_VERS = 1.0",
    "CREATION_DATE = 2026-12-22T00:00:00",
    "ORIGINATOR = ROTVIZ EXAMPLES",
    "",
    "META_START",
    "COMMENT A 120-degree eased slew, then a hold",
    "OBJECT_NAME = EXAMPLE SAT",
    "OBJECT_ID = 2026-999A",
    "CENTER_NAME = EARTH",
    "REF_FRAME_A = EME2000",
    "REF_FRAME_B = SC_BODY_1",
    "ATTITUDE_DIR = A2B",
    "TIME_SYSTEM = UTC",
    "START_TIME = 2026-12-22T00:00:00.000",
    "STOP_TIME = 2026-12-22T00:01:20.000",
    "ATTITUDE_TYPE = QUATERNION",
    "QUATERNION_TYPE = LAST",
    "META_STOP",
    "",
    "DATA_START",
]
for k in range(81):
    w, x, y, z = about(axis, math.radians(120) * smooth(k / 60))
    lines.append(f"2026-12-22T00:{k // 60:02d}:{k % 60:06.3f} {x:.9f} {y:.9f} {z:.9f} {w:.9f}")
lines.append("DATA_STOP")
(here / "slew.aem").write_text("\n".join(lines) + "\n")
