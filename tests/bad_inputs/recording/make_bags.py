#!/usr/bin/env python3
"""Writes the bad ROS 2 bags of the bad-input corpus (tests/bad_inputs/recording/*.mcap), and with
--fuzz-seeds DIR the fuzz_cdr seeds (tests/fuzz/corpus/fuzz_cdr/): CDR messages of each type in
both byte orders, and small valid bags.

  make_bags.py [OUT_DIR] [--fuzz-seeds DIR]     # OUT_DIR defaults to this script's directory

The bags are MCAP with the messages outside chunks and no summary (the spec allows both), the
CDR encoded here from the OMG XCDR1 rules (4-byte encapsulation header; each primitive aligned to
its size from the payload's start; strings as a uint32 length counting the NUL). Needs only python3.
"""

import os
import struct
import sys
import zlib

MAGIC = b"\x89MCAP0\r\n"


def rec(op, content):
    return bytes([op]) + struct.pack("<Q", len(content)) + content


def mstr(s):
    b = s.encode() if isinstance(s, str) else s
    return struct.pack("<I", len(b)) + b


class Cdr:
    """One CDR message: little-endian (0x0001) or big-endian (0x0000)."""

    def __init__(self, big=False):
        self.big = big
        self.b = bytearray(b"\x00\x00\x00\x00" if big else b"\x00\x01\x00\x00")

    def prim(self, fmt, v):
        size = struct.calcsize("<" + fmt)
        while (len(self.b) - 4) % size:
            self.b.append(0)
        self.b += struct.pack((">" if self.big else "<") + fmt, v)
        return self

    def string(self, s):
        self.prim("I", len(s) + 1)
        self.b += s.encode() + b"\x00"
        return self

    def header(self, sec, nanosec, frame):
        return self.prim("i", sec).prim("I", nanosec).string(frame)

    def doubles(self, *vs):
        for v in vs:
            self.prim("d", v)
        return self


def point_stamped(sec, nanosec, p, frame="world", big=False):
    return bytes(Cdr(big).header(sec, nanosec, frame).doubles(*p).b)


def pose_stamped(sec, nanosec, p, frame="world", big=False):
    return bytes(Cdr(big).header(sec, nanosec, frame).doubles(*p, 0.0, 0.0, 0.0, 1.0).b)


def transform(c, sec, nanosec, frame, child, p):
    return c.header(sec, nanosec, frame).string(child).doubles(*p, 0.0, 0.0, 0.0, 1.0)


def tf_message(sec, nanosec, children, frame="world", big=False, count=None):
    c = Cdr(big).prim("I", len(children) if count is None else count)
    for child, p in children:
        transform(c, sec, nanosec, frame, child, p)
    return bytes(c.b)


def bag(topics, profile="ros2"):
    """topics: [(topic, type, message_encoding, [(log_time_ns, data), ...])]."""
    data = MAGIC + rec(0x01, mstr(profile) + mstr("catchsim make_bags.py"))
    for i, (topic, type_, encoding, _) in enumerate(topics):
        data += rec(0x03, struct.pack("<H", i + 1) + mstr(type_) + mstr("ros2msg") + mstr(""))
        data += rec(0x04, struct.pack("<HH", i, i + 1) + mstr(topic) + mstr(encoding) + mstr(b""))
    for i, (_, _, _, messages) in enumerate(topics):
        for seq, (log_time, payload) in enumerate(messages):
            data += rec(0x05, struct.pack("<HIQQ", i, seq, log_time, log_time) + payload)
    data += rec(0x0F, struct.pack("<I", zlib.crc32(data) & 0xFFFFFFFF))
    return data + rec(0x02, struct.pack("<QQI", 0, 0, 0)) + MAGIC


POINT, POSE, TF = "geometry_msgs/msg/PointStamped", "geometry_msgs/msg/PoseStamped", "tf2_msgs/msg/TFMessage"


