// SHA-256 against the FIPS 180-4 example vectors (NIST's "SHA-256 examples") and the
// million-'a' message of the NESSIE test set.
#include "cave/core/sha256.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace cave {

TEST(Sha256, TheStandardsExampleMessages) {
    EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, StreamingInAnyPiecesGivesTheSameDigest) {
    const std::string text = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq and some more to cross a block";
    for (std::size_t piece : {1u, 3u, 55u, 56u, 63u, 64u, 65u}) {
        Sha256 h;
        for (std::size_t i = 0; i < text.size(); i += piece) h.update(text.substr(i, piece));
        EXPECT_EQ(h.hex_digest(), sha256_hex(text)) << piece;
    }
}

TEST(Sha256, AFilesDigestAndAMissingFile) {
    const auto file = std::filesystem::path(CAVE_TEST_OUTPUT_DIR) / "sha256-abc.txt";
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << "abc";
    EXPECT_EQ(sha256_file_hex(file), sha256_hex("abc"));
    EXPECT_THROW(sha256_file_hex("/nonexistent/file"), std::runtime_error);
}

}  // namespace cave
