// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// TLS and mutual TLS on the real binary, with certificates made by openssl
// in the test (a CA, a server certificate for 127.0.0.1 and localhost, a
// client certificate from the CA and one from a CA the server does not
// trust), and the --reflection switch.

#include <future>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "grpcpp/generic/generic_stub.h"
#include "gtest/gtest.h"
#include "tests/server/hardening_test_util.h"
#include "tests/server/server_test_util.h"
#include "tests/support/certificates.h"

namespace headeye::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

// A TLS channel to 127.0.0.1:`port` trusting `ca_pem`, presenting the
// client certificate when given. (The CLI's own TLS options come with the
// client library; the tests build the channel directly.)
std::shared_ptr<grpc::Channel> TlsChannel(int port, const std::string& ca_pem,
                                          const std::string& cert_pem = "",
                                          const std::string& key_pem = "",
                                          bool bdp_probe = true) {
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = ca_pem;
  ssl.pem_cert_chain = cert_pem;
  ssl.pem_private_key = key_pem;
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  if (!bdp_probe) args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  return grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(port),
                                   grpc::SslCredentials(ssl), args);
}

StreamResult Synthesize(const std::shared_ptr<grpc::Channel>& channel,
                        const v1::GazeRequest& request) {
  auto stub = v1::HeadEyeService::NewStub(channel);
  return ReadStream(*stub, request, milliseconds(10000));
}

std::vector<std::string> Serialized(const StreamResult& result) {
  std::vector<std::string> out;
  for (const v1::HeadEyeFrame& f : result.frames) {
    out.push_back(f.SerializeAsString());
  }
  return out;
}

TEST(TlsTest, TlsServerServesTheSameFramesAndRefusesPlaintext) {
  TestCertificates certs;
  ASSERT_TRUE(certs.ok());
  ServerProcess tls;
  ASSERT_TRUE(tls.Start({"--tls_cert=" + certs.Path("server.pem"),
                         "--tls_key=" + certs.Path("server.key")}));
  EXPECT_TRUE(tls.process().WaitForStderr("(TLS, health", milliseconds(5000)));
  ServerProcess plain;
  ASSERT_TRUE(plain.Start());
  const v1::GazeRequest request =
      MakeRequest(-42.5, 1.25, 120, v1::SYNTHESIS_MODE_PAPER);

  const StreamResult over_tls =
      Synthesize(TlsChannel(tls.port(), certs.Pem("ca.pem")), request);
  ASSERT_TRUE(over_tls.status.ok()) << over_tls.status.error_message();
  const StreamResult over_plain = Synthesize(plain.NewChannel(), request);
  ASSERT_TRUE(over_plain.status.ok());
  EXPECT_GT(over_tls.frames.size(), 100u);
  EXPECT_EQ(Serialized(over_tls), Serialized(over_plain));

  // Plaintext to the TLS port: no call gets through.
  const StreamResult refused = Synthesize(tls.NewChannel(), request);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_TRUE(refused.frames.empty());
  // A client that does not trust the server's CA refuses the server.
  const StreamResult untrusted =
      Synthesize(TlsChannel(tls.port(), certs.Pem("other_ca.pem")), request);
  EXPECT_EQ(untrusted.status.error_code(), grpc::StatusCode::UNAVAILABLE);
}

