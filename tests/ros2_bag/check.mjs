#!/usr/bin/env node
// Usage: node check.mjs TRUTH.json TOPIC SAMPLES.csv CATCHSIM_OUTPUT.txt [stamp|log-time]
// Compares what `catchsim recording BAG --topic TOPIC --samples-out SAMPLES.csv` read (and printed)
// with what write.mjs wrote: every sample's time (the header stamp, or the log time) and position
// within 1e-12, and the throws it found: as many as were thrown, each released within one sample
// period of the true release, its fitted release state near the true flight's at that time.
import fs from "node:fs";

const [truthFile, topic, samplesFile, outputFile, clock = "stamp"] = process.argv.slice(2);
if (!outputFile || process.argv.length > 7 || !["stamp", "log-time"].includes(clock)) {
  process.stderr.write("usage: node check.mjs TRUTH.json TOPIC SAMPLES.csv CATCHSIM_OUTPUT.txt [stamp|log-time]\n");
  process.exit(2);
}
const truth = JSON.parse(fs.readFileSync(truthFile, "utf8"));
const rec = truth.topics[topic];
const problems = [];
const fail = (what) => {
  if (problems.length < 20) problems.push(what);
  else if (problems.length === 20) problems.push("...");
};

// catchsim's seconds of a log time: whole seconds plus the rest times 1e-9, as its reader computes them.
const logSeconds = (ns) => Number(BigInt(ns) / 1000000000n) + Number(BigInt(ns) % 1000000000n) * 1e-9;

const lines = fs.readFileSync(samplesFile, "utf8").trim().split("\n");
if (lines[0] !== "t,x,y,z") fail(`${samplesFile}: header '${lines[0]}', expected t,x,y,z`);
const samples = lines.slice(1).map((l) => l.split(",").map(Number));
if (samples.length !== rec.t.length) fail(`${samples.length} samples read, ${rec.t.length} written`);
let worstT = 0;
let worstP = 0;
for (let i = 0; i < Math.min(samples.length, rec.t.length); ++i) {
  const want = clock === "stamp" ? rec.t[i] : logSeconds(rec.log_time_ns[i]);
  const [t, x, y, z] = samples[i];
  const dt = Math.abs(t - want);
  const dp = Math.max(...[x, y, z].map((c, k) => Math.abs(c - rec.p[i][k])));
  worstT = Math.max(worstT, dt);
  worstP = Math.max(worstP, dp);
  if (!(dt <= 1e-12)) fail(`sample ${i + 1}: t = ${t}, written ${want} (${clock})`);
  if (!(dp <= 1e-12)) fail(`sample ${i + 1}: (${x}, ${y}, ${z}), written (${rec.p[i].join(", ")})`);
}

// The throws table: "    0     42.593    43.498      182   ( 2.603,  2.703,  1.494)   (-2.300, -2.399,  4.713) ..."
const number = "(-?[0-9.]+)";
const row = new RegExp(`^\\s*\\d+\\s+${number}\\s+${number}\\s+\\d+\\s+\\(\\s*${number},\\s*${number},\\s*${number}\\)\\s+\\(\\s*${number},\\s*${number},\\s*${number}\\)`);
const found = fs.readFileSync(outputFile, "utf8").split("\n").map((l) => l.match(row)).filter(Boolean).map((m) => m.slice(1).map(Number));
if (found.length !== truth.throws.length) fail(`${found.length} throws found, ${truth.throws.length} thrown`);
const g = truth.gravity;
const offset = clock === "stamp" ? 0 : 0.003; // a log time is 1 to 3 ms after the stamp
let worstRelease = 0;
for (let k = 0; k < Math.min(found.length, truth.throws.length); ++k) {
  const [t0, , px, py, pz, vx, vy, vz] = found[k];
  const th = truth.throws[k];
  // t0 is printed to the ms: allow half of one more; a fit may take in the last sample in the hand.
  const late = t0 - th.t;
  worstRelease = Math.max(worstRelease, Math.abs(late));
  if (!(late >= -rec.period - 0.0005 - offset && late <= rec.period + 0.0005 + offset))
    fail(`throw ${k}: found from ${t0} s, released at ${th.t} s (a sample period is ${rec.period} s)`);
  const s = t0 - th.t;
  const p = [th.p[0] + th.v[0] * s, th.p[1] + th.v[1] * s, th.p[2] + th.v[2] * s - 0.5 * g * s * s];
  const v = [th.v[0], th.v[1], th.v[2] - g * s];
  const dp = Math.max(...[px, py, pz].map((c, i) => Math.abs(c - p[i])));
  const dv = Math.max(...[vx, vy, vz].map((c, i) => Math.abs(c - v[i])));
  if (!(dp <= 0.01 + offset * 6) || !(dv <= 0.1))
    fail(`throw ${k}: release (${px}, ${py}, ${pz}) m, (${vx}, ${vy}, ${vz}) m/s; the flight at ${t0} s: (${p.map((c) => c.toFixed(3))}), (${v.map((c) => c.toFixed(3))})`);
}

const summary = `${topic} (${rec.type}, ${clock}): ${samples.length} samples, worst |dt| ${worstT.toExponential(1)} s, worst |dp| ${worstP.toExponential(1)} m; ${found.length} throws, releases within ${(1e3 * worstRelease).toFixed(1)} ms`;
if (problems.length) {
  console.log(`FAIL: ${summary}`);
  for (const p of problems) console.log(`    ${p}`);
  process.exit(1);
}
console.log(`ok: ${summary}`);
