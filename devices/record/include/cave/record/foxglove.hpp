#pragma once
// A recording as the MCAP ecosystem reads it (what `cave export --foxglove` writes,
// docs/devices.md): JSON messages on channels whose schemas are JSON Schemas -- Foxglove's
// published ones where there is one (foxglove.PoseInFrame, RawImage, FrameTransforms,
// Log), schemas of our own naming each stream's elements elsewhere. Foxglove, and any tool
// that reads MCAP's "json" encoding, shows them without knowing our sample codec. The raw
// recording stays what replay reads; this is a second file.
//
// The Foxglove schemas are written here from the published specification
// (github.com/foxglove/foxglove-sdk, schemas/); the tests validate every exported message
// against the npm package @foxglove/schemas's copies as well, so a difference shows.
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/core/math.hpp"
#include "cave/record/mcap.hpp"
#include "cave/record/mcap_reader.hpp"
#include "cave/record/mcap_writer.hpp"

namespace cave {

// "foxglove.PoseInFrame", "foxglove.RawImage", "foxglove.FrameTransforms" or
// "foxglove.Log"; throws std::invalid_argument for another name.
Json foxglove_schema(std::string_view name);
Json foxglove_time(std::uint64_t ns);  // {"sec", "nsec"}
Json foxglove_vector3(vec3 v);
Json foxglove_quaternion(quat q);  // {"x", "y", "z", "w"}
// A foxglove.FrameTransform: `child` placed in `parent` (its origin and axes in parent's coordinates).
Json foxglove_frame_transform(std::uint64_t ns, const std::string& parent, const std::string& child, const mat4& child_to_parent);

// foxglove.Log levels.
enum class FoxgloveLogLevel : int { unknown = 0, debug = 1, info = 2, warning = 3, error = 4, fatal = 5 };
Json foxglove_log(std::uint64_t ns, FoxgloveLogLevel level, const std::string& name, const std::string& message);

// The frame a recording's poses are in: the display rig's (the CAVE's floor centre, y up).
inline constexpr const char* foxglove_rig_frame = "cave";
inline constexpr const char* foxglove_world_frame = "world";

struct FoxgloveMessage {
    std::uint16_t channel = 0;
    std::uint64_t log_time = 0, publish_time = 0;
    std::string json;
};

// An MCAP file of JSON channels. Deterministic: the same calls give the same bytes.
class FoxgloveWriter {
public:
    FoxgloveWriter(const std::filesystem::path& out, Compression compression);  // throws RecordError
    // A channel whose messages `schema` (a JSON Schema with a "title": the schema's name)
    // describes; a schema already added (the same text) is shared.
    std::uint16_t add_channel(const std::string& topic, const Json& schema, const std::map<std::string, std::string>& metadata = {});
    void write(std::uint16_t channel, std::uint64_t log_time, std::uint64_t publish_time, const Json& message);
    void write(const FoxgloveMessage& m);
    McapWriter& mcap() { return writer_; }
    void close() { writer_.close(); }
    std::uint64_t messages() const { return writer_.stats().messages; }

private:
    McapWriter writer_;
    std::map<std::string, std::uint16_t> schema_ids_;  // schema text -> id
    std::map<std::uint16_t, std::uint32_t> sequence_;  // per channel
};

struct FoxgloveExportStats {
    std::uint64_t channels = 0;  // device streams exported
    std::uint64_t messages = 0;  // of device streams
    std::uint64_t undecodable = 0;  // recorded samples that did not decode (left out, counted)
};

// The device streams of `in` as channels of `out`, "/" + the stream (/head.0/pose), every
// message with its recorded log and publish times and a timestamp of its log time:
//   pose         foxglove.PoseInFrame in the rig's frame ("cave")
//   depth_frame  foxglove.RawImage, 16UC1 little-endian millimetres, in the camera's frame
//                (its device id: place it with a FrameTransform)
//   buttons      {"mask", "pressed": {element: bool}}   axes {"values": {element: number}}
//   vec3         {"x", "y", "z"}   ir_dots {"dots": [{"x", "y", "size"}]}
//   gpio_event   {"line", "rising"}   raw_bytes {"size", "hex"}
// The step log and channels that are not device streams are left out. `extra` (sorted by
// log time, on channels already added) is written in between where its times fall, so the
// file stays in log-time order. The metadata records and attachments are copied, unless
// `copy_records` is false (channels that join the recording itself: it has them).
FoxgloveExportStats export_device_streams(const McapReader& in, FoxgloveWriter& out, std::span<const FoxgloveMessage> extra = {},
                                          bool copy_records = true);

}  // namespace cave
