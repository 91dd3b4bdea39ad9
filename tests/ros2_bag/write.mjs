#!/usr/bin/env node
// Usage: node write.mjs OUT.mcap TRUTH.json
// Writes a ROS 2 bag the way a lab's robot would record one, with @mcap/core's McapWriter and CDR
// messages from @foxglove/rosmsg2-serialization's MessageWriter (the standard definitions parsed
// by @foxglove/rosmsg): four throws of a ball, each at rest, launched, flying free and caught,
// with the ball at rest or out of view between them, on three topics sampled at their own rates:
//   /ball_point  geometry_msgs/msg/PointStamped  200 Hz
//   /ball_pose   geometry_msgs/msg/PoseStamped   120 Hz (stamps rounded to the ns)
//   /tf          tf2_msgs/msg/TFMessage          250 Hz, the ball (child "ball") and a hand
//                                                 (child "hand", elsewhere) in each message
// Stamps count from 42.123456789 s (non-zero sec and nanosec); each message is logged 1-3 ms
// after its stamp. TRUTH gets each topic's stamps, log times and positions (full precision), and
// each throw's release: its time, position and velocity.
import fs from "node:fs";

import { McapWriter } from "@mcap/core";
import { MessageWriter } from "@foxglove/rosmsg2-serialization";

import { POINT, POSE, TF, definitionText, definitions } from "./msgdefs.mjs";

const [out, truthFile] = process.argv.slice(2);
if (!out || !truthFile || process.argv.length > 4) {
  process.stderr.write("usage: node write.mjs OUT.mcap TRUTH.json\n");
  process.exit(2);
}

// A seeded generator (mulberry32) and normal deviates: the same bag on every run.
let seed = 20261217;
function uniform() {
  seed = (seed + 0x6d2b79f5) | 0;
  let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
  t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
}
function normal() {
  return Math.sqrt(-2 * Math.log(1 - uniform())) * Math.cos(2 * Math.PI * uniform());
}

const g = 9.81;
const noise = 0.0003; // m
// The session, in s from the first stamp: [start, end, position(t) or null (out of view)].
const pieces = [];
const releases = [];
let t = 0;
const throws = [
  { p: [2.6, 2.7, 1.5], v: [-2.3, -2.4, 4.7], flight: 0.9, after: "rest" },
  { p: [2.9, 2.5, 1.4], v: [-2.5, -2.1, 4.9], flight: 0.95, after: "away" },
  { p: [2.7, 2.9, 1.6], v: [-2.2, -2.6, 4.5], flight: 0.85, after: "rest" },
  { p: [2.5, 2.6, 1.45], v: [-2.4, -2.2, 4.8], flight: 0.9, after: "away" },
];
const flightAt = (p, v, s) => [p[0] + v[0] * s, p[1] + v[1] * s, p[2] + v[2] * s - 0.5 * g * s * s];
for (const th of throws) {
  const rest = 0.45 + 0.1 * uniform();
  pieces.push([t, t + rest, () => th.p]); // in the hand
  t += rest;
  const release = t;
  releases.push({ t: release, p: th.p, v: th.v });
  pieces.push([release, release + th.flight, (s) => flightAt(th.p, th.v, s - release)]);
  t += th.flight;
  const caught = flightAt(th.p, th.v, th.flight);
  pieces.push([t, t + 0.4, () => caught]); // in the robot's cup
  t += 0.4;
  if (th.after === "away") {
    pieces.push([t, t + 0.3, null]); // carried back out of the cameras' view
    t += 0.3;
  }
}
const duration = t;
function position(s) {
  for (const [a, b, f] of pieces) if (s >= a && s < b) return f === null ? null : f(s);
  return null;
}

const base = 42n * 1000000000n + 123456789n; // ns
const stampOf = (ns) => ({ sec: Number(ns / 1000000000n), nanosec: Number(ns % 1000000000n) });
const secondsOf = ({ sec, nanosec }) => sec + nanosec * 1e-9;

