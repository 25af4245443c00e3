// Reads a swap recording the way Foxglove does: @mcap/core's indexed reader (summary, chunk and
// message indexes, CRCs), then every message decoded with @foxglove/omgidl-serialization from the
// `omgidl` schema embedded in the file. Prints JSON: per-topic counts (read and in the statistics),
// decode failures, and the last MissionStatus decoded.
//
//   node read_mcap.mjs NODE_MODULES_DIR FILE.mcap
import { open } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";

const [modules, file] = process.argv.slice(2);
if (!modules || !file) {
  console.error("usage: node read_mcap.mjs NODE_MODULES_DIR FILE.mcap");
  process.exit(2);
}
const require = createRequire(path.resolve(modules) + path.sep);
const { McapIndexedReader } = require("@mcap/core");
const { FileHandleReadable } = require("@mcap/nodejs");
const { loadDecompressHandlers } = require("@mcap/support");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

const handle = await open(file, "r");
const reader = await McapIndexedReader.Initialize({
  readable: new FileHandleReadable(handle),
  decompressHandlers: await loadDecompressHandlers(),
});

// One decoder per channel, from its schema alone.
const decoders = new Map();
const topics = new Map();
for (const [id, channel] of reader.channelsById) {
  const schema = reader.schemasById.get(channel.schemaId);
  if (!schema || schema.encoding !== "omgidl" || channel.messageEncoding !== "cdr") {
    throw new Error(`channel ${channel.topic}: schema ${schema?.encoding} / ${channel.messageEncoding}, expected omgidl / cdr`);
  }
  decoders.set(id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
  topics.set(id, channel.topic);
}

const counts = {};
const failures = {};
let status = null;
let decoded = 0;
for await (const message of reader.readMessages()) {
  const topic = topics.get(message.channelId);
  counts[topic] = (counts[topic] ?? 0) + 1;
  try {
    const value = decoders.get(message.channelId).readMessage(message.data);
    decoded += 1;
    if (topic === "swap/mission/status") status = value;
  } catch (e) {
    failures[topic] = failures[topic] ?? String(e);
  }
}
await handle.close();

const statistics = {};
for (const [id, n] of reader.statistics?.channelMessageCounts ?? []) statistics[topics.get(id)] = Number(n);
console.log(JSON.stringify({
  messages: Object.values(counts).reduce((a, b) => a + b, 0),
  decoded,
  counts,
  statistics,
  failures,
  chunks: reader.chunkIndexes.length,
  status: status && {
    mode: status.mode,
    semantic_coverage: status.semantic_coverage,
    explored_volume: status.explored_volume,
    distance_flown: status.distance_flown,
    semantics: status.semantics.map((s) => ({ id: s.semantic_id, phase: s.phase, coverage: s.coverage })),
  },
}));
