#pragma once
// The installer's, designer's and researcher's subcommands: calibration, depth tracking,
// planning, content generation, studies. Each takes the arguments after its name and
// returns the exit status: 0 success, 1 failure (bad input, named in the message), 2 usage.
#include <string>
#include <vector>

namespace cave {

int cmd_mirror_plan(const std::vector<std::string>& args);
int cmd_warp_check(const std::vector<std::string>& args);
int cmd_calibrate_projector(const std::vector<std::string>& args);
int cmd_wiimote_decode(const std::vector<std::string>& args);
int cmd_make_sounds(const std::vector<std::string>& args);
int cmd_make_models(const std::vector<std::string>& args);
int cmd_make_textures(const std::vector<std::string>& args);
int cmd_train_prediction(const std::vector<std::string>& args);
int cmd_predict_check(const std::vector<std::string>& args);
int cmd_audio_check(const std::vector<std::string>& args);
int cmd_crowd_sim(const std::vector<std::string>& args);
int cmd_crowd_vv(const std::vector<std::string>& args);
int cmd_fire_sim(const std::vector<std::string>& args);
int cmd_depth_head(const std::vector<std::string>& args);
int cmd_depth_skeleton(const std::vector<std::string>& args);
int cmd_depth_sim(const std::vector<std::string>& args);
int cmd_calibrate_depth(const std::vector<std::string>& args);
int cmd_calibrate_intrinsics(const std::vector<std::string>& args);
int cmd_usb_plan(const std::vector<std::string>& args);
int cmd_kinect_motor(const std::vector<std::string>& args);

}  // namespace cave
