// The debrief's messages between its server, its replay process and its snapshots: what one
// end writes the other reads whole, and a damaged or cut stream is an error, never a
// message made up or an allocation the size of a lying length.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <thread>

#include "cave/debrief/debrief_link.hpp"

namespace cave::debrief {
namespace {

struct SocketPair {
    int fd[2] = {-1, -1};
    SocketPair() { EXPECT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, fd), 0); }
    ~SocketPair() {
        for (int f : fd)
            if (f >= 0) ::close(f);
    }
    void close(int i) {
        ::close(fd[i]);
        fd[i] = -1;
    }
};

TEST(DebriefLink, AMessageArrivesWholeEvenWhenLargerThanTheSocketBuffer) {
    SocketPair s;
    std::string big(5 << 20, '\0');
    for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 31);
    std::thread writer([&] {
        write_message(s.fd[0], MessageKind::frame, big);
        write_message(s.fd[0], MessageKind::state_request, encode_frame_request(990));
    });
    const auto m = read_message(s.fd[1]);
    ASSERT_TRUE(m);
    EXPECT_EQ(m->kind, MessageKind::frame);
    EXPECT_TRUE(m->bytes == big);
    const auto r = read_message(s.fd[1]);
    writer.join();
    ASSERT_TRUE(r);
    EXPECT_EQ(r->kind, MessageKind::state_request);
    EXPECT_EQ(decode_frame_number(*r), 990u);
}

TEST(DebriefLink, TheEndBetweenMessagesIsNoneAndWithinOneIsAnError) {
    SocketPair s;
    write_message(s.fd[0], MessageKind::ready, "{}");
    const std::string cut = encode_message(MessageKind::state, "0123456789").substr(0, 15);
    ASSERT_EQ(::write(s.fd[0], cut.data(), cut.size()), static_cast<ssize_t>(cut.size()));
    s.close(0);
    ASSERT_TRUE(read_message(s.fd[1]));
    EXPECT_THROW(read_message(s.fd[1]), LinkError);
    SocketPair t;
    t.close(0);
    EXPECT_FALSE(read_message(t.fd[1]));
}

TEST(DebriefLink, AnUnknownKindOrALyingLengthIsRefusedBeforeAnyAllocation) {
    SocketPair s;
    std::string m = encode_message(MessageKind::state, "");
    const std::uint64_t huge = std::uint64_t{1} << 62;
    std::memcpy(m.data() + 4, &huge, sizeof huge);
    ASSERT_EQ(::write(s.fd[0], m.data(), m.size()), static_cast<ssize_t>(m.size()));
    EXPECT_THROW(read_message(s.fd[1]), LinkError);
    SocketPair t;
    std::string k = encode_message(MessageKind::state, "x");
    const std::uint32_t kind = 99;
    std::memcpy(k.data(), &kind, sizeof kind);
    ASSERT_EQ(::write(t.fd[0], k.data(), k.size()), static_cast<ssize_t>(k.size()));
    EXPECT_THROW(read_message(t.fd[1]), LinkError);
    // Decoding a relayed answer checks it the same way.
    EXPECT_FALSE(decode_message(k));
    EXPECT_FALSE(decode_message(encode_message(MessageKind::state, "abc").substr(0, 13)));
    EXPECT_FALSE(decode_message("short"));
    EXPECT_TRUE(decode_message(encode_message(MessageKind::state, "abc")));
}

TEST(DebriefLink, AReplayThatDoesNotAnswerInTimeIsAnError) {
    SocketPair s;
    EXPECT_THROW(read_message(s.fd[1], 50), LinkError);
}

TEST(DebriefLink, ARequestWithoutItsFrameNumberIsAnError) {
    EXPECT_THROW(decode_frame_number(Message{MessageKind::frame_request, "abc"}), LinkError);
    EXPECT_EQ(decode_frame_number(Message{MessageKind::frame_request, encode_frame_request(7)}), 7u);
}

TEST(DebriefLink, WritingToAVanishedReaderIsAnErrorNotASignal) {
    SocketPair s;
    s.close(1);
    EXPECT_THROW(write_message(s.fd[0], MessageKind::state, "x"), LinkError);
}

}  // namespace
}  // namespace cave::debrief
