#!/usr/bin/env node
// Usage: node write.mjs OUT
// Writes an MCAP file with the official @mcap/core McapWriter (2 schemas, 3 channels, one without a
// schema, a few hundred messages in several uncompressed chunks, an attachment and a metadata record
// between chunks), then prints the structure JSON of what it wrote, as read back by @mcap/core
// (structure.mjs), for comparison with `catchsim mcap-dump OUT`.
import fs from "node:fs";

import { LIBRARY_IDENTIFIER, McapWriter } from "@mcap/core";

import { readStructure } from "./structure.mjs";

const out = process.argv[2];
if (!out || process.argv.length > 3) {
  process.stderr.write("usage: node write.mjs OUT\n");
  process.exit(2);
}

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
const writer = new McapWriter({ writable, chunkSize: 4096 });
await writer.start({ profile: "conformance", library: LIBRARY_IDENTIFIER });

const vector3 = await writer.registerSchema({
  name: "foxglove.Vector3",
  encoding: "jsonschema",
  data: text.encode(
    JSON.stringify({
      type: "object",
      properties: { x: { type: "number" }, y: { type: "number" }, z: { type: "number" } },
    }),
  ),
});
const event = await writer.registerSchema({
  name: "catchsim.TrialEvent",
  encoding: "jsonschema",
  data: text.encode(JSON.stringify({ type: "object", properties: { kind: { type: "string" } } })),
});
const ball = await writer.registerChannel({
  topic: "/ball/position",
  schemaId: vector3,
  messageEncoding: "json",
  metadata: new Map([["frame", "world"]]),
});
const events = await writer.registerChannel({
  topic: "/trial/events",
  schemaId: event,
  messageEncoding: "json",
  metadata: new Map(),
});
const joints = await writer.registerChannel({
  topic: "/robot/joints",
  schemaId: 0,
  messageEncoding: "catchsim.f64le",
  metadata: new Map([["joints", "7"]]),
});

const f64le = (values) => {
  const b = Buffer.alloc(8 * values.length);
  values.forEach((v, i) => b.writeDoubleLE(v, 8 * i));
  return new Uint8Array(b);
};
const sequence = new Map();
async function add(channelId, logTime, data) {
  const seq = (sequence.get(channelId) ?? 0) + 1;
  sequence.set(channelId, seq);
  await writer.addMessage({ channelId, sequence: seq, logTime, publishTime: logTime, data });
}

const step = 2_000_000n; // 2 ms
for (let i = 0; i < 150; ++i) {
  const t = BigInt(i) * step;
  const s = i / 150;
  await add(ball, t, text.encode(JSON.stringify({ x: s, y: 0.5 * s, z: 2 - s * s })));
  await add(joints, t + 1n, f64le([0, 0.1 * s, 0.2 * s, 0.3, -0.4 * s, 0.5, s]));
  if (i % 30 === 0) await add(events, t + 2n, text.encode(JSON.stringify({ kind: i === 0 ? "release" : "tick" })));
  if (i === 60) {
    await writer.addAttachment({
      name: "robot.urdf",
      mediaType: "application/xml",
      logTime: t,
      createTime: t,
      data: text.encode('<robot name="arm"><link name="base"/></robot>\n'),
    });
  }
  if (i === 100) {
    await writer.addMetadata({
      name: "trial",
      metadata: new Map([
        ["seed", "42"],
        ["planner", "trapezoid"],
        ["format_version", "1"],
      ]),
    });
  }
}
await writer.end();

const bytes = writable.bytes();
fs.writeFileSync(out, bytes);
const structure = await readStructure(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
if (structure.statistics === null || structure.statistics.chunks < 2) {
  process.stderr.write(`write.mjs: expected at least 2 chunks, wrote ${JSON.stringify(structure.statistics)}\n`);
  process.exit(1);
}
process.stdout.write(`${JSON.stringify(structure)}\n`);
