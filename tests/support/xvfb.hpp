#pragma once
// Starts a private Xvfb X server for a test that needs a display, and stops it after.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

namespace cave::test {

class Xvfb {
public:
    Xvfb() {
        // A display number no other server (or parallel test) holds.
        for (int n = 100 + static_cast<int>(getpid() % 400); n < 1000; ++n) {
            if (std::filesystem::exists("/tmp/.X" + std::to_string(n) + "-lock")) continue;
            display_ = n;
            break;
        }
        const std::string name = ":" + std::to_string(display_);
        pid_ = fork();
        if (pid_ == 0) {
            execlp("Xvfb", "Xvfb", name.c_str(), "-screen", "0", "1024x768x24", "-nolisten", "tcp", static_cast<char*>(nullptr));
            _exit(127);
        }
        const std::string socket = "/tmp/.X11-unix/X" + std::to_string(display_);
        for (int i = 0; i < 100 && !std::filesystem::exists(socket); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (!std::filesystem::exists(socket)) throw std::runtime_error("Xvfb did not start (Debian package xvfb)");
        previous_ = std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "";
        setenv("DISPLAY", name.c_str(), 1);
    }
    ~Xvfb() {
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            waitpid(pid_, nullptr, 0);
        }
        if (previous_.empty()) unsetenv("DISPLAY");
        else setenv("DISPLAY", previous_.c_str(), 1);
    }
    Xvfb(const Xvfb&) = delete;
    Xvfb& operator=(const Xvfb&) = delete;
    std::string display() const { return ":" + std::to_string(display_); }

private:
    int display_ = 99;
    pid_t pid_ = -1;
    std::string previous_;
};

// The X id of a window whose title contains `title`, as xdotool finds it (empty if none
// appears within `wait_ms` of wall-clock time); used to send it keys and mouse motion.
// The default is generous on purpose: under the sanitizers, with CI running the rendering
// tests beside it, a program can take several seconds to reach glfwCreateWindow (CI once
// failed at a 2 s wait that, counting only the sleeps, was about 4 s of wall time).
inline std::string find_x_window(const std::string& title, int wait_ms = 30000) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(wait_ms);
    for (;;) {
        std::string id;
        if (FILE* p = popen(("xdotool search --name '" + title + "' 2>/dev/null | head -1").c_str(), "r")) {
            char buf[64] = {};
            if (std::fgets(buf, sizeof buf, p)) id = std::string(buf, std::strcspn(buf, "\n"));
            pclose(p);
        }
        if (!id.empty() || std::chrono::steady_clock::now() >= deadline) return id;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
}

}  // namespace cave::test
