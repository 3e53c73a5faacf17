// Every PPDDL file set of the test data (data/) is read (or rejected with the right location and
// message), and survives a write -> read round trip.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "riskplan/ppddl/ground.hpp"
#include "riskplan/ppddl/parser.hpp"
#include "riskplan/ppddl/writer.hpp"

namespace fs = std::filesystem;
using namespace riskplan::ppddl;

namespace {

const fs::path data_dir{RISKPLAN_DATA_DIR};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Whether the text holds `(define (domain ...` (decided on tokens, so comments don't count).
bool defines_domain(const std::string& text) {
  const std::vector<Token> t = tokenize(text);
  for (std::size_t i = 0; i + 3 < t.size(); ++i) {
    if (t[i].kind == Token::Kind::LParen && t[i + 1].text == "define" && t[i + 2].kind == Token::Kind::LParen &&
        (t[i + 3].text == "domain" || t[i + 3].text == "DOMAIN")) {
      return true;
    }
  }
  return false;
}

struct FileSet {
  std::string name;                // test name
  std::vector<std::string> paths;  // domain first when separate
};

std::vector<FileSet> corpus() {
  std::vector<FileSet> sets;
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(data_dir / "ippc")) {
    if (e.is_directory()) dirs.push_back(e.path());
  }
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& dir : dirs) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() == ".pddl" && e.path().filename() != "domain.pddl") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      FileSet s;
      s.name = dir.filename().string() + "_" + f.stem().string();
      if (!defines_domain(read_text(f))) s.paths.push_back((dir / "domain.pddl").string());
      s.paths.push_back(f.string());
      sets.push_back(std::move(s));
    }
  }
  // Little & Thiebaux's problems: each file holds its domain and its problem.
  std::vector<fs::path> lt;
  for (const auto& e : fs::directory_iterator(data_dir / "little-thiebaux")) {
    if (e.path().extension() == ".pddl") lt.push_back(e.path());
  }
  std::sort(lt.begin(), lt.end());
  for (const fs::path& f : lt) sets.push_back(FileSet{"little_thiebaux_" + f.stem().string(), {f.string()}});
  std::vector<fs::path> seeds;
  for (const auto& e : fs::directory_iterator(data_dir / "seed-ppddl")) {
    if (e.is_directory()) seeds.push_back(e.path());
  }
  std::sort(seeds.begin(), seeds.end());
  for (const fs::path& dir : seeds) {
    sets.push_back(FileSet{"seed_" + dir.filename().string(),
                           {(dir / "SonarAUVDomain.pddl").string(), (dir / "SonarAUVProblem.pddl").string()}});
  }
  for (FileSet& s : sets) {
    for (char& c : s.name) {
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
  }
  return sets;
}

/// The file sets that must be rejected: where and why.
struct Rejection {
  std::string set;
  std::string file_suffix;
  int line;
  int column;
  std::string message_part;
};

const std::vector<Rejection>& rejections() {
  static const std::vector<Rejection> r = {
      {"ippc2006_elevators_p07", "ippc2006-elevators/p07.pddl", 33, 4, "found '07'"},
      {"seed_15states", "15states/SonarAUVProblem.pddl", 31, 9, "undeclared object 'tenpoint'"},
  };
  return r;
}

