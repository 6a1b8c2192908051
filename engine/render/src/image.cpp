#include "cave/render/image.hpp"

#include <algorithm>
#include <cstdlib>

#include <stb_image.h>
#include <stb_image_write.h>

#include "cave/render/vk.hpp"

namespace cave {

void write_png(const std::filesystem::path& path, const ImageRgba8& image) {
    if (image.width == 0 || image.height == 0 || image.pixels.size() < std::size_t{image.width} * image.height * 4) {
        throw RenderError(path.string() + ": cannot write an empty image");
    }
    if (path.has_parent_path()) {
        std::error_code ec;
        std::filesystem::create_directories(path.parent_path(), ec);
    }
    if (!stbi_write_png(path.string().c_str(), static_cast<int>(image.width), static_cast<int>(image.height), 4, image.pixels.data(),
                        static_cast<int>(image.width * 4))) {
        throw RenderError(path.string() + ": cannot write PNG (is the folder writable?)");
    }
}

std::string encode_png(const ImageRgba8& image) {
    if (image.width == 0 || image.height == 0 || image.pixels.size() < std::size_t{image.width} * image.height * 4)
        throw RenderError("cannot encode an empty image as PNG");
    std::string out;
    const auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
    };
    if (!stbi_write_png_to_func(append, &out, static_cast<int>(image.width), static_cast<int>(image.height), 4, image.pixels.data(),
                                static_cast<int>(image.width * 4)))
        throw RenderError("cannot encode an image as PNG");
    return out;
}

ImageRgba8 read_png(const std::filesystem::path& path) {
    int w = 0, h = 0, channels = 0;
    stbi_uc* data = stbi_load(path.string().c_str(), &w, &h, &channels, 4);
    if (!data) throw RenderError(path.string() + ": cannot read image: " + (stbi_failure_reason() ? stbi_failure_reason() : "unknown"));
    ImageRgba8 image;
    image.width = static_cast<std::uint32_t>(w);
    image.height = static_cast<std::uint32_t>(h);
    image.pixels.assign(data, data + std::size_t{image.width} * image.height * 4);
    stbi_image_free(data);
    return image;
}

namespace {
void require_same_size(const ImageRgba8& a, const ImageRgba8& b) {
    if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size()) {
        throw RenderError("stereo composition needs two images of the same size");
    }
}
}  // namespace

ImageRgba8 compose_anaglyph(const ImageRgba8& left, const ImageRgba8& right) {
    require_same_size(left, right);
    ImageRgba8 out = right;
    for (std::size_t p = 0; p < out.pixels.size(); p += 4) out.pixels[p] = left.pixels[p];
    return out;
}

ImageRgba8 compose_column_interleaved(const ImageRgba8& left, const ImageRgba8& right) {
    require_same_size(left, right);
    ImageRgba8 out = right;
    for (std::uint32_t y = 0; y < out.height; ++y)
        for (std::uint32_t x = 0; x < out.width; x += 2) std::copy_n(left.at(x, y), 4, &out.pixels[(std::size_t{y} * out.width + x) * 4]);
    return out;
}

ImageDifference compare_images(const ImageRgba8& a, const ImageRgba8& b, int tolerance) {
    ImageDifference d;
    d.same_size = a.width == b.width && a.height == b.height;
    if (!d.same_size) return d;
    d.visual.width = a.width;
    d.visual.height = a.height;
    d.visual.pixels.assign(a.pixels.size(), 255);
    std::size_t within = 0;
    const std::size_t count = std::size_t{a.width} * a.height;
    for (std::size_t p = 0; p < count; ++p) {
        int worst = 0;
        for (int c = 0; c < 4; ++c) {
            const int diff = std::abs(int{a.pixels[p * 4 + static_cast<std::size_t>(c)]} - int{b.pixels[p * 4 + static_cast<std::size_t>(c)]});
            worst = std::max(worst, diff);
            if (c < 3) d.visual.pixels[p * 4 + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::min(255, diff * 8));
        }
        d.max_channel_difference = std::max(d.max_channel_difference, worst);
        within += worst <= tolerance;
    }
    d.fraction_within = count ? static_cast<double>(within) / static_cast<double>(count) : 1.0;
    return d;
}

ImageRgba8 crop_image(const ImageRgba8& image, std::uint32_t x, std::uint32_t y, std::uint32_t w, std::uint32_t h) {
    ImageRgba8 out;
    out.width = x < image.width ? std::min(w, image.width - x) : 0;
    out.height = y < image.height ? std::min(h, image.height - y) : 0;
    out.pixels.resize(std::size_t{out.width} * out.height * 4);
    for (std::uint32_t row = 0; row < out.height; ++row)
        std::copy_n(image.at(x, y + row), std::size_t{out.width} * 4, &out.pixels[std::size_t{row} * out.width * 4]);
    return out;
}

}  // namespace cave
