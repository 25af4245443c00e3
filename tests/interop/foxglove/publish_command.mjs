// Publishes one mission command to swap_foxglove as a Foxglove client does (@foxglove/ws-protocol:
// advertise a client channel with JSON encoding, then send on it), and prints JSON: the server's
// capabilities and every status it answered with in the next 2 s.
//
//   node publish_command.mjs NODE_MODULES_DIR ws://127.0.0.1:PORT '{"command": "pause", "confirm": "pause"}'
import { createRequire } from "node:module";
import path from "node:path";

const [modules, url, payload] = process.argv.slice(2);
const require = createRequire(path.resolve(modules) + path.sep);
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { WebSocket } = require("ws");

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const result = { capabilities: null, statuses: [] };
client.on("serverInfo", (info) => {
  result.capabilities = info.capabilities;
  const channel = client.advertise({ topic: "/swap/command", encoding: "json", schemaName: "swap.MissionCommandRequest" });
  client.sendMessage(channel, new TextEncoder().encode(payload));
});
client.on("status", (s) => result.statuses.push({ level: s.level, message: s.message }));
client.on("error", (e) => { console.error(`connection error: ${e}`); process.exit(1); });
setTimeout(() => {
  console.log(JSON.stringify(result));
  client.close();
  process.exit(0);
}, 2000);
