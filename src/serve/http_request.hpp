#pragma once
// One HTTP/1.1 request read from a connection's bytes as they arrive, within limits: the header
// within `max_header` bytes (else 431), the body within `max_body` bytes whether it comes with a
// Content-Length or in chunks (else 413, decided as soon as a length or a chunk's size shows it,
// so nothing past the limit is kept). Refused too: a malformed request line or header field
// (400), Content-Length beside chunked (400: how requests are smuggled past proxies), another
// transfer encoding (501), another HTTP version (505).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace rarl {

struct HttpRequest {
  std::string method, path, body, authorization;  // path without its query
  bool keep_alive = true;
};

struct HttpLimits {
  size_t max_header, max_body;
};

class HttpRequestReader {
 public:
  enum class Result { more, done, refused };

  // Consumes what it can of `in` (removing it from the front): `done` once a request is whole,
  // `refused` with status() and why(), else `more`.
  Result read(std::string& in, const HttpLimits& limits);

  HttpRequest& request() { return req_; }
  int status() const { return status_; }
  const std::string& why() const { return why_; }
  // The header asked for "100 Continue" before the body is sent.
  bool expects_continue() const { return expect_continue_ && stage_ != Stage::header; }
  // Bytes of this request have come (its deadline runs).
  bool started() const { return stage_ != Stage::header || started_; }
  void mark_started() { started_ = true; }
  void reset() { *this = HttpRequestReader(); }

 private:
  enum class Stage { header, body, chunk_size, chunk_data, chunk_end, trailer, done };

  Result refuse(int status, std::string why);
  Result step(std::string& in, size_t& pos, const HttpLimits& o);
  Result header(std::string_view head, const HttpLimits& o);

  Stage stage_ = Stage::header;
  HttpRequest req_;
  uint64_t length_ = 0;  // the body's, or the current chunk's remainder
  size_t trailer_bytes_ = 0;
  bool expect_continue_ = false, started_ = false;
  int status_ = 0;
  std::string why_;
};

}  // namespace rarl
