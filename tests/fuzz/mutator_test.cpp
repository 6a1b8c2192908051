// The fuzz targets' structure-aware mutators (json_mutator.hpp, mcap_mutator.hpp), driven
// here by a plain byte mutator instead of libFuzzer's: what they hand the parser must be
// what they promise -- a JSON document still, a recording whose framing and CRCs are right
// again -- or the fuzzer would spend its time on the first check after all.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "json_mutator.hpp"
#include "mcap_mutator.hpp"
#include "cave/record/mcap_reader.hpp"

namespace {

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Flips a byte or two, sometimes grows or shrinks by one: a stand-in for LLVMFuzzerMutate.
struct FlipBytes {
    std::minstd_rand rng{7};
    std::size_t operator()(std::uint8_t* data, std::size_t size, std::size_t max_size) {
        if (size == 0) return 0;
        data[rng() % size] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        if (rng() % 4 == 0 && size < max_size) data[size++] = static_cast<std::uint8_t>(rng());
        else if (rng() % 4 == 0 && size > 1) --size;
        return size;
    }
};

}  // namespace

TEST(FuzzMutators, AMutatedScenarioIsStillJsonAndUsuallyDifferent) {
    const auto original = read_bytes(std::filesystem::path(CAVE_CONTENT_DIR) / "scenarios/residential.json");
    ASSERT_FALSE(original.empty());
    FlipBytes flip;
    int parsed = 0, changed = 0;
    const int runs = 400;
    for (unsigned seed = 1; seed <= static_cast<unsigned>(runs); ++seed) {
        std::vector<std::uint8_t> buf = original;
        buf.resize(original.size() * 4 + 65536);
        const std::size_t n = cave::fuzz::mutate_json(buf.data(), original.size(), buf.size(), seed, flip);
        ASSERT_LE(n, buf.size());
        buf.resize(n);
        if (!nlohmann::json::parse(buf.begin(), buf.end(), nullptr, false).is_discarded()) ++parsed;
        // Compared as documents: a dump re-orders keys and spaces without changing anything.
        if (nlohmann::json::parse(buf.begin(), buf.end(), nullptr, false) != nlohmann::json::parse(original.begin(), original.end())) ++changed;
    }
    // One call in eight is the byte mutator's, which mostly breaks the JSON on purpose.
    EXPECT_GE(parsed, runs * 3 / 4);
    EXPECT_GE(changed, runs * 3 / 4);
}

TEST(FuzzMutators, AMutatorNeverWritesPastTheRoomItIsGiven) {
    const auto original = read_bytes(std::filesystem::path(CAVE_CONTENT_DIR) / "scenarios/kitchen.json");
    FlipBytes flip;
    for (unsigned seed = 1; seed <= 200; ++seed) {
        std::vector<std::uint8_t> buf = original;
        const std::size_t n = cave::fuzz::mutate_json(buf.data(), buf.size(), buf.size(), seed, flip);  // no room to grow
        EXPECT_LE(n, original.size());
    }
}

TEST(FuzzMutators, AMutatedRecordingKeepsItsFramingAndCrcs) {
    // The kept corpus's intact recordings (uncompressed, zstd, lz4).
    const std::filesystem::path corpus = std::filesystem::path(CAVE_CONTENT_DIR).parent_path() / "tests/fuzz/corpus/mcap_reader";
    int intact_inputs = 0;
    for (const char* name : {"plain.mcap", "zstd.mcap", "lz4.mcap"}) {
        const auto original = read_bytes(corpus / name);
        ASSERT_FALSE(original.empty()) << name;
        ASSERT_TRUE(cave::McapReader(original, name).intact()) << name;
        ++intact_inputs;
        FlipBytes flip;
        int framed = 0, runs = 300;
        for (unsigned seed = 1; seed <= static_cast<unsigned>(runs); ++seed) {
            std::vector<std::uint8_t> buf = original;
            buf.resize(original.size() * 2 + 4096);
            const std::size_t n = cave::fuzz::mutate_mcap(buf.data(), original.size(), buf.size(), seed, flip);
            ASSERT_LE(n, buf.size());
            buf.resize(n);
            const cave::McapReader reader(buf, name);
            bool crc_damage = false;
            for (const auto& d : reader.damage()) crc_damage |= d.what.find("CRC") != std::string::npos;
            if (!crc_damage) ++framed;
        }
        // The byte mutator's share (one call in eight) may break a CRC; the rest may not.
        EXPECT_GE(framed, runs * 3 / 4) << name;
    }
    EXPECT_EQ(intact_inputs, 3);
}
