// The IDL conversion (idl/dds/convert*.cpp) from bytes, as a DDS reader gets them: the first byte
// picks the topic's type, the rest is its CDR payload (encapsulation included) for the generated
// deserialiser; what deserialises goes through from_idl, which throws only std::invalid_argument
// naming the field (as the reader's listener expects). What converts must convert back (to_idl)
// and serialise.
#include "idl/dds/convert.h"
#include "tests/fuzz/fuzz_util.h"

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace dds = teleprog::dds;
namespace transport = teleprog::transport;
using teleprog::fuzz::require;

namespace {

template <typename T>
void convert(const std::uint8_t* data, std::size_t size) {
  using Idl = typename dds::IdlOf<T>::Type;
  static typename dds::IdlOf<T>::Support support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  Idl sample;
  if (!support.deserialize(&payload, &sample)) return;
  T value;
  try {
    value = dds::from_idl(sample);
  } catch (const std::invalid_argument&) {
    return;
  }
  Idl back;
  try {
    back = dds::to_idl(value);
  } catch (const std::invalid_argument& e) {
    require(false, std::string("from_idl accepted what to_idl refuses: ") + e.what());
  }
  eprosima::fastrtps::rtps::SerializedPayload_t out(support.getSerializedSizeProvider(&back)());
  require(support.serialize(&back, &out), "a converted sample does not serialise");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 8) {
    case 0: convert<transport::CommandStream>(body, n); break;
    case 1: convert<transport::CommandStatus>(body, n); break;
    case 2: convert<transport::WorkcellState>(body, n); break;
    case 3: convert<transport::EnvironmentUpdate>(body, n); break;
    case 4: convert<transport::Alert>(body, n); break;
    case 5: convert<transport::OperatorControl>(body, n); break;
    case 6: convert<transport::LinkStatistics>(body, n); break;
    default: convert<transport::PackedCommandStream>(body, n); break;
  }
  return 0;
}
