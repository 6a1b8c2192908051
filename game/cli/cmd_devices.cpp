// `cave devices`: every device the build knows (the device catalog), whether its driver is
// compiled in, whether one is there now -- as its own driver finds it, with the reason when
// not -- and its config file. For an installer fitting a site, and for a trainer checking
// the CAVE before a session.
#include <iostream>

#include "cave/core/config.hpp"
#include "cave/options/args.hpp"
#include "cave/options/content_paths.hpp"
#include "cave/session/device_catalog.hpp"
#include "commands.hpp"

namespace cave {

namespace {

constexpr const char* devices_usage = R"(usage: cave devices [options]

Lists every device this build knows: its id, its kind, the driver it is read through
(null: simulated only, for cave record --simulate), its config file, and whether one is
present now -- each live driver tries to open its device as a session would (a hidraw
Wii remote, a GPIO chip, a V4L2 or OpenNI2 camera, a DTrack sender's datagrams within
0.5 s; keyboard, mouse and gamepads need a display) -- with the reason when it is not.

options:
  --content DIR   the content folder with devices/*.json (default: found as for run)
  --json          print {"devices": [{"id", "kind", "driver", "config", "present", "reason"}]}
  -h, --help      this text
)";

}  // namespace

int cmd_devices(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"content"}, {"help", "json"}, 0});
    if (args.flag("help")) {
        std::cout << devices_usage;
        return 0;
    }
    DeviceContext context;
    context.content = find_content_dir(args.value("content"));
    Json list = Json::array();
    std::vector<std::string> about;  // for the text listing: what each one is
    for (const DeviceEntry& e : device_catalog()) {
        about.push_back(e.help ? e.help : e.simulated_help);
        // A numbered family is listed by its first member (gamepad.0).
        std::string id = e.id;
        if (id.ends_with(".N")) id.replace(id.size() - 1, 1, "0");
        const DevicePresence p = probe_device(id, context);
        list.push_back({{"id", id},
                        {"kind", e.kind},
                        {"driver", e.driver ? Json(e.driver) : Json(nullptr)},
                        {"config", e.config ? Json((context.content / e.config).string()) : Json(nullptr)},
                        {"present", p.present},
                        {"reason", p.present ? Json(nullptr) : Json(p.reason)}});
    }
    if (args.flag("json")) {
        std::cout << Json{{"devices", list}}.dump(2) << "\n";
        return 0;
    }
    std::cout << "cave devices: " << list.size() << " devices known (content " << context.content.string() << ")\n";
    for (std::size_t i = 0; i < list.size(); ++i) {
        const Json& d = list[i];
        std::cout << "  " << d["id"].get<std::string>() << ": " << about[i] << "\n      " << d["kind"].get<std::string>() << ", "
                  << (d["driver"].is_null() ? std::string("simulated only") : d["driver"].get<std::string>()) << "; "
                  << (d["present"].get<bool>() ? std::string("present") : "absent: " + d["reason"].get<std::string>()) << "\n";
        if (!d["config"].is_null()) std::cout << "      config " << d["config"].get<std::string>() << "\n";
    }
    return 0;
}

}  // namespace cave
