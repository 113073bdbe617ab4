// The HTML report's pieces on inputs with known answers: SHA-256 test vectors (FIPS 180-4
// examples), base64 (RFC 4648 vectors), HTML escaping of markup and of bytes that are not UTF-8,
// round tick steps.
#include <cmath>
#include <fstream>
#include <limits>
#include <gtest/gtest.h>

#include "core/sha256.hpp"
#include "report/html.hpp"
#include "report/svg_chart.hpp"
#include "support/paths.hpp"

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(core::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(core::sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(core::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(core::sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, FileEqualsBytes) {
  const auto dir = testing_support::scratch("sha");
  std::string data;
  for (int i = 0; i < 200000; ++i) data += static_cast<char>(i * 31);
  std::ofstream(dir / "f.bin", std::ios::binary) << data;
  EXPECT_EQ(core::sha256_file_hex(dir / "f.bin"), core::sha256_hex(data));
}

TEST(Html, Base64Vectors) {
  using report::html::base64;
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

TEST(Html, EscapeMakesMarkupText) {
  using report::html::escape;
  EXPECT_EQ(escape("<script>alert('x')</script> & \"y\""),
            "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &quot;y&quot;");
  EXPECT_EQ(escape("caf\xC3\xA9 \xE2\x80\x93"), "caf\xC3\xA9 \xE2\x80\x93");  // UTF-8 kept
  EXPECT_EQ(escape("a\xFF" "b"), "a\xEF\xBF\xBD" "b");                         // a stray byte: U+FFFD
  EXPECT_EQ(escape("\xC3"), "\xEF\xBF\xBD");                                   // a cut sequence
  EXPECT_EQ(escape(std::string("a\0b\x1b", 4)), "ab");                         // control characters dropped
}

TEST(SvgChart, TicksAreRound) {
  const auto a = report::nice_ticks(0, 0.42);
  ASSERT_EQ(a.size(), 6u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], 0.1 * double(i), 1e-15);
  const auto t = report::nice_ticks(15, 27);
  EXPECT_DOUBLE_EQ(t.front(), 15);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 2.5);
  EXPECT_GE(t.back(), 27);
  // what a damaged result could hold: an axis all the same, never a cast of inf or NaN
  for (double bad : {1e308, std::numeric_limits<double>::infinity(), std::nan("")})
    EXPECT_EQ(report::nice_ticks(0, bad), report::nice_ticks(0, 1)) << bad;
}
