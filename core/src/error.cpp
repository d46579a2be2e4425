// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/error.h"

namespace exofit {

Error withContext(Error error, std::string_view context) {
  error.message = std::string(context) + ": " + error.message;
  return error;
}

std::string_view errorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument:
      return "invalid_argument";
    case ErrorCode::FileNotFound:
      return "file_not_found";
    case ErrorCode::NotARegularFile:
      return "not_a_regular_file";
    case ErrorCode::FileUnreadable:
      return "file_unreadable";
    case ErrorCode::EmptyFile:
      return "empty_file";
    case ErrorCode::UnsupportedFormat:
      return "unsupported_format";
    case ErrorCode::TruncatedFile:
      return "truncated_file";
    case ErrorCode::MalformedFile:
      return "malformed_file";
    case ErrorCode::NonFiniteValue:
      return "non_finite_value";
    case ErrorCode::IndexOutOfRange:
      return "index_out_of_range";
    case ErrorCode::TooFewElements:
      return "too_few_elements";
    case ErrorCode::NonManifoldInput:
      return "non_manifold_input";
    case ErrorCode::UnitsUndetermined:
      return "units_undetermined";
    case ErrorCode::NotABody:
      return "not_a_body";
    case ErrorCode::LandmarkNotFound:
      return "landmark_not_found";
    case ErrorCode::SideMismatch:
      return "side_mismatch";
    case ErrorCode::InvalidParameters:
      return "invalid_parameters";
    case ErrorCode::SchemaMismatch:
      return "schema_mismatch";
    case ErrorCode::MissingData:
      return "missing_data";
    case ErrorCode::ProcessingFailed:
      return "processing_failed";
    case ErrorCode::NumericalFailure:
      return "numerical_failure";
    case ErrorCode::PartFailedGate:
      return "part_failed_gate";
    case ErrorCode::OutputWriteFailed:
      return "output_write_failed";
  }
  return "unknown";
}

int exitCodeFor(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument:
      return kExitUsage;
    case ErrorCode::ProcessingFailed:
    case ErrorCode::NumericalFailure:
    case ErrorCode::PartFailedGate:
    case ErrorCode::OutputWriteFailed:
      return kExitProcessing;
    default:
      return kExitBadInput;
  }
}

}  // namespace exofit
