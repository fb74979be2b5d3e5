#include "replay/server/http_parse.h"

#include <cctype>

#include "replay/server/jobs.h"

namespace egotwin::replay {

namespace {

// RFC 9110, 5.6.2: a token's characters.
bool tokenChar(unsigned char ch) {
  static const std::string kPunct = "!#$%&'*+-.^_`|~";
  return std::isalnum(ch) || (ch != 0 && kPunct.find(static_cast<char>(ch)) != std::string::npos);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

}  // namespace

const std::string* RequestHead::find(const std::string& name) const {
  for (const auto& [n, v] : headers)
    if (n == name) return &v;
  return nullptr;
}

bool parseRequestHead(const std::string& text, RequestHead& h) {
  std::size_t at = text.find("\r\n");
  const std::string line = text.substr(0, at);
  const auto s1 = line.find(' '), s2 = line.rfind(' ');
  if (s1 == std::string::npos || s2 == s1) return false;
  h.method = line.substr(0, s1);
  h.target = line.substr(s1 + 1, s2 - s1 - 1);
  if (line.compare(s2 + 1, 7, "HTTP/1.") != 0 || h.method.empty() || h.target.empty()) return false;
  for (char ch : h.method)
    if (!tokenChar(static_cast<unsigned char>(ch))) return false;
  // The target is visible ASCII (RFC 9112, 3.2); anything else is percent-encoded.
  for (char ch : h.target)
    if (ch < 0x21 || ch > 0x7e) return false;
  h.path = h.target.substr(0, h.target.find('?'));
  while (at != std::string::npos && at + 2 < text.size()) {
    const std::size_t next = text.find("\r\n", at + 2);
    const std::string field = text.substr(at + 2, next == std::string::npos ? std::string::npos : next - at - 2);
    at = next;
    if (field.empty()) break;
    const auto colon = field.find(':');
    if (colon == std::string::npos || colon == 0) return false;
    // Names are tokens; values hold no control bytes but tabs (RFC 9110, 5.1 and 5.5).
    for (std::size_t i = 0; i < colon; ++i)
      if (!tokenChar(static_cast<unsigned char>(field[i]))) return false;
    std::string value = trim(field.substr(colon + 1));
    for (char& ch : value) {
      if (ch == '\t') ch = ' ';  // CivetWeb refuses tabs inside values
      else if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) return false;
    }
    h.headers.emplace_back(lower(field.substr(0, colon)), value);
  }
  return true;
}

std::vector<FormPart> formParts(const std::string& content_type, const std::string& body) {
  const auto b = content_type.find("boundary=");
  if (b == std::string::npos) throw RequestError(400, "multipart/form-data without a boundary");
  std::string boundary = content_type.substr(b + 9);
  if (const auto end = boundary.find(';'); end != std::string::npos) boundary.resize(end);
  if (boundary.size() >= 2 && boundary.front() == '"') boundary = boundary.substr(1, boundary.size() - 2);
  if (boundary.empty()) throw RequestError(400, "multipart/form-data with an empty boundary");
  const std::string delimiter = "--" + boundary;
  std::vector<FormPart> parts;
  std::size_t at = body.find(delimiter);
  if (at == std::string::npos) throw RequestError(400, "multipart body without its boundary");
  for (;;) {
    at += delimiter.size();
    if (body.compare(at, 2, "--") == 0) return parts;  // the closing delimiter
    if (body.compare(at, 2, "\r\n") != 0) throw RequestError(400, "malformed multipart body");
    at += 2;
    const auto head_end = body.find("\r\n\r\n", at);
    const auto next = body.find("\r\n" + delimiter, at);
    if (head_end == std::string::npos || next == std::string::npos || head_end > next)
      throw RequestError(400, "malformed multipart part");
    const std::string head = body.substr(at, head_end - at);
    FormPart part;
    auto quoted = [&](const std::string& key) {
      const auto k = head.find(key + "=\"");
      if (k == std::string::npos) return std::string();
      const auto v = k + key.size() + 2;
      return head.substr(v, head.find('"', v) - v);
    };
    part.name = quoted("name");
    part.filename = quoted("filename");
    part.body = body.substr(head_end + 4, next - head_end - 4);
    parts.push_back(std::move(part));
    at = next + 2;
  }
}

}  // namespace egotwin::replay
