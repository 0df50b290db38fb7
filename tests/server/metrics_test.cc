// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The Prometheus endpoint (--metrics_listen) on the real binary, scraped
// over HTTP and parsed by the reference parser (python3-prometheus-client's
// text_string_to_metric_families, which refuses text that breaks the
// exposition format): the counters move exactly with the calls made.

#include <map>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "headeye/model/live.h"
#include "proto/live_wire.h"
#include "tests/server/hardening_test_util.h"
#include "tests/server/server_test_util.h"

namespace headeye::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

// Scrapes `url` and prints one "name{label=value,...} value" line per
// sample (labels sorted), or exits 1 with the parser's complaint.
constexpr char kScraper[] = R"(
import sys, urllib.request
from prometheus_client.parser import text_string_to_metric_families
response = urllib.request.urlopen(sys.argv[1], timeout=10)
assert response.status == 200, response.status
content_type = response.headers["Content-Type"]
assert content_type.startswith("text/plain; version=0.0.4"), content_type
text = response.read().decode("utf-8")
for family in text_string_to_metric_families(text):
    for sample in family.samples:
        labels = ",".join("%s=%s" % kv for kv in sorted(sample.labels.items()))
        print("%s{%s} %r" % (sample.name, labels, sample.value))
)";

using Samples = std::map<std::string, double>;

class MetricsTest : public ::testing::Test {
 protected:
  virtual std::vector<std::string> Flags() const {
    return {"--metrics_listen=127.0.0.1:0"};
  }

  void SetUp() override {
    ASSERT_TRUE(server_.Start(Flags()));
    // The port file can appear before the start-up line has been read.
    ASSERT_TRUE(
        server_.process().WaitForStderr("/metrics;", milliseconds(5000)));
    std::smatch match;
    const std::string log = server_.Log();
    ASSERT_TRUE(std::regex_search(
        log, match,
        std::regex(R"(metrics: (http://127\.0\.0\.1:\d+/metrics))")))
        << log;
    url_ = match[1];
    std::ofstream(dir_.File("scrape.py")) << kScraper;
  }

  Samples Scrape() {
    const SubprocessResult result =
        RunSubprocess({"/usr/bin/python3", dir_.File("scrape.py"), url_});
    EXPECT_TRUE(result.ok()) << result.Describe();
    Samples samples;
    for (const std::string& line : SplitLines(result.stdout_text)) {
      const size_t space = line.rfind(' ');
      samples[line.substr(0, space)] = std::stod(line.substr(space + 1));
    }
    return samples;
  }

  static double Get(const Samples& s, const std::string& key) {
    auto it = s.find(key);
    return it == s.end() ? 0.0 : it->second;
  }

  TempDir dir_;
  ServerProcess server_;
  std::string url_;
};

