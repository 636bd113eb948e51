// Script ownership across threads (script_store.h). The lifetime rules one by one, then the race:
// a "node" thread loads, replaces and hands out scripts, a "loop" thread follows the borrowed ones
// for a while and reports them retired through an SPSC queue (as RtLoop does), an "event" thread
// retires them; every script the loop touches must be alive and unchanged. To see a script freed
// under the loop without a sanitizer, this binary replaces the global operator delete with one
// that overwrites the block before freeing it: a freed script then fails the loop's content check
// (its knot count and its first sample, which encode its number).
#include "skater_driver/script_store.h"
#include "skater_driver/spsc_queue.h"

#include <gtest/gtest.h>

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

void operator delete(void* p) noexcept
{
  if (!p)
    return;
  std::memset(p, 0xdd, malloc_usable_size(p));
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept
{
  operator delete(p);
}

using namespace skater_driver;

namespace
{
/// Script number n: 2 + n % 5 knots, arm 1 starting at n * 1e-3 rad.
std::unique_ptr<ScriptInterpolator> numbered(int n)
{
  Script s;
  s.joint_names = { "arm1_joint", "arm2_joint" };
  const int knots = 2 + n % 5;
  for (int k = 0; k < knots; ++k)
  {
    s.times.push_back(0.1 * k);
    s.positions.push_back({ n * 1e-3 + 0.01 * k, 2.0 });
  }
  return std::unique_ptr<ScriptInterpolator>(new ScriptInterpolator(s));
}

bool isNumbered(const ScriptInterpolator* s, int n)
{
  return s->knots() == std::size_t(2 + n % 5) && s->evaluate(0.0).q[0] == n * 1e-3;
}
}  // namespace

TEST(ScriptStore, LoadCheckoutRetire)
{
  ScriptStore st;
  uint32_t id = 0;
  EXPECT_EQ(st.checkout(id), nullptr) << "nothing loaded";
  const uint32_t a = st.load(numbered(1));
  EXPECT_EQ(a, 1u);
  EXPECT_TRUE(st.loaded(&id));
  EXPECT_EQ(id, a);
  const ScriptInterpolator* p = st.checkout(id);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(id, a);
  EXPECT_FALSE(st.loaded()) << "handed out: a second run needs a new load";
  EXPECT_EQ(st.checkout(id), nullptr);
  EXPECT_EQ(st.inUse(), 1u);
  // a new load while the first is in use leaves the first alone
  const uint32_t b = st.load(numbered(2));
  EXPECT_EQ(b, 2u);
  EXPECT_TRUE(st.owns(p));
  EXPECT_TRUE(isNumbered(p, 1));
  EXPECT_TRUE(st.retire(p));
  EXPECT_FALSE(st.owns(p));
  EXPECT_FALSE(st.retire(p)) << "retired once only";
  EXPECT_EQ(st.inUse(), 0u);
  EXPECT_TRUE(st.loaded(&id));
  EXPECT_EQ(id, b);
}

TEST(ScriptStore, ReplacingAnUnusedScriptFreesItAndGiveBackReloads)
{
  ScriptStore st;
  st.load(numbered(1));
  uint32_t id;
  st.load(numbered(2));  // script 1 was never run: gone
  const ScriptInterpolator* p = st.checkout(id);
  EXPECT_EQ(id, 2u);
  EXPECT_TRUE(isNumbered(p, 2));
  // the request never reached the loop: loaded again, runnable again
  EXPECT_TRUE(st.giveBack(p));
  EXPECT_EQ(st.inUse(), 0u);
  EXPECT_TRUE(st.loaded(&id));
  EXPECT_EQ(id, 2u);
  EXPECT_EQ(st.checkout(id), p);
  // ... unless another one was loaded meanwhile
  st.load(numbered(3));
  EXPECT_TRUE(st.giveBack(p));
  EXPECT_FALSE(st.owns(p));
  EXPECT_TRUE(st.loaded(&id));
  EXPECT_EQ(id, 3u);
  EXPECT_FALSE(st.giveBack(p));
}

TEST(ScriptStore, TheLoopNeverSeesAFreedScript)
{
  struct Lent
  {
    const ScriptInterpolator* script;
    int n;
  };
  ScriptStore st;
  SpscQueue<Lent> requests(64), retired(64);
  const int kScripts = 4000;
  std::atomic<bool> node_done{ false }, loop_done{ false };
  std::atomic<int> bad{ 0 }, followed{ 0 };
  // the loop: borrows up to 3 scripts at a time, reads them for a while, retires the oldest
  std::thread loop([&] {
    std::vector<Lent> held;
    unsigned k = 0;
    while (!(node_done.load() && requests.size() == 0 && held.empty()))
    {
      Lent l;
      if (held.size() < 3 && requests.pop(l))
        held.push_back(l);
      for (const Lent& h : held)
        if (!isNumbered(h.script, h.n))
          ++bad;
      if (!held.empty() && (++k % 7 == 0 || (node_done.load() && requests.size() == 0)))
      {
        while (!retired.push(held.front()))
          std::this_thread::yield();
        held.erase(held.begin());
        ++followed;
      }
    }
    loop_done = true;
  });
  // the event thread: retires what the loop reports
  std::atomic<int> retired_ok{ 0 };
  std::thread events([&] {
    Lent l;
    while (!(loop_done.load() && retired.size() == 0))
    {
      if (retired.pop(l))
        retired_ok += st.retire(l.script) ? 1 : 0;
      else
        std::this_thread::yield();
    }
  });
  // the node: loads every script, runs two of three (the third is replaced unused)
  int lent = 0;
  for (int n = 1; n <= kScripts; ++n)
  {
    st.load(numbered(n));
    if (n % 3 == 0)
      continue;
    uint32_t id;
    const ScriptInterpolator* p = st.checkout(id);
    ASSERT_NE(p, nullptr);
    ASSERT_EQ(id, uint32_t(n));
    while (!requests.push({ p, n }))
      std::this_thread::yield();
    ++lent;
  }
  node_done = true;
  loop.join();
  events.join();
  EXPECT_EQ(bad.load(), 0) << "the loop read a script that was freed or replaced";
  EXPECT_EQ(followed.load(), lent);
  EXPECT_EQ(retired_ok.load(), lent) << "every script retired exactly once";
  EXPECT_EQ(st.inUse(), 0u);
}
