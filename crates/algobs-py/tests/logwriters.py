"""Test logs written by the formats' own libraries: ROS 2 MCAP (mcap + mcap-ros2-support),
WPILib DataLog (robotpy-wpiutil's DataLogWriter), Parquet (pyarrow). Each writer imports its
library when called, so a test can skip where it is missing."""

import math

JOINT_STATE = """std_msgs/Header header
string[] name
float64[] position
float64[] velocity
float64[] effort
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
"""

FLOAT64 = "float64 data\n"

EPOCH_NS = 1_700_000_000_123_456_789


def write_mcap(path, position, inputs, epoch_ns=EPOCH_NS):
    """`position`: (ns from start, value) at the JointState's stamps (joints `arm` at 0 and
    `motor` at the value); `inputs`: (ns, value) on `/motor/voltage` (std_msgs/Float64, no
    header: its log time is its stamp)."""
    from mcap_ros2.writer import Writer

    with open(path, "wb") as f:
        w = Writer(f)
        js = w.register_msgdef("sensor_msgs/msg/JointState", JOINT_STATE)
        fl = w.register_msgdef("std_msgs/msg/Float64", FLOAT64)
        events = [(ns, 0, x) for ns, x in position] + [(ns, 1, u) for ns, u in inputs]
        for ns, kind, v in sorted(events, key=lambda e: (e[0], e[1])):
            stamp = epoch_ns + ns
            if kind == 0:
                msg = {
                    "header": {"stamp": {"sec": stamp // 10**9, "nanosec": stamp % 10**9}, "frame_id": ""},
                    "name": ["arm", "motor"],
                    "position": [0.0, v],
                    "velocity": [],
                    "effort": [],
                }
                w.write_message("/joint_states", js, msg, log_time=stamp)
            else:
                w.write_message("/motor/voltage", fl, {"data": v}, log_time=stamp)
        w.finish()


def write_wpilog(path, t_us, position, inputs):
    """Two double entries `/motor/position`, `/motor/voltage` at the same microsecond stamps."""
    import wpiutil.log as wl
    from wpiutil import DataLogWriter

    w = DataLogWriter(str(path))
    x = wl.DoubleLogEntry(w, "/motor/position", 1)
    u = wl.DoubleLogEntry(w, "/motor/voltage", 1)
    for t, xv, uv in zip(t_us, position, inputs):
        x.append(float(xv), int(t))
        u.append(float(uv), int(t))
    w.flush()
    w.stop()


def write_parquet(path, t, position, inputs):
    import pyarrow as pa
    import pyarrow.parquet as pq

    pq.write_table(pa.table({"t": list(t), "position": list(position), "input": list(inputs)}), str(path))


def held_motor(a, b, rate, control_rate, duration):
    """A motor `theta'' + b theta' = a V` (no friction) driven by a controller at
    `control_rate` Hz whose output is held, sampled noiselessly at `rate` Hz: exact solution
    per piece. Returns (ns stamps of the samples, theta, omega, (ns, V) of the controller)."""
    n = int(round(duration * rate))
    per = int(round(rate / control_rate))
    h = 1.0 / rate
    theta, omega = 0.0, 0.0
    ts, th, om, us = [], [], [], []
    volts = 0.0
    for k in range(n + 1):
        ns = k * 10**9 // int(rate)
        if k % per == 0:
            t = k * h
            volts = 2.0 * math.sin(2 * math.pi * 1.5 * t) + math.cos(2 * math.pi * 4.0 * t)
            us.append((ns, volts))
        ts.append(ns)
        th.append(theta)
        om.append(omega)
        # omega' = a V - b omega over one step with V held: omega = w + (omega - w) e^(-b h).
        w = a * volts / b
        e = math.exp(-b * h)
        theta += w * h + (omega - w) * (1.0 - e) / b
        omega = w + (omega - w) * e
    return ts, th, om, us
