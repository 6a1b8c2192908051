#include "cave/debrief/debrief_replay.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <future>

#include "cave/debrief/debrief_link.hpp"

extern char** environ;

namespace cave::debrief {

namespace {

constexpr int worker_fd = 3;  // the replay process's end of the link
constexpr int answer_timeout_ms = 120000;
constexpr std::size_t cached_images = 2, cached_texts = 64;

}  // namespace

DebriefReplay::DebriefReplay(DebriefOptions options) : options_(std::move(options)) {
    int link[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, link) != 0) throw DebriefError(std::string("socketpair: ") + std::strerror(errno));
    // The child's end above the standard streams, so that dup2 onto fd 3 really copies it
    // (dup2 of a descriptor onto itself would keep its close-on-exec flag).
    const int child_end = fcntl(link[1], F_DUPFD_CLOEXEC, 10);
    ::close(link[1]);
    fd_ = link[0];
    const std::vector<std::string> args = replay_worker_command(options_, worker_fd);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, 2, 1);  // the server's stdout says where it listens, nothing else
    posix_spawn_file_actions_adddup2(&actions, child_end, worker_fd);
    posix_spawn_file_actions_addclosefrom_np(&actions, worker_fd + 1);
    // A clean signal state: the server's threads block the signals that stop it.
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    for (const int s : {SIGINT, SIGTERM, SIGPIPE}) sigaddset(&defaults, s);
    posix_spawnattr_setsigmask(&attributes, &none);
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    const int spawned = posix_spawn(&pid_, options_.program.c_str(), &actions, &attributes, argv.data(), environ);
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
    ::close(child_end);
    if (spawned != 0) {
        ::close(fd_);
        throw DebriefError("cannot start the replay (" + options_.program.string() + "): " + std::strerror(spawned));
    }
    std::optional<Message> ready;
    try {
        ready = read_message(fd_);
    } catch (const LinkError& e) {
        ready.reset();
    }
    if (!ready || ready->kind != MessageKind::ready) {
        const std::string why = ready && ready->kind == MessageKind::failed ? ready->bytes : "the replay process ended before it was ready";
        ::close(fd_);
        fd_ = -1;
        int status = 0;
        waitpid(pid_, &status, 0);
        pid_ = -1;
        // Named once: the reader's own errors name the file already.
        const std::string file = options_.recording.string();
        throw DebriefError(why.find(file) != std::string::npos ? why : file + ": " + why);
    }
    info_ = Json::parse(ready->bytes);
}

DebriefReplay::~DebriefReplay() {
    if (fd_ >= 0) ::close(fd_);  // the replay sees the end, closes its snapshots' links and waits for them
    if (pid_ > 0) {
        int status = 0;
        for (int i = 0; i < 200; ++i) {  // 2 s, then it is ended
            if (waitpid(pid_, &status, WNOHANG) == pid_) return;
            usleep(10000);
        }
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
    }
}

std::uint64_t DebriefReplay::frame_at(double t) const {
    const std::uint64_t last = frames() == 0 ? 0 : frames() - 1;
    const double f = std::round(t * info_["fps"].get<double>());
    if (!(f >= 0)) return 0;
    return f >= static_cast<double>(last) ? last : static_cast<std::uint64_t>(f);
}

std::string DebriefReplay::ask(MessageKind kind, std::uint64_t frame) {
    if (fd_ < 0) throw DebriefError("the replay process has ended");
    std::optional<Message> answer;
    try {
        write_message(fd_, kind, encode_frame_request(frame));
        answer = read_message(fd_, answer_timeout_ms);
    } catch (const LinkError& e) {
        ::close(fd_);
        fd_ = -1;
        throw DebriefError(std::string("the replay process is gone: ") + e.what());
    }
    if (!answer) {
        ::close(fd_);
        fd_ = -1;
        throw DebriefError("the replay process has ended");
    }
    if (answer->kind == MessageKind::failed) throw DebriefError(answer->bytes);
    return std::move(answer->bytes);
}

std::string DebriefReplay::state(std::uint64_t frame) {
    std::lock_guard lock(mutex_);
    for (const CachedText& c : texts_)
        if (c.frame == frame && c.key.empty()) return c.text;
    std::string s = ask(MessageKind::state_request, frame);
    texts_.push_back({frame, "", s});
    if (texts_.size() > cached_texts) texts_.pop_front();
    return s;
}

std::shared_ptr<const ImageRgba8> DebriefReplay::image(std::uint64_t frame) {
    std::lock_guard lock(mutex_);
    for (const CachedImage& c : images_)
        if (c.frame == frame) return c.image;
    const std::string bytes = ask(MessageKind::frame_request, frame);
    auto image = std::make_shared<ImageRgba8>();
    if (bytes.size() < 8) throw DebriefError("the replay's frame " + std::to_string(frame) + " has no image");
    std::memcpy(&image->width, bytes.data(), 4);
    std::memcpy(&image->height, bytes.data() + 4, 4);
    if (bytes.size() - 8 != std::size_t{image->width} * image->height * 4)
        throw DebriefError("the replay's frame " + std::to_string(frame) + " is damaged");
    image->pixels.assign(reinterpret_cast<const std::uint8_t*>(bytes.data()) + 8, reinterpret_cast<const std::uint8_t*>(bytes.data()) + bytes.size());
    images_.push_back({frame, image});
    if (images_.size() > cached_images) images_.pop_front();
    return image;
}

std::string DebriefReplay::wall_png(std::uint64_t frame, const std::string& wall) {
    const Json& viewports = info_["viewports"];
    if (!viewports.contains(wall)) throw std::out_of_range("no wall '" + wall + "'");
    {
        std::lock_guard lock(mutex_);
        for (const CachedText& c : texts_)
            if (c.frame == frame && c.key == wall) return c.text;
    }
    // Every wall of the frame at once, on threads of their own: the page asks for each of
    // them next, and encoding is most of what a seek costs once the frame is drawn.
    const std::shared_ptr<const ImageRgba8> whole = image(frame);
    std::vector<std::pair<std::string, std::future<std::string>>> encoding;
    for (const auto& [name, v] : viewports.items()) {
        encoding.emplace_back(name, std::async(std::launch::async, [whole, v = v] {
                                  const ImageRgba8 part = crop_image(*whole, v[0].get<std::uint32_t>(), v[1].get<std::uint32_t>(),
                                                                     v[2].get<std::uint32_t>(), v[3].get<std::uint32_t>());
                                  return part.width == 0 || part.height == 0 ? std::string() : encode_png(part);
                              }));
    }
    std::string wanted;
    std::lock_guard lock(mutex_);
    for (auto& [name, future] : encoding) {
        std::string png = future.get();
        if (name == wall) wanted = png;
        if (png.empty()) continue;
        texts_.push_back({frame, name, std::move(png)});
        if (texts_.size() > cached_texts) texts_.pop_front();
    }
    if (wanted.empty()) throw DebriefError("wall '" + wall + "' lies outside the frame");
    return wanted;
}

}  // namespace cave::debrief
