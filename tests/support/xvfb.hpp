#pragma once
// Starts a private Xvfb X server for a test that needs a display, and stops it after.
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/un.h>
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

// Whether the X server of display :`display` accepts a connection on its socket now.
inline bool x_server_accepts(int display) {
    const std::string path = "/tmp/.X11-unix/X" + std::to_string(display);
    const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
    const bool accepted = fd >= 0 && connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
    if (fd >= 0) close(fd);
    return accepted;
}

class Xvfb {
public:
    // `screen`: Xvfb's -screen 0 geometry (WIDTHxHEIGHTxDEPTH).
    explicit Xvfb(const std::string& screen = "1024x768x24") {
        // Each test asks for a display number of its own (from its process id, the next ones
        // when taken): servers left to find a free number themselves (-displayfd alone) all
        // probe :0 first, and a loser's probe once broke the winner's socket ("Failed to open
        // display :0"). -displayfd still says when the server accepts connections.
        std::string number;
        for (int attempt = 0; attempt < 40 && number.empty(); ++attempt) {
            const int candidate = 100 + (static_cast<int>(getpid()) * 7 + attempt * 13) % 800;
            if (std::filesystem::exists("/tmp/.X" + std::to_string(candidate) + "-lock")) continue;
            number = start(candidate, screen);
        }
        if (number.empty()) throw std::runtime_error("Xvfb did not start (Debian package xvfb)");
        display_ = std::stoi(number);
        wait_until_accepting();
        const std::string name = ":" + number;
        previous_ = std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "";
        setenv("DISPLAY", name.c_str(), 1);
        // And until a real client completes the X handshake (xdotool, when installed): the
        // socket accepting was not always enough for the first glfwInit.
        const auto ready_by = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        if (std::system("command -v xdotool >/dev/null 2>&1") == 0)
            while (std::system("xdotool getdisplaygeometry >/dev/null 2>&1") != 0 && std::chrono::steady_clock::now() < ready_by)
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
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
    // Ends the server now: every client's connection breaks (Xlib then ends the client's
    // process). A test whose program waits in a window for input that will not come uses it
    // to fail at once rather than hang until ctest's timeout.
    void kill_server() {
        if (pid_ > 0) kill(pid_, SIGKILL), waitpid(pid_, nullptr, 0);
        pid_ = -1;
    }

private:
    // Starts Xvfb on display :`display`; its number once it accepts connections, "" when it
    // could not (the number taken meanwhile).
    std::string start(int display, const std::string& screen) {
        int fds[2];
        if (pipe(fds) != 0) throw std::runtime_error("Xvfb: pipe failed");
        pid_ = fork();
        if (pid_ == 0) {
            // The server ends with the test, even one that aborts: a server left running
            // would hold the test's output open and ctest would wait for its timeout.
            prctl(PR_SET_PDEATHSIG, SIGTERM);
            close(fds[0]);
            const std::string fd = std::to_string(fds[1]);
            const std::string name = ":" + std::to_string(display);
            execlp("Xvfb", "Xvfb", name.c_str(), "-displayfd", fd.c_str(), "-screen", "0", screen.c_str(), "-nolisten", "tcp",
                   static_cast<char*>(nullptr));
            _exit(127);
        }
        close(fds[1]);
        std::string number;
        pollfd p{fds[0], POLLIN, 0};
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        while (std::chrono::steady_clock::now() < deadline) {
            if (poll(&p, 1, 100) <= 0) continue;
            char c;
            const ssize_t n = read(fds[0], &c, 1);
            if (n <= 0 || c == '\n') break;
            number += c;
        }
        close(fds[0]);
        if (number.empty() && pid_ > 0) {
            kill(pid_, SIGTERM);
            waitpid(pid_, nullptr, 0);
            pid_ = -1;
        }
        return number;
    }

    // A client's first connection right after -displayfd answered was once refused
    // ("Failed to open display :0"): the server's socket is tried until it accepts.
    void wait_until_accepting() const {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (std::chrono::steady_clock::now() < deadline && !x_server_accepts(display_)) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }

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
