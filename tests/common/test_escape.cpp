// escape_bytes(): untrusted bytes quoted into a log line (docs/reliability.md, "Logs").
#include <catch2/catch.hpp>

#include <random>

#include "support/log_text_checks.hpp"
#include "ugvwatch/common/escape.hpp"

using namespace ugvwatch;
using namespace std::string_literals;

TEST_CASE("escape_bytes: printable ASCII is kept, the backslash doubled", "[common][escape]") {
  CHECK(escape_bytes("MD0000108001001;u1") == "MD0000108001001;u1");
  CHECK(escape_bytes("a 'quoted' ~ word") == "a 'quoted' ~ word");
  CHECK(escape_bytes("C:\\x82") == "C:\\\\x82");  // never mistaken for an escaped byte
  CHECK(escape_bytes("") == "");
}

TEST_CASE("escape_bytes: control bytes become escapes", "[common][escape]") {
  CHECK(escape_bytes("a\nb\rc\td") == "a\\nb\\rc\\td");
  CHECK(escape_bytes("\x1b[31mred"s) == "\\x1b[31mred");
  CHECK(escape_bytes("\0\x01\x1f\x7f"s) == "\\x00\\x01\\x1f\\x7f");
}

TEST_CASE("escape_bytes: invalid UTF-8 becomes \\xNN, well-formed UTF-8 is kept", "[common][escape]") {
  CHECK(escape_bytes("\x82") == "\\x82");                      // a lone continuation byte
  CHECK(escape_bytes("caf\xc3\xa9") == "caf\xc3\xa9");         // é
  CHECK(escape_bytes("\xe2\x82\xac 5") == "\xe2\x82\xac 5");   // €
  CHECK(escape_bytes("\xf0\x9f\x99\x82") == "\xf0\x9f\x99\x82");  // U+1F642
  CHECK(escape_bytes("\xc3") == "\\xc3");                      // cut short at the end
  CHECK(escape_bytes("\xc3(") == "\\xc3(");                    // cut short by ASCII
  CHECK(escape_bytes("\xc0\xaf") == "\\xc0\\xaf");             // overlong '/'
  CHECK(escape_bytes("\xe0\x80\xaf") == "\\xe0\\x80\\xaf");    // overlong, three bytes
  CHECK(escape_bytes("\xed\xa0\x80") == "\\xed\\xa0\\x80");    // a surrogate
  CHECK(escape_bytes("\xf4\x90\x80\x80") == "\\xf4\\x90\\x80\\x80");  // beyond U+10FFFF
  CHECK(escape_bytes("\xff\xfe") == "\\xff\\xfe");
}

TEST_CASE("escape_bytes: characters that steer a terminal or the text direction are escaped", "[common][escape]") {
  CHECK(escape_bytes("\xc2\x9b" "2J") == "\\xc2\\x9b" "2J");          // C1 CSI
  CHECK(escape_bytes("\xe2\x80\xae" "abc") == "\\xe2\\x80\\xae" "abc");  // right-to-left override
  CHECK(escape_bytes("a\xe2\x80\xa8" "b") == "a\\xe2\\x80\\xa8" "b");    // line separator
  CHECK(escape_bytes("\xc2\xa0") == "\xc2\xa0");                      // no-break space is text
}

TEST_CASE("escape_bytes: at most the limit of input bytes is shown, the rest counted", "[common][escape]") {
  const std::string long_reply(100, 'A');
  CHECK(escape_bytes(long_reply) == std::string(64, 'A') + "\u2026(36 more)");
  CHECK(escape_bytes(std::string(64, 'A')) == std::string(64, 'A'));
  CHECK(escape_bytes("abcdef", 3) == "abc\u2026(3 more)");
  // The limit counts input bytes, whatever their escape costs.
  CHECK(escape_bytes("\x01\x02\x03\x04", 2) == "\\x01\\x02\u2026(2 more)");
  // A character is never cut in two: the one that does not fit is counted with the rest.
  CHECK(escape_bytes("ab\xc3\xa9", 3) == "ab\u2026(2 more)");
  CHECK(quote_bytes("xyz", 2) == "'xy\u2026(1 more)'");
}

TEST_CASE("escape_bytes: random garbage always comes out fit for a log line", "[common][escape]") {
  std::mt19937 rng(12);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(0, 200);
  for (int round = 0; round < 20000; ++round) {
    std::string garbage(static_cast<std::size_t>(length(rng)), '\0');
    for (auto& c : garbage) c = static_cast<char>(byte(rng));
    const auto escaped = escape_bytes(garbage);
    INFO("round " << round);
    REQUIRE_FALSE(testing::first_unfit_byte(escaped).has_value());
    REQUIRE(escaped.find('\n') == std::string::npos);  // never breaks the line it is quoted in
    REQUIRE(escaped.find('\t') == std::string::npos);
  }
}

TEST_CASE("log text check: it finds what it must find", "[common][escape]") {
  // The checker used on the processes' stderr, tested on its own so that its verdict is worth something.
  CHECK_FALSE(testing::first_unfit_byte("plain\ttext\n\xc3\xa9\xe2\x80\xa6").has_value());
  CHECK(testing::first_unfit_byte("ab\x82") == 2u);
  CHECK(testing::first_unfit_byte("a\x1b[0m") == 1u);
  CHECK(testing::first_unfit_byte("\xc3") == 0u);
  CHECK(testing::first_unfit_byte("x\xc2\x85") == 1u);
  CHECK(testing::first_unfit_byte("x\r\n") == 1u);
}
