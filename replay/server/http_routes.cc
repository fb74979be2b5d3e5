// The HTTP side: a table of routes, each a small function, and the request
// handling around them (authorisation, body limits, errors as JSON).
#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "replay/log/assets.h"
#include "replay/server/http_parse.h"
#include "replay/server/server_impl.h"
#include "retarget/hand_map.h"
#include "twin/atomic_file.h"
#include "twin/robot_config.h"

namespace egotwin::replay {

namespace fs = std::filesystem;
using nlohmann::json;

HttpResponse textResponse(int status, std::string body, std::string content_type) {
  HttpResponse r;
  r.status = status;
  r.body = std::move(body);
  r.content_type = std::move(content_type);
  return r;
}
// Request bytes quoted in a message (a path, a field name) may not be UTF-8:
// replaced by U+FFFD rather than thrown on.
HttpResponse jsonResponse(int status, const json& j) {
  return textResponse(status, j.dump(-1, ' ', false, json::error_handler_t::replace) + "\n", "application/json");
}
HttpResponse errorResponse(int status, const std::string& why) { return jsonResponse(status, {{"error", why}}); }

namespace {

const char* reason(int status) {
  switch (status) {
    case 200: return "OK";
    case 201: return "Created";
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 409: return "Conflict";
    case 413: return "Payload Too Large";
    case 503: return "Service Unavailable";
    case 507: return "Insufficient Storage";
    default: return status < 500 ? "Error" : "Internal Server Error";
  }
}

std::vector<std::string> split(const std::string& path) {
  std::vector<std::string> out;
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    const std::size_t end = slash == std::string::npos ? path.size() : slash;
    out.push_back(path.substr(start, end - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return out;
}

// A pattern "/v1/jobs/{}/artifacts/*": {} is one segment, * the rest (one or more).
bool matches(const std::string& pattern, const std::vector<std::string>& segs, std::vector<std::string>& params) {
  const auto parts = split(pattern);
  params.clear();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i] == "*") {
      if (i >= segs.size()) return false;
      std::string rest;
      for (std::size_t k = i; k < segs.size(); ++k) rest += (k > i ? "/" : "") + segs[k];
      params.push_back(rest);
      return !rest.empty();
    }
    if (i >= segs.size()) return false;
    if (parts[i] == "{}") {
      if (segs[i].empty()) return false;
      params.push_back(segs[i]);
    } else if (parts[i] != segs[i]) {
      return false;
    }
  }
  return parts.size() == segs.size();
}

json parseBody(const std::string& body) {
  try {
    return json::parse(body);
  } catch (const json::parse_error& e) {
    throw RequestError(400, std::string("malformed JSON: ") + e.what());
  }
}


}  // namespace

const Server::Impl::Route Server::Impl::kRoutes[] = {
    {"GET", "/v1/health", &Impl::health},
    {"GET", "/v1/openapi.json", &Impl::openapi},
    {"GET", "/metrics", &Impl::metrics},
    {"GET", "/v1/robots", &Impl::robots},
    {"GET", "/v1/jobs", &Impl::listJobs},
    {"POST", "/v1/jobs", &Impl::submitJob},
    {"GET", "/v1/jobs/{}", &Impl::getJob},
    {"DELETE", "/v1/jobs/{}", &Impl::cancelJob},
    {"GET", "/v1/jobs/{}/artifacts/*", &Impl::getArtifact},
};

HttpResponse Server::Impl::health(const HttpRequest&) {
  json j = {{"status", "ok"}, {"workers", options.workers}, {"streams", streams_open.load()}};
  for (const auto& [state, n] : jobs->countByState()) j["jobs"][state] = n;
  return jsonResponse(200, j);
}

extern const char* const kOpenApiJson;  // openapi.cc, generated from openapi.json

HttpResponse Server::Impl::openapi(const HttpRequest&) { return textResponse(200, kOpenApiJson, "application/json"); }

