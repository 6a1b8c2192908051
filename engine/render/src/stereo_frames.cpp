#include "cave/render/stereo_frames.hpp"

namespace cave {

std::vector<std::filesystem::path> StereoFrameWriter::files(const std::filesystem::path& file) const {
    if (output_ != StereoOutput::two_images) return {file};
    const std::string stem = (file.parent_path() / file.stem()).string(), ext = file.extension().string();
    return {stem + "-left" + ext, stem + "-right" + ext};
}

std::vector<std::filesystem::path> StereoFrameWriter::add(const std::filesystem::path& file, std::uint32_t eye, const ImageRgba8& image) {
    switch (output_) {
        case StereoOutput::single: write_png(file, image); return {file};
        case StereoOutput::two_images: {
            std::filesystem::path written = files(file).at(eye == 0 ? 0 : 1);
            write_png(written, image);
            return {written};
        }
        case StereoOutput::anaglyph:
        case StereoOutput::column_interleaved:
            if (eye == 0) {
                left_ = image;
                return {};
            }
            write_png(file, output_ == StereoOutput::anaglyph ? compose_anaglyph(left_, image) : compose_column_interleaved(left_, image));
            return {file};
    }
    return {};
}

}  // namespace cave
