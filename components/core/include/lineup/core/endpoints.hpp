#pragma once
// Typed publishers, loans, subscriptions and timers, as components see them. They wrap the
// type-erased endpoints that the SDK implements on Fast DDS (components never see Fast DDS).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "lineup/core/export.hpp"

namespace lineup {

namespace detail {

class LINEUP_EXPORT Writer {
 public:
  virtual ~Writer();
  virtual bool write(const void* sample) = 0;
  // A sample buffer owned by the writer (shared memory when data-sharing is on); nullptr when
  // the type is not plain or the pool is exhausted.
  virtual void* loan() = 0;
  virtual bool write_loan(void* sample) = 0;  // consumes the loan whatever the result
  virtual void discard_loan(void* sample) = 0;
  virtual std::size_t matched() const = 0;
  virtual const std::string& topic() const = 0;
  virtual std::uint64_t published() const = 0;
};

class LINEUP_EXPORT Reader {
 public:
  virtual ~Reader();
  virtual std::size_t matched() const = 0;
  virtual const std::string& topic() const = 0;
  virtual std::uint64_t received() const = 0;
  // Samples that arrived but were not handed to the callback: overwritten in shared memory
  // before they could be read, or lost (as Fast DDS reports).
  virtual std::uint64_t dropped() const = 0;
};

class LINEUP_EXPORT TimerEntry {
 public:
  virtual ~TimerEntry();
  virtual void cancel() = 0;
};

}  // namespace detail

// A zero-copy sample: a buffer of the writer's own pool. Fill it in place, then publish().
// Dropping it unpublished returns the buffer.
template <class T>
class Loan {
 public:
  Loan() = default;
  Loan(std::shared_ptr<detail::Writer> writer, void* buffer)
      : writer_(std::move(writer)), sample_(static_cast<T*>(buffer)) {}
  Loan(Loan&& other) noexcept
      : writer_(std::move(other.writer_)), sample_(std::exchange(other.sample_, nullptr)) {}
  Loan& operator=(Loan&& other) noexcept {
    if (this != &other) {
      release();
      writer_ = std::move(other.writer_);
      sample_ = std::exchange(other.sample_, nullptr);
    }
    return *this;
  }
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;
  ~Loan() { release(); }

  explicit operator bool() const { return sample_ != nullptr; }
  T* get() const { return sample_; }
  T* operator->() const { return sample_; }
  T& operator*() const { return *sample_; }

  // Publishes and gives the buffer back; the loan is empty afterwards.
  bool publish() {
    if (sample_ == nullptr) return false;
    return writer_->write_loan(std::exchange(sample_, nullptr));
  }

 private:
  void release() {
    if (sample_ != nullptr) writer_->discard_loan(std::exchange(sample_, nullptr));
  }
  std::shared_ptr<detail::Writer> writer_;
  T* sample_ = nullptr;
};

template <class T>
class Publisher {
 public:
  Publisher() = default;
  explicit Publisher(std::shared_ptr<detail::Writer> writer) : writer_(std::move(writer)) {}

  bool publish(const T& sample) const { return writer_ && writer_->write(&sample); }
  // Empty loan when the type is not plain or the writer's pool is exhausted.
  Loan<T> loan() const {
    if (!writer_) return {};
    void* buffer = writer_->loan();
    return buffer ? Loan<T>(writer_, buffer) : Loan<T>();
  }
  std::size_t matched() const { return writer_ ? writer_->matched() : 0; }
  std::string_view topic() const { return writer_ ? std::string_view(writer_->topic()) : ""; }
  std::uint64_t published() const { return writer_ ? writer_->published() : 0; }
  explicit operator bool() const { return writer_ != nullptr; }
  void reset() { writer_.reset(); }

 private:
  std::shared_ptr<detail::Writer> writer_;
};

// Keeps a subscription alive; reset() or destruction unsubscribes.
class Subscription {
 public:
  Subscription() = default;
  explicit Subscription(std::shared_ptr<detail::Reader> reader) : reader_(std::move(reader)) {}
  std::size_t matched() const { return reader_ ? reader_->matched() : 0; }
  std::uint64_t received() const { return reader_ ? reader_->received() : 0; }
  std::uint64_t dropped() const { return reader_ ? reader_->dropped() : 0; }
  std::string_view topic() const { return reader_ ? std::string_view(reader_->topic()) : ""; }
  explicit operator bool() const { return reader_ != nullptr; }
  void reset() { reader_.reset(); }

 private:
  std::shared_ptr<detail::Reader> reader_;
};

// Keeps a timer alive; reset() or destruction cancels it.
class Timer {
 public:
  Timer() = default;
  explicit Timer(std::shared_ptr<detail::TimerEntry> entry) : entry_(std::move(entry)) {}
  Timer(Timer&&) noexcept = default;
  Timer& operator=(Timer&& other) noexcept {
    reset();
    entry_ = std::move(other.entry_);
    return *this;
  }
  ~Timer() { reset(); }
  explicit operator bool() const { return entry_ != nullptr; }
  void reset() {
    if (entry_) {
      entry_->cancel();
      entry_.reset();
    }
  }

 private:
  std::shared_ptr<detail::TimerEntry> entry_;
};

}  // namespace lineup
