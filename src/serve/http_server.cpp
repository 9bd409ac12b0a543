#include "serve/http_server.hpp"

#include <httplib.h>

#include <stdexcept>

namespace rarl {

struct HttpServer::Impl {
  Impl(DecisionService& s, HttpOptions o) : service(s), options(std::move(o)) {}
  DecisionService& service;
  HttpOptions options;
  httplib::Server server;

  void carry(const httplib::Request& req, httplib::Response& res) {
    if (!options.token.empty() && req.get_header_value("Authorization") != "Bearer " + options.token) {
      res.status = 401;
      res.set_content(R"({"error":"a token is required: Authorization: Bearer TOKEN"})", "application/json");
      service.count_refused(401, 0.0);
      return;
    }
    const ServiceReply r = service.handle(req.method, req.path, req.body);
    res.status = r.status;
    res.set_content(r.body, r.content_type);
  }
};

HttpServer::HttpServer(DecisionService& service, HttpOptions options)
    : impl_(std::make_unique<Impl>(service, std::move(options))) {
  auto& s = impl_->server;
  s.set_payload_max_length(impl_->options.max_body);
  // Small replies on kept-alive connections: without this, Nagle's algorithm and delayed ACKs
  // hold each one back by up to 40 ms.
  s.set_tcp_nodelay(true);
  // A cell controller keeps its connection: many requests on it (httplib's default closes it
  // after 5), and threads for many such connections at once (each holds one while open).
  s.set_keep_alive_max_count(100000);
  s.new_task_queue = [] { return new httplib::ThreadPool(64); };
  const auto handler = [this](const httplib::Request& req, httplib::Response& res) { impl_->carry(req, res); };
  s.Get(".*", handler);
  s.Post(".*", handler);
  s.Delete(".*", handler);
  s.Put(".*", handler);
  // Errors httplib answers itself (413 for a body over the limit, 400 for a broken request)
  // get a JSON body too.
  s.set_error_handler([this](const httplib::Request&, httplib::Response& res) {
    // (It is called for the service's own errors too, which already have a body.)
    if (!res.body.empty()) return;
    impl_->service.count_refused(res.status, 0.0);
    res.set_content(res.status == 413 ? R"({"error":"the body is over the limit"})" : R"({"error":"bad request"})",
                    "application/json");
  });
}

HttpServer::~HttpServer() = default;

int HttpServer::bind() {
  auto& s = impl_->server;
  const int port = impl_->options.port == 0 ? s.bind_to_any_port(impl_->options.host)
                                            : (s.bind_to_port(impl_->options.host, impl_->options.port) ? impl_->options.port : -1);
  if (port < 0) throw std::runtime_error("cannot listen on " + impl_->options.host + ":" + std::to_string(impl_->options.port));
  return port;
}

void HttpServer::serve() { impl_->server.listen_after_bind(); }

void HttpServer::stop() { impl_->server.stop(); }

}  // namespace rarl
