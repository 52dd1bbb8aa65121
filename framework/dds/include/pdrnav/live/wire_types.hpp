#pragma once
// The type support the participant registers for each live topic: fastddsgen's, with a
// deserialize that a broken or hostile writer cannot turn against a reader. The generated one
// lets fastcdr's BadParamException out (a boolean byte other than 0 or 1), and Fast DDS 2.9
// calls it on its own thread without a try: one such sample ended the reader's process.
// A payload that does not decode is dropped by the reader instead.
#include <fastcdr/exceptions/Exception.h>

#include "pdrnav/live/idl/pdrnav_livePubSubTypes.h"

namespace pdrnav::live {

template <class Generated>
class CheckedPubSubType : public Generated {
 public:
  using Sample = typename Generated::type;

  // False for a payload that does not decode; `data` is then a default sample (never part of
  // an earlier one), whose empty walker name every reader refuses (walker_name_problem).
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
    }
    if (!ok) *static_cast<Sample*>(data) = Sample();
    return ok;
  }
};

using ImuBatchWireType = CheckedPubSubType<ImuBatchPubSubType>;
using FootfallWireType = CheckedPubSubType<FootfallPubSubType>;
using WalkerStatusWireType = CheckedPubSubType<WalkerStatusPubSubType>;
using CommandWireType = CheckedPubSubType<CommandPubSubType>;

}  // namespace pdrnav::live
