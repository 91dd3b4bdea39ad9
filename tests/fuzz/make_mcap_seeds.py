#!/usr/bin/env python3
"""Writes the hand-made fuzz_mcap seeds (tests/fuzz/corpus/fuzz_mcap/).

  make_mcap_seeds.py OUT_DIR [RECORDED.mcap ...]

- minimal_replay.mcap: a small file catchsim::replay::parse accepts, from the spec alone: the
  default trial configuration, the shipped robot JSON, a one-link URDF, two states, one outcome,
  one uncompressed chunk, a summary with statistics.
- minimal_replay_salvage.mcap: the same cut before its footer (the salvage path).
- bare_replay.mcap: the smallest file replay::parse accepts: "{}" as the configuration and the
  robot JSON (only for fuzz_mcap; the replay tools reject or trip over it).
- minimal_replay_nocrc.mcap, NAME_raw_nocrc.mcap: the same with every CRC 0 ("not computed", which
  the spec allows), so that mutated records inside chunks and attachments still get parsed.
- plain.mcap: a non-replay MCAP (other profile, a schema-less channel, messages outside chunks).
- for every RECORDED file (catchsim run --record), NAME_raw.mcap: the same records with the zstd
  chunks stored uncompressed, so that mutations reach the records inside chunks. The indexes in
  its summary keep their old offsets (the reader rebuilds indexes and does not check them).
Needs only python3 and, for RECORDED files, the zstd command.
"""

import json
import os
import struct
import subprocess
import sys
import zlib

MAGIC = b"\x89MCAP0\r\n"


def u16(v): return struct.pack("<H", v)
def u32(v): return struct.pack("<I", v)
def u64(v): return struct.pack("<Q", v)
def s(b): b = b.encode() if isinstance(b, str) else b; return u32(len(b)) + b
def b64(b): return u64(len(b)) + b
def rec(op, content): return bytes([op]) + u64(len(content)) + content
def kv(d): return s(b"".join(s(k) + s(v) for k, v in sorted(d.items())))
def crc(b): return zlib.crc32(b) & 0xFFFFFFFF


def state_layout():
    names = ["t"] + [f"ball_p[{i}]" for i in range(3)] + [f"ball_v[{i}]" for i in range(3)]
    for g in ["q", "qd", "q_ref", "qd_ref", "cmd"]:
        names += [f"{g}[{i}]" for i in range(8)]
    return ",".join(names)


TOPICS = ["/catchsim/ball", "/catchsim/observation", "/catchsim/estimate", "/catchsim/plan",
          "/catchsim/joints", "/catchsim/outcome", "/tf", "/scene"]


def finish(data, summary_records, crcs=True):
    """data: bytes from the magic through the last data record. Adds Data End, summary, footer."""
    data += rec(0x0F, u32(crc(data) if crcs else 0))
    summary_start = len(data)
    summary = b"".join(summary_records)
    footer_head = bytes([0x02]) + u64(20) + u64(summary_start) + u64(0)
    whole = summary + footer_head
    return data + whole + u32(crc(whole) if crcs else 0) + MAGIC


HERE = os.path.dirname(os.path.abspath(__file__))

# catchsim's default trial configuration (trial_config_json of TrialConfig{}), with max_time 0.05.
CONFIG = {
    "cup": {"bottom": 0.005, "inner_radius": 0.05, "rim": 0.10500000000000001},
    "estimator": {"accel_sigma": 1.0, "buffer_size": 30, "drag_accel_sigma": 0.1, "drag_fit_floor_z": 0.0,
                  "drag_fit_horizon": 1.5, "drag_prior_mean": 0.0, "drag_prior_sigma": 0.04,
                  "fit_accel_prior_sigma": 2.0, "gravity": 9.81, "min_states": 10, "model": "parabola",
                  "noise_sigma": 0.002},
    "gains": {"kd_arm": 0.05, "kd_base": 0.05, "kp_arm": 20.0, "kp_base": 10.0},
    "hold_time": 0.5, "index": 0, "max_time": 0.05,
    "mocap": {"bias": [0.0, 0.0, 0.0], "dropout": 0.0, "latency": 0.0, "noise_sigma": 0.002, "rate_hz": 100.0},
    "oracle": False, "plan_latency": 0.005, "planner": "ds", "seed": 1,
    "world": {"ball": {"air_density": 1.2, "drag": False, "drag_coefficient": 0.55, "friction": 0.6, "mass": 0.057,
                       "radius": 0.033, "restitution": 0.7},
              "cup_friction": 1.0, "cup_link": "cup", "cup_restitution": 0.05, "dt": 0.001, "floor_friction": 0.8,
              "floor_restitution": 0.5, "robot_friction": 0.8, "robot_restitution": 0.3},
}