def stamps(n=20, sec=12, nanosec=340000000, period=10000000):
    """n (sec, nanosec, log time ns) at 100 Hz from 12.34 s, each logged 1 ms after its stamp."""
    out = []
    for k in range(n):
        ns = sec * 1000000000 + nanosec + k * period
        out.append((ns // 1000000000, ns % 1000000000, ns + 1000000))
    return out


def points(n=20, **kw):
    return [(log, point_stamped(s, ns, (2.0 + 0.01 * k, 2.5, 1.4), **kw)) for k, (s, ns, log) in enumerate(stamps(n))]


def bad_bags():
    good = points()
    out = {}
    out["truncated.mcap"] = bag([("/ball", POINT, "cdr", good)])[:200]
    out["wrong_schema_type.mcap"] = bag([("/ball", "sensor_msgs/msg/Imu", "cdr", good)])
    out["topic_missing.mcap"] = bag([("/ball_point", POINT, "cdr", good), ("/tf", TF, "cdr", [])])
    out["no_topic_flag.mcap"] = bag([("/ball", POINT, "cdr", good)])
    out["json_encoding.mcap"] = bag([("/ball", POINT, "json", good)])
    back = list(good)
    back[7] = (back[7][0], point_stamped(12, 330000000, (2.07, 2.5, 1.4)))
    out["non_monotonic.mcap"] = bag([("/ball", POINT, "cdr", back)])
    dup = list(good)
    dup[5] = (dup[5][0], point_stamped(12, 380000000, (2.05, 2.5, 1.4)))
    out["duplicate_stamp.mcap"] = bag([("/ball", POINT, "cdr", dup)])
    nan = list(good)
    nan[3] = (nan[3][0], point_stamped(12, 370000000, (2.03, float("nan"), 1.4)))
    out["nan_position.mcap"] = bag([("/ball", POINT, "cdr", nan)])
    out["wrong_frame.mcap"] = bag([("/ball", POSE, "cdr", [(log, pose_stamped(s, ns, (1, 2, 3), frame="map"))
                                                           for s, ns, log in stamps()])])
    hand_only = [(log, tf_message(s, ns, [("hand", (1, 2, 3)), ("cup", (1, 2, 4))])) for s, ns, log in stamps()]
    out["unknown_child_frame.mcap"] = bag([("/tf", TF, "cdr", hand_only)])
    out["tf_without_child_flag.mcap"] = bag([("/tf", TF, "cdr", hand_only)])
    corrupt = [(log, tf_message(s, ns, [("ball", (1, 2, 3))], count=0x7FFFFFFF if k == 4 else None))
               for k, (s, ns, log) in enumerate(stamps())]
    out["corrupt_sequence_count.mcap"] = bag([("/tf", TF, "cdr", corrupt)])
    xcdr2 = [(log, b"\x00\x07" + data[2:]) for log, data in good]
    out["xcdr2_encapsulation.mcap"] = bag([("/ball", POINT, "cdr", xcdr2)])
    cut = list(good)
    cut[2] = (cut[2][0], cut[2][1][:30])
    out["cut_message.mcap"] = bag([("/ball", POINT, "cdr", cut)])
    return out


def fuzz_seeds():
    s = {}
    for big in (False, True):
        e = "be" if big else "le"
        s[f"time_{e}.cdr"] = bytes(Cdr(big).prim("i", 12).prim("I", 340000000).b)
        s[f"header_{e}.cdr"] = bytes(Cdr(big).header(12, 340000000, "world").b)
        s[f"point_stamped_{e}.cdr"] = point_stamped(12, 340000000, (1.0, 2.0, 3.0), big=big)
        s[f"pose_stamped_{e}.cdr"] = pose_stamped(12, 340000000, (1.0, 2.0, 3.0), frame="map", big=big)
        s[f"transform_stamped_{e}.cdr"] = bytes(transform(Cdr(big), 1, 2, "world", "ball", (1.0, 2.0, 3.0)).b)
        s[f"tf_message_{e}.cdr"] = tf_message(1, 2, [("hand", (1, 2, 3)), ("ball", (4, 5, 6))], big=big)
    s["bag_point.mcap"] = bag([("/ball", POINT, "cdr", points(6))])
    s["bag_tf.mcap"] = bag([("/tf", TF, "cdr", [(log, tf_message(a, b, [("hand", (1, 2, 3)), ("ball", (4, 5, 6))]))
                                                 for a, b, log in stamps(6)])])
    return s


def write_all(directory, files):
    os.makedirs(directory, exist_ok=True)
    for name, data in files.items():
        with open(os.path.join(directory, name), "wb") as f:
            f.write(data)


def main(argv):
    args = argv[1:]
    seeds = None
    if "--fuzz-seeds" in args:
        i = args.index("--fuzz-seeds")
        seeds = args[i + 1]
        del args[i:i + 2]
    write_all(args[0] if args else os.path.dirname(os.path.abspath(__file__)), bad_bags())
    if seeds:
        write_all(seeds, fuzz_seeds())


if __name__ == "__main__":
    main(sys.argv)
