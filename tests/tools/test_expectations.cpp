// [[expect]] entries (tools/study/expectations.hpp): read from a scenario with their lines, and
// evaluated on hand-made cases whose verdicts are known, on both sides of every bound.
#include "tools/study/expectations.hpp"
#include "tools/study/scenario.hpp"

#include "tests/support/temp_dir.hpp"

#include <catch2/catch.hpp>
#include <fstream>

using namespace sortlast::app;
using sortlast::testing::TempDir;

namespace expectations_test {

CaseResult make_case(const std::string& method, int n, double all_ms, double error = 0,
                     double bytes = 0) {
  CaseResult c;
  c.method = method;
  c.n = n;
  for (std::size_t p = 0; p < kBreakdownPartCount; ++p)
    c.breakdown_ms[p] = all_ms / 5;
  c.breakdown_ms[kAllPart] = all_ms;
  c.image_max_abs_error = error;
  c.stages = {RoundBytes{bytes, bytes / 2, 0}, RoundBytes{bytes, bytes / 2, 0}};
  return c;
}

const std::string kScene = "[scene]\nvolume = \"cube\"\nsize = [8, 8, 8]\nscreen = [16, 16]\n"
                           "[run]\nn = [2, 4]\nmethods = [\"BS\", \"BSLBR\", \"BSLMBRC\"]\n";

std::vector<Expectation> parse(const TempDir& dir, const std::string& expects) {
  return load_scenario(dir.write("s.toml", kScene + expects)).expectations;
}

std::vector<bool> verdicts(const std::vector<Expectation>& e, const std::vector<CaseResult>& c) {
  std::vector<bool> v;
  for (const ExpectationOutcome& o : evaluate_expectations(e, c))
    v.push_back(o.passed);
  return v;
}

} // namespace expectations_test

using namespace expectations_test;

TEST_CASE("expectations of every kind hold or fail on either side of their bounds",
          "[expectations]") {
  const TempDir dir("expect");
  const std::vector<CaseResult> cases = {make_case("BS", 4, 30, 1e-6, 4000),
                                         make_case("BSLBR", 4, 20, 1e-6, 3000),
                                         make_case("BSLMBRC", 4, 10, 2e-5, 1000)};
  const auto e = parse(dir, "[[expect]]\npart = \"T_all\"\nmax_ms = 31\n"            // 1 holds
                            "[[expect]]\nmax_ms = 29\n"                              // 2 BS 30
                            "[[expect]]\nmax_ms = 29\ntolerance = 0.05\n"            // 3 29*1.05
                            "[[expect]]\nmethod = \"BSLMBRC\"\nn = 4\nmin_ms = 11\n" // 4 10 < 11
                            "[[expect]]\nrank = [\"BSLMBRC\", \"BSLBR\", \"BS\"]\nn = 4\n" // 5
                            "[[expect]]\nrank = [\"BS\", \"BSLBR\"]\nn = 4\n" // 6 wrong
                            "[[expect]]\nfaster = \"BSLMBRC\"\nthan = \"BS\"\nby_at_least = 3\n"
                            "n = 4\n" // 7 3.0
                            "[[expect]]\nfaster = \"BSLMBRC\"\nthan = \"BS\"\nby_at_least = 3.1\n"
                            "n = 4\n"                                                 // 8
                            "[[expect]]\nimage_error_max = 1e-5\n"                    // 9 2e-5
                            "[[expect]]\nmethod = \"BS\"\nimage_error_max = 1e-5\n"   // 10
                            "[[expect]]\nbytes_sent_max = 3000\nmethod = \"BSLBR\"\n" // 11 3000
                            "[[expect]]\nbytes_sent_max = 3999\n"                     // 12 BS 4000
                            "[[expect]]\nmax_ms = 100\nn = 64\n");                    // 13 no case
  REQUIRE(e.size() == 13);
  CHECK(e[0].line == 8); // the [[expect]] header, after the 7 lines of the scene
  CHECK(e[6].kind == Expectation::Kind::Faster);
  const std::vector<bool> expected = {true,  false, true, false, true,  false, true,
                                      false, false, true, true,  false, false};
  CHECK(verdicts(e, cases) == expected);
  const auto outcomes = evaluate_expectations(e, cases);
  CHECK(outcomes[1].measured.find("30 ms (BS n = 4)") != std::string::npos);
  CHECK(outcomes[12].detail.find("no case of the run matches") != std::string::npos);
  CHECK(outcomes[4].name == "T_all rank at n = 4: BSLMBRC < BSLBR < BS");
}