TEST_F(MetricsTest, CountersMoveExactlyWithTheCalls) {
  const Samples before = Scrape();
  EXPECT_EQ(Get(before, "headeye_build_info{grpc_version=" +
                            std::string(grpc::Version()) + ",version=0.1.0}"),
            1.0);
  EXPECT_EQ(Get(before, "headeye_streams_in_flight{}"), 0.0);

  auto stub = server_.NewStub();
  double bytes = 0;
  for (int i = 0; i < 2; ++i) {
    const StreamResult ok = ReadStream(*stub, MakeRequest(55, 2, 60));
    ASSERT_TRUE(ok.status.ok());
    for (const v1::HeadEyeFrame& f : ok.frames) bytes += f.ByteSizeLong();
  }
  {
    grpc::ClientContext context;
    v1::GazePlan plan;
    ASSERT_TRUE(stub->Plan(&context, MakeRequest(55, 2, 60), &plan).ok());
    bytes += plan.ByteSizeLong();
  }
  EXPECT_EQ(ReadStream(*stub, MakeRequest(155, 2, 60)).status.error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(
      ReadStream(*stub, MakeRequest(55, 2, 60, v1::SYNTHESIS_MODE_PAPER, 500))
          .status.error_code(),
      grpc::StatusCode::OUT_OF_RANGE);
  EXPECT_EQ(RawUnaryCall(server_.NewChannel(), kPlanMethod, "\xff\xff")
                .status.error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);

  const Samples after = Scrape();
  const auto delta = [&](const std::string& key) {
    return Get(after, key) - Get(before, key);
  };
  EXPECT_EQ(delta("headeye_calls_total{code=OK,method=Synthesize}"), 2);
  EXPECT_EQ(delta("headeye_calls_total{code=OK,method=Plan}"), 1);
  EXPECT_EQ(
      delta("headeye_calls_total{code=INVALID_ARGUMENT,method=Synthesize}"), 1);
  EXPECT_EQ(delta("headeye_calls_total{code=OUT_OF_RANGE,method=Synthesize}"),
            1);
  EXPECT_EQ(delta("headeye_calls_total{code=INVALID_ARGUMENT,method=Plan}"), 1);
  EXPECT_EQ(delta("headeye_frames_sent_total{}"), 242);
  // Every frame was read, so every write completed.
  EXPECT_EQ(delta("headeye_frames_delivered_total{}"), 242);
  EXPECT_EQ(
      delta("headeye_time_to_first_frame_seconds_count{method=Synthesize}"), 2);
  EXPECT_EQ(delta("headeye_stalled_streams_total{}"), 0);
  EXPECT_EQ(delta("headeye_response_bytes_sent_total{}"), bytes);
  EXPECT_EQ(delta("headeye_rejected_requests_total{field=angle_deg}"), 1);
  EXPECT_EQ(delta("headeye_rejected_requests_total{field=start_frame}"), 1);
  EXPECT_EQ(delta("headeye_rejected_requests_total{field=request}"), 1);
  EXPECT_EQ(delta("headeye_call_duration_seconds_count{method=Synthesize}"), 4);
  EXPECT_EQ(delta("headeye_call_duration_seconds_count{method=Plan}"), 2);
  EXPECT_EQ(
      Get(after, "headeye_call_duration_seconds_bucket{le=+Inf,method=Plan}"),
      Get(after, "headeye_call_duration_seconds_count{method=Plan}"));
  EXPECT_GT(delta("headeye_call_duration_seconds_sum{method=Synthesize}"), 0);
  EXPECT_GT(Get(after, "process_resident_memory_bytes{}"), 1e6);
  EXPECT_GT(Get(after, "process_open_fds{}"), 3);
}

TEST_F(MetricsTest, InFlightGaugeSeesAHeldStream) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  auto stub = v1::HeadEyeService::NewStub(server_.NewChannel(args));
  grpc::ClientContext context;
  context.set_deadline(In(milliseconds(30000)));
  auto reader = stub->Synthesize(&context, MakeRequest(30, 60, 1000));
  v1::HeadEyeFrame frame;
  ASSERT_TRUE(reader->Read(&frame));
  const Samples held = Scrape();
  EXPECT_EQ(Get(held, "headeye_streams_in_flight{}"), 1);
  EXPECT_EQ(Get(held, "headeye_calls_in_flight{method=Synthesize}"), 1);
  context.TryCancel();
  reader->Finish();
  double in_flight = 1;
  for (int i = 0; i < 100 && in_flight != 0; ++i) {
    std::this_thread::sleep_for(milliseconds(20));
    in_flight = Get(Scrape(), "headeye_streams_in_flight{}");
  }
  EXPECT_EQ(in_flight, 0);
  const Samples after = Scrape();
  EXPECT_EQ(Get(after, "headeye_calls_total{code=CANCELLED,method=Synthesize}"),
            1);
}

// One slot per client and a one-second stall timeout: a held, unread
// stream makes the next call a share refusal, then is cut by the watchdog.
class HostileLoadMetricsTest : public MetricsTest {
 protected:
  std::vector<std::string> Flags() const override {
    return {"--metrics_listen=127.0.0.1:0", "--max_calls_per_client=1",
            "--stream_stall_timeout=1s"};
  }
};

