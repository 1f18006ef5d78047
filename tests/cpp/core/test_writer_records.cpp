#include "openral_hal/writer_records.hpp"

#include <gtest/gtest.h>

namespace openral::hal
{
namespace
{

std::optional<WriterRecord> record(WriterVerdict v, std::uint64_t source)
{
  WriterRecord r;
  r.verdict = v;
  r.source = source;
  return r;
}

TEST(WriterRecords, EachWriterIsLookedUpOnceAndFailedLookUpsAreRetried)
{
  WriterRecords table;
  int calls = 0;
  const auto wrong = [&] {
    ++calls;
    return record(WriterVerdict::kWrongHash, 70);
  };
  for (int i = 0; i < 3; ++i) {
    const WriterRecord * r = table.find(7, wrong);
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->verdict, WriterVerdict::kWrongHash);
    EXPECT_EQ(r->source, 70u);
  }
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(table.find(8, [] { return record(WriterVerdict::kAccepted, 80); })->verdict,
            WriterVerdict::kAccepted);
  EXPECT_EQ(table.find(7, wrong)->source, 70u);
  EXPECT_EQ(calls, 1);

  const auto gone = [&] {
    ++calls;
    return std::optional<WriterRecord>();
  };
  EXPECT_EQ(table.find(9, gone), nullptr);
  EXPECT_FALSE(table.known(9));
  EXPECT_EQ(table.find(9, gone), nullptr);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(table.size(), 2u);
}

TEST(WriterRecords, TableStartsOverInsteadOfGrowingWithoutBound)
{
  WriterRecords table;
  for (std::uint64_t w = 0; w < WriterRecords::kMaxWriters + 10; ++w) {
    ASSERT_NE(table.find(w, [] { return record(WriterVerdict::kAccepted, 1); }), nullptr);
  }
  EXPECT_LE(table.size(), WriterRecords::kMaxWriters);
  EXPECT_TRUE(table.known(WriterRecords::kMaxWriters + 9));
}

TEST(WriterRecords, SequenceStateLivesInTheRecordAcrossLookUps)
{
  WriterRecords table;
  const auto ok = [] { return record(WriterVerdict::kAccepted, 1); };
  EXPECT_EQ(table.find(5, ok)->next(1).step, SeqStep::kInOrder);
  const SeqCheck c = table.find(5, ok)->next(4);
  EXPECT_EQ(c.step, SeqStep::kGap);
  EXPECT_EQ(c.missed, 2u);
  EXPECT_EQ(table.find(6, ok)->next(4).step, SeqStep::kInOrder)
      << "another writer has its own count";
}

TEST(WriterSequence, ConsecutiveNumbersAreInOrderAndTheFirstIsTheBaseline)
{
  WriterRecord w;
  EXPECT_EQ(w.next(41).step, SeqStep::kInOrder);  // a node that matched a running writer late
  for (std::uint64_t s = 42; s < 50; ++s) {
    const SeqCheck c = w.next(s);
    EXPECT_EQ(c.step, SeqStep::kInOrder);
    EXPECT_EQ(c.missed, 0u);
  }
  EXPECT_EQ(w.missed, 0u);
}

TEST(WriterSequence, AGapCountsEveryMissingNumber)
{
  WriterRecord w;
  (void)w.next(1);
  SeqCheck c = w.next(2);
  EXPECT_EQ(c.step, SeqStep::kInOrder);
  c = w.next(7);
  EXPECT_EQ(c.step, SeqStep::kGap);
  EXPECT_EQ(c.missed, 4u);
  EXPECT_EQ(w.next(8).step, SeqStep::kInOrder);
  c = w.next(10);
  EXPECT_EQ(c.missed, 1u);
  EXPECT_EQ(w.missed, 5u);
}

TEST(WriterSequence, SameNumberIsADuplicateAndDoesNotMoveTheCount)
{
  WriterRecord w;
  (void)w.next(3);
  EXPECT_EQ(w.next(3).step, SeqStep::kDuplicate);
  EXPECT_EQ(w.next(4).step, SeqStep::kInOrder);
}

TEST(WriterSequence, GoingBackwardsIsARestartNeverAHugeGap)
{
  WriterRecord w;
  (void)w.next(1000);
  const SeqCheck c = w.next(1);
  EXPECT_EQ(c.step, SeqStep::kRestart);
  EXPECT_EQ(c.missed, 0u);
  EXPECT_EQ(w.next(2).step, SeqStep::kInOrder);
  EXPECT_EQ(w.next(4).missed, 1u);
  EXPECT_EQ(w.missed, 1u);
}

TEST(WriterSequence, ZeroIsUnsequencedAndLeavesTheCountAlone)
{
  WriterRecord w;
  EXPECT_EQ(w.next(0).step, SeqStep::kUnsequenced);
  EXPECT_EQ(w.last_seq, 0u);
  (void)w.next(5);
  EXPECT_EQ(w.next(0).step, SeqStep::kUnsequenced);
  EXPECT_EQ(w.next(6).step, SeqStep::kInOrder);
  EXPECT_EQ(w.next(UINT64_MAX).missed, UINT64_MAX - 7);
}

}  // namespace
}  // namespace openral::hal
