// VESA MPCDI exports, 2d profile (correction_files.hpp), as the tools that write them lay
// them out (Scalable's MPCDI library, nDisplay's and PyMPCDI's readers; docs/display.md):
// - mpcdi.xml: <MPCDI profile="2d" version=...> <display> <buffer> <region id Xresolution
//   Yresolution x y xsize ysize/> ... <files> <fileset region=ID> <geometryWarpFile><path>
//   <alphaMap><path><componentDepth><bitDepth><gammaEmbedded> <betaMap><path>...;
//   attribute names' case differs between tools (Xresolution, xResolution), so it is ignored;
// - the warp: a PFM stretched over the region's output as a texture (texel centres at
//   (i + 0.5) / N), standard row order (the file's first row at the bottom), each pixel the
//   region's content coordinates (u, v), (0, 0) at its bottom-left, v up; a NaN, or all
//   three channels near 0, shows nothing;
// - the alpha map: a grey or RGB PNG, 8 or 16 bits, over the output likewise; the linear
//   weight is (value / max) ^ gammaEmbedded; the beta map (black level) the same, gamma 1.
// Each region's warp is local to it: the screen's drawn image is the region's content.
#include <stb_image.h>
#include <stb_image_write.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>

#include "cave/core/config.hpp"
#include "cave/warp/correction_files.hpp"

namespace cave {

namespace {

namespace fs = std::filesystem;

bool same_name(const char* a, std::string_view b) {
    std::string_view s(a);
    return s.size() == b.size() && std::equal(s.begin(), s.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
           });
}

const char* attribute(const tinyxml2::XMLElement* e, std::string_view name) {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next())
        if (same_name(a->Name(), name)) return a->Value();
    return nullptr;
}

const tinyxml2::XMLElement* child(const tinyxml2::XMLElement* e, std::string_view name) {
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
        if (same_name(c->Name(), name)) return c;
    return nullptr;
}

std::string text_of(const tinyxml2::XMLElement* e) { return e && e->GetText() ? std::string(e->GetText()) : std::string(); }

struct Reader {
    fs::path xml;
    [[noreturn]] void fail(const std::string& field, const std::string& why) const { throw ConfigError(xml.string(), field, why); }

    std::uint32_t resolution(const tinyxml2::XMLElement* e, const char* name, const std::string& field) const {
        const char* v = attribute(e, name);
        if (!v) fail(field, std::string("no ") + name + " attribute");
        try {
            const unsigned long n = std::stoul(v);
            if (n == 0 || n > 32768) fail(field + "/@" + name, std::string("\"") + v + "\": 1 to 32768 pixels");
            return static_cast<std::uint32_t>(n);
        } catch (const std::logic_error&) {
            fail(field + "/@" + name, std::string("\"") + v + "\" is not a number of pixels");
        }
    }

    // A data file's path (relative to the XML's folder), checked to exist.
    fs::path data_file(const tinyxml2::XMLElement* e, const std::string& field) const {
        const std::string p = text_of(child(e, "path"));
        if (p.empty()) fail(field + "/path", "no path");
        const fs::path file = fs::path(p).is_absolute() ? fs::path(p) : xml.parent_path() / p;
        if (!fs::exists(file)) fail(field + "/path", "\"" + p + "\": no such file beside the mpcdi.xml");
        return file;
    }
};

void check_grid(const Reader& r, const std::string& field, const fs::path& file, std::uint32_t w, std::uint32_t h, const MpcdiRegion& region,
                const char* what) {
    if (w < 2 || h < 2 || w > region.width || h > region.height)
        throw ConfigError(file.string(), field,
                          std::string(what) + " of " + std::to_string(w) + "x" + std::to_string(h) + " for region \"" + region.id + "\" of " +
                              std::to_string(region.width) + "x" + std::to_string(region.height) +
                              " pixels: expected from 2x2 up to the region's size (named in " + r.xml.string() + ")");
}

WarpMap read_warp(const Reader& r, const tinyxml2::XMLElement* e, const std::string& field, const MpcdiRegion& region) {
    const fs::path file = r.data_file(e, field);
    const FloatImage pfm = read_pfm(file);
    if (pfm.channels != 3)
        throw ConfigError(file.string(), "header", "a one-channel float map (Pf): an MPCDI warp holds u, v and a third value (PF)");
    check_grid(r, field, file, pfm.width, pfm.height, region, "a warp");
    WarpMap w;
    w.columns = pfm.width;
    w.rows = pfm.height;
    w.texel_centres = true;
    const float nothing = std::numeric_limits<float>::quiet_NaN();
    for (std::size_t i = 0; i < std::size_t{pfm.width} * pfm.height; ++i) {
        const float u = pfm.values[i * 3], v = pfm.values[i * 3 + 1], z = pfm.values[i * 3 + 2];
        const bool none = !std::isfinite(u) || !std::isfinite(v) || (std::abs(u) < 1e-5f && std::abs(v) < 1e-5f && std::abs(z) < 1e-5f);
        w.points.push_back(none ? vec2(nothing) : vec2(u, 1.0f - v));  // v up there, down here
    }
    return w;
}

