// The server's own HTTP parsing, kept apart so that it can be fuzzed
// (tests/fuzz): request heads as the front door reads them, and
// multipart/form-data bodies (RFC 7578) as job uploads arrive.
//
// Ports: in  bytes from a client; out a RequestHead, or FormParts;
//        false or RequestError (400) on malformed input, never a crash.
// Called by replay/server/front_door.cc and http_routes.cc.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace egotwin::replay {

// A request head, as far as the front door reads it.
struct RequestHead {
  std::string method, target, path;                           // path: the target without its query
  std::vector<std::pair<std::string, std::string>> headers;  // names lower-case, values trimmed
  const std::string* find(const std::string& name) const;
};

// Parses a head ending in CRLF CRLF. False when it is not HTTP/1.x: a bad
// request line, a target that is not visible ASCII (RFC 9112, 3.2), a field
// that is not `token: value`, or a value with control bytes. Tabs inside
// values become spaces (CivetWeb refuses them).
bool parseRequestHead(const std::string& text, RequestHead& head);

struct FormPart {
  std::string name, filename, body;
};

// The parts of a multipart/form-data body, each with its Content-Disposition
// name and filename. Throws RequestError (replay/server/jobs.h) 400 when malformed.
std::vector<FormPart> formParts(const std::string& content_type, const std::string& body);

}  // namespace egotwin::replay
