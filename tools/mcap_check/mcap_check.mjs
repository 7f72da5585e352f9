#!/usr/bin/env node
// Checks MCAP files against the reference TypeScript implementation (@mcap/core), independently
// of triprtd::mcap:
//   node mcap_check.mjs [--expect EXPECTED.json] FILE...
// For each file: McapIndexedReader (summary, summary CRC, chunk indexes, every message through
// readMessages() with chunk CRCs, metadata through the metadata indexes) and McapStreamReader
// over the whole file (validateCrcs), whose messages must be the same set as the indexed ones;
// the DataEnd CRC is recomputed with node's zlib.crc32 where node has it. Prints one JSON line
// per file ({file, messages, channels, schemas, chunks, metadata, topics}); with --expect, each
// file's line must match the entry for its base name. Exits 1 on any error or mismatch.

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress } from "fzstd";
import { open, readFile } from "node:fs/promises";
import { basename } from "node:path";
import zlib from "node:zlib";

const decompressHandlers = {
  zstd: (buffer, decompressedSize) => {
    const out = decompress(buffer, new Uint8Array(Number(decompressedSize)));
    if (out.byteLength !== Number(decompressedSize)) {
      throw new Error(`zstd chunk decompressed to ${out.byteLength}, expected ${decompressedSize}`);
    }
    return out;
  },
};

/** IReadable over a file handle. */
function fileReadable(handle, size) {
  return {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      if (offset + length > BigInt(size)) {
        throw new Error(`read of ${length} bytes at ${offset} is past the end (${size})`);
      }
      const buffer = new Uint8Array(Number(length));
      const { bytesRead } = await handle.read(buffer, 0, buffer.byteLength, Number(offset));
      if (bytesRead !== buffer.byteLength) throw new Error(`short read at ${offset}`);
      return buffer;
    },
  };
}

const key = (m) => `${m.channelId}/${m.sequence}/${m.logTime}/${m.publishTime}/${m.data.byteLength}`;

async function checkIndexed(file) {
  const handle = await open(file, "r");
  try {
    const { size } = await handle.stat();
    const reader = await McapIndexedReader.Initialize({
      readable: fileReadable(handle, size),
      decompressHandlers,
    });
    if (reader.footer.summaryStart === 0n) throw new Error("no summary section");
    const stats = reader.statistics;
    if (!stats) throw new Error("no Statistics record in the summary");
    const topics = {};
    const keys = [];
    const perChannel = new Map();
    for await (const m of reader.readMessages({ validateCrcs: true })) {
      const channel = reader.channelsById.get(m.channelId);
      if (!channel) throw new Error(`message on channel ${m.channelId}, which the summary lacks`);
      if (channel.schemaId !== 0 && !reader.schemasById.has(channel.schemaId)) {
        throw new Error(`channel ${channel.id} uses schema ${channel.schemaId}, not in the summary`);
      }
      topics[channel.topic] = (topics[channel.topic] ?? 0) + 1;
      perChannel.set(m.channelId, (perChannel.get(m.channelId) ?? 0n) + 1n);
      keys.push(key(m));
    }
    let metadata = 0;
    for await (const _ of reader.readMetadata()) metadata++;

    // The Statistics record must agree with what the indexes yield.
    const fail = (what, got, want) => {
      throw new Error(`Statistics.${what} is ${want} but the file has ${got}`);
    };
    if (stats.messageCount !== BigInt(keys.length)) fail("message_count", keys.length, stats.messageCount);
    if (stats.chunkCount !== reader.chunkIndexes.length) fail("chunk_count", reader.chunkIndexes.length, stats.chunkCount);
    if (stats.channelCount !== reader.channelsById.size) fail("channel_count", reader.channelsById.size, stats.channelCount);
    if (stats.schemaCount !== reader.schemasById.size) fail("schema_count", reader.schemasById.size, stats.schemaCount);
    if (stats.metadataCount !== metadata) fail("metadata_count", metadata, stats.metadataCount);
    for (const [id, count] of stats.channelMessageCounts) {
      if ((perChannel.get(id) ?? 0n) !== count) fail(`channel_message_counts[${id}]`, perChannel.get(id) ?? 0n, count);
    }
    if (stats.channelMessageCounts.size !== perChannel.size) {
      fail("channel_message_counts size", perChannel.size, stats.channelMessageCounts.size);
    }
    return {
      messages: keys.length,
      channels: reader.channelsById.size,
      schemas: reader.schemasById.size,
      chunks: reader.chunkIndexes.length,
      metadata,
      topics,
      keys,
      summaryStart: reader.footer.summaryStart,
    };
  } finally {
    await handle.close();
  }
}

