// An MCAP file's structure as read by the official @mcap/core library, in exactly the shape that
// `catchsim mcap-dump FILE` prints (see replays/src/inspect.cpp), so the two readers can be compared.
//
// The file is read twice, and both readings must succeed and agree:
//  1. McapIndexedReader: footer -> summary (checks the summary CRC) -> chunk indexes -> message
//     indexes -> chunks (checks chunk CRCs), attachments and metadata through their indexes.
//  2. McapStreamReader with validateCrcs: every record of the file in order (chunk and attachment
//     CRCs), ending with the footer and the closing magic.
// On top of what @mcap/core itself checks, the Data End record's data_section_crc is recomputed
// the way @mcap/core's McapWriter computes it (CRC-32 of every byte from offset 0, the leading
// magic included, up to the first byte of the Data End record), because neither of @mcap/core's
// readers verifies it; and the Statistics record is checked against what the file holds.
import zlib from "node:zlib";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress as zstdDecompress } from "fzstd";

export const decompressHandlers = {
  zstd: (data, size) => {
    const out = zstdDecompress(data, new Uint8Array(toNumber(size, "chunk uncompressed_size")));
    if (BigInt(out.byteLength) !== BigInt(size)) {
      throw new Error(`zstd chunk decompressed to ${out.byteLength} bytes, the record says ${size}`);
    }
    return out;
  },
};

async function crc32(bytes) {
  if (typeof zlib.crc32 === "function") return zlib.crc32(bytes) >>> 0;
  // Older node: the CRC-32 implementation @mcap/core itself uses (installed as its dependency).
  const { crc32: foxgloveCrc32 } = await import("@foxglove/crc");
  return foxgloveCrc32(bytes) >>> 0;
}

function toNumber(v, what) {
  const n = typeof v === "bigint" ? Number(v) : v;
  if (!Number.isSafeInteger(n)) throw new Error(`${what} (${v}) is not representable as a JSON number`);
  return n;
}

function bufferReadable(bytes) {
  return {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, size) => {
      const start = Number(offset);
      const end = start + Number(size);
      if (offset < 0n || end > bytes.byteLength) {
        throw new Error(`read of ${size} bytes at offset ${offset} is past the end of the file (${bytes.byteLength} bytes)`);
      }
      return bytes.subarray(start, end);
    },
  };
}

function statisticsJson(s) {
  if (!s) return null;
  return {
    messages: toNumber(s.messageCount, "Statistics message_count"),
    schemas: s.schemaCount,
    channels: s.channelCount,
    attachments: s.attachmentCount,
    metadata: s.metadataCount,
    chunks: s.chunkCount,
  };
}

function build({ header, schemas, channels, counts, attachments, metadata, statistics }) {
  const schemaList = [...schemas.values()].sort((a, b) => a.id - b.id);
  const channelList = [...channels.values()].sort((a, b) => a.id - b.id);
  let total = 0;
  for (const n of counts.values()) total += n;
  return {
    profile: header.profile,
    library: header.library,
    schemas: schemaList.map((s) => ({ id: s.id, name: s.name, encoding: s.encoding })),
    channels: channelList.map((c) => ({
      id: c.id,
      topic: c.topic,
      schema: c.schemaId === 0 ? "" : (schemas.get(c.schemaId)?.name ?? ""),
      message_encoding: c.messageEncoding,
      messages: counts.get(c.id) ?? 0,
    })),
    messages: total,
    attachments: attachments.map((a) => ({ name: a.name, media_type: a.mediaType, bytes: a.data.byteLength })),
    metadata: metadata.map((m) => ({ name: m.name, keys: [...m.metadata.keys()].sort() })),
    statistics: statisticsJson(statistics),
  };
}

function count(map, key) {
  map.set(key, (map.get(key) ?? 0) + 1);
}

/** Path 1: the summary and the indexes. */
async function readIndexed(bytes) {
  const reader = await McapIndexedReader.Initialize({ readable: bufferReadable(bytes), decompressHandlers });
  const counts = new Map();
  let lastLogTime;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    if (lastLogTime !== undefined && m.logTime < lastLogTime) {
      throw new Error(`readMessages() went back in time: ${m.logTime} after ${lastLogTime}`);
    }
    lastLogTime = m.logTime;
    count(counts, m.channelId);
  }
  const attachments = [];
  for await (const a of reader.readAttachments({ validateCrcs: true })) attachments.push(a);
  const metadata = [];
  for await (const m of reader.readMetadata()) metadata.push(m);
  return {
    reader,
    header: reader.header,
    schemas: reader.schemasById,
    channels: reader.channelsById,
    counts,
    attachments,
    metadata,
    statistics: reader.statistics,
  };
}

