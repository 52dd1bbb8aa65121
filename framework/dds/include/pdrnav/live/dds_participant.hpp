#pragma once
// One DDS domain participant with pdrnav's four topics (docs/live.md), made from the XML QoS
// profiles in config/dds/: participant profile "pdrnav" (UDPv4; "pdrnav_loopback" for one host),
// or with DDS Security "pdrnav_secure" / "pdrnav_secure_loopback", whose identity files
// (a PKI directory made by tools/make-test-pki.sh) are added here as properties: the XML cannot
// know where they are. Readers and writers take the topic's profile from the same file.
#include <functional>
#include <memory>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

namespace pdrnav::live {

namespace fdds = eprosima::fastdds::dds;

// The topics; names fixed by the permissions of the secure profile (make-test-pki.sh).
enum class LiveTopic { imu, footfalls, status, commands };
const char* topic_name(LiveTopic t);

struct DdsOptions {
  int domain = 0;
  std::string profile_file;  // QoS profiles; "" = config/dds/pdrnav.xml (installed or source)
  bool loopback = false;     // the *_loopback participant profile: UDP on 127.0.0.1 only
  bool secure = false;       // DDS Security (authentication, encryption, access control)
  std::string pki_dir;       // with secure: ca.pem, IDENTITY.pem/.key, governance.p7s, permissions-IDENTITY.p7s
  std::string identity;      // with secure: node, console or replay ("" = the command's role)
};

// config/dds/NAME (installed, else the source tree); throws ConfigError if missing.
std::string locate_dds_file(const std::string& name);

class DdsParticipant {
 public:
  // role: the default identity with --secure ("node", "console", "replay"). Throws
  // ConfigError (a bad profile file, a missing PKI file, a participant Fast DDS refused).
  DdsParticipant(const DdsOptions& options, const std::string& role);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  // A writer / reader with the topic's profile ("<topic>_writer" / "<topic>_reader" in the
  // profile file; variant: e.g. "imu_best_effort"). Owned by the participant.
  fdds::DataWriter* writer(LiveTopic topic, const std::string& profile = "");
  fdds::DataReader* reader(LiveTopic topic, fdds::DataReaderListener* listener, const std::string& profile = "",
                           const fdds::StatusMask& mask = fdds::StatusMask::data_available());
  fdds::DomainParticipant& participant() { return *participant_; }
  int domain() const { return domain_; }

 private:
  fdds::Topic* topic(LiveTopic t);
  int domain_ = 0;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::Topic* topics_[4] = {nullptr, nullptr, nullptr, nullptr};
};

// Writes with a bounded wait: reliable writers block while the history is full of samples
// not yet acknowledged. False if it gave up (counted by the caller).
template <class T>
bool write_sample(fdds::DataWriter* w, const T& sample) {
  return w->write(const_cast<T*>(&sample));
}

// A reader's listener that takes every new sample of type T and hands the valid ones to a
// function (called on a Fast DDS thread).
template <class T>
class TakingListener : public fdds::DataReaderListener {
 public:
  using WithInfo = std::function<void(const T&, const fdds::SampleInfo&)>;
  explicit TakingListener(std::function<void(const T&)> on_sample)
      : on_sample_([f = std::move(on_sample)](const T& s, const fdds::SampleInfo&) { f(s); }) {}
  // With the sample's info (e.g. its source timestamp: when the writer wrote it).
  explicit TakingListener(WithInfo on_sample) : on_sample_(std::move(on_sample)) {}
  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) on_sample_(sample, info);
  }

 private:
  WithInfo on_sample_;
};

// Waits up to timeout_s until `w` has at least one matched reader; false if none came.
bool wait_for_reader(fdds::DataWriter* w, double timeout_s);

}  // namespace pdrnav::live
