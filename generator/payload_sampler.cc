#include "generator/payload_sampler.h"

#include <algorithm>
#include <fstream>

#include "core/error.h"
#include "core/payload.h"
#include "core/qr_symbol.h"
#include "core/rng.h"

namespace yardstick {
namespace {

constexpr const char kItemAlphabet[] = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ $%*+-./";
constexpr const char kIdAlphabet[] = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ";

std::string RandomString(Rng& rng, const char* alphabet, int alphabet_size, int length) {
  std::string s;
  for (int i = 0; i < length; ++i) s.push_back(alphabet[rng.UniformInt(0, alphabet_size - 1)]);
  return s;
}

}  // namespace

std::string SampleTrainingPayload(Rng& rng, int max_length) {
  if (max_length < kMaxPayloadLength) {
    InventoryPayload inventory;
    const int longest = std::clamp(max_length - 6, 1, kMaxItemLength);  // "YS1:I:" is 6
    inventory.item = RandomString(rng, kItemAlphabet, 44, static_cast<int>(rng.UniformInt(1, longest)));
    return FormatInventoryPayload(inventory);
  }
  if (rng.Bernoulli(0.2)) {
    while (true) {
      GroundPayload g;
      g.id = RandomString(rng, kIdAlphabet, 36, static_cast<int>(rng.UniformInt(1, 3)));
      g.x_mm = rng.UniformInt(-99999, 99999);
      g.y_mm = rng.UniformInt(-99999, 99999);
      g.z_mm = rng.UniformInt(-2000, 2000);
      g.yaw_deg = static_cast<int>(rng.UniformInt(0, 359));
      g.side_mm = static_cast<int>(rng.UniformInt(50, 1000));
      // Draws that would not fit 35 characters are redrawn.
      const std::string text = "YS1:G:" + g.id + ":+" + std::to_string(std::abs(g.x_mm)) + ":+" +
                               std::to_string(std::abs(g.y_mm)) + ":+" + std::to_string(std::abs(g.z_mm)) + ":" +
                               std::to_string(g.yaw_deg) + ":" + std::to_string(g.side_mm);
      if (static_cast<int>(text.size()) <= kMaxPayloadLength) return FormatGroundPayload(g);
    }
  }
  InventoryPayload inventory;
  const int style = static_cast<int>(rng.UniformInt(0, 2));
  if (style == 0) {
    inventory.item = "SKU-" + RandomString(rng, kIdAlphabet, 10, static_cast<int>(rng.UniformInt(4, 10)));
  } else if (style == 1) {
    inventory.item = "PLT " + RandomString(rng, kIdAlphabet, 36, 4) + "/" + RandomString(rng, kIdAlphabet, 10, 3);
  } else {
    inventory.item = RandomString(rng, kItemAlphabet, 44, static_cast<int>(rng.UniformInt(1, kMaxItemLength)));
  }
  return FormatInventoryPayload(inventory);
}

std::vector<std::string> ReadPayloadFile(const std::filesystem::path& path, const std::vector<QrSpec>& specs) {
  std::ifstream in(path);
  if (!in) throw InputError("--payloads: cannot read '" + path.string() + "'");
  std::vector<std::string> payloads;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    try {
      for (const QrSpec& spec : specs) EncodeQrSymbol(line, spec);
    } catch (const InputError& e) {
      throw InputError("--payloads '" + path.string() + "' line " + std::to_string(line_number) + ": " + e.what());
    }
    payloads.push_back(line);
  }
  if (payloads.empty()) throw InputError("--payloads '" + path.string() + "' holds no payload");
  return payloads;
}

}  // namespace yardstick
