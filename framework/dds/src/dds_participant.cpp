#include "pdrnav/live/dds_participant.hpp"

#include <chrono>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>

#include "pdrnav/common/error.hpp"
#include "pdrnav/live/wire_types.hpp"

namespace pdrnav::live {

namespace fs = std::filesystem;

namespace {
// Fast DDS logs to stdout by default, where it would break `--json` and a track on stdout;
// errors go to stderr instead, and its warnings (e.g. the security handshake's "no key
// material yet" while two participants meet) are not for the operator.
void route_fast_dds_log() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<fdds::StdoutErrConsumer>());
    fdds::Log::SetVerbosity(fdds::Log::Error);
  });
}

// The factory keeps profiles for the process; loading a file twice reports duplicates.
void load_profiles_once(const std::string& file) {
  static std::mutex m;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(m);
  std::error_code ec;
  const std::string key = fs::weakly_canonical(file, ec).string();
  if (loaded.count(key)) return;
  if (!fs::is_regular_file(file, ec)) throw ConfigError("DDS profile file '" + file + "' not found");
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    fdds::Log::Flush();  // its reasons first, then ours
    throw ConfigError("DDS profile file '" + file + "': Fast DDS refused it (see its errors above)");
  }
  loaded.insert(key);
}

std::string file_uri(const fs::path& dir, const std::string& name) {
  const fs::path p = fs::absolute(dir / name);
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    throw ConfigError("--pki: " + p.string() + " not found (tools/make-test-pki.sh makes a test PKI)");
  return "file://" + p.string();  // absolute: file:///... (Fast DDS refuses file:/...)
}

template <class Type>
fdds::Topic* make_topic(fdds::DomainParticipant* p, LiveTopic t) {
  fdds::TypeSupport type(new Type());
  type.register_type(p);
  return p->create_topic(topic_name(t), type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
}

const char* profile_stem(LiveTopic t) {
  switch (t) {
    case LiveTopic::imu: return "imu";
    case LiveTopic::footfalls: return "footfalls";
    case LiveTopic::status: return "status";
    case LiveTopic::commands: return "commands";
  }
  return "";
}
}  // namespace

const char* topic_name(LiveTopic t) {
  switch (t) {
    case LiveTopic::imu: return "pdrnav/imu";
    case LiveTopic::footfalls: return "pdrnav/footfalls";
    case LiveTopic::status: return "pdrnav/status";
    case LiveTopic::commands: return "pdrnav/commands";
  }
  return "";
}

std::string locate_dds_file(const std::string& name) {
  std::error_code ec;
  for (const fs::path& dir : {fs::path(PDRNAV_INSTALL_CONFIG_DIR "/dds"), fs::path(PDRNAV_SOURCE_CONFIG_DIR "/dds")}) {
    if (fs::is_regular_file(dir / name, ec)) return (dir / name).string();
  }
  throw ConfigError("DDS profile file " + name + " not found in " PDRNAV_INSTALL_CONFIG_DIR "/dds (pass --dds-profile)");
}

DdsParticipant::DdsParticipant(const DdsOptions& o, const std::string& role) : domain_(o.domain) {
  route_fast_dds_log();
  if (o.domain < 0 || o.domain > 232) throw ConfigError("--domain: " + std::to_string(o.domain) + " is not in 0..232");
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  load_profiles_once(o.profile_file.empty() ? locate_dds_file("pdrnav.xml") : o.profile_file);
  std::string profile = o.loopback ? "pdrnav_loopback" : "pdrnav";
  fdds::DomainParticipantQos qos;
  if (o.secure) {
    if (o.pki_dir.empty()) throw ConfigError("--secure needs --pki DIR (tools/make-test-pki.sh makes a test one)");
    load_profiles_once(locate_dds_file("secure-participant.xml"));
    profile = o.loopback ? "pdrnav_secure_loopback" : "pdrnav_secure";
  }
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw ConfigError("DDS profile file: no participant profile '" + profile + "'");
  if (o.secure) {
    const std::string id = o.identity.empty() ? role : o.identity;
    const fs::path dir(o.pki_dir);
    auto& props = qos.properties().properties();
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(dir, "ca.pem"));
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(dir, id + ".pem"));
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file_uri(dir, id + ".key"));
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(dir, "ca.pem"));
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file_uri(dir, "governance.p7s"));
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file_uri(dir, "permissions-" + id + ".p7s"));
  }
  participant_ = factory->create_participant(o.domain, qos);
  if (!participant_)
    throw ConfigError("DDS: could not create a participant on domain " + std::to_string(o.domain) + " with profile '" +
                      profile + "'" + (o.secure ? " (check the PKI files, the permissions' dates and subject)" : ""));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  topics_[0] = make_topic<ImuBatchWireType>(participant_, LiveTopic::imu);
  topics_[1] = make_topic<FootfallWireType>(participant_, LiveTopic::footfalls);
  topics_[2] = make_topic<WalkerStatusWireType>(participant_, LiveTopic::status);
  topics_[3] = make_topic<CommandWireType>(participant_, LiveTopic::commands);
  for (auto* t : topics_)
    if (!t) throw ConfigError("DDS: could not create the pdrnav topics on domain " + std::to_string(o.domain));
}

DdsParticipant::~DdsParticipant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* DdsParticipant::topic(LiveTopic t) { return topics_[static_cast<int>(t)]; }

fdds::DataWriter* DdsParticipant::writer(LiveTopic t, const std::string& profile) {
  const std::string name = profile.empty() ? std::string(profile_stem(t)) + "_writer" : profile;
  fdds::DataWriter* w = publisher_->create_datawriter_with_profile(topic(t), name);
  // Access control refuses a topic the identity may not write: say so, not "null".
  if (!w) throw ConfigError(std::string("DDS: could not create a writer on ") + topic_name(t) + " with profile '" + name + "'");
  return w;
}

fdds::DataReader* DdsParticipant::reader(LiveTopic t, fdds::DataReaderListener* listener, const std::string& profile,
                                         const fdds::StatusMask& mask) {
  const std::string name = profile.empty() ? std::string(profile_stem(t)) + "_reader" : profile;
  fdds::DataReader* r = subscriber_->create_datareader_with_profile(topic(t), name, listener, mask);
  if (!r) throw ConfigError(std::string("DDS: could not create a reader on ") + topic_name(t) + " with profile '" + name + "'");
  return r;
}

bool wait_for_reader(fdds::DataWriter* w, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  fdds::PublicationMatchedStatus st;
  while (std::chrono::steady_clock::now() < end) {
    if (w->get_publication_matched_status(st) == ReturnCode_t::RETCODE_OK && st.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace pdrnav::live
