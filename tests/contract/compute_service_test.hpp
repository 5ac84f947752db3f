#pragma once
// A compute service (cad, scan, registration, …) under test with a private --artifacts-dir, and
// helpers to put inputs into that store and read outputs back.
#include <string>

#include "seampath/artifacts/artifact_client.hpp"
#include "service_test.hpp"

namespace seampath::contract {

class ComputeServiceTest : public ServiceTest {
 protected:
  explicit ComputeServiceTest(std::string service) : ServiceTest(std::move(service), "--artifacts-dir", {}) {}
  std::string store(const std::string& bytes, const std::string& type) {
    auto client = artifacts::open_artifacts_dir(dir_);
    EXPECT_TRUE(client);
    auto ref = (*client)->put(bytes, type);
    EXPECT_TRUE(ref);
    return ref->id.str();
  }
  std::string read_back(const std::string& id) {
    auto client = artifacts::open_artifacts_dir(dir_);
    return (*client)->get(*artifacts::ArtifactId::parse(id))->bytes;
  }
};

}  // namespace seampath::contract
