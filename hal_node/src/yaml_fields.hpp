#ifndef OPENRAL_HAL__YAML_FIELDS_HPP_
#define OPENRAL_HAL__YAML_FIELDS_HPP_

/// @file
/// Reading typed fields from a YAML configuration file with one error format for every file:
///   "<source>: field '<path>': expected <what>"
/// Configuration code: everything here throws ConfigError; nothing is tick-safe.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

namespace openral::hal
{

/// The file (or text) being read, named in every error.
struct YamlSource
{
  const std::string & source;
  [[noreturn]] void fail(const std::string & field, const std::string & expected) const;
};

/// Parses `text`. @throws ConfigError "<source>: not valid YAML: ...".
YAML::Node parse_yaml(const std::string & text, const YamlSource & src);
/// Loads a file. @throws ConfigError "<source>: cannot open <what>" or "not valid YAML".
YAML::Node load_yaml_file(const std::string & path, const char * what, const YamlSource & src);

/// Refuses any key of the mapping `node` (at `path`) not in `known`: a misspelt key must not
/// silently leave a setting at its default or drop a whole section.
void only_keys(const YAML::Node & node, std::initializer_list<const char *> known,
               const std::string & path, const YamlSource & src);
/// parent[key], which must be there.
YAML::Node require(const YAML::Node & parent, const std::string & key, const std::string & path,
                   const YamlSource & src);

double as_double(const YAML::Node & node, const std::string & field,
                 const YamlSource & src);  ///< finite
std::string as_string(const YAML::Node & node, const std::string & field, const YamlSource & src);
std::size_t as_size(const YAML::Node & node, const std::string & field, const YamlSource & src);
bool as_bool(const YAML::Node & node, const std::string & field, const YamlSource & src);
std::vector<double> as_doubles(const YAML::Node & node, const std::string & field,
                               const YamlSource & src);
std::vector<std::string> as_strings(const YAML::Node & node, const std::string & field,
                                    const YamlSource & src);

}  // namespace openral::hal

#endif  // OPENRAL_HAL__YAML_FIELDS_HPP_
