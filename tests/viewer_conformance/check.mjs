#!/usr/bin/env node
// Usage: node check.mjs STUDIO_BUNDLE.js [--expect-fail] FILE...
// Opens each catchsim replay with the consumers' own code and checks what a viewer needs:
//  - Foxglove's channel parser, parseChannel and parseJsonSchema, taken at run time from the
//    published @foxglove/studio-base 1.48.0 bundle (STUDIO_BUNDLE.js; Lichtblick forked this code),
//    parses every JSON channel's schema and decodes every message; a channel it rejects is one the
//    viewer drops;
//  - ajv validates every message against Foxglove's published JSON schemas (@foxglove/schemas) for
//    foxglove.* channels, which the file must embed unchanged, and against the file's own schema
//    for catchsim.* channels;
//  - /tf is a tree under "world" (one parent per frame, no self-transform, no cycle) holding every
//    frame /scene and /robot draw in; /robot's meshes load in three.js's OBJLoader (the loader of
//    Foxglove's 3D panel); every /scene message carries the whole observation trail so far (a seek
//    shows it); /catchsim/joints holds every joint by name every 10 ms.
// Prints one line per file; exit 1 when a file fails (or, after --expect-fail, passes).
import fs from "node:fs";
import { McapIndexedReader } from "@mcap/core";
import * as fzstd from "fzstd";
import Ajv2020 from "ajv/dist/2020.js";
import base64 from "@protobufjs/base64";
import published from "@foxglove/schemas/jsonschema.js";
import { OBJLoader } from "three/examples/jsm/loaders/OBJLoader.js";

const args = process.argv.slice(2);
if (args.length < 2) {
  process.stderr.write("usage: node check.mjs STUDIO_BUNDLE.js [--expect-fail] FILE...\n");
  process.exit(2);
}

// The source of `function NAME(...) {...}` in a bundle: braces counted outside strings, template
// text and comments.
function functionSource(src, name) {
  const start = src.indexOf(`function ${name}(`);
  if (start < 0) throw new Error(`the bundle has no function ${name}`);
  let i = src.indexOf(")", start);
  i = src.indexOf("{", i);
  const stack = [];  // "{" code braces, "`" template text
  for (; i < src.length; ++i) {
    const c = src[i];
    const top = stack[stack.length - 1];
    if (top === "`") {
      if (c === "\\") ++i;
      else if (c === "`") stack.pop();
      else if (c === "$" && src[i + 1] === "{") stack.push("{"), ++i;
      continue;
    }
    if (c === "'" || c === '"') {
      for (++i; src[i] !== c; ++i) if (src[i] === "\\") ++i;
    } else if (c === "/" && src[i + 1] === "/") {
      i = src.indexOf("\n", i);
    } else if (c === "/" && src[i + 1] === "*") {
      i = src.indexOf("*/", i) + 1;
    } else if (c === "`") {
      stack.push("`");
    } else if (c === "{") {
      stack.push("{");
    } else if (c === "}") {
      stack.pop();
      if (stack.length === 0) return src.slice(start, i + 1);
    }
  }
  throw new Error(`function ${name} does not end in the bundle`);
}

const bundle = fs.readFileSync(args[0], "utf8");
const { parseChannel } = new Function(
  "base64",
  `"use strict";\n${functionSource(bundle, "parseJsonSchema")}\n${functionSource(bundle, "parseChannel")}\n` +
    "return { parseChannel };",
)(base64);

const ajv = new Ajv2020({ allErrors: false, strict: false });
const publishedByName = new Map(Object.values(published).map((s) => [s.title, s]));
const validators = new Map();
function validator(name, schema) {
  if (!validators.has(name)) validators.set(name, ajv.compile(schema));
  return validators.get(name);
}

// Every object has properties and every array typed items: what parseJsonSchema walks.
function checkTyped(schema, path, problems) {
  if (schema.type === "object") {
    if (typeof schema.properties !== "object") problems.push(`${path}: object without properties`);
    for (const [k, v] of Object.entries(schema.properties ?? {})) checkTyped(v, `${path}.${k}`, problems);
  } else if (schema.type === "array") {
    if (typeof schema.items !== "object" || schema.items.type === undefined) problems.push(`${path}: array without typed items`);
    else checkTyped(schema.items, `${path}[]`, problems);
  }
}

const decoder = new TextDecoder();