BlendMask read_map(const Reader& r, const tinyxml2::XMLElement* e, const std::string& field, const MpcdiRegion& region, float gamma) {
    const fs::path file = r.data_file(e, field);
    int w = 0, h = 0, channels = 0;
    stbi_us* pixels = stbi_load_16(file.string().c_str(), &w, &h, &channels, 1);  // 8-bit maps widened to 16
    if (!pixels) throw ConfigError(file.string(), "", std::string("not a PNG the blend can be read from: ") + stbi_failure_reason());
    BlendMask b;
    b.columns = static_cast<std::uint32_t>(w);
    b.rows = static_cast<std::uint32_t>(h);
    b.texel_centres = true;
    b.weights.resize(std::size_t{b.columns} * b.rows);
    for (std::size_t i = 0; i < b.weights.size(); ++i) b.weights[i] = std::pow(static_cast<float>(pixels[i]) / 65535.0f, gamma);
    stbi_image_free(pixels);
    check_grid(r, field, file, b.columns, b.rows, region, "a map");
    return b;
}

}  // namespace

std::map<std::string, MpcdiRegion> load_mpcdi(const fs::path& path) {
    Reader r{fs::is_directory(path) ? path / "mpcdi.xml" : path};
    if (!fs::exists(r.xml)) throw ConfigError(r.xml.string(), "", "no such file (an MPCDI export's mpcdi.xml, or the folder holding it)");
    {
        std::ifstream in(r.xml, std::ios::binary);
        char magic[4] = {};
        in.read(magic, 4);
        if (std::string_view(magic, 4) == std::string_view("PK\x03\x04", 4))
            r.fail("", "a zipped .mpcdi archive: unzip it and give the folder with its mpcdi.xml");
    }
    tinyxml2::XMLDocument doc;
    if (doc.LoadFile(r.xml.string().c_str()) != tinyxml2::XML_SUCCESS)
        r.fail("", std::string("not XML: ") + (doc.ErrorStr() ? doc.ErrorStr() : "unreadable"));
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (!root || !same_name(root->Name(), "MPCDI")) r.fail("/", "the root element is not <MPCDI>");
    const char* profile = attribute(root, "profile");
    if (!profile) r.fail("/MPCDI/@profile", "no profile");
    if (!same_name(profile, "2d"))
        r.fail("/MPCDI/@profile",
               std::string("\"") + profile + "\": only the 2d profile is read (its warps are 2D; 3d, a3 and sl hold 3D positions)");

    std::map<std::string, MpcdiRegion> regions;
    const tinyxml2::XMLElement* display = child(root, "display");
    if (!display) r.fail("/MPCDI/display", "no <display>");
    for (const tinyxml2::XMLElement* buffer = display->FirstChildElement(); buffer; buffer = buffer->NextSiblingElement()) {
        if (!same_name(buffer->Name(), "buffer")) continue;
        for (const tinyxml2::XMLElement* e = buffer->FirstChildElement(); e; e = e->NextSiblingElement()) {
            if (!same_name(e->Name(), "region")) continue;
            MpcdiRegion region;
            const char* id = attribute(e, "id");
            if (!id || !*id) r.fail("/MPCDI/display/buffer/region", "a region without an id");
            region.id = id;
            const std::string field = "/MPCDI/display/buffer/region[@id='" + region.id + "']";
            if (regions.count(region.id)) r.fail(field, "region id \"" + region.id + "\" is used twice");
            region.width = r.resolution(e, "Xresolution", field);
            region.height = r.resolution(e, "Yresolution", field);
            regions[region.id] = region;
        }
    }
    if (regions.empty()) r.fail("/MPCDI/display", "no <buffer><region>");

    const tinyxml2::XMLElement* files = child(root, "files");
    if (!files) r.fail("/MPCDI/files", "no <files>");
    for (const tinyxml2::XMLElement* set = files->FirstChildElement(); set; set = set->NextSiblingElement()) {
        if (!same_name(set->Name(), "fileset")) continue;
        const char* id = attribute(set, "region");
        const std::string field = std::string("/MPCDI/files/fileset[@region='") + (id ? id : "") + "']";
        if (!id || !regions.count(id)) r.fail(field, std::string("a fileset for region \"") + (id ? id : "") + "\", which <display> does not have");
        MpcdiRegion& region = regions[id];
        region.correction.source = r.xml.string() + " region " + region.id;
        const tinyxml2::XMLElement* warp = child(set, "geometryWarpFile");
        if (!warp) r.fail(field + "/geometryWarpFile", "no geometryWarpFile");
        region.correction.warp = read_warp(r, warp, field + "/geometryWarpFile", region);
        if (const tinyxml2::XMLElement* alpha = child(set, "alphaMap")) {
            const std::string g = text_of(child(alpha, "gammaEmbedded"));
            float gamma = 1.0f;
            try {
                gamma = g.empty() ? 1.0f : std::stof(g);
            } catch (const std::logic_error&) {
                r.fail(field + "/alphaMap/gammaEmbedded", "\"" + g + "\" is not a number");
            }
            if (!(gamma > 0.1f && gamma < 10.0f))
                r.fail(field + "/alphaMap/gammaEmbedded", "\"" + g + "\": expected a gamma from 0.1 to 10 (2.2, or 1 for linear)");
            region.correction.blend = read_map(r, alpha, field + "/alphaMap", region, gamma);
        }
        if (const tinyxml2::XMLElement* beta = child(set, "betaMap")) {
            const std::string g = text_of(child(beta, "gammaEmbedded"));
            region.correction.black_level = read_map(r, beta, field + "/betaMap", region, g.empty() ? 1.0f : std::stof(g));
        }
    }
    for (const auto& [id, region] : regions)
        if (!region.correction.warp) r.fail("/MPCDI/files", "region \"" + id + "\" has no <fileset> (its warp)");
    return regions;
}

