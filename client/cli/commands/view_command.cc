// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/view_command.h"

#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "civetweb.h"
#include "headeye/client/remote.h"
#include "headeye/model/request.h"

namespace headeye::cli {
namespace {

// The longest script the page may send; the strict JSON reader and the
// model bound everything inside it.
constexpr size_t kMaxScriptBytes = 8 << 20;

std::string JsonString(absl::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          absl::StrAppendFormat(&out, "\\u%04x", c);
        } else {
          out.push_back(c);
        }
    }
  }
  out.push_back('"');
  return out;
}

// fps in the header: 17 significant digits give the double back exactly.
std::string JsonNumber(double value) { return absl::StrFormat("%.17g", value); }

bool ReadWholeFile(const std::string& path, std::string* out) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return false;
  out->assign(std::istreambuf_iterator<char>(file), {});
  return !file.bad();
}

bool IsRegularFile(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
}

// A file name the page may ask for: no directories, no dot files.
bool SafeName(absl::string_view name) {
  if (name.empty() || name.front() == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == '.' ||
           c == '-' || c == '_';
  });
}

const char* MimeType(absl::string_view name) {
  if (absl::EndsWith(name, ".html")) return "text/html; charset=utf-8";
  if (absl::EndsWith(name, ".js")) return "text/javascript; charset=utf-8";
  if (absl::EndsWith(name, ".json")) return "application/json";
  if (absl::EndsWith(name, ".css")) return "text/css; charset=utf-8";
  if (absl::EndsWith(name, ".png")) return "image/png";
  return "application/octet-stream";
}

void Send(mg_connection* conn, int code, const char* reason, const char* mime,
          absl::string_view body) {
  mg_printf(conn,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\n"
            "Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\n"
            "\r\n",
            code, reason, mime, body.size());
  mg_write(conn, body.data(), body.size());
}

void SendJson(mg_connection* conn, int code, const char* reason,
              absl::string_view json) {
  Send(conn, code, reason, "application/json", json);
}

// {"error": MESSAGE, "field": PATH} for the page to show (the field path
// is the status payload, "" when the error names none).
std::string ErrorJson(const absl::Status& status) {
  return absl::StrCat("{\"error\":", JsonString(status.message()), ",\"code\":",
                      JsonString(absl::StatusCodeToString(status.code())),
                      ",\"field\":", JsonString(InvalidField(status)), "}");
}

std::string QueryValue(const mg_request_info* request, const char* name) {
  if (request->query_string == nullptr) return "";
  const std::string query = request->query_string;
  std::vector<char> value(query.size() + 1);
  const int n =
      mg_get_var(query.data(), query.size(), name, value.data(), value.size());
  return n < 0 ? "" : std::string(value.data(), n);
}

// Runs `work` on a thread of its own and waits for it. civetweb's workers
// have small stacks (Debian builds it with 100 KiB), too small for the
// model and gRPC; a std::thread has the platform's default.
template <typename Work>
void OnOwnStack(Work work) {
  std::thread thread(work);
  thread.join();
}

class ViewServer {
 public:
  ViewServer(ViewOptions options, CommandEnv env)
      : options_(std::move(options)), env_(std::move(env)) {
    const std::string host =
        options_.listen.substr(0, options_.listen.rfind(':'));
    loopback_ = host == "localhost" || host == "[::1]" ||
                absl::StartsWith(host, "127.");
  }

  static int Handle(mg_connection* conn, void* self) {
    return static_cast<ViewServer*>(self)->Route(conn);
  }

 private:
  int Route(mg_connection* conn) {
    const mg_request_info* request = mg_get_request_info(conn);
    const std::string method = request->request_method;
    const std::string uri = request->local_uri;
    if (!HostAllowed(mg_get_header(conn, "Host"))) {
      Send(conn, 403, "Forbidden", "text/plain",
           "headeye view answers only requests for its loopback address\n");
      return 403;
    }
    if (uri == "/api/script") {
      if (method != "POST") return NotAllowed(conn, "POST");
      return Script(conn, request);
    }
    if (method != "GET") return NotAllowed(conn, "GET");
    if (uri == "/api/models") return Models(conn);
    if (uri == "/api/examples") return Examples(conn);
    if (uri == "/") return File(conn, "index.html");
    if (absl::StartsWith(uri, "/") && SafeName(uri.substr(1))) {
      return File(conn, uri.substr(1));
    }
    Send(conn, 404, "Not Found", "text/plain", "not found\n");
    return 404;
  }