async function check(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const readable = { size: async () => BigInt(bytes.length), read: async (o, n) => bytes.subarray(Number(o), Number(o + n)) };
  const reader = await McapIndexedReader.Initialize({
    readable,
    decompressHandlers: { zstd: (data, size) => fzstd.decompress(data, new Uint8Array(Number(size))) },
  });
  const problems = [];
  const parsed = new Map();  // channel id -> { topic, schemaName, deserialize, validate }
  for (const channel of reader.channelsById.values()) {
    const schema = reader.schemasById.get(channel.schemaId);
    if (channel.messageEncoding !== "json") {
      // The exact binary state, for verification only.
      if (channel.topic !== "/catchsim/state") problems.push(`${channel.topic}: encoding ${channel.messageEncoding}`);
      continue;
    }
    if (schema === undefined || schema.encoding !== "jsonschema") {
      problems.push(`${channel.topic}: no JSON schema`);
      continue;
    }
    let channelParse;
    try {
      channelParse = parseChannel({ messageEncoding: "json", schema: { name: schema.name, encoding: schema.encoding, data: schema.data } });
    } catch (e) {
      problems.push(`${channel.topic}: Foxglove's parseChannel drops the channel: ${e.message}`);
      continue;
    }
    const embedded = JSON.parse(decoder.decode(schema.data));
    const typing = [];
    checkTyped(embedded, schema.name, typing);
    problems.push(...typing.map((p) => `${channel.topic}: ${p}`));
    let validate;
    if (schema.name.startsWith("foxglove.")) {
      const reference = publishedByName.get(schema.name);
      if (reference === undefined) {
        problems.push(`${channel.topic}: ${schema.name} is not a published Foxglove schema`);
        continue;
      }
      if (JSON.stringify(embedded) !== JSON.stringify(reference))
        problems.push(`${channel.topic}: the embedded ${schema.name} differs from @foxglove/schemas'`);
      validate = validator(schema.name, reference);
    } else {
      try {
        validate = validator(`${file}#${schema.name}`, embedded);
      } catch (e) {
        problems.push(`${channel.topic}: ajv cannot compile ${schema.name}: ${e.message}`);
        continue;
      }
    }
    parsed.set(channel.id, { topic: channel.topic, deserialize: channelParse.deserialize, validate });
  }

  const byTopic = new Map();
  let messages = 0;
  for await (const m of reader.readMessages()) {
    const p = parsed.get(m.channelId);
    if (p === undefined) continue;
    ++messages;
    const where = `${p.topic} message at ${m.logTime} ns`;
    let value;
    try {
      value = JSON.parse(decoder.decode(m.data));
      p.deserialize(m.data);  // as the viewer does: base64 fields decoded
    } catch (e) {
      problems.push(`${where}: ${e.message}`);
      continue;
    }
    if (!p.validate(value)) {
      const err = p.validate.errors[0];
      problems.push(`${where}: ${err.instancePath || "/"} ${err.message}`);
    }
    if (!byTopic.has(p.topic)) byTopic.set(p.topic, []);
    byTopic.get(p.topic).push({ t: m.logTime, value, data: m.data, deserialize: p.deserialize });
  }
  // (An oracle trial observes nothing.)
  for (const topic of ["/tf", "/scene", "/robot", "/catchsim/joints", "/catchsim/outcome"])
    if (!byTopic.has(topic)) problems.push(`${topic}: no messages`);
  if (problems.length > 0) return { problems, summary: "" };

  // /tf: a tree rooted at world.
  let frames = null;
  for (const { t, value } of byTopic.get("/tf")) {
    const parent = new Map();
    for (const tr of value.transforms) {
      if (tr.parent_frame_id === tr.child_frame_id) problems.push(`/tf at ${t}: ${tr.child_frame_id} is its own parent`);
      if (parent.has(tr.child_frame_id)) problems.push(`/tf at ${t}: ${tr.child_frame_id} has two parents`);
      parent.set(tr.child_frame_id, tr.parent_frame_id);
    }
    const roots = new Set([...parent.values()].filter((f) => !parent.has(f)));
    if (roots.size !== 1 || !roots.has("world")) problems.push(`/tf at ${t}: roots ${[...roots].join(", ")}, expected world`);
    for (const child of parent.keys()) {
      let f = child;
      for (let steps = 0; parent.has(f); ++steps) {
        if (steps > parent.size) {
          problems.push(`/tf at ${t}: a cycle through ${child}`);
          break;
        }
        f = parent.get(f);
      }
    }
    frames ??= new Set([...parent.keys(), "world"]);
  }

  // /robot: one message at the start, every link's visuals, meshes that load.
  const robot = byTopic.get("/robot");
  if (robot.length !== 1 || robot[0].t !== 0n) problems.push(`/robot: ${robot.length} messages, expected one at t = 0`);
  let meshes = 0, triangles = 0;
  const decoded = robot[0].deserialize(robot[0].data);
  for (const e of decoded.entities) {
    if (!frames.has(e.frame_id)) problems.push(`/robot ${e.id}: frame ${e.frame_id} is not in /tf`);
    if (!e.frame_locked) problems.push(`/robot ${e.id}: not locked to its frame`);
    for (const model of e.models) {
      if (model.media_type !== "model/obj") continue;
      const group = new OBJLoader().parse(decoder.decode(model.data));
      let n = 0;
      group.traverse((o) => {
        if (o.isMesh) n += o.geometry.attributes.position.count / 3;
      });
      if (n === 0) problems.push(`/robot ${e.id}: its mesh has no triangles`);
      ++meshes;
      triangles += n;
    }
  }
  if (meshes === 0) problems.push("/robot: no meshes");

  // /scene: frames known; every message with the trail so far.
  const observations = (byTopic.get("/catchsim/observation") ?? []).map(({ value }) => value);
  let previous = 0;
  for (const { t, value } of byTopic.get("/scene")) {
    for (const e of value.entities)
      if (!frames.has(e.frame_id)) problems.push(`/scene at ${t}: frame ${e.frame_id} is not in /tf`);
    const trail = value.entities.find((e) => e.id === "observations");
    const points = trail === undefined ? [] : trail.lines[0].points;
    const seconds = Number(t) * 1e-9;
    const due = observations.filter((o) => o.t_available < seconds - 0.011).length;
    if (points.length < previous || points.length < due)
      problems.push(`/scene at ${t}: the trail holds ${points.length} observations, ${Math.max(previous, due)} were due`);
    points.forEach((p, k) => {
      const o = observations[k].p;
      if (Math.hypot(p.x - o[0], p.y - o[1], p.z - o[2]) > 1e-4) problems.push(`/scene at ${t}: trail point ${k} is not observation ${k}`);
    });
    previous = points.length;
  }

  // /catchsim/joints: every 10 ms, every joint by name.
  const joints = byTopic.get("/catchsim/joints");
  joints.forEach(({ t, value }, k) => {
    const names = new Set(value.joints.map((j) => j.name));
    if (names.size !== value.joints.length || names.size < 8 || names.has(""))
      problems.push(`/catchsim/joints at ${t}: joints not named uniquely`);
    if (k > 0 && Number(t - joints[k - 1].t) !== 1e7) problems.push(`/catchsim/joints at ${t}: not 10 ms after the last`);
  });

  // /cameraK/*: images whose decoded bytes fill width x height at their encoding, the calibration
  // they share, and detections inside the image.
  let images = 0, detections = 0;
  const cameras = [...byTopic.keys()].filter((topic) => /^\/camera\d+\/calibration$/.test(topic));
  for (const calibrationTopic of cameras) {
    const camera = calibrationTopic.slice(0, -"/calibration".length);
    const calibration = byTopic.get(calibrationTopic);
    if (calibration.length !== 1) problems.push(`${calibrationTopic}: ${calibration.length} messages, expected one`);
    const { width, height, frame_id: frame, K } = calibration[0].value;
    if (K[0] <= 0 || K[4] <= 0 || K[8] !== 1) problems.push(`${calibrationTopic}: K is not a pinhole's`);
    for (const [suffix, bytes] of [["/image", 3], ["/depth", 2]])
      for (const { t, data, deserialize } of byTopic.get(camera + suffix) ?? []) {
        const image = deserialize(data);
        if (image.width !== width || image.height !== height || image.frame_id !== frame)
          problems.push(`${camera}${suffix} at ${t}: not the calibration's ${width}x${height} in ${frame}`);
        if (!(image.data instanceof Uint8Array) || image.data.length !== image.step * image.height || image.step !== bytes * width)
          problems.push(`${camera}${suffix} at ${t}: ${image.data.length} bytes decoded, expected ${bytes * width * height}`);
        if (suffix === "/image") ++images;
      }
    for (const { t, value } of byTopic.get(camera + "/detections") ?? []) {
      for (const c of value.circles) {
        ++detections;
        if (c.position.x < 0 || c.position.y < 0 || c.position.x > width || c.position.y > height)
          problems.push(`${camera}/detections at ${t}: a circle outside the image`);
      }
    }
  }
  const cameraSummary = cameras.length === 0 ? "" : `, ${cameras.length} camera(s): ${images} images, ${detections} detections`;

  return {
    problems,
    summary: `${parsed.size} JSON channels parsed, ${messages} messages valid, /tf a tree of ${frames.size} frames, ` +
      `${meshes} meshes (${triangles} triangles) load, trail and joints complete${cameraSummary}`,
  };
}

let expectFail = false;
let failed = false;
for (const arg of args.slice(1)) {
  if (arg === "--expect-fail") {
    expectFail = true;
    continue;
  }
  let result;
  try {
    result = await check(arg);
  } catch (e) {
    result = { problems: [e.message], summary: "" };
  }
  const ok = result.problems.length === 0;
  if (ok === expectFail) failed = true;
  const first = result.problems.slice(0, 5).map((p) => `\n    ${p}`).join("");
  const more = result.problems.length > 5 ? `\n    ... ${result.problems.length - 5} more` : "";
  process.stdout.write(
    ok ? `${expectFail ? "UNEXPECTED PASS" : "ok"} ${arg}: ${result.summary}\n`
       : `${expectFail ? "rejected as expected" : "FAIL"} ${arg}:${first}${more}\n`,
  );
}
process.exit(failed ? 1 : 0);
