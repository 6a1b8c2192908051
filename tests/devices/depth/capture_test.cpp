// The live camera backends' pure parts (format choice, lost-frame counting) and what they
// say on a machine without the camera (CI has none: no /dev/video*, no PrimeSense).
#include <gtest/gtest.h>

#include <linux/videodev2.h>

#include "cave/depth/capture.hpp"

using namespace cave;

TEST(DepthCapture, ChoosesTheBestDepthFormatOffered) {
    const std::uint32_t kinect[] = {V4L2_PIX_FMT_SGRBG8, V4L2_PIX_FMT_Y10BPACK};
    EXPECT_EQ(choose_v4l2_depth_format(kinect), DepthPixelFormat::y10b);
    const std::uint32_t realsense[] = {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_Y16, V4L2_PIX_FMT_Z16};
    EXPECT_EQ(choose_v4l2_depth_format(realsense), DepthPixelFormat::z16);
    const std::uint32_t webcam[] = {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG};
    EXPECT_FALSE(choose_v4l2_depth_format(webcam).has_value());
    EXPECT_EQ(fourcc_name(V4L2_PIX_FMT_Y10BPACK), "Y10B");
    EXPECT_EQ(fourcc_name(V4L2_PIX_FMT_Z16), "Z16 ");
}

TEST(DepthCapture, LostFramesFromSequenceNumbers) {
    FrameSequence s;
    EXPECT_EQ(s.observe(10), 0u);  // the first frame: nothing known before it
    EXPECT_EQ(s.observe(11), 0u);
    EXPECT_EQ(s.observe(14), 2u);  // 12 and 13 lost
    EXPECT_EQ(s.observe(3), 0u);  // the driver restarted its count
    EXPECT_EQ(s.observe(4), 0u);
    EXPECT_EQ(s.lost(), 2u);
}

TEST(DepthCapture, AMissingCameraSaysWhatIsMissing) {
    V4l2DepthOptions v;
    v.device = "/dev/video-not-here";
    auto camera = make_v4l2_depth_camera("kinect.0", v);
    EXPECT_EQ(camera->id(), "kinect.0");
    ASSERT_EQ(camera->streams().size(), 1u);
    EXPECT_EQ(camera->streams()[0].kind, SampleKind::depth_frame);
    std::string error;
    EXPECT_FALSE(camera->connect(error));
    EXPECT_NE(error.find("/dev/video-not-here: cannot open"), std::string::npos) << error;
    camera->disconnect();  // harmless when never connected

    OpenNi2Options o;
    o.uri = "/no/such/recording.oni";
    auto oni = make_openni2_depth_camera("xtion.0", o);
    error.clear();
    EXPECT_FALSE(oni->connect(error));
    EXPECT_NE(error.find("OpenNI2 cannot open /no/such/recording.oni"), std::string::npos) << error;
    auto any = make_openni2_depth_camera("xtion.0", {});
    error.clear();
    if (!any->connect(error)) {
        EXPECT_NE(error.find("OpenNI2"), std::string::npos) << error;
    }
}
