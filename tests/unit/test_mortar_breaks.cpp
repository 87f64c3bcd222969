// Unit tests of the break bookkeeping shared by the LAMMPS and LIGGGHTS
// adapters (src_extension/shared/mortar_breaks.h), on one MPI rank.
#include "mortar_breaks.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace {

mortar::BreakRecord record(long long step, long long id1, long long id2, int mode)
{
  mortar::BreakRecord b;
  b.step = step;
  b.id1 = id1;
  b.id2 = id2;
  b.x = 0.125 * id1;
  b.y = -0.5 * id2;
  b.mode = mode;
  b.fn = 1234.5678901234;
  b.fs = -0.25;
  b.type = 3;
  return b;
}

class MpiEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { MPI_Init(nullptr, nullptr); }
  void TearDown() override { MPI_Finalize(); }
};

}    // namespace

TEST(Breaks, RowHoldsTheColumnsOfTheLogHeader)
{
  double row[mortar::kBreakColumns];
  mortar::to_row(record(42, 7, 9, 2), row);
  const double expected[mortar::kBreakColumns] = {42, 7, 9, 0.875, -4.5, 2, 1234.5678901234,
                                                  -0.25, 3};
  for (int c = 0; c < mortar::kBreakColumns; c++) EXPECT_EQ(row[c], expected[c]) << c;
  // one header word per column, after the '#'
  std::string header(mortar::kBreakLogHeader);
  int words = 0;
  for (size_t k = 1; k < header.size(); k++)
    if (header[k] != ' ' && header[k] != '\n' && header[k - 1] == ' ') words++;
  EXPECT_EQ(words, mortar::kBreakColumns);
}

TEST(Breaks, CountsTensionAndShear)
{
  const std::vector<mortar::BreakRecord> records = {record(1, 1, 2, 1), record(1, 3, 4, 2),
                                                    record(2, 5, 6, 1)};
  long long all[2] = {-1, -1};
  mortar::count_modes(records, MPI_COMM_WORLD, all);
  EXPECT_EQ(all[0], 2);
  EXPECT_EQ(all[1], 1);
}

TEST(Breaks, RowsSortedByStepThenAtomIds)
{
  const std::vector<mortar::BreakRecord> records = {record(5, 9, 2, 1), record(3, 8, 1, 2),
                                                    record(5, 4, 7, 1), record(5, 4, 6, 2)};
  const std::vector<double> rows = mortar::gather_sorted_rows(records, MPI_COMM_WORLD);
  ASSERT_EQ(rows.size(), records.size() * mortar::kBreakColumns);
  const long long expected[4][3] = {{3, 8, 1}, {5, 4, 6}, {5, 4, 7}, {5, 9, 2}};
  for (int r = 0; r < 4; r++)
    for (int c = 0; c < 3; c++)
      EXPECT_EQ(static_cast<long long>(rows[r * mortar::kBreakColumns + c]), expected[r][c]);
  EXPECT_TRUE(mortar::gather_sorted_rows({}, MPI_COMM_WORLD).empty());
}

TEST(Breaks, LogLineFormat)
{
  char *text = nullptr;
  size_t size = 0;
  FILE *fp = open_memstream(&text, &size);
  ASSERT_NE(fp, nullptr);
  mortar::write_break_log(fp, {record(1200, 17, 4, 1), record(1100, 3, 5, 2)}, MPI_COMM_WORLD);
  fclose(fp);
  const std::string out(text, size);
  free(text);
  EXPECT_EQ(out,
            "1100 3 5 0.375 -2.5 shear 1234.56789 -0.25 3\n"
            "1200 17 4 2.125 -2 tension 1234.56789 -0.25 3\n");
}

int main(int argc, char **argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new MpiEnvironment);
  return RUN_ALL_TESTS();
}
