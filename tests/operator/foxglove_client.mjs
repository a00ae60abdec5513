// A Foxglove WebSocket client that is not this project's: the reference
// client of @foxglove/ws-protocol (npm), over the ws package. It connects,
// subscribes to every advertised channel, and prints one JSON line:
//   {"channels": {topic: {"schemaName", "encoding", "messages", "first": payload}}, "serverInfo": {...}}
//
//   node foxglove_client.mjs ws://127.0.0.1:8470/ SECONDS
import protocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = protocol;

const [url, seconds] = [process.argv[2], Number(process.argv[3] ?? 5)];
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const channels = new Map();
const bySubscription = new Map();
const out = { serverInfo: null, channels: {}, errors: [] };
const decoder = new TextDecoder();

client.on("serverInfo", (info) => { out.serverInfo = info; });
client.on("advertise", (list) => {
  for (const c of list) {
    channels.set(c.id, c);
    out.channels[c.topic] = { schemaName: c.schemaName, encoding: c.encoding, schemaEncoding: c.schemaEncoding,
                              schemaValid: false, messages: 0, first: null };
    try { JSON.parse(c.schema); out.channels[c.topic].schemaValid = true; } catch (e) { out.errors.push(String(e)); }
    bySubscription.set(client.subscribe(c.id), c);
  }
});
client.on("message", ({ subscriptionId, data }) => {
  const c = bySubscription.get(subscriptionId);
  if (!c) { out.errors.push(`message for unknown subscription ${subscriptionId}`); return; }
  const entry = out.channels[c.topic];
  entry.messages += 1;
  if (entry.first === null) {
    try { entry.first = JSON.parse(decoder.decode(data)); } catch (e) { out.errors.push(`${c.topic}: ${e}`); }
  }
});
client.on("error", (e) => out.errors.push(String(e?.message ?? e)));
setTimeout(() => {
  console.log(JSON.stringify(out));
  client.close();
  process.exit(0);
}, seconds * 1000);
