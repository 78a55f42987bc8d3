// Errors that user data or user options can cause. Internal bugs are assertions, never these.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace gapfill {

enum class ErrorKind {
  kInvalidInput,    // a file that cannot be read: truncated, corrupt, absurd header values, wrong columns
  kInvalidOptions,  // an option outside its documented range, an unknown method or option name
  kUnsupported,     // a valid file that uses a feature gapfill does not handle (named in the message)
};

std::string_view ErrorKindName(ErrorKind kind);  // "invalid input", "invalid options", "unsupported"

// `bytes` as valid UTF-8: well-formed UTF-8 sequences are kept and every other byte becomes the Latin-1 character
// it stands for (the encoding of older Windows exports), so text copied from any file (labels, parameter names,
// descriptions, file names) can be shown, printed or put in JSON. Valid UTF-8 comes back unchanged.
std::string ValidUtf8(std::string_view bytes);

// The message says what went wrong and where, in words a user understands, e.g.
// "parameter section: group 3 parameter POINT:LABELS claims 200 bytes but only 12 remain (at byte 4610)".
// The CLI prefixes it with "gapfill: FILE: "; the page shows it as it is. what() is always valid UTF-8
// (ValidUtf8), whatever bytes of a corrupt file the message quotes.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(ValidUtf8(message)), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace gapfill
