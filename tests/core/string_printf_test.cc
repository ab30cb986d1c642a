// StringPrintf (core/string_printf.h): snprintf's formatting into a string as long as it needs.
#include "core/string_printf.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace yardstick {
namespace {

TEST(StringPrintfTest, LongStringsAreNotTruncated) {
  const std::string cell(5000, 'x');
  const std::string text = StringPrintf("[%-6s|%s]", "ab", cell.c_str());
  EXPECT_EQ(text.size(), 1 + 6 + 1 + 5000 + 1u);
  EXPECT_EQ(text, "[ab    |" + cell + "]");
  // Wider than a typical fixed buffer, padded.
  EXPECT_EQ(StringPrintf("%-300s|", "a"), "a" + std::string(299, ' ') + "|");
}

TEST(StringPrintfTest, FormatsMatchSnprintf) {
  char expected[256];
  std::snprintf(expected, sizeof(expected), "%-6d %9.1f%% %10.4f [%.4f, %.4f] %zu %s", 42, 87.25, 0.012345678, -1.5,
                2.25e-5, static_cast<size_t>(7), "end");
  EXPECT_EQ(StringPrintf("%-6d %9.1f%% %10.4f [%.4f, %.4f] %zu %s", 42, 87.25, 0.012345678, -1.5, 2.25e-5,
                         static_cast<size_t>(7), "end"),
            expected);
  std::snprintf(expected, sizeof(expected), "%08.3e|%+d|%x", 12345.678, 5, 255);
  EXPECT_EQ(StringPrintf("%08.3e|%+d|%x", 12345.678, 5, 255), expected);
}

TEST(StringPrintfTest, AnEmptyResultIsEmpty) {
  EXPECT_EQ(StringPrintf("%s", ""), "");
  EXPECT_EQ(StringPrintf("plain"), "plain");
}

}  // namespace
}  // namespace yardstick
