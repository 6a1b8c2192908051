// Opens an MCAP file with the official reader (@mcap/core) twice -- indexed (summary,
// chunk indexes, message indexes) and streamed with every CRC validated -- and prints
// what it found as JSON: channels with their message counts, metadata, attachments (read
// through their index, CRCs validated), statistics.
// Usage: node check.mjs FILE.mcap     Exit 0 when both readers accept the file.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress } from "fzstd";
import lz4 from "lz4js";
import { open, readFile } from "node:fs/promises";

const file = process.argv[2];
const decompressHandlers = {
  zstd: (buffer, size) => decompress(buffer, new Uint8Array(Number(size))),
  lz4: (buffer, size) => Uint8Array.from(lz4.decompress(buffer, Number(size))),
};

const handle = await open(file, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, size) => {
    const out = new Uint8Array(Number(size));
    await handle.read(out, 0, Number(size), Number(offset));
    return out;
  },
};
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const counts = new Map();
let last = -1n, ordered = true;
for await (const m of indexed.readMessages({ validateCrcs: true })) {
  counts.set(m.channelId, (counts.get(m.channelId) ?? 0) + 1);
  if (m.logTime < last) ordered = false;
  last = m.logTime;
}
const metadata = [];
for await (const m of indexed.readMetadata()) metadata.push({ name: m.name, values: Object.fromEntries(m.metadata) });
const attachments = [];
for await (const a of indexed.readAttachments({ validateCrcs: true }))
  attachments.push({ name: a.name, media_type: a.mediaType, size: a.data.length, text: new TextDecoder().decode(a.data) });
await handle.close();

const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(await readFile(file));
const records = {};
for (let r; (r = stream.nextRecord()); ) records[r.type] = (records[r.type] ?? 0) + 1;

console.log(JSON.stringify({
  profile: indexed.header.profile,
  library: indexed.header.library,
  channels: [...indexed.channelsById.values()].map((c) => ({
    id: c.id, topic: c.topic, message_encoding: c.messageEncoding,
    schema: indexed.schemasById.get(c.schemaId)?.name ?? null, messages: counts.get(c.id) ?? 0,
  })),
  statistics: { messages: Number(indexed.statistics?.messageCount ?? -1), chunks: indexed.statistics?.chunkCount ?? -1 },
  chunk_indexes: indexed.chunkIndexes.length,
  log_time_ordered: ordered,
  metadata,
  attachment_indexes: indexed.attachmentIndexes.length,
  attachments,
  stream_done: stream.done(),
  stream_records: records,
}));
