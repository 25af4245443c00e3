// Connects to swap_foxglove the way Foxglove does: @foxglove/ws-protocol's client, the channels'
// `omgidl` schemas parsed with @foxglove/omgidl-parser and every message decoded with
// @foxglove/omgidl-serialization. Subscribes to the mission status and the 3D scene for SECONDS
// and prints JSON: the advertised topics, per-topic message counts, decode failures, the last
// status, the mesh entities (id, triangle vertices) and the frames seen on /tf.
//
//   node live_client.mjs NODE_MODULES_DIR ws://127.0.0.1:PORT SECONDS
import { createRequire } from "node:module";
import path from "node:path";

const [modules, url, seconds] = process.argv.slice(2);
if (!modules || !url) {
  console.error("usage: node live_client.mjs NODE_MODULES_DIR ws://HOST:PORT [SECONDS]");
  process.exit(2);
}
const require = createRequire(path.resolve(modules) + path.sep);
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { WebSocket } = require("ws");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

const wanted = ["swap/mission/status", "/scene/meshes", "/scene/paths", "/scene/camera", "/scene/map", "/tf"];
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const bySubscription = new Map();  // subscription id -> {topic, reader}
const result = { server: null, topics: [], counts: {}, failures: {}, status: null, meshes: {}, frames: [], map_points: 0, paths: {} };
const frames = new Set();

client.on("serverInfo", (info) => { result.server = info.name; });
client.on("advertise", (channels) => {
  for (const c of channels) {
    result.topics.push(c.topic);
    if (!wanted.includes(c.topic)) continue;
    if (c.encoding !== "cdr" || c.schemaEncoding !== "omgidl") {
      result.failures[c.topic] = `encoding ${c.encoding} / ${c.schemaEncoding}`;
      continue;
    }
    const reader = new MessageReader(c.schemaName, parseIDL(c.schema));
    bySubscription.set(client.subscribe(c.id), { topic: c.topic, reader });
  }
});
client.on("message", ({ subscriptionId, data }) => {
  const sub = bySubscription.get(subscriptionId);
  if (!sub) return;
  result.counts[sub.topic] = (result.counts[sub.topic] ?? 0) + 1;
  let m;
  try {
    m = sub.reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  } catch (e) {
    result.failures[sub.topic] = String(e);
    return;
  }
  if (sub.topic === "swap/mission/status") {
    result.status = { mode: m.mode, semantic_coverage: m.semantic_coverage, mission_time: m.mission_time,
                      semantics: m.semantics.map((s) => s.semantic_id) };
  } else if (sub.topic === "/scene/meshes") {
    for (const e of m.entities) result.meshes[e.id] = e.triangles.reduce((n, t) => n + t.points.length, 0);
  } else if (sub.topic === "/scene/paths") {
    for (const e of m.entities) result.paths[e.id] = e.lines.reduce((n, l) => n + l.points.length, 0);
  } else if (sub.topic === "/scene/map") {
    result.map_points = m.data.length / m.point_stride;
  } else if (sub.topic === "/tf") {
    frames.add(`${m.parent_frame_id}->${m.child_frame_id}`);
  }
});
client.on("error", (e) => { console.error(`connection error: ${e}`); process.exit(1); });

setTimeout(() => {
  result.frames = [...frames].sort();
  console.log(JSON.stringify(result));
  client.close();
  process.exit(0);
}, 1000 * Number(seconds ?? 5));
