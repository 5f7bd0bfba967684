// cutfold's error hierarchy. Library code reports every failure by throwing
// one of these; it never exits, aborts or prints. Each error names the
// function or file that found it, what was expected, what was found and where.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cutfold {

// What went wrong, as a closed set: the command maps each kind to one exit
// code (exit_code below, a switch without default).
enum class ErrorKind {
  Io,             // a file could not be opened, read or written
  Parse,          // a file is not valid OFF/OBJ/PLY/STL (file and line)
  NonFinite,      // a coordinate is NaN or infinite (vertex)
  BadIndex,       // a face refers to a vertex that does not exist (face)
  DegenerateFace, // a face repeats a vertex or has fewer than 3 (face)
  NotManifold,    // an edge with more than two faces, or a pinched vertex
  NonOrientable,  // no consistent orientation exists (face where it fails)
  HasBoundary,    // the surface is not closed (a boundary edge)
  NotConnected,   // the surface has several components (a face of the 2nd)
  Empty,          // no faces at all
  Unsupported,    // valid input the library does not handle
  NotCertified,   // a drawing failed its exact certificate
  Internal,       // a broken internal invariant: a bug, please report it
};

// Where in the input the problem is; -1 where it does not apply.
struct Location {
  std::string file;        // path as given, or a description of the source
  std::int64_t line = -1;  // 1-based line (text files) or record number
  std::int64_t face = -1;  // 0-based face index in the input order
  std::int64_t vertex = -1;// 0-based vertex index in the input order
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, std::string message, Location where = {});
  ErrorKind kind() const noexcept { return kind_; }
  const Location& where() const noexcept { return where_; }

 private:
  ErrorKind kind_;
  Location where_;
};

#define CUTFOLD_DECLARE_ERROR(Name, Kind)                                 \
  class Name : public Error {                                             \
   public:                                                                \
    explicit Name(std::string message, Location where = {})               \
        : Error(ErrorKind::Kind, std::move(message), std::move(where)) {} \
  };

CUTFOLD_DECLARE_ERROR(IoError, Io)
CUTFOLD_DECLARE_ERROR(ParseError, Parse)
CUTFOLD_DECLARE_ERROR(NonFinite, NonFinite)
CUTFOLD_DECLARE_ERROR(BadIndex, BadIndex)
CUTFOLD_DECLARE_ERROR(DegenerateFace, DegenerateFace)
CUTFOLD_DECLARE_ERROR(NotManifold, NotManifold)
CUTFOLD_DECLARE_ERROR(NonOrientable, NonOrientable)
CUTFOLD_DECLARE_ERROR(HasBoundary, HasBoundary)
CUTFOLD_DECLARE_ERROR(NotConnected, NotConnected)
CUTFOLD_DECLARE_ERROR(EmptyMesh, Empty)
CUTFOLD_DECLARE_ERROR(Unsupported, Unsupported)
CUTFOLD_DECLARE_ERROR(NotCertified, NotCertified)
CUTFOLD_DECLARE_ERROR(InternalError, Internal)

#undef CUTFOLD_DECLARE_ERROR

// Input text as an error message may show it: in single quotes, bytes
// outside printable ASCII (and backslash and quote) written as \xNN, cut
// after about `max` characters of output with "... (N bytes)" after. Every reader uses it for what it echoes, so
// a message is one short printable line whatever the file holds.
std::string quote_input(std::string_view text, std::size_t max = 80);

// A short stable name for the kind ("parse", "not-manifold", ...), used in
// JSON reports and in the command's messages.
const char* kind_name(ErrorKind kind);

// The command's exit code for each kind (docs/exit-codes.md, checked
// against this function by tests/api/test_errors.cpp).
int exit_code(ErrorKind kind);

}  // namespace cutfold
