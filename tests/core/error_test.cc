// Error messages are valid UTF-8 whatever bytes a corrupt or old file puts in them (ValidUtf8).
#include "gapfill/error.h"

#include "gtest/gtest.h"

namespace gapfill {
namespace {

TEST(ValidUtf8, KeepsValidUtf8AsItIs) {
  const std::string text = "T\xc3\xaate \xe2\x89\xa5 3 mm \xf0\x9f\x98\x80";  // "Tête ≥ 3 mm 😀"
  EXPECT_EQ(ValidUtf8(text), text);
  EXPECT_EQ(ValidUtf8(""), "");
}

TEST(ValidUtf8, ReadsEveryOtherByteAsLatin1) {
  EXPECT_EQ(ValidUtf8("T\xeate"), "T\xc3\xaate");                    // Latin-1 "Tête"
  EXPECT_EQ(ValidUtf8("\xff\xfe"), "\xc3\xbf\xc3\xbe");               // bytes no UTF-8 text starts with
  EXPECT_EQ(ValidUtf8("\xc3"), "\xc3\x83");                          // a sequence cut off by the end
  EXPECT_EQ(ValidUtf8("\xc0\xaf"), "\xc3\x80\xc2\xaf");              // an overlong "/"
  EXPECT_EQ(ValidUtf8("\xed\xa0\x80"), "\xc3\xad\xc2\xa0\xc2\x80");  // a UTF-16 surrogate
  EXPECT_EQ(ValidUtf8("a\xe9\xc3\xa9"), "a\xc3\xa9\xc3\xa9");        // a stray byte beside valid UTF-8
}

TEST(Error, MessageIsValidUtf8WhateverBytesItQuotes) {
  const Error e(ErrorKind::kInvalidInput, "the label 'T\xeate' is bad");
  EXPECT_EQ(std::string(e.what()), "the label 'T\xc3\xaate' is bad");
  EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
}

}  // namespace
}  // namespace gapfill