  // On a loopback address, only requests naming a loopback host: a web
  // page elsewhere cannot reach the tool through a DNS name rebound to
  // 127.0.0.1 (its requests carry that name). On another address
  // (--listen 0.0.0.0:PORT) the user chose to serve the network.
  bool HostAllowed(const char* host) const {
    if (!loopback_) return true;
    if (host == nullptr) return false;
    std::string name = host;
    if (!name.empty() && name.front() == '[') {
      name = name.substr(0, name.find(']') + 1);
    } else {
      name = name.substr(0, name.rfind(':'));
    }
    return name == "127.0.0.1" || name == "localhost" || name == "[::1]" ||
           absl::StartsWith(name, "127.");
  }

  int NotAllowed(mg_connection* conn, const char* allow) {
    mg_printf(conn,
              "HTTP/1.1 405 Method Not Allowed\r\nAllow: %s\r\n"
              "Content-Length: 0\r\n\r\n",
              allow);
    return 405;
  }

  // A file of the assets with an ETag (size and modification time), so a
  // browser revalidates instead of fetching again and keeps its compiled
  // code of three.js between page loads (2 MB of JavaScript).
  int File(mg_connection* conn, const std::string& name) {
    const std::string path = absl::StrCat(options_.assets, "/", name);
    struct stat info;
    std::string body;
    if (stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode) ||
        !ReadWholeFile(path, &body)) {
      Send(conn, 404, "Not Found", "text/plain", "not found\n");
      return 404;
    }
    const std::string etag =
        absl::StrFormat("\"%x-%x.%x\"", static_cast<uint64_t>(info.st_size),
                        static_cast<uint64_t>(info.st_mtim.tv_sec),
                        static_cast<uint64_t>(info.st_mtim.tv_nsec));
    const char* match = mg_get_header(conn, "If-None-Match");
    if (match != nullptr && etag == match) {
      mg_printf(conn,
                "HTTP/1.1 304 Not Modified\r\nETag: %s\r\n"
                "Cache-Control: no-cache\r\nContent-Length: 0\r\n\r\n",
                etag.c_str());
      return 304;
    }
    mg_printf(conn,
              "HTTP/1.1 200 OK\r\nContent-Type: %s\r\nContent-Length: %zu\r\n"
              "ETag: %s\r\nCache-Control: no-cache\r\n"
              "X-Content-Type-Options: nosniff\r\n\r\n",
              MimeType(name), body.size(), etag.c_str());
    mg_write(conn, body.data(), body.size());
    return 200;
  }

  // The example scripts: [{"name": FILE, "text": CONTENTS}], by name.
  int Examples(mg_connection* conn) {
    const std::string dir = absl::StrCat(options_.assets, "/examples");
    std::vector<std::string> names;
    if (DIR* d = opendir(dir.c_str())) {
      while (const dirent* entry = readdir(d)) {
        const std::string name = entry->d_name;
        if (SafeName(name) && absl::EndsWith(name, ".json")) {
          names.push_back(name);
        }
      }
      closedir(d);
    }
    std::sort(names.begin(), names.end());
    std::string json = "[";
    for (const std::string& name : names) {
      std::string text;
      if (!ReadWholeFile(absl::StrCat(dir, "/", name), &text)) continue;
      if (json.size() > 1) json += ",";
      absl::StrAppend(&json, "{\"name\":", JsonString(name),
                      ",\"text\":", JsonString(text), "}");
    }
    json += "]";
    SendJson(conn, 200, "OK", json);
    return 200;
  }

  // {"local": bool, "models": [{"name", "sha256", "description"}]}: the
  // server's list (ListModels), or the one model of --local.
  int Models(mg_connection* conn) {
    std::string json = absl::StrCat(
        "{\"local\":", options_.cli.local ? "true" : "false", ",\"models\":[");
    if (options_.cli.local) {
      const std::string name =
          options_.cli.model.empty() ? "paper" : options_.cli.model;
      absl::StrAppend(&json, "{\"name\":", JsonString(name),
                      ",\"sha256\":\"\",\"description\":",
                      JsonString(options_.cli.model.empty()
                                     ? "the built-in tables, in process"
                                     : "the --model file, in process"),
                      "}");
    } else {
      absl::StatusOr<std::vector<client::ModelInfo>> models =
          absl::UnknownError("not run");
      OnOwnStack([&] { models = client::ListModels(options_.cli.remote); });
      if (!models.ok()) {
        SendJson(conn, 502, "Bad Gateway", ErrorJson(models.status()));
        return 502;
      }
      for (size_t i = 0; i < models->size(); ++i) {
        const client::ModelInfo& model = (*models)[i];
        absl::StrAppend(
            &json, i > 0 ? "," : "", "{\"name\":", JsonString(model.name),
            ",\"sha256\":", JsonString(model.content_sha256),
            ",\"description\":", JsonString(model.description), "}");
      }
    }
    json += "]}";
    SendJson(conn, 200, "OK", json);
    return 200;
  }

  // POST /api/script?mode=M&model=NAME with the script's JSON as the body:
  // the frames (EncodeFrames), or 400/502 with ErrorJson.
  int Script(mg_connection* conn, const mg_request_info* request) {
    if (request->content_length < 0 ||
        static_cast<uint64_t>(request->content_length) > kMaxScriptBytes) {
      SendJson(conn, 413, "Payload Too Large",
               ErrorJson(absl::InvalidArgumentError(absl::StrCat(
                   "script: the body must have a Content-Length of at most ",
                   kMaxScriptBytes, " bytes"))));
      return 413;
    }
    std::string body(static_cast<size_t>(request->content_length), '\0');
    size_t got = 0;
    while (got < body.size()) {
      const int n = mg_read(conn, body.data() + got, body.size() - got);
      if (n <= 0) break;
      got += static_cast<size_t>(n);
    }
    body.resize(got);
    absl::StatusOr<std::string> frames = absl::UnknownError("not run");
    OnOwnStack([&] {
      frames = Frames(body, QueryValue(request, "mode"),
                      QueryValue(request, "model"));
    });
    if (!frames.ok()) {
      const bool bad_input =
          frames.status().code() == absl::StatusCode::kInvalidArgument ||
          frames.status().code() == absl::StatusCode::kNotFound ||
          frames.status().code() == absl::StatusCode::kOutOfRange;
      SendJson(conn, bad_input ? 400 : 502,
               bad_input ? "Bad Request" : "Bad Gateway",
               ErrorJson(frames.status()));
      return bad_input ? 400 : 502;
    }
    Send(conn, 200, "OK", "application/octet-stream", *frames);
    return 200;
  }

  absl::StatusOr<std::string> Frames(const std::string& json,
                                     const std::string& mode,
                                     const std::string& model) {
    CliOptions cli = options_.cli;
    // Remotely the page picks one of the server's models; locally there is
    // only the --model file (or the built-in tables).
    if (!cli.local && !model.empty()) cli.model = model;
    ScriptOverrides overrides;
    if (!mode.empty()) {
      absl::StatusOr<SynthesisMode> parsed = ParseMode(mode);
      if (!parsed.ok()) return parsed.status();
      overrides.mode = *parsed;
    }
    absl::StatusOr<ModelChoice> choice = ResolveModel(cli);
    if (!choice.ok()) return choice.status();
    absl::StatusOr<ClipInput> clip = ParseScriptClip(json, overrides, *choice);
    if (!clip.ok()) return clip.status();
    absl::StatusOr<std::unique_ptr<Client>> client =
        env_.make_client(cli, *choice);
    if (!client.ok()) return WithFlag(client.status());
    std::vector<Frame> frames;
    absl::Status streamed =
        StreamClip(**client, *clip, [&frames](const Frame& frame) {
          frames.push_back(frame);
          return absl::OkStatus();
        });
    if (!streamed.ok()) {
      return cli.local ? streamed
                       : WithTlsHint(streamed, !cli.remote.tls_ca.empty());
    }
    return EncodeFrames(frames, *clip);
  }

  const ViewOptions options_;
  const CommandEnv env_;
  bool loopback_ = true;
};

}  // namespace