TEST(TlsTest, MutualTlsServesOnlyClientsWithACertificateFromTheClientCa) {
  TestCertificates certs;
  ASSERT_TRUE(certs.ok());
  ServerProcess server;
  ASSERT_TRUE(server.Start({"--tls_cert=" + certs.Path("server.pem"),
                            "--tls_key=" + certs.Path("server.key"),
                            "--tls_client_ca=" + certs.Path("ca.pem")}));
  EXPECT_TRUE(server.process().WaitForStderr("(mutual TLS, health",
                                             milliseconds(5000)));
  const v1::GazeRequest request = MakeRequest(55, 2, 60);
  const std::string ca = certs.Pem("ca.pem");

  const StreamResult good =
      Synthesize(TlsChannel(server.port(), ca, certs.Pem("client.pem"),
                            certs.Pem("client.key")),
                 request);
  ASSERT_TRUE(good.status.ok()) << good.status.error_message();
  EXPECT_EQ(good.frames.size(), 121u);

  const StreamResult no_cert =
      Synthesize(TlsChannel(server.port(), ca), request);
  EXPECT_EQ(no_cert.status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_TRUE(no_cert.frames.empty());

  const StreamResult stranger =
      Synthesize(TlsChannel(server.port(), ca, certs.Pem("stranger.pem"),
                            certs.Pem("stranger.key")),
                 request);
  EXPECT_EQ(stranger.status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_TRUE(stranger.frames.empty());

  const StreamResult plaintext = Synthesize(server.NewChannel(), request);
  EXPECT_EQ(plaintext.status.error_code(), grpc::StatusCode::UNAVAILABLE);
}

// Under mutual TLS a client is the identity its certificate proves, not
// its address: two certificates from one address have a share each.
TEST(TlsTest, MutualTlsSharesAreByCertificateIdentity) {
  TestCertificates certs;
  ASSERT_TRUE(certs.ok());
  ServerProcess server;
  ASSERT_TRUE(
      server.Start({"--tls_cert=" + certs.Path("server.pem"),
                    "--tls_key=" + certs.Path("server.key"),
                    "--tls_client_ca=" + certs.Path("ca.pem"),
                    "--max_calls_total=4", "--max_calls_per_client=1"}));
  const std::string ca = certs.Pem("ca.pem");
  // The first client holds its one slot with a stream it reads no further
  // (its 64 KiB window, without BDP probing, holds the server).
  auto holder = v1::HeadEyeService::NewStub(
      TlsChannel(server.port(), ca, certs.Pem("client.pem"),
                 certs.Pem("client.key"), /*bdp_probe=*/false));
  grpc::ClientContext context;
  auto reader = holder->Synthesize(&context, MakeRequest(30, 60, 1000));
  v1::HeadEyeFrame frame;
  ASSERT_TRUE(reader->Read(&frame));
  const StreamResult refused =
      Synthesize(TlsChannel(server.port(), ca, certs.Pem("client.pem"),
                            certs.Pem("client.key")),
                 MakeRequest(55, 2, 60));
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.status.error_message(),
              HasSubstr("client x509:headeye-client is at its share"));
  // The second certificate, from the same address, is served.
  const StreamResult other =
      Synthesize(TlsChannel(server.port(), ca, certs.Pem("client2.pem"),
                            certs.Pem("client2.key")),
                 MakeRequest(55, 2, 60));
  ASSERT_TRUE(other.status.ok()) << other.status.error_message();
  EXPECT_EQ(other.frames.size(), 121u);
  context.TryCancel();
  reader->Finish();
}

TEST(TlsTest, BadTlsFlagsNameTheFlag) {
  TestCertificates certs;
  ASSERT_TRUE(certs.ok());
  struct Case {
    std::vector<std::string> flags;
    int exit_code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--tls_cert=" + certs.Path("server.pem")}, 2, "--tls_cert, --tls_key"},
      {{"--tls_client_ca=" + certs.Path("ca.pem")}, 2, "--tls_client_ca"},
      {{"--tls_cert=/nonexistent/cert.pem",
        "--tls_key=" + certs.Path("server.key")},
       1,
       "--tls_cert: cannot read /nonexistent/cert.pem"},
      {{"--tls_cert=" + certs.Path("server.pem"),
        "--tls_key=" + certs.Path("server.ext")},
       2,
       "--tls_key: " + certs.Path("server.ext") + " is not a PEM file"},
      // Certificate and key that do not belong together.
      {{"--tls_cert=" + certs.Path("server.pem"),
        "--tls_key=" + certs.Path("client.key")},
       1,
       "--tls_cert/--tls_key are no matching certificate and key"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv = {HEADEYE_SERVER_PATH,
                                     "--listen=127.0.0.1:0"};
    argv.insert(argv.end(), c.flags.begin(), c.flags.end());
    SubprocessOptions options;
    options.timeout = std::chrono::seconds(20);
    const SubprocessResult result = RunSubprocess(argv, options);
    EXPECT_EQ(result.exit_code, c.exit_code) << result.Describe();
    EXPECT_THAT(result.stderr_text, HasSubstr(c.message));
  }
}

// The CLI's --tls-ca / --tls-cert / --tls-key (the client library's
// RemoteOptions::tls_*): the same bytes as --local over TLS and mutual TLS,
// and bad combinations named by their flag.
TEST(TlsTest, CliOverTlsAndMutualTlsEqualsLocal) {
  TestCertificates certs;
  ASSERT_TRUE(certs.ok());
  ServerProcess tls;
  ASSERT_TRUE(tls.Start({"--tls_cert=" + certs.Path("server.pem"),
                         "--tls_key=" + certs.Path("server.key")}));
  ServerProcess mtls;
  ASSERT_TRUE(mtls.Start({"--tls_cert=" + certs.Path("server.pem"),
                          "--tls_key=" + certs.Path("server.key"),
                          "--tls_client_ca=" + certs.Path("ca.pem")}));
  const std::vector<std::string> request = {
      "--angle=-37.5", "--display-time=1.5", "--fps=90", "--mode=paper"};
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "synth");
    args.insert(args.end(), request.begin(), request.end());
    return RunHeadeye(args);
  };
  const SubprocessResult local = run({"--local"});
  ASSERT_TRUE(local.ok()) << local.Describe();
  const SubprocessResult over_tls =
      run({"--target=" + tls.target(), "--tls-ca=" + certs.Path("ca.pem")});
  ASSERT_TRUE(over_tls.ok()) << over_tls.Describe();
  EXPECT_EQ(over_tls.stdout_text, local.stdout_text);
  const SubprocessResult over_mtls =
      run({"--target=" + mtls.target(), "--tls-ca=" + certs.Path("ca.pem"),
           "--tls-cert=" + certs.Path("client.pem"),
           "--tls-key=" + certs.Path("client.key")});
  ASSERT_TRUE(over_mtls.ok()) << over_mtls.Describe();
  EXPECT_EQ(over_mtls.stdout_text, local.stdout_text);
  // mTLS without a client certificate: refused, exit nonzero, no frames.
  const SubprocessResult no_cert =
      run({"--target=" + mtls.target(), "--tls-ca=" + certs.Path("ca.pem"),
           "--max-retries=0", "--deadline=3s"});
  EXPECT_NE(no_cert.exit_code, 0);
  EXPECT_EQ(no_cert.stdout_text, "");
  const SubprocessResult half =
      run({"--target=" + mtls.target(), "--tls-ca=" + certs.Path("ca.pem"),
           "--tls-cert=" + certs.Path("client.pem")});
  EXPECT_EQ(half.exit_code, 2) << half.Describe();
  EXPECT_THAT(half.stderr_text, HasSubstr("--tls-key"));
  const SubprocessResult missing =
      run({"--target=" + tls.target(), "--tls-ca=/nonexistent/ca.pem"});
  EXPECT_EQ(missing.exit_code, 2) << missing.Describe();
  EXPECT_THAT(missing.stderr_text, HasSubstr("--tls-ca"));
}

