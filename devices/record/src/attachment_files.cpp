#include "cave/record/attachment_files.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>

namespace cave {

std::filesystem::path attachment_path(const std::filesystem::path& dir, const std::string& name) {
    std::filesystem::path relative;
    for (const auto& part : std::filesystem::path(name).relative_path()) {
        const std::string p = part.string();
        if (p.empty() || p == "." || p == "..") continue;
        std::string safe;
        for (const char ch : p) safe += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.') ? ch : '_';
        relative /= safe;
    }
    if (relative.empty()) relative = "attachment";
    return dir / relative;
}

std::vector<std::filesystem::path> extract_attachments(const McapReader& r, const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> written;
    for (const McapAttachment& a : r.attachments()) {
        const std::filesystem::path named = attachment_path(dir, a.name);
        std::filesystem::path file = named;
        // Two attachments of one name (a merge of two sessions' files): the second gets -2, the third -3.
        for (int n = 2; std::find(written.begin(), written.end(), file) != written.end(); ++n)
            file = std::filesystem::path(named).replace_filename(named.stem().string() + "-" + std::to_string(n) + named.extension().string());
        std::error_code ec;
        std::filesystem::create_directories(file.parent_path(), ec);
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(a.data.data()), static_cast<std::streamsize>(a.data.size()));
        if (!out.flush()) throw RecordError(file.string() + ": cannot write the attachment " + a.name);
        written.push_back(file);
    }
    return written;
}

}  // namespace cave
