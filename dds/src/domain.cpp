#include "sonopath/dds/domain.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>

#include "sonopath/core/error.hpp"

namespace sonopath::dds {

namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

std::string opensslError() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "";
  char text[256];
  ERR_error_string_n(e, text, sizeof text);
  return std::string(": ") + text;
}

// The checks Cyclone's plugins make, made first so that the error names the file and what is wrong with it.
class Checker {
 public:
  Checker(std::string where) : where_(std::move(where)) {}
  [[noreturn]] void fail(const std::filesystem::path& file, const std::string& why) const {
    throw ConfigError(where_ + ": " + file.string() + ": " + why);
  }
  X509Ptr certificate(const std::filesystem::path& file) const {
    Bio in(BIO_new_file(file.c_str(), "r"));
    X509Ptr c(in ? PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr) : nullptr);
    if (!c) fail(file, "not a PEM certificate" + opensslError());
    return c;
  }
  void withinValidity(const std::filesystem::path& file, const X509* c) const {
    if (X509_cmp_current_time(X509_get0_notBefore(c)) >= 0) fail(file, "not valid yet");
    if (X509_cmp_current_time(X509_get0_notAfter(c)) <= 0)
      fail(file, "expired (scripts/make-keystore.sh --renew makes a new one)");
  }
  // `c` signed by `ca` (and both within their validity).
  void signedBy(const std::filesystem::path& file, X509* c, X509* ca,
                const std::filesystem::path& ca_file) const {
    Store store(X509_STORE_new());
    StoreContext ctx(X509_STORE_CTX_new());
    X509_STORE_add_cert(store.get(), ca);
    X509_STORE_CTX_init(ctx.get(), store.get(), c, nullptr);
    if (X509_verify_cert(ctx.get()) != 1)
      fail(file, std::string("not signed by ") + ca_file.filename().string() + " (" +
                     X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
  }
  void keyMatches(const std::filesystem::path& file, X509* c) const {
    Bio in(BIO_new_file(file.c_str(), "r"));
    Key k(in ? PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, nullptr) : nullptr);
    if (!k) fail(file, "not a PEM private key" + opensslError());
    if (X509_check_private_key(c, k.get()) != 1) fail(file, "not the key of cert.pem");
  }
  // An S/MIME document signed by `ca`; returns its content.
  std::string signedDocument(const std::filesystem::path& file, X509* ca,
                             const std::filesystem::path& ca_file) const {
    Bio in(BIO_new_file(file.c_str(), "r"));
    BIO* content = nullptr;
    Pkcs7 p7(in ? SMIME_read_PKCS7(in.get(), &content) : nullptr);
    const Bio content_owner(content);
    if (!p7) fail(file, "not an S/MIME signed document" + opensslError());
    Store store(X509_STORE_new());
    X509_STORE_add_cert(store.get(), ca);
    Bio out(BIO_new(BIO_s_mem()));
    // The documents are signed by the CA itself: no chain to build past it, no purpose to check.
    if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT | PKCS7_NOCHAIN) != 1)
      fail(file, "its signature does not verify against " + ca_file.filename().string() +
                     " (tampered with, or signed by another CA)" + opensslError());
    char* data = nullptr;
    const long n = BIO_get_mem_data(out.get(), &data);
    return std::string(data, static_cast<std::size_t>(n));
  }

 private:
  std::string where_;
};

// The permissions' <not_after> (UTC, YYYY-MM-DDThh:mm:ss), when it has one.
void permissionsCurrent(const Checker& check, const std::filesystem::path& file, const std::string& xml) {
  const auto at = xml.find("<not_after>");
  if (at == std::string::npos) return;
  std::tm t{};
  std::istringstream in(xml.substr(at + 11, 19));
  in >> std::get_time(&t, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) check.fail(file, "its <not_after> is not a date");
  if (timegm(&t) <= std::time(nullptr)) check.fail(file, "its grant expired (<not_after>)");
}

}  // namespace

Enclave Enclave::open(const std::filesystem::path& keystore, const std::string& name) {
  const auto where = "security keystore " + keystore.string();
  if (name.empty() || name.front() != '/' || name.find("..") != std::string::npos)
    throw ConfigError(where + ": enclave '" + name +
                      "': expected an absolute name such as /sonopath/control");
  if (!std::filesystem::is_directory(keystore))
    throw ConfigError(where + ": not a directory (scripts/make-keystore.sh makes one)");
  Enclave e;
  e.name_ = name;
  e.dir_ = keystore / "enclaves" / name.substr(1);
  for (const auto& file : {e.identityCa(), e.certificate(), e.privateKey(), e.permissionsCa(), e.governance(),
                           e.permissions()}) {
    std::ifstream in(file);
    if (!in || in.peek() == std::ifstream::traits_type::eof())
      throw ConfigError(where + ": enclave " + name + ": " + file.string() +
                        " is missing, unreadable or empty");
  }
  const Checker check(where + ": enclave " + name);
  const X509Ptr identity_ca = check.certificate(e.identityCa()), cert = check.certificate(e.certificate()),
                permissions_ca = check.certificate(e.permissionsCa());
  check.withinValidity(e.identityCa(), identity_ca.get());
  check.withinValidity(e.certificate(), cert.get());
  check.withinValidity(e.permissionsCa(), permissions_ca.get());
  check.signedBy(e.certificate(), cert.get(), identity_ca.get(), e.identityCa());
  check.keyMatches(e.privateKey(), cert.get());
  (void)check.signedDocument(e.governance(), permissions_ca.get(), e.permissionsCa());
  permissionsCurrent(check, e.permissions(),
                     check.signedDocument(e.permissions(), permissions_ca.get(), e.permissionsCa()));
  return e;
}

}  // namespace sonopath::dds
