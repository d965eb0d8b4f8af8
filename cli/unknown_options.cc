#include "cli/unknown_options.h"

#include <algorithm>
#include <cctype>

namespace perch {
namespace {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The option names ("--samples", "-h") of `app`, its help flag included.
std::vector<std::string> OptionNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    for (const std::string& name : option->get_snames()) names.push_back("-" + name);
  }
  return names;
}

}  // namespace

std::string UnknownOptionHint(CLI::App& app, const std::vector<std::string>& args) {
  CLI::App* command = &app;
  std::string label = "perch";
  std::size_t first = 0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i].empty() || args[i][0] == '-') continue;
    const std::string& word = args[i];
    const std::vector<CLI::App*> named = app.get_subcommands([&word](CLI::App* s) { return s->get_name() == word; });
    if (named.empty()) continue;  // a value of bare perch's own option (--out DIR)
    command = named.front();
    label = "perch " + word;
    first = i + 1;
    break;
  }
  const std::vector<std::string> known = OptionNames(*command);
  for (std::size_t i = first; i < args.size(); ++i) {
    const std::string& word = args[i];
    if (word.size() < 2 || word[0] != '-' || word == "--") continue;
    if (word[1] != '-' && (std::isdigit(static_cast<unsigned char>(word[1])) || word[1] == '.')) continue;  // -0.5
    const std::string name = word.substr(0, word.find('='));
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string best;
    std::size_t best_distance = 0;
    for (const std::string& candidate : known) {
      if (candidate.rfind("--", 0) != 0) continue;
      const std::size_t d = EditDistance(name, candidate);
      if (best.empty() || d < best_distance) {
        best = candidate;
        best_distance = d;
      }
    }
    const bool close = !best.empty() && best_distance * 3 <= best.size() - 2;
    return label + ": no such option " + name + (close ? " (did you mean " + best + "?)" : "") +
           "; `" + label + " --help` lists its options";
  }
  return "";
}

}  // namespace perch
