// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the one quoting function of every gnuplot script (reports/plot.h). Whatever
// the bytes, the literal is gnuplot data: single-quoted pieces (no quote inside, so no backquote
// or @macro is ever expanded) joined by `.` to the double-quoted "'" and "\n" only, with no
// control byte and valid UTF-8; read back piece by piece it is the text, its control bytes and
// non-UTF-8 bytes as `?`. A file name never reads as a command, standard input or a pseudo-file.
#include "fuzz_common.h"
#include "reports/plot.h"

namespace {

// The text a literal stands for; aborts when the literal is not of the form above.
std::string decode(const std::string& q) {
  using subsim::fuzz::check;
  std::string out;
  size_t i = 0;
  while (true) {
    check(i < q.size() && q[i] == '\'', "a piece opens with a single quote");
    const size_t end = q.find('\'', i + 1);
    check(end != std::string::npos, "a piece closes");
    out += q.substr(i + 1, end - i - 1);
    i = end + 1;
    if (i == q.size()) break;
    if (q.compare(i, 5, ".\"'\".") == 0) {
      out += '\'';
      i += 5;
    } else if (q.compare(i, 6, ".\"\\n\".") == 0) {
      out += '\n';
      i += 6;
    } else {
      check(false, "pieces are joined only by .\"'\". or .\"\\n\".");
    }
  }
  return out;
}

std::string sanitized(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size();) {
    const size_t n = subsim::utf8_sequence_length(s, i);
    const auto c = static_cast<unsigned char>(s[i]);
    if (n == 0 || (c < 0x20 && c != '\n') || c == 0x7f) {
      out += '?';
      ++i;
    } else {
      out.append(s, i, n);
      i += n;
    }
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using subsim::fuzz::check;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string q = subsim::gnuplot_quote(text);
  check(!subsim::first_invalid_utf8(q), "the literal is UTF-8");
  for (unsigned char c : q) check(c >= 0x20 && c != 0x7f, "no control byte in the literal");
  check(decode(q) == sanitized(text), "the literal reads back as the text");
  const std::string p = decode(subsim::gnuplot_path(text));
  check(p.rfind("./", 0) == 0 || (!p.empty() && p[0] == '/'), "a file name starts with ./ or /");
  return 0;
}
