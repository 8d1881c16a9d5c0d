// The repo stands alone: every paper label a comment or doc cites is explained in docs/paper.md, and every
// file a doc links to or a comment names exists. The source tree arrives as the first argument.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string g_root;

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool isText(const fs::path& p) {
  static const std::set<std::string> kExtensions = {".cpp", ".hpp",   ".h",  ".md", ".yaml",
                                                    ".txt", ".cmake", ".sh", ".py", ".in"};
  return kExtensions.count(p.extension().string()) > 0 || p.filename() == "Makefile";
}

// The tree's own text files: not build trees, outputs, version control, recorded data or this checker (whose
// patterns and fixtures cite on purpose what does not exist).
std::vector<fs::path> textFiles(const fs::path& root) {
  std::vector<fs::path> out;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() &&
        (name.rfind("build", 0) == 0 || name == "out" || name == ".git" || name == "samples" ||
         name == "corpus" || it->path() == root / "tests" / "docs"))
      it.disable_recursion_pending();
    else if (it->is_regular_file() && isText(it->path()))
      out.push_back(it->path());
  }
  return out;
}

// The paper's labels as the code cites them: eq_…, alg_…, table_…, fig_…, task2_…, sec_… and the camel-case
// ones.
const std::regex& labelPattern() {
  static const std::regex r(
      R"(\b((eq|alg|table|fig|task2|sec)_[A-Za-z0-9_]+|unifiedModel|tranMatrix|velEqn2?|position_profile|velocity_profile)\b)");
  return r;
}

std::set<std::string> labelsDefinedIn(const fs::path& paper_md) {
  std::set<std::string> out;
  std::istringstream in(readFile(paper_md));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("### ", 0) != 0) continue;
    for (std::sregex_iterator m(line.begin(), line.end(), labelPattern()), end; m != end; ++m)
      out.insert((*m)[1]);
  }
  return out;
}

std::string where(const fs::path& root, const fs::path& file, const std::string& text, std::size_t pos) {
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n');
  return fs::relative(file, root).string() + ":" + std::to_string(line);
}

// "file:line: label" for every cited label docs/paper.md lacks (or that paper.md cites without defining).
std::vector<std::string> missingLabels(const fs::path& root) {
  const std::set<std::string> defined = labelsDefinedIn(root / "docs" / "paper.md");
  std::vector<std::string> out;
  for (const auto& f : textFiles(root)) {
    const std::string text = readFile(f);
    for (std::sregex_iterator m(text.begin(), text.end(), labelPattern()), end; m != end; ++m)
      if (!defined.count((*m)[1]))
        out.push_back(where(root, f, text, static_cast<std::size_t>(m->position())) + ": " + (*m)[1].str());
  }
  return out;
}

// A repo path: relative to the root, to the naming file's directory, or a module's short form
// (control/energy_tank.hpp for control/include/sonopath/control/energy_tank.hpp or control/src/…).
bool pathExists(const fs::path& root, const fs::path& from, const std::string& path) {
  if (fs::exists(root / path) || fs::exists(from.parent_path() / path)) return true;
  const auto slash = path.find('/');
  if (slash == std::string::npos) return false;
  const std::string module = path.substr(0, slash), rest = path.substr(slash + 1);
  return fs::exists(root / module / "include" / "sonopath" / module / rest) ||
         fs::exists(root / module / "src" / rest);
}

// "file:line: path" for every markdown link to a missing file and every repo file path named in a doc or a
// comment that does not exist.
std::vector<std::string> missingPaths(const fs::path& root) {
  static const std::regex link(R"(\]\(([^)\s#]+)(#[^)\s]*)?\))");
  static const std::regex named(
      R"((^|[^A-Za-z0-9_./-])((apps|benchmarks|cmake|control|core|data|docs|examples|live|navigation|perception|python|scripts|sim|tests)/[A-Za-z0-9_./-]*\.[A-Za-z0-9]+)\b)");
  std::vector<std::string> out;
  for (const auto& f : textFiles(root)) {
    const std::string text = readFile(f);
    if (f.extension() == ".md")
      for (std::sregex_iterator m(text.begin(), text.end(), link), end; m != end; ++m) {
        const std::string target = (*m)[1];
        if (target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0) continue;
        if (!pathExists(root, f, target))
          out.push_back(where(root, f, text, static_cast<std::size_t>(m->position())) + ": " + target);
      }
    for (std::sregex_iterator m(text.begin(), text.end(), named), end; m != end; ++m) {
      std::string p = (*m)[2];
      while (!p.empty() && (p.back() == '.')) p.pop_back();
      if (!pathExists(root, f, p))
        out.push_back(where(root, f, text, static_cast<std::size_t>(m->position(2))) + ": " + p);
    }
  }
  return out;
}

}  // namespace

TEST(Docs, EveryCitedPaperLabelIsExplainedInPaperMd) {
  ASSERT_FALSE(g_root.empty()) << "pass the source tree as the first argument";
  const auto missing = missingLabels(g_root);
  EXPECT_TRUE(missing.empty()) << ::testing::PrintToString(missing);
}

TEST(Docs, EveryLinkedOrNamedFileExists) {
  ASSERT_FALSE(g_root.empty()) << "pass the source tree as the first argument";
  const auto missing = missingPaths(g_root);
  EXPECT_TRUE(missing.empty()) << ::testing::PrintToString(missing);
}

// The checks can fail: a tree citing a label paper.md lacks and naming files that are not there.
TEST(Docs, TheChecksFindWhatIsMissing) {
  const fs::path root = fs::path(::testing::TempDir()) / "docs_check_tree";
  fs::remove_all(root);
  fs::create_directories(root / "docs");
  fs::create_directories(root / "control" / "src");
  std::ofstream(root / "docs" / "paper.md") << "### `eq_dyn` — the dynamics\n";
  std::ofstream(root / "control" / "src" / "law.cpp") << "// eq_dyn and eq_controller\n";
  std::ofstream(root / "docs" / "a.md") << "See [b](b.md), [paper](paper.md) and control/src/law.cpp, "
                                           "control/src/gone.cpp.\n";
  EXPECT_EQ(missingLabels(root), (std::vector<std::string>{"control/src/law.cpp:1: eq_controller"}));
  EXPECT_EQ(missingPaths(root),
            (std::vector<std::string>{"docs/a.md:1: b.md", "docs/a.md:1: control/src/gone.cpp"}));
  fs::remove_all(root);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc > 1) g_root = argv[1];
  return RUN_ALL_TESTS();
}
