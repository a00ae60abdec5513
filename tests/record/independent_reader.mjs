// A reader of als recordings that is not this project's: Foxglove's MCAP
// library (@mcap/core, with zstd from fzstd) and its OMG IDL parser and CDR
// decoder. It decodes every message with the schema the recording embeds,
// and prints what it found as one JSON object.
//
//   node independent_reader.mjs indexed FILE   # through the summary and chunk indexes
//   node independent_reader.mjs stream FILE    # record by record, CRCs checked; a cut file reads to its end
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { decompress } from "fzstd";

const [mode, path] = process.argv.slice(2);
const bytes = new Uint8Array(await readFile(path));
const decompressHandlers = { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) };

const schemas = new Map();   // id -> {name, encoding, data}
const channels = new Map();  // id -> {topic, schemaId, messageEncoding}
const decoders = new Map();  // channel id -> MessageReader
const out = { mode, channels: {}, metadata: {}, messages: 0, first: {}, last: {}, complete: false };

function decoderOf(channelId) {
  if (!decoders.has(channelId)) {
    const ch = channels.get(channelId);
    const schema = schemas.get(ch.schemaId);
    if (schema.encoding === "jsonschema" && ch.messageEncoding === "json") {
      JSON.parse(new TextDecoder().decode(schema.data));  // the schema itself is JSON
      decoders.set(channelId, { readMessage: (data) => JSON.parse(new TextDecoder().decode(data)) });
    } else if (schema.encoding === "omgidl" && ch.messageEncoding === "cdr") {
      const idl = new TextDecoder().decode(schema.data);
      decoders.set(channelId, new MessageReader(schema.name, parseIDL(idl)));
    } else {
      throw new Error(`channel ${ch.topic}: ${schema.encoding}/${ch.messageEncoding}, expected omgidl/cdr or jsonschema/json`);
    }
  }
  return decoders.get(channelId);
}

function onMessage(m) {
  const ch = channels.get(m.channelId);
  const value = decoderOf(m.channelId).readMessage(m.data);
  const entry = (out.channels[ch.topic] ??= { schema: schemas.get(ch.schemaId).name, count: 0, aircraft: {} });
  entry.count += 1;
  out.messages += 1;
  // Per aircraft: the count and the sum of one field, to compare with ours.
  if (value.aircraft_id !== undefined || value.key !== undefined) {
    const a = (entry.aircraft[value.aircraft_id ?? value.key] ??= { count: 0, sum: 0 });
    a.count += 1;
    a.sum += value.altitude_m ?? value.pitch_cmd_rad ?? value.lateral_m ?? value.bank_cmd_rad ?? value.start_m ??
      (value.commands_received !== undefined ? Number(value.commands_received) : 0);
  }
  out.first[ch.topic] ??= value;
  out.last[ch.topic] = value;
}

const big = (k, v) => (typeof v === "bigint" ? v.toString() : v);

if (mode === "indexed") {
  const readable = {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  for (const [id, s] of reader.schemasById) schemas.set(id, s);
  for (const [id, c] of reader.channelsById) channels.set(id, c);
  for (const mi of reader.metadataIndexes) {
    for await (const md of reader.readMetadata({ name: mi.name })) out.metadata[md.name] = Object.fromEntries(md.metadata);
  }
  for await (const m of reader.readMessages()) onMessage(m);
  out.statistics_messages = reader.statistics ? Number(reader.statistics.messageCount) : null;
  out.chunk_indexes = reader.chunkIndexes.length;
  out.complete = true;
} else {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(bytes);
  for (let r; (r = reader.nextRecord()); ) {
    if (r.type === "Schema") schemas.set(r.id, r);
    else if (r.type === "Channel") channels.set(r.id, r);
    else if (r.type === "Metadata") out.metadata[r.name] = Object.fromEntries(r.metadata);
    else if (r.type === "Message") onMessage(r);
  }
  out.complete = reader.done();
}
console.log(JSON.stringify(out, big));
