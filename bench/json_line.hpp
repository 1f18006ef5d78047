#ifndef OPENRAL_BENCH__JSON_LINE_HPP_
#define OPENRAL_BENCH__JSON_LINE_HPP_

/// @file
/// One result of a C++ benchmark as one JSON object on one line of stderr: the table on stdout
/// is for people, these lines are what bench/run_all.py reads (bench/cpp_bench.py), so no
/// program parses a table. Keys and string values are the program's own (no escaping needed:
/// they hold no quote or backslash).

#include <cmath>
#include <cstdio>
#include <string>

namespace openral::bench
{

class JsonLine
{
public:
  JsonLine & add(const char * key, double value)
  {
    if (!std::isfinite(value)) return raw(key, "null");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", value);
    return raw(key, buf);
  }
  JsonLine & add(const char * key, int value) { return raw(key, std::to_string(value)); }
  JsonLine & add(const char * key, long value) { return raw(key, std::to_string(value)); }
  JsonLine & add(const char * key, unsigned long long value)
  {
    return raw(key, std::to_string(value));
  }
  JsonLine & add(const char * key, bool value) { return raw(key, value ? "true" : "false"); }
  JsonLine & add(const char * key, const char * value)
  {
    return raw(key, "\"" + std::string(value) + "\"");
  }
  JsonLine & add(const char * key, const std::string & value) { return add(key, value.c_str()); }

  /// The object, on a line of its own, to stderr.
  void print() const { std::fprintf(stderr, "{%s}\n", body_.c_str()); }

private:
  JsonLine & raw(const char * key, const std::string & value)
  {
    body_ += (body_.empty() ? "\"" : ", \"") + std::string(key) + "\": " + value;
    return *this;
  }
  std::string body_;
};

}  // namespace openral::bench

#endif  // OPENRAL_BENCH__JSON_LINE_HPP_
