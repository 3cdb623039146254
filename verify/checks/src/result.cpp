#include "mfv/verify/checks/result.hpp"

namespace mfv::verify {

const char* to_string(CheckStatus s) {
  switch (s) {
    case CheckStatus::pass: return "pass";
    case CheckStatus::fail: return "fail";
    case CheckStatus::error: return "error";
    case CheckStatus::skipped: return "skipped";
  }
  return "?";
}

const char* to_string(Skip s) {
  switch (s) {
    case Skip::none: return "none";
    case Skip::not_applicable: return "not-applicable";
    case Skip::cannot_run: return "cannot-run";
    case Skip::inconclusive: return "inconclusive";
  }
  return "?";
}

CheckResult error_result(const std::string& id, const std::string& type, const std::string& message) {
  CheckResult r;
  r.id = id;
  r.type = type;
  r.status = CheckStatus::error;
  r.message = message;
  return r;
}

CheckResult skipped_result(const std::string& id, const std::string& type, Skip why, const std::string& reason) {
  CheckResult r;
  r.id = id;
  r.type = type;
  r.status = CheckStatus::skipped;
  r.skip = why;
  r.message = reason;
  return r;
}

std::string unit_id(const std::string& type, const std::string& case_name, const std::string& kernel, const std::string& scheme) {
  return type + "/" + case_name + "/" + kernel + "/" + scheme;
}

std::vector<std::string> split_id(const std::string& id) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto slash = id.find('/', start);
    parts.push_back(id.substr(start, slash == std::string::npos ? std::string::npos : slash - start));
    if (slash == std::string::npos) return parts;
    start = slash + 1;
  }
}

}  // namespace mfv::verify
