#include "sim/scenario/yaml_document.h"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <map>
#include <sstream>
#include <vector>

#include "sim/core/errors.h"
#include "sim/core/text.h"

namespace gearsim::sim {
namespace {

std::string At(const YamlOrigin& origin, const YAML::Mark& mark) {
  if (!origin.has_lines || mark.is_null()) return origin.label;
  return fmt::format("{}:{}:{}", origin.label, mark.line + 1, mark.column + 1);
}

// Where each document starts; the rest of the parse is ignored.
struct DocumentStarts final : YAML::EventHandler {
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

std::string Child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// Walks the tree once, depth first, with the chain of enclosing nodes for the cycle check.
class TreeCheck {
 public:
  TreeCheck(const YamlOrigin& origin, const std::string& text) : origin_(origin), text_(text) {}

  void Visit(const YAML::Node& node, const std::string& path) {
    if (++visited_ > kMaxYamlNodes) {
      throw ConfigError(At(origin_, node.Mark()), path.empty() ? "(top level)" : path,
                        fmt::format("the document has more than {} nodes (counting each use of "
                                    "an alias); no scenario needs that many",
                                    kMaxYamlNodes));
    }
    if (!node.IsMap() && !node.IsSequence()) {
      RequireClosedQuote(node, path);
      return;
    }
    for (const YAML::Node& enclosing : chain_) {
      if (node.is(enclosing)) {
        throw ConfigError(At(origin_, node.Mark()), path,
                          "an alias that refers to a node containing it (a cycle)");
      }
    }
    if (static_cast<int>(chain_.size()) >= kMaxYamlDepth) {
      throw ConfigError(At(origin_, node.Mark()), path,
                        fmt::format("nested deeper than {} levels", kMaxYamlDepth));
    }
    chain_.push_back(node);
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        Visit(node[i], fmt::format("{}[{}]", path, i));
      }
    } else {
      VisitMap(node, path);
    }
    chain_.pop_back();
  }

 private:
  // yaml-cpp takes a quoted scalar left open at the end of the file as a value running to the
  // end: `name: "open` and everything after it would become the name.
  void RequireClosedQuote(const YAML::Node& node, const std::string& path) const {
    const YAML::Mark mark = node.Mark();
    if (mark.is_null() || mark.pos < 0) return;
    const auto start = static_cast<std::size_t>(mark.pos);
    if (start >= text_.size() || (text_[start] != '"' && text_[start] != '\'')) return;
    const char quote = text_[start];
    for (std::size_t i = start + 1; i < text_.size(); ++i) {
      if (quote == '"' && text_[i] == '\\') {
        ++i;  // an escaped character, a quote among them
      } else if (text_[i] == quote) {
        if (quote == '\'' && i + 1 < text_.size() && text_[i + 1] == '\'') {
          ++i;  // '' is a quote inside single quotes
        } else {
          return;
        }
      }
    }
    throw ConfigError(At(origin_, mark), path.empty() ? "(top level)" : path,
                      fmt::format("a quoted value that never closes: add the closing {}", quote));
  }

  void VisitMap(const YAML::Node& node, const std::string& path) {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) {
        throw ConfigError(At(origin_, entry.first.Mark()), path.empty() ? "(top level)" : path,
                          "a key must be plain text, not a list, a mapping or nothing");
      }
      RequireClosedQuote(entry.first, path);
      const std::string key = entry.first.Scalar();
      const auto [first, fresh] = seen.emplace(key, entry.first.Mark());
      if (!fresh) {
        throw ConfigError(At(origin_, entry.first.Mark()), Child(path, key),
                          fmt::format("given twice in one mapping (first at {}); give each key "
                                      "once",
                                      At(origin_, first->second)));
      }
      Visit(entry.second, Child(path, key));
    }
  }

  const YamlOrigin& origin_;
  const std::string& text_;
  std::vector<YAML::Node> chain_;
  std::size_t visited_ = 0;
};

}  // namespace

YAML::Node ParseYamlDocument(const std::string& text, const YamlOrigin& origin,
                             const std::string& path) {
  if (const auto bad = FirstBadTextByte(text)) {
    const TextPosition at = PositionOf(text, *bad);
    const std::string location =
        origin.has_lines ? fmt::format("{}:{}:{}", origin.label, at.line, at.column) : origin.label;
    throw ConfigError(location, "(text)", BadByteProblem(text, *bad));
  }
  // Count the documents first, at most two: YAML::LoadAll never ends on some inputs (a stray
  // ',' at the top level makes yaml-cpp 0.7 yield empty documents forever; found by fuzzing).
  YAML::Node root;
  try {
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    DocumentStarts starts;
    for (int i = 0; i < 2 && parser.HandleNextDocument(starts); ++i) {
    }
    if (starts.marks.size() > 1) {
      throw ConfigError(At(origin, starts.marks[1]), "(document)",
                        "a second YAML document starts here (after '---', or text the first "
                        "cannot hold, such as a stray ','); give one document");
    }
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(At(origin, e.mark), "YAML syntax", e.msg);
  }
  TreeCheck(origin, text).Visit(root, path);
  return root;
}

}  // namespace gearsim::sim
