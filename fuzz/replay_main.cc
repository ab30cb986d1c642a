// The fuzz targets without libFuzzer (CI builds with gcc): run LLVMFuzzerTestOneInput over every
// file of a corpus folder, then over deterministic mutations of them (byte flips, inserted
// tokens, cut and repeated ranges, splices of two files). A finding aborts or escapes as an
// exception or runs past a timeout, so ctest sees a failure; the input that found it is written to stderr first (raw
// bytes between markers: save them as a reproducer for the libFuzzer build).
//
//   NAME_fuzz_replay CORPUS_DIR [MUTATIONS]
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

// splitmix64: fixed across compilers and standard libraries, unlike std::uniform_int_distribution.
struct Rng {
  uint64_t state;
  uint64_t Next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  size_t Below(size_t n) { return n == 0 ? 0 : static_cast<size_t>(Next() % n); }
};

// Tokens the parsers branch on: structure, numbers at the edges of their types, odd values.
const char* const kTokens[] = {
    ":",
    ",",
    "-",
    "+",
    "[",
    "]",
    "{",
    "}",
    "\"",
    "'",
    "\n",
    " ",
    "\t",
    "#",
    "!!",
    "&a",
    "*a",
    "<<",
    "null",
    "true",
    "~",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "nan",
    ".nan",
    "inf",
    ".inf",
    "99999999999",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551616",
    "2147483648",
    "0x7f",
    "\\u0000",
    "\xff",
    "\xc3\xa9",
    "YS1:G:",
    "YS1:I:",
    "%YAML:1.0\n",
};

std::string Mutate(std::string s, const std::vector<std::string>& corpus, Rng& rng) {
  const int ops = 1 + static_cast<int>(rng.Below(4));
  for (int op = 0; op < ops; ++op) {
    const size_t at = rng.Below(s.size() + 1);
    switch (rng.Below(7)) {
      case 0:  // flip a bit
        if (!s.empty()) s[rng.Below(s.size())] ^= static_cast<char>(1u << rng.Below(8));
        break;
      case 1:  // a random byte
        if (!s.empty()) s[rng.Below(s.size())] = static_cast<char>(rng.Below(256));
        break;
      case 2:  // insert a token
        s.insert(at, kTokens[rng.Below(std::size(kTokens))]);
        break;
      case 3:  // delete a range
        s.erase(at, 1 + rng.Below(16));
        break;
      case 4: {  // repeat a range
        const std::string piece = s.substr(at, 1 + rng.Below(32));
        s.insert(at, piece);
        break;
      }
      case 5:  // truncate
        s.resize(at);
        break;
      case 6: {  // splice: this file's head, another file's tail
        const std::string& other = corpus[rng.Below(corpus.size())];
        s = s.substr(0, at) + other.substr(rng.Below(other.size() + 1));
        break;
      }
    }
  }
  return s;
}

const std::string* current = nullptr;

void WriteCurrent() {
  constexpr char kBegin[] = "\n--- input (raw bytes) ---\n";
  constexpr char kEnd[] = "\n--- end of input ---\n";
  if (current == nullptr) return;
  // write(2), not stdio: this also runs inside a signal handler.
  (void)!write(2, kBegin, sizeof(kBegin) - 1);
  (void)!write(2, current->data(), current->size());
  (void)!write(2, kEnd, sizeof(kEnd) - 1);
}

void OnFatalSignal(int signal) {
  if (signal == SIGALRM) {
    constexpr char kHang[] = "finding: an input ran longer than the timeout";
    (void)!write(2, kHang, sizeof(kHang) - 1);
  }
  WriteCurrent();
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

// A hang is a finding too: libFuzzer's -timeout, here an alarm per input.
constexpr unsigned kTimeoutSeconds = 10;

void Run(const std::string& input) {
  current = &input;
  alarm(kTimeoutSeconds);
  try {
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(input.data()), input.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "finding: uncaught exception: %s\n", e.what());
    std::fflush(stderr);
    WriteCurrent();
    std::exit(1);
  }
  alarm(0);
  current = nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [MUTATIONS]\n", argv[0]);
    return 2;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(argv[1])) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());  // directory order differs between file systems
  std::vector<std::string> corpus;
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    corpus.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (corpus.empty()) {
    std::fprintf(stderr, "%s: no corpus files\n", argv[1]);
    return 2;
  }
  for (int signal : {SIGABRT, SIGSEGV, SIGFPE, SIGBUS, SIGILL, SIGALRM}) std::signal(signal, OnFatalSignal);
  const long mutations = argc == 3 ? std::stol(argv[2]) : 2000;
  for (size_t i = 0; i < corpus.size(); ++i) Run(corpus[i]);
  Rng rng{0x5EED};
  for (long i = 0; i < mutations; ++i) {
    const std::string input = Mutate(corpus[rng.Below(corpus.size())], corpus, rng);
    Run(input);
  }
  std::printf("%zu corpus files and %ld mutations, no finding\n", corpus.size(), mutations);
  return 0;
}
