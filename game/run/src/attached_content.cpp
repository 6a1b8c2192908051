#include "cave/run/attached_content.hpp"

#include "cave/record/attachment_files.hpp"
#include "cave/record/mcap.hpp"

namespace cave {

namespace {

// Links every entry of `content` that `dir` does not have; into folders both have (a
// folder of attachments), entry by entry.
void link_the_rest(const std::filesystem::path& content, const std::filesystem::path& dir) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(content, ec)) {
        const std::filesystem::path target = dir / entry.path().filename();
        if (!std::filesystem::exists(std::filesystem::symlink_status(target))) {
            std::filesystem::create_symlink(std::filesystem::absolute(entry.path()), target, ec);
            if (ec) throw RecordError(target.string() + ": cannot link " + entry.path().string() + ": " + ec.message());
        } else if (entry.is_directory() && std::filesystem::is_directory(std::filesystem::symlink_status(target))) {
            link_the_rest(entry.path(), target);
        }
    }
}

}  // namespace

std::optional<std::filesystem::path> AttachedContent::find(const std::filesystem::path& recorded) const {
    const std::string path = recorded.lexically_normal().generic_string();
    for (const std::string& name : files) {
        const std::string tail = std::filesystem::path(name).lexically_normal().generic_string();
        if (path.size() >= tail.size() && path.compare(path.size() - tail.size(), tail.size(), tail) == 0 &&
            (path.size() == tail.size() || path[path.size() - tail.size() - 1] == '/'))
            return attachment_path(dir, name);
    }
    return std::nullopt;
}

AttachedContent attached_content(const McapReader& recording, const std::filesystem::path& content, const std::filesystem::path& dir) {
    if (recording.attachments().empty())
        throw RecordError(recording.path().string() + ": --from-attachments: the recording has no attachments (recorded before they were kept)");
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::filesystem::create_directories(dir, ec);
    if (ec) throw RecordError(dir.string() + ": cannot make the folder for the recording's attachments: " + ec.message());
    AttachedContent out;
    out.dir = std::filesystem::absolute(dir);
    extract_attachments(recording, out.dir);
    for (const McapAttachment& a : recording.attachments()) out.files.push_back(a.name);
    link_the_rest(content, out.dir);
    return out;
}

}  // namespace cave
