#include "reply.h"

#include <cmath>
#include <cstdint>
#include <limits>

namespace spatialcot::studio {

Reply Reply::Error(int status, const std::string& code, const std::string& message) {
  return {status, Json{{"error", {{"code", code}, {"message", message}}}}};
}

Reply Reply::From(const Status& status) {
  switch (status.code()) {
    case StatusCode::kOk:
      return Ok(Json::object());
    case StatusCode::kInvalidArgument:
    case StatusCode::kOutOfRange:
      return Error(400, "invalid_argument", status.message());
    case StatusCode::kNotFound:
      return Error(404, "not_found", status.message());
    case StatusCode::kFailedPrecondition:
      return Error(409, "failed_precondition", status.message());
    case StatusCode::kInfeasible:
      return Error(422, "infeasible", status.message());
    case StatusCode::kUnavailable:
      return Error(503, "unavailable", status.message());
    case StatusCode::kIoError:
      return Error(500, "io_error", status.message());
    case StatusCode::kInternal:
      break;
  }
  return Error(500, "internal", status.message());
}

std::string ErrorCodeOfHttpStatus(int status) {
  switch (status) {
    case 400:
      return "invalid_argument";
    case 403:
      return "permission_denied";
    case 404:
      return "not_found";
    case 405:
      return "method_not_allowed";
    case 409:
      return "failed_precondition";
    case 413:
      return "payload_too_large";
    case 414:
      return "uri_too_long";
    case 422:
      return "infeasible";
    case 429:
      return "resource_exhausted";
    default:
      return status >= 500 ? "internal" : "invalid_argument";
  }
}

Reply ParseBody(const std::string& text, Json* out) {
  if (text.empty()) {
    *out = Json::object();
    return Reply::Ok(Json::object());
  }
  // core's ParseJson: every nlohmann error (a number too large for a double is out_of_range
  // 406, not a parse_error: found by fuzzing) is a Status.
  Result<Json> parsed = ParseJson(text, "the request body");
  if (!parsed.ok()) return Reply::Error(400, "invalid_argument", "malformed JSON: " + parsed.status().message());
  *out = std::move(parsed).value();
  return Reply::Ok(Json::object());
}

namespace {

template <typename T, typename Check>
Result<T> Field(const Json& body, const std::string& name, T fallback, Check is_type,
                const char* expected) {
  if (!body.is_object() || !body.contains(name) || body.at(name).is_null()) return fallback;
  const Json& v = body.at(name);
  if (!is_type(v)) {
    return InvalidArgumentError("field '" + name + "': expected " + expected + ", got " +
                                v.dump(-1, ' ', false, Json::error_handler_t::replace));
  }
  return v.get<T>();
}

}  // namespace

Result<int> IntField(const Json& body, const std::string& name, int fallback) {
  if (!body.is_object() || !body.contains(name) || body.at(name).is_null()) return fallback;
  const Json& v = body.at(name);
  // A whole number within int's range: 7, 7.0 or -3 (999E9 is out of range, not a cast: found by
  // fuzzing, UBSan's float-cast-overflow).
  constexpr double kMin = std::numeric_limits<int>::min(), kMax = std::numeric_limits<int>::max();
  double d = std::numeric_limits<double>::quiet_NaN();
  if (v.is_number_unsigned()) {
    d = v.get<uint64_t>() > uint64_t{std::numeric_limits<int>::max()} ? kMax + 1.0 : double(v.get<uint64_t>());
  } else if (v.is_number_integer()) {
    const int64_t i = v.get<int64_t>();
    d = i < int64_t{std::numeric_limits<int>::min()} ? kMin - 1.0
        : i > int64_t{std::numeric_limits<int>::max()} ? kMax + 1.0
                                                       : double(i);
  } else if (v.is_number_float()) {
    d = v.get<double>();
  } else {
    return InvalidArgumentError("field '" + name + "': expected an integer, got " +
                                v.dump(-1, ' ', false, Json::error_handler_t::replace));
  }
  if (!(d >= kMin && d <= kMax) || d != std::floor(d)) {
    return InvalidArgumentError("field '" + name + "': expected an integer in [" +
                                std::to_string(std::numeric_limits<int>::min()) + ", " +
                                std::to_string(std::numeric_limits<int>::max()) + "], got " +
                                v.dump(-1, ' ', false, Json::error_handler_t::replace));
  }
  return static_cast<int>(d);
}

Result<double> NumberField(const Json& body, const std::string& name, double fallback) {
  return Field<double>(body, name, fallback, [](const Json& v) { return v.is_number(); },
                       "a number");
}

Result<bool> BoolField(const Json& body, const std::string& name, bool fallback) {
  return Field<bool>(body, name, fallback, [](const Json& v) { return v.is_boolean(); },
                     "true or false");
}

Result<std::string> StringField(const Json& body, const std::string& name,
                                const std::string& fallback) {
  return Field<std::string>(body, name, fallback, [](const Json& v) { return v.is_string(); },
                            "a string");
}

Result<Json> ObjectField(const Json& body, const std::string& name) {
  if (!body.is_object() || !body.contains(name)) {
    return InvalidArgumentError("field '" + name + "' is missing");
  }
  if (!body.at(name).is_object()) {
    return InvalidArgumentError("field '" + name + "': expected an object");
  }
  return body.at(name);
}

std::string PngDataUrl(const ImageRgb8& image) {
  if (image.width <= 0 || image.height <= 0) return "";
  const Result<std::vector<uint8_t>> png = EncodePng(image);
  if (!png.ok()) return "";
  return "data:image/png;base64," + Base64Encode(*png);
}

}  // namespace spatialcot::studio