async function checkStreamed(file, summaryStart) {
  const bytes = await readFile(file);
  // includeChunks: each Chunk record comes before its messages, so each chunk's order shows.
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true, includeChunks: true });
  const counts = {};
  const keys = [];
  let dataEnd;
  let chunks = 0;
  let lastLogTime = null;  // in the current chunk
  // Feed it in pieces, as a stream would arrive.
  const piece = 64 * 1024;
  for (let at = 0; at < bytes.byteLength; at += piece) {
    reader.append(bytes.subarray(at, Math.min(bytes.byteLength, at + piece)));
    for (let record; (record = reader.nextRecord()); ) {
      if (record.type === "Chunk") {
        ++chunks;
        lastLogTime = null;
        continue;  // not counted: the records below are what the file holds
      }
      counts[record.type] = (counts[record.type] ?? 0) + 1;
      if (record.type === "Message") {
        keys.push(key(record));
        // triprtd::mcap writes every chunk in log-time order (a streaming reader need not sort).
        if (lastLogTime !== null && record.logTime < lastLogTime) {
          throw new Error(`chunk ${chunks}: message log_time ${record.logTime} after ${lastLogTime}: not in log-time order`);
        }
        lastLogTime = record.logTime;
      } else if (record.type !== "Schema" && record.type !== "Channel") {
        lastLogTime = null;  // outside a chunk
      }
      if (record.type === "DataEnd") dataEnd = record;
    }
  }
  if (!reader.done()) throw new Error(`stream reader not done after all ${bytes.byteLength} bytes`);
  if (!dataEnd) throw new Error("no DataEnd record");
  // @mcap/core does not check the data-section CRC; check it where DataEnd is the plain 13-byte
  // record right before the summary (as every writer makes it).
  const dataEndOffset = Number(summaryStart) - 13;
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const plainDataEnd =
    dataEndOffset >= 0 && bytes[dataEndOffset] === 0x0f && view.getBigUint64(dataEndOffset + 1, true) === 4n;
  if (dataEnd.dataSectionCrc !== 0 && plainDataEnd && typeof zlib.crc32 === "function") {
    const crc = zlib.crc32(bytes.subarray(0, dataEndOffset)) >>> 0;
    if (crc !== dataEnd.dataSectionCrc) {
      throw new Error(`DataEnd.data_section_crc ${dataEnd.dataSectionCrc} != computed ${crc}`);
    }
  }
  return { counts, keys };
}

async function check(file) {
  const indexed = await checkIndexed(file);
  const streamed = await checkStreamed(file, indexed.summaryStart);
  if (streamed.keys.length !== indexed.keys.length) {
    throw new Error(`indexed reader gave ${indexed.keys.length} messages, stream reader ${streamed.keys.length}`);
  }
  // The indexed reader yields in log-time order, the stream in file order: compare as sets.
  const a = [...indexed.keys].sort();
  const b = [...streamed.keys].sort();
  for (let i = 0; i < a.length; i++) {
    if (a[i] !== b[i]) throw new Error(`indexed and streamed messages differ: ${a[i]} vs ${b[i]}`);
  }
  const { keys: _k, summaryStart: _s, ...result } = indexed;
  return { file, ...result, records: streamed.counts };
}

/** JSON with object keys sorted, for order-independent comparison. */
const canonical = (v) =>
  v !== null && typeof v === "object" && !Array.isArray(v)
    ? `{${Object.keys(v).sort().map((k) => `${JSON.stringify(k)}:${canonical(v[k])}`).join(",")}}`
    : JSON.stringify(v);

function sameAs(result, expected) {
  for (const [name, want] of Object.entries(expected)) {
    if (canonical(result[name]) !== canonical(want)) {
      return `${name}: got ${canonical(result[name])}, expected ${canonical(want)}`;
    }
  }
  return undefined;
}

async function main(argv) {
  let expect;
  const files = [];
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === "--expect") expect = JSON.parse(await readFile(argv[++i], "utf8"));
    else files.push(argv[i]);
  }
  if (files.length === 0) {
    console.error("usage: node mcap_check.mjs [--expect EXPECTED.json] FILE...");
    return 2;
  }
  let failed = 0;
  for (const file of files) {
    try {
      const result = await check(file);
      console.log(JSON.stringify(result));
      if (expect) {
        const want = expect[basename(file)];
        const mismatch = want ? sameAs(result, want) : "no entry in the expectations";
        if (mismatch) throw new Error(`not as expected: ${mismatch}`);
      }
    } catch (error) {
      failed++;
      console.error(`mcap_check: ${file}: ${error instanceof Error ? error.message : String(error)}`);
    }
  }
  return failed === 0 ? 0 : 1;
}

process.exitCode = await main(process.argv.slice(2));
