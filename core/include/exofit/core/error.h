// SPDX-License-Identifier: GPL-3.0-or-later
// The project's single error policy: expected, data-dependent failures are values.
// Every fallible function returns Result<T> (std::expected<T, Error>); an Error carries a code
// that names the kind of failure and a message that names the cause and, where possible, the fix.
// Programmer errors are assertions, not Errors.
#pragma once

#include <expected>
#include <string>
#include <string_view>

namespace exofit {

// Kinds of failure. Each maps to one process exit code (see exitCodeFor).
enum class ErrorCode {
  // Bad usage (exit 2): the command line or an option value is wrong.
  InvalidArgument,
  // Bad input (exit 3): a file or its content cannot be used.
  FileNotFound,       // the path does not exist
  NotARegularFile,    // a directory, device or socket where a file was expected
  FileUnreadable,     // permissions or an I/O error
  EmptyFile,          // zero bytes, or a valid container with no geometry
  UnsupportedFormat,  // extension or content not recognised
  TruncatedFile,      // the file ends before its header says it should
  MalformedFile,      // syntax or structure errors in the content
  NonFiniteValue,     // NaN or infinity among coordinates or numbers
  IndexOutOfRange,    // a face or reference points past the end of its array
  TooFewElements,     // too few vertices, faces or points to be a surface or cloud
  NonManifoldInput,   // edges shared by more than two faces, or similar topology defects
  UnitsUndetermined,  // no length unit makes the extent body-sized
  NotABody,           // the geometry is not a human upper body in the scan posture
  LandmarkNotFound,   // a landmark the method needs is not supported by the scan
  SideMismatch,       // the forced side disagrees with the scan
  InvalidParameters,  // a parameter or device file holds missing, mis-unit or out-of-range values
  SchemaMismatch,     // a JSON document does not match the expected schema or version
  MissingData,        // required records (markers, frames, samples) are absent
  // Processing failed (exit 4): the input was acceptable but a stage could not finish.
  ProcessingFailed,
  NumericalFailure,   // a solver or decomposition did not converge
  PartFailedGate,     // a generated part failed the printability gate
  OutputWriteFailed,  // an output file or folder could not be written
};

// A failure with its kind and a one-line human message (cause and fix).
struct Error {
  ErrorCode code = ErrorCode::ProcessingFailed;
  std::string message;
};

template <class T>
using Result = std::expected<T, Error>;
using Status = std::expected<void, Error>;

// The failure as an unexpected value: `return fail(ErrorCode::EmptyFile, "...")`.
inline std::unexpected<Error> fail(ErrorCode code, std::string message) {
  return std::unexpected<Error>(Error{code, std::move(message)});
}

// The same error with `context` prepended to its message ("scan.ply: " + message).
Error withContext(Error error, std::string_view context);

// Stable snake_case identifier of a code, used in JSON output and tests ("truncated_file").
std::string_view errorCodeName(ErrorCode code);

// Process exit code of a failure: 2 bad usage, 3 bad input, 4 processing failed.
int exitCodeFor(ErrorCode code);

// Documented exit codes of the exofit CLI.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitBadInput = 3;
inline constexpr int kExitProcessing = 4;

}  // namespace exofit
