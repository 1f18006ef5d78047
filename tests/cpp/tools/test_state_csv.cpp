// panda_mobile_render's CSV of states (sim_backend/tools/state_csv.cpp): columns by name, rows
// into the wire's base pose, arm, gripper and object pose, and the errors that name the place.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "state_csv.hpp"

namespace openral::sim::tools
{
namespace
{

const std::string kHeader =
    "name,base_x,base_y,base_yaw,panda_joint1,panda_joint2,panda_joint3,panda_joint4,"
    "panda_joint5,panda_joint6,panda_joint7,panda_gripper,obj_x,obj_y,obj_z,obj_qx,obj_qy,"
    "obj_qz,obj_qw";

/// A CSV file with `text` that is removed at the end of the test.
class CsvFile
{
public:
  explicit CsvFile(const std::string & text)
      : path_(::testing::TempDir() + "states_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".csv")
  {
    std::ofstream(path_) << text;
  }
  ~CsvFile() { std::remove(path_.c_str()); }
  CsvFile(const CsvFile &) = delete;
  CsvFile & operator=(const CsvFile &) = delete;
  const std::string & path() const { return path_; }

private:
  std::string path_;
};

/// The message read_state_csv() refuses `text` with.
std::string refusal_of(const std::string & text)
{
  const CsvFile f(text);
  try {
    (void)read_state_csv(f.path());
  } catch (const std::invalid_argument & e) {
    return e.what();
  }
  return "";
}

TEST(StateCsv, a_row_fills_the_base_pose_arm_gripper_and_object_pose_by_column_name)
{
  // Columns in another order and an extra one: found by name, the extra ignored.
  const CsvFile f(
      "extra,obj_qw,obj_qz,obj_qy,obj_qx,obj_z,obj_y,obj_x,panda_gripper,panda_joint7,"
      "panda_joint6,panda_joint5,panda_joint4,panda_joint3,panda_joint2,panda_joint1,base_yaw,"
      "base_y,base_x,name\n"
      "9, 1, 0, 0, 0, 0.8, 0.1, 0.7, 0.04, 7, 6, 5, 4, 3, 2, 1, 0.3, 0.2, 0.1, home\n");
  const std::vector<StateRow> rows = read_state_csv(f.path());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].name, "home");
  EXPECT_EQ(rows[0].base_pose, (std::array<double, 3>{0.1, 0.2, 0.3}));
  EXPECT_EQ(rows[0].arm, (std::array<double, 7>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(rows[0].gripper, 0.04);
  EXPECT_EQ(rows[0].object, (std::array<double, 7>{0.7, 0.1, 0.8, 0, 0, 0, 1}));
}

TEST(StateCsv, blank_lines_are_skipped)
{
  const CsvFile f(kHeader + "\n\nhome,0,0,0,0,0,0,-2,0,2,0.7,0.04,0.7,0,0.8,0,0,0,1\n  \n");
  EXPECT_EQ(read_state_csv(f.path()).size(), 1u);
}

TEST(StateCsv, bad_input_is_refused_naming_the_file_line_and_column)
{
  const std::string row = "home,0,0,0,0,0,0,-2,0,2,0.7,0.04,0.7,0,0.8,0,0,0,1";
  EXPECT_NE(refusal_of("name,base_x\nhome,0\n").find("missing column 'base_y'"), std::string::npos);
  EXPECT_NE(refusal_of(kHeader + ",name\n").find("duplicate column 'name'"), std::string::npos);
  EXPECT_NE(refusal_of(kHeader + "\n" + "home,nan" + row.substr(6) + "\n")
                .find(":2: column 'base_x' is not a finite number: 'nan'"),
            std::string::npos);
  EXPECT_NE(refusal_of(kHeader + "\n../up" + row.substr(4) + "\n").find("not a plain file stem"),
            std::string::npos);
  EXPECT_NE(refusal_of(kHeader + "\nhome,0\n").find("2 cells, header has 19"), std::string::npos);
  EXPECT_NE(refusal_of(kHeader + "\n").find("has a header but no rows"), std::string::npos);
  EXPECT_NE(refusal_of("").find("is empty"), std::string::npos);
}

TEST(StateCsv, cells_are_split_at_commas_and_trimmed)
{
  EXPECT_EQ(split_csv_line(" a ,b,\tc\r"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(split_csv_line("a,"), (std::vector<std::string>{"a", ""}));
}

}  // namespace
}  // namespace openral::sim::tools
