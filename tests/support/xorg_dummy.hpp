#pragma once
// A private Xorg server with the dummy video driver (Debian's xserver-xorg-video-dummy) for
// a test that needs several monitors: the driver offers outputs DUMMY0..DUMMY15, and xrandr
// (x11-xserver-utils) turns `count` of them on, side by side, each at `mode` -- the paper's
// three 1024x768 projectors on one 3072x768 desktop. Xorg needs root; where it cannot start,
// available() is false with the reason.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "xvfb.hpp"

namespace cave::test {

class XorgDummy {
public:
    XorgDummy(int count, const std::string& mode, const std::filesystem::path& dir) {
        if (::geteuid() != 0) {
            why_ = "Xorg needs root";
            return;
        }
        if (std::system("command -v Xorg >/dev/null 2>&1 && command -v xrandr >/dev/null 2>&1") != 0 ||
            !std::filesystem::exists("/usr/lib/xorg/modules/drivers/dummy_drv.so")) {
            why_ = "Xorg, its dummy driver or xrandr is not installed (tools/packages.txt)";
            return;
        }
        std::filesystem::create_directories(dir);
        const auto config = dir / "xorg.conf";
        const std::size_t x = mode.find('x');
        const int width = std::stoi(mode.substr(0, x)), height = std::stoi(mode.substr(x + 1));
        std::ofstream(config) << "Section \"ServerFlags\"\n  Option \"DontVTSwitch\" \"true\"\n  Option \"AutoAddDevices\" \"false\"\n"
                                 "  Option \"AutoEnableDevices\" \"false\"\nEndSection\n"
                                 "Section \"Device\"\n  Identifier \"card\"\n  Driver \"dummy\"\n  VideoRam 256000\nEndSection\n"
                                 "Section \"Monitor\"\n  Identifier \"mon\"\n  HorizSync 1.0 - 2000.0\n  VertRefresh 1.0 - 200.0\nEndSection\n"
                                 "Section \"Screen\"\n  Identifier \"screen\"\n  Device \"card\"\n  Monitor \"mon\"\n  DefaultDepth 24\n"
                                 "  SubSection \"Display\"\n    Depth 24\n    Virtual "
                              << width * count << " " << height << "\n  EndSubSection\nEndSection\n";
        for (int attempt = 0; attempt < 20 && display_ < 0; ++attempt) {
            const int candidate = 900 + (static_cast<int>(getpid()) * 3 + attempt * 7) % 90;
            if (std::filesystem::exists("/tmp/.X" + std::to_string(candidate) + "-lock")) continue;
            if (start(candidate, config, dir / "xorg.log")) display_ = candidate;
        }
        if (display_ < 0) {
            why_ = "Xorg did not start (see " + (dir / "xorg.log").string() + ")";
            return;
        }
        previous_ = std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "";
        const std::string name = ":" + std::to_string(display_);
        setenv("DISPLAY", name.c_str(), 1);
        // The first output has its mode; the others get it and go to the right of the one before.
        std::string commands = "xrandr --output DUMMY0 --mode " + mode;
        for (int i = 1; i < count; ++i) {
            const std::string out = "DUMMY" + std::to_string(i);
            commands += " && xrandr --addmode " + out + " " + mode + " && xrandr --output " + out + " --mode " + mode + " --right-of DUMMY" +
                        std::to_string(i - 1);
        }
        if (std::system((commands + " >/dev/null 2>&1").c_str()) != 0) {
            why_ = "xrandr could not set up " + std::to_string(count) + " outputs";
            return;
        }
        // Until the server lists them all: a client that asked at once was once told of one.
        const std::string listed = "xrandr --listmonitors 2>/dev/null | grep -q '^Monitors: " + std::to_string(count) + "$'";
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (std::system(listed.c_str()) != 0) {
            if (std::chrono::steady_clock::now() > deadline) {
                why_ = "the X server did not list " + std::to_string(count) + " monitors";
                return;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    }
    ~XorgDummy() {
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            waitpid(pid_, nullptr, 0);
        }
        if (display_ >= 0) {
            if (previous_.empty()) unsetenv("DISPLAY");
            else setenv("DISPLAY", previous_.c_str(), 1);
        }
    }
    XorgDummy(const XorgDummy&) = delete;
    XorgDummy& operator=(const XorgDummy&) = delete;

    bool available() const { return display_ >= 0 && why_.empty(); }
    const std::string& why_not() const { return why_; }
    void kill_server() {
        if (pid_ > 0) kill(pid_, SIGKILL), waitpid(pid_, nullptr, 0);
        pid_ = -1;
    }

private:
    bool start(int display, const std::filesystem::path& config, const std::filesystem::path& log) {
        pid_ = fork();
        if (pid_ == 0) {
            prctl(PR_SET_PDEATHSIG, SIGTERM);
            const std::string name = ":" + std::to_string(display);
            const std::string config_arg = config.string(), log_arg = log.string();
            std::freopen("/dev/null", "w", stdout);
            std::freopen("/dev/null", "w", stderr);
            execlp("Xorg", "Xorg", name.c_str(), "-config", config_arg.c_str(), "-noreset", "-nolisten", "tcp", "-logfile", log_arg.c_str(),
                   static_cast<char*>(nullptr));
            _exit(127);
        }
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (std::chrono::steady_clock::now() < deadline) {
            int status = 0;
            if (waitpid(pid_, &status, WNOHANG) == pid_) break;  // it gave up (the number taken, no permission)
            if (x_server_accepts(display)) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        if (pid_ > 0) kill(pid_, SIGKILL), waitpid(pid_, nullptr, 0);
        pid_ = -1;
        return false;
    }

    int display_ = -1;
    pid_t pid_ = -1;
    std::string previous_, why_;
};

}  // namespace cave::test
