#include "core/output_guard.h"

#include <algorithm>
#include <system_error>

#include "core/atomic_write.h"
#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

fs::path Canonical(const fs::path& path) {
  std::error_code ec;
  const fs::path absolute = AbsoluteOutputPath(path);
  const fs::path canonical = fs::weakly_canonical(absolute, ec);
  return ec ? absolute : AbsoluteOutputPath(canonical);
}

// True when `inner` lies strictly inside the folder `outer`.
bool StrictlyInside(const fs::path& inner, const fs::path& outer) {
  const auto [outer_end, inner_at] = std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end());
  return outer_end == outer.end() && inner_at != inner.end();
}

std::string Named(const FlagPath& p) { return p.flag + " '" + p.path.string() + "'"; }

void CheckPair(const FlagPath& output, const fs::path& out, const FlagPath& other, const fs::path& path,
               const char* role) {
  if (out == path) {
    throw InputError(Named(output) + " is the same path as the " + role + " " + Named(other) +
                     "; refusing to replace it");
  }
  if (StrictlyInside(path, out)) {
    throw InputError(Named(output) + " contains the " + role + " " + Named(other) + "; replacing it would delete that");
  }
}

}  // namespace

void CheckOutputsApart(const std::vector<FlagPath>& outputs, const std::vector<FlagPath>& inputs) {
  for (size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].path.empty()) continue;
    const fs::path out = Canonical(outputs[i].path);
    for (const FlagPath& input : inputs) {
      if (!input.path.empty()) CheckPair(outputs[i], out, input, Canonical(input.path), "input");
    }
    for (size_t j = i + 1; j < outputs.size(); ++j) {
      if (outputs[j].path.empty()) continue;
      const fs::path other = Canonical(outputs[j].path);
      CheckPair(outputs[i], out, outputs[j], other, "output");
      CheckPair(outputs[j], other, outputs[i], out, "output");
    }
  }
}

void CheckOutputFilesApart(const std::vector<FlagPath>& outputs, const std::vector<FlagPath>& inputs) {
  CheckOutputsApart(outputs, inputs);
  for (const FlagPath& output : outputs) CheckOutputFile(output.path, output.flag);
}

}  // namespace yardstick
