#pragma once
// One writer per file format; each prints a validated Plan and nothing else.
#include <string>

#include "plan.hpp"

namespace seampath::programs {

[[nodiscard]] std::string write_rapid(const Plan& plan, const Settings& s);    // ABB RAPID module (.mod)
[[nodiscard]] std::string write_krl_src(const Plan& plan, const Settings& s);  // KUKA KRL program (.src)
[[nodiscard]] std::string write_krl_dat(const Plan& plan, const Settings& s);  // KUKA KRL data list (.dat)
[[nodiscard]] std::string write_ls(const Plan& plan, const Settings& s);       // FANUC TP source (.LS)
[[nodiscard]] std::string write_xml(const Plan& plan, const Settings& s);      // RobotStudio import (XSD in proto-json/)
[[nodiscard]] std::string write_json(const Plan& plan, const Settings& s);     // every pose, for other tools
[[nodiscard]] std::string write_csv(const Plan& plan, const Settings& s);      // every pose, one row each

}  // namespace seampath::programs
