#pragma once
// The decision service over HTTP/1.1 (cpp-httplib): every request is carried to
// DecisionService::handle; bodies over `max_body` bytes are 413; with a token, requests without
// `Authorization: Bearer TOKEN` are 401.
#include <functional>
#include <memory>
#include <string>

#include "serve/decision_service.hpp"

namespace rarl {

struct HttpOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (told to on_listening)
  std::string token;  // empty: no authentication
  size_t max_body = 1 << 20;
};

class HttpServer {
 public:
  HttpServer(DecisionService& service, HttpOptions options);
  ~HttpServer();
  // Binds (throws std::runtime_error when it cannot) and returns the port.
  int bind();
  // Serves until stop(); call bind() first.
  void serve();
  void stop();  // from any thread

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rarl
