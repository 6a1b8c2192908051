#include "cave/tracker/room_frame.hpp"

#include <algorithm>

namespace cave {

RoomFrame read_room_frame(const ConfigNode& root, RoomFrame frame) {
    if (auto up = root.find("up")) {
        const std::string axis = up->as_string();
        if (axis != "z" && axis != "y") up->fail_expected("\"y\" or \"z\" (the tracker room's up axis)");
        frame.z_up = axis == "z";
    }
    frame.offset_m = root.get_or("offset", frame.offset_m);
    return frame;
}

Sample room_pose_sample(vec3 position_m, const mat3& rotation, float confidence, const RoomFrame& frame) {
    // Room -> CAVE: z up (x, y, z) -> (x, z, -y); y up as it is.
    const mat3 room_to_cave = frame.z_up ? mat3(vec3(1, 0, 0), vec3(0, 0, -1), vec3(0, 1, 0)) : mat3(1.0f);
    const vec3 p = room_to_cave * position_m + frame.offset_m;
    const quat q = glm::normalize(glm::quat_cast(room_to_cave * rotation));
    Sample s;
    s.kind = SampleKind::pose;
    s.data.pose = {{p.x, p.y, p.z}, {q.x, q.y, q.z, q.w}, std::clamp(confidence, 0.0f, 1.0f)};
    return s;
}

Sample room_pose_sample(vec3 position_m, quat orientation, float confidence, const RoomFrame& frame) {
    return room_pose_sample(position_m, glm::mat3_cast(glm::normalize(orientation)), confidence, frame);
}

}  // namespace cave
