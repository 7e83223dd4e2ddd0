// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/output/trials_csv.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "experiments/config/parameter_labels.h"

namespace mpcal::experiments {

void WriteTrialsCsvHeader(std::ostream& out, std::span<const std::string> leading_names) {
  for (const std::string& name : leading_names) out << name << ',';
  out << "trial,sensor,status,iterations";
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const ParameterLabel l = LabelOf(sim::SensorKind::kAccelerometer, j);
    out << ',' << l.parameter << '_' << l.axis;
  }
  out << '\n';
}

void WriteTrialsCsvRow(std::ostream& out, const TrialRecord& r, sim::SensorKind sensor,
                       std::span<const std::string> leading_cells) {
  for (const std::string& cell : leading_cells) out << cell << ',';
  out << r.trial << ',' << SensorName(sensor) << ',' << estimators::StatusName(r.status)
      << ',' << r.iterations;
  const bool ok = r.status == estimators::Status::kConverged;
  for (int j = 0; j < estimators::kNumParams; ++j) {
    out << ',' << (ok ? FormatNumber(r.xi[j] * LabelOf(sensor, j).si_to_display) : "");
  }
  out << '\n';
}

TrialsCsvFile::TrialsCsvFile(const std::filesystem::path& path,
                             std::span<const std::string> leading_names)
    : path_(path), partial_(path.string() + ".partial") {
  out_.open(partial_, std::ios::binary | std::ios::trunc);
  if (!out_) FailWrite();
  std::ostringstream header;
  WriteTrialsCsvHeader(header, leading_names);
  Write(header.str());
}

TrialsCsvFile::TrialsCsvFile(const std::filesystem::path& path, std::int64_t resume_bytes,
                             const std::string& resume_sha256)
    : path_(path), partial_(path.string() + ".partial") {
  std::error_code ec;
  const auto size = std::filesystem::file_size(partial_, ec);
  if (ec || static_cast<std::int64_t>(size) < resume_bytes) {
    throw ConfigError("--resume: '" + partial_.string() +
                      "' is missing or shorter than " + std::to_string(resume_bytes) +
                      " bytes, the length its checkpoint recorded");
  }
  std::ifstream in(partial_, std::ios::binary);
  // In pieces: a partial file of many GB is checked in constant memory.
  std::string piece(std::size_t{1} << 20, '\0');
  for (std::int64_t left = resume_bytes; left > 0 && in;) {
    const auto n = static_cast<std::streamsize>(
        std::min<std::int64_t>(left, static_cast<std::int64_t>(piece.size())));
    in.read(piece.data(), n);
    digest_.Update(std::string_view(piece).substr(0, static_cast<std::size_t>(n)));
    left -= n;
  }
  if (!in || digest_.Hex() != resume_sha256) {
    throw ConfigError("--resume: '" + partial_.string() +
                      "' differs from what its checkpoint recorded (edited or damaged)");
  }
  in.close();
  std::filesystem::resize_file(partial_, static_cast<std::uintmax_t>(resume_bytes));
  bytes_ = resume_bytes;
  out_.open(partial_, std::ios::binary | std::ios::app);
  if (!out_) FailWrite();
}

void TrialsCsvFile::Write(std::string_view text) {
  out_ << text;
  if (!out_) FailWrite();  // at once, while errno still holds the reason
  digest_.Update(text);
  bytes_ += static_cast<std::int64_t>(text.size());
}

std::int64_t TrialsCsvFile::Flush() {
  out_.flush();
  if (!out_) FailWrite();
  return bytes_;
}

void TrialsCsvFile::Commit() {
  out_.close();
  if (!out_) FailWrite();
  std::filesystem::rename(partial_, path_);
}

void TrialsCsvFile::Abandon(std::int64_t keep_bytes) noexcept {
  out_.close();
  std::error_code
      ignored;  // cutting a file back frees space: it does not fail for want of it
  if (keep_bytes < 0) {
    std::filesystem::remove(partial_, ignored);
  } else {
    std::filesystem::resize_file(partial_, static_cast<std::uintmax_t>(keep_bytes),
                                 ignored);
  }
}

// The stream's failure is the last system call's: errno names it (no space, too
// large a file, permission, a missing folder).
void TrialsCsvFile::FailWrite() const {
  const int error = errno;
  throw std::runtime_error("cannot write '" + partial_.string() +
                           "': " + (error != 0 ? std::strerror(error) : "write failed"));
}

}  // namespace mpcal::experiments
