#pragma once
// Random edits of a text input, for the bounded, seeded fuzz tests of podia's readers
// (tests/apps/faults_cli_test.cpp runs podia on them; tests/ensemble/sweep_fuzz_test.cpp
// parses them in process).
#include <cctype>
#include <random>
#include <string>
#include <vector>

namespace podia::test {

/// One random edit of `text`: a character deleted, replaced or inserted, a line deleted or
/// repeated, or a token swapped for an extreme value.
inline std::string mutate(std::string text, std::mt19937& rng) {
  static const std::string chars = "0123456789.,-+eE=[]{}\"'#\n abcxyz_\t";
  static const std::vector<std::string> tokens = {"1e308", "-1e308", "nan",         "inf",  "-0",
                                                  "0",     "1e-300", "99999999999", "\"\"", "[]",
                                                  "{}",    "true",   "\"crawl\"",   "-1",   "2147483648"};
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  if (text.empty()) return "x";
  switch (pick(6)) {
    case 0:
      text.erase(pick(text.size()), 1);
      break;
    case 1:
      text[pick(text.size())] = chars[pick(chars.size())];
      break;
    case 2:
      text.insert(pick(text.size()), 1, chars[pick(chars.size())]);
      break;
    case 3: {  // a line deleted or repeated
      const std::size_t at = text.rfind('\n', pick(text.size()));
      const std::size_t from = at == std::string::npos ? 0 : at + 1, to = text.find('\n', from);
      const std::string line = text.substr(from, to == std::string::npos ? std::string::npos : to - from + 1);
      if (pick(2))
        text.erase(from, line.size());
      else
        text.insert(from, line);
      break;
    }
    default: {  // a number replaced by an extreme token
      std::size_t at = pick(text.size());
      while (at < text.size() && !std::isdigit(static_cast<unsigned char>(text[at]))) ++at;
      std::size_t end = at;
      while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) || text[end] == '.'))
        ++end;
      text.replace(at, end - at, tokens[pick(tokens.size())]);
    }
  }
  return text;
}

}  // namespace podia::test