absl::StatusOr<ViewOptions> ViewOptionsFrom(const CliOptions& options) {
  ViewOptions view;
  view.cli = options;
  // The other commands' tuning flags are theirs to refuse; like the
  // other clip commands, view takes only its own.
  for (const auto& [flag, text] : options.tuning) {
    if (flag == "listen") {
      view.listen = text;
    } else if (flag == "assets") {
      view.assets = text;
    }
  }
  if (view.listen.empty()) {
    return absl::InvalidArgumentError(
        "--listen: expected HOST:PORT, e.g. 127.0.0.1:8080");
  }
  if (view.assets.empty()) view.assets = DefaultViewAssetsDir();
  for (const char* file : {"index.html", "viewer.js", "three.module.js"}) {
    if (!IsRegularFile(absl::StrCat(view.assets, "/", file))) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--assets: ", view.assets.empty() ? "(none found)" : view.assets,
          " has no ", file,
          "; the page's files are installed with headeye (share/headeye/view; "
          "three.js comes from tools/node_modules, which scripts/setup.sh "
          "installs, at build time)"));
    }
  }
  return view;
}

std::string DefaultViewAssetsDir() {
  std::vector<char> path(4096);
  const ssize_t n = readlink("/proc/self/exe", path.data(), path.size() - 1);
  if (n <= 0) return "";
  std::string exe(path.data(), static_cast<size_t>(n));
  const size_t slash = exe.rfind('/');
  if (slash == std::string::npos) return "";
  return absl::StrCat(exe.substr(0, slash), "/", HEADEYE_VIEW_ASSETS_RELATIVE);
}

