#pragma once
// Typed exceptions. Every message is one line that names the offending file or key and the reason;
// the CLI prints it and exits non-zero.
#include <stdexcept>
#include <string>

namespace pr {

// Bad user input: a mesh, a config, a command-line argument.
class InvalidInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A mesh that cannot be used ("<file>: non-manifold edge (12, 40) shared by 3 faces").
class MeshError : public InvalidInputError {
 public:
  MeshError(const std::string& source, const std::string& reason)
      : InvalidInputError(source + ": " + reason) {}
};

// A malformed or unknown YAML key ("<file>: key 'vlad.clusters': expected an integer, got 'x'").
class ConfigError : public InvalidInputError {
 public:
  ConfigError(const std::string& source, const std::string& reason)
      : InvalidInputError(source + ": " + reason) {}
};

// An unknown table/figure label or dataset name.
class UnknownNameError : public InvalidInputError {
 public:
  using InvalidInputError::InvalidInputError;
};

// A dataset that is missing, unprepared, or whose files no longer match their manifest checksum.
class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A dataset named by --datasets that is not prepared: the command's error, never one column's
// (repro/registry.cpp does not run the table without it).
class RequestedDatasetError : public DatasetError {
 public:
  using DatasetError::DatasetError;
};

// A usable dataset that lacks an input a table needs (no shape has ground truth, no side labels):
// the table shows that column as "n/a: <reason>" instead of failing (repro/registry.h).
class NotApplicableError : public DatasetError {
 public:
  using DatasetError::DatasetError;
};

// The disk refused a write ("<file>: no space left on device"): nothing later in the run can
// succeed, so callers that go on after a failed table (paper_repro all) stop instead.
class StorageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numerical failure (factorisation breakdown, eigensolver not converged).
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Stored bytes that do not decode (a truncated or corrupted cache entry or serialized model): callers
// that can recompute treat it as a miss.
class CacheCorruptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An external program or library the run needs is missing or failed (Xvfb, gnuplot, latexmk, an
// OpenGL context, OpenSSL's libcrypto).
class ExternalToolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A table another command builds on failed ("<label>: the baseline run failed: <its error>"), e.g.
// explain's baseline run: the command cannot go on without it.
class ExperimentFailedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pr
