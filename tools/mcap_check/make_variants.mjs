#!/usr/bin/env node
// Writes MCAP files in every layout variant the spec allows with the reference writer
// (@mcap/core's McapWriter), for the reader's conformance test (tests/libs/mcap/
// layout_variants_test.sh):
//   node make_variants.mjs OUT_DIR
// Each file holds the same content: 2 schemas, 3 channels (one schemaless), 600 messages, one
// metadata record and two attachments; the variants differ in layout only: chunked or not, lz4,
// zstd or uncompressed chunks (compressed by the Debian `lz4`/`zstd` tools, not by the code
// under test), small chunks (schemas and channels repeated in the data section), and every
// summary option on or off. OUT_DIR/expected.json says what `triprtd_replay info --json` must
// report for each file.

import { McapWriter } from "@mcap/core";
import { execFileSync } from "node:child_process";
import { mkdirSync, writeFileSync } from "node:fs";
import { join } from "node:path";

const out = process.argv[2];
if (!out) {
  console.error("usage: node make_variants.mjs OUT_DIR");
  process.exit(2);
}
mkdirSync(out, { recursive: true });

// A writable that collects the file in memory.
class Buffered {
  constructor() {
    this.parts = [];
    this.size = 0n;
  }
  position() {
    return this.size;
  }
  async write(buffer) {
    this.parts.push(Buffer.from(buffer));
    this.size += BigInt(buffer.byteLength);
  }
  bytes() {
    return Buffer.concat(this.parts);
  }
}

const tool = (name, args) => (data) => ({
  compression: name,
  compressedData: new Uint8Array(execFileSync(name, args, { input: Buffer.from(data), maxBuffer: 1 << 28 })),
});
const compressors = {
  none: undefined,
  lz4: tool("lz4", ["-c", "-q"]),
  zstd: tool("zstd", ["-c", "-q"]),
};

const all = {
  useStatistics: true,
  useSummaryOffsets: true,
  useChunks: true,
  repeatSchemas: true,
  repeatChannels: true,
  useAttachmentIndex: true,
  useMetadataIndex: true,
  useMessageIndex: true,
  useChunkIndex: true,
};
const noSummary = Object.fromEntries(
  Object.keys(all).map((k) => [k, k === "useChunks" || k === "useMessageIndex"]),
);
const variants = {
  full: { ...all },
  full_lz4: { ...all, compress: "lz4" },
  full_zstd: { ...all, compress: "zstd" },
  small_chunks_lz4: { ...all, compress: "lz4", chunkSize: 512 },
  small_chunks_zstd: { ...all, compress: "zstd", chunkSize: 512 },
  no_summary: { ...noSummary },
  no_summary_lz4: { ...noSummary, compress: "lz4", chunkSize: 2048 },
  statistics_only: { ...noSummary, useStatistics: true },
  no_repeated_schemas: { ...all, repeatSchemas: false },
  no_repeated_channels: { ...all, repeatChannels: false, useChunkIndex: false },
  no_repeated_schemas_or_channels: { ...all, repeatSchemas: false, repeatChannels: false, useChunkIndex: false },
  no_message_index: { ...all, useMessageIndex: false },
  no_chunk_index: { ...all, useChunkIndex: false },
  no_metadata_index: { ...all, useMetadataIndex: false },
  no_attachment_index: { ...all, useAttachmentIndex: false },
  no_summary_offsets: { ...all, useSummaryOffsets: false },
  // Unchunked, @mcap/core 2.2.2 indexes an attachment or metadata record at the start of the
  // records it still buffers (the messages before it), not at the record: the Attachment and
  // Metadata Indexes of such a file point at other records, which the reader rightly refuses.
  // So these two variants have no such indexes.
  unchunked: { ...all, useChunks: false, useMessageIndex: false, useChunkIndex: false,
    useAttachmentIndex: false, useMetadataIndex: false },
  unchunked_no_summary: { ...noSummary, useChunks: false, useMessageIndex: false },
};

const text = (s) => new TextEncoder().encode(s);
const expected = {};
for (const [name, v] of Object.entries(variants)) {
  const writable = new Buffered();
  const { compress, ...options } = v;
  const writer = new McapWriter({ writable, ...options, compressChunk: compressors[compress ?? "none"] });
  await writer.start({ profile: "", library: "make_variants" });
  const a = await writer.registerSchema({ name: "pkg::A", encoding: "omgidl", data: text("struct A { long x; };") });
  const b = await writer.registerSchema({ name: "pkg::B", encoding: "omgidl", data: text("struct B { double y; };") });
  const channels = [
    await writer.registerChannel({ topic: "a", schemaId: a, messageEncoding: "cdr", metadata: new Map() }),
    await writer.registerChannel({ topic: "b", schemaId: b, messageEncoding: "cdr", metadata: new Map([["k", "v"]]) }),
    await writer.registerChannel({ topic: "raw", schemaId: 0, messageEncoding: "application/octet-stream", metadata: new Map() }),
  ];
  const counts = [0, 0, 0];
  for (let i = 0; i < 600; ++i) {
    const c = i % 7 === 0 ? 2 : i % 3 === 0 ? 1 : 0;
    ++counts[c];
    await writer.addMessage({
      channelId: channels[c],
      sequence: i,
      logTime: BigInt(1000 + i),
      publishTime: BigInt(1000 + i),
      data: text(`message ${i} on ${c}`),
    });
    if (i === 100) {
      await writer.addAttachment({
        name: "config.yaml", logTime: 5000n, createTime: 4000n, mediaType: "application/yaml",
        data: text("seed: 2\n"),
      });
    }
    if (i === 300) {
      await writer.addMetadata({ name: "run", metadata: new Map([["seed", "2"], ["who", "variants"]]) });
    }
  }
  await writer.addAttachment({
    name: "empty.bin", logTime: 6000n, createTime: 6000n, mediaType: "application/octet-stream",
    data: new Uint8Array(0),
  });
  await writer.end();
  writeFileSync(join(out, `${name}.mcap`), writable.bytes());
  expected[`${name}.mcap`] = {
    messages: 600,
    schemas: [
      { id: a, name: "pkg::A", encoding: "omgidl" },
      { id: b, name: "pkg::B", encoding: "omgidl" },
    ],
    channels: [
      { topic: "a", type: "pkg::A", encoding: "cdr", messages: counts[0], metadata: {} },
      { topic: "b", type: "pkg::B", encoding: "cdr", messages: counts[1], metadata: { k: "v" } },
      { topic: "raw", type: "", encoding: "application/octet-stream", messages: counts[2], metadata: {} },
    ],
    metadata: { run: { seed: "2", who: "variants" } },
    attachments: [
      { name: "config.yaml", media_type: "application/yaml", size: 8, log_time_ns: 5000, create_time_ns: 4000 },
      { name: "empty.bin", media_type: "application/octet-stream", size: 0, log_time_ns: 6000, create_time_ns: 6000 },
    ],
    compression: compress ?? "",
  };
}
writeFileSync(join(out, "expected.json"), JSON.stringify(expected, null, 1) + "\n");
console.log(`make_variants: ${Object.keys(variants).length} files in ${out}`);
