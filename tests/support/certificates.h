// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Test certificates made with openssl in a temporary directory: a CA
// ("ca"), a server certificate for 127.0.0.1 and localhost signed by it
// ("server"), two client certificates signed by it ("client", "client2"),
// and a client certificate from a CA the server does not trust
// ("stranger", from "other_ca"). Path("server.pem"), Path("server.key") and
// so on name the files; Pem() reads one.

#ifndef HEADEYE_TESTS_SUPPORT_CERTIFICATES_H_
#define HEADEYE_TESTS_SUPPORT_CERTIFICATES_H_

#include <fstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace headeye::testing {

// Runs openssl; fails the test with its output when it fails.
inline bool OpenSsl(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"openssl"};
  argv.insert(argv.end(), args.begin(), args.end());
  const SubprocessResult result = RunSubprocess(argv);
  EXPECT_TRUE(result.ok()) << result.Describe();
  return result.ok();
}

class TestCertificates {
 public:
  TestCertificates() {
    ok_ = MakeCa("ca") && MakeCa("other_ca") &&
          MakeSigned("server", "ca", "headeye-server",
                     "subjectAltName=IP:127.0.0.1,DNS:localhost") &&
          MakeSigned("client", "ca", "headeye-client", "") &&
          MakeSigned("client2", "ca", "headeye-client-2", "") &&
          MakeSigned("stranger", "other_ca", "stranger", "");
  }
  bool ok() const { return ok_; }
  std::string Path(const std::string& name) const { return dir_.File(name); }
  std::string Pem(const std::string& name) const {
    return ReadFile(Path(name));
  }

 private:
  bool MakeCa(const std::string& name) {
    return OpenSsl({"req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout",
                    Path(name + ".key"), "-out", Path(name + ".pem"), "-days",
                    "2", "-subj", "/CN=" + name + " test CA"});
  }
  bool MakeSigned(const std::string& name, const std::string& ca,
                  const std::string& cn, const std::string& extension) {
    if (!OpenSsl({"req", "-newkey", "rsa:2048", "-nodes", "-keyout",
                  Path(name + ".key"), "-out", Path(name + ".csr"), "-subj",
                  "/CN=" + cn})) {
      return false;
    }
    std::vector<std::string> sign = {"x509",
                                     "-req",
                                     "-in",
                                     Path(name + ".csr"),
                                     "-CA",
                                     Path(ca + ".pem"),
                                     "-CAkey",
                                     Path(ca + ".key"),
                                     "-CAcreateserial",
                                     "-out",
                                     Path(name + ".pem"),
                                     "-days",
                                     "2"};
    if (!extension.empty()) {
      std::ofstream(Path(name + ".ext")) << extension << "\n";
      sign.insert(sign.end(), {"-extfile", Path(name + ".ext")});
    }
    return OpenSsl(sign);
  }

  TempDir dir_;
  bool ok_ = false;
};

}  // namespace headeye::testing

#endif  // HEADEYE_TESTS_SUPPORT_CERTIFICATES_H_