std::string EncodeFrames(const std::vector<Frame>& frames,
                         const ClipInput& clip) {
  struct Field {
    const char* name;
    double (*get)(const Frame&);
  };
  static constexpr Field kFields[] = {
      {"index", [](const Frame& f) { return static_cast<double>(f.index); }},
      {"time_s", [](const Frame& f) { return f.time_s; }},
      {"head_yaw_deg", [](const Frame& f) { return f.head_yaw_deg; }},
      {"eye_yaw_deg", [](const Frame& f) { return f.eye_yaw_deg; }},
      {"gaze_yaw_deg", [](const Frame& f) { return f.gaze_yaw_deg; }},
      {"eye_phase",
       [](const Frame& f) { return static_cast<double>(f.eye_phase); }},
      {"head_phase",
       [](const Frame& f) { return static_cast<double>(f.head_phase); }},
      {"head_pitch_deg", [](const Frame& f) { return f.head_pitch_deg; }},
      {"eye_pitch_deg", [](const Frame& f) { return f.eye_pitch_deg; }},
      {"gaze_pitch_deg", [](const Frame& f) { return f.gaze_pitch_deg; }},
      {"eyelid_closure", [](const Frame& f) { return f.eyelid_closure; }},
      {"target_index",
       [](const Frame& f) { return static_cast<double>(f.target_index); }},
      {"left_eye_yaw_deg", [](const Frame& f) { return f.left_eye_yaw_deg; }},
      {"right_eye_yaw_deg", [](const Frame& f) { return f.right_eye_yaw_deg; }},
      {"left_eye_pitch_deg",
       [](const Frame& f) { return f.left_eye_pitch_deg; }},
      {"right_eye_pitch_deg",
       [](const Frame& f) { return f.right_eye_pitch_deg; }},
      {"target_yaw_deg", [](const Frame& f) { return f.target_yaw_deg; }},
      {"target_pitch_deg", [](const Frame& f) { return f.target_pitch_deg; }},
      {"fixation_distance_m",
       [](const Frame& f) { return f.fixation_distance_m; }},
      {"upper_lid_deg", [](const Frame& f) { return f.upper_lid_deg; }},
  };
  std::string header = absl::StrCat(
      "{\"count\":", frames.size(), ",\"fps\":", JsonNumber(clip.info.fps),
      ",\"first_frame\":", clip.start_frame, ",\"fields\":[");
  for (size_t i = 0; i < std::size(kFields); ++i) {
    absl::StrAppend(&header, i > 0 ? "," : "", "\"", kFields[i].name, "\"");
  }
  absl::StrAppend(&header, "],\"eye_phases\":[");
  for (EyePhase p : {EyePhase::kLatency, EyePhase::kSaccade, EyePhase::kVor,
                     EyePhase::kFixation}) {
    absl::StrAppend(&header, p == EyePhase::kLatency ? "" : ",",
                    JsonString(std::string(EyePhaseName(p))));
  }
  absl::StrAppend(&header, "],\"head_phases\":[");
  for (HeadPhase p :
       {HeadPhase::kLatency, HeadPhase::kMovement, HeadPhase::kHold}) {
    absl::StrAppend(&header, p == HeadPhase::kLatency ? "" : ",",
                    JsonString(std::string(HeadPhaseName(p))));
  }
  absl::StrAppend(&header, "]}");
  while ((8 + header.size()) % 8 != 0) header.push_back(' ');
  std::string out = "HEF1";
  const uint32_t length = static_cast<uint32_t>(header.size());
  for (int shift = 0; shift < 32; shift += 8) {
    out.push_back(static_cast<char>((length >> shift) & 0xff));
  }
  out += header;
  out.reserve(out.size() + std::size(kFields) * frames.size() * 8);
  for (const Field& field : kFields) {
    for (const Frame& frame : frames) {
      uint64_t bits;
      const double value = field.get(frame);
      std::memcpy(&bits, &value, sizeof(bits));
      for (int shift = 0; shift < 64; shift += 8) {
        out.push_back(static_cast<char>((bits >> shift) & 0xff));
      }
    }
  }
  return out;
}

