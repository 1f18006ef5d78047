#include "openral_hal/ros_names.hpp"

#include <cctype>

#include "openral_hal/config_error.hpp"

namespace openral::hal
{
namespace
{

bool token_char(char c, bool first)
{
  const auto u = static_cast<unsigned char>(c);
  return c == '_' || std::isalpha(u) || (!first && std::isdigit(u));
}

[[noreturn]] void fail(std::string_view field, std::string_view value, std::string_view why)
{
  throw ConfigError("node config: field '" + std::string(field) + "': " + std::string(why) +
                    ", got '" + std::string(value) + "'");
}

}  // namespace

std::string normalize_namespace(std::string_view ns, std::string_view field)
{
  std::string out = (ns.empty() || ns.front() != '/') ? "/" + std::string(ns) : std::string(ns);
  if (out == "/") {
    return out;
  }
  if (out.size() > kMaxNamespaceLength) fail(field, ns, "expected at most 200 characters");
  if (out.back() == '/') fail(field, ns, "expected no trailing '/'");
  bool token_start = true;
  for (std::size_t i = 1; i < out.size(); ++i) {
    const char c = out[i];
    if (c == '/') {
      if (token_start) fail(field, ns, "expected no empty token ('//')");
      token_start = true;
      continue;
    }
    if (!token_char(c, token_start)) {
      fail(field, ns,
           token_start && std::isdigit(static_cast<unsigned char>(c))
               ? "expected tokens not starting with a digit"
               : "expected only letters, digits, '_' and '/'");
    }
    token_start = false;
  }
  return out;
}

void validate_node_name(std::string_view name, std::string_view field)
{
  if (name.empty()) fail(field, name, "expected a non-empty node name");
  if (name.size() > 255) fail(field, name, "expected at most 255 characters");
  if (name.find("__") != std::string_view::npos)
    fail(field, name, "expected no '__' (reserved by ROS 2)");
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (!token_char(name[i], i == 0)) {
      fail(field, name, "expected [A-Za-z_][A-Za-z0-9_]* (no '/', no leading digit)");
    }
  }
}

std::string dds_topic_name(std::string_view normalized_namespace, std::string_view relative)
{
  std::string out = "rt";
  if (normalized_namespace != "/") out += normalized_namespace;
  out += '/';
  out += relative;
  return out;
}

}  // namespace openral::hal