TEST_CASE("a baseline expectation compares every part with a saved results file",
          "[expectations]") {
  const TempDir dir("expect-baseline");
  std::ofstream(dir.file("base.json"))
      << R"({"scenario": "s.toml", "cases": [{"method": "BS", "n": 4, "breakdown_ms": {"cpy": 1, "syn": 1, "com": 10,)"
         R"( "cal": 1, "fin": 1, "all": 14}}]})";
  const auto e = parse(dir, "[[expect]]\nbaseline = \"base.json\"\nslower_at_most = 0.05\n"
                            "[[expect]]\nbaseline = \"base.json\"\nslower_at_most = 0.05\n"
                            "parts = [\"T_com\"]\n");
  REQUIRE(e.size() == 2);
  CHECK(e[0].baseline == dir.file("base.json"));
  CaseResult same = make_case("BS", 4, 14);
  same.breakdown_ms.ms = {1, 1, 10, 1, 1, 14};
  CHECK(verdicts(e, {same}) == std::vector<bool>{true, true});
  CaseResult slower = same;
  slower.breakdown_ms[0] = 1.06; // T_cpy 6 % slower: only the all-parts entry sees it
  slower.breakdown_ms[kAllPart] = 14.06;
  CHECK(verdicts(e, {slower}) == std::vector<bool>{false, true});
  CaseResult com = same;
  com.breakdown_ms[2] = 10.4; // within 5 %
  CHECK(verdicts(e, {com}) == std::vector<bool>{true, true});
  // a missing baseline file fails the entry, naming the file
  const auto missing = parse(dir, "[[expect]]\nbaseline = \"none.json\"\n");
  const auto o = evaluate_expectations(missing, {same});
  CHECK_FALSE(o[0].passed);
  CHECK(o[0].detail.find("none.json: no such results file") != std::string::npos);
  // a case whose n would wrap to 8 as an int is refused, not matched
  std::ofstream(dir.file("wrap.json"))
      << R"({"scenario": "s.toml", "cases": [{"method": "BS", "n": 4294967304, "breakdown_ms":)"
         R"( {"cpy": 1, "syn": 1, "com": 1, "cal": 1, "fin": 1, "all": 5}}]})";
  const auto wrap =
      evaluate_expectations(parse(dir, "[[expect]]\nbaseline = \"wrap.json\"\n"), {same});
  CHECK_FALSE(wrap[0].passed);
  CHECK(wrap[0].detail.find("cases[0].n: 4294967304 is not a processor count") !=
        std::string::npos);
}

TEST_CASE("bad expectations name the file and line and key", "[expectations][bad-input]") {
  const TempDir dir("expect-bad");
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"[[expect]]\nmax_ms = 1\nbogus = 2\n", "s.toml:10: expect[1].bogus: unknown key"},
      {"[[expect]]\nmax_ms = 1\nrank = [\"BS\", \"BSLBR\"]\nn = 4\n",
       "expect[1].rank: two checks in one entry (max_ms and rank)"},
      {"[[expect]]\nn = 4\n", "expect[1].max_ms: no check: expected one of"},
      {"[[expect]]\nmax_ms = 1\npart = \"T_total\"\n",
       "s.toml:10: expect[1].part: 'T_total': expected T_cpy"},
      {"[[expect]]\nmax_ms = 1\nmethod = \"BSX\"\n", "s.toml:10: expect[1].method:"},
      {"[[expect]]\nrank = [\"BS\", \"BSLBR\"]\n", "expect[1].n: missing"},
      {"[[expect]]\nmax_ms = 1\ntolerance = -0.1\n",
       "s.toml:10: expect[1].tolerance: expected >= 0"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    REQUIRE_THROWS_WITH(parse(dir, c.text), Catch::Contains(c.message));
  }
  // a root key, before the scene's tables
  REQUIRE_THROWS_WITH(load_scenario(dir.write("r.toml", "expect = 3\n" + kScene)),
                      Catch::Contains("r.toml:1: expect: expected [[expect]] tables"));
}
