#include "seampath/artifacts/sha256.hpp"

#include <algorithm>
#include <span>
#include <string>

#include <gtest/gtest.h>

namespace seampath::artifacts {
namespace {

// FIPS 180-2, appendix B.1 and B.2, and the empty message.
constexpr const char* empty_digest =
    "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855";
constexpr const char* abc_digest =
    "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
constexpr const char* two_block_digest =
    "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1";

TEST(Sha256, MatchesFipsVectors) {
  EXPECT_EQ(sha256_hex(""), empty_digest);
  EXPECT_EQ(sha256_hex("abc"), abc_digest);
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            two_block_digest);
}

TEST(Sha256, MillionAsMatchesFipsVector) {
  // FIPS 180-2 appendix B.3, fed in uneven pieces.
  Sha256 hasher;
  const std::string piece(997, 'a');
  std::size_t left = 1'000'000;
  while (left > 0) {
    const std::size_t n = std::min(left, piece.size());
    hasher.update(std::string_view(piece).substr(0, n));
    left -= n;
  }
  EXPECT_EQ(hasher.finish(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, FinishResetsForTheNextMessage) {
  Sha256 hasher;
  hasher.update("a");
  hasher.update(std::as_bytes(std::span("bc", 2)));
  EXPECT_EQ(hasher.finish(), abc_digest);
  EXPECT_EQ(hasher.finish(), empty_digest);
  hasher.update("abc");
  EXPECT_EQ(hasher.finish(), abc_digest);
}

}  // namespace
}  // namespace seampath::artifacts