TEST_F(HostileLoadMetricsTest, ShareRefusalsAndStallsAreCounted) {
  const Samples before = Scrape();
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  auto stub = v1::HeadEyeService::NewStub(server_.NewChannel(args));
  grpc::ClientContext context;
  auto reader = stub->Synthesize(&context, MakeRequest(30, 60, 1000));
  v1::HeadEyeFrame frame;
  ASSERT_TRUE(reader->Read(&frame));
  EXPECT_EQ(ReadStream(*stub, MakeRequest(55, 2, 60)).status.error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  double stalled = 0;
  Samples after;
  for (int i = 0; i < 100 && stalled == 0; ++i) {
    std::this_thread::sleep_for(milliseconds(50));
    after = Scrape();
    stalled = Get(after, "headeye_stalled_streams_total{}");
  }
  EXPECT_EQ(stalled, 1);
  const auto delta = [&](const std::string& key) {
    return Get(after, key) - Get(before, key);
  };
  EXPECT_EQ(delta("headeye_limit_rejections_total{limit=max_calls_per_client}"),
            1);
  EXPECT_EQ(delta("headeye_client_refusals_total{client=ipv4:127.0.0.1}"), 1);
  // The held stream's first write completed, the rest of the clip did not.
  EXPECT_EQ(
      delta("headeye_time_to_first_frame_seconds_count{method=Synthesize}"), 1);
  const double delivered = delta("headeye_frames_delivered_total{}");
  EXPECT_GE(delivered, 1);
  EXPECT_LT(delivered, delta("headeye_frames_sent_total{}"));
  EXPECT_LT(delivered, 60001);
  // The slot is back once the call has ended (DEADLINE_EXCEEDED, the
  // server's).
  double ended = 0;
  for (int i = 0; i < 100 && ended == 0; ++i) {
    ended =
        Get(Scrape(),
            "headeye_calls_total{code=DEADLINE_EXCEEDED,method=Synthesize}");
    if (ended == 0) std::this_thread::sleep_for(milliseconds(50));
  }
  EXPECT_EQ(ended, 1);
  EXPECT_TRUE(ReadStream(*stub, MakeRequest(55, 2, 60)).status.ok());
  context.TryCancel();
  reader->Finish();
}

TEST_F(MetricsTest, OnlyMetricsIsServed) {
  const std::string base = url_.substr(0, url_.size() - 8);  // "/metrics"
  std::ofstream(dir_.File("status.py"))
      << "import sys, urllib.request, urllib.error\n"
         "try:\n"
         "    print(urllib.request.urlopen(sys.argv[1], timeout=10).status)\n"
         "except urllib.error.HTTPError as e:\n"
         "    print(e.code)\n";
  const SubprocessResult other = RunSubprocess(
      {"/usr/bin/python3", dir_.File("status.py"), base + "/etc/passwd"});
  EXPECT_EQ(other.stdout_text, "404\n") << other.Describe();
}

// A Live session: the session and character gauges while it runs, the
// events and frames counters, and the call counted when it ends.
TEST_F(MetricsTest, LiveSessionsCharactersEventsAndFrames) {
  auto stub = v1::HeadEyeService::NewStub(server_.NewChannel());
  grpc::ClientContext context;
  auto stream = stub->Live(&context);
  LiveInput input;
  for (uint32_t id = 1; id <= 3; ++id) {
    GazeScript s;
    s.fps = 60;
    input.add.push_back({.id = id, .start_s = 0.0, .script = s});
  }
  input.events = {{.id = 1, .target = {0.1, 20.0, 0.0, 0.0}},
                  {.id = 2, .target = {0.2, -20.0, 0.0, 0.0}}};
  input.advance_to_s = 0.5;
  ASSERT_TRUE(stream->Write(wire::LiveInputToProto(input)));
  v1::LiveOutput output;
  ASSERT_TRUE(stream->Read(&output));
  const Samples held = Scrape();
  EXPECT_EQ(Get(held, "headeye_live_sessions{}"), 1);
  EXPECT_EQ(Get(held, "headeye_calls_in_flight{method=Live}"), 1);
  EXPECT_EQ(Get(held, "headeye_live_characters{}"), 3);
  EXPECT_EQ(Get(held, "headeye_live_events_total{}"), 2);
  EXPECT_EQ(Get(held, "headeye_live_frames_total{}"), 3 * 31);
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
  double sessions = 1;
  for (int i = 0; i < 100 && sessions != 0; ++i) {
    std::this_thread::sleep_for(milliseconds(20));
    sessions = Get(Scrape(), "headeye_live_sessions{}");
  }
  const Samples after = Scrape();
  EXPECT_EQ(sessions, 0);
  EXPECT_EQ(Get(after, "headeye_live_characters{}"), 0);
  EXPECT_EQ(Get(after, "headeye_calls_total{code=OK,method=Live}"), 1);
}

}  // namespace
}  // namespace headeye::testing