const Rejection* rejection_for(const std::string& set) {
  for (const Rejection& r : rejections()) {
    if (r.set == set) return &r;
  }
  return nullptr;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

class Corpus : public ::testing::TestWithParam<FileSet> {};

TEST_P(Corpus, ReadsOrRejectsAndRoundTrips) {
  const FileSet& set = GetParam();
  const Rejection* bad = rejection_for(set.name);
  if (bad) {
    try {
      parse_files(set.paths);
      FAIL() << set.name << " must be rejected";
    } catch (const ParseError& e) {
      EXPECT_TRUE(ends_with(e.location().file, bad->file_suffix)) << e.what();
      EXPECT_EQ(e.location().line, bad->line) << e.what();
      EXPECT_EQ(e.location().column, bad->column) << e.what();
      EXPECT_NE(e.message().find(bad->message_part), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(": error: "), std::string::npos);
    }
    return;
  }
  ParsedTask task;
  ASSERT_NO_THROW(task = parse_files(set.paths)) << set.name;
  EXPECT_FALSE(task.domain.name.empty());
  EXPECT_FALSE(task.domain.actions.empty());
  EXPECT_EQ(task.problem.domain_name, task.domain.name);
  EXPECT_FALSE(task.problem.init.empty());

  const std::string domain_text = write_domain(task.domain);
  const std::string problem_text = write_problem(task.problem);
  ParsedTask again;
  ASSERT_NO_THROW(again = parse_sources({{"written-domain", domain_text}, {"written-problem", problem_text}}))
      << domain_text << problem_text;
  EXPECT_TRUE(same(task.domain, again.domain)) << domain_text;
  EXPECT_TRUE(same(task.problem, again.problem)) << problem_text;
  // The writer's output is a fixed point, and it is read without syntax warnings (only the
  // domain's use of problem objects as constants, which the AST keeps, may still be reported).
  EXPECT_EQ(write_domain(again.domain), domain_text);
  EXPECT_EQ(write_problem(again.problem), problem_text);
  for (const Diagnostic& w : again.warnings) {
    EXPECT_NE(w.message.find("is not declared in the domain"), std::string::npos) << w.str();
  }
  // Both parts in one text, problem first, read the same.
  ParsedTask together;
  ASSERT_NO_THROW(together = parse_sources({{"one-file", problem_text + "\n" + domain_text}}));
  EXPECT_TRUE(same(task.domain, together.domain));
  EXPECT_TRUE(same(task.problem, together.problem));
}

INSTANTIATE_TEST_SUITE_P(SharedData, Corpus, ::testing::ValuesIn(corpus()),
                         [](const ::testing::TestParamInfo<FileSet>& info) { return info.param.name; });

TEST(CorpusShape, HasEveryFileSet) {
  const std::vector<FileSet> sets = corpus();
  // 9 seed problems, every ippc problem file (domain.pddl files are not problems) and every
  // Little-Thiebaux file.
  std::size_t problems = 0;
  for (const auto& e : fs::recursive_directory_iterator(data_dir / "ippc")) {
    if (e.path().extension() == ".pddl" && e.path().filename() != "domain.pddl") ++problems;
  }
  std::size_t lt = 0;
  for (const auto& e : fs::directory_iterator(data_dir / "little-thiebaux")) lt += e.path().extension() == ".pddl";
  EXPECT_GE(lt, 1u);
  EXPECT_EQ(sets.size(), problems + lt + 9);
  EXPECT_GE(sets.size(), 240u);
  // The folders whose problems embed their domain are read alone; the others with domain.pddl.
  for (const FileSet& s : sets) {
    if (s.name.rfind("ippc2006_drive", 0) == 0 || s.name.rfind("ippc2008_boxworld", 0) == 0) {
      EXPECT_EQ(s.paths.size(), 1u) << s.name;
    }
    if (s.name.rfind("ippc2006_tireworld", 0) == 0 || s.name.rfind("ippc2008_rectangle", 0) == 0) {
      EXPECT_EQ(s.paths.size(), 2u) << s.name;
    }
  }
  for (const Rejection& r : rejections()) {
    EXPECT_TRUE(std::any_of(sets.begin(), sets.end(), [&](const FileSet& s) { return s.name == r.set; })) << r.set;
  }
}

TEST(CorpusFacts, ReadsKnownContent) {
  // triangle-tireworld p01: duplicate init atoms are dropped, 1 warning.
  const std::string tri = (data_dir / "ippc/ippc2008-triangle-tireworld/p01.pddl").string();
  ParsedTask t = parse_files({tri});
  std::size_t dup = 0;
  for (const Diagnostic& w : t.warnings) dup += w.message.find("duplicate atom") != std::string::npos;
  EXPECT_EQ(dup, 1u);
  for (std::size_t i = 0; i < t.problem.init.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_FALSE(t.problem.init[i].predicate == t.problem.init[j].predicate &&
                   t.problem.init[i].args == t.problem.init[j].args);
    }
  }
  // zenotravel 2008 domain: `(decrease reward 10)` is the reward fluent.
  const fs::path zeno = data_dir / "ippc/ippc2008-zenotravel";
  t = parse_files({(zeno / "domain.pddl").string(), (zeno / "p11-c11-p10-a6-s21350.pddl").string()});
  bool found = false;
  for (const Action& a : t.domain.actions) {
    for (const Effect& e : a.effect.children) {
      if (e.kind == Effect::Kind::Decrease && e.atom.predicate == "reward" && e.atom.args.empty() &&
          e.amount.kind == NumericExpr::Kind::Number && e.amount.value == Rational{10, 1}) {
        found = true;
      }
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(t.problem.metric.kind, Metric::Kind::MaximizeReward);
}

// `?loc -zone` (ippc2008 search-and-rescue's takeoff) and `?p -person` (the Little-Thiebaux
// zeno-pc predicate debarking): the dash glued to the type is the separator, as mdpsim reads it
// (its names start with a letter), with a warning at the glued token.
TEST(CorpusFacts, DashGluedToTheTypeInRealFiles) {
  const fs::path sar = data_dir / "ippc/ippc2008-search-and-rescue";
  ParsedTask t = parse_files({(sar / "p01-z4.pddl").string()});
  const Action* takeoff = nullptr;
  for (const Action& a : t.domain.actions) {
    if (a.name == "takeoff") takeoff = &a;
  }
  ASSERT_NE(takeoff, nullptr);
  ASSERT_EQ(takeoff->parameters.size(), 1u);
  EXPECT_EQ(takeoff->parameters[0].name, "?loc");
  EXPECT_EQ(takeoff->parameters[0].types, std::vector<std::string>{"zone"});
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_EQ(t.warnings[0].location.line, 120);
  EXPECT_EQ(t.warnings[0].location.column, 23);
  EXPECT_NE(t.warnings[0].message.find("missing space after '-' in '-zone'; read as '- zone'"), std::string::npos);
  // One takeoff per zone (the constant base and the four objects), as with `?loc - zone`.
  const auto model = ground(t);
  std::vector<std::string> takeoffs;
  for (const std::string& name : model->action_names()) {
    if (name.rfind("(takeoff ", 0) == 0) takeoffs.push_back(name);
  }
  EXPECT_EQ(takeoffs, (std::vector<std::string>{"(takeoff base)", "(takeoff z1)", "(takeoff z2)", "(takeoff z3)",
                                                   "(takeoff z4)"}));
  // The folder's domain.pddl (the same domain, indented with spaces) reads the same.
  ParsedTask d = parse_sources({{"domain.pddl", read_text(sar / "domain.pddl")}, {"p.pddl", write_problem(t.problem)}});
  EXPECT_TRUE(same(t.domain, d.domain));

  ParsedTask z = parse_files({(data_dir / "little-thiebaux/zeno-pc.pddl").string()});
  const Predicate* debarking = nullptr;
  for (const Predicate& p : z.domain.predicates) {
    if (p.name == "debarking") debarking = &p;
  }
  ASSERT_NE(debarking, nullptr);
  ASSERT_EQ(debarking->parameters.size(), 2u);
  EXPECT_EQ(debarking->parameters[0].types, std::vector<std::string>{"person"});
  EXPECT_EQ(debarking->parameters[1].types, std::vector<std::string>{"aircraft"});
  ASSERT_EQ(z.warnings.size(), 1u);
  EXPECT_EQ(z.warnings[0].location.line, 9);
  EXPECT_EQ(z.warnings[0].location.column, 26);
  // Grounded: debarking atoms of the two persons and the plane only (argument types hold).
  const auto zm = ground(z);
  std::vector<std::string> atoms;
  for (const std::string& a : zm->atom_names()) {
    if (a.rfind("(debarking ", 0) == 0) atoms.push_back(a);
  }
  EXPECT_EQ(atoms, (std::vector<std::string>{"(debarking person1 plane1)", "(debarking person2 plane1)"}));
}

}  // namespace
