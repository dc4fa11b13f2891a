// Typed writer and reader over a Participant. PubSubType is a fastddsgen `*PubSubType` class; its
// data type is PubSubType::type.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "rdogm/dds/participant.hpp"
#include "rdogm/dds/qos.hpp"

namespace rdogm::dds {

namespace detail {
inline eprosima::fastrtps::Duration_t toFastDuration(std::chrono::nanoseconds d) {
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(d);
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(s.count()),
                                         static_cast<std::uint32_t>((d - s).count()));
}

/// Polls `pred` every millisecond until it holds or the deadline passes.
template <class Pred>
bool waitUntil(Pred pred, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}
}  // namespace detail

template <class PubSubType>
class Writer {
 public:
  using Data = typename PubSubType::type;

  Writer(Participant& participant, const std::string& topic_name, const TopicQos& qos)
      : participant_(participant), topic_name_(topic_name) {
    auto* topic = participant.topic<PubSubType>(topic_name);
    writer_ = participant.publisher()->create_datawriter(topic, toWriterQos(qos));
    if (writer_ == nullptr) {
      throw DdsError("cannot create a DDS writer on " + topic_name);
    }
  }
  ~Writer() {
    if (writer_ != nullptr) {
      participant_.publisher()->delete_datawriter(writer_);
    }
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Returns false when the middleware refused the sample (history full with a blocked reader
  /// beyond max_blocking_time, or the writer is being torn down).
  bool write(const Data& sample) { return writer_->write(const_cast<Data*>(&sample)); }

  int matchedReaders() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  /// Waits until at least `count` readers are matched. A volatile sample written before the match
  /// is lost, so writers of streams call this before their first write.
  bool waitForMatch(int count, std::chrono::nanoseconds timeout) const {
    return detail::waitUntil([&] { return matchedReaders() >= count; }, timeout);
  }

  /// Waits until every matched reliable reader acknowledged every sample written.
  bool waitForAcknowledgments(std::chrono::nanoseconds timeout) {
    return writer_->wait_for_acknowledgments(detail::toFastDuration(timeout)) ==
           ReturnCode_t::RETCODE_OK;
  }

  const std::string& topicName() const { return topic_name_; }
  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }

 private:
  Participant& participant_;
  std::string topic_name_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

/// A reader that hands every valid sample to a callback (on the middleware's listener thread), or,
/// without a callback, keeps them for take().
template <class PubSubType>
class Reader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Data = typename PubSubType::type;
  using Callback = std::function<void(const Data&)>;

  Reader(Participant& participant, const std::string& topic_name, const TopicQos& qos,
         Callback callback = {})
      : participant_(participant), callback_(std::move(callback)) {
    auto* topic = participant.topic<PubSubType>(topic_name);
    reader_ = participant.subscriber()->create_datareader(
        topic, toReaderQos(qos), callback_ ? this : nullptr,
        callback_ ? eprosima::fastdds::dds::StatusMask::data_available()
                  : eprosima::fastdds::dds::StatusMask::none());
    if (reader_ == nullptr) {
      throw DdsError("cannot create a DDS reader on " + topic_name);
    }
  }
  ~Reader() override {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      participant_.subscriber()->delete_datareader(reader_);
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matchedWriters() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }
  bool waitForMatch(int count, std::chrono::nanoseconds timeout) const {
    return detail::waitUntil([&] { return matchedWriters() >= count; }, timeout);
  }

  /// Takes the next valid sample (polling mode). Returns false when none is waiting.
  bool take(Data& out) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        return true;
      }
    }
    return false;
  }

  /// Waits for the next valid sample (polling mode).
  bool takeWait(Data& out, std::chrono::nanoseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      if (take(out)) {
        return true;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) {
        return false;
      }
      reader_->wait_for_unread_message(
          detail::toFastDuration(std::min<std::chrono::nanoseconds>(deadline - now,
                                                                   std::chrono::milliseconds(50))));
    }
  }

  /// Samples handed to the callback so far.
  std::uint64_t received() const { return received_.load(); }
  eprosima::fastdds::dds::DataReader* get() const { return reader_; }

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        ++received_;
        callback_(scratch_);
      }
    }
  }

  Participant& participant_;
  Callback callback_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  Data scratch_;
  std::atomic<std::uint64_t> received_{0};
};

}  // namespace rdogm::dds
