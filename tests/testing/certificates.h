// X.509 certificates made in code for TLS tests: a CA, certificates it
// signs, self-signed ones, expired ones. RSA 2048, SHA-256, PEM.
#ifndef HYSELAM_TESTS_TESTING_CERTIFICATES_H_
#define HYSELAM_TESTS_TESTING_CERTIFICATES_H_

#include <string>

namespace hyselam::testing {

struct Certificate {
  std::string cert_pem;
  std::string key_pem;
};

struct CertificateSpec {
  std::string common_name = "localhost";
  // Valid from now + `valid_from_days` to now + `valid_until_days`.
  int valid_from_days = -1;
  int valid_until_days = 30;
  bool is_ca = false;
  // subjectAltName DNS:localhost, IP:127.0.0.1 (for a server).
  bool loopback_names = true;
};

// Signed by `issuer`, or self-signed when `issuer` is null.
Certificate MakeCertificate(const CertificateSpec& spec, const Certificate* issuer = nullptr);

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_TESTING_CERTIFICATES_H_
