#include "yaml_fields.hpp"

#include <algorithm>
#include <cmath>

#include "openral_hal/config_error.hpp"

namespace openral::hal
{

void YamlSource::fail(const std::string & field, const std::string & expected) const
{
  throw ConfigError(source + ": field '" + field + "': expected " + expected);
}

YAML::Node parse_yaml(const std::string & text, const YamlSource & src)
{
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception & e) {
    throw ConfigError(src.source + ": not valid YAML: " + e.what());
  }
}

YAML::Node load_yaml_file(const std::string & path, const char * what, const YamlSource & src)
{
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile &) {
    throw ConfigError(src.source + ": cannot open " + what);
  } catch (const YAML::Exception & e) {
    throw ConfigError(src.source + ": not valid YAML: " + e.what());
  }
}

void only_keys(const YAML::Node & node, std::initializer_list<const char *> known,
               const std::string & path, const YamlSource & ctx)
{
  if (!node.IsMap()) {
    return;  // the caller's own check names the expected shape
  }
  for (const auto & kv : node) {
    const std::string key =
        kv.first.IsScalar() ? kv.first.as<std::string>() : std::string("<non-scalar key>");
    if (std::find_if(known.begin(), known.end(), [&key](const char * k) { return key == k; }) ==
        known.end()) {
      std::string all;
      for (const char * k : known) all += (all.empty() ? "" : ", ") + std::string(k);
      ctx.fail(path.empty() ? key : path + "." + key, "a known key (" + all + "); unknown key");
    }
  }
}

YAML::Node require(const YAML::Node & parent, const std::string & key, const std::string & path,
                   const YamlSource & ctx)
{
  if (!parent.IsMap()) {
    ctx.fail(path, "a mapping");
  }
  const YAML::Node node = parent[key];
  if (!node) {
    ctx.fail(path.empty() ? key : path + "." + key, "to be present");
  }
  return node;
}

double as_double(const YAML::Node & node, const std::string & field, const YamlSource & ctx)
{
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) {
      ctx.fail(field, "a finite number");
    }
    return v;
  } catch (const YAML::Exception &) {
    ctx.fail(field, "a number");
  }
}

std::string as_string(const YAML::Node & node, const std::string & field, const YamlSource & ctx)
{
  if (!node.IsScalar()) {
    ctx.fail(field, "a string");
  }
  return node.as<std::string>();
}

std::size_t as_size(const YAML::Node & node, const std::string & field, const YamlSource & ctx)
{
  try {
    const long long v = node.as<long long>();
    if (v < 0) {
      ctx.fail(field, "a non-negative integer");
    }
    return static_cast<std::size_t>(v);
  } catch (const YAML::Exception &) {
    ctx.fail(field, "a non-negative integer");
  }
}

bool as_bool(const YAML::Node & node, const std::string & field, const YamlSource & ctx)
{
  try {
    return node.as<bool>();
  } catch (const YAML::Exception &) {
    ctx.fail(field, "true or false");
  }
}

std::vector<double> as_doubles(const YAML::Node & node, const std::string & field,
                               const YamlSource & ctx)
{
  if (!node.IsSequence()) {
    ctx.fail(field, "a list of numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    out.push_back(as_double(node[i], field + "[" + std::to_string(i) + "]", ctx));
  }
  return out;
}

std::vector<std::string> as_strings(const YAML::Node & node, const std::string & field,
                                    const YamlSource & ctx)
{
  if (!node.IsSequence()) {
    ctx.fail(field, "a list of strings");
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    out.push_back(as_string(node[i], field + "[" + std::to_string(i) + "]", ctx));
  }
  return out;
}

}  // namespace openral::hal