absl::Status RunView(const ViewOptions& options, const CommandEnv& env) {
  static const bool initialised = [] {
    mg_init_library(0);
    return true;
  }();
  (void)initialised;
  // The signals the server stops on are taken by sigwait below; civetweb's
  // threads, started after this, inherit the mask and never see them.
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);
  ViewServer server(options, env);
  const char* mg_options[] = {"listening_ports",
                              options.listen.c_str(),
                              "num_threads",
                              "4",
                              "request_timeout_ms",
                              "60000",
                              "enable_keep_alive",
                              "yes",
                              nullptr};
  mg_callbacks callbacks;
  std::memset(&callbacks, 0, sizeof(callbacks));
  callbacks.log_message = [](const ::mg_connection*, const char*) { return 1; };
  mg_context* context = mg_start(&callbacks, nullptr, mg_options);
  if (context == nullptr) {
    return absl::UnavailableError(
        absl::StrCat("--listen: cannot listen on ", options.listen,
                     " (address in use, or not an address of this machine)"));
  }
  mg_set_request_handler(context, "/", &ViewServer::Handle, &server);
  mg_server_port ports[4];
  const int n = mg_get_server_ports(context, 4, ports);
  if (n < 1) {
    mg_stop(context);
    return absl::UnavailableError(
        absl::StrCat("--listen: no port bound for ", options.listen));
  }
  std::string host = options.listen.substr(0, options.listen.rfind(':'));
  if (host.empty() || options.listen.find(':') == std::string::npos) {
    host = "127.0.0.1";
  }
  *env.err << "headeye view: serving http://" << host << ":" << ports[0].port
           << "/ ("
           << (options.cli.local ? "--local" : options.cli.remote.target)
           << "); Ctrl-C stops it" << std::endl;
  int signal = 0;
  sigwait(&stop, &signal);
  mg_stop(context);
  return absl::OkStatus();
}

int ViewCommand(const CliOptions& options, const CommandEnv& env) {
  absl::StatusOr<ViewOptions> view = ViewOptionsFrom(options);
  if (!view.ok()) return ReportError(view.status(), *env.err);
  // The model is resolved once up front so that a bad --model fails at
  // start, not on the page's first request.
  absl::StatusOr<ModelChoice> model = ResolveModel(options);
  if (!model.ok()) return ReportError(model.status(), *env.err);
  const absl::Status status = RunView(*view, env);
  return status.ok() ? kExitOk : ReportError(status, *env.err);
}

}  // namespace headeye::cli
