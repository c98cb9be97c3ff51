#pragma once
// `sslrl serve`: the viewer's HTTP server (cpp-httplib). It serves only the embedded page,
// the live session, and the run and record directories it was given; docs/viewer.md lists
// the endpoints.
//
// Safety: binds to 127.0.0.1 unless told otherwise; any path with ".." is refused (400);
// recordings are served by a plain file name from the records directory only; request bodies
// are capped (413 above max_body bytes); at most max_live_clients live streams (503 beyond);
// a slow client's stream drops frames in its own queue (FrameHub) instead of stalling the
// simulator.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "web/frame_hub.hpp"
#include "web/live_session.hpp"
#include "web/policy.hpp"

namespace sslrl::web {

// A run directory of `sslrl train` (model.sslrl, metrics.csv, eval.json), re-read on every
// request so the dashboard follows a training that is still running.
struct RunSource {
  std::filesystem::path dir;
  ViewerExperiment experiment;     // the run's config.toml, or the default experiment
};

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                 // 0: any free port (bind() returns it)
  std::optional<RunSource> run;
  std::optional<std::filesystem::path> records;  // from sslrl eval --record DIR
  std::size_t max_body = 4096;     // bytes of a request body
  int http_threads = 80;           // worker threads: each live stream and each kept-alive
                                   // connection holds one
};

class ViewerServer {
 public:
  ViewerServer(ServerOptions options, LiveSession& live, FrameHub& hub);
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  // Binds the socket; returns the port, or throws std::runtime_error saying why not.
  int bind();
  // Serves until stop(); returns false if the server failed.
  bool listen();
  // From any thread: ends the live streams and makes listen() return.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Parses metrics.csv (a header line, then rows of numbers) into {columns: [...], rows:
// [[...], ...]}; a row that is not complete (training writing it) is left out.
nlohmann::json metrics_csv_to_json(std::string_view csv);

// True for a plain file name a records request may name: letters, digits, '_', '-', '.',
// ending in ".json", no "..", at most 128 characters.
bool is_safe_record_name(std::string_view name);

}  // namespace sslrl::web