// ServerReflectionInfo called with one empty message: OK (or an answer)
// when reflection is served, UNIMPLEMENTED when it is not.
grpc::StatusCode ReflectionCall(const std::shared_ptr<grpc::Channel>& channel) {
  const RawResult result =
      RawUnaryCall(channel,
                   "/grpc.reflection.v1alpha.ServerReflection/"
                   "ServerReflectionInfo",
                   "", milliseconds(5000));
  return result.status.error_code();
}

TEST(ReflectionTest, OffByDefaultAndOnWithReflection) {
  ServerProcess on;
  ASSERT_TRUE(on.Start({"--reflection"}));
  ServerProcess off;
  ASSERT_TRUE(off.Start());
  // (The port file can appear before the start-up line has been read.)
  EXPECT_TRUE(off.process().WaitForStderr("no reflection", milliseconds(5000)));
  EXPECT_NE(ReflectionCall(on.NewChannel()), grpc::StatusCode::UNIMPLEMENTED);
  EXPECT_EQ(ReflectionCall(off.NewChannel()), grpc::StatusCode::UNIMPLEMENTED);
  // The service itself is unaffected.
  EXPECT_TRUE(Synthesize(off.NewChannel(), MakeRequest(55, 2, 60)).status.ok());
}

}  // namespace
}  // namespace headeye::testing
