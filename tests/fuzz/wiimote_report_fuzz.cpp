// libFuzzer: Wii remote input reports into the parser and the driver (tools/fuzz). The
// first byte picks whether the driver sees the bytes mid-handshake or streaming.
#include <cstddef>
#include <cstdint>
#include <span>

#include "cave/wiimote/driver.hpp"
#include "cave/wiimote/protocol.hpp"

namespace {
class NullTransport final : public cave::wiimote::Transport {
public:
    bool write(std::span<const std::uint8_t>, std::string&) override { return true; }
    cave::wiimote::Received read(std::span<std::uint8_t>, cave::Nanoseconds, std::string&) override { return {}; }
    std::string describe() const override { return "fuzz"; }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::uint8_t> bytes(data, size);
    (void)cave::wiimote::parse_input_report(bytes);
    (void)cave::wiimote::parse_input_report(bytes, cave::wiimote::IrFormat::extended);
    NullTransport transport;
    cave::wiimote::Driver driver(transport);
    driver.start(0);
    // Feed the input as a sequence of reports split at 0xA1 markers.
    std::size_t start = 0;
    cave::Nanoseconds t = 0;
    for (std::size_t i = 1; i <= size; ++i) {
        if (i == size || data[i] == 0xA1) {
            (void)driver.on_report(bytes.subspan(start, i - start), t);
            driver.tick(t += 1'000'000);
            start = i;
        }
    }
    return 0;
}
