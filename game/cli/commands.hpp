#pragma once
// The session subcommands the `cave` program itself holds (main.cpp has the whole table).
// Each takes the arguments after its name and returns the exit status: 0 success, 1
// failure (bad input, named in the message), 2 usage error.
#include <string>
#include <vector>

namespace cave {

int cmd_run(const std::vector<std::string>& args);
int cmd_cluster(const std::vector<std::string>& args);
int cmd_scene_info(const std::vector<std::string>& args);
int cmd_render(const std::vector<std::string>& args);
int cmd_views(const std::vector<std::string>& args);
int cmd_record(const std::vector<std::string>& args);
int cmd_replay_info(const std::vector<std::string>& args);
int cmd_mcap(const std::vector<std::string>& args);
int cmd_export(const std::vector<std::string>& args);
int cmd_devices(const std::vector<std::string>& args);
int cmd_display_check(const std::vector<std::string>& args);
int cmd_records(const std::vector<std::string>& args);
int cmd_debrief(const std::vector<std::string>& args);

}  // namespace cave
