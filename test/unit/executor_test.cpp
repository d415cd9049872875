#include <catch2/catch.hpp>
#include <lineup/core/executor.hpp>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "support/eventually.hpp"

using namespace std::chrono_literals;

using lineup::test::eventually;

TEST_CASE("run_sync runs on the executor thread and rethrows") {
  lineup::WallClock clock;
  lineup::Executor ex("t", clock);
  std::thread::id where;
  ex.run_sync([&] { where = std::this_thread::get_id(); }, 1s);
  CHECK(where != std::this_thread::get_id());
  CHECK_THROWS_WITH(ex.run_sync([] { throw std::runtime_error("boom"); }, 1s), "boom");
  CHECK_THROWS_WITH(ex.run_sync([] { std::this_thread::sleep_for(300ms); }, 50ms), Catch::Contains("timed out"));
}

TEST_CASE("sources coalesce signals and run only while dispatching") {
  lineup::WallClock clock;
  lineup::Executor ex("t", clock);
  std::atomic<int> drains{0};
  auto src = ex.add_source([&] { ++drains; });
  src->signal();
  src->signal();
  ex.run_sync([] {}, 1s);
  CHECK(drains == 0);  // not dispatching yet: held, not dropped
  ex.set_dispatching(true);
  REQUIRE(eventually([&] { return drains.load() == 1; }));
  src->signal();
  REQUIRE(eventually([&] { return drains.load() == 2; }));
  src->cancel();
  src->signal();
  ex.run_sync([] {}, 1s);
  CHECK(drains == 2);
}

TEST_CASE("callbacks of one executor never overlap") {
  lineup::WallClock clock;
  lineup::Executor ex("t", clock);
  ex.set_dispatching(true);
  std::atomic<int> inside{0}, overlaps{0}, runs{0};
  auto body = [&] {
    if (inside.fetch_add(1) != 0) ++overlaps;
    std::this_thread::sleep_for(100us);
    inside.fetch_sub(1);
    ++runs;
  };
  auto a = ex.add_source(body);
  auto b = ex.add_source(body);
  auto t = ex.add_timer(std::chrono::microseconds(200), body);
  std::thread s1([&] { for (int i = 0; i < 500; ++i) a->signal(); });
  std::thread s2([&] { for (int i = 0; i < 500; ++i) b->signal(); });
  s1.join();
  s2.join();
  REQUIRE(eventually([&] { return runs.load() > 20; }));
  t->cancel();
  CHECK(overlaps == 0);
}

TEST_CASE("wall timers fire periodically and stop when cancelled") {
  lineup::WallClock clock;
  lineup::Executor ex("t", clock);
  ex.set_dispatching(true);
  std::atomic<int> fired{0};
  auto t = ex.add_timer(std::chrono::milliseconds(5), [&] { ++fired; });
  REQUIRE(eventually([&] { return fired.load() >= 5; }));
  t->cancel();
  ex.run_sync([] {}, 1s);
  const int after = fired;
  std::this_thread::sleep_for(30ms);  // a cancelled timer must stay silent: nothing to wait for
  CHECK(fired == after);
}

TEST_CASE("a timer added to an idle executor from another thread fires") {
  lineup::WallClock clock;
  lineup::Executor ex("t", clock);
  ex.set_dispatching(true);
  ex.run_sync([] {}, 1s);
  // Let the executor go to sleep with nothing to do (this is the point of the test).
  std::this_thread::sleep_for(50ms);
  std::atomic<int> fired{0};
  auto t = ex.add_timer(std::chrono::milliseconds(5), [&] { ++fired; });
  REQUIRE(eventually([&] { return fired.load() >= 3; }, 2000ms));
}

TEST_CASE("timers on a simulated clock follow simulated time") {
  lineup::SimClock clock;
  lineup::Executor ex("t", clock);
  ex.set_dispatching(true);
  std::atomic<int> fired{0};
  auto t = ex.add_timer(std::chrono::milliseconds(100), [&] { ++fired; });
  ex.run_sync([] {}, 1s);
  CHECK(fired == 0);
  clock.set(std::chrono::milliseconds(50));
  ex.run_sync([] {}, 1s);
  CHECK(fired == 0);
  clock.set(std::chrono::milliseconds(100));
  REQUIRE(eventually([&] { return fired.load() == 1; }));
  clock.set(std::chrono::milliseconds(1000));  // a jump: one call, missed periods skipped
  REQUIRE(eventually([&] { return fired.load() == 2; }));
  ex.run_sync([] {}, 1s);
  CHECK(fired == 2);
  CHECK_FALSE(clock.set(std::chrono::milliseconds(10)));  // never backwards
  CHECK(clock.now() == std::chrono::milliseconds(1000));
}

TEST_CASE("a throwing callback stops dispatching and reports") {
  lineup::WallClock clock;
  lineup::Executor ex("t", clock);
  std::mutex m;
  std::string error;
  ex.set_error_handler([&](const std::string& what) {
    std::lock_guard<std::mutex> lock(m);
    error = what;
  });
  ex.set_dispatching(true);
  std::atomic<int> runs{0};
  auto src = ex.add_source([&] {
    ++runs;
    throw std::runtime_error("bad sample");
  });
  src->signal();
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return !error.empty();
  }));
  CHECK_THAT(error, Catch::Contains("bad sample"));
  src->signal();
  ex.run_sync([] {}, 1s);
  CHECK(runs == 1);
}
