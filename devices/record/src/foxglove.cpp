#include "cave/record/foxglove.hpp"

#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "cave/core/base64.hpp"
#include "cave/hal/depth_frame_pool.hpp"
#include "cave/record/replay.hpp"
#include "cave/record/sample_codec.hpp"

namespace cave {

namespace {

Json number() { return Json{{"type", "number"}}; }
Json integer(bool non_negative = true) {
    Json j{{"type", "integer"}};
    if (non_negative) j["minimum"] = 0;
    return j;
}
Json string() { return Json{{"type", "string"}}; }
Json object(const std::string& title, Json properties) {
    Json required = Json::array();
    for (const auto& [key, value] : properties.items()) required.push_back(key);
    return Json{{"title", title}, {"type", "object"}, {"properties", std::move(properties)}, {"required", std::move(required)}};
}

Json time_schema() {
    return Json{{"type", "object"},
                {"title", "time"},
                {"properties", {{"sec", integer()}, {"nsec", Json{{"type", "integer"}, {"minimum", 0}, {"maximum", 999'999'999}}}}}};
}
Json vector3_schema() { return object("foxglove.Vector3", {{"x", number()}, {"y", number()}, {"z", number()}}); }
Json quaternion_schema() { return object("foxglove.Quaternion", {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}}); }

Json with_schema_draft(Json schema) {
    schema["$schema"] = "http://json-schema.org/draft-07/schema#";
    return schema;
}

// Our own schemas: a stream's message, its elements named.
Json stream_schema(const RecordedStream& s) {
    const std::string title = std::string("cave.") + to_string(s.info.kind);
    Json props{{"timestamp", time_schema()}};
    Json named = Json::object();
    for (const std::string& e : s.info.elements) named[e] = s.info.kind == SampleKind::buttons ? Json{{"type", "boolean"}} : number();
    switch (s.info.kind) {
        case SampleKind::buttons:
            props["mask"] = integer();
            props["pressed"] = Json{{"type", "object"}, {"properties", named}};
            break;
        case SampleKind::axes: props["values"] = Json{{"type", "object"}, {"properties", named}, {"additionalProperties", number()}}; break;
        case SampleKind::vector: props["x"] = number(), props["y"] = number(), props["z"] = number(); break;
        case SampleKind::ir_dots:
            props["dots"] = Json{{"type", "array"},
                                 {"maxItems", Sample::max_ir_dots},
                                 {"items", object("cave.IrDot", {{"x", number()}, {"y", number()}, {"size", number()}})}};
            break;
        case SampleKind::gpio_event: props["line"] = integer(), props["rising"] = Json{{"type", "boolean"}}; break;
        case SampleKind::raw_bytes:
            props["size"] = Json{{"type", "integer"}, {"minimum", 0}, {"maximum", Sample::max_raw_bytes}};
            props["hex"] = Json{{"type", "string"}, {"pattern", "^([0-9a-f]{2})*$"}};
            break;
        default: break;
    }
    Json schema = object(title, std::move(props));
    schema["description"] = "cave " + std::string(to_string(s.info.kind)) + " stream " + s.device + "/" + s.info.name +
                            (s.info.unit.empty() ? "" : " (" + s.info.unit + ")");
    return with_schema_draft(std::move(schema));
}

std::string element_name(const RecordedStream& s, std::size_t i) {
    return i < s.info.elements.size() && !s.info.elements[i].empty() ? s.info.elements[i] : "v" + std::to_string(i);
}

std::string hex(std::span<const std::uint8_t> bytes) {
    static constexpr char digits[] = "0123456789abcdef";
    std::string out;
    for (const std::uint8_t b : bytes) out += digits[b >> 4], out += digits[b & 15];
    return out;
}

// One exported device stream.
struct ExportedStream {
    RecordedStream stream;
    std::uint16_t channel = 0;
    std::unique_ptr<DepthFramePool> pool;  // depth streams: the size of their last frame
};

Json message_of(ExportedStream& e, const McapMessage& m, bool& ok) {
    const RecordedStream& s = e.stream;
    ok = false;
    if (s.info.kind == SampleKind::depth_frame && m.data.size() >= 9) {
        // The pool must hold the frame's size: read it from the payload (after the device-time flag).
        std::uint32_t w = 0, h = 0;
        std::memcpy(&w, m.data.data() + 1, 4);
        std::memcpy(&h, m.data.data() + 5, 4);
        if (w == 0 || h == 0 || static_cast<std::uint64_t>(w) * h * 2 > m.data.size()) return {};
        if (!e.pool || e.pool->frame({0}).width != w || e.pool->frame({0}).height != h) e.pool = std::make_unique<DepthFramePool>(1, w, h);
    }
    DepthFramePool no_depth(1, 1, 1);
    DepthFramePool& pool = e.pool ? *e.pool : no_depth;
    Sample sample;
    std::string error;
    if (!decode_sample(s.info.kind, m.data, sample, pool, error)) return {};
    ok = true;
    Json j{{"timestamp", foxglove_time(m.log_time)}};
    const auto& d = sample.data;
    switch (s.info.kind) {
        case SampleKind::pose:
            j["frame_id"] = foxglove_rig_frame;
            j["pose"] = {{"position", {{"x", d.pose.position[0]}, {"y", d.pose.position[1]}, {"z", d.pose.position[2]}}},
                         {"orientation",
                          {{"x", d.pose.orientation[0]}, {"y", d.pose.orientation[1]}, {"z", d.pose.orientation[2]}, {"w", d.pose.orientation[3]}}}};
            break;
        case SampleKind::depth_frame: {
            const DepthFrame& f = pool.frame(sample.data.depth);
            j["frame_id"] = s.device;
            j["width"] = f.width, j["height"] = f.height;
            j["encoding"] = "16UC1";
            j["step"] = f.width * 2;
            // Little-endian u16: RawImage's 16UC1 (Foxglove's JSON schema has no is_bigendian).
            std::vector<std::uint8_t> bytes(f.depth_mm.size() * 2);
            for (std::size_t i = 0; i < f.depth_mm.size(); ++i)
                bytes[2 * i] = static_cast<std::uint8_t>(f.depth_mm[i] & 0xFF), bytes[2 * i + 1] = static_cast<std::uint8_t>(f.depth_mm[i] >> 8);
            j["data"] = base64(std::span<const std::uint8_t>(bytes));
            pool.release(sample.data.depth);
            break;
        }
        case SampleKind::buttons: {
            j["mask"] = d.buttons;
            Json pressed = Json::object();
            for (std::size_t i = 0; i < s.info.elements.size() && i < 32; ++i) pressed[element_name(s, i)] = ((d.buttons >> i) & 1u) != 0;
            j["pressed"] = std::move(pressed);
            break;
        }
        case SampleKind::axes: {
            Json values = Json::object();
            for (std::size_t i = 0; i < d.axes.count && i < Sample::max_axes; ++i) values[element_name(s, i)] = d.axes.value[i];
            j["values"] = std::move(values);
            break;
        }
        case SampleKind::vector: j["x"] = d.vector.x, j["y"] = d.vector.y, j["z"] = d.vector.z; break;
        case SampleKind::ir_dots: {
            Json dots = Json::array();
            for (std::size_t i = 0; i < d.ir.count && i < Sample::max_ir_dots; ++i)
                dots.push_back({{"x", d.ir.dot[i].x}, {"y", d.ir.dot[i].y}, {"size", d.ir.dot[i].size}});
            j["dots"] = std::move(dots);
            break;
        }
        case SampleKind::gpio_event: j["line"] = d.gpio.line, j["rising"] = d.gpio.rising != 0; break;
        case SampleKind::raw_bytes:
            j["size"] = sample.raw_bytes().size();
            j["hex"] = hex(sample.raw_bytes());
            break;
    }
    return j;
}

}  // namespace

