// Our Gray-code decoding (engine/warp) held against an independent one: OpenCV's
// structured_light GrayCodePattern. The virtual rig photographs OpenCV's own patterns and
// ours; OpenCV's getProjPixel reads its photographs, our decode_gray_code ours, and for
// every camera pixel OpenCV decodes, both name the same projector pixel (a stripe's edge may
// go either way: within one pixel).
#include <gtest/gtest.h>

#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/structured_light/graycodepattern.hpp>

#include "cave/tools/projector_rig.hpp"
#include "cave/warp/structured_light.hpp"

namespace cave {
namespace {

ImageRgba8 from_grey(const cv::Mat& m) {
    ImageRgba8 img;
    img.width = static_cast<std::uint32_t>(m.cols);
    img.height = static_cast<std::uint32_t>(m.rows);
    img.pixels.resize(std::size_t{img.width} * img.height * 4, 255);
    for (int y = 0; y < m.rows; ++y)
        for (int x = 0; x < m.cols; ++x) {
            std::uint8_t* p = &img.pixels[(static_cast<std::size_t>(y) * img.width + static_cast<std::size_t>(x)) * 4];
            p[0] = p[1] = p[2] = m.at<std::uint8_t>(y, x);
        }
    return img;
}

cv::Mat to_grey(const ImageRgba8& img) {
    cv::Mat m(static_cast<int>(img.height), static_cast<int>(img.width), CV_8UC1);
    for (std::uint32_t y = 0; y < img.height; ++y)
        for (std::uint32_t x = 0; x < img.width; ++x) m.at<std::uint8_t>(static_cast<int>(y), static_cast<int>(x)) = img.at(x, y)[1];
    return m;
}

}  // namespace

TEST(StructuredLightOpenCv, OurDecodingAgreesWithOpenCvsOnTheRigsPhotographs) {
    const ProjectorRig rig = simulated_rig(1);
    const Pinhole& projector = rig.projectors[0];
    // OpenCV's patterns, photographed.
    cv::structured_light::GrayCodePattern::Params params;
    params.width = static_cast<int>(projector.width);
    params.height = static_cast<int>(projector.height);
    const cv::Ptr<cv::structured_light::GrayCodePattern> opencv = cv::structured_light::GrayCodePattern::create(params);
    std::vector<cv::Mat> patterns;
    ASSERT_TRUE(opencv->generate(patterns));
    std::vector<cv::Mat> theirs;
    for (const cv::Mat& p : patterns) theirs.push_back(to_grey(photograph(rig, std::vector<ImageRgba8>{from_grey(p)})));
    opencv->setWhiteThreshold(5);
    // Ours, photographed.
    const GrayCodeSet set = gray_code_set(projector.width, projector.height);
    EXPECT_EQ(2 * (set.column_bits + set.row_bits), opencv->getNumberOfPatternImages()) << "the same number of bits";
    std::vector<ImageRgba8> ours;
    for (std::size_t i = 0; i < set.count(); ++i) ours.push_back(photograph(rig, std::vector<ImageRgba8>{gray_code_pattern(set, i)}));
    const DecodedMap map = decode_gray_code(set, ours);

    std::size_t compared = 0, same = 0, near = 0;
    for (std::uint32_t y = 0; y < map.height; ++y)
        for (std::uint32_t x = 0; x < map.width; ++x) {
            cv::Point pixel;
            const bool error = opencv->getProjPixel(theirs, static_cast<int>(x), static_cast<int>(y), pixel);
            const std::size_t i = std::size_t{y} * map.width + x;
            if (error || !map.lit(i)) continue;
            ++compared;
            const int dx = std::abs(pixel.x - map.column[i]), dy = std::abs(pixel.y - map.row[i]);
            same += dx == 0 && dy == 0;
            near += dx <= 1 && dy <= 1;
        }
    std::printf("decoded by both: %zu camera pixels; the same projector pixel: %zu, within one: %zu\n", compared, same, near);
    ASSERT_GT(compared, 20000u) << "most of the camera's view decoded by both";
    EXPECT_GT(static_cast<double>(same) / static_cast<double>(compared), 0.95) << same << " of " << compared << " the same pixel";
    EXPECT_GT(static_cast<double>(near) / static_cast<double>(compared), 0.999) << near << " of " << compared << " within one pixel";
}

}  // namespace cave