HttpResponse Server::Impl::metrics(const HttpRequest&) {
  std::ostringstream o;
  o << "# HELP egotwin_jobs Jobs known to the server, by state.\n# TYPE egotwin_jobs gauge\n";
  for (const auto& [state, n] : jobs->countByState()) o << "egotwin_jobs{state=\"" << state << "\"} " << n << "\n";
  o << "# HELP egotwin_jobs_finished_total Jobs finished (done, failed or cancelled) since start.\n"
       "# TYPE egotwin_jobs_finished_total counter\negotwin_jobs_finished_total "
    << jobs->finishedTotal() << "\n";
  o << "# HELP egotwin_http_requests_total HTTP requests answered, by status.\n"
       "# TYPE egotwin_http_requests_total counter\n";
  {
    std::lock_guard<std::mutex> lock(metrics_mutex);
    for (const auto& [code, n] : requests_by_status)
      o << "egotwin_http_requests_total{code=\"" << code << "\"} " << n << "\n";
  }
  o << "# HELP egotwin_stream_sessions Open /v1/stream sessions.\n# TYPE egotwin_stream_sessions gauge\n"
    << "egotwin_stream_sessions " << streams_open << "\n"
    << "# HELP egotwin_stream_samples_answered_total Stream samples answered with targets.\n"
    << "# TYPE egotwin_stream_samples_answered_total counter\negotwin_stream_samples_answered_total "
    << samples_answered << "\n"
    << "# HELP egotwin_stream_samples_dropped_total Stream samples replaced by a newer one before processing.\n"
    << "# TYPE egotwin_stream_samples_dropped_total counter\negotwin_stream_samples_dropped_total "
    << samples_dropped << "\n"
    << "# HELP egotwin_stream_watchdog_total Times a silent stream held its last safe targets.\n"
    << "# TYPE egotwin_stream_watchdog_total counter\negotwin_stream_watchdog_total " << watchdog_trips << "\n"
    << "# HELP egotwin_stream_latency_seconds_sum Receipt-to-answer time of answered samples, summed.\n"
    << "# TYPE egotwin_stream_latency_seconds_sum counter\negotwin_stream_latency_seconds_sum "
    << latency_sum_s.load() << "\n";
  if (front) {
    const FrontDoorCounters& c = front->counters();
    o << "# HELP egotwin_connections_accepted_total Connections the front door accepted.\n"
      << "# TYPE egotwin_connections_accepted_total counter\negotwin_connections_accepted_total " << c.accepted << "\n"
      << "# HELP egotwin_connections_open Connections open at the front door (streams included).\n"
      << "# TYPE egotwin_connections_open gauge\negotwin_connections_open " << c.open_connections << "\n"
      << "# HELP egotwin_connections_dropped_slow_total Connections dropped with their request still incomplete "
         "at its timeout.\n"
      << "# TYPE egotwin_connections_dropped_slow_total counter\negotwin_connections_dropped_slow_total "
      << c.dropped_slow << "\n"
      << "# HELP egotwin_streams_refused_total Stream upgrades refused at the stream cap.\n"
      << "# TYPE egotwin_streams_refused_total counter\negotwin_streams_refused_total " << c.refused_streams << "\n";
  }
  return textResponse(200, o.str(), "text/plain; version=0.0.4");
}

HttpResponse Server::Impl::robots(const HttpRequest&) {
  const std::string assets = findAssetsDir();
  json out = json::array();
  for (const auto& name : twin::listPresets(assets + "/robots")) out.push_back({{"name", name}});
  const json maps = retarget::listHandMaps(assets + "/maps");
  return jsonResponse(200, {{"robots", out}, {"mappings", maps}});
}

HttpResponse Server::Impl::listJobs(const HttpRequest&) { return jsonResponse(200, {{"jobs", jobs->list()}}); }

// A JSON job, or a multipart upload: a "job" part (the JSON without "log")
// and a "log" file part, stored under <data-root>/uploads/<id>/ and named
// there as the job's log.
HttpResponse Server::Impl::submitJob(const HttpRequest& r) {
  if (r.content_type.rfind("multipart/form-data", 0) != 0) return jsonResponse(201, jobs->submit(parseBody(r.body)));
  const FormPart *spec = nullptr, *log = nullptr;
  const auto parts = formParts(r.content_type, r.body);
  for (const auto& p : parts) {
    if (p.name == "job" && !spec) spec = &p;
    else if (p.name == "log" && !log) log = &p;
    else throw RequestError(400, "multipart part '" + p.name + "': expected one 'job' and one 'log'");
  }
  if (!spec || !log) throw RequestError(400, "a multipart upload needs a 'job' part (JSON) and a 'log' file part");
  json request = parseBody(spec->body);
  if (!request.is_object()) throw RequestError(400, "job: expected a JSON object");
  if (request.contains("log") || request.contains("logs"))
    throw RequestError(400, "job: the uploaded file is the log; leave out log and logs");
  // Only a plain file name, with a log's extension, lands on disk.
  const std::string& name = log->filename;
  const bool plain = !name.empty() && name.size() <= 128 && name.front() != '.' &&
                     std::all_of(name.begin(), name.end(), [](char c) {
                       return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
                     });
  const std::string ext = std::filesystem::path(name).extension().string();
  if (!plain || (ext != ".jsonl" && ext != ".csv" && ext != ".hdf5" && ext != ".h5"))
    throw RequestError(400, "log: upload a file named like NAME.jsonl, .csv or .hdf5 (letters, digits, . _ -)");
  static std::atomic<unsigned> counter{0};
  const std::string folder = "uploads/" + std::to_string(std::chrono::system_clock::now().time_since_epoch().count()) +
                             "-" + std::to_string(counter++);
  const std::filesystem::path dir = std::filesystem::path(options.data_root.empty() ? "." : options.data_root) / folder;
  try {
    twin::writeFileAtomically((dir / name).string(), log->body);
  } catch (const std::exception&) {
    // The reason names server paths: the client learns only where it failed.
    throw RequestError(507, "cannot store the upload under the data root's uploads/");
  }
  request["log"] = folder + "/" + name;
  try {
    return jsonResponse(201, jobs->submit(request));
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);  // a refused job keeps no upload
    throw;
  }
}

