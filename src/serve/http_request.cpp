#include "serve/http_request.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include <fmt/format.h>

namespace rarl {
namespace {

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool contains_token(std::string_view list, std::string_view token) {
  for (size_t i = 0; i <= list.size();) {
    const size_t end = std::min(list.find(',', i), list.size());
    if (iequals(trimmed(list.substr(i, end - i)), token)) return true;
    i = end + 1;
  }
  return false;
}

}  // namespace

HttpRequestReader::Result HttpRequestReader::read(std::string& in, const HttpLimits& o) {
  Result r = Result::more;
  size_t pos = 0;
  while (r == Result::more) {
    const size_t before = pos;
    r = step(in, pos, o);
    if (r == Result::more && pos == before) break;  // needs bytes that have not come
  }
  in.erase(0, pos);
  return r;
}

HttpRequestReader::Result HttpRequestReader::refuse(int status, std::string why) {
  status_ = status;
  why_ = std::move(why);
  return Result::refused;
}

HttpRequestReader::Result HttpRequestReader::step(std::string& in, size_t& pos, const HttpLimits& o) {
  switch (stage_) {
    case Stage::header: {
      const size_t end = in.find("\r\n\r\n", pos);
      if (end == std::string::npos) {
        if (in.size() - pos > o.max_header) return refuse(431, fmt::format("the request's header is over {} bytes", o.max_header));
        return Result::more;
      }
      if (end - pos > o.max_header) return refuse(431, fmt::format("the request's header is over {} bytes", o.max_header));
      const std::string_view head(in.data() + pos, end - pos);
      pos = end + 4;
      return header(head, o);
    }
    case Stage::body: {
      if (in.size() - pos < length_) return Result::more;
      req_.body.assign(in, pos, length_);
      pos += length_;
      stage_ = Stage::done;
      return Result::done;
    }
    case Stage::chunk_size: {
      const size_t end = in.find("\r\n", pos);
      if (end == std::string::npos) return in.size() - pos > 1024 ? refuse(400, "a chunk's size line is too long") : Result::more;
      const std::string_view line(in.data() + pos, end - pos);
      const std::string_view digits = trimmed(line.substr(0, line.find(';')));
      if (digits.empty()) return refuse(400, "a chunk's size is not hexadecimal");
      if (digits.size() > 15) return refuse(413, fmt::format("the body is over {} bytes", o.max_body));
      uint64_t size = 0;
      for (char c : digits) {
        const int v = std::isdigit(static_cast<unsigned char>(c)) ? c - '0'
                      : (c >= 'a' && c <= 'f')                     ? c - 'a' + 10
                      : (c >= 'A' && c <= 'F')                     ? c - 'A' + 10
                                                                   : -1;
        if (v < 0) return refuse(400, "a chunk's size is not hexadecimal");
        size = size * 16 + static_cast<uint64_t>(v);
      }
      pos = end + 2;
      if (size == 0) {
        stage_ = Stage::trailer;
      } else {
        if (req_.body.size() + size > o.max_body) return refuse(413, fmt::format("the body is over {} bytes", o.max_body));
        length_ = size;
        stage_ = Stage::chunk_data;
      }
      return Result::more;
    }
    case Stage::chunk_data: {
      const size_t take = std::min<size_t>(length_, in.size() - pos);
      req_.body.append(in, pos, take);
      pos += take;
      length_ -= take;
      if (length_ == 0) stage_ = Stage::chunk_end;
      return Result::more;
    }
    case Stage::chunk_end: {
      if (in.size() - pos < 2) return Result::more;
      if (in.compare(pos, 2, "\r\n") != 0) return refuse(400, "a chunk does not end in CRLF");
      pos += 2;
      stage_ = Stage::chunk_size;
      return Result::more;
    }
    case Stage::trailer: {
      const size_t end = in.find("\r\n", pos);
      if (end == std::string::npos) return in.size() - pos > o.max_header ? refuse(431, "the trailer is too long") : Result::more;
      trailer_bytes_ += end - pos + 2;
      if (trailer_bytes_ > o.max_header) return refuse(431, "the trailer is too long");
      const bool last = end == pos;
      pos = end + 2;
      if (!last) return Result::more;
      stage_ = Stage::done;
      return Result::done;
    }
    case Stage::done: break;
  }
  return Result::done;
}

HttpRequestReader::Result HttpRequestReader::header(std::string_view head, const HttpLimits& o) {
  size_t line_end = head.find("\r\n");
  const std::string_view first = head.substr(0, line_end);
  const size_t a = first.find(' '), b = first.rfind(' ');
  if (a == std::string_view::npos || a == b) return refuse(400, "the request line is not METHOD PATH HTTP/1.1");
  req_.method = std::string(first.substr(0, a));
  const std::string_view target = first.substr(a + 1, b - a - 1), version = first.substr(b + 1);
  for (char c : req_.method)
    if (c < 'A' || c > 'Z') return refuse(400, "the request's method is not a word in capitals");
  if (target.empty() || target.front() != '/') return refuse(400, "the request's path does not begin with /");
  req_.path = std::string(target.substr(0, target.find('?')));
  if (version == "HTTP/1.0") req_.keep_alive = false;
  else if (version != "HTTP/1.1") return version.rfind("HTTP/", 0) == 0 ? refuse(505, "use HTTP/1.1") : refuse(400, "the request line is not METHOD PATH HTTP/1.1");
  bool has_length = false, chunked = false;
  int count = 0;
  while (line_end != std::string_view::npos) {
    const size_t start = line_end + 2;
    line_end = head.find("\r\n", start);
    const std::string_view line = head.substr(start, line_end == std::string_view::npos ? std::string_view::npos : line_end - start);
    if (++count > 100) return refuse(431, "the request has over 100 header fields");
    const size_t colon = line.find(':');
    if (colon == std::string_view::npos || colon == 0 || line.substr(0, colon).find_first_of(" \t") != std::string_view::npos)
      return refuse(400, "a header field is not NAME: VALUE");
    const std::string_view name = line.substr(0, colon), value = trimmed(line.substr(colon + 1));
    if (iequals(name, "Content-Length")) {
      if (value.empty() || value.size() > 18 || value.find_first_not_of("0123456789") != std::string_view::npos)
        return refuse(400, "Content-Length is not a number");
      const uint64_t n = std::stoull(std::string(value));
      if (has_length && n != length_) return refuse(400, "two different Content-Lengths");
      has_length = true;
      length_ = n;
    } else if (iequals(name, "Transfer-Encoding")) {
      if (!iequals(value, "chunked")) return refuse(501, "the only transfer encoding taken is chunked");
      chunked = true;
    } else if (iequals(name, "Connection")) {
      if (contains_token(value, "close")) req_.keep_alive = false;
      else if (contains_token(value, "keep-alive")) req_.keep_alive = true;
    } else if (iequals(name, "Expect")) {
      if (!iequals(value, "100-continue")) return refuse(400, "the only expectation taken is 100-continue");
      expect_continue_ = true;
    } else if (iequals(name, "Authorization")) {
      req_.authorization = std::string(value);
    }
  }
  // Both at once is how requests are smuggled past proxies: refused.
  if (has_length && chunked) return refuse(400, "Content-Length and Transfer-Encoding: chunked at once");
  if (chunked) {
    stage_ = Stage::chunk_size;
    return Result::more;
  }
  if (length_ > o.max_body) return refuse(413, fmt::format("the body is over {} bytes", o.max_body));
  stage_ = length_ > 0 ? Stage::body : Stage::done;
  return length_ > 0 ? Result::more : Result::done;
}

}  // namespace rarl
