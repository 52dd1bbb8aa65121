#include "pdrnav/live/imu_log_publisher.hpp"

#include <chrono>
#include <thread>
#include <vector>

#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/live/live_messages.hpp"

namespace pdrnav::live {

ImuLogPublisherSummary publish_imu_log(const ImuLogPublisherOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  ImuLogReader reader(o.input, o.profile);
  DdsParticipant dds(o.dds, "replay");
  fdds::DataWriter* writer = dds.writer(LiveTopic::imu, o.imu_qos + "_writer");
  ImuLogPublisherSummary s;
  s.matched = o.wait_s <= 0 || wait_for_reader(writer, o.wait_s);
  std::vector<ImuSample> batch;
  batch.reserve(o.batch);
  std::uint64_t seq = 0;
  double t0 = 0.0, last_t = 0.0;
  Clock::time_point pace0;
  auto send = [&](bool end) {
    ImuBatch b = make_batch(o.walker, ++seq, batch);
    b.end_of_stream(end);
    if (!write_sample(writer, b)) ++s.write_failures;
    ++s.batches;
    batch.clear();
  };
  const double total = static_cast<double>(std::max<std::uint64_t>(reader.bytes_total(), 1));
  ImuSample x;
  while (reader.next(x)) {
    if (s.samples++ == 0) {
      t0 = x.t;
      pace0 = Clock::now();
    }
    last_t = x.t;
    batch.push_back(x);
    if (batch.size() < o.batch) continue;
    // A batch leaves when its last sample is due: the unit would send it then.
    if (o.speed > 0) std::this_thread::sleep_until(pace0 + std::chrono::duration_cast<Clock::duration>(
                                                               std::chrono::duration<double>((x.t - t0) / o.speed)));
    send(false);
    if (o.progress && reader.bytes_total() > 0 && seq % 256 == 0)
      o.progress(static_cast<double>(reader.bytes_consumed()) / total);
    if (o.stop && o.stop()) {
      s.stopped = true;
      break;
    }
  }
  send(true);
  if (o.progress && reader.bytes_total() > 0) o.progress(1.0);
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(30, 0));
  s.duration_s = last_t - t0;
  s.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  return s;
}

}  // namespace pdrnav::live
