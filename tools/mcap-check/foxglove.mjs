// Checks a `cave export --foxglove` file as Foxglove would read it: opened with the
// official reader (@mcap/core, indexed, CRCs validated), every channel JSON-encoded with a
// JSON Schema, and every message valid against its channel's schema -- and, on channels
// that name a Foxglove schema (foxglove.PoseInFrame, ...), against Foxglove's own copy of
// it from the npm package @foxglove/schemas. Prints what it found as JSON; the depth
// frames' pixels are given as the SHA-256 of the first RawImage's decoded bytes.
// Usage: node foxglove.mjs FILE.mcap     Exit 0 when every message validates.
import { McapIndexedReader } from "@mcap/core";
import foxglove from "@foxglove/schemas/jsonschema.js";
import Ajv from "ajv";
import { decompress } from "fzstd";
import lz4 from "lz4js";
import { createHash } from "node:crypto";
import { open } from "node:fs/promises";

const file = process.argv[2];
const handle = await open(file, "r");
const reader = await McapIndexedReader.Initialize({
  readable: {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, size) => {
      const out = new Uint8Array(Number(size));
      await handle.read(out, 0, Number(size), Number(offset));
      return out;
    },
  },
  decompressHandlers: {
    zstd: (buffer, size) => decompress(buffer, new Uint8Array(Number(size))),
    lz4: (buffer, size) => Uint8Array.from(lz4.decompress(buffer, Number(size))),
  },
});

const ajv = new Ajv({ strict: false, allErrors: true });
const problems = [];
const channels = new Map();
for (const c of reader.channelsById.values()) {
  const schema = reader.schemasById.get(c.schemaId);
  const entry = { topic: c.topic, schema: schema?.name ?? null, schema_encoding: schema?.encoding ?? null,
                  message_encoding: c.messageEncoding, messages: 0, invalid: 0, foxglove_schema: false };
  let own = null, published = null;
  if (c.messageEncoding !== "json") problems.push(`${c.topic}: message encoding ${c.messageEncoding}, not json`);
  if (!schema || schema.encoding !== "jsonschema") problems.push(`${c.topic}: no JSON Schema`);
  else {
    try { own = ajv.compile(JSON.parse(new TextDecoder().decode(schema.data))); }
    catch (e) { problems.push(`${c.topic}: its schema does not compile: ${e.message}`); }
    if (schema.name.startsWith("foxglove.")) {
      const theirs = foxglove[schema.name.slice("foxglove.".length)];
      if (!theirs) problems.push(`${c.topic}: @foxglove/schemas has no ${schema.name}`);
      else { published = ajv.compile(theirs); entry.foxglove_schema = true; }
    }
  }
  channels.set(c.id, { entry, own, published });
}

let last = -1n, ordered = true, firstImage = null;
const logs = [];
for await (const m of reader.readMessages({ validateCrcs: true })) {
  const c = channels.get(m.channelId);
  c.entry.messages++;
  if (m.logTime < last) ordered = false;
  last = m.logTime;
  let message;
  try { message = JSON.parse(new TextDecoder().decode(m.data)); }
  catch (e) { c.entry.invalid++; problems.push(`${c.entry.topic}: a message is not JSON`); continue; }
  for (const [which, validate] of [["its own schema", c.own], ["@foxglove/schemas", c.published]]) {
    if (validate && !validate(message)) {
      if (c.entry.invalid++ < 3) problems.push(`${c.entry.topic} at ${m.logTime}: not valid against ${which}: ${ajv.errorsText(validate.errors)}`);
    }
  }
  if (c.entry.schema === "foxglove.RawImage" && !firstImage) {
    const bytes = Buffer.from(message.data, "base64");
    firstImage = { topic: c.entry.topic, log_time: Number(m.logTime), width: message.width, height: message.height,
                   encoding: message.encoding, step: message.step, bytes: bytes.length,
                   sha256: createHash("sha256").update(bytes).digest("hex") };
  }
  if (c.entry.schema === "foxglove.Log") logs.push({ name: message.name, level: message.level, message: message.message });
}
const metadata = [];
for await (const m of reader.readMetadata()) metadata.push(m.name);
await handle.close();

console.log(JSON.stringify({
  channels: [...channels.values()].map((c) => c.entry),
  messages: Number(reader.statistics?.messageCount ?? -1),
  log_time_ordered: ordered,
  metadata,
  attachments: reader.attachmentIndexes.length,
  first_raw_image: firstImage,
  logs,
  problems,
}));
process.exit(problems.length === 0 ? 0 : 1);
