#include "cave/desktop/desktop_loop.hpp"

#include <GLFW/glfw3.h>

#include <iostream>

#include "cave/core/log.hpp"
#include "cave/desktop/end_screen.hpp"
#include "cave/desktop/start_menu.hpp"
#include "cave/session/device_catalog.hpp"

namespace cave {

namespace {

// The inputs to offer: the keyboard always, a gamepad and the Wii remote when there.
std::vector<InputChoice> available_inputs(const std::filesystem::path& content) {
    std::vector<InputChoice> inputs{{"keyboard", "Keyboard and mouse"}};
    if (glfwJoystickIsGamepad(GLFW_JOYSTICK_1)) inputs.push_back({"gamepad.0", "Gamepad"});
    DeviceContext context;
    context.content = content;
    if (probe_device("wiimote.0", context).present) inputs.push_back({"wiimote.0", "Wii remote on the extinguisher"});
    return inputs;
}

}  // namespace

int run_desktop_loop(const DesktopLoopOptions& o, const RunDesktopSession& run) {
    MenuWindowOptions window_options;
    window_options.width = o.width;
    window_options.height = o.height;
    window_options.gpu = o.gpu;
    StartMenuSetup setup;
    const auto menu = [&]() -> std::optional<StartChoice> {
        MenuWindow window(window_options);
        if (setup.scenarios.empty()) {
            setup.scenarios = list_scenarios(o.content);
            setup.inputs = available_inputs(o.content);
            setup.settings_dir = user_config_dir();
            setup.base_actions = load_action_map(o.content / "input" / "default.json");
            std::vector<std::string> problems;
            setup.settings = std::make_shared<DesktopSettings>(load_desktop_settings(setup.settings_dir, setup.base_actions, problems));
            for (const std::string& p : problems) std::cerr << "cave run: warning: " << p << std::endl;
        }
        return run_start_menu(window, setup);
    };
    std::optional<StartChoice> choice = o.scenario ? std::optional<StartChoice>(StartChoice{*o.scenario, "keyboard"}) : menu();
    for (int attempt = 1; choice; ++attempt) {
        setup.selected = choice->scenario;
        // As given, but for --scenario (the choice's); from the second session on, its
        // output in OUT/attempt-N and its recording in FILE-N.mcap, so none is overwritten.
        std::vector<std::string> argv;
        bool has_out = false;
        for (std::size_t i = 0; i < o.argv.size(); ++i) {
            const std::string& a = o.argv[i];
            if (a == "--scenario" && i + 1 < o.argv.size()) {
                ++i;
                continue;
            }
            argv.push_back(a);
            if (attempt > 1 && i + 1 < o.argv.size() && (a == "--out" || a == "--record")) {
                const std::filesystem::path value = o.argv[++i];
                has_out = has_out || a == "--out";
                argv.push_back(
                    a == "--out"
                        ? (value / ("attempt-" + std::to_string(attempt))).string()
                        : (value.parent_path() / (value.stem().string() + "-" + std::to_string(attempt) + value.extension().string())).string());
            }
        }
        if (attempt > 1 && !has_out)
            argv.insert(argv.end(), {"--out", (std::filesystem::path("out/run") / ("attempt-" + std::to_string(attempt))).string()});
        argv.insert(argv.end(), {"--scenario", choice->scenario});
        argv.insert(argv.end(), {"--prefer-input", choice->input});
        if (choice->input == "wiimote.0") argv.insert(argv.end(), {"--devices", "wiimote.0"});
        const DesktopSessionEnd end = run(argv);
        if (end.exit_code != 0) return end.exit_code;
        switch (end.how) {
            case DesktopSessionEnd::How::closed:
            case DesktopSessionEnd::How::limit: return 0;
            case DesktopSessionEnd::How::restart: continue;
            case DesktopSessionEnd::How::quit: choice = menu(); continue;
            case DesktopSessionEnd::How::finished: {
                const std::filesystem::path report = end.out_dir / "report.json";
                Json content = Json::object();
                try {
                    content = load_json_file(report).root;
                } catch (const std::exception& e) {
                    log_warn("menu", "{}", e.what());
                }
                MenuWindow window(window_options);
                const EndChoice next = run_end_screen(window, content, end.out_dir / "report.html");
                if (next == EndChoice::quit) return 0;
                if (next == EndChoice::menu) {
                    choice = std::nullopt;  // the menu opens in a window of its own
                }
                break;
            }
        }
        if (!choice) choice = menu();
    }
    return 0;
}

}  // namespace cave