const topics = [
  { topic: "/ball_point", type: POINT, hz: 200 },
  { topic: "/ball_pose", type: POSE, hz: 120 },
  { topic: "/tf", type: TF, hz: 250 },
];
const hand = [0.05, 0.5, -0.2]; // the hand's offset from the ball, m
const messages = [];
const truth = { throws: [], topics: {} };
for (const tp of topics) {
  const writer = new MessageWriter(definitions(tp.type));
  const rec = { type: tp.type, period: 1 / tp.hz, sec: [], nanosec: [], t: [], log_time_ns: [], p: [], hand: [] };
  for (let k = 0; ; ++k) {
    const ns = base + BigInt(Math.round((k * 1e9) / tp.hz));
    const s = Number(ns - base) / 1e9;
    if (s >= duration) break;
    const p0 = position(s);
    if (p0 === null) continue;
    const p = p0.map((c) => c + noise * normal());
    const stamp = stampOf(ns);
    const header = { stamp, frame_id: "world" };
    let message;
    if (tp.type === POINT) {
      message = { header, point: { x: p[0], y: p[1], z: p[2] } };
    } else if (tp.type === POSE) {
      message = { header, pose: { position: { x: p[0], y: p[1], z: p[2] }, orientation: { x: 0, y: 0, z: 0, w: 1 } } };
    } else {
      const h = p.map((c, i) => c + hand[i]);
      const transform = (child, q) => ({
        header,
        child_frame_id: child,
        transform: { translation: { x: q[0], y: q[1], z: q[2] }, rotation: { x: 0, y: 0, z: 0.6, w: 0.8 } },
      });
      // The hand first: the reader must pick the ball's transform, not the first one.
      message = { transforms: [transform("hand", h), transform("ball", p)] };
      rec.hand.push(h);
    }
    const logTime = ns + BigInt(1000000 + Math.floor(2000000 * uniform()));
    messages.push({ topic: tp.topic, logTime, data: writer.writeMessage(message) });
    rec.sec.push(stamp.sec);
    rec.nanosec.push(stamp.nanosec);
    rec.t.push(secondsOf(stamp));
    rec.log_time_ns.push(logTime.toString());
    rec.p.push(p);
  }
  truth.topics[tp.topic] = rec;
}
const base_s = secondsOf(stampOf(base));
truth.throws = releases.map((r) => ({ t: base_s + r.t, offset: r.t, p: r.p, v: r.v }));
truth.base_s = base_s;
truth.gravity = g;

/** An in-memory IWritable: write(buffer) and position(). */
class MemoryWritable {
  #parts = [];
  #size = 0n;
  async write(buffer) {
    this.#parts.push(new Uint8Array(buffer)); // copy: the writer reuses its buffer
    this.#size += BigInt(buffer.byteLength);
  }
  position() {
    return this.#size;
  }
  bytes() {
    return Buffer.concat(this.#parts);
  }
}

const text = new TextEncoder();
const writable = new MemoryWritable();
const writer = new McapWriter({ writable, chunkSize: 16384 });
await writer.start({ profile: "ros2", library: "catchsim ros2_bag test (@mcap/core)" });
const channelOf = {};
for (const tp of topics) {
  const schemaId = await writer.registerSchema({ name: tp.type, encoding: "ros2msg", data: text.encode(definitionText(tp.type)) });
  channelOf[tp.topic] = await writer.registerChannel({ topic: tp.topic, schemaId, messageEncoding: "cdr", metadata: new Map() });
}
messages.sort((a, b) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : 0));
const sequence = {};
for (const m of messages) {
  sequence[m.topic] = (sequence[m.topic] ?? 0) + 1;
  await writer.addMessage({
    channelId: channelOf[m.topic],
    sequence: sequence[m.topic],
    logTime: m.logTime,
    publishTime: m.logTime,
    data: m.data,
  });
}
await writer.end();
fs.writeFileSync(out, writable.bytes());
fs.writeFileSync(truthFile, JSON.stringify(truth));
const counts = topics.map((tp) => `${tp.topic} ${truth.topics[tp.topic].t.length}`).join(", ");
console.log(`write.mjs: ${messages.length} messages (${counts}), ${releases.length} throws, ${duration.toFixed(2)} s`);
