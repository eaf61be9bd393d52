// What an API handler answers: an HTTP status and a JSON body. Errors carry the body
// {"error": {"code", "message"}} (docs/studio.md, "Errors").
#pragma once

#include <string>
#include <utility>

#include "spatialcot/core/image.h"
#include "spatialcot/core/io.h"
#include "spatialcot/core/status.h"

namespace spatialcot::studio {

struct Reply {
  int status = 200;
  Json body;

  static Reply Ok(Json body) { return {200, std::move(body)}; }
  static Reply Error(int status, const std::string& code, const std::string& message);
  /// The HTTP status and code of a Status (kInvalidArgument 400, kNotFound 404, ...).
  static Reply From(const Status& status);
  bool ok() const { return status < 400; }
};

/// The code of an HTTP error status ("payload_too_large" for 413, ...), for errors the HTTP layer
/// raises itself.
std::string ErrorCodeOfHttpStatus(int status);

/// The JSON of a request body (empty: {}); 400 "malformed JSON: ..." when it does not parse.
Reply ParseBody(const std::string& text, Json* out);

/// A request field, typed: kInvalidArgument "field 'level': expected an integer" when mistyped,
/// `fallback` when absent.
Result<int> IntField(const Json& body, const std::string& name, int fallback);
Result<double> NumberField(const Json& body, const std::string& name, double fallback);
Result<bool> BoolField(const Json& body, const std::string& name, bool fallback);
Result<std::string> StringField(const Json& body, const std::string& name,
                                const std::string& fallback);
/// A field that must be present and an object.
Result<Json> ObjectField(const Json& body, const std::string& name);

/// "data:image/png;base64,..." of an image; empty string for an empty image.
std::string PngDataUrl(const ImageRgb8& image);

}  // namespace spatialcot::studio

/// Inside a handler returning Reply: unwraps a Result or returns its error as a Reply.
#define STUDIO_ASSIGN_OR_REPLY(lhs, expr) STUDIO_ASSIGN_OR_REPLY_IMPL(STUDIO_CONCAT(_r, __LINE__), lhs, expr)
#define STUDIO_CONCAT_INNER(a, b) a##b
#define STUDIO_CONCAT(a, b) STUDIO_CONCAT_INNER(a, b)
#define STUDIO_ASSIGN_OR_REPLY_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                                \
  if (!tmp.ok()) return ::spatialcot::studio::Reply::From(tmp.status()); \
  lhs = std::move(tmp).value()
