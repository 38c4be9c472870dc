#pragma once
// The project's error types. Everything the core throws on bad input is one of
// these; the bindings map each to the Python class of the same role in
// asiswalk.core.errors. Expected outcomes (no stairs, goal unreachable, IK not
// reached) are result fields, never exceptions.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace asiswalk {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A bad argument or option: names the parameter and what is wrong with it.
class ParameterError : public Error {
 public:
  ParameterError(std::string parameter, const std::string& problem)
      : Error(parameter + ": " + problem), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

// A path that does not exist or cannot be read.
class FileError : public Error {
 public:
  FileError(std::string path, const std::string& problem)
      : Error(path + ": " + problem), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// What kind of file a FormatError is about; picks the Python class.
enum class FileKind { Scan, Motion, Model };

// A malformed file: names the file, where (byte offset and/or 1-based line,
// -1 when not known) and the problem.
class FormatError : public Error {
 public:
  FormatError(FileKind kind, std::string path, std::int64_t offset, std::int64_t line,
              const std::string& problem)
      : Error(compose(path, offset, line, problem)),
        kind_(kind), path_(std::move(path)), offset_(offset), line_(line), problem_(problem) {}
  FileKind kind() const { return kind_; }
  const std::string& path() const { return path_; }
  std::int64_t offset() const { return offset_; }
  std::int64_t line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string compose(const std::string& path, std::int64_t offset, std::int64_t line,
                             const std::string& problem);
  FileKind kind_;
  std::string path_;
  std::int64_t offset_, line_;
  std::string problem_;
};

// Thrown when a Progress object asks to stop.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

}  // namespace asiswalk
