// The SDK's executor quiescence for lockstep simulation: busy, queued and due work all count;
// wall timers and a non-dispatching executor's pending sources do not; idle tasks run after
// everything else; idle listeners hear of an executor that ran out of work.
#include <catch2/catch.hpp>
#include <lineup/core/clock.hpp>
#include <lineup/core/executor.hpp>

#include <atomic>
#include <string>
#include <thread>
#include <chrono>
#include <mutex>
#include <vector>

#include "support/eventually.hpp"

using lineup::Executor;
using lineup::Nanos;
using lineup::test::eventually;
using namespace std::chrono_literals;

TEST_CASE("a clock timer due at or before t makes an executor busy until it has run") {
  lineup::SimClock clock;
  Executor e("q", clock);
  std::atomic<int> fired{0};
  auto timer = e.add_timer(10ms, [&] { ++fired; });
  e.set_dispatching(true);
  REQUIRE(eventually([&] { return e.quiescent(Nanos(5'000'000)); }));
  CHECK_FALSE(e.quiescent(Nanos(10'000'000)));  // the timer is due at 10 ms
  CHECK_FALSE(Executor::all_quiescent(Nanos(10'000'000), nullptr));
  CHECK(Executor::all_quiescent(Nanos(10'000'000), &e));  // the only executor, excepted
  clock.set(Nanos(10'000'000));
  REQUIRE(eventually([&] { return e.quiescent(Nanos(10'000'000)); }));
  CHECK(fired == 1);
  CHECK_FALSE(e.quiescent(Nanos(20'000'000)));
  timer->cancel();
  CHECK(e.quiescent(Nanos(20'000'000)));
}

TEST_CASE("a running callback and queued tasks count; wall timers do not") {
  lineup::SimClock clock;
  Executor e("q", clock);
  e.set_dispatching(true);
  auto wall = e.add_timer(1ms, [] {}, true);
  std::atomic<bool> release{false}, started{false};
  e.post([&] {
    started = true;
    while (!release) std::this_thread::sleep_for(1ms);
  });
  REQUIRE(eventually([&] { return started.load(); }));
  CHECK_FALSE(e.quiescent(Nanos(0)));
  e.post([] {});
  release = true;
  REQUIRE(eventually([&] { return e.quiescent(Nanos(1'000'000'000)); }));
}

TEST_CASE("an executor is not quiescent before it first dispatches; pending sources count only while dispatching") {
  lineup::SimClock clock;
  Executor e("q", clock);
  std::atomic<int> drained{0};
  auto source = e.add_source([&] { ++drained; });
  std::this_thread::sleep_for(10ms);
  CHECK_FALSE(e.quiescent(Nanos(0)));  // its component is still starting
  e.set_dispatching(true);
  REQUIRE(eventually([&] { return e.quiescent(Nanos(0)); }));
  source->signal();
  REQUIRE(eventually([&] { return drained == 1 && e.quiescent(Nanos(0)); }));
  e.set_dispatching(false);  // as for a component in error: what it has pending does not count
  source->signal();
  REQUIRE(eventually([&] { return e.quiescent(Nanos(0)); }));
  CHECK(drained == 1);
}

TEST_CASE("idle tasks run after the queued work; idle listeners hear of idle executors") {
  lineup::SimClock clock;
  Executor e("q", clock);
  std::mutex m;
  std::vector<std::string> order;
  std::atomic<int> idle_calls{0};
  const int id = Executor::add_idle_listener([&](const Executor& idle) {
    if (&idle == &e) ++idle_calls;
  });
  e.set_dispatching(true);
  e.run_sync(
      [&] {
        e.post([&] {
          std::lock_guard<std::mutex> lock(m);
          order.push_back("a");
        });
        e.post_idle([&] {
          std::lock_guard<std::mutex> lock(m);
          order.push_back("idle");
        });
        e.post([&] {
          std::lock_guard<std::mutex> lock(m);
          order.push_back("b");
        });
      },
      1000ms);
  REQUIRE(eventually([&] {
    std::lock_guard<std::mutex> lock(m);
    return order.size() == 3;
  }));
  {
    std::lock_guard<std::mutex> lock(m);
    CHECK(order == std::vector<std::string>{"a", "b", "idle"});
  }
  REQUIRE(eventually([&] { return idle_calls > 0; }));
  const int before = idle_calls;
  e.post([] {});
  REQUIRE(eventually([&] { return idle_calls > before; }));  // idle again after new work
  Executor::remove_idle_listener(id);
  std::this_thread::sleep_for(20ms);
  const int after = idle_calls;
  e.post([] {});
  std::this_thread::sleep_for(50ms);
  CHECK(idle_calls == after);  // removed: no more calls
}
