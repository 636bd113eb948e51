// SPSC queue (order, capacity, a two-thread stress run) and the timing histograms' percentiles.
#include <gtest/gtest.h>

#include "skater_driver/spsc_queue.h"
#include "skater_driver/timing_stats.h"

#include <thread>

using namespace skater_driver;

TEST(SpscQueue, FifoAndCapacity)
{
  SpscQueue<int> q(3);
  EXPECT_TRUE(q.push(1));
  EXPECT_TRUE(q.push(2));
  EXPECT_TRUE(q.push(3));
  EXPECT_FALSE(q.push(4));
  EXPECT_EQ(q.size(), 3u);
  int v;
  ASSERT_TRUE(q.pop(v));
  EXPECT_EQ(v, 1);
  EXPECT_TRUE(q.push(5));
  ASSERT_TRUE(q.pop(v));
  EXPECT_EQ(v, 2);
  ASSERT_TRUE(q.pop(v));
  EXPECT_EQ(v, 3);
  ASSERT_TRUE(q.pop(v));
  EXPECT_EQ(v, 5);
  EXPECT_FALSE(q.pop(v));
}

TEST(SpscQueue, TwoThreadsKeepOrderAndLoseNothing)
{
  struct Item
  {
    uint64_t n;
    double payload[6];
  };
  SpscQueue<Item> q(64);
  const uint64_t kN = 200000;
  std::thread prod([&] {
    for (uint64_t i = 0; i < kN;)
    {
      Item it{ i, { double(i), 0, 0, 0, 0, double(i) } };
      if (q.push(it))
        ++i;
      else
        std::this_thread::yield();
    }
  });
  uint64_t expect = 0;
  bool ok = true;
  while (expect < kN)
  {
    Item it;
    if (!q.pop(it))
    {
      std::this_thread::yield();
      continue;
    }
    ok = ok && it.n == expect && it.payload[5] == double(expect);
    ++expect;
  }
  prod.join();
  EXPECT_TRUE(ok);
}

TEST(Histogram, Percentiles)
{
  Histogram<100> h;
  for (int i = 0; i < 1000; ++i)
    h.record(i % 100 * 1000 + 500);  // uniform 0.5..99.5 us
  h.record(250000);                  // one overflow at 250 us
  const auto s = h.snapshot();
  EXPECT_EQ(s.count, 1001u);
  EXPECT_NEAR(s.percentile(0.5), 50.0, 1.0);
  EXPECT_NEAR(s.percentile(0.99), 99.0, 1.0);
  EXPECT_DOUBLE_EQ(s.percentile(1.0), 250.0);
  EXPECT_DOUBLE_EQ(s.max_us, 250.0);
  EXPECT_NEAR(s.mean_us, (1000 * 50.0 + 250.0) / 1001, 1e-9);
  h.clear();
  EXPECT_EQ(h.snapshot().count, 0u);
  h.record(-5);  // negative clamps to bin 0
  EXPECT_EQ(h.snapshot().bins[0], 1u);
}

TEST(LatestValue, TheReaderGetsWholeValuesInOrderAndTheLast)
{
  // every field of value k is k: a value read while being written would mix two ks (a large value:
  // a long copy, a wide window for a broken handoff to tear it)
  struct Item
  {
    uint64_t k[512];
  };
  LatestValue<Item> v;
  Item got;
  EXPECT_FALSE(v.read(got)) << "nothing written yet";
  const uint64_t kN = 200000;
  std::atomic<bool> done{ false };
  std::thread writer([&] {
    Item it;
    for (uint64_t k = 1; k <= kN; ++k)
    {
      for (auto& x : it.k)
        x = k;
      v.write(it);
    }
    done = true;
  });
  uint64_t last = 0, torn = 0, backwards = 0, reads = 0;
  while (true)
  {
    const bool finished = done.load();
    if (v.read(got))
    {
      ++reads;
      for (uint64_t x : got.k)
        torn += x != got.k[0];
      backwards += got.k[0] < last;
      last = got.k[0];
    }
    if (finished)
      break;
  }
  writer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(last, kN) << "the last value once the writer is done";
  EXPECT_GT(reads, 0u);
}
