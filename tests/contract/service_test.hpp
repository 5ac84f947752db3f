#pragma once
// A fixture that runs one service on an ephemeral port with a private data/artifact directory,
// restartable with extra flags, and small request helpers that fail the test on transport errors.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "contract_helpers.hpp"

namespace seampath::contract {

class ServiceTest : public ::testing::Test {
 protected:
  // `service` is "orchestrator", "cad", …; `dir_flag` names where its state goes.
  ServiceTest(std::string service, std::string dir_flag, std::vector<std::string> base_args)
      : service_name_(std::move(service)), dir_flag_(std::move(dir_flag)), base_args_(std::move(base_args)) {}

  void SetUp() override { start({}); }
  void TearDown() override {
    service_.reset();
    std::filesystem::remove_all(dir_);
  }
  void start(const std::vector<std::string>& extra) {
    service_.reset();
    dir_ = std::filesystem::temp_directory_path() /
           ("seampath-contract-" + service_name_ + "-" + std::to_string(::getpid()));
    std::vector<std::string> args = {dir_flag_, dir_.string(), "--access-log", "false"};
    args.insert(args.end(), base_args_.begin(), base_args_.end());
    args.insert(args.end(), extra.begin(), extra.end());
    service_ = std::make_unique<ServiceProcess>(service_binary(service_name_), args);
  }
  http::ClientResponse post(const std::string& target, const std::string& body,
                            const std::string& type = "application/json") {
    http::Headers h;
    h.set("content-type", type);
    return send(http::Method::post, target, body, h);
  }
  http::ClientResponse get(const std::string& target, const http::Headers& h = {}) {
    return send(http::Method::get, target, {}, h);
  }
  http::ClientResponse send(http::Method m, const std::string& target, const std::string& body,
                            const http::Headers& h) {
    auto r = client_for(*service_).request(m, target, body, h);
    EXPECT_TRUE(r) << r.error();
    return r ? *r : http::ClientResponse{};
  }

  std::filesystem::path dir_;
  std::unique_ptr<ServiceProcess> service_;

 private:
  std::string service_name_, dir_flag_;
  std::vector<std::string> base_args_;
};

}  // namespace seampath::contract