Json foxglove_time(std::uint64_t ns) { return Json{{"sec", ns / 1'000'000'000u}, {"nsec", ns % 1'000'000'000u}}; }
Json foxglove_vector3(vec3 v) { return Json{{"x", v.x}, {"y", v.y}, {"z", v.z}}; }
Json foxglove_quaternion(quat q) { return Json{{"x", q.x}, {"y", q.y}, {"z", q.z}, {"w", q.w}}; }

Json foxglove_frame_transform(std::uint64_t ns, const std::string& parent, const std::string& child, const mat4& child_to_parent) {
    const quat rotation = glm::normalize(glm::quat_cast(mat3(child_to_parent)));
    return Json{{"timestamp", foxglove_time(ns)},
                {"parent_frame_id", parent},
                {"child_frame_id", child},
                {"translation", foxglove_vector3(vec3(child_to_parent[3]))},
                {"rotation", foxglove_quaternion(rotation)}};
}

Json foxglove_log(std::uint64_t ns, FoxgloveLogLevel level, const std::string& name, const std::string& message) {
    return Json{
        {"timestamp", foxglove_time(ns)}, {"level", static_cast<int>(level)}, {"message", message}, {"name", name}, {"file", ""}, {"line", 0}};
}

Json foxglove_schema(std::string_view name) {
    if (name == "foxglove.PoseInFrame") {
        Json pose = object("foxglove.Pose", {{"position", vector3_schema()}, {"orientation", quaternion_schema()}});
        return with_schema_draft(object("foxglove.PoseInFrame", {{"timestamp", time_schema()}, {"frame_id", string()}, {"pose", std::move(pose)}}));
    }
    if (name == "foxglove.RawImage") {
        Json schema = object("foxglove.RawImage", {{"timestamp", time_schema()},
                                                   {"frame_id", string()},
                                                   {"width", integer()},
                                                   {"height", integer()},
                                                   {"encoding", string()},
                                                   {"step", integer()},
                                                   {"data", Json{{"type", "string"}, {"contentEncoding", "base64"}}}});
        return with_schema_draft(std::move(schema));
    }
    if (name == "foxglove.FrameTransforms") {
        Json transform = object("foxglove.FrameTransform", {{"timestamp", time_schema()},
                                                            {"parent_frame_id", string()},
                                                            {"child_frame_id", string()},
                                                            {"translation", vector3_schema()},
                                                            {"rotation", quaternion_schema()}});
        return with_schema_draft(object("foxglove.FrameTransforms", {{"transforms", Json{{"type", "array"}, {"items", std::move(transform)}}}}));
    }
    if (name == "foxglove.Log") {
        Json level{{"title", "foxglove.LogLevel"}, {"type", "integer"}, {"minimum", 0}, {"maximum", 5}};
        return with_schema_draft(object("foxglove.Log", {{"timestamp", time_schema()},
                                                         {"level", std::move(level)},
                                                         {"message", string()},
                                                         {"name", string()},
                                                         {"file", string()},
                                                         {"line", integer()}}));
    }
    throw std::invalid_argument("no Foxglove schema '" + std::string(name) + "' is written here");
}

