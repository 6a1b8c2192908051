#pragma once
#include <string>
#include <vector>

namespace cave {

// Each subcommand takes the arguments after its name and returns the exit status:
// 0 success, 1 failure (bad input, named in the message), 2 usage error.
int cmd_run(const std::vector<std::string>& args);
int cmd_cluster(const std::vector<std::string>& args);
int cmd_scene_info(const std::vector<std::string>& args);
int cmd_render(const std::vector<std::string>& args);
int cmd_bench(const std::vector<std::string>& args);
int cmd_bench_record(const std::vector<std::string>& args);
int cmd_bench_pbd(const std::vector<std::string>& args);
int cmd_views(const std::vector<std::string>& args);
int cmd_mirror_plan(const std::vector<std::string>& args);
int cmd_record(const std::vector<std::string>& args);
int cmd_replay_info(const std::vector<std::string>& args);
int cmd_wiimote_decode(const std::vector<std::string>& args);
int cmd_make_sounds(const std::vector<std::string>& args);
int cmd_make_models(const std::vector<std::string>& args);
int cmd_audio_check(const std::vector<std::string>& args);
int cmd_crowd_sim(const std::vector<std::string>& args);
int cmd_bench_crowd(const std::vector<std::string>& args);
int cmd_depth_head(const std::vector<std::string>& args);
int cmd_depth_sim(const std::vector<std::string>& args);
int cmd_calibrate_depth(const std::vector<std::string>& args);
int cmd_calibrate_intrinsics(const std::vector<std::string>& args);
int cmd_bench_depth(const std::vector<std::string>& args);
int cmd_bench_cluster(const std::vector<std::string>& args);
int cmd_bench_cluster_transport(const std::vector<std::string>& args);  // under mpirun
int cmd_usb_plan(const std::vector<std::string>& args);
int cmd_kinect_motor(const std::vector<std::string>& args);

}  // namespace cave
