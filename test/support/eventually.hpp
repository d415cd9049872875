#pragma once
// Waiting on a condition with a deadline, instead of fixed sleeps.
#include <chrono>
#include <thread>

namespace lineup::test {

template <class Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return pred();
}

}  // namespace lineup::test
