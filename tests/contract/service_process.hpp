#pragma once
// Contract-test harness: starts a service binary on an ephemeral port, waits for its
// "listening on HOST:PORT" line, and stops it with SIGTERM (graceful shutdown is part of the contract).
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace seampath::contract {

class ServiceProcess {
 public:
  // `binary` is a path; `args` are appended after "--port 0".
  ServiceProcess(std::string binary, std::vector<std::string> args);
  ~ServiceProcess();
  ServiceProcess(const ServiceProcess&) = delete;
  ServiceProcess& operator=(const ServiceProcess&) = delete;

  std::uint16_t port() const { return port_; }
  pid_t pid() const { return pid_; }  // for tests that kill the process the hard way
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  // SIGTERM, then waits; returns the exit status (-1 if it had to be killed after `grace`).
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(10'000));

 private:
  pid_t pid_ = -1;
  std::uint16_t port_ = 0;
};

// Path of a service binary in the build tree: seampath-<name>.
std::string service_binary(const std::string& name);

// Sends raw bytes over a fresh connection, optionally half-closes, returns all bytes received
// until the server closes (or `timeout`). For requests no well-behaved client would send.
std::string raw_exchange(std::uint16_t port, const std::string& bytes, bool half_close,
                         std::chrono::milliseconds timeout = std::chrono::milliseconds(5'000));

}  // namespace seampath::contract
