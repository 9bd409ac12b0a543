#pragma once
// The service over HTTP on a free loopback port, for the life of the object.
#include <thread>

#include "serve/http_server.hpp"

namespace rarl::testing {

struct Serving {
  Serving(DecisionService& service, HttpOptions o) : server(service, any_port(std::move(o))), port(server.bind()), thread([this] { server.serve(); }) {}
  static HttpOptions any_port(HttpOptions o) {
    o.port = 0;
    return o;
  }
  ~Serving() {
    server.stop();
    thread.join();
  }
  HttpServer server;
  int port;
  std::thread thread;
};

}  // namespace rarl::testing