def minimal_replay(with_footer=True, bare=False, config=None, throw='{"p":[2.8,2.8,1.5],"v":[-2.4,-2.4,4.7]}',
                   crcs=True):
    """config and throw: the header's JSON texts (default: CONFIG, a fig5-like throw)."""
    out = MAGIC + rec(0x01, s("catchsim") + s("catchsim"))
    if config is None:
        config = "{}" if bare else json.dumps(CONFIG, separators=(",", ":"))
    robot_json = b"{}" if bare else open(os.path.join(HERE, "../../assets/robot/ur10_ridgeback.json"), "rb").read()
    header = {"format_version": "1", "catchsim_version": "0.1.0", "fingerprint": "fuzz",
              "config": config, "throw": throw, "planner": "ds",
              "seed": "1", "index": "0"}
    out += rec(0x0C, s("catchsim.header") + kv(header))
    for name, media, body in [("robot.urdf", "application/xml", b'<robot name="r"><link name="world"/></robot>'),
                              ("robot.json", "application/json", robot_json)]:
        content = u64(0) + u64(0) + s(name) + s(media) + b64(body)
        out += rec(0x09, content + u32(crc(content) if crcs else 0))
    out += rec(0x04, u16(0) + u16(0) + s("/catchsim/state") + s("catchsim.f64le") + kv({"layout": state_layout()}))
    for i, topic in enumerate(TOPICS, start=1):
        out += rec(0x03, u16(i) + s("catchsim.T%d" % i) + s("jsonschema") + s('{"type":"object"}'))
        out += rec(0x04, u16(i) + u16(i) + s(topic) + s("json") + kv({}))
    records = b""
    seq = 0
    for k in range(2):
        t = k * 10_000_000
        state = struct.pack("<47d", *([k * 0.01] + [0.5] * 46))
        records += rec(0x05, u16(0) + u32(seq) + u64(t) + u64(t) + state)
        seq += 1
    records += rec(0x05, u16(1) + u32(0) + u64(0) + u64(0) + b'{"t":0,"p":[0,0,1],"v":[0,0,0]}')
    records += rec(0x05, u16(6) + u32(0) + u64(10_000_000) + u64(10_000_000) + b'{"outcome":"no_plan"}')
    chunk = u64(0) + u64(10_000_000) + u64(len(records)) + u32(crc(records) if crcs else 0) + s("") + b64(records)
    out += rec(0x06, chunk)
    if not with_footer:
        return out
    stats = u64(4) + u16(8) + u32(9) + u32(2) + u32(1) + u32(1) + u64(0) + u64(10_000_000) + \
        s(u16(0) + u64(2) + u16(1) + u64(1) + u16(6) + u64(1))
    return finish(out, [rec(0x0B, stats)], crcs)


def plain():
    out = MAGIC + rec(0x01, s("") + s("fuzz"))
    out += rec(0x04, u16(3) + u16(0) + s("/a") + s("raw") + kv({"k": "v"}))
    for i in range(3):
        out += rec(0x05, u16(3) + u32(i) + u64(i) + u64(i) + bytes([i]) * 4)
    out += rec(0x0C, s("note") + kv({"a": "b"}))
    out += rec(0x80, b"private")
    return finish(out, [])


def records_of(b, pos, end):
    while pos < end:
        op = b[pos]
        (length,) = struct.unpack_from("<Q", b, pos + 1)
        yield op, pos, pos + 9, pos + 9 + length
        pos += 9 + length


def uncompressed(path, crcs=True):
    b = open(path, "rb").read()
    assert b.startswith(MAGIC) and b.endswith(MAGIC), path
    out = bytearray(MAGIC)
    summary = []
    in_summary = False
    for op, start, content, end in records_of(b, 8, len(b) - 8):
        if op == 0x06 and not in_summary:
            start_t, end_t, size, chunk_crc = struct.unpack_from("<QQQI", b, content)
            p = content + 28
            (clen,) = struct.unpack_from("<I", b, p)
            compression = b[p + 4:p + 4 + clen].decode()
            p += 4 + clen
            (rlen,) = struct.unpack_from("<Q", b, p)
            data = b[p + 8:p + 8 + rlen]
            if compression == "zstd":
                data = subprocess.run(["zstd", "-dc"], input=data, stdout=subprocess.PIPE, check=True).stdout
            assert len(data) == size and crc(data) == chunk_crc, path
            out += rec(0x06, u64(start_t) + u64(end_t) + u64(size) + u32(chunk_crc if crcs else 0) + s("") + b64(data))
        elif op == 0x09 and not in_summary and not crcs:
            out += b[start:end - 4] + u32(0)
        elif op == 0x0F:
            in_summary = True
        elif op == 0x02:
            break
        elif in_summary:
            summary.append(b[start:end])
        else:
            out += b[start:end]
    return finish(bytes(out), summary, crcs)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out_dir = sys.argv[1]
    os.makedirs(out_dir, exist_ok=True)
    files = {"minimal_replay.mcap": minimal_replay(), "minimal_replay_salvage.mcap": minimal_replay(False),
             "minimal_replay_nocrc.mcap": minimal_replay(crcs=False), "bare_replay.mcap": minimal_replay(bare=True),
             "plain.mcap": plain()}
    for path in sys.argv[2:]:
        name = os.path.splitext(os.path.basename(path))[0]
        files[name + "_raw.mcap"] = uncompressed(path)
        files[name + "_raw_nocrc.mcap"] = uncompressed(path, crcs=False)
    for name, data in files.items():
        with open(os.path.join(out_dir, name), "wb") as f:
            f.write(data)
        print(f"{name}: {len(data)} bytes")


if __name__ == "__main__":
    main()
