#include "cutfold/error.hpp"

#include <algorithm>

namespace cutfold {

Error::Error(ErrorKind kind, std::string message, Location where)
    : std::runtime_error(std::move(message)), kind_(kind), where_(std::move(where)) {}

std::string quote_input(std::string_view text, std::size_t max) {
  static const char* hex = "0123456789abcdef";
  std::string out = "'";
  std::size_t i = 0;
  for (; i < text.size() && out.size() < max + 1; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\' && c != '\'') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  out += "'";
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

const char* kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Io: return "io";
    case ErrorKind::Parse: return "parse";
    case ErrorKind::NonFinite: return "non-finite";
    case ErrorKind::BadIndex: return "bad-index";
    case ErrorKind::DegenerateFace: return "degenerate-face";
    case ErrorKind::NotManifold: return "not-manifold";
    case ErrorKind::NonOrientable: return "non-orientable";
    case ErrorKind::HasBoundary: return "has-boundary";
    case ErrorKind::NotConnected: return "not-connected";
    case ErrorKind::Empty: return "empty";
    case ErrorKind::Unsupported: return "unsupported";
    case ErrorKind::NotCertified: return "not-certified";
    case ErrorKind::Internal: return "internal";
  }
  return "internal";
}

int exit_code(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Io: return 3;
    case ErrorKind::Parse: return 4;
    case ErrorKind::NonFinite: return 4;
    case ErrorKind::BadIndex: return 4;
    case ErrorKind::DegenerateFace: return 5;
    case ErrorKind::NotManifold: return 5;
    case ErrorKind::NonOrientable: return 5;
    case ErrorKind::HasBoundary: return 6;
    case ErrorKind::NotConnected: return 6;
    case ErrorKind::Empty: return 5;
    case ErrorKind::Unsupported: return 7;
    case ErrorKind::NotCertified: return 8;
    case ErrorKind::Internal: return 70;
  }
  return 70;
}

}  // namespace cutfold
