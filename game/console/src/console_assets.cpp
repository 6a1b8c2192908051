#include "cave/console/console_assets.hpp"

#include <cstddef>
#include <map>
#include <stdexcept>

namespace cave::console_web {
struct EmbeddedFile {
    const char* name;
    const unsigned char* bytes;
    std::size_t size;
};
const EmbeddedFile* embedded_files(std::size_t& count);  // console_web.cpp, generated
}  // namespace cave::console_web

namespace cave {

namespace {

struct Route {
    const char* path;
    const char* file;
    const char* content_type;
};
constexpr Route routes[] = {
    {"/", "console.html", "text/html; charset=utf-8"},
    {"/records", "records.html", "text/html; charset=utf-8"},
    {"/console.js", "console.js", "text/javascript; charset=utf-8"},
    {"/console.css", "console.css", "text/css; charset=utf-8"},
};

const std::map<std::string, ConsoleAsset>& assets() {
    static const std::map<std::string, ConsoleAsset> all = [] {
        std::size_t count = 0;
        const console_web::EmbeddedFile* files = console_web::embedded_files(count);
        std::map<std::string, ConsoleAsset> out;
        for (const Route& r : routes) {
            const console_web::EmbeddedFile* f = nullptr;
            for (std::size_t i = 0; i < count; ++i)
                if (std::string_view(files[i].name) == r.file) f = &files[i];
            if (!f) throw std::logic_error(std::string("the console's ") + r.file + " was not embedded");
            out[r.path] = {std::string_view(reinterpret_cast<const char*>(f->bytes), f->size), r.content_type};
        }
        return out;
    }();
    return all;
}

}  // namespace

const ConsoleAsset* console_asset(const std::string& path) {
    const auto it = assets().find(path);
    return it == assets().end() ? nullptr : &it->second;
}

const std::vector<std::string>& console_asset_paths() {
    static const std::vector<std::string> all = [] {
        std::vector<std::string> out;
        for (const Route& r : routes) out.push_back(r.path);
        return out;
    }();
    return all;
}

}  // namespace cave
