#!/usr/bin/env node
// Usage: node read.mjs FILE...
// Reads each MCAP file with the official @mcap/core library, both through its summary and indexes
// (McapIndexedReader) and record by record (McapStreamReader, validateCrcs), and prints one JSON line
// per file in the structure `catchsim mcap-dump FILE` prints. Exit 1 if any file is rejected or the
// two readings disagree (the reason goes to stderr); the remaining files are still read.
import fs from "node:fs";

import { readStructure } from "./structure.mjs";

const files = process.argv.slice(2);
if (files.length === 0) {
  process.stderr.write("usage: node read.mjs FILE...\n");
  process.exit(2);
}
let failed = false;
for (const file of files) {
  try {
    const bytes = new Uint8Array(fs.readFileSync(file));
    process.stdout.write(`${JSON.stringify(await readStructure(bytes))}\n`);
  } catch (e) {
    process.stderr.write(`${file}: ${e.message}\n`);
    failed = true;
  }
}
process.exit(failed ? 1 : 0);
