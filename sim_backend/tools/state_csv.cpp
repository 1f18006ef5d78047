#include "state_csv.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace openral::sim::tools
{
namespace
{

constexpr std::array<const char *, 7> kObjectColumns = {"obj_x",  "obj_y",  "obj_z", "obj_qx",
                                                        "obj_qy", "obj_qz", "obj_qw"};
constexpr const char * kGripperColumn = joints::kNames[joints::kGripperFirst];

bool valid_stem(const std::string & s)
{
  if (s.empty() || s == "." || s == "..") return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
}

/// The header row's columns by name.
class Columns
{
public:
  Columns(const std::string & path, std::vector<std::string> header)
      : path_(path), header_(std::move(header))
  {
    for (std::size_t i = 0; i < header_.size(); ++i) {
      if (!index_.emplace(header_[i], i).second) {
        throw std::invalid_argument(path_ + ": duplicate column '" + header_[i] + "'");
      }
    }
  }
  std::size_t need(const char * name) const
  {
    const auto it = index_.find(name);
    if (it == index_.end()) {
      throw std::invalid_argument(path_ + ": missing column '" + std::string(name) + "'");
    }
    return it->second;
  }
  std::size_t size() const { return header_.size(); }
  const std::string & name(std::size_t column) const { return header_[column]; }

private:
  std::string path_;
  std::vector<std::string> header_;
  std::map<std::string, std::size_t> index_;
};

double number(const std::vector<std::string> & cells, std::size_t column, const Columns & columns,
              const std::string & where)
{
  const std::string & s = cells[column];
  char * end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) {
    throw std::invalid_argument(where + ": column '" + columns.name(column) +
                                "' is not a finite number: '" + s + "'");
  }
  return v;
}

}  // namespace

std::vector<std::string> split_csv_line(const std::string & line)
{
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::vector<StateRow> read_state_csv(const std::string & path)
{
  std::ifstream in(path);
  if (!in) {
    throw std::invalid_argument("cannot open states CSV " + path + ": " + std::strerror(errno));
  }
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument("states CSV " + path + " is empty");
  const Columns columns(path, split_csv_line(line));
  const std::size_t name_col = columns.need("name");
  std::array<std::size_t, kBodyJointCount> body_cols{};
  for (std::size_t j = 0; j < kBodyJointCount; ++j) body_cols[j] = columns.need(joints::kNames[j]);
  const std::size_t gripper_col = columns.need(kGripperColumn);
  std::array<std::size_t, kObjectColumns.size()> object_cols{};
  for (std::size_t j = 0; j < kObjectColumns.size(); ++j) {
    object_cols[j] = columns.need(kObjectColumns[j]);
  }

  std::vector<StateRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    const std::string where = path + ":" + std::to_string(line_no);
    if (cells.size() != columns.size()) {
      throw std::invalid_argument(where + ": " + std::to_string(cells.size()) +
                                  " cells, header has " + std::to_string(columns.size()));
    }
    StateRow r;
    r.name = cells[name_col];
    if (!valid_stem(r.name)) {
      throw std::invalid_argument(where + ": name '" + r.name +
                                  "' is not a plain file stem ([A-Za-z0-9_.-]+)");
    }
    for (std::size_t j = 0; j < r.base_pose.size(); ++j) {
      r.base_pose[j] = number(cells, body_cols[j], columns, where);
    }
    for (std::size_t j = 0; j < r.arm.size(); ++j) {
      r.arm[j] = number(cells, body_cols[r.base_pose.size() + j], columns, where);
    }
    r.gripper = number(cells, gripper_col, columns, where);
    for (std::size_t j = 0; j < object_cols.size(); ++j) {
      r.object[j] = number(cells, object_cols[j], columns, where);
    }
    rows.push_back(std::move(r));
  }
  if (rows.empty()) throw std::invalid_argument("states CSV " + path + " has a header but no rows");
  return rows;
}

}  // namespace openral::sim::tools