FoxgloveWriter::FoxgloveWriter(const std::filesystem::path& out, Compression compression)
    : writer_(out, [&] {
          McapWriterOptions o;
          o.profile = "";  // no ROS profile: plain JSON channels
          o.compression = compression;
          o.sync = false;  // a file made from a file: written again if interrupted
          return o;
      }()) {}

std::uint16_t FoxgloveWriter::add_channel(const std::string& topic, const Json& schema, const std::map<std::string, std::string>& metadata) {
    const std::string text = schema.dump();
    auto [it, added] = schema_ids_.try_emplace(text, 0);
    if (added) {
        const std::string title = schema.value("title", topic);
        it->second =
            writer_.add_schema(title, "jsonschema", std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
    }
    return writer_.add_channel(it->second, topic, "json", metadata);
}

void FoxgloveWriter::write(std::uint16_t channel, std::uint64_t log_time, std::uint64_t publish_time, const Json& message) {
    write(FoxgloveMessage{channel, log_time, publish_time, message.dump()});
}

void FoxgloveWriter::write(const FoxgloveMessage& m) {
    writer_.write(m.channel, sequence_[m.channel]++, static_cast<Nanoseconds>(m.log_time), static_cast<Nanoseconds>(m.publish_time),
                  std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(m.json.data()), m.json.size()));
}

FoxgloveExportStats export_device_streams(const McapReader& in, FoxgloveWriter& out, std::span<const FoxgloveMessage> extra, bool copy_records) {
    FoxgloveExportStats stats;
    std::map<std::uint16_t, ExportedStream> streams;  // by input channel
    for (const RecordedStream& s : recorded_streams(in)) {
        ExportedStream e;
        e.stream = s;
        const Json schema = s.info.kind == SampleKind::pose          ? foxglove_schema("foxglove.PoseInFrame")
                            : s.info.kind == SampleKind::depth_frame ? foxglove_schema("foxglove.RawImage")
                                                                     : stream_schema(s);
        // The stream's metadata, under "cave." (a replay must not take these JSON channels
        // for device streams, if they ever sit in one file beside them).
        std::map<std::string, std::string> metadata;
        for (const auto& [key, value] : in.channels().at(s.channel).metadata) metadata["cave." + key] = value;
        e.channel = out.add_channel("/" + s.device + "/" + s.info.name, schema, metadata);
        streams.emplace(s.channel, std::move(e));
        ++stats.channels;
    }
    for (const auto& [name, values] : in.metadata())
        if (copy_records) out.mcap().add_metadata(name, values);
    for (const McapAttachment& a : in.attachments())
        if (copy_records)
            out.mcap().add_attachment(a.name, a.media_type, a.data, static_cast<Nanoseconds>(a.log_time), static_cast<Nanoseconds>(a.create_time));
    std::size_t next_extra = 0;
    in.for_each_message([&](const McapMessage& m) {
        const auto it = streams.find(m.channel_id);
        if (it == streams.end()) return;
        while (next_extra < extra.size() && extra[next_extra].log_time <= m.log_time) out.write(extra[next_extra++]);
        bool ok = false;
        const Json message = message_of(it->second, m, ok);
        if (!ok) {
            ++stats.undecodable;
            return;
        }
        out.write(it->second.channel, m.log_time, m.publish_time, message);
        ++stats.messages;
    });
    for (; next_extra < extra.size(); ++next_extra) out.write(extra[next_extra]);
    return stats;
}

}  // namespace cave
