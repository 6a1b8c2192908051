#include "cave/session/session_attachments.hpp"

#include <fstream>
#include <iterator>
#include <set>

#include "cave/session/device_catalog.hpp"

namespace cave {

namespace {

// A file's name in the recording: its path under the content folder, else its file name.
std::string attachment_name(const std::filesystem::path& file, const std::filesystem::path& content) {
    std::error_code ec;
    const auto relative = std::filesystem::relative(std::filesystem::absolute(file), std::filesystem::absolute(content), ec);
    if (!ec && !relative.empty() && *relative.begin() != "..") return relative.generic_string();
    return file.filename().string();
}

std::string media_type(const std::filesystem::path& file) {
    const std::string ext = file.extension().string();
    if (ext == ".json") return "application/json";
    if (ext == ".gltf") return "model/gltf+json";
    if (ext == ".glb") return "model/gltf-binary";
    return "application/octet-stream";
}

}  // namespace

void attach_session_files(const std::vector<HubStream>& streams, const std::vector<std::filesystem::path>& files,
                          const std::filesystem::path& content, const AttachSink& attach) {
    std::vector<std::filesystem::path> all = files;
    std::set<std::string> devices;
    for (const HubStream& s : streams) devices.insert(s.device);
    for (const std::string& id : devices)
        if (const DeviceEntry* e = find_device(id); e && e->config) all.push_back(content / e->config);
    std::set<std::string> attached;
    for (const std::filesystem::path& file : all) {
        const std::string name = attachment_name(file, content);
        if (!attached.insert(name).second) continue;
        std::ifstream in(file, std::ios::binary);
        if (!in) continue;
        const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        attach(name, media_type(file), bytes);
    }
}

}  // namespace cave
