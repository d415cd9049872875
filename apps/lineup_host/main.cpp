// lineup_host --config deployment.yaml: the composable host process.
#include <signal.h>
#include <spdlog/spdlog.h>
#include <lineup/core/host.hpp>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

int main(int argc, char** argv) {
  CLI::App app{"lineup_host: loads the components of a deployment file and runs them"};
  std::string config_path;
  int domain = -1;
  double run_for_s = 0.0;
  std::string log_level = "info";
  app.add_option("-c,--config", config_path, "deployment YAML file")->required();
  app.add_option("--domain", domain, "DDS domain id (overrides host.domain)")
      ->check(CLI::Range(0, 232));
  app.add_option("--run-for", run_for_s, "stop after this many seconds (0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(log_level));

  // Signals are taken synchronously by this thread; every thread started later inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  lineup::HostConfig config;
  try {
    config = lineup::load_host_config(config_path);
    if (domain >= 0) config.domain_id = domain;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lineup_host: %s\n", e.what());
    return 2;
  }

  lineup::Host host(config);
  try {
    host.start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lineup_host: %s\n", e.what());
    return 1;
  }
  spdlog::info("host '{}' running {} component(s) on domain {}", config.name,
               config.components.size(), config.domain_id);

  int sig = 0;
  if (run_for_s > 0) {
    timespec timeout{static_cast<time_t>(run_for_s),
                     static_cast<long>((run_for_s - static_cast<time_t>(run_for_s)) * 1e9)};
    sig = sigtimedwait(&signals, nullptr, &timeout);
  } else {
    sigwait(&signals, &sig);
  }
  spdlog::info("host '{}' shutting down{}", config.name,
               sig > 0 ? (sig == SIGINT ? " (SIGINT)" : " (SIGTERM)") : "");
  host.stop();
  bool failed = false;
  for (const auto& s : host.status()) failed |= s.state == lineup::ComponentState::kError;
  return failed ? 3 : 0;
}