/** Path 2: every record of the file, in order. */
function readStream(bytes) {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true, includeChunks: true });
  reader.append(bytes);
  let header;
  let statistics;
  let dataEnd;
  let footer;
  let chunks = 0;
  const schemas = new Map();
  const channels = new Map();
  const counts = new Map();
  const attachments = [];
  const metadata = [];
  for (let rec; (rec = reader.nextRecord()); ) {
    switch (rec.type) {
      case "Header": header = rec; break;
      case "Schema": schemas.set(rec.id, rec); break;
      case "Channel": channels.set(rec.id, rec); break;
      case "Message": count(counts, rec.channelId); break;
      case "Chunk": ++chunks; break;
      case "Attachment": attachments.push(rec); break;
      case "Metadata": metadata.push(rec); break;
      case "Statistics": statistics = rec; break;
      case "DataEnd": dataEnd = rec; break;
      case "Footer": footer = rec; break;
      default: break;
    }
  }
  if (!reader.done()) {
    throw new Error(`stream reader stopped ${reader.bytesRemaining()} bytes before the end: no complete footer and closing magic`);
  }
  if (!header) throw new Error("stream reader found no Header record");
  return { header, schemas, channels, counts, attachments, metadata, statistics, dataEnd, footer, chunks };
}

function describeDiff(a, b, path = "") {
  if (JSON.stringify(a) === JSON.stringify(b)) return [];
  if (a && b && typeof a === "object" && typeof b === "object" && Array.isArray(a) === Array.isArray(b)) {
    const keys = new Set([...Object.keys(a), ...Object.keys(b)]);
    return [...keys].flatMap((k) => describeDiff(a[k], b[k], `${path}${Array.isArray(a) ? `[${k}]` : `.${k}`}`));
  }
  return [`${path || "."}: indexed ${JSON.stringify(a)} vs stream ${JSON.stringify(b)}`];
}

/**
 * Reads `bytes` (a Uint8Array holding a whole MCAP file) both ways; returns the structure object.
 * Throws an Error naming what failed when @mcap/core rejects the file or the two readings disagree.
 */
export async function readStructure(bytes) {
  let indexed;
  try {
    indexed = await readIndexed(bytes);
  } catch (e) {
    throw new Error(`@mcap/core McapIndexedReader (summary/index path) rejected the file: ${e.message}`);
  }
  let stream;
  try {
    stream = readStream(bytes);
  } catch (e) {
    throw new Error(`@mcap/core McapStreamReader (record path, validateCrcs) rejected the file: ${e.message}`);
  }

  const problems = [];

  // Data section CRC, exactly as McapWriter computes it (which the readers do not check).
  const stored = stream.dataEnd?.dataSectionCrc ?? 0;
  if (stored !== 0) {
    const computed = await crc32(bytes.subarray(0, Number(indexed.reader.dataEndOffset)));
    if (computed !== stored) {
      problems.push(
        `harness check (@mcap/core's readers do not verify this CRC): ` +
          `Data End data_section_crc is ${stored}, but CRC-32 of bytes [0, ${indexed.reader.dataEndOffset}) ` +
          `(leading magic through the last byte before the Data End record, as @mcap/core's McapWriter computes it) is ${computed}`,
      );
    }
  }

  const fromIndex = build(indexed);
  const fromStream = build(stream);
  // A file whose summary repeats no Schema/Channel records is valid; then only the stream knows them.
  if (indexed.schemas.size === 0 && stream.schemas.size !== 0) fromIndex.schemas = fromStream.schemas;
  if (indexed.channels.size === 0 && stream.channels.size !== 0) {
    fromIndex.channels = fromStream.channels.map((c) => ({ ...c, messages: indexed.counts.get(c.id) ?? 0 }));
  }
  for (const d of describeDiff(fromIndex, fromStream)) {
    problems.push(`the two @mcap/core readings disagree: ${d}`);
  }

  // Statistics against what the file holds (spec: counts of the records in the file).
  const s = stream.statistics;
  if (s) {
    const want = {
      message_count: [s.messageCount, BigInt(fromStream.messages)],
      chunk_count: [s.chunkCount, stream.chunks],
      attachment_count: [s.attachmentCount, stream.attachments.length],
      metadata_count: [s.metadataCount, stream.metadata.length],
      channel_count: [s.channelCount, stream.channels.size],
      schema_count: [s.schemaCount, stream.schemas.size],
    };
    for (const [field, [said, held]] of Object.entries(want)) {
      if (BigInt(said) !== BigInt(held)) problems.push(`Statistics ${field} is ${said}, the file holds ${held}`);
    }
    for (const [id, said] of s.channelMessageCounts) {
      const held = stream.counts.get(id) ?? 0;
      if (said !== BigInt(held)) {
        problems.push(`Statistics channel_message_counts[${id}] is ${said}, the file holds ${held}`);
      }
    }
  }

  if (problems.length > 0) throw new Error(problems.join("\n  "));
  return fromStream;
}