HttpResponse Server::Impl::getJob(const HttpRequest& r) { return jsonResponse(200, jobs->get(r.params[0])); }

HttpResponse Server::Impl::cancelJob(const HttpRequest& r) { return jsonResponse(200, jobs->cancel(r.params[0])); }

HttpResponse Server::Impl::getArtifact(const HttpRequest& r) {
  HttpResponse out;
  out.file = jobs->artifact(r.params[0], r.params[1]).string();
  return out;
}

bool Server::Impl::authorized(const mg_connection* conn, bool query_token) const {
  if (options.token.empty()) return true;
  // Compared in constant time: the token is the only secret here.
  auto same = [](const char* given, const std::string& expected) {
    const std::size_t n = std::strlen(given);
    unsigned char diff = n != expected.size();
    for (std::size_t i = 0; i < expected.size(); ++i) diff |= (i < n ? given[i] : 0) ^ expected[i];
    return diff == 0;
  };
  if (const char* h = mg_get_header(conn, "Authorization"); h && same(h, "Bearer " + options.token)) return true;
  if (!query_token) return false;
  const mg_request_info* info = mg_get_request_info(conn);
  if (!info || !info->query_string) return false;
  char token[512];
  const int n = mg_get_var(info->query_string, std::strlen(info->query_string), "token", token, sizeof token);
  return n >= 0 && same(token, options.token);
}

void Server::Impl::send(mg_connection* conn, const HttpResponse& r) {
  {
    std::lock_guard<std::mutex> lock(metrics_mutex);
    ++requests_by_status[r.status];
  }
  if (!r.file.empty()) {
    mg_send_file(conn, r.file.c_str());
    return;
  }
  mg_printf(conn,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\nCache-Control: no-store\r\n"
            "Connection: close\r\n\r\n",
            r.status, reason(r.status), r.content_type.c_str(), r.body.size());
  mg_write(conn, r.body.data(), r.body.size());
}

int Server::Impl::handleHttp(mg_connection* conn) {
  const mg_request_info* info = mg_get_request_info(conn);
  HttpRequest req;
  req.method = info->request_method ? info->request_method : "";
  if (const char* type = mg_get_header(conn, "Content-Type")) req.content_type = type;
  // The raw (decoded, not normalised) path: '..' reaches the path checks.
  const std::string path = info->local_uri_raw ? info->local_uri_raw : (info->local_uri ? info->local_uri : "/");
  try {
    if (!authorized(conn)) {
      send(conn, errorResponse(401, "missing or wrong 'Authorization: Bearer' token"));
      return 1;
    }
    if (info->content_length > static_cast<long long>(options.max_body_bytes))
      throw RequestError(413, "request body over " + std::to_string(options.max_body_bytes) + " bytes");
    const auto segs = split(path);
    const Route* found = nullptr;
    bool path_known = false;
    for (const Route& route : kRoutes) {
      std::vector<std::string> params;
      if (!matches(route.pattern, segs, params)) continue;
      path_known = true;
      if (req.method == route.method) {
        found = &route;
        req.params = std::move(params);
        break;
      }
    }
    if (!found) throw RequestError(path_known ? 405 : 404, (path_known ? "method " + req.method + " not allowed on " : "no route ") + path);
    if (req.method == "POST") {
      char buf[8192];
      for (int n; (n = mg_read(conn, buf, sizeof buf)) > 0;) {
        req.body.append(buf, n);
        if (req.body.size() > options.max_body_bytes)
          throw RequestError(413, "request body over " + std::to_string(options.max_body_bytes) + " bytes");
      }
    }
    send(conn, (this->*(found->fn))(req));
  } catch (const RequestError& e) {
    send(conn, errorResponse(e.status, e.what()));
  } catch (const std::exception& e) {
    send(conn, errorResponse(500, e.what()));
  }
  return 1;
}

int onHttp(mg_connection* conn, void* data) { return static_cast<Server::Impl*>(data)->handleHttp(conn); }

}  // namespace egotwin::replay
