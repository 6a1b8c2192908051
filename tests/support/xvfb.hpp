#pragma once
// Starts a private Xvfb X server for a test that needs a display, and stops it after.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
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

}  // namespace cave::test
