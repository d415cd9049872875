#pragma once
// Run-time description of one IDL type of the data contract. The generated registry
// (lineup_msgs) defines one TypeInfo per IDL struct; the SDK uses it to register the type
// with Fast DDS, and the tools use it to print samples of a type known only by name.
//
// This header names Fast DDS's TopicDataType by forward declaration only: code that includes
// it never includes a Fast DDS header.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace eprosima::fastdds::dds {
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace lineup::msg {

struct TypeInfo {
  std::string_view name;  // DDS type name, e.g. "lineup::msg::Odometry"
  std::size_t size;       // sizeof the C++ type
  bool plain;             // fixed layout identical to CDR: may travel zero-copy (loans)
  bool bounded;           // fixed maximum size: may use data-sharing
  // new <Type>PubSubType(); the caller owns it (Fast DDS TypeSupport takes ownership).
  eprosima::fastdds::dds::TopicDataType* (*create_type_support)();
  void* (*create_sample)();             // new T{}
  void (*destroy_sample)(void* sample);  // delete static_cast<T*>(sample)
  // Appends the sample as one JSON object (no newline). Arrays longer than 64 elements
  // are summarised as {"length":N,"first":[...8 values]}.
  void (*to_json)(const void* sample, std::string& out);
};

// Specialised for every IDL struct (declared in the generated lineup/msg/<domain>.hpp).
template <class T>
const TypeInfo& type_info();

// Every IDL struct of the contract, sorted by name.
std::span<const TypeInfo* const> all_types();
// nullptr when the name is not a type of the contract.
const TypeInfo* find_type(std::string_view name);

}  // namespace lineup::msg
