// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/document_schema.h"

#include "file_access.h"
#include "json_support.h"

namespace exofit::io {

Result<std::string> readDocumentSchema(const std::filesystem::path& path) {
  auto text = detail::readWholeFile(path);
  if (!text) return std::unexpected(text.error());
  auto doc = detail::parseJson(*text, path.string());
  if (!doc) return std::unexpected(doc.error());
  auto schema = detail::requireString(*doc, "schema", "document");
  if (!schema)
    return fail(ErrorCode::SchemaMismatch,
                path.string() + ": not an exofit document (no \"schema\" string at the top level)");
  return *schema;
}

}  // namespace exofit::io
