#!/usr/bin/env node
// Usage: node read.mjs BAG.mcap SAMPLES.csv TYPE TOPIC
// Reads a bag catchsim wrote (`catchsim recording ... --bag-out BAG --samples-out SAMPLES`) with
// @mcap/core (indexed reader, CRCs checked) and decodes each message with
// @foxglove/rosmsg2-serialization's MessageReader, from the definition in the bag's own schema as
// @foxglove/rosmsg parses it. The bag must be what `ros2 bag record` writes: profile "ros2", one
// channel TOPIC of TYPE, schema encoding "ros2msg" with the standard definition, message encoding
// "cdr", log time = publish time = the stamp; and its messages must hold the samples: stamps within
// the ns rounding, positions within 1e-12, header.frame_id "world", a TF's child "ball".
import fs from "node:fs";
import { isDeepStrictEqual } from "node:util";

import { McapIndexedReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import { decompress } from "fzstd";

import { POINT, POSE, TF, TRANSFORM, definitions } from "./msgdefs.mjs";

const [bagFile, samplesFile, type, topic] = process.argv.slice(2);
if (!topic || process.argv.length > 6) {
  process.stderr.write("usage: node read.mjs BAG.mcap SAMPLES.csv TYPE TOPIC\n");
  process.exit(2);
}
const problems = [];
const fail = (what) => {
  if (problems.length < 20) problems.push(what);
};

const bytes = fs.readFileSync(bagFile);
const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const decompressHandlers = { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) };
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });

if (reader.header.profile !== "ros2") fail(`profile '${reader.header.profile}', expected 'ros2'`);
const channels = [...reader.channelsById.values()];
if (channels.length !== 1) fail(`${channels.length} channels, expected 1`);
const channel = channels[0];
const schema = reader.schemasById.get(channel.schemaId);
if (channel.topic !== topic) fail(`topic '${channel.topic}', expected '${topic}'`);
if (channel.messageEncoding !== "cdr") fail(`message encoding '${channel.messageEncoding}', expected 'cdr'`);
if (!schema || schema.name !== type || schema.encoding !== "ros2msg")
  fail(`schema ${schema?.name} (${schema?.encoding}), expected ${type} (ros2msg)`);
const inBag = parse(new TextDecoder().decode(schema.data), { ros2: true });
if (!isDeepStrictEqual(inBag, definitions(type)))
  fail(`the schema's definition parses to ${JSON.stringify(inBag)}, the standard one to ${JSON.stringify(definitions(type))}`);
const messageReader = new MessageReader(inBag);

const samples = fs.readFileSync(samplesFile, "utf8").trim().split("\n").slice(1).map((l) => l.split(",").map(Number));
let i = 0;
let worstT = 0;
let worstP = 0;
for await (const m of reader.readMessages({ validateCrcs: true })) {
  const msg = messageReader.readMessage(m.data);
  if (messageReader.lastReadHadTrailingBytes()) fail(`message ${i + 1}: bytes after the last field`);
  let header, p;
  if (type === POINT) [header, p] = [msg.header, msg.point];
  else if (type === POSE) [header, p] = [msg.header, msg.pose.position];
  else {
    const t = type === TF ? msg.transforms : [msg];
    if (type === TF && t.length !== 1) fail(`message ${i + 1}: ${t.length} transforms, expected 1`);
    if (t[0].child_frame_id !== "ball") fail(`message ${i + 1}: child_frame_id '${t[0].child_frame_id}'`);
    const r = t[0].transform.rotation;
    if (r.x !== 0 || r.y !== 0 || r.z !== 0 || r.w !== 1) fail(`message ${i + 1}: rotation ${JSON.stringify(r)}`);
    [header, p] = [t[0].header, t[0].transform.translation];
  }
  if (header.frame_id !== "world") fail(`message ${i + 1}: frame_id '${header.frame_id}'`);
  const ns = BigInt(header.stamp.sec) * 1000000000n + BigInt(header.stamp.nanosec);
  if (m.logTime !== ns || m.publishTime !== ns)
    fail(`message ${i + 1}: log time ${m.logTime}, publish time ${m.publishTime}, stamp ${ns} ns`);
  if (i < samples.length) {
    const [t, x, y, z] = samples[i];
    const dt = Math.abs(header.stamp.sec + header.stamp.nanosec * 1e-9 - t);
    const dp = Math.max(Math.abs(p.x - x), Math.abs(p.y - y), Math.abs(p.z - z));
    worstT = Math.max(worstT, dt);
    worstP = Math.max(worstP, dp);
    if (!(dt <= 0.5e-9 + 1e-12)) fail(`message ${i + 1}: stamp ${header.stamp.sec} s ${header.stamp.nanosec} ns, sample t = ${t}`);
    if (!(dp <= 1e-12)) fail(`message ${i + 1}: (${p.x}, ${p.y}, ${p.z}), sample (${x}, ${y}, ${z})`);
  }
  ++i;
}
if (i !== samples.length) fail(`${i} messages, ${samples.length} samples`);

const summary = `${bagFile} (${type} on ${topic}): ${i} messages read by @mcap/core and MessageReader, worst |dt| ${worstT.toExponential(1)} s, worst |dp| ${worstP.toExponential(1)} m`;
if (problems.length) {
  console.log(`FAIL: ${summary}`);
  for (const p of problems) console.log(`    ${p}`);
  process.exit(1);
}
console.log(`ok: ${summary}`);
