// Text at the edges (util/text.h, util/input_file.h): CSV fields as RFC 4180 writes them, line ends
// of every convention.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "util/input_file.h"
#include "util/text.h"

namespace mvrp {
namespace {

// Issue 21 item 6: names with commas, quotes or line breaks are quoted (and read back by any CSV
// reader as one field); plain names are written as they are.
TEST(CsvField, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(CsvField("frame_0001.png"), "frame_0001.png");
  EXPECT_EQ(CsvField("a,b.png"), "\"a,b.png\"");
  EXPECT_EQ(CsvField("say \"hi\".png"), "\"say \"\"hi\"\".png\"");
  EXPECT_EQ(CsvField("two\nlines.png"), "\"two\nlines.png\"");
  EXPECT_EQ(CsvField("cr\r.png"), "\"cr\r.png\"");
  EXPECT_EQ(CsvField(""), "");
}

std::vector<std::pair<int, std::string>> Lines(const std::string& text) {
  std::vector<std::pair<int, std::string>> out;
  ForEachLine(text, [&](int n, std::string_view line) {
    out.emplace_back(n, std::string(line));
    return std::string();
  });
  return out;
}

TEST(ForEachLine, EveryLineEndAndAByteOrderMark) {
  using L = std::vector<std::pair<int, std::string>>;
  const L want = {{1, "a"}, {2, ""}, {3, "b"}};
  EXPECT_EQ(Lines("a\n\nb\n"), want);
  EXPECT_EQ(Lines("a\r\rb\r"), want);
  EXPECT_EQ(Lines("a\r\n\r\nb\r\n"), want);
  EXPECT_EQ(Lines("\xEF\xBB\xBF"
                  "a\n\nb"),
            want);
  EXPECT_EQ(Lines(""), L{});
  EXPECT_EQ(Lines("x"), (L{{1, "x"}}));
  // A walk stops at the first error and returns it.
  int seen = 0;
  EXPECT_EQ(ForEachLine("1\n2\n3\n",
                        [&](int n, std::string_view) {
                          ++seen;
                          return n == 2 ? std::string("stop") : std::string();
                        }),
            "stop");
  EXPECT_EQ(seen, 2);
}

}  // namespace
}  // namespace mvrp