void write_mpcdi(const fs::path& folder, const std::vector<MpcdiRegion>& regions) {
    fs::create_directories(folder);
    std::string xml =
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<MPCDI profile=\"2d\" geometry=\"1\" color=\"1\" level=\"1\" version=\"2.0\">\n  <display>\n";
    std::uint32_t total = 0, height = 0;
    for (const MpcdiRegion& r : regions) total += r.width, height = std::max(height, r.height);
    xml += "    <buffer id=\"buffer0\" Xresolution=\"" + std::to_string(total) + "\" Yresolution=\"" + std::to_string(height) + "\">\n";
    std::uint32_t x = 0;
    for (const MpcdiRegion& r : regions) {
        xml += "      <region id=\"" + r.id + "\" Xresolution=\"" + std::to_string(r.width) + "\" Yresolution=\"" + std::to_string(r.height) +
               "\" x=\"" + std::to_string(static_cast<double>(x) / total) + "\" y=\"0\" xsize=\"" +
               std::to_string(static_cast<double>(r.width) / total) + "\" ysize=\"" + std::to_string(static_cast<double>(r.height) / height) +
               "\"/>\n";
        x += r.width;
    }
    xml += "    </buffer>\n  </display>\n  <files>\n";
    for (const MpcdiRegion& r : regions) {
        const ScreenCorrection& c = r.correction;
        const WarpMap warp = c.warp ? *c.warp : identity_warp(2, 2);
        // Written as texels at their centres, one per projector pixel (as calibration tools
        // write them): a grid with points on the edges resampled, exactly at the pixels.
        const std::uint32_t columns = r.width, rows = r.height;
        FloatImage pfm{columns, rows, 3, {}};
        for (std::uint32_t j = 0; j < rows; ++j)
            for (std::uint32_t i = 0; i < columns; ++i) {
                const vec2 uv =
                    warp.at((static_cast<float>(i) + 0.5f) / static_cast<float>(columns), (static_cast<float>(j) + 0.5f) / static_cast<float>(rows));
                const bool none = !std::isfinite(uv.x) || !std::isfinite(uv.y);
                pfm.values.insert(pfm.values.end(), {none ? std::numeric_limits<float>::quiet_NaN() : uv.x, none ? 0.0f : 1.0f - uv.y, 0.0f});
            }
        write_pfm(folder / (r.id + ".pfm"), pfm);
        xml += "    <fileset region=\"" + r.id + "\">\n      <geometryWarpFile>\n        <path>" + r.id +
               ".pfm</path>\n        <geometricUnit>unknown</geometricUnit>\n        <interpolation>linear</interpolation>\n"
               "        <originOf3DData>unknown</originOf3DData>\n      </geometryWarpFile>\n";
        if (c.blend) {
            const std::uint32_t bw = r.width, bh = r.height;
            std::vector<std::uint8_t> grey(std::size_t{bw} * bh);
            for (std::uint32_t j = 0; j < bh; ++j)
                for (std::uint32_t i = 0; i < bw; ++i) {
                    const float w =
                        c.blend->at((static_cast<float>(i) + 0.5f) / static_cast<float>(bw), (static_cast<float>(j) + 0.5f) / static_cast<float>(bh));
                    grey[std::size_t{j} * bw + i] = static_cast<std::uint8_t>(std::lround(255.0f * std::pow(std::clamp(w, 0.0f, 1.0f), 1.0f / 2.2f)));
                }
            const fs::path png = folder / (r.id + "_alpha.png");
            if (!stbi_write_png(png.string().c_str(), static_cast<int>(bw), static_cast<int>(bh), 1, grey.data(), static_cast<int>(bw)))
                throw ConfigError(png.string(), "", "cannot write the alpha map");
            xml += "      <alphaMap>\n        <path>" + r.id +
                   "_alpha.png</path>\n        <componentDepth>1</componentDepth>\n        <bitDepth>8</bitDepth>\n"
                   "        <gammaEmbedded>2.2</gammaEmbedded>\n      </alphaMap>\n";
        }
        xml += "    </fileset>\n";
    }
    xml += "  </files>\n</MPCDI>\n";
    std::ofstream out(folder / "mpcdi.xml");
    out << xml;
    if (!out) throw ConfigError((folder / "mpcdi.xml").string(), "", "cannot write");
}

}  // namespace cave
